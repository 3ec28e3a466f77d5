/*
** kx_runner — the session runner: Bullet beside the reference, the safety
** monitor, samples and events to a sink.
*/
#include "kx_runner.h"
#include "kx_ctl_sched.h"
#include "kx_sim.h"
#include "kx_kin.h"
#include "kx_patient.h"
#include "kx_ref.h"
#include "kx_fwd.h"
#include "kx_imp.h"
#include "kx_thigh.h"
#include "kx_rundrive.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


const char *const kx_val_name[KX_NVAL] = {
    "actuator_force", "b_fx", "b_fy", "i_x", "i_y"
};
const char *const kx_part_name[KX_NPART] = {
    "gravity_inertia_N", "passive_N", "spastic_N", "voluntary_N", "resistance_N"
};
const char *const kx_run_status_name[] = { "running", "complete", "stopped", "failed",
                                           "interrupted" };

enum { ST_RUNNING, ST_STOPPING, ST_HELD };

struct kx_runner {
    kx_warning warn[KX_NWARNING];
    const kx_model *m;
    const kx_script *s;
    const kx_gait_curve *c;
    kx_motion *mo;
    kx_run_sink sink;
    kx_sim *sim;
    double dt;
    long k;                    /* index of the next step: t_n = k dt */
    long steps_per_sample;
    double cmd_q[KX_NQ];       /* command pose at t_n (continuity guess) */
    double s1_n;               /* S1 command at t_n */
    double ref_q[KX_NQ];
    int ref_have;
    int status;
    int failure;                  /* a failed run's enum kx_status (KX_OK: none said) */
    int state;
    double t_stop, t_hold_end;
    /* a knee excursion at the force limit in progress (see kx_runner.h) */
    int exc_on, exc_phase;
    double exc_t0, exc_peak, exc_peak_t, exc_peak_knee, exc_peak_cmd;
    char cause[520];
    int operator_stop;      /* 1: stopped on request (live "stop") */
    char op_command[200];   /* the request's text */
    int ev_emitted;
    kx_run_summary total;
    kx_run_summary *phase;
    int nphase;
    int last_phase;
    double next_progress_t;
    int fallbacks;
    /* patient torques (issue 12): off in the paper's case */
    int pat_on;
    kx_patient_run pat;
    kx_patient_torque pat_m, pat_c;   /* this step's, on Bullet's knee / the command */
    double hip;                       /* rad, fixed thigh */
    kx_thigh thigh;                   /* the thigh's motion (a copy: a stop changes it) */
    double psi[3];                    /* the thigh at this step: rad, rad/s, rad/s^2 */
    /* The command evaluated for t_{n+1} in the last step, reused as the
    ** sample of t_n in this one while the motion's revision is unchanged
    ** (one motion-law evaluation per step instead of two). */
    kx_motion_sample next_ms;
    double next_t;
    unsigned long next_rev;
    int next_have;
    const volatile int *interrupt;
    /* interaction control (issue 13): in a force mode (free, transparent,
    ** impedance) the forward reference runs beside Bullet */
    int ia;                           /* 1: some phase is not position-controlled */
    int free_on;                      /* 1: this step is in a force mode */
    int hold;                         /* 1: stopped in a force mode: the drive holds its position */
    double hold_s1;                   /* m, the held stroke */
    kx_fwd_table fwd;                 /* the mechanism with the limb (the forward reference) */
    kx_fwd_table dev;                 /* the device alone (the law's compensation) */
    double fwd_th, fwd_w;             /* the forward reference's knee at t_n, rad, rad/s */
    double fwd_extra;                 /* N m, voluntary + resistance (on the command) this step */
    kx_ctl_sched sched;
    kx_ctl_now now;                   /* this step's gains */
    kx_imp_gains gains;
    kx_imp_ref cref[2];               /* the command at t_n and t_{n+1} */
    double t_step;                    /* t_n of this step, s */
    double vh_prev;                   /* Bullet's knee rate at t_n - 3dt/2 */
    kx_patient_delay fdel;            /* the forward reference's knee rates (its reflex) */
    double fwd_vd, fwd_vd1;           /* its delayed knee rate at t_n and t_{n+1}, rad/s */
    double fwd_extra_prev, fwd_extra_d; /* fwd_extra of the step before, N m; its slope, N m/s */
    int fwd_extra_have;
    /* the moving thigh's rates of change inside a step (see frame_inside) */
    double psi_jerk, psi_dd_prev, ankle_n, ankle_d, ankle_prev;
    int psi_have;
    double fwd_f;                     /* its actuator force at t_n (law + friction), N */
    double fwd_law;                   /* the law's force on its state at t_n, N */
    /* into position from a force mode: the command starts from the measured
    ** state, an offset (e0, e0') fading to 0 over the phase's ramp */
    int off_on;
    double off_t0, off_tau, off_e, off_ed;
    kx_rundrive drv;                  /* issue 13: the drive (off for `ideal`) */
};

/* The offset at t: a quintic from (e, e', 0) at t0 to (0, 0, 0) at t0 + tau. */
static void offset_at(const kx_runner *r, double t, double o[3])
{
    o[0] = o[1] = o[2] = 0.0;
    if (!r->off_on) return;
    double T = r->off_tau, x = (t - r->off_t0) / T;
    if (x < 0 || x >= 1) return;
    /* e(x) = e0 h0(x) + e0' T h1(x), h0 = 1 - 10x^3 + 15x^4 - 6x^5,
    ** h1 = x - 6x^3 + 8x^4 - 3x^5 (zero value, slope, curvature at x = 1) */
    double x2 = x * x, x3 = x2 * x, x4 = x3 * x, x5 = x4 * x;
    double h0 = 1 - 10 * x3 + 15 * x4 - 6 * x5, d0 = -30 * x2 + 60 * x3 - 30 * x4;
    double dd0 = -60 * x + 180 * x2 - 120 * x3;
    double h1 = x - 6 * x3 + 8 * x4 - 3 * x5, d1 = 1 - 18 * x2 + 32 * x3 - 15 * x4;
    double dd1 = -36 * x + 96 * x2 - 60 * x3;
    double a = r->off_e, b = r->off_ed * T;
    o[0] = a * h0 + b * h1;
    o[1] = (a * d0 + b * d1) / T;
    o[2] = (a * dd0 + b * dd1) / (T * T);
}

/* The command at t: the motion law's, plus the offset after a switch into
** position control (none in a position-only session). */
static void command_eval(const kx_runner *r, double t, kx_motion_sample *ms)
{
    kx_motion_eval(r->mo, t, ms);
    if (r->off_on) {
        double o[3];
        offset_at(r, t, o);
        ms->theta += o[0];
        ms->theta_d += o[1];
        ms->theta_dd += o[2];
    }
}

/* The command inside this step at time (cubic Hermite between t_n and t_{n+1}). */
static void command_inside(const kx_runner *r, double time, kx_imp_ref *c)
{
    double h = r->dt, x = (time - r->t_step) / h;
    const kx_imp_ref *a = &r->cref[0], *b = &r->cref[1];
    double x2 = x * x, x3 = x2 * x;
    c->th = (2 * x3 - 3 * x2 + 1) * a->th + (x3 - 2 * x2 + x) * h * a->thd +
            (-2 * x3 + 3 * x2) * b->th + (x3 - x2) * h * b->thd;
    c->thd = ((6 * x2 - 6 * x) * a->th + (-6 * x2 + 6 * x) * b->th) / h +
             (3 * x2 - 4 * x + 1) * a->thd + (3 * x2 - 2 * x) * b->thd;
    c->thdd = a->thdd + x * (b->thdd - a->thdd);
}

/* The moving thigh inside this step: a Taylor line through t_n (Bullet
** holds the thigh of t_n over the step, centred on t_n). */
static void frame_inside(void *ctx, double time, double psi[3])
{
    const kx_runner *r = ctx;
    double x = time - r->t_step, j = r->psi_jerk;
    psi[0] = r->psi[0] + x * (r->psi[1] + x * (0.5 * r->psi[2] + x * j / 6.0));
    psi[1] = r->psi[1] + x * (r->psi[2] + 0.5 * x * j);
    psi[2] = r->psi[2] + x * j;
}

/* The law's force at a state, limited (0 outside the tables); psi: a
** moving thigh's, or NULL. */
static double law_force(const kx_runner *r, const kx_imp_ref *c, double th, double thd,
                        const double *psi, int *sat)
{
    double f = 0.0;
    if (sat) *sat = 0;
    if (r->gains.K == 0.0 && r->gains.D == 0.0 && r->gains.comp == 0.0 && r->gains.ff == 0.0)
        return 0.0;
    if (kx_imp_force_ff(&r->dev, &r->fwd, &r->gains, c, th, thd, psi, &f) != 0) return 0.0;
    return kx_imp_limit(f, r->s->limits.force_max, sat);
}

/* The forward reference's knee torque: the passive model on its own state
** plus this step's voluntary and resistance torques (they act on the command). */
static void fwd_drive(void *ctx, double time, double theta, double theta_d,
                      double *tau, double *force)
{
    const kx_runner *r = ctx;
    /* Bullet applies a torque evaluated at t_n over [t_n - dt/2, t_n + dt/2]
    ** (its velocities live on the half steps): what Bullet holds per step
    ** (the reflex's delayed rate, the command-side torques) is here a line
    ** through t_n, not a step from t_n, or it would lag half a step */
    double x = (time - r->t_step) / r->dt;
    double v[KX_PAT_NCHAN] = { 1.0, 0.0, 0.0, 0.0 };
    kx_patient_spec pm;
    const kx_patient_spec *ps = &r->pat.spec;
    if (r->pat_on && r->thigh.curve && ps->passive_model != KX_PASSIVE_NONE) {
        /* the passive moment's hip and ankle move inside the step too */
        double psi[3];
        frame_inside(ctx, time, psi);
        pm = *ps;
        pm.hip = psi[0];
        pm.ankle = r->ankle_n + (time - r->t_step) * r->ankle_d;
        ps = &pm;
    }
    if (r->pat_on) kx_patient_values(ps, time, v);
    *tau = (r->pat_on ? kx_patient_passive(ps, v[KX_PAT_SCALE], theta, theta_d) +
                        kx_patient_spastic(ps, v[KX_PAT_GAIN],
                                           r->pat.nd == 0 ? theta_d
                                           : r->fwd_vd + x * (r->fwd_vd1 - r->fwd_vd))
                      : 0.0) +
           r->fwd_extra + (time - r->t_step) * r->fwd_extra_d;
    kx_imp_ref c;
    double psi[3];
    command_inside(r, time, &c);
    if (r->thigh.curve) frame_inside(ctx, time, psi);
    *force = law_force(r, &c, theta, theta_d, r->thigh.curve ? psi : NULL, NULL);
    if (r->drv.on) {
        /* the drive's slide friction (its rotor is in the table's M) */
        kx_fwd_coef cf;
        if (kx_fwd_eval(&r->fwd, theta, &cf) == 0)
            *force -= kx_drive_friction(&r->drv.p, cf.dS1 * theta_d);
    }
}

/* Before the Bullet step at t: the thigh's frame and the patient's torques,
** applied to Bullet; c is the motion law at t (evaluated once per step). */
static void patient_before_step(kx_runner *r, double t, const kx_motion_sample *cp)
{
    kx_motion_sample c = *cp;
    double th, vh, ankle;
    kx_thigh_eval(&r->thigh, &c, r->psi, &ankle);
    if (r->thigh.curve) {
        kx_sim_set_frame(r->sim, r->psi[0], r->psi[1], r->psi[2]);
        r->psi_jerk = r->psi_have ? (r->psi[2] - r->psi_dd_prev) / r->dt : 0.0;
        r->ankle_d = r->psi_have ? (ankle - r->ankle_prev) / r->dt : 0.0;
        r->psi_dd_prev = r->psi[2];
        r->ankle_prev = r->ankle_n = ankle;
        r->psi_have = 1;
    }
    if (!r->pat_on) return;
    kx_patient_run_frame(&r->pat, r->psi, ankle);
    kx_sim_knee_now(r->sim, &th, &vh);
    kx_patient_run_step(&r->pat, t, c.theta, c.theta_d, c.theta_dd, th, vh, &r->pat_m,
                        &r->pat_c);
    kx_sim_set_knee_torque(r->sim, r->pat_m.total);
}

static void summary_init(kx_run_summary *u)
{
    memset(u, 0, sizeof *u);
    u->t0 = NAN;
    u->stroke_min = INFINITY;
    u->stroke_max = -INFINITY;
    for (int j = 0; j < KX_NVAL; j++) {
        u->val_min[j] = INFINITY;
        u->val_max[j] = -INFINITY;
    }
}

/* Per-step quantities (work, peaks). */
static void summary_step(kx_run_summary *u, double t, double dt, double F,
                         double P, double bmag, double track, double loop)
{
    if (isnan(u->t0)) u->t0 = t;
    u->t1 = t;
    u->n++;
    u->sum_f2 += F * F;
    if (fabs(F) > u->peak_force) u->peak_force = fabs(F);
    if (P > 0) u->work_pos += P * dt; else u->work_neg += P * dt;
    if (u->n == 1 || P > u->peak_power) u->peak_power = P;
    if (bmag > u->peak_b) u->peak_b = bmag;
    if (track > u->max_track_err) u->max_track_err = track;
    if (loop > u->max_loop_err) u->max_loop_err = loop;
}

static void summary_fwd(kx_run_summary *u, double dknee, double F, double Ff)
{
    if (u->fwd_n == 0) u->fwd_force_min = u->fwd_force_max = Ff;
    u->fwd_n++;
    if (fabs(dknee) > u->fwd_knee_maxdiff) u->fwd_knee_maxdiff = fabs(dknee);
    if (fabs(F - Ff) > u->fwd_force_maxdiff) u->fwd_force_maxdiff = fabs(F - Ff);
    if (Ff < u->fwd_force_min) u->fwd_force_min = Ff;
    if (Ff > u->fwd_force_max) u->fwd_force_max = Ff;
}

static void summary_stroke(kx_run_summary *u, double s1)
{
    if (s1 < u->stroke_min) u->stroke_min = s1;
    if (s1 > u->stroke_max) u->stroke_max = s1;
}

static void summary_patient(kx_run_summary *u, double dt, double tau, double P)
{
    if (fabs(tau) > u->peak_patient_torque) u->peak_patient_torque = fabs(tau);
    if (P > 0) u->patient_work_pos += P * dt; else u->patient_work_neg += P * dt;
}

/* The peak |reference force| and its parts at that instant. */
static void summary_parts(kx_run_summary *u, double t, double F, const double part[KX_NPART])
{
    if (!isfinite(F) || fabs(F) <= fabs(u->peak_ref_force)) return;
    u->peak_ref_force = F;
    u->peak_ref_t = t;
    memcpy(u->peak_ref_part, part, sizeof u->peak_ref_part);
}

static void summary_val(kx_run_summary *u, const double sim[KX_NVAL],
                        const double ref[KX_NVAL])
{
    for (int j = 0; j < KX_NVAL; j++) {
        if (!isfinite(ref[j]) || !isfinite(sim[j])) return;
    }
    u->val_n++;
    for (int j = 0; j < KX_NVAL; j++) {
        double d = fabs(sim[j] - ref[j]);
        if (d > u->val_maxdiff[j]) u->val_maxdiff[j] = d;
        if (ref[j] < u->val_min[j]) u->val_min[j] = ref[j];
        if (ref[j] > u->val_max[j]) u->val_max[j] = ref[j];
    }
}

static void summary_finish(kx_run_summary *u)
{
    u->rms_force = u->n ? sqrt(u->sum_f2 / (double)u->n) : 0.0;
    for (int j = 0; j < KX_NVAL; j++) {
        double range = u->val_max[j] - u->val_min[j];
        u->val_err_pct[j] = (u->val_n > 0 && range > 0)
            ? 100.0 * u->val_maxdiff[j] / range : (u->val_n > 0 ? 0.0 : NAN);
    }
}

/* Command pose at time t (rates filled); continuity from *q. */
static int command_pose(kx_runner *r, double t, double *q, kx_pose *p,
                        kx_motion_sample *ms, char *err, size_t errsz)
{
    kx_motion_eval(r->mo, t, ms);
    if (kx_kin_solve_knee(r->m, ms->theta, q, p, err, errsz) != 0) return -1;
    if (kx_kin_rates_knee(r->m, p, ms->theta_d, ms->theta_dd, err, errsz) != 0) return -1;
    memcpy(q, p->q, sizeof p->q);
    return 0;
}

/* The forward tables (the mechanism with the limb, the device alone): they
** span the device's range and 5 degrees beyond (the monitor stops there),
** or the model's knee range when the linkage cannot. */
static int tables_build(kx_runner *r, char *err, size_t errsz)
{
    const kx_script *s = r->s;
    const kx_model *m = r->m;
    double lo = s->limits.knee_min - 5.0 * KX_DEG, hi = s->limits.knee_max + 5.0 * KX_DEG;
    if (kx_fwd_build(m, s->ptq.hip, lo, hi, 0.1 * KX_DEG, &r->fwd, err, errsz) != 0) {
        lo = m->limits.knee_min;
        hi = m->limits.knee_max;
        if (kx_fwd_build(m, s->ptq.hip, lo, hi, 0.1 * KX_DEG, &r->fwd, err, errsz) != 0)
            return -1;
    }
    return kx_imp_device_table(m, s->ptq.hip, lo, hi, 0.1 * KX_DEG, &r->dev, err, errsz);
}

/* The patient's spec as the runner uses it (the limb from the model). */
static void patient_spec(const kx_runner *r, kx_patient_spec *ps)
{
    const kx_model *m = r->m;
    *ps = r->s->ptq.spec;
    ps->limb_mass = m->limb.mass;
    ps->limb_com[0] = m->limb.com[0];
    ps->limb_com[1] = m->limb.com[1];
    ps->limb_izz = m->limb.inertia[2][2];
    ps->gravity = m->gravity;
    ps->hip = r->s->ptq.hip;
    ps->knee_H[0] = m->geom.H[0];
    ps->knee_H[1] = m->geom.H[1];
}

/*
** A released start (the first phase in a force mode): the state at t0 (the
** script's `initial:`, else the command's), and Bullet's start (positions
** at t0, rates at t0 - dt/2 from the forward equation under the patient's
** torques and the law: theta' - theta'' dt/2).
*/
static int free_start(kx_runner *r, double t0, kx_pose *p0, kx_pose *ph, double *a0,
                      char *err, size_t errsz)
{
    const kx_script *s = r->s;
    const kx_model *m = r->m;
    kx_motion_sample c;
    kx_motion_eval(r->mo, t0, &c);
    double th = s->initial_given ? s->initial_knee : c.theta;
    double w = s->initial_given ? s->initial_knee_vel : c.theta_d;
    double tau = 0.0, psi0[3], ankle0 = 0.0;
    kx_thigh_eval(&r->thigh, &c, psi0, &ankle0);
    const double *pp = r->thigh.curve ? psi0 : NULL;
    if (kx_patient_active(&s->ptq.spec)) {
        kx_patient_spec ps;
        kx_patient_torque tm;
        patient_spec(r, &ps);
        if (pp) {
            ps.hip = psi0[0]; ps.hip_d = psi0[1]; ps.hip_dd = psi0[2]; ps.ankle = ankle0;
        }
        kx_patient_eval(&ps, t0, c.theta, c.theta_d, c.theta_dd, 0.0, th, w, 0.0, &tm, NULL);
        tau = tm.total;
    }
    kx_ctl_sched_eval(&r->sched, t0, &r->now);
    r->gains.K = r->now.K; r->gains.D = r->now.D; r->gains.comp = r->now.comp;
    r->gains.ff = r->now.ff;
    kx_imp_ref cr = { c.theta, c.theta_d, c.theta_dd };
    double f = law_force(r, &cr, th, w, pp, NULL);
    if (kx_fwd_accel_frame(&r->fwd, th, w, tau, f, pp, a0) != 0) {
        snprintf(err, errsz, "the initial knee %.3f deg is outside the forward table",
                 th / KX_DEG);
        return -1;
    }
    if (kx_kin_solve_knee(m, th, NULL, p0, err, errsz) != 0 ||
        kx_kin_rates_knee(m, p0, w, *a0, err, errsz) != 0)
        return -1;
    *ph = *p0;
    if (kx_kin_rates_knee(m, ph, w - 0.5 * *a0 * r->dt, *a0, err, errsz) != 0)
        return -1;
    memcpy(r->cmd_q, p0->q, sizeof r->cmd_q);
    r->fwd_th = th;
    r->fwd_w = w;
    r->vh_prev = w - 1.5 * *a0 * r->dt;
    return 0;
}

int kx_runner_create(const kx_model *m, const kx_script *s,
                     const kx_gait_curve *c, kx_motion *mo, double rate_hz,
                     const kx_run_sink *sink, kx_runner **out,
                     char *err, size_t errsz)
{
    *out = NULL;
    double dt = m->solver.dt;
    double spsd = 1.0 / (rate_hz * dt);
    long sps = lround(spsd);
    if (!(rate_hz > 0) || sps < 1 || fabs(spsd - (double)sps) > 1e-6) {
        snprintf(err, errsz, "log rate %g Hz is not a whole fraction of the physics "
                 "rate %g Hz (time step %g s)", rate_hz, 1.0 / dt, dt);
        return -1;
    }
    kx_runner *r = calloc(1, sizeof *r);
    if (!r) { snprintf(err, errsz, "out of memory"); return -1; }
    r->m = m; r->s = s; r->c = c; r->mo = mo; r->sink = *sink;
    r->dt = dt;
    r->steps_per_sample = sps;
    r->nphase = s->nphases;
    r->phase = calloc((size_t)(s->nphases > 0 ? s->nphases : 1), sizeof *r->phase);
    if (!r->phase) { free(r); snprintf(err, errsz, "out of memory"); return -1; }
    summary_init(&r->total);
    for (int i = 0; i < r->nphase; i++) summary_init(&r->phase[i]);
    r->last_phase = -1;
    r->status = KX_RUN_RUNNING;
    r->state = ST_RUNNING;
    if (kx_ctl_sched_init(&r->sched, s) != 0) {
        free(r->phase);
        free(r);
        snprintf(err, errsz, "out of memory");
        return -1;
    }
    for (int i = 0; i < s->nphases; i++)
        if (s->phases[i].ctl.mode != KX_MODE_POSITION) r->ia = 1;
    r->thigh = s->ptq.thigh;   /* (free_start needs it) */
    r->free_on = s->nphases > 0 && s->phases[0].ctl.mode != KX_MODE_POSITION;
    kx_rundrive_init(&r->drv, m);
    /* a force mode starts released at t = 0: no pre-roll */
    r->k = r->free_on ? 0 : -(long)m->solver.preroll_steps;

    /* Start pose at t_start and velocities at t_start - dt/2. */
    double t0 = (double)r->k * dt;
    kx_pose p0, ph;
    kx_motion_sample ms;
    char msg[400];
    memcpy(r->cmd_q, m->ref_pose, sizeof r->cmd_q);
    kx_motion_eval(mo, t0, &ms);
    if (kx_kin_solve_knee(m, ms.theta, NULL, &p0, msg, sizeof msg) != 0) {
        snprintf(err, errsz, "start pose: %s", msg);
        kx_runner_destroy(r);
        return -1;
    }
    memcpy(r->cmd_q, p0.q, sizeof r->cmd_q);
    double qh[KX_NQ];
    memcpy(qh, p0.q, sizeof qh);
    if (command_pose(r, t0 - 0.5 * dt, qh, &ph, &ms, msg, sizeof msg) != 0 ||
        command_pose(r, t0, r->cmd_q, &p0, &ms, msg, sizeof msg) != 0) {
        snprintf(err, errsz, "start pose: %s", msg);
        kx_runner_destroy(r);
        return -1;
    }
    r->s1_n = p0.q[KX_Q_S1];
    double a0 = 0.0;
    r->vh_prev = -ph.qd[KX_Q_PHI7];
    if (r->ia && tables_build(r, msg, sizeof msg) != 0) {
        snprintf(err, errsz, "control %s: %s", kx_ctl_mode_name(s->phases[0].ctl.mode), msg);
        kx_runner_destroy(r);
        return -1;
    }
    if (r->free_on && free_start(r, t0, &p0, &ph, &a0, msg, sizeof msg) != 0) {
        snprintf(err, errsz, "control %s: %s", kx_ctl_mode_name(s->phases[0].ctl.mode), msg);
        kx_runner_destroy(r);
        return -1;
    }
    if (kx_sim_create(m, t0, &p0, &ph, &r->sim, msg, sizeof msg) != 0) {
        snprintf(err, errsz, "Bullet: %s", msg);
        kx_runner_destroy(r);
        return -1;
    }
    kx_sim_set_force_limit(r->sim, s->limits.force_max);
    r->hip = s->ptq.hip;
    r->thigh = s->ptq.thigh;
    r->psi[0] = r->hip;
    if (r->thigh.curve && !r->thigh.hip) {
        snprintf(err, errsz, "thigh motion curve: the hip curve is not loaded "
                 "(kx_script_load_thigh)");
        kx_runner_destroy(r);
        return -1;
    }
    if (r->hip != 0.0) kx_sim_set_hip(r->sim, r->hip);
    if (kx_patient_active(&s->ptq.spec)) {
        kx_patient_spec ps;
        patient_spec(r, &ps);
        if (kx_patient_run_init(&r->pat, &ps, dt) != 0) {
            snprintf(err, errsz, "out of memory");
            kx_runner_destroy(r);
            return -1;
        }
        r->pat_on = 1;
        if (r->free_on) {
            /* the measured rate at t_n is extrapolated from the half steps:
            ** the released motion's rate at -3dt/2 */
            r->pat.vhalf_prev = r->fwd_w - 1.5 * a0 * dt;
            r->pat.have_prev = 1;
        }
    }
    if (r->ia && kx_patient_delay_init(&r->fdel, r->pat_on ? r->pat.nd : 0) != 0) {
        snprintf(err, errsz, "out of memory");
        kx_runner_destroy(r);
        return -1;
    }
    if (r->free_on) kx_sim_set_free(r->sim, 1);
    if (kx_drive_self_locking(&m->drive))
        for (int i = 0; i < s->nphases; i++) {
            int md = s->phases[i].ctl.mode;
            if (md == KX_MODE_IMPEDANCE || md == KX_MODE_TRANSPARENT) {
                /* the patient could not move the knee against the screw */
                snprintf(err, errsz, "%s: control %s needs a back-drivable drive; the "
                         "drive's screw is self-locking", s->phases[i].where,
                         kx_ctl_mode_name(md));
                kx_runner_destroy(r);
                return -1;
            }
        }
    if (r->free_on && kx_drive_self_locking(&m->drive)) {
        /* a self-locking screw cannot be back-driven: `free` holds */
        r->hold = 1;
        r->hold_s1 = p0.q[KX_Q_S1];
        r->drv.locked = 1;
        kx_sim_set_free(r->sim, 0);
    }
    memcpy(r->ref_q, p0.q, sizeof r->ref_q);
    r->ref_have = 1;
    *out = r;
    return 0;
}

/* A sink's failure: its status is the run's failure (a value that is no
** status counts as I/O, the log's); returns -1. */
static int sink_failed(kx_runner *r, int rc)
{
    r->failure = rc == KX_BAD_INPUT || rc == KX_IO || rc == KX_INTERNAL ? rc : KX_IO;
    return -1;
}

/* Logs the knee excursion in progress, ending at t. */
static int excursion_end(kx_runner *r, double t, char *err, size_t errsz)
{
    char detail[300];
    r->exc_on = 0;
    snprintf(detail, sizeof detail, "measured knee %.2f deg from the command (knee %.2f deg, "
             "command %.2f deg) at %.4f s with |F| at the %.1f N limit; from %.4f s to %.4f s "
             "(threshold %.1f deg)", r->exc_peak / KX_DEG, r->exc_peak_knee / KX_DEG,
             r->exc_peak_cmd / KX_DEG, r->exc_peak_t, r->s->limits.force_max, r->exc_t0, t,
             KX_RUN_EXCURSION_DEG);
    int rc = r->sink.event
           ? r->sink.event(r->sink.ud, t, "knee_excursion", r->exc_phase, detail, err, errsz)
           : KX_OK;
    return rc != KX_OK ? sink_failed(r, rc) : 0;
}

/* The excursion monitor for the step at t (see kx_runner.h). */
static int excursion_step(kx_runner *r, double t, int ph, int saturated, double knee,
                          double cmd, char *err, size_t errsz)
{
    double e = fabs(knee - cmd), thr = KX_RUN_EXCURSION_DEG * KX_DEG;
    if (!r->exc_on) {
        if (saturated && e > thr) {
            r->exc_on = 1;
            r->exc_phase = ph;
            r->exc_t0 = t;
            r->exc_peak = -1;
        } else {
            return 0;
        }
    } else if (!saturated || e < 0.5 * thr) {
        return excursion_end(r, t, err, errsz);
    }
    if (e > r->exc_peak) {
        r->exc_peak = e;
        r->exc_peak_t = t;
        r->exc_peak_knee = knee;
        r->exc_peak_cmd = cmd;
    }
    return 0;
}

static int emit_events_until(kx_runner *r, double t, char *err, size_t errsz)
{
    int n;
    const kx_motion_event *ev = kx_motion_events(r->mo, &n);
    while (r->ev_emitted < n && ev[r->ev_emitted].t <= t + 1e-9) {
        const kx_motion_event *e = &ev[r->ev_emitted++];
        /* end and stop are logged by the runner itself, control events by
        ** whoever applied the control (with the command's text). */
        if (e->kind == KX_MOTION_EV_END || e->kind == KX_MOTION_EV_STOP ||
            e->kind == KX_MOTION_EV_CONTROL) continue;
        int rc = r->sink.event
               ? r->sink.event(r->sink.ud, e->t, kx_motion_event_kind_name(e->kind), e->phase,
                               e->detail, err, errsz)
               : KX_OK;
        if (rc != KX_OK) return sink_failed(r, rc);
    }
    return 0;
}

/* Starts a controlled stop.  Returns 0, or -1 with err (r->failure is the
** sink's status when the sink failed; the motion's refusal to plan the stop
** leaves it: internal). */
static int begin_stop(kx_runner *r, double t_event, double t_stop,
                      const char *kind, const char *cause, int phase,
                      char *err, size_t errsz)
{
    char msg[300];
    if (r->thigh.curve) {
        /* the thigh stops with the knee, from its own state at t_stop */
        kx_motion_sample at;
        kx_motion_eval(r->mo, t_stop, &at);
        kx_thigh_stop(&r->thigh, &at, t_stop, KX_RUN_STOP_S);
    }
    if (kx_motion_stop(r->mo, t_stop, KX_RUN_STOP_S, msg, sizeof msg) != 0) {
        snprintf(err, errsz, "controlled stop: %s", msg);
        return -1;
    }
    r->state = ST_STOPPING;
    r->t_stop = t_event;
    r->t_hold_end = t_stop + KX_RUN_STOP_S + KX_RUN_HOLD_S;
    snprintf(r->cause, sizeof r->cause, "%s", cause);
    int rc = r->sink.event ? r->sink.event(r->sink.ud, t_event, kind, phase, cause, err, errsz)
                           : KX_OK;
    return rc != KX_OK ? sink_failed(r, rc) : 0;
}

int kx_runner_request_stop(kx_runner *r, const char *cause, char *err, size_t errsz)
{
    if (r->state != ST_RUNNING || r->status != KX_RUN_RUNNING) {
        snprintf(err, errsz, "already stopping");
        return -1;
    }
    /* Honoured at once: in the pre-roll (before t = 0) the stop starts at
    ** the session's start, from rest. */
    double t = (double)r->k * r->dt;
    double t_event = t < 0 ? 0 : t, t_stop = t < 0 ? 0 : t + r->dt;
    int rc = begin_stop(r, t_event, t_stop, "control", cause,
                        r->last_phase < 0 ? 0 : r->last_phase, err, errsz);
    if (rc != 0) r->failure = KX_OK;   /* the run goes on: a refused stop is not its failure */
    if (rc == 0) {
        r->cause[0] = 0;            /* a requested stop is not a safety stop */
        r->operator_stop = 1;
        snprintf(r->op_command, sizeof r->op_command, "%s", cause);
    }
    return rc;
}

/*
** Interaction control at t_n (from t = 0, while running): the gains of the
** schedule; a switch into a force mode starts the forward reference from
** Bullet's state and frees the joint; a switch into position starts the
** command from the measured state (an offset fading over the phase's ramp,
** at least the stop's time) and the servo from the measured stroke.
*/
static int interact_step(kx_runner *r, double t, char *err, size_t errsz)
{
    if (r->state != ST_RUNNING || t < -1e-12) return 0;
    kx_ctl_sched_eval(&r->sched, t, &r->now);
    r->gains.K = r->now.K;
    r->gains.D = r->now.D;
    r->gains.comp = r->now.comp;
    r->gains.ff = r->now.ff;
    if (r->now.force == r->free_on || r->hold) return 0;
    double th, vh;
    kx_sim_knee_now(r->sim, &th, &vh);
    double w = 1.5 * vh - 0.5 * r->vh_prev;
    if (r->now.force) {
        r->fwd_th = th;
        r->fwd_w = w;
        r->free_on = 1;
        r->off_on = 0;
        if (kx_drive_self_locking(&r->m->drive)) {
            /* free on a self-locking screw: it holds (as at the start) */
            kx_pose ph;
            if (kx_kin_solve_knee(r->m, th, r->cmd_q, &ph, err, errsz) != 0) return -1;
            r->hold = 1;
            r->hold_s1 = ph.q[KX_Q_S1];
            r->drv.locked = 1;
            return 0;
        }
        kx_sim_set_free(r->sim, 1);
        return 0;
    }
    kx_motion_sample c;
    kx_pose p;
    kx_motion_eval(r->mo, t, &c);
    double tau = r->sched.tau[r->now.phase];
    r->off_on = 1;
    r->off_t0 = t;
    r->off_tau = tau > KX_RUN_STOP_S ? tau : KX_RUN_STOP_S;
    r->off_e = th - c.theta;
    r->off_ed = w - c.theta_d;
    r->next_have = 0;            /* the cached command of t_n had no offset */
    r->free_on = 0;
    kx_sim_set_free(r->sim, 0);
    if (kx_kin_solve_knee(r->m, th, r->cmd_q, &p, err, errsz) != 0) return -1;
    r->s1_n = p.q[KX_Q_S1];
    memcpy(r->cmd_q, p.q, sizeof r->cmd_q);
    return 0;
}

int kx_runner_advance(kx_runner *r, double t_until, char *err, size_t errsz)
{
    if (r->status != KX_RUN_RUNNING) return r->status;
    const kx_limits *L = &r->s->limits;
    double dt = r->dt;
    char msg[400];
    for (;;) {
        double t = (double)r->k * dt, t1 = (double)(r->k + 1) * dt;
        double t_end = kx_motion_end_time(r->mo);
        if (r->state == ST_RUNNING && t > t_end + 1e-9) {
            r->status = KX_RUN_COMPLETE;
            break;
        }
        if (r->state != ST_RUNNING && t > r->t_hold_end + 1e-9) {
            r->status = KX_RUN_STOPPED;
            break;
        }
        if (t > t_until + 1e-9) return KX_RUN_RUNNING;
        if (r->interrupt && *r->interrupt) {
            r->status = KX_RUN_INTERRUPTED;
            break;
        }

        /* Interaction control: this step's mode and gains. */
        if (r->ia && interact_step(r, t, msg, sizeof msg) != 0) {
            snprintf(err, errsz, "t = %.4f s: %s", t, msg);
            r->status = KX_RUN_FAILED;
            return r->status;
        }

        /* The command at t_{n+1}. */
        kx_pose pc;
        kx_motion_sample mc, ms;
        double q1[KX_NQ];
        int have_ms = r->next_have && r->next_t == t;
        if (have_ms) ms = r->next_ms;
        unsigned long ms_rev = r->next_rev;
        memcpy(q1, r->cmd_q, sizeof q1);
        r->next_rev = kx_motion_revision(r->mo);
        command_eval(r, t1, &mc);
        r->next_ms = mc;
        r->next_t = t1;
        r->next_have = 1;
        double s1_next = r->s1_n;
        int reach = kx_kin_track_knee(r->m, mc.theta, q1, &pc, msg, sizeof msg);
        if (reach == 0) {
            s1_next = pc.q[KX_Q_S1];
            memcpy(r->cmd_q, pc.q, sizeof r->cmd_q);
        } else if (r->state == ST_RUNNING && t >= 0) {
            char cause[500];
            snprintf(cause, sizeof cause, "command out of reach: %s", msg);
            if (begin_stop(r, t, t1, "safety_stop", cause, mc.phase, err, errsz) != 0) {
                r->status = KX_RUN_FAILED;
                return r->status;
            }
        } else if (t < 0 || r->state == ST_RUNNING) {
            snprintf(err, errsz, "t = %.4f s: %s", t, msg);
            r->status = KX_RUN_FAILED;
            return r->status;
        }
        kx_sim_out so;
        if (r->pat_on || r->thigh.curve) {
            if (!have_ms || ms_rev != kx_motion_revision(r->mo)) {
                command_eval(r, t, &ms);     /* reused below, once per step */
                have_ms = 1;
                ms_rev = kx_motion_revision(r->mo);
            }
            patient_before_step(r, t, &ms);
        }
        double tgt = r->s1_n, tgt_v = (s1_next - r->s1_n) / dt;
        if (r->free_on && r->state != ST_RUNNING && !r->hold) {
            /* a stop in free: the drive brakes (at its force limit) to a
            ** position hold where the slide is */
            double thb, vhb;
            kx_pose pb;
            kx_sim_knee_now(r->sim, &thb, &vhb);
            r->hold_s1 = kx_kin_solve_knee(r->m, thb, r->ref_q, &pb, msg, sizeof msg) == 0
                         ? pb.q[KX_Q_S1] : r->s1_n;
            r->hold = 1;
            kx_sim_set_free(r->sim, 0);
        }
        if (r->hold) { tgt = r->hold_s1; tgt_v = 0.0; }
        double f_th = r->fwd_th, f_w = r->fwd_w, f_tau = 0.0, f_acc = 0.0, f_ask = 0.0;
        if (r->free_on && !r->hold) {
            /* the law on Bullet's state at t_n (its rate extrapolated from the
            ** half steps), then the forward reference over the step with the
            ** same law on ITS state */
            kx_motion_sample c0;
            double thb, vhb;
            int sat;
            kx_sim_knee_now(r->sim, &thb, &vhb);
            command_eval(r, t, &c0);
            r->t_step = t;
            r->cref[0].th = c0.theta; r->cref[0].thd = c0.theta_d; r->cref[0].thdd = c0.theta_dd;
            r->cref[1].th = mc.theta; r->cref[1].thd = mc.theta_d; r->cref[1].thdd = mc.theta_dd;
            double f_law = law_force(r, &r->cref[0], thb, 1.5 * vhb - 0.5 * r->vh_prev,
                                     r->thigh.curve ? r->psi : NULL, &sat);
            kx_sim_set_actuator_force(r->sim, f_law);
            f_ask = f_law;   /* the drive's limit is for this thrust's sign */
            r->fwd_extra = r->pat_on ? r->pat_m.voluntary + r->pat_m.resistance : 0.0;
            r->fwd_extra_d = r->fwd_extra_have ? (r->fwd_extra - r->fwd_extra_prev) / dt : 0.0;
            r->fwd_extra_prev = r->fwd_extra;
            r->fwd_extra_have = 1;
            kx_patient_delay_push(&r->fdel, f_w);
            r->fwd_vd = kx_patient_delay_get(&r->fdel, r->fdel.n);
            r->fwd_vd1 = r->fdel.n > 0 ? kx_patient_delay_get(&r->fdel, r->fdel.n - 1) : r->fwd_vd;
            fwd_drive(r, t, f_th, f_w, &f_tau, &r->fwd_f);
            r->fwd_law = law_force(r, &r->cref[0], f_th, f_w, r->thigh.curve ? r->psi : NULL,
                                   NULL);
            kx_fwd_accel_frame(&r->fwd, f_th, f_w, f_tau, r->fwd_f,
                               r->thigh.curve ? r->psi : NULL, &f_acc);
            for (int j = 0; j < KX_RUN_FWD_SUB; j++)
                if (kx_fwd_step_frame(&r->fwd, t + j * dt / KX_RUN_FWD_SUB, dt / KX_RUN_FWD_SUB,
                                      &r->fwd_th, &r->fwd_w, fwd_drive,
                                      r->thigh.curve ? frame_inside : NULL, r, msg,
                                      sizeof msg) != 0) {
                    snprintf(err, errsz, "t = %.4f s: %s", t, msg);
                    r->status = KX_RUN_FAILED;
                    return r->status;
                }
        }
        if (r->ia) {
            double thb, vhb;
            kx_sim_knee_now(r->sim, &thb, &vhb);
            r->vh_prev = vhb;
        }
        if (r->drv.on) kx_rundrive_before(&r->drv, r->sim, L->force_max, f_ask);
        if (kx_sim_step(r->sim, tgt, tgt_v, &so, msg,
                        sizeof msg) != 0) {
            snprintf(err, errsz, "t = %.4f s: Bullet: %s", t, msg);
            r->status = KX_RUN_FAILED;
            return r->status;
        }
        if (r->drv.on) kx_rundrive_after(&r->drv, &so, t, dt, t >= -1e-12);
        double s1_cmd_n = r->s1_n;
        r->s1_n = s1_next;
        r->k++;
        if (r->pat_on) kx_patient_run_measured(&r->pat, t, so.knee_vel);
        if (t < -1e-12) continue;   /* pre-roll: not logged */
        /* the forward reference's reflex sees Bullet's rates until it runs */
        if (r->ia && !(r->free_on && !r->hold)) kx_patient_delay_push(&r->fdel, so.knee_vel);

        if (!have_ms || ms_rev != kx_motion_revision(r->mo))
            command_eval(r, t, &ms);
        /* control free (no gains): the knee_cmd columns carry the forward
        ** reference; in transparent and impedance the command, with the
        ** ref_ columns at the forward reference's state */
        int as_free = r->free_on && r->gains.K == 0.0 && r->gains.D == 0.0 &&
                      r->gains.comp == 0.0 && r->gains.ff == 0.0;
        int fwd_ref = r->free_on && !as_free;
        if (as_free) {
            /* control free: the "command" columns carry the forward reference */
            ms.theta = f_th;
            ms.theta_d = f_w;
            ms.theta_dd = f_acc;
        }
        int ph = ms.phase;
        if (ph < 0) ph = 0;
        if (ph >= r->nphase) ph = r->nphase - 1;
        if (emit_events_until(r, t, err, errsz) != 0) {
            r->status = KX_RUN_FAILED;
            return r->status;
        }
        if (!isfinite(so.actuator_force) || !isfinite(so.knee) || so.loop_err_max > 1e-3) {
            snprintf(err, errsz, "t = %.4f s: the simulation diverged (force %g N, "
                     "loop gap %.3g mm)", t, so.actuator_force, so.loop_err_max * 1e3);
            r->status = KX_RUN_FAILED;
            return r->status;
        }

        /* Safety monitor. */
        if (r->state == ST_RUNNING) {
            char cause[300];
            cause[0] = 0;
            if (r->drv.on) {
                /* the drive's causes first (its effective force limit, the
                ** I^2 t rule, the winding), then the geometric ones */
                if (so.saturated) kx_rundrive_limit_cause(&r->drv, cause, sizeof cause);
                else kx_rundrive_check(&r->drv, cause, sizeof cause);
            } else if (so.saturated || fabs(so.actuator_force) >= L->force_max * (1 - 1e-9))
                snprintf(cause, sizeof cause, "force limit: |F| reached %.1f N",
                         L->force_max);
            if (cause[0]) {
            } else if (so.s1 < L->stroke_min || so.s1 > L->stroke_max)
                snprintf(cause, sizeof cause, "stroke end: S1 %.2f mm outside %.1f-%.1f mm",
                         so.s1 * 1e3, L->stroke_min * 1e3, L->stroke_max * 1e3);
            else if (so.knee < L->knee_min || so.knee > L->knee_max)
                snprintf(cause, sizeof cause, "knee range: %.2f deg outside %.1f..%.1f deg",
                         so.knee / KX_DEG, L->knee_min / KX_DEG, L->knee_max / KX_DEG);
            else if (fabs(so.knee_vel) > L->knee_vel_max)
                snprintf(cause, sizeof cause, "knee velocity: %.1f deg/s over %.1f deg/s",
                         so.knee_vel / KX_DEG, L->knee_vel_max / KX_DEG);
            if (cause[0] &&
                begin_stop(r, t, t1, "safety_stop", cause, ph, err, errsz) != 0) {
                /* the log's status if the log failed (begin_stop keeps it) */
                r->status = KX_RUN_FAILED;
                return r->status;
            }
        }
        if (excursion_step(r, t, ph, so.saturated ||
                           fabs(so.actuator_force) >= L->force_max * (1 - 1e-9),
                           so.knee, ms.theta, err, errsz) != 0) {
            r->status = KX_RUN_FAILED;
            return r->status;
        }
        int state = r->state;
        if (state == ST_STOPPING && t >= r->t_stop + KX_RUN_STOP_S + dt) {
            r->state = state = ST_HELD;
        }

        double power = so.actuator_force * so.s1_vel;
        double bmag = hypot(so.reaction[KX_J_B][0], so.reaction[KX_J_B][1]);
        double track = fabs(so.knee - ms.theta);
        summary_step(&r->total, t, dt, so.actuator_force, power, bmag, track, so.loop_err_max);
        summary_step(&r->phase[ph], t, dt, so.actuator_force, power, bmag, track,
                     so.loop_err_max);
        summary_stroke(&r->total, so.s1);   /* the run's range (run.json) only */
        r->last_phase = ph;
        if (r->free_on && !r->hold && state == ST_RUNNING) {
            /* the law's force on both sides (with a drive's rotor: the motor's
            ** thrust; the net force adds the rotor's inertia and the friction) */
            double fb = r->m->rotor_mass > 0.0 ? so.motor_force : so.actuator_force;
            summary_fwd(&r->total, so.knee - f_th, fb, r->fwd_law);
            summary_fwd(&r->phase[ph], so.knee - f_th, fb, r->fwd_law);
        }
        if (r->pat_on) {
            double pp = r->pat_m.total * so.knee_vel;
            summary_patient(&r->total, dt, r->pat_m.total, pp);
            summary_patient(&r->phase[ph], dt, r->pat_m.total, pp);
        }

        /* k was incremented: this sample is step k-1, logged on multiples */
        if (((r->k - 1) % r->steps_per_sample) == 0) {
            kx_run_sample smp;
            memset(&smp, 0, sizeof smp);
            smp.t = t;
            smp.phase = ph;
            smp.knee_cmd = ms.theta;
            smp.knee_cmd_vel = ms.theta_d;
            smp.knee_cmd_acc = ms.theta_dd;
            smp.gait_u = ms.u;
            smp.knee = so.knee;
            smp.knee_vel = so.knee_vel;
            smp.s1_cmd = s1_cmd_n;
            smp.s1 = so.s1;
            smp.s1_vel = so.s1_vel;
            smp.force = so.actuator_force;
            smp.power = power;
            smp.b[0] = so.reaction[KX_J_B][0];
            smp.b[1] = so.reaction[KX_J_B][1];
            smp.i[0] = so.pt[KX_PT_I][0];
            smp.i[1] = so.pt[KX_PT_I][1];
            smp.loop_err = so.loop_err_max;
            for (int j = 0; j < KX_NJOINT; j++) {
                smp.react[j][0] = so.reaction[j][0];
                smp.react[j][1] = so.reaction[j][1];
            }
            smp.state = state;
            smp.hip = r->psi[0];
            smp.hip_vel = r->psi[1];
            smp.hip_acc = r->psi[2];
            smp.patient_torque = r->pat_m.total;
            smp.passive_torque = r->pat_m.passive;
            smp.spastic_torque = r->pat_m.spastic;
            smp.voluntary_torque = r->pat_m.voluntary;
            smp.resistance_torque = r->pat_m.resistance;
            if (r->drv.on) {
                smp.drive_on = 1;
                smp.motor_current = r->drv.out.current;
                smp.motor_voltage = r->drv.out.voltage;
                smp.electrical_power = r->drv.out.p_el;
                smp.winding_temp = r->drv.st.t_w;
                smp.housing_temp = r->drv.st.t_h;
                smp.friction_force = -so.slide_force;
                smp.motor_thrust = so.motor_force;
            }
            kx_pose pr;
            kx_ref_out ro;
            kx_ref_load ld = { r->pat_on ? r->pat_c.total : 0.0, r->psi[0], r->psi[1],
                               r->psi[2] };
            if (r->free_on) ld.knee_torque = f_tau;   /* the forward state's torque */
            double rth = fwd_ref ? f_th : ms.theta, rthd = fwd_ref ? f_w : ms.theta_d;
            double rthdd = fwd_ref ? f_acc : ms.theta_dd;
            if (kx_ref_at_knee_load(r->m, rth, rthd, rthdd,
                                    r->ref_have ? r->ref_q : NULL, &ld, &pr, &ro, msg,
                                    sizeof msg) == 0) {
                /* the force is linear in the knee torque: dF/dtau = -1/(dS1/dtheta) */
                double part[KX_NPART] = { ro.actuator_force, 0, 0, 0, 0 };
                kx_pose pu = pr;
                if (r->pat_on && kx_kin_rates_knee(r->m, &pu, 1.0, 0.0, msg, sizeof msg) == 0 &&
                    pu.qd[KX_Q_S1] != 0.0) {
                    double c = -1.0 / pu.qd[KX_Q_S1];
                    part[KX_PART_PASSIVE] = c * r->pat_c.passive;
                    part[KX_PART_SPASTIC] = c * r->pat_c.spastic;
                    part[KX_PART_VOLUNTARY] = c * r->pat_c.voluntary;
                    part[KX_PART_RESISTANCE] = c * r->pat_c.resistance;
                    part[KX_PART_GRAVITY_INERTIA] = ro.actuator_force - c * r->pat_c.total;
                }
                smp.ref_patient_torque = ld.knee_torque;
                if (as_free) {
                    /* no actuator in the forward reference: the inverse solve at its
                    ** state gives 0 to ~1e-6 N (its consistency, test_fwd) */
                    smp.s1_cmd = pr.q[KX_Q_S1];
                    ro.actuator_force = ro.actuator_power = 0.0;
                }
                if (state == ST_RUNNING && !r->free_on) {
                    summary_parts(&r->total, t, ro.actuator_force, part);
                    summary_parts(&r->phase[ph], t, ro.actuator_force, part);
                }
                memcpy(r->ref_q, pr.q, sizeof r->ref_q);
                r->ref_have = 1;
                smp.ref_force = ro.actuator_force;
                smp.ref_power = ro.actuator_power;
                smp.ref_b[0] = ro.joint[KX_J_B][0];
                smp.ref_b[1] = ro.joint[KX_J_B][1];
                smp.ref_i[0] = pr.pt[KX_PT_I][0];
                smp.ref_i[1] = pr.pt[KX_PT_I][1];
                for (int j = 0; j < KX_NJOINT; j++) {
                    smp.ref_react[j][0] = ro.joint[j][0];
                    smp.ref_react[j][1] = ro.joint[j][1];
                }
            } else {
                kx_warning *w = &r->warn[KX_WARN_REF_SOLVE];
                if (w->count++ == 0) {
                    w->first_t = t;
                    snprintf(w->first, sizeof w->first, "%.199s", msg);
                }
                smp.ref_force = smp.ref_power = smp.ref_b[0] = smp.ref_b[1] = NAN;
                smp.ref_i[0] = smp.ref_i[1] = NAN;
                for (int j = 0; j < KX_NJOINT; j++) smp.ref_react[j][0] = smp.ref_react[j][1] = NAN;
            }
            if (state == ST_RUNNING) {
                double sim[KX_NVAL] = { smp.force, smp.b[0], smp.b[1], smp.i[0], smp.i[1] };
                double ref[KX_NVAL] = { smp.ref_force, smp.ref_b[0], smp.ref_b[1],
                                        smp.ref_i[0], smp.ref_i[1] };
                summary_val(&r->total, sim, ref);
                summary_val(&r->phase[ph], sim, ref);
            }
            int rc = r->sink.sample ? r->sink.sample(r->sink.ud, &smp, err, errsz) : KX_OK;
            if (rc != KX_OK) {
                sink_failed(r, rc);
                r->status = KX_RUN_FAILED;
                return r->status;
            }
        }
        if (r->sink.progress && t >= r->next_progress_t) {
            r->sink.progress(r->sink.ud, t, r->state == ST_RUNNING ? t_end : r->t_hold_end, ph);
            r->next_progress_t = t + 0.25;
        }
    }
    /* Finished.  A stop the operator asked for is a stop too (status
    ** stopped), told from a safety stop by its cause, "operator". */
    double t_fin = (double)(r->k - 1) * dt;
    r->fallbacks = kx_sim_fallbacks(r->sim);
    if (r->status == KX_RUN_COMPLETE && emit_events_until(r, t_fin + 1.0, err, errsz) != 0) {
        r->status = KX_RUN_FAILED;
        return r->status;
    }
    if (r->exc_on && excursion_end(r, t_fin, err, errsz) != 0) {
        r->status = KX_RUN_FAILED;
        return r->status;
    }
    summary_finish(&r->total);
    for (int i = 0; i < r->nphase; i++) summary_finish(&r->phase[i]);
    if (r->drv.on) kx_rundrive_finish(&r->drv);
    if (r->sink.event) {
        char detail[560];
        const char *why = r->cause[0] ? r->cause
                        : r->status == KX_RUN_STOPPED && r->operator_stop ? "operator" : "";
        snprintf(detail, sizeof detail, "%s%s%s", kx_run_status_name[r->status],
                 why[0] ? ": " : "", why);
        int rc = r->sink.event(r->sink.ud, t_fin, "end", r->last_phase < 0 ? 0 : r->last_phase,
                               detail, err, errsz);
        if (rc != KX_OK) {
            sink_failed(r, rc);
            r->status = KX_RUN_FAILED;
        }
    }
    if (r->sink.progress)
        r->sink.progress(r->sink.ud, t_fin, t_fin, r->last_phase < 0 ? 0 : r->last_phase);
    return r->status;
}

void kx_runner_set_interrupt(kx_runner *r, const volatile int *flag) { r->interrupt = flag; }
double kx_runner_time(const kx_runner *r) { return (double)r->k * r->dt; }
int kx_runner_status(const kx_runner *r) { return r->status; }
int kx_runner_failure(const kx_runner *r)
{
    if (r->status != KX_RUN_FAILED) return KX_OK;
    return r->failure != KX_OK ? r->failure : KX_INTERNAL;
}
const kx_rundrive *kx_runner_drive(const kx_runner *r) { return r->drv.on ? &r->drv : NULL; }
const char *kx_runner_stop_cause(const kx_runner *r, double *t_stop)
{
    if (t_stop) *t_stop = r->cause[0] ? r->t_stop : NAN;
    return r->cause;
}
int kx_runner_operator_stop(const kx_runner *r, double *t_stop, const char **command)
{
    if (t_stop) *t_stop = r->operator_stop ? r->t_stop : NAN;
    if (command) *command = r->operator_stop ? r->op_command : "";
    return r->operator_stop;
}
const kx_run_summary *kx_runner_total(const kx_runner *r) { return &r->total; }
const kx_run_summary *kx_runner_phase(const kx_runner *r, int i)
{
    return (i >= 0 && i < r->nphase) ? &r->phase[i] : NULL;
}
const kx_warning *kx_runner_warning(const kx_runner *r, int id)
{
    return id >= 0 && id < KX_NWARNING ? &r->warn[id] : NULL;
}

int kx_runner_fallbacks(const kx_runner *r) { return r->sim ? kx_sim_fallbacks(r->sim) : r->fallbacks; }
long kx_runner_steps(const kx_runner *r) { return r->sim ? kx_sim_steps(r->sim) : 0; }

int kx_runner_set_guidance(kx_runner *r, double g, char *err, size_t errsz)
{
    double t = (double)r->k * r->dt;
    return kx_ctl_sched_guidance(&r->sched, t < 0 ? 0 : t, g, err, errsz);
}

double kx_runner_guidance(const kx_runner *r, int *mode)
{
    kx_ctl_now now;
    double t = (double)r->k * r->dt;
    kx_ctl_sched_eval(&r->sched, t < 0 ? 0 : t, &now);
    if (mode) *mode = now.mode;
    return now.force ? now.guidance : 1.0;
}

void kx_runner_destroy(kx_runner *r)
{
    if (!r) return;
    if (r->sim) kx_sim_destroy(r->sim);
    if (r->pat_on) kx_patient_run_free(&r->pat);
    kx_fwd_free(&r->fwd);
    kx_fwd_free(&r->dev);
    kx_patient_delay_free(&r->fdel);
    kx_ctl_sched_free(&r->sched);
    free(r->phase);
    free(r);
}
