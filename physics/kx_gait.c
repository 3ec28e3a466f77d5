/*
** kx_gait — a periodic knee-flexion curve: cubic spline or truncated
** Fourier series (see kx_gait.h).
*/
#include "kx_gait.h"
#include "kx_base.h"

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>


#define fail kx_fail       /* kx_base.h: the one formatter */

double kx_gait_seg_len(const kx_gait_curve *c, int seg)
{
    if (c->kind != KX_GAIT_SPLINE || seg < 0 || seg >= c->n)
        return 0.0;
    return seg + 1 < c->n ? c->u[seg + 1] - c->u[seg]
                          : c->u[0] + 1.0 - c->u[c->n - 1];
}

void kx_gait_eval_segment(const kx_gait_curve *c, int i, double s,
                          double *v, double *dv, double *ddv)
{
    if (c->kind != KX_GAIT_SPLINE || i < 0 || i >= c->n) {
        if (v) *v = NAN;
        if (dv) *dv = NAN;
        if (ddv) *ddv = NAN;
        return;
    }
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

/* The checks both builders make on the samples (see kx_gait.h). */
static int check_samples(const double *pct, const double *deg, int n,
                         const void *out, char *err, size_t errsz)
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
    return 0;
}

static int check_range(const kx_gait_curve *c, char *err, size_t errsz)
{
    if (!(c->fmax - c->fmin >= KX_GAIT_MIN_RANGE_DEG * KX_DEG))
        return fail(err, errsz, "gait curve: the curve moves only %g degrees (%g..%g), "
                    "at least %g needed to scale it", (c->fmax - c->fmin) / KX_DEG,
                    c->fmin / KX_DEG, c->fmax / KX_DEG, KX_GAIT_MIN_RANGE_DEG);
    return 0;
}

int kx_gait_build(const double *pct, const double *deg, int n,
                  kx_gait_curve *out, char *err, size_t errsz)
{
    if (check_samples(pct, deg, n, out, err, errsz) != 0)
        return -1;

    /* knots: phases in cycles, values in rad; 100 % becomes phase 0 */
    kx_gait_curve *c = out;
    int m = 0;
    c->kind = KX_GAIT_SPLINE;
    c->harmonics = 0;
    for (int k = 0; k <= KX_GAIT_FOURIER_MAX_HARMONICS; k++)
        c->fa[k] = c->fb[k] = 0.0;
    c->ends_merged = 0;
    c->end_gap = 0.0;
    int last = n;
    if (pct[n - 1] == 100.0) {
        last = n - 1;
        if (pct[0] == 0.0) {
            c->ends_merged = 1;
            c->end_gap = (deg[n - 1] - deg[0]) * KX_DEG;
        } else {
            c->u[m] = 0.0;
            c->c0[m++] = deg[n - 1] * KX_DEG;
        }
    }
    for (int i = 0; i < last; i++) {
        c->u[m] = pct[i] / 100.0;
        c->c0[m++] = deg[i] * KX_DEG;
    }
    if (c->ends_merged)
        c->c0[0] = 0.5 * (deg[0] + deg[n - 1]) * KX_DEG;
    c->n = m;
    c->nsamples = n;
    if (m < KX_GAIT_MIN_SAMPLES - 1)          /* cannot happen (checked); tells the compiler */
        return fail(err, errsz, "gait curve: %d knots", m);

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
    c->nfit = m;
    double ss = 0.0, mx = 0.0;
    for (int i = 0; i < m; i++) {
        double v;
        kx_gait_eval(c, c->u[i], &v, NULL, NULL);
        ss += (v - c->c0[i]) * (v - c->c0[i]);
        mx = fmax(mx, fabs(v - c->c0[i]));
    }
    c->resid_rms = sqrt(ss / m);
    c->resid_max = mx;
    return check_range(c, err, errsz);
}

/* ---- evaluation ---- */

/* Spline: the segment holding phase u (finite) and the offset into it. */
static int spline_locate(const kx_gait_curve *c, double u, double *s)
{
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
    *s = w - c->u[lo];
    if (*s < 0.0)
        *s = 0.0;
    return lo;
}

/*
** Fourier: derivatives 0..order (<= 4) of the series at phase u (finite).
** cos/sin of k theta by the angle-addition recurrence from cos/sin theta
** (error growing like k eps, covered by fourier_pad).  Derivative m of
** a cos(k th) + b sin(k th) is w^m (a cos(k th + m pi/2) + b sin(k th + m pi/2)),
** w = 2 pi k.
*/
static void fourier_derivs(const kx_gait_curve *c, double u, int order, double *d)
{
    double w = u - floor(u);
    double th = 2.0 * KX_PI * w;
    double c1 = cos(th), s1 = sin(th), ck = 1.0, sk = 0.0;
    double acc[5] = { c->fa[0], 0.0, 0.0, 0.0, 0.0 };
    for (int k = 1; k <= c->harmonics; k++) {
        double cn = ck * c1 - sk * s1;
        sk = sk * c1 + ck * s1;
        ck = cn;
        double a = c->fa[k], b = c->fb[k];
        double p = a * ck + b * sk;          /* orders 0, 2, 4 (signs +, -, +) */
        double q = b * ck - a * sk;          /* orders 1, 3 (signs +, -) */
        double om = 2.0 * KX_PI * k, wm = 1.0;
        for (int m = 0; m <= order; m++) {
            double t = (m & 1) ? q : p;
            if (m == 2 || m == 3)
                t = -t;
            acc[m] += wm * t;
            wm *= om;
        }
    }
    for (int m = 0; m <= order; m++)
        d[m] = acc[m];
}

void kx_gait_eval_derivs(const kx_gait_curve *c, double u, int order, double *d)
{
    if (order < 0 || order > 4 || !d)
        return;
    if (!isfinite(u)) {
        for (int m = 0; m <= order; m++)
            d[m] = NAN;
        return;
    }
    if (c->kind == KX_GAIT_FOURIER) {
        fourier_derivs(c, u, order, d);
        return;
    }
    double s, v, dv, ddv;
    int i = spline_locate(c, u, &s);
    kx_gait_eval_segment(c, i, s, &v, &dv, &ddv);
    double all[5] = { v, dv, ddv, 6.0 * c->c3[i], 0.0 };
    for (int m = 0; m <= order; m++)
        d[m] = all[m];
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
    if (c->kind == KX_GAIT_FOURIER) {
        double d[3];
        fourier_derivs(c, u, 2, d);
        if (v) *v = d[0];
        if (dv) *dv = d[1];
        if (ddv) *ddv = d[2];
        return;
    }
    double s;
    int i = spline_locate(c, u, &s);
    kx_gait_eval_segment(c, i, s, v, dv, ddv);
}

/* ---- the Fourier fit ---- */

/*
** A bound on the rounding error of fourier_derivs for derivative m: each
** term's cos/sin carry about (k + 1) eps from the recurrence, the sums a
** few eps more; taken generously (x16).
*/
static double fourier_pad(const kx_gait_curve *c, int m)
{
    double s = m == 0 ? 4.0 * fabs(c->fa[0]) : 0.0;
    for (int k = 1; k <= c->harmonics; k++)
        s += (k + 1.0) * pow(2.0 * KX_PI * k, m) * (fabs(c->fa[k]) + fabs(c->fb[k]));
    return 16.0 * DBL_EPSILON * s;
}

/*
** A root of derivative m + 1 (g) in [a, b] by safeguarded Newton (g' is
** derivative m + 2): Newton steps while they stay inside the bracket and
** shrink fast enough, bisection otherwise (Numerical Recipes' rtsafe).
** Without a sign change in [a, b] returns x0 (the grid point).
*/
static double refine_root(const kx_gait_curve *c, int m, double a, double b, double x0)
{
    double d[5];
    kx_gait_eval_derivs(c, a, m + 1, d);
    double ga = d[m + 1];
    kx_gait_eval_derivs(c, b, m + 1, d);
    double gb = d[m + 1];
    if (ga == 0.0)
        return a;
    if (gb == 0.0)
        return b;
    if ((ga > 0.0) == (gb > 0.0))
        return x0;
    double lo = ga < 0.0 ? a : b, hi = ga < 0.0 ? b : a;
    double x = x0, dxold = fabs(b - a), dx = dxold;
    kx_gait_eval_derivs(c, x, m + 2, d);
    double g = d[m + 1], dg = d[m + 2];
    for (int it = 0; it < 200; it++) {
        if ((((x - hi) * dg - g) * ((x - lo) * dg - g) > 0.0) ||
            fabs(2.0 * g) > fabs(dxold * dg)) {
            dxold = dx;
            dx = 0.5 * (hi - lo);
            x = lo + dx;
        } else {
            dxold = dx;
            dx = g / dg;
            x -= dx;
        }
        if (fabs(dx) <= 2.0 * DBL_EPSILON)
            break;
        kx_gait_eval_derivs(c, x, m + 2, d);
        g = d[m + 1];
        dg = d[m + 2];
        if (g == 0.0)
            break;
        if (g < 0.0)
            lo = x;
        else
            hi = x;
    }
    return x;
}

/*
** Extrema of f, f', f'' of the series: local extrema on a grid, each
** refined to a root of the next derivative; the larger of grid and refined
** values kept; then widened by fourier_pad.  g holds 3 x GRID doubles.
*/
static void fourier_extrema(kx_gait_curve *c, double *g)
{
    const int N = KX_GAIT_FOURIER_GRID;
    double hmax[3], hmin[3], umx = 0.0, umn = 0.0;
    for (int i = 0; i < N; i++) {
        double d[3];
        fourier_derivs(c, (double)i / N, 2, d);
        for (int m = 0; m < 3; m++)
            g[m * N + i] = d[m];
    }
    for (int m = 0; m < 3; m++) {
        const double *h = g + m * N;
        hmax[m] = -INFINITY;
        hmin[m] = INFINITY;
        for (int i = 0; i < N; i++) {
            double prev = h[(i + N - 1) % N], next = h[(i + 1) % N], x = (double)i / N;
            double v = h[i];
            int ismax = v >= prev && v >= next, ismin = v <= prev && v <= next;
            if (ismax || ismin) {
                double r = refine_root(c, m, (i - 1.0) / N, (i + 1.0) / N, x), d[3];
                fourier_derivs(c, r, m, d);
                if ((ismax && d[m] > v) || (ismin && d[m] < v)) {
                    v = d[m];
                    x = r;
                }
            }
            if (v > hmax[m]) {
                hmax[m] = v;
                if (m == 0) umx = x;
            }
            if (v < hmin[m]) {
                hmin[m] = v;
                if (m == 0) umn = x;
            }
        }
    }
    double p0 = fourier_pad(c, 0);
    c->fmax = hmax[0] + p0;
    c->fmin = hmin[0] - p0;
    c->umax = wrap01(umx);
    c->umin = wrap01(umn);
    c->dmax = fmax(fabs(hmax[1]), fabs(hmin[1])) + fourier_pad(c, 1);
    c->ddmax = fmax(fabs(hmax[2]), fabs(hmin[2])) + fourier_pad(c, 2);
}

/*
** Least squares of y ~ A x by Householder QR; A is m x p column-major
** (column j at A + j m), overwritten; y overwritten (its first p entries
** become Q^T y).  Returns 0, or -1 when |R_jj| < 1e-6 max |R_jj| (*ratio:
** min/max |R_jj|).
*/
static int lsq_qr(double *A, double *y, int m, int p, double *x, double *ratio)
{
    double rmax = 0.0, rmin = INFINITY;
    for (int j = 0; j < p; j++) {
        double *aj = A + (size_t)j * m;
        double nrm = 0.0;
        for (int i = j; i < m; i++)
            nrm = hypot(nrm, aj[i]);
        double alpha = aj[j] > 0.0 ? -nrm : nrm;    /* R_jj */
        double v0 = aj[j] - alpha;
        /* v = (v0, aj[j+1..m-1]); H = I - 2 v v^T / (v^T v) */
        double vv = v0 * v0;
        for (int i = j + 1; i < m; i++)
            vv += aj[i] * aj[i];
        aj[j] = v0;
        if (vv > 0.0) {
            for (int l = j + 1; l <= p; l++) {
                double *al = l < p ? A + (size_t)l * m : y;
                double dot = 0.0;
                for (int i = j; i < m; i++)
                    dot += aj[i] * al[i];
                double f = 2.0 * dot / vv;
                for (int i = j; i < m; i++)
                    al[i] -= f * aj[i];
            }
        }
        aj[j] = alpha;
        rmax = fmax(rmax, fabs(alpha));
        rmin = fmin(rmin, fabs(alpha));
    }
    *ratio = rmax > 0.0 ? rmin / rmax : 0.0;
    if (!(*ratio >= 1e-6))
        return -1;
    for (int j = p - 1; j >= 0; j--) {
        double s = y[j];
        for (int l = j + 1; l < p; l++)
            s -= A[(size_t)l * m + j] * x[l];
        x[j] = s / A[(size_t)j * m + j];
    }
    return 0;
}

int kx_gait_build_fourier(const double *pct, const double *deg, int n,
                          int harmonics, kx_gait_curve *out,
                          char *err, size_t errsz)
{
    if (check_samples(pct, deg, n, out, err, errsz) != 0)
        return -1;
    kx_gait_curve *c = out;
    c->kind = KX_GAIT_FOURIER;
    c->n = 0;
    c->nsamples = n;
    c->ends_merged = pct[0] == 0.0 && pct[n - 1] == 100.0;
    c->end_gap = c->ends_merged ? (deg[n - 1] - deg[0]) * KX_DEG : 0.0;
    int m = c->ends_merged ? n - 1 : n;      /* the 100 % sample dropped */
    int K = harmonics;
    if (harmonics == 0) {
        K = (m - 3) / 2;
        if (K > KX_GAIT_FOURIER_HARMONICS)
            K = KX_GAIT_FOURIER_HARMONICS;
    } else if (harmonics < 1 || harmonics > KX_GAIT_FOURIER_MAX_HARMONICS) {
        return fail(err, errsz, "gait curve: %d Fourier harmonics, must be 1..%d "
                    "(or 0 to choose)", harmonics, KX_GAIT_FOURIER_MAX_HARMONICS);
    }
    if (m < 2 * K + 3)
        return fail(err, errsz, "gait curve: %d Fourier harmonics need at least %d samples "
                    "(2K + 3), %d given%s", K, 2 * K + 3, m,
                    c->ends_merged ? " after merging 0 % and 100 %" : "");
    int p = 2 * K + 1;
    double *A = malloc(((size_t)m * p + 2 * (size_t)m + p) * sizeof *A);
    double *grid = malloc(3 * (size_t)KX_GAIT_FOURIER_GRID * sizeof *grid);
    if (!A || !grid) {
        free(A);
        free(grid);
        return fail(err, errsz, "gait curve: out of memory for the Fourier fit");
    }
    double *y = A + (size_t)m * p, *ys = y + m, *x = ys + m;
    for (int i = 0; i < m; i++) {
        double ui = pct[i] / 100.0;
        ys[i] = (deg[i] - (deg[n - 1] - deg[0]) * pct[i] / 100.0 * c->ends_merged) * KX_DEG;
        y[i] = ys[i];
        A[i] = 1.0;
        for (int k = 1; k <= K; k++) {
            A[(size_t)(2 * k - 1) * m + i] = cos(2.0 * KX_PI * k * ui);
            A[(size_t)(2 * k) * m + i] = sin(2.0 * KX_PI * k * ui);
        }
    }
    double ratio;
    if (lsq_qr(A, y, m, p, x, &ratio) != 0) {
        free(A);
        free(grid);
        return fail(err, errsz, "gait curve: the samples are too unevenly spread for %d "
                    "Fourier harmonics (ill-conditioned fit, R diagonal ratio %.1e); "
                    "use fewer harmonics", K, ratio);
    }
    c->harmonics = K;
    for (int k = 0; k <= KX_GAIT_FOURIER_MAX_HARMONICS; k++)
        c->fa[k] = c->fb[k] = 0.0;
    c->fa[0] = x[0];
    for (int k = 1; k <= K; k++) {
        c->fa[k] = x[2 * k - 1];
        c->fb[k] = x[2 * k];
    }
    c->nfit = m;
    double ss = 0.0, mx = 0.0;
    for (int i = 0; i < m; i++) {
        double v;
        kx_gait_eval(c, pct[i] / 100.0, &v, NULL, NULL);
        ss += (v - ys[i]) * (v - ys[i]);
        mx = fmax(mx, fabs(v - ys[i]));
    }
    c->resid_rms = sqrt(ss / m);
    c->resid_max = mx;
    fourier_extrema(c, grid);
    free(A);
    free(grid);
    return check_range(c, err, errsz);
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
