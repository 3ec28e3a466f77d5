/*
** kx_gait_csv — gait curves from CSV files, and the built-in curves
** shipped in assets/gait/.
**
** File format: UTF-8/ASCII text, lines at most KX_GAIT_CSV_MAX_LINE bytes;
** lines whose first non-blank character is '#' and blank lines are
** skipped; the first other line is the header (comma-separated column
** names, at most KX_GAIT_CSV_MAX_COLS); every following line is a data row
** with exactly as many fields as the header.  Two columns are used:
** `cycle_pct` (percent of the cycle) and the value column (knee flexion,
** degrees); other columns are ignored (their fields are not parsed).
** Every error names path:line and, for a bad field, the column.
*/
#ifndef KX_GAIT_CSV_H
#define KX_GAIT_CSV_H

#include <stddef.h>
#include "kx_gait.h"

#define KX_GAIT_CSV_MAX_LINE 1024     /* bytes per line, without the newline */
#define KX_GAIT_CSV_MAX_COLS 64
#define KX_GAIT_CSV_DEFAULT_COLUMN "knee_deg"
#define KX_GAIT_DEFAULT_BUILTIN "cgm23"

/*
** Loads `path` and builds the curve from its cycle_pct column and the
** value column `column` (NULL: KX_GAIT_CSV_DEFAULT_COLUMN), as the FOURIER
** kind with the harmonics chosen by kx_gait_build_fourier (0: K = 15 when
** the file has at least 33 samples besides a 100 % one, fewer otherwise).
** Returns KX_OK, or an enum kx_status with the reason in err ("path:line:
** ..."): KX_IO when reading fails, KX_INTERNAL out of memory, else
** KX_BAD_INPUT: a missing or unreadable file, a directory, an empty file, binary data, a too long
** line, too many columns, a row with the wrong field count, a missing or
** duplicated column, a field that is not a finite number, and every
** refusal of the builder (pct outside [0, 100] or not increasing, values
** outside [-30, 120] degrees, too few samples, the cycle not covered, an
** ill-conditioned fit).
*/
int kx_gait_csv_load(const char *path, const char *column,
                     kx_gait_curve *out, char *err, size_t errsz);

/*
** The same with the kind chosen: KX_GAIT_SPLINE (kx_gait_build; harmonics
** ignored) or KX_GAIT_FOURIER (kx_gait_build_fourier with `harmonics`, 0 to
** choose).  Any other kind is refused.
*/
int kx_gait_csv_load_kind(const char *path, const char *column, int kind,
                          int harmonics, kx_gait_curve *out, char *err, size_t errsz);

/*
** A built-in curve by name (NULL: KX_GAIT_DEFAULT_BUILTIN) from the
** directory asset_dir (the repository's assets/, e.g. KX_ASSET_DIR):
**   cgm23                   gait/cgm23_spontaneous_sagittal.csv, knee_mean_deg
**   schwartz2008_veryslow   gait/schwartz2008_knee_by_speed.csv, knee_veryslow_deg
**   schwartz2008_slow, _free, _fast, _veryfast   likewise
** An unknown name is refused with the list of valid ones.  Built as the
** FOURIER kind with KX_GAIT_FOURIER_HARMONICS (15) harmonics.
*/
int kx_gait_builtin(const char *asset_dir, const char *name,
                    kx_gait_curve *out, char *err, size_t errsz);

/* The same with the kind and harmonics chosen, as kx_gait_csv_load_kind. */
int kx_gait_builtin_kind(const char *asset_dir, const char *name, int kind,
                         int harmonics, kx_gait_curve *out, char *err, size_t errsz);

/* The valid built-in names, comma-separated ("cgm23, schwartz2008_veryslow, ..."). */
const char *kx_gait_builtin_names(void);

#endif
