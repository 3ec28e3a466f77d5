/*
** kx_gait — a normative knee-flexion curve over one gait cycle, periodic,
** in one of two kinds:
**
**   KX_GAIT_FOURIER (the default of the loaders in io/kx_gait_csv.h)
**     a truncated Fourier series fitted by least squares,
**       f(u) = a0 + sum_{k=1..K} (a_k cos 2 pi k u + b_k sin 2 pi k u),
**     smooth (C-infinity) everywhere including the wrap.  Use it for
**     simulation: a discrete integrator (step dt) sees the central second
**     difference of the stroke, which differs from f'' by about
**     dt^2/12 * f'''' (CGM23 at 2.5 ms: ~0.006 % of range), whereas the
**     spline's jerk jumps at every knot cost O(dt * jump) (0.7 %).
**   KX_GAIT_SPLINE (kx_gait_build)
**     a periodic cubic spline through the samples: value, slope and
**     curvature continuous at every knot and across the end of the cycle
**     (C2), the third derivative piecewise constant.
**
** Units.  Samples come in as (percent of the cycle, degrees of flexion);
** the curve stores and returns radians (flexion > 0).  Phase u is in
** cycles: u = 0 is initial contact, u = 1 the next one.  Any real u is
** accepted and wrapped (u - floor(u)).  Derivatives are per cycle:
** f' in rad/cycle, f'' in rad/cycle^2, exact (from the polynomial or the
** series).  For a steady walk with cycle time T (s): theta(t) = f(t/T),
** dtheta/dt = f'(t/T)/T, d2theta/dt2 = f''(t/T)/T^2 (kx_gait_at_time).
**
** Reconciling the ends.  0 % and 100 % are the same instant of a periodic
** motion, and averaged data rarely agree there (CGM23: 7.480 degrees at
** 0 %, 7.015 at 100 %).  When the samples contain both, ends_merged = 1
** and end_gap = sample(100 %) - sample(0 %) (rad) is kept:
**   spline:  0 % and 100 % become ONE knot at phase 0 whose value is the
**            MEAN of the two samples (CGM23: 7.2475 degrees); the spline
**            passes through every other sample exactly.
**   Fourier: a linear drift correction: every sample i loses
**            end_gap * pct[i] / 100, so the 100 % sample becomes equal to
**            the 0 % one and is dropped; the series is fitted to the
**            corrected samples (CGM23: 0 % keeps 7.480, 50 % is raised by
**            0.23 and 99 % by 0.46 degrees).  This treats the gap as a slow
**            drift over the averaged stride rather than an error of the two
**            end samples alone.
** When only 100 % is present: the spline uses it as the knot at phase 0;
** the Fourier fit takes it as it is (phase 1 = phase 0).  When neither is:
** the spline's last segment runs across the wrap to the first sample; the
** Fourier fit needs nothing special.
**
** The Fourier fit.  K harmonics (kx_gait_build_fourier's `harmonics`; 0
** chooses K = min(KX_GAIT_FOURIER_HARMONICS, (m - 3) / 2) for m fitted
** samples: at least two samples more than coefficients).  Refused: K below
** 1 or above KX_GAIT_FOURIER_MAX_HARMONICS, and m < 2K + 3 (m counts the
** samples after the drift correction dropped 100 %).  The 2K + 1
** coefficients are the least-squares solution, by Householder QR of the
** m x (2K + 1) design matrix in double (for uniform samples: the truncated
** DFT); a fit whose R has |R_jj| below 1e-6 max |R_jj| (samples too
** unevenly spread for K harmonics) is refused.  resid_rms and resid_max
** (rad) are measured at the fitted samples, i.e. after the drift correction
** (CGM23, K = 15: RMS 0.030, max 0.133 degrees, far inside the data's
** +-4 degree SD band).  For the spline they are measured at its knots
** (zero up to rounding).
**
** Refused by both builders (return -1, err says which sample and why):
** fewer than KX_GAIT_MIN_SAMPLES or more than KX_GAIT_MAX_KNOTS samples, a
** non-finite number, pct outside [0, 100], pct not strictly increasing,
** first pct above 1 % or last below 99 %, a value outside [-30, 120]
** degrees, and a curve with less than KX_GAIT_MIN_RANGE_DEG of motion
** (it cannot be scaled).
**
** Extrema: fmin, fmax (at phases umin, umax), dmax = max |f'|, ddmax =
** max |f''|.  Spline: exact per segment from the roots of the
** polynomials.  Fourier: candidates on a grid of KX_GAIT_FOURIER_GRID
** points, each refined by safeguarded Newton on the next derivative
** (f' = 0, f'' = 0, f''' = 0) to full precision, then widened by a bound
** on the series' rounding error (about 1e-14 of the value), so that no
** value kx_gait_eval returns is ever outside [fmin, fmax] (nor |f'| above
** dmax, |f''| above ddmax).
**
** Scaling.  kx_gait_scaled maps the curve's extrema onto [lo, hi]:
** g(u) = lo + (hi - lo) (f(u) - fmin) / (fmax - fmin), with g' = k f',
** g'' = k f'', k = (hi - lo) / (fmax - fmin); g is clamped to [lo, hi] so
** rounding can never push it outside.
**
** The struct is fixed-size (about 42 KB, no allocation, no free needed);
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
#define KX_GAIT_FOURIER_HARMONICS     15    /* K chosen when 0 is passed */
#define KX_GAIT_FOURIER_MAX_HARMONICS 60
#define KX_GAIT_FOURIER_GRID          4096  /* grid locating the extrema */

/* kx_gait_curve.kind */
enum { KX_GAIT_SPLINE = 0, KX_GAIT_FOURIER = 1 };

typedef struct kx_gait_curve {
    int kind;                       /* KX_GAIT_SPLINE or KX_GAIT_FOURIER */
    /* ---- spline only (n = 0 for the Fourier kind) ---- */
    int n;                          /* knots = segments (periodic), >= 7 */
    /* knot phases, cycles, strictly increasing, u[0] in [0, 0.01],
       u[n-1] < u[0] + 1; segment i runs from u[i] to u[i+1] (u[n] = u[0]+1) */
    double u[KX_GAIT_MAX_KNOTS];
    /* segment i: f = c0 + c1 s + c2 s^2 + c3 s^3, s = phase - u[i] in
       [0, h_i]; c0 rad (the knot value), c1 rad/cycle, c2 rad/cycle^2,
       c3 rad/cycle^3 */
    double c0[KX_GAIT_MAX_KNOTS], c1[KX_GAIT_MAX_KNOTS];
    double c2[KX_GAIT_MAX_KNOTS], c3[KX_GAIT_MAX_KNOTS];
    /* ---- Fourier only (harmonics = 0 for the spline) ---- */
    int harmonics;                  /* K */
    /* f = fa[0] + sum_{k=1..K} (fa[k] cos 2 pi k u + fb[k] sin 2 pi k u),
       rad; fb[0] = 0 */
    double fa[KX_GAIT_FOURIER_MAX_HARMONICS + 1];
    double fb[KX_GAIT_FOURIER_MAX_HARMONICS + 1];
    /* ---- both kinds ---- */
    double fmin, fmax;              /* extrema of f, rad (see "Extrema") */
    double umin, umax;              /* their phases, cycles in [0, 1) */
    double dmax;                    /* max |f'|, rad/cycle */
    double ddmax;                   /* max |f''|, rad/cycle^2 */
    int nsamples;                   /* samples given to the builder */
    int nfit;                       /* samples fitted (Fourier: without a
                                       dropped 100 %; spline: the knots) */
    double resid_rms, resid_max;    /* residual at the fitted samples, rad */
    int ends_merged;                /* 1: 0 % and 100 % both given, reconciled */
    double end_gap;                 /* sample(100 %) - sample(0 %), rad, if merged */
} kx_gait_curve;

/*
** Builds the SPLINE kind from n samples: pct[i] in percent of the cycle
** (strictly increasing, within [0, 100]) and deg[i] knee flexion in
** degrees.  Returns 0, or -1 with the reason in err (see the list above).
*/
int kx_gait_build(const double *pct, const double *deg, int n,
                  kx_gait_curve *out, char *err, size_t errsz);

/*
** Builds the FOURIER kind from the same samples with `harmonics`
** harmonics (0: choose, see "The Fourier fit").  Returns 0, or -1 with the
** reason in err: every refusal of kx_gait_build, a bad harmonics count,
** too few samples for it, an ill-conditioned fit, out of memory (the fit's
** scratch, at most about 1 MB, is allocated and freed here).
*/
int kx_gait_build_fourier(const double *pct, const double *deg, int n,
                          int harmonics, kx_gait_curve *out,
                          char *err, size_t errsz);

/*
** f, f', f'' at phase u (cycles, wrapped).  Any of v, dv, ddv may be NULL.
** A non-finite u gives NaN in all three.
*/
void kx_gait_eval(const kx_gait_curve *c, double u,
                  double *v, double *dv, double *ddv);

/*
** f and its derivatives of order 0..order (order 0..4) at phase u, into
** d[0..order], per cycle^k.  Spline: order 3 is the segment's constant
** third derivative (the right-hand one at a knot), order 4 is 0.  A
** non-finite u gives NaN; an order outside 0..4 writes nothing.
*/
void kx_gait_eval_derivs(const kx_gait_curve *c, double u, int order,
                         double *d);

/*
** SPLINE only: the polynomial of segment seg (0..n-1) at s (cycles from
** its start, normally in [0, kx_gait_seg_len]); no wrapping.  For one-sided
** limits at the knots.  The Fourier kind or a bad seg gives NaN.
*/
void kx_gait_eval_segment(const kx_gait_curve *c, int seg, double s,
                          double *v, double *dv, double *ddv);

/* SPLINE only: length of segment seg, cycles (0 for the Fourier kind or a
   bad seg). */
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
** Bounds of |dtheta/dt| (rad/s) and |d2theta/dt2| (rad/s^2) (dmax, ddmax:
** exact, see "Extrema") for a steady walk with cycle time T, for the curve
** scaled onto [lo, hi] (pass lo = c->fmin, hi = c->fmax for the curve
** itself).
*/
void kx_gait_rate_bounds(const kx_gait_curve *c, double T, double lo,
                         double hi, double *vel_max, double *acc_max);

#endif
