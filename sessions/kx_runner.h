/*
** kx_runner — simulates a session on the Bullet model, with the reference
** model evaluated beside it at every logged sample, and the device's
** safety monitor.
**
** Per physics step n (t_n = n dt, from a pre-roll of model->solver.
** preroll_steps before 0): the command theta(t_{n+1}) from the motion law,
** its stroke S1 by the kinematics (branch continuity), the motor targets
** S1(t_n) and (S1(t_{n+1}) - S1(t_n))/dt, one Bullet step, the sample at
** t_n.  At each logged instant (every 1/rate s) the reference dynamics of
** the commanded motion at t_n gives the ref_ columns.
**
** Safety monitor (every step from t = 0): the actuator force reaching its
** limit, the stroke leaving its limits, the knee leaving its range or
** exceeding its velocity limit make a controlled stop: the command
** decelerates to rest within KX_RUN_STOP_S (the gait clock decelerates along the path, bounded jerk) and
** holds for KX_RUN_HOLD_S, a safety_stop event is logged with its time and
** cause, and the run ends with status "stopped".  When the cause is the
** force limit, the motor stays at its limit and the log shows the knee
** yielding.
**
** Knee excursion (every step from t = 0): while the motor is saturated (|F|
** at the force limit) and the measured knee is more than
** KX_RUN_EXCURSION_DEG from the command, the knee is not where the device
** says; the interval is one knee_excursion event, logged when it ends (the
** error back under half the threshold, the motor off its limit, or the run's
** end) with its start, its peak error and the peak's time.
**
** Memory is constant in session length: samples go to the sink as they are
** made, summaries are running sums.
*/
#ifndef KX_RUNNER_H
#define KX_RUNNER_H

#include <stddef.h>
#include "kx_gait.h"
#include "kx_ctl_sched.h"
#include "kx_model.h"
#include "kx_motion.h"
#include "kx_script.h"
#include "kx_base.h"        /* enum kx_status */

#define KX_RUN_STOP_S 0.25        /* controlled stop: rest within, s */
#define KX_RUN_FWD_SUB 10         /* control free: RK4 steps of the forward reference per physics step */
#define KX_RUN_HOLD_S 0.5         /* then hold, s, before the run ends */
#define KX_RUN_EXCURSION_DEG 2.0  /* |knee - command| at the force limit, deg */

/* Bullet-vs-reference channels of the validation. */
enum { KX_VAL_FORCE, KX_VAL_BX, KX_VAL_BY, KX_VAL_IX, KX_VAL_IY, KX_NVAL };
extern const char *const kx_val_name[KX_NVAL];  /* "actuator_force", "b_fx", ... */

/* One logged sample (SI). */
typedef struct kx_run_sample {
    double t;                                 /* s */
    int phase;                                /* phase index */
    double knee_cmd, knee_cmd_vel, knee_cmd_acc;  /* rad, rad/s, rad/s^2 */
    double knee, knee_vel;                    /* simulated, rad, rad/s */
    double s1_cmd, s1, s1_vel;                /* m, m, m/s */
    double force, power;                      /* N, W (force x dS1/dt) */
    double b[2], i[2];                        /* N; m */
    double loop_err;                          /* m */
    double ref_force, ref_power, ref_b[2], ref_i[2];
    int state;                                /* 0 running, 1 stopping, 2 held */
    double gait_u;                            /* the motion law's gait phase u, cycles (not wrapped) */
    double react[KX_NJOINT][2], ref_react[KX_NJOINT][2];      /* N, joints O..H, kx_ref.h convention */
    /* issue 12: thigh and patient (knee torques N m, positive flexing; on
    ** Bullet's knee, voluntary and resistance from the command) */
    double hip, hip_vel, hip_acc;             /* rad, rad/s, rad/s^2 */
    double patient_torque, passive_torque, spastic_torque, voluntary_torque,
           resistance_torque;
    double ref_patient_torque;                /* the reference's, on the command */
    /* issue 13: the drive (drive_on 0 for `ideal`: no columns) */
    int drive_on;
    double motor_current, motor_voltage;      /* A, V */
    double electrical_power;                  /* W */
    double winding_temp, housing_temp;        /* C */
    double friction_force;                    /* N, opposing the slide's motion */
    double motor_thrust;                      /* N, the motor's share before friction and rotor */
} kx_run_sample;

/* Parts of the reference's actuator force (the force is linear in the knee torque). */
enum { KX_PART_GRAVITY_INERTIA, KX_PART_PASSIVE, KX_PART_SPASTIC, KX_PART_VOLUNTARY,
       KX_PART_RESISTANCE, KX_NPART };
extern const char *const kx_part_name[KX_NPART];  /* "gravity_inertia_N", ... */

/* Running summary of an interval (a phase or the whole run). */
typedef struct kx_run_summary {
    long n;                         /* samples */
    double t0, t1;                  /* s */
    double peak_force;              /* max |F|, N */
    double rms_force;               /* N */
    double work_pos, work_neg;      /* J (work_neg <= 0) */
    double peak_power;              /* max F dS1/dt, W */
    double peak_b;                  /* max |B|, N */
    double max_track_err;           /* max |knee - knee_cmd|, rad */
    double max_loop_err;            /* m */
    double val_err_pct[KX_NVAL];    /* max |sim - ref| / (max ref - min ref), % */
    long val_n;                     /* samples in the validation (before a stop) */
    double peak_patient_torque;     /* max |patient torque| on Bullet's knee, N m */
    double patient_work_pos, patient_work_neg; /* J, the patient's work on the knee */
    double peak_ref_force;          /* reference force of largest |F| (logged, running), N */
    double peak_ref_t;              /* its time, s */
    double peak_ref_part[KX_NPART]; /* its parts, N */
    /* issue 13: Bullet against the forward reference while in a force mode
    ** (free, transparent, impedance), every step before a stop */
    long fwd_n;                     /* steps compared (0: never in a force mode) */
    double fwd_knee_maxdiff;        /* max |knee - forward knee|, rad */
    double fwd_force_maxdiff;       /* max |F - the law's F on the forward state|, N (F: the
                                       law's on Bullet's state; with a drive's rotor the
                                       motor's thrust, before rotor inertia and friction) */
    double fwd_force_min, fwd_force_max; /* the forward reference's force range, N */
    double stroke_min, stroke_max;  /* measured S1 range, m (+-inf before a sample;
                                    ** kept in the run's total only) */
    /* accumulators */
    double sum_f2, val_maxdiff[KX_NVAL], val_min[KX_NVAL], val_max[KX_NVAL];
    double last_t, last_p;
} kx_run_summary;

enum kx_run_status { KX_RUN_RUNNING, KX_RUN_COMPLETE, KX_RUN_STOPPED, KX_RUN_FAILED,
                     KX_RUN_INTERRUPTED };
/* "running", "complete", "stopped", "failed", "interrupted" */
extern const char *const kx_run_status_name[];

/* Where samples and events go.  sample and event return an enum kx_status
** (KX_OK, or the failure that ends the run: kx_runner_failure). */
typedef struct kx_run_sink {
    int (*sample)(void *ud, const kx_run_sample *s, char *err, size_t errsz);
    int (*event)(void *ud, double t, const char *kind, int phase,
                 const char *detail, char *err, size_t errsz);
    void (*progress)(void *ud, double t, double t_end, int phase);
    void *ud;
} kx_run_sink;

typedef struct kx_runner kx_runner;

/*
** Prepares a run.  The model, script and curve must outlive the runner;
** the motion is modified (stops, live changes) and also must outlive it.
** rate_hz: logged samples per second (1/rate must be a whole number of
** physics steps).  Returns 0 or -1 with the reason.
*/
int kx_runner_create(const kx_model *m, const kx_script *s,
                     const kx_gait_curve *c, kx_motion *mo, double rate_hz,
                     const kx_run_sink *sink, kx_runner **out,
                     char *err, size_t errsz);

/*
** Simulates up to time t_until (or the end).  Returns the run's status
** (KX_RUN_RUNNING if t_until came first); on KX_RUN_FAILED err says why and
** kx_runner_failure what kind of failure it was.
*/
int kx_runner_advance(kx_runner *r, double t_until, char *err, size_t errsz);

/* A failed run's enum kx_status (kx_base.h): the sink's status when the
** sink failed (KX_IO for the log; a sink value that is no status counts as
** KX_IO), else KX_INTERNAL (a diverged simulation, a solve, a stop the
** motion could not plan); KX_OK unless the status is KX_RUN_FAILED. */
int kx_runner_failure(const kx_runner *r);

/* A flag (a signal handler's) read before every step: once it is nonzero
** the run ends at that step with KX_RUN_INTERRUPTED, its summaries so far
** and an "end" event.  NULL: none. */
void kx_runner_set_interrupt(kx_runner *r, const volatile int *flag);

/* Simulated time reached, s. */
double kx_runner_time(const kx_runner *r);
int kx_runner_status(const kx_runner *r);
/* The drive's state and summary (NULL for the ideal drive). */
struct kx_rundrive;
const struct kx_rundrive *kx_runner_drive(const kx_runner *r);
/* The cause of a safety stop ("" if none) and its time. */
const char *kx_runner_stop_cause(const kx_runner *r, double *t_stop);
/* Summaries: the whole run, and phase i (0 <= i < nphases). */
const kx_run_summary *kx_runner_total(const kx_runner *r);
const kx_run_summary *kx_runner_phase(const kx_runner *r, int i);
int kx_runner_fallbacks(const kx_runner *r);

/*
** Counted warnings (MuJoCo's mj_warning pattern): conditions that do not
** stop a run but make some of its numbers untrustworthy, counted in the
** runner's state with the first occurrence kept; run.json lists each that
** occurred under "warnings" (README: failures and warnings).
*/
enum kx_warning_id {
    KX_WARN_REF_SOLVE,       /* the reference solve failed at a logged sample: its
                             ** ref_* columns are NaN (the run goes on) */
    KX_NWARNING
};
typedef struct kx_warning {
    long count;
    double first_t;          /* s */
    char first[200];         /* the first occurrence's message */
} kx_warning;
const kx_warning *kx_runner_warning(const kx_runner *r, int id);
long kx_runner_steps(const kx_runner *r);
/* Requests a controlled stop now (live "stop"; in the pre-roll it starts at
** t = 0): logged as a `control` event with the text given, the run ends
** "stopped" with the cause "operator".  Returns -1 if already stopping. */
int kx_runner_request_stop(kx_runner *r, const char *cause, char *err, size_t errsz);
/* 1 if the run was stopped on request (its time and the request's text);
** kx_runner_stop_cause stays "" for such a stop. */
int kx_runner_operator_stop(const kx_runner *r, double *t_stop, const char **command);
/* Interaction control (issue 13): live `guidance G` from the present
** time (kx_ctl_sched_guidance); the guidance now and the present phase's
** mode (enum kx_control_mode). */
int kx_runner_set_guidance(kx_runner *r, double g, char *err, size_t errsz);
double kx_runner_guidance(const kx_runner *r, int *mode);

void kx_runner_destroy(kx_runner *r);

#endif
