/*
** kx_gait — a normative knee-flexion curve over one gait cycle, as a
** periodic cubic spline: value, slope and curvature continuous at every
** knot and across the end of the cycle (C2, periodic).
**
** Units.  Samples come in as (percent of the cycle, degrees of flexion);
** the curve stores and returns radians (flexion > 0).  Phase u is in
** cycles: u = 0 is initial contact, u = 1 the next one.  Any real u is
** accepted and wrapped (u - floor(u)).  Derivatives are per cycle:
** f' in rad/cycle, f'' in rad/cycle^2, exact from the spline polynomial.
** For a steady walk with cycle time T (s): theta(t) = f(t/T),
** dtheta/dt = f'(t/T)/T, d2theta/dt2 = f''(t/T)/T^2 (kx_gait_at_time).
**
** Reconciling the ends.  0 % and 100 % are the same instant of a periodic
** motion.  When the samples contain both, they become ONE knot at phase 0
** whose value is the MEAN of the two samples; the spline passes through
** that mean at 0 % (and 100 %) instead of through either sample, and
** through every other sample exactly.  CGM23: 7.480 and 7.015 degrees ->
** 7.2475 degrees; the gap (0.465 degrees) is kept in end_gap.  When only
** 100 % is present it is used as the knot at phase 0; when neither is, the
** last segment runs from the last sample across the wrap to the first.
**
** Refused (kx_gait_build returns -1, err says which sample and why): fewer
** than KX_GAIT_MIN_SAMPLES or more than KX_GAIT_MAX_KNOTS samples, a
** non-finite number, pct outside [0, 100], pct not strictly increasing,
** first pct above 1 % or last below 99 %, a value outside [-30, 120]
** degrees, and a curve with less than KX_GAIT_MIN_RANGE_DEG of motion
** (it cannot be scaled).
**
** Scaling.  kx_gait_scaled maps the curve's own exact extrema onto
** [lo, hi]: g(u) = lo + (hi - lo) (f(u) - fmin) / (fmax - fmin), with
** g' = k f', g'' = k f'', k = (hi - lo) / (fmax - fmin).  fmin and fmax
** are found per segment from the roots of f' (exact up to rounding), and
** g is clamped to [lo, hi] so rounding can never push it outside.
**
** The struct is fixed-size (about 40 KB, no allocation, no free needed);
** it is read-only once built and may be shared between runs.
*/
#ifndef KX_GAIT_H
#define KX_GAIT_H

#include <stddef.h>

#define KX_GAIT_MAX_KNOTS     1024
#define KX_GAIT_MIN_SAMPLES   8
#define KX_GAIT_DEG_MIN       (-30.0)   /* accepted sample range, degrees */
#define KX_GAIT_DEG_MAX       120.0
#define KX_GAIT_FIRST_PCT_MAX 1.0       /* the first sample at or below 1 % */
#define KX_GAIT_LAST_PCT_MIN  99.0      /* the last sample at or above 99 % */
#define KX_GAIT_MIN_RANGE_DEG 0.1       /* fmax - fmin at least this */

typedef struct kx_gait_curve {
    int n;                          /* knots = segments (periodic), >= 7 */
    /* knot phases, cycles, strictly increasing, u[0] in [0, 0.01],
       u[n-1] < u[0] + 1; segment i runs from u[i] to u[i+1] (u[n] = u[0]+1) */
    double u[KX_GAIT_MAX_KNOTS];
    /* segment i: f = c0 + c1 s + c2 s^2 + c3 s^3, s = phase - u[i] in
       [0, h_i]; c0 rad (the knot value), c1 rad/cycle, c2 rad/cycle^2,
       c3 rad/cycle^3 */
    double c0[KX_GAIT_MAX_KNOTS], c1[KX_GAIT_MAX_KNOTS];
    double c2[KX_GAIT_MAX_KNOTS], c3[KX_GAIT_MAX_KNOTS];
    double fmin, fmax;              /* exact extrema of f, rad */
    double umin, umax;              /* their phases, cycles in [0, 1) */
    double dmax;                    /* max |f'|, rad/cycle */
    double ddmax;                   /* max |f''|, rad/cycle^2 */
    int nsamples;                   /* samples given to kx_gait_build */
    int ends_merged;                /* 1: 0 % and 100 % merged into knot 0 */
    double end_gap;                 /* sample(100 %) - sample(0 %), rad, if merged */
} kx_gait_curve;

/*
** Builds the curve from n samples: pct[i] in percent of the cycle
** (strictly increasing, within [0, 100]) and deg[i] knee flexion in
** degrees.  Returns 0, or -1 with the reason in err (see the list above).
*/
int kx_gait_build(const double *pct, const double *deg, int n,
                  kx_gait_curve *out, char *err, size_t errsz);

/*
** f, f', f'' at phase u (cycles, wrapped).  Any of v, dv, ddv may be NULL.
** A non-finite u gives NaN in all three.
*/
void kx_gait_eval(const kx_gait_curve *c, double u,
                  double *v, double *dv, double *ddv);

/*
** The polynomial of segment seg (0..n-1) at s (cycles from its start,
** normally in [0, kx_gait_seg_len]); no wrapping.  For one-sided limits at
** the knots.
*/
void kx_gait_eval_segment(const kx_gait_curve *c, int seg, double s,
                          double *v, double *dv, double *ddv);

/* Length of segment seg, cycles. */
double kx_gait_seg_len(const kx_gait_curve *c, int seg);

/*
** The curve scaled so its extrema map onto lo and hi (rad): value in
** [min(lo,hi), max(lo,hi)], derivatives per cycle scaled by the same factor.
*/
void kx_gait_scaled(const kx_gait_curve *c, double u, double lo, double hi,
                    double *v, double *dv, double *ddv);

/*
** Steady walking with cycle time T (s) at time t (s): theta (rad),
** dtheta/dt (rad/s), d2theta/dt2 (rad/s^2).  T <= 0 or non-finite gives
** NaN.  _scaled maps onto [lo, hi] as kx_gait_scaled does.
*/
void kx_gait_at_time(const kx_gait_curve *c, double t, double T,
                     double *th, double *thd, double *thdd);
void kx_gait_scaled_at_time(const kx_gait_curve *c, double t, double T,
                            double lo, double hi,
                            double *th, double *thd, double *thdd);

/*
** Exact bounds of |dtheta/dt| (rad/s) and |d2theta/dt2| (rad/s^2) for a
** steady walk with cycle time T, for the curve scaled onto [lo, hi]
** (pass lo = c->fmin, hi = c->fmax for the curve itself).
*/
void kx_gait_rate_bounds(const kx_gait_curve *c, double T, double lo,
                         double hi, double *vel_max, double *acc_max);

#endif
