/*
** kx_rundrive — the runner's drive (issue 13): what the motor does at every
** physics step of a run with a non-ideal drive, its running summary, the
** energy balance and the drive's safety causes.  Nothing here runs for the
** `ideal` drive (the paper's case stays bit-identical).
**
** Per step (kx_rundrive_before before the Bullet step, kx_rundrive_after
** with its sample):
**   - the slide friction -F_fric(v) at the step's starting slide speed goes
**     to Bullet as a slide force (in every control mode);
**   - the motor row's force limit is the effective thrust limit: the smallest
**     of max_force_N, the peak-current force and the voltage limit at that
**     speed with R(T_w) (kx_drive_thrust_limit, for a thrust of the last
**     step's sign);
**   - after the step: thrust = the motor row (0 in `free`), the electrical
**     values, the thermal and I^2 t state (kx_drive_step).
** Energy balance, integrated at the physics step from t = 0 (the pre-roll
** excluded), with v the step's mean slide speed:
**   E_el = sum P_el dt  (regenerated energy counted negative: it returns to
**          the supply)
**   W    = sum F_net v dt  (the mechanical work on the linkage; F_net the
**          logged actuator_force)
**   E_cu, E_gs = sum P_cu dt, sum P_gs dt;  E_fric = sum F_fric v dt
**   dKE  = 1/2 m_r (v_end^2 - v_start^2) from the half-step slide speeds
**          (the rotor's kinetic energy, from Bullet's state)
**   residual = E_el - (W + E_cu + E_gs + E_fric + dKE), reported against
**   sum |P_el| dt.
** A self-locking screw in `free` (locked = 1): the screw holds the slide
** by itself, the motor is off (current 0), the row's limit is max_force_N
** and the power the linkage puts into the screw is its loss (P_gs = -F v).
** Safety: the I^2 t accumulator over its threshold ("over-current") and the
** winding over its limit ("winding over-temperature") are stop causes.
*/
#ifndef KX_RUNDRIVE_H
#define KX_RUNDRIVE_H

#include <stddef.h>
#include "kx_drive.h"
#include "kx_model.h"
#include "kx_sim.h"

typedef struct kx_rundrive_summary {
    double t;                         /* s, integrated time (from t = 0) */
    double e_el, e_abs;               /* J: signed electrical energy, sum |P_el| dt */
    double e_regen;                   /* J (<= 0): the regenerated part */
    double e_cu, e_gs, e_fric;        /* J */
    double w_link;                    /* J */
    double dke;                       /* J */
    double residual;                  /* J */
    double peak_current, rms_current; /* A */
    double peak_thrust, rms_thrust;   /* N */
    double peak_speed;                /* m/s, slide */
    double peak_voltage;              /* V, |V| */
    double peak_t_w, peak_t_h;        /* C */
    double peak_i2t_frac;             /* max accumulator / threshold */
    long n;
    double sum_i2, sum_f2;
} kx_rundrive_summary;

typedef struct kx_rundrive {
    int on;                           /* 1: a non-ideal drive */
    const kx_model *m;
    kx_drive_param p;
    kx_drive_state st;
    kx_drive_out out;                 /* the last step's */
    double fric;                      /* N, friction of the last step (opposes v) */
    double sign;                      /* sign of the last thrust */
    double limit;                     /* N, the last step's thrust limit */
    const char *limit_by;             /* "max_force_N", "current", "voltage" */
    int have_v0;
    double v0_half;                   /* m/s, the slide speed at t = -dt/2 */
    double v_half;                    /* m/s, the latest half-step slide speed */
    int locked;                       /* 1: a self-locking screw holds (free): no current */
    kx_rundrive_summary sum;
} kx_rundrive;

/* Sets up for the model's drive (on = 0 for ideal). */
void kx_rundrive_init(kx_rundrive *d, const kx_model *m);
/* Before the step: friction and the force limit into the sim. */
/* thrust: the force a force mode asks this step (its sign picks the
** driving or back-driven limit), or 0 when unknown (the position servo:
** the smaller of the two directions' limits). */
void kx_rundrive_before(kx_rundrive *d, kx_sim *sim, double force_max, double thrust);
/* After the step (its sample so, at t); logged = t >= 0 (the summary and the
** balance start at 0).  free_on: the motor is off (thrust 0). */
void kx_rundrive_after(kx_rundrive *d, const kx_sim_out *so, double t, double dt,
                       int logged);
/* The safety cause of the present state into cause ("" if none). */
void kx_rundrive_check(const kx_rundrive *d, char *cause, size_t causesz);
/* The force-limit cause text of a saturated step. */
void kx_rundrive_limit_cause(const kx_rundrive *d, char *cause, size_t causesz);
/* Finishes the summary (RMS, residual). */
void kx_rundrive_finish(kx_rundrive *d);

#endif
