/*
** kx_script_check — the checks of a session script that need the gait
** curve and the mechanism: normative knee ranges resolved to the curve's
** own extrema, every phase's range inside the device's knee range, and
** every pose a phase can command within the mechanism's reach and the
** script's stroke limits.  Run after kx_script_load and before anything
** runs (`kneexo validate` does only this).
*/
#ifndef KX_SCRIPT_CHECK_H
#define KX_SCRIPT_CHECK_H

#include <stddef.h>
#include "kx_script.h"
#include "kx_model.h"
#include "kx_gait.h"
#include "kx_base.h"         /* KX_PI */

/* Knee-angle step of the reach sweep, rad (0.5 degrees). */
#define KX_SCRIPT_REACH_STEP (0.5 * KX_DEG)

/*
** Resolves normative ranges (knee_lo/knee_hi = curve->fmin/fmax, normative
** stays 1), then refuses, with the phase's where_knee location, its name
** and the knee angle:
**   - a range outside the script's effective knee range (s->limits);
**   - a script whose limits are looser than the model's (m->limits);
**   - a knee angle of [lo, hi] the linkage cannot reach: the position
**     analysis (kx_kin_solve_knee) is swept from lo to hi every
**     KX_SCRIPT_REACH_STEP with continuity (each solve starts from the
**     previous pose), and at hi; it fails, or S1 leaves the script's
**     stroke limits;
**   - the pose at rest (the curve at 0 %, scaled to the phase's range) out
**     of reach likewise.
** Knee velocity is not refused here (the runtime safety monitor handles
** it; see kx_script_phase_peak_velocity for a warning).
** Returns 0, or -1 with "FILE:LINE:COL: phase 'NAME': ..." in err.
*/
int kx_script_check(kx_script *s, const kx_model *m, const kx_gait_curve *curve,
                    char *err, size_t errsz);

/*
** Peak |knee velocity| (rad/s) of steady walking in the phase: its cycle
** time and range (the curve's own range if normative and not yet
** resolved), exact from kx_gait_rate_bounds.  Ramps are not included.
*/
double kx_script_phase_peak_velocity(const kx_phase *ph, const kx_gait_curve *c);

/*
** The script's gait curve: a built-in one from asset_dir (the assets
** directory, e.g. kx_assets_dir() in app/) or the CSV file s->gait
** (already resolved against the script's directory; knee_deg column).
** Returns KX_OK, or the gait loader's enum kx_status (KX_BAD_INPUT, KX_IO
** when reading failed) with the reason in err.
*/
int kx_script_load_gait(const kx_script *s, const char *asset_dir, kx_gait_curve *out,
                        char *err, size_t errsz);

#endif
