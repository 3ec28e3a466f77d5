/*
** kx_gait — periodic cubic spline of a knee-flexion curve (see kx_gait.h).
*/
#include "kx_gait.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

#define KX_GAIT_PI 3.14159265358979323846
#define DEG2RAD (KX_GAIT_PI / 180.0)

static int fail(char *err, size_t errsz, const char *fmt, ...)
{
    if (err && errsz) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, errsz, fmt, ap);
        va_end(ap);
    }
    return -1;
}

double kx_gait_seg_len(const kx_gait_curve *c, int seg)
{
    return seg + 1 < c->n ? c->u[seg + 1] - c->u[seg]
                          : c->u[0] + 1.0 - c->u[c->n - 1];
}

void kx_gait_eval_segment(const kx_gait_curve *c, int i, double s,
                          double *v, double *dv, double *ddv)
{
    double a = c->c0[i], b = c->c1[i], q = c->c2[i], d = c->c3[i];
    if (v)   *v = a + s * (b + s * (q + s * d));
    if (dv)  *dv = b + s * (2.0 * q + s * 3.0 * d);
    if (ddv) *ddv = 2.0 * q + s * 6.0 * d;
}

/*
** Solves the periodic spline system for the knot second derivatives M:
**   h[i-1] M[i-1] + 2 (h[i-1] + h[i]) M[i] + h[i] M[i+1] = r[i]   (indices
** mod n), a cyclic tridiagonal, symmetric and strictly diagonally dominant
** matrix: Thomas algorithm twice plus Sherman-Morrison for the corners.
*/
static void solve_cyclic(int n, const double *h, const double *r, double *M)
{
    double bb[KX_GAIT_MAX_KNOTS], gam[KX_GAIT_MAX_KNOTS];
    double z[KX_GAIT_MAX_KNOTS], w[KX_GAIT_MAX_KNOTS];
    const double corner = h[n - 1];          /* A[0][n-1] = A[n-1][0] */
    double b0 = 2.0 * (h[n - 1] + h[0]);
    double gamma = -b0;
    for (int i = 0; i < n; i++) {
        double hl = i ? h[i - 1] : h[n - 1];
        bb[i] = 2.0 * (hl + h[i]);
    }
    bb[0] -= gamma;
    bb[n - 1] -= corner * corner / gamma;
    /* forward sweep for both right-hand sides: r -> M, (gamma,0..,corner) -> z */
    double bet = bb[0];
    M[0] = r[0] / bet;
    z[0] = gamma / bet;
    for (int j = 1; j < n; j++) {
        gam[j] = h[j - 1] / bet;             /* super-diagonal of row j-1 */
        bet = bb[j] - h[j - 1] * gam[j];     /* sub-diagonal of row j */
        w[j] = j == n - 1 ? corner : 0.0;
        M[j] = (r[j] - h[j - 1] * M[j - 1]) / bet;
        z[j] = (w[j] - h[j - 1] * z[j - 1]) / bet;
    }
    for (int j = n - 2; j >= 0; j--) {
        M[j] -= gam[j + 1] * M[j + 1];
        z[j] -= gam[j + 1] * z[j + 1];
    }
    double fact = (M[0] + corner * M[n - 1] / gamma)
                / (1.0 + z[0] + corner * z[n - 1] / gamma);
    for (int j = 0; j < n; j++)
        M[j] -= fact * z[j];
}

static double wrap01(double p)
{
    p -= floor(p);
    return p >= 1.0 ? 0.0 : p;
}

/* Extrema of f and the bounds of |f'|, |f''| over all segments. */
static void find_extrema(kx_gait_curve *c)
{
    c->fmin = INFINITY;
    c->fmax = -INFINITY;
    c->dmax = 0.0;
    c->ddmax = 0.0;
    for (int i = 0; i < c->n; i++) {
        double h = kx_gait_seg_len(c, i);
        double cand[4] = { 0.0, h, -1.0, -1.0 };
        /* roots of f' = 3 c3 s^2 + 2 c2 s + c1, numerically stable form */
        double A = 3.0 * c->c3[i], B = 2.0 * c->c2[i], C = c->c1[i];
        if (A == 0.0) {
            if (B != 0.0)
                cand[2] = -C / B;
        } else {
            double disc = B * B - 4.0 * A * C;
            if (disc >= 0.0) {
                double q = -0.5 * (B + copysign(sqrt(disc), B));
                if (q != 0.0) {
                    cand[2] = q / A;
                    cand[3] = C / q;
                } else {
                    cand[2] = 0.0;
                }
            }
        }
        for (int k = 0; k < 4; k++) {
            double s = cand[k], v, dv, ddv;
            if (!(s >= 0.0 && s <= h))
                continue;
            kx_gait_eval_segment(c, i, s, &v, &dv, &ddv);
            if (v < c->fmin) { c->fmin = v; c->umin = wrap01(c->u[i] + s); }
            if (v > c->fmax) { c->fmax = v; c->umax = wrap01(c->u[i] + s); }
        }
        /* f' is quadratic: endpoints and its vertex; f'' linear: endpoints */
        double dcand[3] = { 0.0, h, c->c3[i] != 0.0 ? -c->c2[i] / (3.0 * c->c3[i]) : -1.0 };
        for (int k = 0; k < 3; k++) {
            double s = dcand[k], dv, ddv;
            if (!(s >= 0.0 && s <= h))
                continue;
            kx_gait_eval_segment(c, i, s, NULL, &dv, &ddv);
            if (fabs(dv) > c->dmax) c->dmax = fabs(dv);
            if (k < 2 && fabs(ddv) > c->ddmax) c->ddmax = fabs(ddv);
        }
    }
}

int kx_gait_build(const double *pct, const double *deg, int n,
                  kx_gait_curve *out, char *err, size_t errsz)
{
    if (!pct || !deg || !out)
        return fail(err, errsz, "gait curve: no samples given");
    if (n < KX_GAIT_MIN_SAMPLES)
        return fail(err, errsz, "gait curve: %d samples, at least %d needed",
                    n, KX_GAIT_MIN_SAMPLES);
    if (n > KX_GAIT_MAX_KNOTS)
        return fail(err, errsz, "gait curve: %d samples, at most %d allowed",
                    n, KX_GAIT_MAX_KNOTS);
    for (int i = 0; i < n; i++) {
        if (!isfinite(pct[i]))
            return fail(err, errsz, "gait curve: sample %d: cycle_pct is not a finite number", i + 1);
        if (!isfinite(deg[i]))
            return fail(err, errsz, "gait curve: sample %d (%g %%): value is not a finite number",
                        i + 1, pct[i]);
        if (pct[i] < 0.0 || pct[i] > 100.0)
            return fail(err, errsz, "gait curve: sample %d: cycle_pct %g outside [0, 100]",
                        i + 1, pct[i]);
        if (i > 0 && !(pct[i] > pct[i - 1]))
            return fail(err, errsz, "gait curve: sample %d: cycle_pct %g not greater than "
                        "the previous %g (must increase strictly)", i + 1, pct[i], pct[i - 1]);
        if (deg[i] < KX_GAIT_DEG_MIN || deg[i] > KX_GAIT_DEG_MAX)
            return fail(err, errsz, "gait curve: sample %d (%g %%): %g degrees outside "
                        "[%g, %g]", i + 1, pct[i], deg[i], KX_GAIT_DEG_MIN, KX_GAIT_DEG_MAX);
    }
    if (pct[0] > KX_GAIT_FIRST_PCT_MAX || pct[n - 1] < KX_GAIT_LAST_PCT_MIN)
        return fail(err, errsz, "gait curve: samples span %g..%g %%, must start at or "
                    "below %g %% and end at or above %g %% to cover the cycle",
                    pct[0], pct[n - 1], KX_GAIT_FIRST_PCT_MAX, KX_GAIT_LAST_PCT_MIN);

    /* knots: phases in cycles, values in rad; 100 % becomes phase 0 */
    kx_gait_curve *c = out;
    int m = 0;
    c->ends_merged = 0;
    c->end_gap = 0.0;
    int last = n;
    if (pct[n - 1] == 100.0) {
        last = n - 1;
        if (pct[0] == 0.0) {
            c->ends_merged = 1;
            c->end_gap = (deg[n - 1] - deg[0]) * DEG2RAD;
        } else {
            c->u[m] = 0.0;
            c->c0[m++] = deg[n - 1] * DEG2RAD;
        }
    }
    for (int i = 0; i < last; i++) {
        c->u[m] = pct[i] / 100.0;
        c->c0[m++] = deg[i] * DEG2RAD;
    }
    if (c->ends_merged)
        c->c0[0] = 0.5 * (deg[0] + deg[n - 1]) * DEG2RAD;
    c->n = m;
    c->nsamples = n;

    /* periodic spline: second derivatives M at the knots */
    double h[KX_GAIT_MAX_KNOTS], r[KX_GAIT_MAX_KNOTS], M[KX_GAIT_MAX_KNOTS];
    for (int i = 0; i < m; i++)
        h[i] = kx_gait_seg_len(c, i);
    for (int i = 0; i < m; i++) {
        int ip = (i + 1) % m, im = (i + m - 1) % m;
        r[i] = 6.0 * ((c->c0[ip] - c->c0[i]) / h[i]
                      - (c->c0[i] - c->c0[im]) / h[im]);
    }
    solve_cyclic(m, h, r, M);
    for (int i = 0; i < m; i++) {
        int ip = (i + 1) % m;
        c->c1[i] = (c->c0[ip] - c->c0[i]) / h[i] - h[i] * (2.0 * M[i] + M[ip]) / 6.0;
        c->c2[i] = 0.5 * M[i];
        c->c3[i] = (M[ip] - M[i]) / (6.0 * h[i]);
    }
    find_extrema(c);
    if (!(c->fmax - c->fmin >= KX_GAIT_MIN_RANGE_DEG * DEG2RAD))
        return fail(err, errsz, "gait curve: the curve moves only %g degrees (%g..%g), "
                    "at least %g needed to scale it", (c->fmax - c->fmin) / DEG2RAD,
                    c->fmin / DEG2RAD, c->fmax / DEG2RAD, KX_GAIT_MIN_RANGE_DEG);
    return 0;
}

void kx_gait_eval(const kx_gait_curve *c, double u,
                  double *v, double *dv, double *ddv)
{
    if (!isfinite(u)) {
        if (v) *v = NAN;
        if (dv) *dv = NAN;
        if (ddv) *ddv = NAN;
        return;
    }
    double w = u - floor(u);                 /* [0, 1], 1 only by rounding */
    if (w < c->u[0])
        w += 1.0;
    if (w >= c->u[0] + 1.0)
        w -= 1.0;
    int lo = 0, hi = c->n - 1;               /* largest i with u[i] <= w */
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (c->u[mid] <= w)
            lo = mid;
        else
            hi = mid - 1;
    }
    double s = w - c->u[lo];
    if (s < 0.0)
        s = 0.0;
    kx_gait_eval_segment(c, lo, s, v, dv, ddv);
}

void kx_gait_scaled(const kx_gait_curve *c, double u, double lo, double hi,
                    double *v, double *dv, double *ddv)
{
    double f, df, ddf;
    double k = (hi - lo) / (c->fmax - c->fmin);
    kx_gait_eval(c, u, &f, &df, &ddf);
    if (v) {
        double g = lo + k * (f - c->fmin);
        double gmin = fmin(lo, hi), gmax = fmax(lo, hi);
        if (g < gmin) g = gmin;              /* rounding only: f is in [fmin, fmax] */
        if (g > gmax) g = gmax;
        *v = isfinite(f) ? g : NAN;
    }
    if (dv) *dv = k * df;
    if (ddv) *ddv = k * ddf;
}

static int bad_period(double T, double *th, double *thd, double *thdd)
{
    if (T > 0.0 && isfinite(T))
        return 0;
    if (th) *th = NAN;
    if (thd) *thd = NAN;
    if (thdd) *thdd = NAN;
    return 1;
}

void kx_gait_at_time(const kx_gait_curve *c, double t, double T,
                     double *th, double *thd, double *thdd)
{
    if (bad_period(T, th, thd, thdd))
        return;
    double v, dv, ddv;
    kx_gait_eval(c, t / T, &v, &dv, &ddv);
    if (th) *th = v;
    if (thd) *thd = dv / T;
    if (thdd) *thdd = ddv / (T * T);
}

void kx_gait_scaled_at_time(const kx_gait_curve *c, double t, double T,
                            double lo, double hi,
                            double *th, double *thd, double *thdd)
{
    if (bad_period(T, th, thd, thdd))
        return;
    double v, dv, ddv;
    kx_gait_scaled(c, t / T, lo, hi, &v, &dv, &ddv);
    if (th) *th = v;
    if (thd) *thd = dv / T;
    if (thdd) *thdd = ddv / (T * T);
}

void kx_gait_rate_bounds(const kx_gait_curve *c, double T, double lo,
                         double hi, double *vel_max, double *acc_max)
{
    double k = fabs(hi - lo) / (c->fmax - c->fmin);
    if (vel_max) *vel_max = k * c->dmax / T;
    if (acc_max) *acc_max = k * c->ddmax / (T * T);
}
