/*
** kx_patient — the patient's torques at the knee (issue 12), SI inside.
**
** All knee torques are positive when they FLEX the knee (theta grows); on
** element 7 such a torque is a -z moment (theta = -pi/2 - phi7), with its
** reaction on the thigh.
**
**   passive   Riener & Edrich 1999 (J Biomech 32:539-544), degrees, knee
**             phiK and hip phiH positive in flexion, ankle phiA positive in
**             plantarflexion, N m:
**               M = exp(1.800 - 0.0460 phiA - 0.0352 phiK + 0.0217 phiH)
**                 - exp(-3.971 - 0.0004 phiA + 0.0495 phiK - 0.0128 phiH)
**                 - 4.820 + exp(2.220 - 0.150 phiK)
**             times `scale`, plus -b theta' (b the damping, only when the
**             model is on).  (A published copy has 1.50 for 0.150: it is
**             0.150.)
**   spastic   a velocity-dependent stretch reflex (Lance 1980):
**               tau = -K sgn(v) max(0, |v| - v_th),
**             v the knee velocity `delay` seconds earlier (0 before
**             t = delay).
**   voluntary tau_vol = beta (tau_leg - tau_passive - tau_spastic), all on
**             the COMMAND (feed-forward): tau_leg is the knee torque the
**             shank and foot (the limb load) need for the commanded motion
**             with gravity, so beta = 1 moves the patient's own leg.
**   resistance tau_res = -R tanh(theta'_cmd / (10 deg/s)).
**
** The four scalars scale, K, beta, R follow a schedule: a value per phase,
** reached from the previous phase's value over the phase's ramp with the
** quintic smoothstep of the motion law (C2), held otherwise.
**
** The Bullet side evaluates passive and spastic on the measured state and
** voluntary and resistance on the command; the reference evaluates all of
** them on the command.  Physics only: no files.
*/
#ifndef KX_PATIENT_H
#define KX_PATIENT_H

#include <stddef.h>

enum kx_pat_chan { KX_PAT_SCALE, KX_PAT_GAIN, KX_PAT_EFFORT, KX_PAT_RESIST, KX_PAT_NCHAN };

enum kx_passive_model { KX_PASSIVE_NONE, KX_PASSIVE_RIENER1999 };

/* One phase of the schedule: from t0 over tau (s) to v[] (SI). */
typedef struct kx_pat_step {
    double t0, tau;
    double v[KX_PAT_NCHAN];
} kx_pat_step;

typedef struct kx_patient_spec {
    int passive_model;           /* enum kx_passive_model */
    double damping;              /* N m s/rad (used only with a passive model) */
    double ankle;                /* rad, plantarflexion positive */
    double hip;                  /* rad, flexion positive (now: the runner updates it) */
    double hip_d, hip_dd;        /* rad/s, rad/s^2 of a moving thigh (now) */
    double threshold;            /* spastic velocity threshold, rad/s */
    double delay;                /* reflex delay, s */
    double v0[KX_PAT_NCHAN];     /* values before the first phase: scale, K (N m s/rad),
                                    beta, R (N m) */
    int nstep;
    const kx_pat_step *step;     /* nstep, by t0; not owned */
    /* the limb the voluntary torque moves (element-7 frame) */
    double limb_mass;            /* kg */
    double limb_com[2];          /* m, element-7 frame (x along the tibia from H) */
    double limb_izz;             /* kg m^2 about its CoM */
    double knee_H[2];            /* the knee axis H in the thigh frame, m */
    double gravity;              /* m/s^2 */
} kx_patient_spec;

/* 1 if any patient torque can be non-zero. */
int kx_patient_active(const kx_patient_spec *p);

/* The Riener & Edrich 1999 passive knee moment, N m, flexing positive;
** arguments in radians. */
double kx_patient_riener(double knee, double hip, double ankle);

/* The schedule's values at time t. */
void kx_patient_values(const kx_patient_spec *p, double t, double v[KX_PAT_NCHAN]);

/* Passive torque (N m) at knee angle theta and rate theta_d with scale. */
double kx_patient_passive(const kx_patient_spec *p, double scale, double theta,
                          double theta_d);

/* Spastic torque (N m) for the delayed velocity v (rad/s) and gain K. */
double kx_patient_spastic(const kx_patient_spec *p, double K, double v);

/* tau_leg: the knee torque the limb needs for (theta, theta_d, theta_dd),
** with gravity and, for a moving thigh (hip, hip_d, hip_dd of the spec), the
** frame's fictitious forces (kx_ref.h) on the limb. */
double kx_patient_leg(const kx_patient_spec *p, double theta, double theta_d,
                      double theta_dd);

/* The torques of one instant. */
typedef struct kx_patient_torque {
    double passive, spastic, voluntary, resistance;
    double total;                /* their sum */
} kx_patient_torque;

/*
** The torques at time t.  Command: theta, theta_d, theta_dd, and the
** command's velocity delay seconds earlier (vd_cmd).  Measured (Bullet):
** theta_m, theta_m_d and vd_m; pass the command's values for the
** reference.
*/
void kx_patient_eval(const kx_patient_spec *p, double t, double theta, double theta_d,
                     double theta_dd, double vd_cmd, double theta_m, double theta_m_d,
                     double vd_m, kx_patient_torque *on_measured,
                     kx_patient_torque *on_command);

/* A ring of past velocities, one per physics step, for the reflex delay. */
typedef struct kx_patient_delay {
    int n;                       /* delay in steps */
    int head;
    long pushed;
    double *v;                   /* n + 1 values */
} kx_patient_delay;

/* Keeps the last n + 1 values.  Returns -1 if out of memory. */
int kx_patient_delay_init(kx_patient_delay *d, int n);
void kx_patient_delay_free(kx_patient_delay *d);
/* Records the velocity of the current step (call once per step, in order). */
void kx_patient_delay_push(kx_patient_delay *d, double v);
/* The value `back` pushes before the last one (0 <= back <= n; 0 if fewer
** were pushed: the reflex sees no motion before t = delay). */
double kx_patient_delay_get(const kx_patient_delay *d, int back);

/*
** A run's patient state: the reflex delays on both sides.  Per physics step
** n at t_n (in order, the pre-roll's t < 0 included): kx_patient_run_step
** before the Bullet step, with the command at t_n and Bullet's knee at t_n
** (its rate at t_n - dt/2); kx_patient_run_measured after it with the
** measured knee rate of the sample at t_n.  The measured rate at t_n itself
** (damping; a zero delay) is extrapolated from the half-step rates,
** 1.5 v(t_n - dt/2) - 0.5 v(t_n - 3dt/2).
*/
typedef struct kx_patient_run {
    kx_patient_spec spec;
    int nd;                      /* delay in steps */
    kx_patient_delay cmd, meas;
    double vhalf_prev;           /* Bullet's rate at t_n - 3dt/2 */
    int have_prev;
} kx_patient_run;

int kx_patient_run_init(kx_patient_run *r, const kx_patient_spec *spec, double dt);
void kx_patient_run_free(kx_patient_run *r);
void kx_patient_run_step(kx_patient_run *r, double t, double theta, double theta_d,
                         double theta_dd, double theta_m, double theta_m_vhalf,
                         kx_patient_torque *on_measured, kx_patient_torque *on_command);
/* The thigh now (psi, psi', psi'': rad, rad/s, rad/s^2) and the ankle (rad). */
void kx_patient_run_frame(kx_patient_run *r, const double psi[3], double ankle);
void kx_patient_run_measured(kx_patient_run *r, double t, double theta_m_vel);

#endif
