/* The session runner: the paper's validation (Bullet vs reference) with and
** without the limb load, a safety stop with the knee yielding, the log's
** samples, motion continuity as simulated. */
#include "kx_test.h"
#include "kx_base.h"
#include "kx_runner.h"
#include "kx_session.h"
#include "kx_script.h"
#include "kx_model_file.h"

#include <stdlib.h>
#include <string.h>


typedef struct cap {
    long n;
    double t_prev;
    int monotone;
    int events, safety, end;
    int excursions;             /* knee_excursion events */
    double exc_t, exc_deg;      /* the last one's time and size (from its detail) */
    double max_sat_err;         /* max |knee - cmd| over samples with |F| at 1200 N */
    double max_state_force;     /* |F| after the stop */
    double knee_at_stop, knee_min_after;
    int stopped_seen;
    double last_hip_vel, hip_vel_max;  /* issue 12: the thigh at the end, while running */
    long fail_at;               /* > 0: the sample sink returns fail_rc at this sample */
    int fail_rc;
    long ref_nan, ref_nan_before; /* samples with a NaN reference force (all; before t_mark) */
    double t_mark;
} cap;

static int on_sample(void *ud, const kx_run_sample *s, char *err, size_t errsz)
{
    cap *c = ud;
    if (c->n > 0 && !(s->t > c->t_prev)) c->monotone = 0;
    c->t_prev = s->t;
    c->n++;
    if (c->fail_at > 0 && c->n == c->fail_at) {
        snprintf(err, errsz, "the sink refused sample %ld", c->n);
        return c->fail_rc;
    }
    c->last_hip_vel = s->hip_vel;
    if (isnan(s->ref_force)) {
        c->ref_nan++;
        if (s->t < c->t_mark) c->ref_nan_before++;
    }
    if (fabs(fabs(s->force) - 1200.0) < 1e-6 && fabs(s->knee - s->knee_cmd) > c->max_sat_err)
        c->max_sat_err = fabs(s->knee - s->knee_cmd);
    if (fabs(s->hip_vel) > c->hip_vel_max) c->hip_vel_max = fabs(s->hip_vel);
    if (s->state == 2) {
        if (!c->stopped_seen) { c->stopped_seen = 1; c->knee_at_stop = s->knee; c->knee_min_after = s->knee; }
        if (s->knee < c->knee_min_after) c->knee_min_after = s->knee;
        if (fabs(s->force) > c->max_state_force) c->max_state_force = fabs(s->force);
    }
    return 0;
}

static int on_event(void *ud, double t, const char *kind, int phase,
                    const char *detail, char *err, size_t errsz)
{
    (void)t; (void)phase; (void)detail; (void)err; (void)errsz;
    cap *c = ud;
    c->events++;
    if (!strcmp(kind, "knee_excursion")) {
        c->excursions++;
        c->exc_t = t;
        c->exc_deg = strtod(detail + strlen("measured knee "), NULL);
        CHECK(strncmp(detail, "measured knee ", 14) == 0);
    }
    if (!strcmp(kind, "safety_stop")) c->safety++;
    if (!strcmp(kind, "end")) c->end++;
    return 0;
}

static int run_buffer(const char *yaml, kx_session *s, cap *c, kx_runner **rout)
{
    char err[1024];
    memset(s, 0, sizeof *s);
    long fail_at = c->fail_at;
    int fail_rc = c->fail_rc;
    memset(c, 0, sizeof *c);
    c->fail_at = fail_at;
    c->fail_rc = fail_rc;
    c->monotone = 1;
    if (kx_session_begin(NULL, yaml, strlen(yaml), "test.yaml", s, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    if (kx_session_prepare(s, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    kx_run_sink sink = { on_sample, on_event, NULL, c };
    if (kx_runner_create(&s->model, &s->script, &s->curve, s->motion, 200, &sink, rout,
                         err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    int st = kx_runner_advance(*rout, INFINITY, err, sizeof err);
    if (st == KX_RUN_FAILED) fprintf(stderr, "run failed: %s\n", err);
    return st;
}

static void paper_case(int limb)
{
    char yaml[512];
    snprintf(yaml, sizeof yaml,
             "session: paper\nsteady: true\n"
             "patient: {height_m: 1.70, mass_kg: 72, limb_load: %s}\n"
             "phases:\n  - {name: cycle, cycles: 1, cycle_s: 2.8}\n",
             limb ? "true" : "false");
    kx_session s;
    cap c;
    memset(&c, 0, sizeof c);
    kx_runner *r = NULL;
    memset(&c, 0, sizeof c);
    int st = run_buffer(yaml, &s, &c, &r);
    CHECK(st == KX_RUN_COMPLETE);
    if (r) {
        CHECK(kx_runner_failure(r) == KX_OK);     /* a run that did not fail */
        const kx_run_summary *u = kx_runner_total(r);
        printf("paper case%s:", limb ? " with limb load" : "");
        for (int j = 0; j < KX_NVAL; j++) {
            printf(" %s %.2e %%", kx_val_name[j], u->val_err_pct[j]);
            CHECK(u->val_err_pct[j] <= 0.1);
        }
        printf("; loop %.2e mm; tracking %.2e deg; fallbacks %d\n",
               u->max_loop_err * 1e3, u->max_track_err / KX_DEG, kx_runner_fallbacks(r));
        CHECK(u->max_loop_err <= 1e-6);           /* 0.001 mm */
        CHECK(u->max_track_err <= 0.05 * KX_DEG);
        CHECK(kx_runner_fallbacks(r) == 0);       /* the MLCP never fell back to PGS */
        CHECK(c.n == 561);                        /* 0 .. 2.8 s at 200 Hz */
        CHECK(c.monotone);
        CHECK(c.safety == 0 && c.end == 1);
        CHECK(c.excursions == 0);
        CHECK(u->val_n == 561);
        CHECK(u->peak_force > 1.0);
    }
    kx_runner_destroy(r);
    kx_session_free(&s);
}

/* Issue 12: the paper's cycle with the limb load and patient torques;
** Bullet (passive and spastic on its own knee) against the reference (all on
** the command), the same limits as the paper's rows. */
static void patient_case(const char *label, const char *patient_extra, const char *thigh,
                         const char *knee)
{
    char yaml[1024];
    snprintf(yaml, sizeof yaml,
             "session: patient\nsteady: true\n"
             "patient: {height_m: 1.70, mass_kg: 72, limb_load: true%s%s}\n%s"
             "phases:\n  - {name: cycle, cycles: 1, cycle_s: 2.8%s}\n",
             patient_extra[0] ? ", " : "", patient_extra, thigh, knee);
    kx_session s;
    cap c;
    memset(&c, 0, sizeof c);
    kx_runner *r = NULL;
    memset(&c, 0, sizeof c);
    int st = run_buffer(yaml, &s, &c, &r);
    CHECK(st == KX_RUN_COMPLETE);
    if (r) {
        CHECK(kx_runner_failure(r) == KX_OK);     /* a run that did not fail */
        const kx_run_summary *u = kx_runner_total(r);
        printf("patient %-12s:", label);
        for (int j = 0; j < KX_NVAL; j++) {
            printf(" %s %.2e %%", kx_val_name[j], u->val_err_pct[j]);
            CHECK(u->val_err_pct[j] <= 0.1);
        }
        printf("; loop %.2e mm; tracking %.2e deg; peak patient torque %.2f N m; "
               "peak force %.1f N\n", u->max_loop_err * 1e3, u->max_track_err / KX_DEG,
               u->peak_patient_torque, u->peak_force);
        CHECK(u->max_loop_err <= 1e-6);
        CHECK(u->max_track_err <= 0.05 * KX_DEG);
        if (patient_extra[0]) CHECK(u->peak_patient_torque > 0.5);  /* really there */
        CHECK(u->val_n == 561);
    }
    kx_runner_destroy(r);
    kx_session_free(&s);
}

static void safety_stop(void)
{
    /* A force limit that a heavy patient's slow high-range walk passes. */
    const char *yaml =
        "session: trip\n"
        "patient: {height_m: 1.85, mass_kg: 120, limb_load: true}\n"
        "device: {max_force_N: 1200}\n"
        "phases:\n  - {name: high, duration_s: 20, cycle_s: 5.0, knee_deg: [0, 85]}\n";
    kx_session s;
    cap c;
    memset(&c, 0, sizeof c);
    kx_runner *r = NULL;
    int st = run_buffer(yaml, &s, &c, &r);
    CHECK(st == KX_RUN_STOPPED);
    if (r) {
        double ts;
        const char *cause = kx_runner_stop_cause(r, &ts);
        CHECK(strstr(cause, "force limit") != NULL);
        CHECK(ts > 2.0 && ts < 20.0);
        CHECK(c.safety == 1);
        /* The motor stays at its limit and the knee yields (extends under
        ** the limb's weight) while the command holds. */
        CHECK(c.stopped_seen);
        CHECK(fabs(c.max_state_force - 1200.0) < 1e-6);
        CHECK(c.knee_min_after < c.knee_at_stop - 1.0 * KX_DEG);
        /* The knee's yield at the force limit is one knee_excursion event,
        ** logged once (not per sample), its size the largest error seen at
        ** the limit in the samples. */
        CHECK(c.excursions == 1);
        CHECK(c.max_sat_err > KX_RUN_EXCURSION_DEG * KX_DEG);
        CHECK_NEAR(c.exc_deg, c.max_sat_err / KX_DEG, 0.2);
        CHECK(c.exc_t > ts && c.exc_t <= kx_runner_total(r)->t1 + 1e-9);
        printf("safety stop at %.4f s: knee excursion %.2f deg, logged at %.4f s\n", ts,
               c.exc_deg, c.exc_t);
        /* The run ends KX_RUN_STOP_S + KX_RUN_HOLD_S after the stop. */
        CHECK_NEAR(kx_runner_total(r)->t1, ts + KX_RUN_STOP_S + KX_RUN_HOLD_S, 0.02);
    }
    kx_runner_destroy(r);
    kx_session_free(&s);
}

/* Issue 12: the spastic patient's catch trips the force limit in the faster
** phase and stops inside the range; without the reflex it completes. */
static void spastic_stop(void)
{
    for (int gain = 10; gain >= 0; gain -= 10) {
        char yaml[1024];
        snprintf(yaml, sizeof yaml,
                 "session: spastic\n"
                 "patient: {height_m: 1.70, mass_kg: 72, limb_load: true,\n"
                 "  spasticity: {gain_Nm_s_rad: %d, threshold_deg_s: 60, delay_s: 0.04}}\n"
                 "device: {max_force_N: 1500}\n"
                 "phases:\n"
                 "  - {name: slow, duration_s: 12, cycle_s: 4.0, knee_deg: [0, 50], ramp_s: 2}\n"
                 "  - {name: faster, duration_s: 12, cycle_s: 2.4, knee_deg: [0, 60], ramp_s: 3}\n",
                 gain);
        kx_session s;
        cap c;
        memset(&c, 0, sizeof c);
        kx_runner *r = NULL;
        int st = run_buffer(yaml, &s, &c, &r);
        if (gain) {
            double ts;
            CHECK(st == KX_RUN_STOPPED);
            CHECK(r && strstr(kx_runner_stop_cause(r, &ts), "force limit") != NULL);
            CHECK(ts > 12.0);                                  /* in the faster phase */
            CHECK(r && kx_runner_phase(r, 0)->peak_force < 1500.0 * 0.5);
            CHECK(r && kx_runner_phase(r, 1)->peak_patient_torque > 5.0);
            /* stopped inside the phase's range */
            CHECK(c.stopped_seen && c.knee_min_after >= 0.0);
            printf("spastic catch: force stop at %.3f s, peak reflex %.2f N m\n", ts,
                   kx_runner_phase(r, 1)->peak_patient_torque);
        } else {
            CHECK(st == KX_RUN_COMPLETE);
        }
        kx_runner_destroy(r);
        kx_session_free(&s);
    }
}

/* Issue 12: a stop with the thigh moving stops the thigh as well. */
static void thigh_stop(void)
{
    const char *yaml =
        "session: thigh stop\n"
        "patient: {height_m: 1.70, mass_kg: 72, limb_load: true}\n"
        "thigh: {motion: curve}\n"
        "device: {max_force_N: 700}\n"
        "phases:\n  - {name: walk, duration_s: 20, cycle_s: 1.2, knee_deg: [0, 70], ramp_s: 2}\n";
    kx_session s;
    cap c;
    memset(&c, 0, sizeof c);
    kx_runner *r = NULL;
    int st = run_buffer(yaml, &s, &c, &r);
    CHECK(st == KX_RUN_STOPPED);
    CHECK(c.hip_vel_max > 0.5);                 /* the thigh was swinging */
    CHECK(fabs(c.last_hip_vel) < 1e-9);         /* and is at rest at the end */
    printf("thigh stop: hip velocity up to %.2f rad/s, %.2e at the end\n", c.hip_vel_max,
           c.last_hip_vel);
    kx_runner_destroy(r);
    kx_session_free(&s);
}

/* A sink's failure ends the run as failed; kx_runner_failure is the sink's
** status (a value that is no status counts as I/O, the log's). */
static void sink_failure(int rc, int want)
{
    static const char yaml[] =
        "session: sinkfail\nphases:\n  - {name: walk, cycles: 1, cycle_s: 2.8}\n";
    kx_session s;
    cap c;
    memset(&c, 0, sizeof c);
    c.fail_at = 10;
    c.fail_rc = rc;
    kx_runner *r = NULL;
    int st = run_buffer(yaml, &s, &c, &r);
    CHECK(st == KX_RUN_FAILED);
    CHECK(c.n == 10);               /* it stopped at the refused sample */
    if (r) {
        CHECK(kx_runner_failure(r) == want);
        CHECK(kx_runner_status(r) == KX_RUN_FAILED);
    }
    kx_runner_destroy(r);
    kx_session_free(&s);
}


/* The counted warning (KX_WARN_REF_SOLVE).  No sound model makes the
** reference solve fail while Bullet goes on, so the model is broken under
** the runner at 1 s of a free swing: the coupler CD made 10 m long, the
** linkage no longer closes.  Bullet's multibody, built at creation, swings
** on; the command's pose fails too, which is a controlled stop ("command
** out of reach"), and the reference solve fails at every logged sample from
** then: those samples' ref_* are NaN and the warning counts them, with the
** first one's time and reason, while the run logs on through its stop. */
static void ref_solve_warning(void)
{
    const char *yaml =
        "session: warn\n"
        "patient: {height_m: 1.70, mass_kg: 72, limb_load: true,\n"
        "          passive: {model: riener1999, damping_Nm_s_rad: 2}}\n"
        "control: free\n"
        "initial: {knee_deg: 60, knee_vel_deg_s: 0}\n"
        "phases:\n  - {name: released, duration_s: 2}\n";
    char err[1024];
    kx_session s;
    cap c;
    memset(&c, 0, sizeof c);
    memset(&s, 0, sizeof s);
    CHECK(kx_session_begin(NULL, yaml, strlen(yaml), "warn.yaml", &s, err, sizeof err) == 0);
    CHECK(kx_session_prepare(&s, err, sizeof err) == 0);
    c.t_mark = 1.0;
    kx_run_sink sink = { on_sample, on_event, NULL, &c };
    kx_runner *r = NULL;
    CHECK(kx_runner_create(&s.model, &s.script, &s.curve, s.motion, 200, &sink, &r,
                           err, sizeof err) == 0);
    if (!r) return;
    CHECK(kx_runner_advance(r, 1.0 - 1e-9, err, sizeof err) == KX_RUN_RUNNING);
    CHECK(kx_runner_warning(r, KX_WARN_REF_SOLVE)->count == 0);
    CHECK(c.ref_nan == 0);
    long n_before = c.n;
    double cd = s.model.geom.CD;
    s.model.geom.CD = 10.0;                 /* m: the loop cannot close */
    int st = kx_runner_advance(r, INFINITY, err, sizeof err);
    s.model.geom.CD = cd;
    double ts = 0;
    const char *cause = kx_runner_stop_cause(r, &ts);
    const kx_warning *w = kx_runner_warning(r, KX_WARN_REF_SOLVE);
    printf("reference-solve warning: %ld samples, first at %.4f s: %s (the run: status %d, "
           "%s at %.3f s)\n", w->count, w->first_t, w->first, st, cause ? cause : "-", ts);
    CHECK(st == KX_RUN_STOPPED);
    CHECK(cause && strstr(cause, "command out of reach") != NULL);
    CHECK(c.ref_nan_before == 0);
    CHECK(c.n - n_before > 100);             /* it logged on through the stop */
    CHECK(w->count == c.ref_nan && w->count == c.n - n_before);   /* every one of them */
    CHECK(w->first_t >= 1.0 - 1e-9 && w->first_t <= 1.0 + 0.005 + 1e-9);
    CHECK(strstr(w->first, "cannot be reached") != NULL);
    kx_runner_destroy(r);
    kx_session_free(&s);
}

int main(void)
{
    sink_failure(KX_IO, KX_IO);
    sink_failure(-1, KX_IO);
    sink_failure(KX_INTERNAL, KX_INTERNAL);
    paper_case(0);
    paper_case(1);
    patient_case("passive", "passive: {model: riener1999}", "", "");
    patient_case("spasticity", "spasticity: {gain_Nm_s_rad: 5, threshold_deg_s: 30}", "", "");
    patient_case("effort 0.5", "effort: 0.5", "", "");
    patient_case("thigh curve", "", "thigh: {motion: curve}\n", "");
    patient_case("seated", "passive: {model: riener1999}", "thigh: {hip_deg: 90}\n",
                 ", knee_deg: [25, 90]");
    patient_case("all", "passive: {model: riener1999}, spasticity: {gain_Nm_s_rad: 5, "
                 "threshold_deg_s: 30}, effort: 0.5, resistance_Nm: 3",
                 "thigh: {motion: curve}\n", "");
    safety_stop();
    spastic_stop();
    thigh_stop();
    ref_solve_warning();
    return TEST_DONE();
}
