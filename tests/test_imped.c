/* Interaction control (issue 13): Bullet against the forward reference
** integrated beside the run with the same law on its own state.
**  1. the validation: the paper's cycle (one steady 2.8 s cycle,
**     1.70 m, 72 kg, the normative range) in impedance control at guidance
**     0.5 with a spastic patient (the limb load on; gain 10 N m s/rad,
**     threshold 60 deg/s, delay 40 ms): knee within 0.05 deg, actuator force
**     within 0.1 % of the cycle's force range (and of max_force_N);
**  2. transparent control, effort 1: the patient walks the command open
**     loop (tracking measured, asserted < 0.05 deg);
**  3. transparent, effort 0 with the passive knee: the leg hangs near the
**     passive equilibrium (about 9 deg) while the command walks.
** And the law itself: at rest, transparent, its force holds the device's
** own weight (-V_d'/S1'), and K, D act on the errors. */
#include "kx_test.h"
#include "kx_base.h"
#include "kx_runner.h"
#include "kx_session.h"
#include "kx_script.h"
#include "kx_imp.h"
#include "kx_kin.h"

#include <stdlib.h>
#include <string.h>


typedef struct cap {
    double knee_min, knee_max, t_last, knee_last;
    long n;
    double f_prev, max_fstep, max_fstep_t, cmd_prev, max_cmdstep;  /* between samples */
} cap;

static int on_sample(void *ud, const kx_run_sample *s, char *err, size_t errsz)
{
    (void)err; (void)errsz;
    cap *c = ud;
    if (c->n == 0 || s->knee < c->knee_min) c->knee_min = s->knee;
    if (c->n == 0 || s->knee > c->knee_max) c->knee_max = s->knee;
    if (c->n > 0 && fabs(s->force - c->f_prev) > c->max_fstep) {
        c->max_fstep = fabs(s->force - c->f_prev);
        c->max_fstep_t = s->t;
    }
    if (c->n > 0 && fabs(s->knee_cmd - c->cmd_prev) > c->max_cmdstep)
        c->max_cmdstep = fabs(s->knee_cmd - c->cmd_prev);
    c->f_prev = s->force;
    c->cmd_prev = s->knee_cmd;
    c->knee_last = s->knee;
    c->t_last = s->t;
    c->n++;
    return 0;
}

static int run(const char *yaml, kx_session *s, cap *c, kx_runner **r)
{
    char err[1024];
    memset(s, 0, sizeof *s);
    memset(c, 0, sizeof *c);
    *r = NULL;
    if (kx_session_begin(NULL, yaml, strlen(yaml), "test.yaml", s, err, sizeof err) != 0 ||
        kx_session_prepare(s, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    kx_run_sink sink = { on_sample, NULL, NULL, c };
    if (kx_runner_create(&s->model, &s->script, &s->curve, s->motion, 200, &sink, r,
                         err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    int st = kx_runner_advance(*r, INFINITY, err, sizeof err);
    if (st == KX_RUN_FAILED) fprintf(stderr, "run failed: %s\n", err);
    return st;
}

static void validation(const char *drive)
{
    char y[1024];
    snprintf(y, sizeof y,
        "session: impedance validation\nsteady: true\n%s"
        "patient: {height_m: 1.70, mass_kg: 72, limb_load: true,\n"
        "          spasticity: {gain_Nm_s_rad: 10, threshold_deg_s: 60, delay_s: 0.04}}\n"
        "control: {impedance: {guidance: 0.5, stiffness_Nm_rad: 300, damping_Nm_s_rad: 1.5}}\n"
        "phases:\n  - {name: cycle, cycles: 1, cycle_s: 2.8, knee_deg: normative}\n", drive);
    kx_session s;
    cap c;
    kx_runner *r;
    CHECK(run(y, &s, &c, &r) == KX_RUN_COMPLETE);
    if (r) {
        const kx_run_summary *u = kx_runner_total(r);
        double range = u->fwd_force_max - u->fwd_force_min;
        double pct = 100 * u->fwd_force_maxdiff / range;
        double pct_max = 100 * u->fwd_force_maxdiff / s.script.limits.force_max;
        printf("impedance, guidance 0.5, spastic, paper cycle%s: knee within %.5f deg, force "
               "within %.3f N = %.4f %% of the cycle's range %.1f N (%.4f %% of max_force_N "
               "%.0f N); %ld steps; tracking of the command %.2f deg; peak %.1f N\n",
               drive[0] ? " on the drive ec22_ball (rotor, friction)" : "",
               u->fwd_knee_maxdiff / KX_DEG, u->fwd_force_maxdiff, pct, range, pct_max,
               s.script.limits.force_max, u->fwd_n, u->max_track_err / KX_DEG, u->peak_force);
        CHECK(u->fwd_n >= 1120);
        CHECK(u->fwd_knee_maxdiff < 0.05 * KX_DEG);
        CHECK(pct < 0.1);
        CHECK(pct_max < 0.1);
        /* the impedance lets the knee off the command (a servo would not) */
        CHECK(u->max_track_err > 1.0 * KX_DEG);
        CHECK(range > 500.0);
    }
    kx_runner_destroy(r);
    kx_session_free(&s);
}

/* The moving thigh (CGM23's hip curve) with every patient torque: the
** forward reference's frame terms (psi'^2 J, psi'' E, gravity turning). */
static void thigh(const char *control)
{
    char y[1024];
    snprintf(y, sizeof y,
             "session: thigh\n"
             "patient: {height_m: 1.70, mass_kg: 72, limb_load: true, effort: 0.3,\n"
             "          passive: {model: riener1999},\n"
             "          spasticity: {gain_Nm_s_rad: 10, threshold_deg_s: 60, delay_s: 0.04}}\n"
             "thigh: {motion: curve}\ncontrol: %s\n"
             "phases:\n  - {name: walk, duration_s: 20, cycle_s: 2.8, ramp_s: 3}\n", control);
    kx_session s;
    cap c;
    kx_runner *r;
    CHECK(run(y, &s, &c, &r) == KX_RUN_COMPLETE);
    if (r) {
        const kx_run_summary *u = kx_runner_total(r);
        double range = u->fwd_force_max - u->fwd_force_min;
        printf("moving thigh, %s, 20 s: knee within %.5f deg, force within %.3f N (%.4f %% "
               "of its range %.1f N); tracking %.2f deg\n", control, u->fwd_knee_maxdiff / KX_DEG,
               u->fwd_force_maxdiff, range > 0 ? 100 * u->fwd_force_maxdiff / range : 0.0,
               range, u->max_track_err / KX_DEG);
        CHECK(u->fwd_n > 8000);
        CHECK(u->fwd_knee_maxdiff < 0.05 * KX_DEG);
        if (range > 0) CHECK(100 * u->fwd_force_maxdiff / range < 0.1);
    }
    kx_runner_destroy(r);
    kx_session_free(&s);
}

/* Position -> impedance -> position: the law's gains ramp out of the servo
** with the limb's feed-forward fading (no step of the limb's share), and
** back into position the command starts from the measured knee (the servo
** on it from the first step); the forward reference holds in the impedance
** phase. */
static void switching(void)
{
    const char *y =
        "session: switch\n"
        "patient: {height_m: 1.70, mass_kg: 72, limb_load: true, passive: {model: riener1999}}\n"
        "phases:\n"
        "  - {name: servo, duration_s: 8, cycle_s: 2.8, ramp_s: 2}\n"
        "  - {name: imp, duration_s: 8, cycle_s: 2.8, ramp_s: 2,\n"
        "     control: {impedance: {guidance: 0.2}}}\n"
        "  - {name: servo again, duration_s: 8, cycle_s: 2.8, ramp_s: 2, control: position}\n";
    kx_session s;
    cap c;
    kx_runner *r;
    CHECK(run(y, &s, &c, &r) == KX_RUN_COMPLETE);
    if (r) {
        const kx_run_summary *u = kx_runner_total(r), *p1 = kx_runner_phase(r, 1);
        const kx_run_summary *p2 = kx_runner_phase(r, 2);
        printf("position -> impedance 0.2 -> position: largest force step between samples "
               "%.1f N at %.3f s, command step %.3f deg; impedance phase off the command by "
               "%.2f deg, Bullet within %.5f deg of the forward reference; back in position "
               "%.3f deg\n", c.max_fstep, c.max_fstep_t, c.max_cmdstep / KX_DEG,
               p1->max_track_err / KX_DEG, u->fwd_knee_maxdiff / KX_DEG, p2->max_track_err / KX_DEG);
        CHECK(c.max_fstep < 150.0);
        CHECK(p1->max_track_err > 5 * KX_DEG);   /* the impedance let the knee go */
        CHECK(u->fwd_knee_maxdiff < 0.05 * KX_DEG);
        CHECK(p2->max_track_err < 0.05 * KX_DEG);  /* the servo follows its (offset) command */
    }
    kx_runner_destroy(r);
    kx_session_free(&s);
}

static void transparent(int effort)
{
    char y[1024];
    snprintf(y, sizeof y,
             "session: transparent\n"
             "patient: {height_m: 1.70, mass_kg: 72, limb_load: true, effort: %d,\n"
             "          passive: {model: riener1999, damping_Nm_s_rad: 2}}\n"
             "control: transparent\n"
             "phases:\n  - {name: walk, duration_s: 20, cycle_s: 2.8, ramp_s: 2}\n", effort);
    kx_session s;
    cap c;
    kx_runner *r;
    CHECK(run(y, &s, &c, &r) == KX_RUN_COMPLETE);
    if (r) {
        const kx_run_summary *u = kx_runner_total(r);
        printf("transparent, effort %d, 20 s: tracking of the command %.4f deg, knee "
               "%.2f..%.2f deg, Bullet within %.5f deg of the forward reference, peak %.1f N\n",
               effort, u->max_track_err / KX_DEG, c.knee_min / KX_DEG, c.knee_max / KX_DEG,
               u->fwd_knee_maxdiff / KX_DEG, u->peak_force);
        CHECK(u->fwd_knee_maxdiff < 0.05 * KX_DEG);
        if (effort) {
            CHECK(u->max_track_err < 0.05 * KX_DEG);
            CHECK(c.knee_max > 55 * KX_DEG);      /* it walks the gait */
        } else {
            CHECK(c.knee_max < 12 * KX_DEG);      /* it hangs near the passive equilibrium */
            CHECK(fabs(c.knee_last - 9.3 * KX_DEG) < 1.0 * KX_DEG);
            CHECK(u->max_track_err > 40 * KX_DEG);
        }
        CHECK(u->peak_force < 60.0);           /* only the device's own dynamics */
    }
    kx_runner_destroy(r);
    kx_session_free(&s);
}

static void law(void)
{
    kx_session s;
    char err[512];
    memset(&s, 0, sizeof s);
    const char *y = "session: x\nphases:\n  - {duration_s: 2, cycle_s: 2}\n";
    CHECK(kx_session_begin(NULL, y, strlen(y), "x.yaml", &s, err, sizeof err) == 0);
    CHECK(kx_session_prepare(&s, err, sizeof err) == 0);
    kx_fwd_table dev;
    CHECK(kx_imp_device_table(&s.model, 0.0, -5 * KX_DEG, 90 * KX_DEG, 0.1 * KX_DEG, &dev, err,
                              sizeof err) == 0);
    kx_fwd_coef c;
    CHECK(kx_fwd_eval(&dev, 30 * KX_DEG, &c) == 0);
    kx_imp_gains g = { 0, 0, 1, 0 };
    kx_imp_ref at = { 30 * KX_DEG, 0, 0 };
    double f;
    CHECK(kx_imp_force(&dev, &g, &at, 30 * KX_DEG, 0, NULL, &f) == 0);
    /* the frame's form at the table's hip and at rest: the same gravity */
    double f0, psi0[3] = { 0, 0, 0 };
    CHECK(kx_imp_force(&dev, &g, &at, 30 * KX_DEG, 0, psi0, &f0) == 0);
    CHECK(fabs(f0 - f) < 1e-6 * fabs(f) + 1e-9);
    CHECK(fabs(f - c.dV / c.dS1) < 1e-9);
    /* a 1 deg error at K = 100: 100 (pi/180) / S1' more */
    kx_imp_gains g2 = { 100, 0, 1, 0 };
    double f2;
    CHECK(kx_imp_force(&dev, &g2, &at, 29 * KX_DEG, 0, NULL, &f2) == 0);
    kx_fwd_coef c2;
    kx_fwd_eval(&dev, 29 * KX_DEG, &c2);
    CHECK(fabs(f2 - (100 * KX_DEG + c2.dV) / c2.dS1) < 1e-9);
    int sat;
    CHECK(kx_imp_limit(3000, 2500, &sat) == 2500 && sat == 1);
    CHECK(kx_imp_limit(-10, 2500, &sat) == -10 && sat == 0);
    kx_fwd_free(&dev);
    kx_session_free(&s);
}

int main(void)
{
    law();
    validation("");
    /* issue 13's drive: its rotor geared to the slide, the slide's friction;
    ** the force compared is the motor's thrust (the law's) */
    validation("device: {drive: ec22_ball}\n");
    transparent(1);
    transparent(0);
    switching();
    thigh("{impedance: {guidance: 0.5}}");
    thigh("free");
    return TEST_DONE();
}
