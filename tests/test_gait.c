/* test_gait — the periodic knee curve (spline and Fourier kinds), its CSV
   loader and built-ins. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "kx_test.h"
#include "kx_base.h"
#include "kx_gait.h"
#include "kx_gait_csv.h"

#define D2R (KX_PI / 180.0)

static kx_gait_curve cgm;            /* 40 KB each: keep them off the stack */
static kx_gait_curve tmp;

/* A smooth periodic test function, degrees, and its derivatives per cycle. */
static double fn(double u, int k)
{
    double w1 = 2 * KX_PI, w2 = 4 * KX_PI;
    switch (k) {
    case 0: return 30 + 20 * sin(w1 * u) + 10 * cos(w2 * u);
    case 1: return 20 * w1 * cos(w1 * u) - 10 * w2 * sin(w2 * u);
    default: return -20 * w1 * w1 * sin(w1 * u) - 10 * w2 * w2 * cos(w2 * u);
    }
}

/* Value, slope, curvature continuous at every knot incl. the wrap (knot 0). */
static void check_continuity(const kx_gait_curve *c)
{
    double worst[3] = { 0, 0, 0 };
    for (int i = 0; i < c->n; i++) {
        int im = (i + c->n - 1) % c->n;
        double l[3], r[3];
        kx_gait_eval_segment(c, im, kx_gait_seg_len(c, im), &l[0], &l[1], &l[2]);
        kx_gait_eval_segment(c, i, 0.0, &r[0], &r[1], &r[2]);
        for (int k = 0; k < 3; k++)
            if (fabs(l[k] - r[k]) > worst[k])
                worst[k] = fabs(l[k] - r[k]);
    }
    CHECK(worst[0] <= 1e-9);
    CHECK(worst[1] <= 1e-9);
    CHECK(worst[2] <= 1e-9);
    printf("continuity at %d knots: |jump| value %.2e rad, slope %.2e rad/cycle, "
           "curvature %.2e rad/cycle^2\n", c->n, worst[0], worst[1], worst[2]);
}

/* Derivatives against central differences at points away from the knots. */
static void check_fd(const kx_gait_curve *c)
{
    double e1 = 0, e2 = 0, e3 = 0;
    for (int k = 0; k < 997; k++) {
        double u = (k + 0.37) / 997.0, h1 = 1e-6, h2 = 1e-4;
        int near = 0;
        for (int i = 0; i < c->n; i++)
            if (fabs(u - c->u[i]) < 2 * h2 || fabs(u - c->u[i] - 1) < 2 * h2)
                near = 1;
        if (near)
            continue;
        double v, dv, ddv, vp, vm, dp, dm;
        kx_gait_eval(c, u, &v, &dv, &ddv);
        kx_gait_eval(c, u + h1, &vp, &dp, NULL);
        kx_gait_eval(c, u - h1, &vm, &dm, NULL);
        e1 = fmax(e1, fabs((vp - vm) / (2 * h1) - dv));
        e2 = fmax(e2, fabs((dp - dm) / (2 * h1) - ddv));
        kx_gait_eval(c, u + h2, &vp, NULL, NULL);
        kx_gait_eval(c, u - h2, &vm, NULL, NULL);
        e3 = fmax(e3, fabs((vp - 2 * v + vm) / (h2 * h2) - ddv));
    }
    CHECK(e1 <= 1e-5 * (1 + c->dmax));
    CHECK(e2 <= 1e-5 * (1 + c->ddmax));
    CHECK(e3 <= 1e-4 * (1 + c->ddmax));
    printf("finite differences: |df| %.2e, |ddf| %.2e (from f'), %.2e (from f)\n", e1, e2, e3);
}

/* Dense sampling never beyond the analytic extrema, and comes within 1e-6. */
static void check_extrema(const kx_gait_curve *c)
{
    int N = 1000000;
    double smin = INFINITY, smax = -INFINITY, sd = 0, sdd = 0;
    for (int k = 0; k < N; k++) {
        double v, dv, ddv;
        kx_gait_eval(c, (double)k / N, &v, &dv, &ddv);
        smin = fmin(smin, v);
        smax = fmax(smax, v);
        sd = fmax(sd, fabs(dv));
        sdd = fmax(sdd, fabs(ddv));
    }
    CHECK(smax <= c->fmax);
    CHECK(smin >= c->fmin);
    CHECK(c->fmax - smax <= 1e-6);
    CHECK(smin - c->fmin <= 1e-6);
    CHECK(sd <= c->dmax * (1 + 1e-14));
    CHECK(c->dmax - sd <= 1e-6 * c->dmax);
    CHECK(sdd <= c->ddmax * (1 + 1e-14));
    CHECK(c->ddmax - sdd <= 1e-3 * c->ddmax);
    double v;
    kx_gait_eval(c, c->umax, &v, NULL, NULL);
    CHECK_NEAR(v, c->fmax, 1e-12);
    kx_gait_eval(c, c->umin, &v, NULL, NULL);
    CHECK_NEAR(v, c->fmin, 1e-12);
    CHECK(c->umin >= 0 && c->umin < 1 && c->umax >= 0 && c->umax < 1);
}

/* Scaled: never outside [lo, hi], hits both, derivatives scaled alike. */
static void check_scaled(const kx_gait_curve *c, double lo, double hi)
{
    double gmin = INFINITY, gmax = -INFINITY;
    int outside = 0;
    double k = (hi - lo) / (c->fmax - c->fmin);
    for (int i = 0; i < 200000; i++) {
        double u = i / 200000.0, g, dg, ddg, f, df, ddf;
        kx_gait_scaled(c, u, lo, hi, &g, &dg, &ddg);
        kx_gait_eval(c, u, &f, &df, &ddf);
        if (g < fmin(lo, hi) || g > fmax(lo, hi))
            outside++;
        gmin = fmin(gmin, g);
        gmax = fmax(gmax, g);
        if (i % 1000 == 0) {
            CHECK_NEAR(dg, k * df, 1e-12 * (1 + fabs(k * df)));
            CHECK_NEAR(ddg, k * ddf, 1e-12 * (1 + fabs(k * ddf)));
        }
    }
    CHECK(outside == 0);
    double g;
    kx_gait_scaled(c, c->umin, lo, hi, &g, NULL, NULL);
    CHECK_NEAR(g, lo, 1e-12);
    kx_gait_scaled(c, c->umax, lo, hi, &g, NULL, NULL);
    CHECK_NEAR(g, hi, 1e-12);
    CHECK_NEAR(gmin, fmin(lo, hi), 1e-6);
    CHECK_NEAR(gmax, fmax(lo, hi), 1e-6);
    /* at the extrema themselves, for many ranges: rounding never leaks out */
    unsigned x = 7;
    int leaks = 0;
    for (int i = 0; i < 2000; i++) {
        x = x * 1103515245u + 12345u;
        double a = (x >> 8) / 16777216.0 * 1.3 - 0.2;
        x = x * 1103515245u + 12345u;
        double b = a + 0.01 + (x >> 8) / 16777216.0 * 1.7;
        double ga, gb;
        kx_gait_scaled(c, c->umin, a, b, &ga, NULL, NULL);
        kx_gait_scaled(c, c->umax, a, b, &gb, NULL, NULL);
        leaks += ga < a || gb > b;
        kx_gait_scaled(c, c->umin, b, a, &ga, NULL, NULL);
        kx_gait_scaled(c, c->umax, b, a, &gb, NULL, NULL);
        leaks += ga > b || gb < a;
    }
    CHECK(leaks == 0);
}

static void test_synthetic(void)
{
    /* uniform, 0..99 % (no 100 %): through every knot, close to fn */
    double pct[200], deg[200];
    int n = 100;
    for (int i = 0; i < n; i++) {
        pct[i] = i;
        deg[i] = fn(i / 100.0, 0);
    }
    char err[256] = "";
    CHECK(kx_gait_build(pct, deg, n, &tmp, err, sizeof err) == 0);
    CHECK(tmp.n == 100 && !tmp.ends_merged);
    double worst = 0;
    for (int i = 0; i < n; i++) {
        double v;
        kx_gait_eval(&tmp, pct[i] / 100.0, &v, NULL, NULL);
        worst = fmax(worst, fabs(v - deg[i] * D2R));
    }
    CHECK(worst <= 1e-12);
    double e0 = 0, e1 = 0, e2 = 0;
    for (int k = 0; k < 10000; k++) {
        double u = k / 10000.0, v, dv, ddv;
        kx_gait_eval(&tmp, u, &v, &dv, &ddv);
        e0 = fmax(e0, fabs(v - fn(u, 0) * D2R));
        e1 = fmax(e1, fabs(dv - fn(u, 1) * D2R));
        e2 = fmax(e2, fabs(ddv - fn(u, 2) * D2R));
    }
    /* the classical spline error bounds at h = 0.01 (Hall & Meyer 1976):
       5/384 h^4, h^3/24, 3/8 h^2 times max |f''''| */
    double M4 = (20 * pow(2 * KX_PI, 4) + 10 * pow(4 * KX_PI, 4)) * D2R, hh = 0.01;
    CHECK(e0 <= 5.0 / 384 * pow(hh, 4) * M4);
    CHECK(e1 <= 1.0 / 24 * pow(hh, 3) * M4);
    CHECK(e2 <= 3.0 / 8 * hh * hh * M4);
    CHECK(e0 > 0);                    /* a spline, not the function itself */
    printf("synthetic sin: spline error value %.2e rad, slope %.2e, curvature %.2e\n",
           e0, e1, e2);
    check_continuity(&tmp);
    check_fd(&tmp);
    check_extrema(&tmp);

    /* wrapping: any real phase */
    for (int k = 0; k < 50; k++) {
        double u = k / 50.0 + 0.003, a, b, c, da, db, dc;
        kx_gait_eval(&tmp, u, &a, &da, NULL);
        kx_gait_eval(&tmp, u + 5, &b, &db, NULL);
        kx_gait_eval(&tmp, u - 3, &c, &dc, NULL);
        CHECK_NEAR(a, b, 1e-11);
        CHECK_NEAR(a, c, 1e-11);
        CHECK_NEAR(da, db, 1e-9);
        CHECK_NEAR(da, dc, 1e-9);
    }
    double v0, v1, vm;
    kx_gait_eval(&tmp, 0.0, &v0, NULL, NULL);
    kx_gait_eval(&tmp, 1.0, &v1, NULL, NULL);
    kx_gait_eval(&tmp, -1e-17, &vm, NULL, NULL);
    CHECK(v0 == v1);
    CHECK_NEAR(v0, vm, 1e-12);
    kx_gait_eval(&tmp, NAN, &v0, NULL, NULL);
    CHECK(isnan(v0));

    /* non-uniform knots, neither 0 nor 100 present: wrap segment 99.6 -> 100.7 */
    n = 0;
    for (double p = 0.7; p < 100; p += 1.3 + 0.9 * sin(p)) {
        pct[n] = p;
        deg[n++] = fn(p / 100.0, 0);
    }
    CHECK(n > 50);
    if (pct[n - 1] < 99.0) {
        pct[n - 1] = 99.5;
        deg[n - 1] = fn(0.995, 0);
    }
    CHECK(kx_gait_build(pct, deg, n, &tmp, err, sizeof err) == 0);
    CHECK(tmp.n == n);
    worst = 0;
    for (int i = 0; i < n; i++) {
        double v;
        kx_gait_eval(&tmp, pct[i] / 100.0, &v, NULL, NULL);
        worst = fmax(worst, fabs(v - deg[i] * D2R));
    }
    CHECK(worst <= 1e-12);
    check_continuity(&tmp);
    check_fd(&tmp);
    check_extrema(&tmp);
    check_scaled(&tmp, 0.2, 1.0);
    check_scaled(&tmp, 1.0, 0.2);     /* inverted range allowed */

    /* 100 % present without 0 %: 100 % becomes the knot at phase 0 */
    n = 0;
    for (int i = 1; i <= 97; i += 3) {
        pct[n] = i;
        deg[n++] = fn(i / 100.0, 0);
    }
    pct[n] = 100;
    deg[n++] = fn(1.0, 0) + 1.0;      /* deliberately off: must be passed exactly */
    CHECK(kx_gait_build(pct, deg, n, &tmp, err, sizeof err) == 0);
    CHECK(tmp.n == n && tmp.u[0] == 0.0 && !tmp.ends_merged);
    kx_gait_eval(&tmp, 0.0, &v0, NULL, NULL);
    kx_gait_eval(&tmp, 1.0, &v1, NULL, NULL);
    CHECK_NEAR(v0, deg[n - 1] * D2R, 1e-12);
    CHECK_NEAR(v1, deg[n - 1] * D2R, 1e-12);
    check_continuity(&tmp);
}

static int has(const char *s, const char *needle)
{
    if (strstr(s, needle))
        return 1;
    fprintf(stderr, "  message \"%s\" lacks \"%s\"\n", s, needle);
    return 0;
}

static void expect_build_fail(const double *pct, const double *deg, int n, const char *needle)
{
    char err[256] = "";
    CHECK(kx_gait_build(pct, deg, n, &tmp, err, sizeof err) == -1);
    CHECK(has(err, needle));
}

static void test_build_refusals(void)
{
    double pct[20], deg[20];
    for (int i = 0; i < 11; i++) {
        pct[i] = 10 * i;
        deg[i] = 10 + 20 * sin(i);
    }
    char err[256];
    CHECK(kx_gait_build(pct, deg, 11, &tmp, err, sizeof err) == 0);
    CHECK(tmp.ends_merged && tmp.n == 10);
    expect_build_fail(pct, deg, 7, "7 samples, at least 8");
    expect_build_fail(NULL, deg, 11, "no samples");
    double p2[20], d2[20];
    memcpy(p2, pct, sizeof pct);
    memcpy(d2, deg, sizeof deg);
    p2[5] = p2[4];
    expect_build_fail(p2, d2, 11, "sample 6: cycle_pct 40 not greater");
    p2[5] = 35;
    expect_build_fail(p2, d2, 11, "sample 6: cycle_pct 35 not greater");
    memcpy(p2, pct, sizeof pct);
    p2[10] = 100.5;
    expect_build_fail(p2, d2, 11, "sample 11: cycle_pct 100.5 outside [0, 100]");
    p2[0] = -1;
    p2[10] = 100;
    expect_build_fail(p2, d2, 11, "sample 1: cycle_pct -1 outside");
    p2[0] = 2;
    expect_build_fail(p2, d2, 11, "span 2..100 %");
    p2[0] = 0;
    expect_build_fail(p2, d2, 10, "span 0..90 %");
    p2[3] = INFINITY;
    expect_build_fail(p2, d2, 11, "sample 4: cycle_pct is not a finite");
    p2[3] = 30;
    d2[3] = NAN;
    expect_build_fail(p2, d2, 11, "sample 4 (30 %): value is not a finite");
    d2[3] = 120.5;
    expect_build_fail(p2, d2, 11, "120.5 degrees outside [-30, 120]");
    d2[3] = -30.5;
    expect_build_fail(p2, d2, 11, "-30.5 degrees outside");
    for (int i = 0; i < 11; i++)
        d2[i] = 15.0 + 0.001 * (i % 2);
    expect_build_fail(p2, d2, 11, "moves only");
    /* the limits themselves are accepted */
    for (int i = 0; i < 11; i++)
        d2[i] = i % 2 ? 120.0 : -30.0;
    d2[10] = -30.0;
    p2[0] = 1.0;
    p2[10] = 99.0;
    CHECK(kx_gait_build(p2, d2, 11, &tmp, err, sizeof err) == 0);
    /* ... and the spline may overshoot them between knots: fmax is the curve's own */
    CHECK(tmp.fmax >= 120.0 * D2R);
}

/* CGM23 as the spline kind (kx_gait_builtin_kind). */
static void test_cgm23(void)
{
    char err[512] = "";
    int rc = kx_gait_builtin_kind(KX_ASSET_DIR, NULL, KX_GAIT_SPLINE, 0, &cgm, err, sizeof err);
    CHECK(rc == 0);
    if (rc) {
        fprintf(stderr, "%s\n", err);
        return;
    }
    CHECK(cgm.kind == KX_GAIT_SPLINE && cgm.harmonics == 0);
    CHECK(cgm.n == 100 && cgm.ends_merged && cgm.nsamples == 101 && cgm.nfit == 100);
    CHECK(cgm.resid_max <= 1e-12);
    CHECK_NEAR(cgm.end_gap, (7.015 - 7.480) * D2R, 1e-12);
    /* through every sample of the file; 0 % and 100 % at the documented mean */
    FILE *fp = fopen(KX_ASSET_DIR "/gait/cgm23_spontaneous_sagittal.csv", "r");
    CHECK(fp != NULL);
    char line[1100];
    int rows = 0;
    double worst = 0;
    while (fp && fgets(line, sizeof line, fp)) {
        double p, d;
        if (line[0] == '#' || sscanf(line, "%lf,%lf", &p, &d) != 2)
            continue;
        double v, want = (p == 0 || p == 100) ? 0.5 * (7.480 + 7.015) : d;
        kx_gait_eval(&cgm, p / 100.0, &v, NULL, NULL);
        worst = fmax(worst, fabs(v - want * D2R));
        rows++;
    }
    if (fp)
        fclose(fp);
    CHECK(rows == 101);
    CHECK(worst <= 1e-12);
    double v;
    kx_gait_eval(&cgm, 0.0, &v, NULL, NULL);
    CHECK_NEAR(v / D2R, 7.2475, 1e-10);

    check_continuity(&cgm);
    check_fd(&cgm);
    check_extrema(&cgm);
    check_scaled(&cgm, 0.0, 60 * D2R);
    check_scaled(&cgm, 5 * D2R, 70 * D2R);

    /* landmarks: loading-response peak 21.7 at 12 %, stance minimum 9.7 at
       37 %, swing peak 64.8 at 72 % (the file's README) */
    double lr = -1, lru = 0, st = 1e9, stu = 0, sw = -1, swu = 0;
    for (int k = 0; k <= 100000; k++) {
        double u = k / 100000.0;
        kx_gait_eval(&cgm, u, &v, NULL, NULL);
        v /= D2R;
        if (u > 0.05 && u < 0.25 && v > lr) { lr = v; lru = u; }
        if (u > 0.25 && u < 0.50 && v < st) { st = v; stu = u; }
        if (u > 0.60 && u < 0.85 && v > sw) { sw = v; swu = u; }
    }
    CHECK_NEAR(lr, 21.7, 0.5);
    CHECK_NEAR(lru * 100, 12, 1.5);
    CHECK_NEAR(st, 9.7, 0.5);
    CHECK_NEAR(stu * 100, 37, 2.0);
    CHECK_NEAR(sw, 64.8, 0.5);
    CHECK_NEAR(swu * 100, 72, 1.0);
    CHECK_NEAR(cgm.fmax / D2R, sw, 1e-6);
    CHECK_NEAR(cgm.umax, swu, 1e-4);

    /* steady walking, 2.8 s cycle: time helpers against eval and differences */
    double T = 2.8, vel, acc;
    kx_gait_rate_bounds(&cgm, T, cgm.fmin, cgm.fmax, &vel, &acc);
    double svel = 0, sacc = 0;
    for (int k = 0; k < 280000; k++) {
        double t = k * 1e-5 + 3 * T, th, thd, thdd;
        kx_gait_at_time(&cgm, t, T, &th, &thd, &thdd);
        svel = fmax(svel, fabs(thd));
        sacc = fmax(sacc, fabs(thdd));
        if (k % 7919 == 0) {
            double f, df, ddf, tp, tm;
            kx_gait_eval(&cgm, t / T, &f, &df, &ddf);
            CHECK_NEAR(th, f, 1e-15);
            CHECK_NEAR(thd, df / T, 1e-12);
            CHECK_NEAR(thdd, ddf / (T * T), 1e-10);
            kx_gait_at_time(&cgm, t + 1e-6, T, &tp, NULL, NULL);
            kx_gait_at_time(&cgm, t - 1e-6, T, &tm, NULL, NULL);
            CHECK_NEAR((tp - tm) / 2e-6, thd, 1e-5);
        }
    }
    CHECK(svel <= vel * (1 + 1e-14) && vel - svel <= 1e-6 * vel);
    CHECK(sacc <= acc * (1 + 1e-14) && acc - sacc <= 1e-3 * acc);
    double th;
    kx_gait_at_time(&cgm, 1.0, 0.0, &th, NULL, NULL);
    CHECK(isnan(th));
    kx_gait_scaled_at_time(&cgm, 1.0, -2.0, 0, 1, &th, NULL, NULL);
    CHECK(isnan(th));
    /* scaled at time: onto [0, 60] degrees, the rate bounds scale with it */
    double lo = 0, hi = 60 * D2R, svel2 = 0, vel2, acc2;
    kx_gait_rate_bounds(&cgm, T, lo, hi, &vel2, &acc2);
    for (int k = 0; k < 28000; k++) {
        double thd;
        kx_gait_scaled_at_time(&cgm, k * 1e-4, T, lo, hi, &th, &thd, NULL);
        CHECK(th >= lo && th <= hi);
        svel2 = fmax(svel2, fabs(thd));
    }
    CHECK(svel2 <= vel2 * (1 + 1e-14) && vel2 - svel2 <= 1e-4 * vel2);
    CHECK_NEAR(vel2 / vel, (hi - lo) / (cgm.fmax - cgm.fmin), 1e-12);

    printf("CGM23 spline: min %.4f deg at %.3f %%, max %.4f deg at %.3f %%\n",
           cgm.fmin / D2R, cgm.umin * 100, cgm.fmax / D2R, cgm.umax * 100);
    printf("CGM23 spline landmarks: loading peak %.3f deg at %.3f %%, stance min %.3f deg at %.3f %%\n",
           lr, lru * 100, st, stu * 100);
    printf("CGM23 spline per cycle: max |f'| %.4f rad/cycle, max |f''| %.3f rad/cycle^2\n",
           cgm.dmax, cgm.ddmax);
    printf("CGM23 spline at T = 2.8 s: max |dtheta/dt| %.4f rad/s (%.2f deg/s), "
           "max |d2theta/dt2| %.4f rad/s^2 (%.1f deg/s^2)\n", vel, vel / D2R, acc, acc / D2R);
}

static void test_builtins(void)
{
    const char *names[] = { "schwartz2008_veryslow", "schwartz2008_slow", "schwartz2008_free",
                            "schwartz2008_fast", "schwartz2008_veryfast" };
    const double swing[] = { 44.7, -1, -1, -1, 61.9 };
    char err[512];
    double prev = 0;
    for (int i = 0; i < 5; i++) {
        err[0] = '\0';
        int rc = kx_gait_builtin(KX_ASSET_DIR, names[i], &tmp, err, sizeof err);
        CHECK(rc == 0);
        if (rc) {
            fprintf(stderr, "%s\n", err);
            continue;
        }
        CHECK(tmp.kind == KX_GAIT_FOURIER && tmp.harmonics == KX_GAIT_FOURIER_HARMONICS);
        CHECK(tmp.n == 0 && tmp.nfit == 50 && tmp.nsamples == 51 && tmp.ends_merged);
        CHECK(tmp.resid_max <= 0.2 * D2R);
        if (swing[i] > 0)
            CHECK_NEAR(tmp.fmax / D2R, swing[i], 0.6);
        CHECK(tmp.fmax > prev);           /* swing peak rises with speed */
        prev = tmp.fmax;
        printf("%s (Fourier K %d): min %.3f deg at %.2f %%, max %.3f deg at %.2f %%, "
               "residual RMS %.4f max %.4f deg\n", names[i], tmp.harmonics,
               tmp.fmin / D2R, tmp.umin * 100, tmp.fmax / D2R, tmp.umax * 100,
               tmp.resid_rms / D2R, tmp.resid_max / D2R);
    }
    CHECK(kx_gait_builtin(KX_ASSET_DIR, "cgm23", &tmp, err, sizeof err) == 0);
    CHECK(tmp.kind == KX_GAIT_FOURIER && tmp.harmonics == 15 && tmp.nfit == 100);
    CHECK(kx_gait_builtin_kind(KX_ASSET_DIR, "schwartz2008_free", KX_GAIT_SPLINE, 0, &tmp,
                               err, sizeof err) == 0);
    CHECK(tmp.kind == KX_GAIT_SPLINE && tmp.n == 50);
    check_continuity(&tmp);
    CHECK(kx_gait_builtin_kind(KX_ASSET_DIR, "cgm23", KX_GAIT_FOURIER, 40, &tmp,
                               err, sizeof err) == 0);
    CHECK(tmp.kind == KX_GAIT_FOURIER && tmp.harmonics == 40);
    CHECK(kx_gait_builtin_kind(KX_ASSET_DIR, "schwartz2008_free", KX_GAIT_FOURIER, 30, &tmp,
                               err, sizeof err) == KX_BAD_INPUT);
    CHECK(has(err, "30 Fourier harmonics need at least 63 samples (2K + 3), 50 given"));
    CHECK(kx_gait_builtin(KX_ASSET_DIR, "CGM23", &tmp, err, sizeof err) == KX_BAD_INPUT);
    CHECK(has(err, "unknown gait curve 'CGM23'"));
    CHECK(has(err, "cgm23, schwartz2008_veryslow, schwartz2008_slow, schwartz2008_free, "
                   "schwartz2008_fast, schwartz2008_veryfast"));
    CHECK(kx_gait_builtin(NULL, "cgm23", &tmp, err, sizeof err) == KX_BAD_INPUT);
    CHECK(has(err, "no asset directory"));
    CHECK(kx_gait_builtin("/nonexistent-kx", "schwartz2008_free", &tmp, err, sizeof err) == KX_BAD_INPUT);
    CHECK(has(err, "/nonexistent-kx/gait/schwartz2008_knee_by_speed.csv: cannot open"));
}

/* ---- CSV refusals ---- */

static char dir[256];

static const char *write_file(const char *name, const char *data, size_t len)
{
    static char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    if (f) {
        fwrite(data, 1, len, f);
        fclose(f);
    }
    return path;
}

static const char *write_text(const char *name, const char *text)
{
    return write_file(name, text, strlen(text));
}

/* Load fails, the message starts with "path:line:" (line > 0: that line) and contains needle. */
static void expect_csv_fail(const char *path, const char *column, int line, const char *needle)
{
    char err[512] = "", where[600];
    CHECK(kx_gait_csv_load(path, column, &tmp, err, sizeof err) == KX_BAD_INPUT);
    if (line > 0)
        snprintf(where, sizeof where, "%s:%d: ", path, line);
    else
        snprintf(where, sizeof where, "%s: ", path);
    CHECK(strncmp(err, where, strlen(where)) == 0 || has(err, where));
    CHECK(has(err, needle));
}

/* A good body: header on line 3, rows every 10 % from line 4 (line 4 + i at
   i*10 %); with bad != NULL row bad_row's value field is replaced by it. */
static void rows_with(char *buf, size_t size, const char *header, int bad_row, const char *bad)
{
    size_t len = (size_t)snprintf(buf, size, "# comment\n\n%s\n", header);
    for (int i = 0; i <= 10 && len < size; i++) {
        if (bad && i == bad_row)
            len += (size_t)snprintf(buf + len, size - len, "%d,%s,x%d\n", 10 * i, bad, i);
        else
            len += (size_t)snprintf(buf + len, size - len, "%d, %.3f ,x%d\n", 10 * i,
                                    20 + 15 * sin(0.6 * i), i);
    }
}

static void good_rows(char *buf, size_t size, const char *header)
{
    rows_with(buf, size, header, -1, NULL);
}

static void test_csv(void)
{
    snprintf(dir, sizeof dir, "/tmp/kx_test_gait_XXXXXX");
    if (!mkdtemp(dir)) {
        CHECK(!"mkdtemp");
        return;
    }
    char buf[8192], err[512];
    const char *p;

    /* good: comments, blank line, spaces, extra text column, default column name */
    good_rows(buf, sizeof buf, "cycle_pct,knee_deg,label");
    p = write_text("good.csv", buf);
    CHECK(kx_gait_csv_load(p, NULL, &tmp, err, sizeof err) == 0);
    /* the default: Fourier, K chosen as (10 - 3) / 2 = 3 for 10 fitted samples */
    CHECK(tmp.kind == KX_GAIT_FOURIER && tmp.harmonics == 3 && tmp.nfit == 10);
    CHECK(tmp.ends_merged && tmp.resid_max > 0 && tmp.resid_max < 5 * D2R);
    CHECK(kx_gait_csv_load_kind(p, NULL, KX_GAIT_FOURIER, 3, &tmp, err, sizeof err) == 0);
    CHECK(kx_gait_csv_load_kind(p, NULL, KX_GAIT_FOURIER, 4, &tmp, err, sizeof err) == KX_BAD_INPUT);
    CHECK(has(err, "column 'knee_deg': gait curve: 4 Fourier harmonics need at least 11 "
                   "samples (2K + 3), 10 given after merging 0 % and 100 %"));
    CHECK(kx_gait_csv_load_kind(p, NULL, 7, 0, &tmp, err, sizeof err) == KX_BAD_INPUT);
    CHECK(has(err, "unknown gait curve kind 7"));
    CHECK(kx_gait_csv_load_kind(p, NULL, KX_GAIT_SPLINE, 0, &tmp, err, sizeof err) == 0);
    CHECK(tmp.kind == KX_GAIT_SPLINE && tmp.n == 10 && tmp.ends_merged);
    double v;
    kx_gait_eval(&tmp, 0.3, &v, NULL, NULL);
    CHECK_NEAR(v / D2R, 20 + 15 * sin(1.8), 5e-4);   /* the file's %.3f rounding */
    /* CRLF line ends and a UTF-8 byte-order mark */
    {
        char crlf[8192];
        size_t k = 0;
        memcpy(crlf, "\xEF\xBB\xBF", 3);
        k = 3;
        for (const char *s = buf; *s; s++) {
            if (*s == '\n')
                crlf[k++] = '\r';
            crlf[k++] = *s;
        }
        p = write_file("crlf.csv", crlf, k);
        CHECK(kx_gait_csv_load(p, "knee_deg", &tmp, err, sizeof err) == 0);
    }
    /* the header's columns swapped around: found by name */
    p = write_text("order.csv",
                   "knee_deg,cycle_pct\n1,0\n5,12\n9,25\n14,40\n20,55\n30,70\n20,85\n8,95\n3,100\n");
    CHECK(kx_gait_csv_load(p, NULL, &tmp, err, sizeof err) == 0);
    CHECK(tmp.kind == KX_GAIT_FOURIER && tmp.harmonics == 2);
    CHECK(kx_gait_csv_load_kind(p, NULL, KX_GAIT_SPLINE, 0, &tmp, err, sizeof err) == 0);
    kx_gait_eval(&tmp, 0.55, &v, NULL, NULL);
    CHECK_NEAR(v / D2R, 20, 1e-10);

    /* missing, directory, empty, only comments */
    snprintf(buf, sizeof buf, "%s/none.csv", dir);
    expect_csv_fail(buf, NULL, 0, "cannot open: No such file");
    expect_csv_fail(dir, NULL, 0, "is a directory");
    p = write_text("empty.csv", "");
    expect_csv_fail(p, NULL, 0, "empty file");
    p = write_text("comments.csv", "# only\n\n  # comments\n");
    expect_csv_fail(p, NULL, 0, "empty file (no header row, only comments");
    /* binary garbage */
    {
        unsigned char bin[600];
        unsigned x = 12345;
        for (size_t i = 0; i < sizeof bin; i++) {
            x = x * 1103515245u + 12345u;
            bin[i] = (unsigned char)(x >> 16);
        }
        bin[0] = 'A';
        bin[1] = 'B';
        bin[2] = 0;
        p = write_file("garbage.csv", (const char *)bin, sizeof bin);
        expect_csv_fail(p, NULL, 1, "binary data (byte 0x00 at column 3)");
        const char nul[] = "cycle_pct,knee_deg\n0,1\n10,2\0\n";
        p = write_file("nul.csv", nul, sizeof nul - 1);
        expect_csv_fail(p, NULL, 3, "binary data (byte 0x00 at column 5)");
        p = write_text("cr.csv", "cycle_pct,knee_deg\r0,1\r10,2\r");
        expect_csv_fail(p, NULL, 1, "carriage return inside a line");
    }
    /* too long line */
    {
        char *lng = malloc(3000);
        if (!lng)
            return;
        int k = sprintf(lng, "cycle_pct,knee_deg\n# ");
        memset(lng + k, 'a', 1100);
        strcpy(lng + k + 1100, "\n0,1\n");
        p = write_text("long.csv", lng);
        expect_csv_fail(p, NULL, 2, "line longer than 1024 bytes");
        /* exactly the limit is fine (it is a comment) */
        k = sprintf(lng, "# ");
        memset(lng + k, 'a', KX_GAIT_CSV_MAX_LINE - 2);
        lng[KX_GAIT_CSV_MAX_LINE] = '\0';
        good_rows(buf, sizeof buf, "cycle_pct,knee_deg,label");
        strcat(lng, "\n");
        strcat(lng, buf);
        p = write_text("limit.csv", lng);
        CHECK(kx_gait_csv_load(p, NULL, &tmp, err, sizeof err) == 0);
        free(lng);
    }
    /* too many columns in the header; too many / too few fields in a row */
    {
        size_t len = (size_t)sprintf(buf, "# c\ncycle_pct,knee_deg");
        for (int i = 0; i < 70; i++)
            len += (size_t)sprintf(buf + len, ",c%d", i);
        strcpy(buf + len, "\n0,1\n");
        p = write_text("wide.csv", buf);
        expect_csv_fail(p, NULL, 2, "header has more than 64 columns");
    }
    p = write_text("fields.csv", "cycle_pct,knee_deg\n0,1\n10,2,3\n");
    expect_csv_fail(p, NULL, 3, "too many fields (3), the header (line 1) has 2 columns");
    p = write_text("fields2.csv", "cycle_pct,knee_deg,x\n0,1,a\n10,2\n");
    expect_csv_fail(p, NULL, 3, "too few fields (2)");
    {
        size_t len = (size_t)sprintf(buf, "cycle_pct,knee_deg\n0,1\n10");
        for (int i = 0; i < 80; i++)
            len += (size_t)sprintf(buf + len, ",%d", i);
        strcpy(buf + len, "\n");
        p = write_text("fields3.csv", buf);
        expect_csv_fail(p, NULL, 3, "too many fields (more than 64)");
    }
    /* missing and duplicated columns */
    good_rows(buf, sizeof buf, "cycle_pct,knee_mean_deg,label");
    p = write_text("mean.csv", buf);
    expect_csv_fail(p, NULL, 3, "no column 'knee_deg' in the header (columns: cycle_pct, "
                                "knee_mean_deg, label)");
    CHECK(kx_gait_csv_load(p, "knee_mean_deg", &tmp, err, sizeof err) == 0);
    good_rows(buf, sizeof buf, "pct,knee_deg,label");
    p = write_text("nopct.csv", buf);
    expect_csv_fail(p, NULL, 3, "no column 'cycle_pct'");
    good_rows(buf, sizeof buf, "cycle_pct,knee_deg,knee_deg");
    p = write_text("dup.csv", buf);
    expect_csv_fail(p, NULL, 3, "column 'knee_deg' appears twice");
    p = write_text("header.csv", "# c\ncycle_pct,knee_deg\n\n# nothing\n");
    expect_csv_fail(p, NULL, 0, "no data rows after the header (line 2)");

    /* numbers: line 4 + i holds i*10 % */
    const char *bad[] = { "abc", "", "12abc", "nan", "inf", "1e999", "0x", "1,5" };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        rows_with(buf, sizeof buf, "cycle_pct,knee_deg,label", 3, bad[i]);   /* line 7 */
        p = write_text("num.csv", buf);
        if (strcmp(bad[i], "1,5") == 0) {
            expect_csv_fail(p, NULL, 7, "too many fields");
        } else {
            char want[128];
            snprintf(want, sizeof want, "column 'knee_deg': '%s' is not a finite number", bad[i]);
            expect_csv_fail(p, NULL, 7, want);
        }
    }
    p = write_text("pctnum.csv", "cycle_pct,knee_deg\n0,1\n1O,2\n");
    expect_csv_fail(p, NULL, 3, "column 'cycle_pct': '1O' is not a finite number");

    /* the build's checks, with the line: order, range, count, coverage */
    good_rows(buf, sizeof buf, "cycle_pct,knee_deg,label");
    {
        char *l8 = strstr(buf, "\n40,");
        l8[1] = '3';                          /* 30 again on line 8 */
        p = write_text("order2.csv", buf);
        expect_csv_fail(p, NULL, 8, "column 'cycle_pct': 30 is not greater than 30 on line 7");
    }
    p = write_text("range.csv", "cycle_pct,knee_deg\n0,1\n10,2\n20,3\n101,4\n");
    expect_csv_fail(p, NULL, 5, "column 'cycle_pct': 101 outside [0, 100]");
    p = write_text("range2.csv", "cycle_pct,knee_deg\n0,1\n10,2\n20,-45\n30,4\n");
    expect_csv_fail(p, NULL, 4, "column 'knee_deg': -45 degrees outside [-30, 120]");
    p = write_text("few.csv", "#\ncycle_pct,knee_deg\n0,1\n20,2\n40,3\n60,4\n80,5\n100,1\n");
    expect_csv_fail(p, NULL, 0, "only 6 samples (lines 3..8), at least 8 needed");
    p = write_text("cover.csv", "cycle_pct,knee_deg\n5,1\n20,2\n30,3\n40,4\n50,5\n60,4\n70,3\n"
                                "100,1\n");
    expect_csv_fail(p, NULL, 2, "the first sample is at 5 %");
    p = write_text("cover2.csv", "cycle_pct,knee_deg\n0,1\n20,2\n30,3\n40,4\n50,5\n60,4\n70,3\n"
                                 "98,1\n");
    expect_csv_fail(p, NULL, 9, "the last sample is at 98 %");
    p = write_text("flat.csv", "cycle_pct,knee_deg\n0,5\n20,5\n30,5\n40,5\n50,5\n60,5\n70,5\n"
                               "100,5\n");
    expect_csv_fail(p, NULL, 0, "column 'knee_deg': gait curve: the curve moves only");
    CHECK(kx_gait_csv_load_kind(p, NULL, KX_GAIT_SPLINE, 0, &tmp, err, sizeof err) == KX_BAD_INPUT);
    CHECK(has(err, "the curve moves only 0 degrees"));

    /* clean up */
    const char *files[] = { "good.csv", "crlf.csv", "order.csv", "empty.csv", "comments.csv",
                            "garbage.csv", "nul.csv", "cr.csv", "long.csv", "limit.csv",
                            "wide.csv", "fields.csv", "fields2.csv", "fields3.csv", "mean.csv",
                            "nopct.csv", "dup.csv", "header.csv", "num.csv", "pctnum.csv",
                            "order2.csv", "range.csv", "range2.csv", "few.csv", "cover.csv",
                            "cover2.csv", "flat.csv" };
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        snprintf(buf, sizeof buf, "%s/%s", dir, files[i]);
        remove(buf);
    }
    CHECK(rmdir(dir) == 0);
}

/* ---- the Fourier kind ---- */

static kx_gait_curve fc;             /* CGM23, Fourier */
static kx_gait_curve sc;             /* CGM23, spline, for comparison */

/* The exact series of the synthetic tests, degrees, per cycle^k. */
static double series(double u, int k)
{
    double w1 = 2 * KX_PI, w3 = 6 * KX_PI;
    switch (k) {
    case 0: return 30 + 20 * sin(w1 * u) + 5 * cos(w3 * u);
    case 1: return 20 * w1 * cos(w1 * u) - 5 * w3 * sin(w3 * u);
    case 2: return -20 * w1 * w1 * sin(w1 * u) - 5 * w3 * w3 * cos(w3 * u);
    case 3: return -20 * pow(w1, 3) * cos(w1 * u) + 5 * pow(w3, 3) * sin(w3 * u);
    default: return 20 * pow(w1, 4) * sin(w1 * u) + 5 * pow(w3, 4) * cos(w3 * u);
    }
}

/* Max over a dense grid of |curve - series| for derivatives 0..4, each
   relative to (1 + max |series^(k)|). */
static double series_error(const kx_gait_curve *c)
{
    double worst = 0;
    for (int i = 0; i < 20011; i++) {
        double u = i / 20011.0, d[5];
        kx_gait_eval_derivs(c, u, 4, d);
        for (int k = 0; k <= 4; k++) {
            double want = series(u, k) * D2R, scale = 1 + 20 * pow(6 * KX_PI, k) * D2R;
            worst = fmax(worst, fabs(d[k] - want) / scale);
        }
    }
    return worst;
}

static void test_fourier_synthetic(void)
{
    static double pct[400], deg[400];
    char err[256] = "";
    /* 0..100 % at 1 %: ends agree, no drift; K = 15 recovers the series */
    for (int i = 0; i <= 100; i++) {
        pct[i] = i;
        deg[i] = series(i / 100.0, 0);
    }
    CHECK(kx_gait_build_fourier(pct, deg, 101, 15, &tmp, err, sizeof err) == 0);
    CHECK(tmp.kind == KX_GAIT_FOURIER && tmp.harmonics == 15 && tmp.n == 0);
    CHECK(tmp.nsamples == 101 && tmp.nfit == 100 && tmp.ends_merged);
    CHECK(fabs(tmp.end_gap) <= 1e-13);
    CHECK_NEAR(tmp.fa[0], 30 * D2R, 1e-10);
    CHECK_NEAR(tmp.fb[1], 20 * D2R, 1e-10);
    CHECK_NEAR(tmp.fa[3], 5 * D2R, 1e-10);
    double other = 0;
    for (int k = 1; k <= 15; k++) {
        if (k != 3) other = fmax(other, fabs(tmp.fa[k]));
        if (k != 1) other = fmax(other, fabs(tmp.fb[k]));
    }
    CHECK(other <= 1e-10);
    double e = series_error(&tmp);
    CHECK(e <= 1e-10);
    CHECK(tmp.resid_max <= 1e-12 && tmp.resid_rms <= tmp.resid_max);
    printf("Fourier synthetic, K 15: other coefficients %.1e rad, |f^(k) error| %.1e relative\n",
           other, e);
    /* the extrema of 30 + 20 sin + 5 cos 3: refined to the roots of f' */
    CHECK(fabs(series(tmp.umax, 1)) <= 1e-8);
    CHECK(fabs(series(tmp.umin, 1)) <= 1e-8);
    CHECK_NEAR(tmp.fmax, series(tmp.umax, 0) * D2R, 1e-10);

    /* a linear drift of 3 degrees over the cycle: exactly removed */
    for (int i = 0; i <= 100; i++)
        deg[i] = series(i / 100.0, 0) + 3.0 * i / 100.0;
    CHECK(kx_gait_build_fourier(pct, deg, 101, 15, &tmp, err, sizeof err) == 0);
    CHECK(tmp.ends_merged);
    CHECK_NEAR(tmp.end_gap, 3.0 * D2R, 1e-12);
    CHECK(series_error(&tmp) <= 1e-10);
    double a, b, da, db;
    kx_gait_eval(&tmp, 0.0, &a, &da, NULL);
    kx_gait_eval(&tmp, 1.0 - 1e-12, &b, &db, NULL);
    CHECK_NEAR(a, deg[0] * D2R, 1e-10);          /* 0 % keeps its value */
    CHECK_NEAR(a, b, 1e-10);                     /* the ends agree */
    /* without 100 % the same data are not corrected: the drift stays in the fit */
    CHECK(kx_gait_build_fourier(pct, deg, 100, 15, &tmp, err, sizeof err) == 0);
    CHECK(!tmp.ends_merged && tmp.end_gap == 0 && tmp.nfit == 100);
    CHECK(tmp.resid_rms > 0.1 * D2R);            /* a sawtooth is no 15-term series */

    /* non-uniform samples, neither 0 nor 100 %: still exact (least squares) */
    int n = 0;
    for (double p = 0.7; p < 100; p += 1.0 + 0.6 * sin(p)) {
        pct[n] = p;
        deg[n++] = series(p / 100.0, 0);
    }
    if (pct[n - 1] < 99.0) {
        pct[n] = 99.5;
        deg[n] = series(0.995, 0);
        n++;
    }
    CHECK(kx_gait_build_fourier(pct, deg, n, 0, &tmp, err, sizeof err) == 0);
    CHECK(tmp.harmonics == 15 && !tmp.ends_merged && tmp.nfit == n);
    e = series_error(&tmp);
    CHECK(e <= 1e-10);
    printf("Fourier synthetic, %d non-uniform samples: error %.1e relative\n", n, e);

    /* K = 60 at 0.5 %: the largest K, still exact */
    for (int i = 0; i <= 200; i++) {
        pct[i] = 0.5 * i;
        deg[i] = series(i / 200.0, 0);
    }
    CHECK(kx_gait_build_fourier(pct, deg, 201, 60, &tmp, err, sizeof err) == 0);
    CHECK(tmp.harmonics == 60);
    e = series_error(&tmp);
    CHECK(e <= 1e-10);
    printf("Fourier synthetic, K 60: error %.1e relative\n", e);
    check_extrema(&tmp);

    /* 100 % alone (no 0 %): used as phase 1 = 0, nothing dropped */
    n = 0;
    for (int i = 1; i <= 100; i++) {
        pct[n] = i;
        deg[n++] = series(i / 100.0, 0);
    }
    CHECK(kx_gait_build_fourier(pct, deg, n, 15, &tmp, err, sizeof err) == 0);
    CHECK(!tmp.ends_merged && tmp.nfit == 100);
    CHECK(series_error(&tmp) <= 1e-10);

    /* spline-only calls on a Fourier curve */
    double v;
    kx_gait_eval_segment(&tmp, 0, 0.0, &v, NULL, NULL);
    CHECK(isnan(v));
    CHECK(kx_gait_seg_len(&tmp, 0) == 0.0);
    double d[5] = { 1, 1, 1, 1, 1 };
    kx_gait_eval_derivs(&tmp, NAN, 4, d);
    CHECK(isnan(d[0]) && isnan(d[4]));
    d[0] = 1;
    kx_gait_eval_derivs(&tmp, 0.2, 5, d);
    CHECK(d[0] == 1);                            /* bad order: nothing written */
}

static void expect_fourier_fail(const double *pct, const double *deg, int n, int K,
                                const char *needle)
{
    char err[256] = "";
    CHECK(kx_gait_build_fourier(pct, deg, n, K, &tmp, err, sizeof err) == -1);
    CHECK(has(err, needle));
}

static void test_fourier_refusals(void)
{
    static double pct[400], deg[400];
    for (int i = 0; i <= 100; i++) {
        pct[i] = i;
        deg[i] = series(i / 100.0, 0);
    }
    expect_fourier_fail(pct, deg, 101, -1, "-1 Fourier harmonics, must be 1..60 (or 0");
    expect_fourier_fail(pct, deg, 101, 61, "61 Fourier harmonics, must be 1..60");
    /* 100 fitted samples: K = 48 needs 99, K = 49 needs 101 */
    char err[256];
    CHECK(kx_gait_build_fourier(pct, deg, 101, 48, &tmp, err, sizeof err) == 0);
    expect_fourier_fail(pct, deg, 101, 49, "49 Fourier harmonics need at least 101 samples "
                                           "(2K + 3), 100 given after merging 0 % and 100 %");
    /* few samples: 0 chooses (m - 3) / 2 */
    double p8[8] = { 0, 15, 30, 45, 60, 75, 90, 100 }, d8[8];
    for (int i = 0; i < 8; i++)
        d8[i] = series(p8[i] / 100.0, 0);
    CHECK(kx_gait_build_fourier(p8, d8, 8, 0, &tmp, err, sizeof err) == 0);
    CHECK(tmp.harmonics == 2 && tmp.nfit == 7);
    expect_fourier_fail(p8, d8, 8, 3, "3 Fourier harmonics need at least 9 samples");
    expect_fourier_fail(p8, d8, 8, 15, "15 Fourier harmonics need at least 33");
    /* the shared sample checks */
    expect_fourier_fail(p8, d8, 7, 0, "7 samples, at least 8");
    expect_fourier_fail(NULL, d8, 8, 0, "no samples");
    p8[3] = 30;
    expect_fourier_fail(p8, d8, 8, 0, "sample 4: cycle_pct 30 not greater");
    p8[3] = 45;
    d8[2] = NAN;
    expect_fourier_fail(p8, d8, 8, 0, "sample 3 (30 %): value is not a finite");
    d8[2] = 130;
    expect_fourier_fail(p8, d8, 8, 0, "130 degrees outside [-30, 120]");
    for (int i = 0; i < 8; i++)
        d8[i] = 12.0 + 0.01 * (i % 2);
    expect_fourier_fail(p8, d8, 8, 0, "the curve moves only");
    /* samples bunched at both ends, a 98 % hole: ill-conditioned for K = 15 */
    int n = 0;
    for (int i = 0; i <= 20; i++) {
        pct[n] = 0.05 * i;
        deg[n++] = 20 + i;
    }
    for (int i = 0; i <= 20; i++) {
        pct[n] = 99 + 0.05 * i;
        deg[n++] = 40 - i;
    }
    expect_fourier_fail(pct, deg, n, 15, "too unevenly spread for 15 Fourier harmonics");
}

/* Continuity of f..f''' across the wrap (and, for contrast, the spline's
   jump of f''' at its knots). */
static void check_wrap(const kx_gait_curve *c)
{
    double h = 1e-7, lo[5], hi[5], z[5], worst = 0;
    kx_gait_eval_derivs(c, -h, 4, lo);
    kx_gait_eval_derivs(c, h, 4, hi);
    kx_gait_eval_derivs(c, 0.0, 4, z);
    double scale[4] = { 1, c->dmax, c->ddmax, c->ddmax * 100 };
    for (int m = 0; m < 4; m++) {
        /* across 2h the m-th derivative changes by 2h f^(m+1)(0) + O(h^2) */
        double jump = hi[m] - lo[m] - 2 * h * z[m + 1];
        CHECK(fabs(jump) <= 1e-9 * scale[m]);
        worst = fmax(worst, fabs(jump) / scale[m]);
    }
    printf("across the wrap: f..f''' continuous to %.1e (relative)\n", worst);
}

static void test_fourier_cgm23(void)
{
    char err[512] = "";
    int rc = kx_gait_builtin(KX_ASSET_DIR, NULL, &fc, err, sizeof err);
    CHECK(rc == 0);
    if (rc) {
        fprintf(stderr, "%s\n", err);
        return;
    }
    CHECK(kx_gait_builtin_kind(KX_ASSET_DIR, NULL, KX_GAIT_SPLINE, 0, &sc, err,
                               sizeof err) == 0);
    CHECK(fc.kind == KX_GAIT_FOURIER && fc.harmonics == 15 && fc.nfit == 100);
    CHECK(fc.ends_merged && fc.nsamples == 101);
    CHECK_NEAR(fc.end_gap, (7.015 - 7.480) * D2R, 1e-12);

    /* residuals, recomputed from the file with the drift correction */
    FILE *fp = fopen(KX_ASSET_DIR "/gait/cgm23_spontaneous_sagittal.csv", "r");
    CHECK(fp != NULL);
    char line[1100];
    int rows = 0;
    double ss = 0, mx = 0, sdmax = 0;
    while (fp && fgets(line, sizeof line, fp)) {
        double p, d, sd;
        if (line[0] == '#' || sscanf(line, "%lf,%lf,%lf", &p, &d, &sd) != 3)
            continue;
        rows++;
        sdmax = fmax(sdmax, sd);
        if (p == 100)
            continue;
        double v, want = (d - (7.015 - 7.480) * p / 100) * D2R;
        kx_gait_eval(&fc, p / 100.0, &v, NULL, NULL);
        ss += (v - want) * (v - want);
        mx = fmax(mx, fabs(v - want));
        /* far inside the data's SD band, against the raw data too */
        CHECK(fabs(v / D2R - d) <= 0.2 + 0.5);
    }
    if (fp)
        fclose(fp);
    CHECK(rows == 101);
    CHECK_NEAR(sqrt(ss / 100), fc.resid_rms, 1e-12);
    CHECK_NEAR(mx, fc.resid_max, 1e-12);
    CHECK(fc.resid_max <= 0.2 * D2R);
    CHECK(fc.resid_rms <= 0.05 * D2R);
    CHECK(fc.resid_max < 0.1 * sdmax * D2R);
    double v0;
    kx_gait_eval(&fc, 0.0, &v0, NULL, NULL);
    CHECK_NEAR(v0 / D2R, 7.480, 0.05);           /* 0 % keeps its own value */

    /* derivatives against finite differences, f' .. f'''' */
    double e[4] = { 0, 0, 0, 0 }, dm[5] = { 1, fc.dmax, fc.ddmax, 0, 0 };
    for (int k = 0; k < 997; k++) {
        double u = (k + 0.37) / 997.0, h = 1e-6, d[5], dp[5], dn[5];
        kx_gait_eval_derivs(&fc, u, 4, d);
        kx_gait_eval_derivs(&fc, u + h, 4, dp);
        kx_gait_eval_derivs(&fc, u - h, 4, dn);
        for (int m = 0; m < 4; m++) {
            e[m] = fmax(e[m], fabs((dp[m] - dn[m]) / (2 * h) - d[m + 1]));
            dm[m + 1] = fmax(dm[m + 1], fabs(d[m + 1]));
        }
        double v, dv, ddv;
        kx_gait_eval(&fc, u, &v, &dv, &ddv);
        CHECK(v == d[0] && dv == d[1] && ddv == d[2]);
    }
    for (int m = 0; m < 4; m++)
        CHECK(e[m] <= 1e-6 * dm[m + 1]);
    printf("Fourier CGM23 finite differences: f' %.1e, f'' %.1e, f''' %.1e, f'''' %.1e "
           "(max |f'''| %.3g, |f''''| %.3g per cycle^k)\n", e[0], e[1], e[2], e[3], dm[3], dm[4]);

    check_wrap(&fc);
    /* the spline's f''' jumps at the wrap knot (what the Fourier kind removes) */
    double l3[4], r3[4];
    kx_gait_eval_derivs(&sc, -1e-9, 3, l3);
    kx_gait_eval_derivs(&sc, 1e-9, 3, r3);
    CHECK(fabs(l3[3] - r3[3]) > 10.0);
    /* and at the 1 % knots: the largest jump */
    double jmax = 0;
    for (int i = 1; i < sc.n; i++) {
        kx_gait_eval_derivs(&sc, sc.u[i] - 1e-9, 3, l3);
        kx_gait_eval_derivs(&sc, sc.u[i] + 1e-9, 3, r3);
        jmax = fmax(jmax, fabs(l3[3] - r3[3]));
    }
    printf("spline f''' jumps up to %.3g rad/cycle^3 at its knots; Fourier max |f'''| %.3g\n",
           jmax, dm[3]);
    CHECK(jmax > 0.5 * dm[3]);

    check_extrema(&fc);
    /* the refinement: f' = 0 at the extrema, nothing higher right around them */
    double d[3];
    kx_gait_eval(&fc, fc.umax, NULL, &d[1], &d[2]);
    CHECK(fabs(d[1]) <= 1e-9 * fc.dmax && d[2] < 0);
    kx_gait_eval(&fc, fc.umin, NULL, &d[1], &d[2]);
    CHECK(fabs(d[1]) <= 1e-9 * fc.dmax && d[2] > 0);
    double near = -INFINITY, nearmin = INFINITY;
    for (int k = -20000; k <= 20000; k++) {
        double v;
        kx_gait_eval(&fc, fc.umax + k * 1e-9, &v, NULL, NULL);
        near = fmax(near, v);
        kx_gait_eval(&fc, fc.umin + k * 1e-9, &v, NULL, NULL);
        nearmin = fmin(nearmin, v);
    }
    CHECK(near <= fc.fmax && fc.fmax - near <= 1e-12);
    CHECK(nearmin >= fc.fmin && nearmin - fc.fmin <= 1e-12);
    /* extrema of f', f'' by dense sampling, to 1e-9 relative */
    double sd = 0, sdd = 0;
    for (int k = 0; k < 1000000; k++) {
        double dv, ddv;
        kx_gait_eval(&fc, k / 1e6, NULL, &dv, &ddv);
        sd = fmax(sd, fabs(dv));
        sdd = fmax(sdd, fabs(ddv));
    }
    CHECK(sd <= fc.dmax && fc.dmax - sd <= 1e-8 * fc.dmax);
    CHECK(sdd <= fc.ddmax && fc.ddmax - sdd <= 1e-8 * fc.ddmax);
    check_scaled(&fc, 0.0, 60 * D2R);
    check_scaled(&fc, 5 * D2R, 70 * D2R);
    check_scaled(&fc, 70 * D2R, 5 * D2R);

    /* landmarks (the file's README), within 0.5 degrees after the drift */
    double lr = -1, lru = 0, st = 1e9, stu = 0, sw = -1, swu = 0, v;
    for (int k = 0; k <= 100000; k++) {
        double u = k / 100000.0;
        kx_gait_eval(&fc, u, &v, NULL, NULL);
        v /= D2R;
        if (u > 0.05 && u < 0.25 && v > lr) { lr = v; lru = u; }
        if (u > 0.25 && u < 0.50 && v < st) { st = v; stu = u; }
        if (u > 0.60 && u < 0.85 && v > sw) { sw = v; swu = u; }
    }
    CHECK_NEAR(lr, 21.7, 0.5);
    CHECK_NEAR(lru * 100, 12, 1.5);
    CHECK_NEAR(st, 9.7, 0.5);
    CHECK_NEAR(stu * 100, 37, 2.0);
    CHECK_NEAR(sw, 64.8, 0.5);
    CHECK_NEAR(swu * 100, 72, 1.0);
    CHECK_NEAR(fc.fmax / D2R, sw, 1e-6);
    CHECK_NEAR(fc.umax, swu, 1e-4);

    /* steady walking at 2.8 s: the time helpers and the rate bounds */
    double T = 2.8, vel, acc, svel = 0, sacc = 0;
    kx_gait_rate_bounds(&fc, T, fc.fmin, fc.fmax, &vel, &acc);
    for (int k = 0; k < 280000; k++) {
        double t = k * 1e-5 + 3 * T, th, thd, thdd, f, df, ddf;
        kx_gait_at_time(&fc, t, T, &th, &thd, &thdd);
        svel = fmax(svel, fabs(thd));
        sacc = fmax(sacc, fabs(thdd));
        if (k % 7919 == 0) {
            kx_gait_eval(&fc, t / T, &f, &df, &ddf);
            CHECK_NEAR(th, f, 1e-15);
            CHECK_NEAR(thd, df / T, 1e-12);
            CHECK_NEAR(thdd, ddf / (T * T), 1e-10);
        }
    }
    CHECK(svel <= vel && vel - svel <= 1e-6 * vel);
    CHECK(sacc <= acc && acc - sacc <= 1e-6 * acc);
    double lo = 0, hi = 60 * D2R, vel2, acc2, th, thd;
    kx_gait_rate_bounds(&fc, T, lo, hi, &vel2, &acc2);
    CHECK_NEAR(vel2 / vel, (hi - lo) / (fc.fmax - fc.fmin), 1e-12);
    for (int k = 0; k < 28000; k++) {
        kx_gait_scaled_at_time(&fc, k * 1e-4, T, lo, hi, &th, &thd, NULL);
        CHECK(th >= lo && th <= hi && fabs(thd) <= vel2);
    }
    /* the discrete second difference at dt = 2.5 ms against f'': the point of
       the Fourier kind (the spline's error is O(dt * jerk jump)) */
    double dt = 2.5e-3, ef = 0, es = 0;
    for (int k = 0; k < 11200; k++) {
        double t = k * 2.5e-4, a0, ap, am, aa, b0, bp, bm, bb;
        kx_gait_at_time(&fc, t, T, &a0, NULL, &aa);
        kx_gait_at_time(&fc, t + dt, T, &ap, NULL, NULL);
        kx_gait_at_time(&fc, t - dt, T, &am, NULL, NULL);
        kx_gait_at_time(&sc, t, T, &b0, NULL, &bb);
        kx_gait_at_time(&sc, t + dt, T, &bp, NULL, NULL);
        kx_gait_at_time(&sc, t - dt, T, &bm, NULL, NULL);
        ef = fmax(ef, fabs((ap - 2 * a0 + am) / (dt * dt) - aa));
        es = fmax(es, fabs((bp - 2 * b0 + bm) / (dt * dt) - bb));
    }
    CHECK(ef <= 1e-3 * acc);
    CHECK(es > 5 * ef);
    printf("second difference at dt 2.5 ms vs theta'': Fourier %.2e rad/s^2 (%.4f %% of max), "
           "spline %.2e (%.3f %%)\n", ef, 100 * ef / acc, es, 100 * es / acc);

    printf("CGM23 Fourier K %d: residual RMS %.4f deg, max %.4f deg\n", fc.harmonics,
           fc.resid_rms / D2R, fc.resid_max / D2R);
    printf("CGM23 Fourier: min %.4f deg at %.3f %%, max %.4f deg at %.3f %%, at 0 %% %.4f deg\n",
           fc.fmin / D2R, fc.umin * 100, fc.fmax / D2R, fc.umax * 100, v0 / D2R);
    printf("CGM23 Fourier landmarks: loading peak %.3f deg at %.3f %%, stance min %.3f deg "
           "at %.3f %%, swing peak %.3f at %.3f %%\n", lr, lru * 100, st, stu * 100, sw, swu * 100);
    printf("CGM23 Fourier per cycle: max |f'| %.4f rad/cycle, max |f''| %.3f rad/cycle^2\n",
           fc.dmax, fc.ddmax);
    printf("CGM23 Fourier at T = 2.8 s: max |dtheta/dt| %.4f rad/s (%.2f deg/s), "
           "max |d2theta/dt2| %.4f rad/s^2 (%.1f deg/s^2)\n", vel, vel / D2R, acc, acc / D2R);
}

int main(void)
{
    test_synthetic();
    test_build_refusals();
    test_cgm23();
    test_fourier_synthetic();
    test_fourier_refusals();
    test_fourier_cgm23();
    test_builtins();
    test_csv();
    return TEST_DONE();
}
