/*
** kx_runner — the session runner: Bullet beside the reference, the safety
** monitor, samples and events to a sink.
*/
#include "kx_runner.h"
#include "kx_bullet.h"
#include "kx_kin.h"
#include "kx_ref.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEG (3.14159265358979323846 / 180.0)

const char *const kx_val_name[KX_NVAL] = {
    "actuator_force", "b_fx", "b_fy", "i_x", "i_y"
};
const char *const kx_run_status_name[] = { "running", "complete", "stopped", "failed",
                                           "interrupted" };

enum { ST_RUNNING, ST_STOPPING, ST_HELD };

struct kx_runner {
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
    int state;
    double t_stop, t_hold_end;
    char cause[520];
    int ev_emitted;
    kx_run_summary total;
    kx_run_summary *phase;
    int nphase;
    int last_phase;
    double next_progress_t;
    int fallbacks;
    const volatile int *interrupt;
};

static void summary_init(kx_run_summary *u)
{
    memset(u, 0, sizeof *u);
    u->t0 = NAN;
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
    r->k = -(long)m->solver.preroll_steps;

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
    if (kx_sim_create(m, t0, &p0, &ph, &r->sim, msg, sizeof msg) != 0) {
        snprintf(err, errsz, "Bullet: %s", msg);
        kx_runner_destroy(r);
        return -1;
    }
    kx_sim_set_force_limit(r->sim, s->limits.force_max);
    memcpy(r->ref_q, p0.q, sizeof r->ref_q);
    r->ref_have = 1;
    *out = r;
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
        if (r->sink.event &&
            r->sink.event(r->sink.ud, e->t, kx_motion_event_kind_name(e->kind),
                          e->phase, e->detail, err, errsz) != 0)
            return -1;
    }
    return 0;
}

static int begin_stop(kx_runner *r, double t_event, double t_stop,
                      const char *kind, const char *cause, int phase,
                      char *err, size_t errsz)
{
    char msg[300];
    if (kx_motion_stop(r->mo, t_stop, KX_RUN_STOP_S, msg, sizeof msg) != 0) {
        snprintf(err, errsz, "controlled stop: %s", msg);
        return -1;
    }
    r->state = ST_STOPPING;
    r->t_stop = t_event;
    r->t_hold_end = t_stop + KX_RUN_STOP_S + KX_RUN_HOLD_S;
    snprintf(r->cause, sizeof r->cause, "%s", cause);
    if (r->sink.event &&
        r->sink.event(r->sink.ud, t_event, kind, phase, cause, err, errsz) != 0)
        return -1;
    return 0;
}

int kx_runner_request_stop(kx_runner *r, const char *cause, char *err, size_t errsz)
{
    if (r->state != ST_RUNNING || r->status != KX_RUN_RUNNING) {
        snprintf(err, errsz, "already stopping");
        return -1;
    }
    double t = (double)r->k * r->dt;
    int rc = begin_stop(r, t, t + r->dt, "control", cause,
                        r->last_phase < 0 ? 0 : r->last_phase, err, errsz);
    if (rc == 0) r->cause[0] = 0;   /* a requested stop is not a safety stop */
    return rc;
}

int kx_runner_advance(kx_runner *r, double t_until, int *io_failure,
                      char *err, size_t errsz)
{
    if (io_failure) *io_failure = 0;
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

        /* The command at t_{n+1}. */
        kx_pose pc;
        kx_motion_sample mc;
        double q1[KX_NQ];
        memcpy(q1, r->cmd_q, sizeof q1);
        kx_motion_eval(r->mo, t1, &mc);
        double s1_next = r->s1_n;
        int reach = kx_kin_solve_knee(r->m, mc.theta, q1, &pc, msg, sizeof msg);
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
        if (kx_sim_step(r->sim, r->s1_n, (s1_next - r->s1_n) / dt, &so, msg,
                        sizeof msg) != 0) {
            snprintf(err, errsz, "t = %.4f s: Bullet: %s", t, msg);
            r->status = KX_RUN_FAILED;
            return r->status;
        }
        double s1_cmd_n = r->s1_n;
        r->s1_n = s1_next;
        r->k++;
        if (t < -1e-12) continue;   /* pre-roll: not logged */

        kx_motion_sample ms;
        kx_motion_eval(r->mo, t, &ms);
        int ph = ms.phase;
        if (ph < 0) ph = 0;
        if (ph >= r->nphase) ph = r->nphase - 1;
        if (emit_events_until(r, t, err, errsz) != 0) {
            if (io_failure) *io_failure = 1;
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
            if (so.saturated || fabs(so.actuator_force) >= L->force_max * (1 - 1e-9))
                snprintf(cause, sizeof cause, "force limit: |F| reached %.1f N",
                         L->force_max);
            else if (so.s1 < L->stroke_min || so.s1 > L->stroke_max)
                snprintf(cause, sizeof cause, "stroke end: S1 %.2f mm outside %.1f-%.1f mm",
                         so.s1 * 1e3, L->stroke_min * 1e3, L->stroke_max * 1e3);
            else if (so.knee < L->knee_min || so.knee > L->knee_max)
                snprintf(cause, sizeof cause, "knee range: %.2f deg outside %.1f..%.1f deg",
                         so.knee / DEG, L->knee_min / DEG, L->knee_max / DEG);
            else if (fabs(so.knee_vel) > L->knee_vel_max)
                snprintf(cause, sizeof cause, "knee velocity: %.1f deg/s over %.1f deg/s",
                         so.knee_vel / DEG, L->knee_vel_max / DEG);
            if (cause[0] &&
                begin_stop(r, t, t1, "safety_stop", cause, ph, err, errsz) != 0) {
                if (io_failure) *io_failure = 1;
                r->status = KX_RUN_FAILED;
                return r->status;
            }
        }
        int state = r->state;
        if (state == ST_STOPPING && t >= r->t_stop + KX_RUN_STOP_S + dt) {
            r->state = state = ST_HELD;
        }

        double power = so.actuator_force * so.s1_vel;
        double bmag = hypot(so.reaction[KX_SIM_J_B][0], so.reaction[KX_SIM_J_B][1]);
        double track = fabs(so.knee - ms.theta);
        summary_step(&r->total, t, dt, so.actuator_force, power, bmag, track, so.loop_err_max);
        summary_step(&r->phase[ph], t, dt, so.actuator_force, power, bmag, track,
                     so.loop_err_max);
        r->last_phase = ph;

        /* k was incremented: this sample is step k-1, logged on multiples */
        if (((r->k - 1) % r->steps_per_sample) == 0) {
            kx_run_sample smp;
            memset(&smp, 0, sizeof smp);
            smp.t = t;
            smp.phase = ph;
            smp.knee_cmd = ms.theta;
            smp.knee_cmd_vel = ms.theta_d;
            smp.knee_cmd_acc = ms.theta_dd;
            smp.knee = so.knee;
            smp.knee_vel = so.knee_vel;
            smp.s1_cmd = s1_cmd_n;
            smp.s1 = so.s1;
            smp.s1_vel = so.s1_vel;
            smp.force = so.actuator_force;
            smp.power = power;
            smp.b[0] = so.reaction[KX_SIM_J_B][0];
            smp.b[1] = so.reaction[KX_SIM_J_B][1];
            smp.i[0] = so.pt[KX_PT_I][0];
            smp.i[1] = so.pt[KX_PT_I][1];
            smp.loop_err = so.loop_err_max;
            for (int j = 0; j < KX_SIM_NJOINT && j < 9; j++) {
                smp.react[j][0] = so.reaction[j][0];
                smp.react[j][1] = so.reaction[j][1];
            }
            smp.state = state;
            kx_pose pr;
            kx_ref_out ro;
            if (kx_ref_at_knee(r->m, ms.theta, ms.theta_d, ms.theta_dd,
                               r->ref_have ? r->ref_q : NULL, &pr, &ro, msg,
                               sizeof msg) == 0) {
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
            if (r->sink.sample && r->sink.sample(r->sink.ud, &smp, err, errsz) != 0) {
                if (io_failure) *io_failure = 1;
                r->status = KX_RUN_FAILED;
                return r->status;
            }
        }
        if (r->sink.progress && t >= r->next_progress_t) {
            r->sink.progress(r->sink.ud, t, r->state == ST_RUNNING ? t_end : r->t_hold_end, ph);
            r->next_progress_t = t + 0.25;
        }
    }
    /* Finished.  A stop the operator asked for (no safety cause) ends a
    ** complete run. */
    if (r->status == KX_RUN_STOPPED && !r->cause[0]) r->status = KX_RUN_COMPLETE;
    double t_fin = (double)(r->k - 1) * dt;
    r->fallbacks = kx_sim_fallbacks(r->sim);
    if (r->status == KX_RUN_COMPLETE && emit_events_until(r, t_fin + 1.0, err, errsz) != 0) {
        if (io_failure) *io_failure = 1;
        r->status = KX_RUN_FAILED;
        return r->status;
    }
    summary_finish(&r->total);
    for (int i = 0; i < r->nphase; i++) summary_finish(&r->phase[i]);
    if (r->sink.event) {
        char detail[560];
        snprintf(detail, sizeof detail, "%s%s%s", kx_run_status_name[r->status],
                 r->cause[0] ? ": " : "", r->cause);
        if (r->sink.event(r->sink.ud, t_fin, "end",
                          r->last_phase < 0 ? 0 : r->last_phase, detail, err, errsz) != 0) {
            if (io_failure) *io_failure = 1;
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
const char *kx_runner_stop_cause(const kx_runner *r, double *t_stop)
{
    if (t_stop) *t_stop = r->cause[0] ? r->t_stop : NAN;
    return r->cause;
}
const kx_run_summary *kx_runner_total(const kx_runner *r) { return &r->total; }
const kx_run_summary *kx_runner_phase(const kx_runner *r, int i)
{
    return (i >= 0 && i < r->nphase) ? &r->phase[i] : NULL;
}
int kx_runner_fallbacks(const kx_runner *r) { return r->sim ? kx_sim_fallbacks(r->sim) : r->fallbacks; }
long kx_runner_steps(const kx_runner *r) { return r->sim ? kx_sim_steps(r->sim) : 0; }

void kx_runner_destroy(kx_runner *r)
{
    if (!r) return;
    if (r->sim) kx_sim_destroy(r->sim);
    free(r->phase);
    free(r);
}
