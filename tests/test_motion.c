/*
** test_motion — the session motion law: exact derivatives, C2 across every
** boundary, rest at both ends, steady cycle, bounds, exact gait phase,
** events, controlled stop, live changes, refusals, cost.
*/
#include "kx_test.h"
#include "kx_base.h"
#include "kx_motion.h"
#include "kx_gait_csv.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>


static kx_gait_curve curve;

static kx_phase ph(const char *name, double cycle, double lo_deg, double hi_deg,
                   double dur, double ramp, double rest)
{
    kx_phase p;
    memset(&p, 0, sizeof p);
    snprintf(p.name, sizeof p.name, "%s", name);
    p.length_kind = KX_LEN_DURATION;
    p.duration = dur;
    p.speed_kind = KX_SPEED_CYCLE_S;
    p.cycle_s = cycle;
    p.knee_lo = lo_deg * KX_DEG;
    p.knee_hi = hi_deg * KX_DEG;
    p.ramp_s = ramp;
    p.rest_s = rest;
    return p;
}

static void script(kx_script *s, const kx_phase *p, int n, int steady)
{
    memset(s, 0, sizeof *s);
    snprintf(s->name, sizeof s->name, "test");
    s->steady = steady;
    s->nphases = n;
    s->phases = (kx_phase *)p;
    s->limits.knee_min = -5.0 * KX_DEG;
    s->limits.knee_max = 90.0 * KX_DEG;
    s->limits.knee_vel_max = 360.0 * KX_DEG;
    s->limits.force_max = 2500.0;
    s->limits.stroke_min = 0.010;
    s->limits.stroke_max = 0.100;
    double tot = 0.0;
    for (int i = 0; i < n; i++) tot += p[i].duration + p[i].rest_s;
    s->total_s = tot;
}

static kx_motion *build(const kx_phase *p, int n, int steady)
{
    kx_script s;
    char err[512];
    script(&s, p, n, steady);
    kx_motion *m = NULL;
    int rc = kx_motion_build(&s, &curve, &m, err, sizeof err);
    if (rc) fprintf(stderr, "build: %s\n", err);
    CHECK(rc == 0 && m);
    return m;
}

static double g0_pose(double lo, double hi)
{
    double f0;
    kx_gait_eval(&curve, 0.0, &f0, NULL, NULL);
    return lo + (hi - lo) * (f0 - curve.fmin) / (curve.fmax - curve.fmin);
}

/* Max derivative errors against central differences over [t0, t1]. */
static void fd_check(const kx_motion *m, double t0, double t1, double step,
                     double *ev, double *ea, double *ea2)
{
    const double h = 1e-6;
    *ev = *ea = *ea2 = 0.0;
    for (double t = t0 + h; t < t1 - h; t += step) {
        kx_motion_sample a, b, c;
        kx_motion_eval(m, t - h, &a);
        kx_motion_eval(m, t, &b);
        kx_motion_eval(m, t + h, &c);
        if (a.state >= KX_MOTION_STOPPING && b.state < KX_MOTION_STOPPING) continue;
        double v = (c.theta - a.theta) / (2 * h);
        double acc = (c.theta_d - a.theta_d) / (2 * h);
        double e1 = fabs(v - b.theta_d), e2 = fabs(acc - b.theta_dd);
        if (e1 > *ev) *ev = e1;
        if (e2 > *ea) *ea = e2;
        /* second difference of theta, coarser h */
        const double H = 1e-5;
        kx_motion_sample d, e;
        kx_motion_eval(m, t - H, &d);
        kx_motion_eval(m, t + H, &e);
        double acc2 = (e.theta - 2 * b.theta + d.theta) / (H * H);
        double e3 = fabs(acc2 - b.theta_dd);
        if (e3 > *ea2) *ea2 = e3;
    }
}

/* Jumps of theta, theta', theta'' between t - 1e-9 and t + 1e-9. */
static void jump_at(const kx_motion *m, double t, double *jv, double *jd, double *jdd)
{
    kx_motion_sample a, b;
    kx_motion_eval(m, t - 1e-9, &a);
    kx_motion_eval(m, t + 1e-9, &b);
    *jv = fabs(b.theta - a.theta);
    *jd = fabs(b.theta_d - a.theta_d);
    *jdd = fabs(b.theta_dd - a.theta_dd);
}

static int same_sample(const kx_motion_sample *a, const kx_motion_sample *b)
{
    return a->t == b->t && a->theta == b->theta && a->theta_d == b->theta_d &&
           a->theta_dd == b->theta_dd && a->phase == b->phase && a->u == b->u &&
           a->nu == b->nu && a->cycle_s == b->cycle_s && a->lo == b->lo && a->hi == b->hi &&
           a->a == b->a && a->state == b->state && a->ramping == b->ramping &&
           a->resting == b->resting;
}

static double max_jump_dd;   /* the report's evidence: max |delta theta''| seen */

static void check_c2_at(const kx_motion *m, double t, const char *what)
{
    double jv, jd, jdd;
    jump_at(m, t, &jv, &jd, &jdd);
    if (jdd > max_jump_dd) max_jump_dd = jdd;
    if (!(jv < 1e-8 && jd < 1e-6 && jdd < 1e-4))
        fprintf(stderr, "C2 at %s t = %.9g: jumps %.3g rad, %.3g rad/s, %.3g rad/s^2\n",
                what, t, jv, jd, jdd);
    CHECK(jv < 1e-8);
    CHECK(jd < 1e-6);
    CHECK(jdd < 1e-4);
}

/* Simpson integral of nu over [a, b]. */
static double nu_integral(const kx_motion *m, double a, double b, int n)
{
    double hstep = (b - a) / n, sum = 0.0;
    for (int i = 0; i <= n; i++) {
        kx_motion_sample o;
        kx_motion_eval(m, a + i * hstep, &o);
        double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        sum += w * o.nu;
    }
    return sum * hstep / 3.0;
}

/* ---- a four-phase scripted session ---- */

static void test_script(void)
{
    kx_phase p[4] = {
        ph("warm-up", 3.0, 0, 50, 12, 2, 0),
        ph("training", 2.2, 5, 60, 11, 2, 3),
        ph("after rest", 2.5, 0, 55, 10, 1.5, 0),
        ph("short", 2.0, 0, 55, 1.0, 2, 0),     /* both ramps clipped to 0.5 s */
    };
    kx_motion *m = build(p, 4, 0);
    if (!m) return;
    double T = kx_motion_end_time(m);
    CHECK_NEAR(T, 12 + 11 + 3 + 10 + 1, 1e-12);

    /* events: kinds and times, in order */
    int ne;
    const kx_motion_event *ev = kx_motion_events(m, &ne);
    static const struct { int kind; double t; int phase; } want[] = {
        {KX_MOTION_EV_PHASE_START, 0, 0}, {KX_MOTION_EV_RAMP_START, 0, 0},
        {KX_MOTION_EV_RAMP_END, 2, 0},
        {KX_MOTION_EV_PHASE_START, 12, 1}, {KX_MOTION_EV_RAMP_START, 12, 1},
        {KX_MOTION_EV_RAMP_END, 14, 1}, {KX_MOTION_EV_RAMP_START, 21, 1},
        {KX_MOTION_EV_RAMP_END, 23, 1}, {KX_MOTION_EV_REST_START, 23, 1},
        {KX_MOTION_EV_PHASE_START, 26, 2}, {KX_MOTION_EV_RAMP_START, 26, 2},
        {KX_MOTION_EV_RAMP_END, 27.5, 2},
        {KX_MOTION_EV_PHASE_START, 36, 3}, {KX_MOTION_EV_RAMP_START, 36, 3},
        {KX_MOTION_EV_RAMP_END, 36.5, 3}, {KX_MOTION_EV_RAMP_START, 36.5, 3},
        {KX_MOTION_EV_RAMP_END, 37, 3}, {KX_MOTION_EV_END, 37, 3},
    };
    int nw = (int)(sizeof want / sizeof want[0]);
    CHECK(ne == nw);
    for (int i = 0; i < ne && i < nw; i++) {
        CHECK(ev[i].kind == want[i].kind);
        CHECK_NEAR(ev[i].t, want[i].t, 1e-12);
        CHECK(ev[i].phase == want[i].phase);
        if (i) CHECK(ev[i].t >= ev[i - 1].t);
    }
    CHECK(strcmp(kx_motion_event_kind_name(KX_MOTION_EV_REST_START), "rest_start") == 0);

    /* starts and ends at rest in the pose of the curve at 0 % */
    kx_motion_sample o;
    kx_motion_eval(m, 0.0, &o);
    CHECK_NEAR(o.theta, g0_pose(0, 50 * KX_DEG), 1e-12);
    CHECK(o.theta_d == 0.0 && o.theta_dd == 0.0);
    CHECK(o.a == 0.0 && o.nu == 0.0 && o.state == KX_MOTION_RAMPING);
    kx_motion_eval(m, T, &o);
    CHECK_NEAR(o.theta, g0_pose(0, 55 * KX_DEG), 1e-12);
    CHECK(fabs(o.theta_d) < 1e-12 && fabs(o.theta_dd) < 1e-12);
    kx_motion_eval(m, T + 50.0, &o);
    CHECK(o.state == KX_MOTION_RESTING && o.theta_d == 0.0);
    /* the rest of phase 1: standing still in the pose at 0 % of its range */
    for (double t = 23.0; t <= 26.0; t += 0.25) {
        kx_motion_eval(m, t, &o);
        CHECK_NEAR(o.theta, g0_pose(5 * KX_DEG, 60 * KX_DEG), 1e-12);
        CHECK(fabs(o.theta_d) < 1e-12);
        if (t > 23.0 && t < 26.0) CHECK(o.state == KX_MOTION_RESTING && o.resting);
    }
    kx_motion_eval(m, 8.0, &o);
    CHECK(o.state == KX_MOTION_WALKING && o.phase == 0 && o.cycle_s == 3.0);
    kx_motion_eval(m, 30.0, &o);
    CHECK(o.phase == 2 && fabs(o.cycle_s - 2.5) < 1e-15);

    /* exact derivatives */
    double ev1, ea, ea2;
    fd_check(m, 0.0, T + 1.0, 0.00731, &ev1, &ea, &ea2);
    printf("script: FD errors theta' %.2e rad/s, theta'' %.2e (from theta') %.2e (from theta) rad/s^2\n",
           ev1, ea, ea2);
    CHECK(ev1 < 1e-6);
    CHECK(ea < 2e-4);
    CHECK(ea2 < 1e-3);

    /* C2 at every event time (phase starts, ramp starts/ends, rest, end) */
    for (int i = 0; i < ne; i++) check_c2_at(m, ev[i].t, kx_motion_event_kind_name(ev[i].kind));

    /* bounds: theta within the active range, the range within the phases' */
    double amin = 1, amax = 0, numin = 1;
    int bad = 0;
    for (double t = 0.0; t <= T; t += 0.001) {
        kx_motion_eval(m, t, &o);
        if (o.theta < o.lo - 1e-12 || o.theta > o.hi + 1e-12) bad++;
        if (o.lo < -1e-15 || o.lo > 5 * KX_DEG + 1e-15 || o.hi < 50 * KX_DEG - 1e-15 ||
            o.hi > 60 * KX_DEG + 1e-15) bad++;
        if (o.a < amin) amin = o.a;
        if (o.a > amax) amax = o.a;
        if (o.nu < numin) numin = o.nu;
    }
    CHECK(bad == 0);
    CHECK(amin >= 0.0 && amax <= 1.0 + 1e-15 && numin >= 0.0);

    /* u: exact number of cycles in a constant stretch, integral of nu elsewhere */
    kx_motion_sample a, b;
    kx_motion_eval(m, 2.0, &a);
    kx_motion_eval(m, 12.0, &b);
    CHECK_NEAR(b.u - a.u, 10.0 / 3.0, 1e-12);
    kx_motion_eval(m, 0.0, &a);
    CHECK(a.u == 0.0);
    kx_motion_eval(m, 1.3, &b);
    CHECK_NEAR(b.u, nu_integral(m, 0.0, 1.3, 2000), 1e-12);
    kx_motion_eval(m, 11.0, &a);
    kx_motion_eval(m, 24.0, &b);
    CHECK_NEAR(b.u - a.u, nu_integral(m, 11.0, 24.0, 20000), 1e-11);
    /* a ramp of nu from 0 to 1/T over tau covers tau/(2T) cycles */
    kx_motion_eval(m, 2.0, &b);
    CHECK_NEAR(b.u, 2.0 / (2 * 3.0), 1e-14);

    /* cursor gives the same answers */
    kx_motion_cursor cur;
    kx_motion_cursor_init(&cur);
    int same = 1;
    for (double t = -1.0; t <= T + 1; t += 0.0137) {
        kx_motion_eval(m, t, &a);
        kx_motion_eval_cursor(m, &cur, t, &b);
        if (!same_sample(&a, &b)) same = 0;
    }
    kx_motion_eval_cursor(m, &cur, 3.0, &b);    /* backwards */
    kx_motion_eval(m, 3.0, &a);
    CHECK(same && same_sample(&a, &b));

    /* peak rates: the precheck bound against brute-force sampling */
    double vp, ap, tv, vb = 0, ab = 0;
    CHECK(kx_motion_peak(m, 0.0, T, 1e-3, &vp, &ap, &tv, NULL, 0) == 0);
    for (double t = 0.0; t <= T; t += 1e-4) {
        kx_motion_eval(m, t, &o);
        if (fabs(o.theta_d) > vb) vb = fabs(o.theta_d);
        if (fabs(o.theta_dd) > ab) ab = fabs(o.theta_dd);
    }
    printf("script: peak |theta'| %.4f rad/s (sampled %.4f), |theta''| %.3f (sampled %.3f)\n",
           vp, vb, ap, ab);
    CHECK(vp >= vb * (1 - 1e-6) && vp <= vb * 1.001);
    CHECK(ap >= ab * 0.99 && ap <= ab * 1.01);
    CHECK(kx_motion_peak(m, 5.0, 1.0, 0, &vp, &ap, NULL, NULL, 0) == -1);
    kx_motion_free(m);
}

/* ---- steady: the periodic cycle from t = 0 ---- */

static void test_steady(void)
{
    double Tc = 2.8;
    kx_phase p = ph("paper", Tc, 0, 0, Tc, 2, 0);
    p.knee_lo = curve.fmin;
    p.knee_hi = curve.fmax;
    p.normative = 1;
    kx_motion *m = build(&p, 1, 1);
    if (!m) return;
    kx_motion_sample o;
    double f, f1, f2;
    kx_gait_eval(&curve, 0.0, &f, &f1, &f2);
    kx_motion_eval(m, 0.0, &o);
    CHECK_NEAR(o.theta, f, 1e-14);
    CHECK_NEAR(o.theta_d, f1 / Tc, 1e-13);
    CHECK_NEAR(o.theta_dd, f2 / (Tc * Tc), 1e-12);
    CHECK(o.a == 1.0 && o.state == KX_MOTION_WALKING);
    CHECK(fabs(o.theta_d) > 0.01);                  /* not at rest */
    double maxe = 0.0;
    for (double t = 0.0; t < Tc; t += 0.0131) {
        kx_motion_sample a, b;
        double th, thd, thdd;
        kx_motion_eval(m, t, &a);
        kx_motion_eval(m, t + Tc, &b);
        kx_gait_at_time(&curve, t, Tc, &th, &thd, &thdd);
        double e = fabs(a.theta - b.theta) + fabs(a.theta_d - b.theta_d) +
                   fabs(a.theta_dd - b.theta_dd) * 1e-2;
        e += fabs(a.theta - th) + fabs(a.theta_d - thd) + 1e-2 * fabs(a.theta_dd - thdd);
        if (e > maxe) maxe = e;
    }
    CHECK(maxe < 1e-11);
    /* ends on the cycle: no ramp-down, walking at the end time */
    kx_motion_eval(m, kx_motion_end_time(m), &o);
    CHECK_NEAR(o.theta, f, 1e-12);
    CHECK_NEAR(o.theta_d, f1 / Tc, 1e-11);
    int ne;
    const kx_motion_event *ev = kx_motion_events(m, &ne);
    CHECK(ne == 2 && ev[0].kind == KX_MOTION_EV_PHASE_START && ev[1].kind == KX_MOTION_EV_END);
    double vp, ap, vb, ab;
    kx_motion_peak(m, 0.0, Tc, 0, &vp, &ap, NULL, NULL, 0);
    kx_gait_rate_bounds(&curve, Tc, curve.fmin, curve.fmax, &vb, &ab);
    CHECK_NEAR(vp, vb, 1e-12);
    CHECK_NEAR(ap, ab, 1e-10);
    kx_motion_free(m);

    /* steady with two phases: one transition, C2, no ramp at either end */
    kx_phase q[2] = { ph("a", 2.8, 0, 60, 5.6, 2, 0), ph("b", 2.0, 5, 55, 6.0, 1.5, 0) };
    m = build(q, 2, 1);
    if (!m) return;
    ev = kx_motion_events(m, &ne);
    CHECK(ne == 5);
    for (int i = 0; i < ne; i++) check_c2_at(m, ev[i].t, "steady");
    kx_motion_eval(m, 11.6, &o);
    CHECK(fabs(o.theta_d) > 0.01);
    double e1, e2, e3;
    fd_check(m, 0.0, 12.0, 0.00517, &e1, &e2, &e3);
    printf("steady x2: FD errors theta' %.2e, theta'' %.2e / %.2e\n", e1, e2, e3);
    CHECK(e1 < 1e-6 && e2 < 2e-4 && e3 < 1e-3);
    kx_motion_free(m);
}

/* ---- controlled stop ---- */

/* A stop at full speed near the end of the range stays inside it: phase
** [0, 90] deg, the stop where the command heads fastest towards 0 deg
** nearest to it (there the old extrapolation overshot below 0). */
static void test_stop_in_range(void)
{
    kx_phase p[1] = { ph("a", 1.2, 0, 90, 30, 2, 0) };
    kx_motion *m = build(p, 1, 0);
    if (!m) return;
    char err[256];
    const double tau = 0.25;
    double best = 0, worst_old = 1e9;
    for (double t = 5; t < 6.2; t += 1e-3) {
        kx_motion_sample o;
        kx_motion_eval(m, t, &o);
        double old_end = o.theta + o.theta_d * tau / 2 + o.theta_dd * tau * tau / 12;
        if (old_end < worst_old) { worst_old = old_end; best = t; }
    }
    CHECK(worst_old < -1e-3 * KX_DEG);   /* the case where the old stop left [0, 90] */
    CHECK(kx_motion_stop(m, best, tau, err, sizeof err) == 0);
    double lo = 1e9, hi = -1e9;
    for (double t = best; t <= best + tau + 0.01; t += 1e-4) {
        kx_motion_sample o;
        kx_motion_eval(m, t, &o);
        if (o.theta < lo) lo = o.theta;
        if (o.theta > hi) hi = o.theta;
    }
    printf("stop at %.3f s: old end %.3f deg, new path %.4f..%.4f deg\n", best,
           worst_old / KX_DEG, lo / KX_DEG, hi / KX_DEG);
    CHECK(lo >= -1e-12 && hi <= 90 * KX_DEG + 1e-12);
    kx_motion_free(m);
}

static void test_stop(void)
{
    kx_phase p[2] = { ph("a", 2.5, 0, 55, 12, 2, 0), ph("b", 1.8, 0, 65, 12, 2, 0) };
    kx_motion *m = build(p, 2, 0);
    if (!m) return;
    char err[256];
    double ts = 13.0, tau = 0.2;            /* inside phase b's transition */
    kx_motion_sample s0, o, sh;
    kx_motion_eval(m, ts, &s0);
    kx_motion_eval(m, ts + tau / 2, &sh);   /* the path where the stop's clock ends */
    CHECK(kx_motion_stop(m, ts, 0.3, err, sizeof err) == -1);     /* tau > 0.25 s */
    CHECK(kx_motion_stop(m, ts, 0.0, err, sizeof err) == -1);
    unsigned long rev = kx_motion_revision(m);
    CHECK(kx_motion_stop(m, ts, tau, err, sizeof err) == 0);
    CHECK(kx_motion_revision(m) != rev);
    CHECK(kx_motion_stop(m, ts + 1, tau, err, sizeof err) == -1);
    CHECK(kx_motion_change(m, ts + 1, 2.0, 0, 1, 1, err, sizeof err) == -1);
    CHECK_NEAR(kx_motion_end_time(m), ts + tau, 1e-15);
    check_c2_at(m, ts, "stop start");
    check_c2_at(m, ts + tau, "stop end");
    double th_end, jerk;
    CHECK(kx_motion_stop_info(m, &th_end, &jerk) == 1);
    CHECK_NEAR(th_end, sh.theta, 1e-14);
    kx_motion_eval(m, ts + tau, &o);
    CHECK_NEAR(o.theta, th_end, 1e-13);
    CHECK(fabs(o.theta_d) < 1e-12 && fabs(o.theta_dd) < 1e-9);
    for (double t = ts + tau; t < ts + 100; t += 3.7) {
        kx_motion_eval(m, t + 1e-6, &o);
        CHECK(o.theta == th_end && o.theta_d == 0.0 && o.theta_dd == 0.0);
        CHECK(o.state == KX_MOTION_HELD);
    }
    /* exact derivatives and bounded jerk inside the stop */
    double jmax = 0.0, e1 = 0.0, e2 = 0.0;
    for (double t = ts + 1e-5; t < ts + tau - 1e-5; t += 1e-3) {
        kx_motion_sample a, b, c;
        const double h = 1e-6;
        kx_motion_eval(m, t - h, &a);
        kx_motion_eval(m, t, &b);
        kx_motion_eval(m, t + h, &c);
        CHECK(b.state == KX_MOTION_STOPPING);
        double j = fabs(c.theta_dd - a.theta_dd) / (2 * h);
        if (j > jmax) jmax = j;
        double d1 = fabs((c.theta - a.theta) / (2 * h) - b.theta_d);
        double d2 = fabs((c.theta_d - a.theta_d) / (2 * h) - b.theta_dd);
        if (d1 > e1) e1 = d1;
        if (d2 > e2) e2 = d2;
    }
    printf("stop: from %.2f deg/s, %.1f deg/s^2; jerk max %.1f rad/s^3 (bound %.1f); FD %.1e %.1e\n",
           s0.theta_d / KX_DEG, s0.theta_dd / KX_DEG, jmax, jerk, e1, e2);
    CHECK(jmax <= jerk * 1.01);
    CHECK(jmax >= jerk * 0.95);
    CHECK(e1 < 1e-6 && e2 < 1e-4);
    int ne;
    const kx_motion_event *ev = kx_motion_events(m, &ne);
    CHECK(ne >= 2 && ev[ne - 2].kind == KX_MOTION_EV_STOP && ev[ne - 1].kind == KX_MOTION_EV_END);
    CHECK(ev[ne - 2].t == ts && ev[ne - 1].t == ts + tau);
    for (int i = 0; i < ne; i++) CHECK(ev[i].t <= ts + tau);
    double vp, ap;
    kx_motion_peak(m, ts - 1, ts + 5, 1e-4, &vp, &ap, NULL, NULL, 0);
    CHECK(vp >= fabs(s0.theta_d));
    kx_motion_free(m);
}

/* ---- live changes, pause, resume, finish ---- */

static void test_live(void)
{
    kx_phase p[2] = { ph("a", 2.5, 0, 50, 100, 2, 0), ph("later", 1.5, 0, 70, 50, 2, 0) };
    kx_motion *m = build(p, 2, 0);
    if (!m) return;
    char err[256];
    CHECK(kx_motion_end_time(m) == 150.0);
    /* The revision moves with every control (the runner reuses a sample
    ** only under the revision it was evaluated in). */
    unsigned long rev0 = kx_motion_revision(m);
    kx_motion_sample r_before;
    kx_motion_eval(m, 4.0, &r_before);
    CHECK(kx_motion_revision(m) == rev0);              /* evaluating changes nothing */
    CHECK(kx_motion_change(m, 5.0, 2.0, 0, 60 * KX_DEG, 2.0, err, sizeof err) == 0);
    CHECK(kx_motion_revision(m) != rev0);
    CHECK(kx_motion_end_time(m) == INFINITY);
    /* mid-transition, twice nested */
    CHECK(kx_motion_change(m, 6.0, 1.6, 10 * KX_DEG, 55 * KX_DEG, 1.5, err, sizeof err) == 0);
    CHECK(kx_motion_change(m, 6.5, 2.4, 0, 50 * KX_DEG, 1.0, err, sizeof err) == 0);
    /* refusals leave the motion as it was */
    kx_motion_sample before, after;
    kx_motion_eval(m, 7.3, &before);
    CHECK(kx_motion_change(m, 6.0, 2.0, 0, 1, 1, err, sizeof err) == -1);      /* past */
    CHECK(kx_motion_change(m, 7.0, 2.0, 1.0, 0.5, 1, err, sizeof err) == -1);  /* lo >= hi */
    CHECK(kx_motion_change(m, 7.0, 2.0, -10 * KX_DEG, 50 * KX_DEG, 1, err, sizeof err) == -1);
    CHECK(kx_motion_change(m, 7.0, 2.0, 0, 95 * KX_DEG, 1, err, sizeof err) == -1);
    CHECK(kx_motion_change(m, 7.0, 0.0, 0, 50 * KX_DEG, 1, err, sizeof err) == -1);
    CHECK(kx_motion_change(m, 7.0, 2.0, 0, 50 * KX_DEG, 0.0, err, sizeof err) == -1);
    CHECK(kx_motion_change(m, 7.0, 0.3, 0, 60 * KX_DEG, 1, err, sizeof err) == -1); /* too fast */
    CHECK(strstr(err, "velocity") != NULL);
    CHECK(kx_motion_resume(m, 7.0, 1, err, sizeof err) == -1);                /* not paused */
    kx_motion_eval(m, 7.3, &after);
    CHECK(same_sample(&before, &after));
    /* pause, resume during the ramp-down, change, finish */
    CHECK(kx_motion_pause(m, 10.0, 1.5, err, sizeof err) == 0);
    CHECK(kx_motion_pause(m, 10.2, 1.5, err, sizeof err) == -1);              /* already */
    CHECK(kx_motion_resume(m, 10.7, 2.0, err, sizeof err) == 0);
    unsigned long rev1 = kx_motion_revision(m);
    CHECK(kx_motion_pause(m, 15.0, 1.0, err, sizeof err) == 0);
    CHECK(kx_motion_revision(m) != rev1);
    kx_motion_sample o;
    kx_motion_eval(m, 17.0, &o);
    CHECK(o.state == KX_MOTION_RESTING && o.a == 0.0 && o.nu == 0.0);
    CHECK_NEAR(o.theta, g0_pose(0, 50 * KX_DEG), 1e-12);
    /* while paused: the range moves the rest pose, the cycle waits for resume */
    CHECK(kx_motion_change(m, 17.5, 1.9, 5 * KX_DEG, 55 * KX_DEG, 1.0, err, sizeof err) == 0);
    kx_motion_eval(m, 19.0, &o);
    CHECK(o.state == KX_MOTION_RESTING && o.nu == 0.0);
    CHECK_NEAR(o.theta, g0_pose(5 * KX_DEG, 55 * KX_DEG), 1e-12);
    rev1 = kx_motion_revision(m);
    CHECK(kx_motion_resume(m, 19.0, 1.5, err, sizeof err) == 0);
    CHECK(kx_motion_revision(m) != rev1);
    kx_motion_eval(m, 21.0, &o);
    CHECK(o.state == KX_MOTION_WALKING && fabs(o.cycle_s - 1.9) < 1e-14 && o.phase == 0);
    CHECK(kx_motion_change(m, 25.0, 2.2, 0, 58 * KX_DEG, 2.0, err, sizeof err) == 0);
    rev1 = kx_motion_revision(m);
    CHECK(kx_motion_finish(m, 30.0, 2.0, err, sizeof err) == 0);
    CHECK(kx_motion_revision(m) != rev1);
    CHECK(kx_motion_end_time(m) == 32.0);
    kx_motion_eval(m, 32.0, &o);
    CHECK(fabs(o.theta_d) < 1e-12 && fabs(o.theta_dd) < 1e-12);
    CHECK_NEAR(o.theta, g0_pose(0, 58 * KX_DEG), 1e-12);
    kx_motion_eval(m, 120.0, &o);                      /* the script's phase b never came */
    CHECK(o.state == KX_MOTION_RESTING && o.phase == 0 && o.hi == 58 * KX_DEG);

    int ne;
    const kx_motion_event *ev = kx_motion_events(m, &ne);
    int nctl = 0;
    for (int i = 0; i < ne; i++) {
        if (i) CHECK(ev[i].t >= ev[i - 1].t);
        if (ev[i].kind == KX_MOTION_EV_CONTROL) nctl++;
        CHECK(ev[i].t <= 32.0);
        check_c2_at(m, ev[i].t, kx_motion_event_kind_name(ev[i].kind));
    }
    CHECK(nctl == 10);
    CHECK(ev[ne - 1].kind == KX_MOTION_EV_END && ev[ne - 1].t == 32.0);

    double e1, e2, e3;
    fd_check(m, 0.0, 33.0, 0.00293, &e1, &e2, &e3);
    printf("live: FD errors theta' %.2e, theta'' %.2e / %.2e\n", e1, e2, e3);
    CHECK(e1 < 1e-6 && e2 < 2e-4 && e3 < 1e-3);
    /* the nested transitions' u is the integral of nu */
    kx_motion_sample a, b;
    kx_motion_eval(m, 4.0, &a);
    kx_motion_eval(m, 9.0, &b);
    double uref = nu_integral(m, 4.0, 9.0, 200000);
    printf("live: u over the nested changes %.15f, Simpson %.15f (diff %.1e)\n",
           b.u - a.u, uref, b.u - a.u - uref);
    CHECK_NEAR(b.u - a.u, uref, 1e-12);
    kx_motion_eval(m, 10.0, &a);
    kx_motion_eval(m, 14.0, &b);
    CHECK_NEAR(b.u - a.u, nu_integral(m, 10.0, 14.0, 200000), 1e-12);
    /* bounds through every blend */
    int bad = 0;
    for (double t = 0.0; t <= 33.0; t += 0.0007) {
        kx_motion_eval(m, t, &o);
        if (o.theta < o.lo - 1e-12 || o.theta > o.hi + 1e-12) bad++;
        if (o.a < 0.0 || o.a > 1.0 + 1e-15 || o.nu < 0.0) bad++;
        if (o.lo < -1e-15 || o.hi > 60 * KX_DEG + 1e-15 || o.hi - o.lo < 40 * KX_DEG) bad++;
    }
    CHECK(bad == 0);
    kx_motion_free(m);

    /* too many overlapping transitions are refused */
    m = build(p, 1, 0);
    if (!m) return;
    int ok = 0;
    for (int i = 0; i < 40; i++)
        if (kx_motion_change(m, 3.0 + 0.01 * i, 2.0 + 0.01 * i, 0, (40 + 0.1 * i) * KX_DEG, 5.0,
                             err, sizeof err) == 0) ok++;
    CHECK(ok == KX_MOTION_MAX_NEST + 1);
    CHECK(strstr(err, "overlapping") != NULL);
    double jv, jd, jdd, worst = 0;
    for (int i = 0; i < ok; i++) {
        jump_at(m, 3.0 + 0.01 * i, &jv, &jd, &jdd);
        if (jdd > worst) worst = jdd;
        CHECK(jv < 1e-8 && jd < 1e-6 && jdd < 1e-4);
    }
    kx_motion_eval(m, 3.3, &a);
    kx_motion_eval(m, 3.0, &b);
    CHECK_NEAR(a.u - b.u, nu_integral(m, 3.0, 3.3, 20000), 1e-9);
    if (worst > max_jump_dd) max_jump_dd = worst;
    kx_motion_free(m);
}

/* ---- refusals of build ---- */

static void test_refusals(void)
{
    char err[512];
    kx_script s;
    kx_motion *m = NULL;
    kx_phase p[2] = { ph("a", 2.5, 0, 50, 10, 2, 0), ph("b", 2.0, 0, 55, 10, 0, 0) };
    script(&s, p, 2, 0);
    CHECK(kx_motion_build(&s, &curve, &m, err, sizeof err) == -1 && !m);
    CHECK(strstr(err, "phase 2 'b'") && strstr(err, "ramp_s"));
    p[1].ramp_s = 1.0;
    p[1].cycle_s = -1.0;
    CHECK(kx_motion_build(&s, &curve, &m, err, sizeof err) == -1);
    CHECK(strstr(err, "cycle_s") != NULL);
    p[1].cycle_s = 2.0;
    p[1].knee_lo = p[1].knee_hi;
    CHECK(kx_motion_build(&s, &curve, &m, err, sizeof err) == -1);
    p[1].knee_lo = 0.0;
    p[1].duration = NAN;
    CHECK(kx_motion_build(&s, &curve, &m, err, sizeof err) == -1);
    p[1].duration = 10.0;
    p[1].rest_s = -1.0;
    CHECK(kx_motion_build(&s, &curve, &m, err, sizeof err) == -1);
    p[1].rest_s = 0.0;
    s.nphases = 0;
    CHECK(kx_motion_build(&s, &curve, &m, err, sizeof err) == -1);
    s.nphases = 2;
    CHECK(kx_motion_build(&s, &curve, &m, err, sizeof err) == 0 && m);
    kx_motion_free(m);
    /* the same phase twice needs no ramp: ramp_s 0 accepted in a steady run */
    kx_phase q[2] = { ph("a", 2.5, 0, 50, 10, 0, 0), ph("a2", 2.5, 0, 50, 10, 0, 0) };
    script(&s, q, 2, 1);
    CHECK(kx_motion_build(&s, &curve, &m, err, sizeof err) == 0);
    kx_motion_free(m);
}

/* ---- cost and memory: many phases ---- */

static void test_scale(void)
{
    int n = 2000;
    kx_phase *p = calloc((size_t)n, sizeof *p);
    for (int i = 0; i < n; i++)
        p[i] = ph("p", 2.0 + 0.5 * (i % 3), 0, 45 + 5 * (i % 4), 6.0, 1.0, i % 10 == 9 ? 2.0 : 0);
    kx_motion *m = build(p, n, 0);
    if (m) {
        CHECK(kx_motion_nsegments(m) <= 8 * n);
        double T = kx_motion_end_time(m);
        kx_motion_cursor cur;
        kx_motion_cursor_init(&cur);
        kx_motion_sample o;
        int ns = 0;
        double sum = 0;
        clock_t c0 = clock();
        for (double t = 0.0; t <= T; t += 0.005, ns++) {
            kx_motion_eval_cursor(m, &cur, t, &o);
            sum += o.theta;
        }
        double sec = (double)(clock() - c0) / CLOCKS_PER_SEC;
        printf("scale: %d phases, %.0f s, %d segments, %d samples in %.3f s (%.0f ns/sample)\n",
               n, T, kx_motion_nsegments(m), ns, sec, 1e9 * sec / ns);
        CHECK(isfinite(sum));
        int ne;
        const kx_motion_event *ev = kx_motion_events(m, &ne);
        int order = 1;
        for (int i = 1; i < ne; i++) if (ev[i].t < ev[i - 1].t) order = 0;
        CHECK(order);
        for (int i = 0; i < ne; i += 97) check_c2_at(m, ev[i].t, "scale");
        kx_motion_free(m);
    }
    free(p);
}

int main(void)
{
    char err[512];
    if (kx_gait_builtin(KX_ASSET_DIR, "cgm23", &curve, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    test_script();
    test_steady();
    test_stop();
    test_stop_in_range();
    test_live();
    test_refusals();
    test_scale();
    printf("max |delta theta''| across all boundaries (t +- 1e-9 s): %.3e rad/s^2\n", max_jump_dd);
    return TEST_DONE();
}
