/*
** kx_script_check — checks of a loaded script against the gait curve and
** the mechanism (see kx_script_check.h).
**
** The reach sweep is the expensive part (one Newton solve per half
** degree); phases with the same range as an earlier one reuse its result,
** so a long script of repeated phases costs one sweep per distinct range.
*/
#include "kx_script_check.h"
#include "kx_base.h"
#include "kx_kin.h"
#include "kx_gait_csv.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define MEMO 64                 /* distinct ranges remembered as reachable */
#define STROKE_TOL 1e-12        /* m, slack on the stroke limits (as kx_kin) */
#define KNEE_TOL 1e-12          /* rad, slack on the knee limits */

/* One pose: solved from guess (NULL: closed-form assembly), inside the
** script's stroke limits.  Fills why on failure. */
static int reach(const kx_script *s, const kx_model *m, double theta, const double *guess,
                 kx_pose *pose, char *why, size_t whysz)
{
    if (kx_kin_solve_knee(m, theta, guess, pose, why, whysz) != 0)
        return -1;
    double s1 = pose->q[KX_Q_S1];
    if (s1 < s->limits.stroke_min - STROKE_TOL || s1 > s->limits.stroke_max + STROKE_TOL) {
        snprintf(why, whysz, "it needs the stroke S1 = %.3f mm, outside the script's stroke "
                 "limits [%.6g, %.6g] mm", s1 * 1e3, s->limits.stroke_min * 1e3,
                 s->limits.stroke_max * 1e3);
        return -1;
    }
    return 0;
}

static int phase_fail(const kx_phase *ph, double theta, const char *why, char *err,
                      size_t errsz)
{
    snprintf(err, errsz, "%s: phase '%s': knee %.2f deg is out of the mechanism's reach: %s",
             ph->where_knee, ph->name, theta / KX_DEG, why);
    return -1;
}

/* Sweeps [lo, hi] of the phase with continuity, then its rest pose. */
static int sweep(const kx_script *s, const kx_model *m, const kx_gait_curve *c,
                 const kx_phase *ph, char *err, size_t errsz)
{
    kx_pose pose;
    double q[KX_NQ], th, rest;
    char why[512];
    int k;

    for (k = 0;; k++) {
        th = ph->knee_lo + k * KX_SCRIPT_REACH_STEP;
        if (th > ph->knee_hi)
            th = ph->knee_hi;
        if (reach(s, m, th, k ? q : NULL, &pose, why, sizeof why))
            return phase_fail(ph, th, why, err, errsz);
        memcpy(q, pose.q, sizeof q);
        if (th >= ph->knee_hi)
            break;
    }
    kx_gait_scaled(c, 0.0, ph->knee_lo, ph->knee_hi, &rest, NULL, NULL);
    if (reach(s, m, rest, NULL, &pose, why, sizeof why)) {
        char w2[600];
        snprintf(w2, sizeof w2, "the pose at rest (the curve at 0 %%): %s", why);
        return phase_fail(ph, rest, w2, err, errsz);
    }
    return 0;
}

int kx_script_check(kx_script *s, const kx_model *m, const kx_gait_curve *curve,
                    char *err, size_t errsz)
{
    double memo[MEMO][2];
    int nmemo = 0;
    const kx_limits *L = &s->limits, *M = &m->limits;

    if (L->knee_min < M->knee_min - KNEE_TOL || L->knee_max > M->knee_max + KNEE_TOL ||
        L->stroke_min < M->stroke_min - STROKE_TOL || L->stroke_max > M->stroke_max + STROKE_TOL ||
        L->force_max > M->force_max * (1 + 1e-12) ||
        L->knee_vel_max > M->knee_vel_max * (1 + 1e-12)) {
        snprintf(err, errsz, "%s: device limits looser than the model's (knee [%.6g, %.6g] "
                 "deg, stroke [%.6g, %.6g] mm, %.6g N, %.6g deg/s)", s->path,
                 M->knee_min / KX_DEG, M->knee_max / KX_DEG, M->stroke_min * 1e3,
                 M->stroke_max * 1e3, M->force_max, M->knee_vel_max / KX_DEG);
        return -1;
    }

    for (int i = 0; i < s->nphases; i++) {
        kx_phase *ph = &s->phases[i];
        int seen = 0;
        if (ph->normative) {
            ph->knee_lo = curve->fmin;
            ph->knee_hi = curve->fmax;
        }
        if (ph->knee_lo < L->knee_min - KNEE_TOL || ph->knee_hi > L->knee_max + KNEE_TOL) {
            snprintf(err, errsz, "%s: phase '%s': the knee range [%.2f, %.2f] deg%s is outside "
                     "the device knee range [%.6g, %.6g] deg", ph->where_knee, ph->name,
                     ph->knee_lo / KX_DEG, ph->knee_hi / KX_DEG,
                     ph->normative ? " (normative: the gait curve's own range)" : "",
                     L->knee_min / KX_DEG, L->knee_max / KX_DEG);
            return -1;
        }
        for (int j = 0; j < nmemo && !seen; j++)
            seen = memo[j][0] == ph->knee_lo && memo[j][1] == ph->knee_hi;
        if (seen)
            continue;
        if (sweep(s, m, curve, ph, err, errsz))
            return -1;
        if (nmemo < MEMO) {
            memo[nmemo][0] = ph->knee_lo;
            memo[nmemo][1] = ph->knee_hi;
            nmemo++;
        }
    }
    return 0;
}

double kx_script_phase_peak_velocity(const kx_phase *ph, const kx_gait_curve *c)
{
    double lo = ph->knee_lo, hi = ph->knee_hi, vel = 0.0, acc = 0.0;
    if (ph->normative && lo == 0.0 && hi == 0.0) {
        lo = c->fmin;
        hi = c->fmax;
    }
    kx_gait_rate_bounds(c, ph->cycle_s, lo, hi, &vel, &acc);
    return vel;
}

int kx_script_load_gait(const kx_script *s, const char *asset_dir, kx_gait_curve *out,
                        char *err, size_t errsz)
{
    if (s->gait_is_file)
        return kx_gait_csv_load(s->gait, NULL, out, err, errsz);
    return kx_gait_builtin(asset_dir, s->gait, out, err, errsz);
}
