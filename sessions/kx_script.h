/*
** kx_script — therapist session scripts (YAML), parsed and checked before
** anything runs.  The format, every key with its unit, default and range,
** is documented in sessions/README.md.
**
** All values are SI after loading (s, rad, m, N, kg).  Every refusal names
** FILE:LINE:COL and what was expected.
*/
#ifndef KX_SCRIPT_H
#define KX_SCRIPT_H

#include <stddef.h>
#include "kx_keys.h"          /* KX_SCRIPT_PATIENT_ID_MAX */
#include "kx_path.h"
#include "kx_model.h"
#include "kx_design.h"
#include "kx_phase.h"
#include "kx_script_patient.h"
#include "kx_script_control.h"

#define KX_SCRIPT_MAX_PHASES 10000
/* Whether id's characters are a patient id's (letters, digits, '-', '_';
** its length checked apart, 1 to KX_SCRIPT_PATIENT_ID_MAX). */
int kx_script_patient_id_chars_ok(const char *id);
#define KX_SCRIPT_MAX_SESSION_S 86400.0   /* a session is at most 24 h */
#define KX_SCRIPT_FREE_CYCLE_S 2.0        /* a first free phase without a speed: its
                                          ** command's stride time (not followed) */
#define KX_SCRIPT_MAX_WARNINGS 8          /* warnings kept (more are counted) */
#define KX_SCRIPT_WARNING_MAX 512         /* bytes of one warning */



typedef struct kx_script_output {
    int video;                       /* 1: leave video.mp4 in the run directory */
    int fps;                         /* frames per second */
    int width, height;               /* pixels */
    char camera[32];                 /* side | front | three-quarter */
    double log_rate_hz;              /* samples.csv rate, Hz */
} kx_script_output;

typedef struct kx_script {
    char path[KX_PATH_MAX];          /* as given */
    char name[KX_SCRIPT_NAME_MAX + 1];
    kx_patient patient;
    kx_script_patient ptq;           /* patient torques and thigh (kx_script_patient) */
    char patient_id[KX_SCRIPT_PATIENT_ID_MAX + 1]; /* patient.id: a pseudonymous key, "" if none */
    kx_limits limits;                /* effective device limits (tightened, never loosened) */
    int drive;                       /* device.drive: index in the model spec's drive[] (0 ideal) */
    kx_design design;                /* design: (the shipped values where not given) */
    char where_design[KX_SCRIPT_WHERE_MAX]; /* location of `design:` ("" if not given) */
    char gait[KX_PATH_MAX];          /* built-in name or CSV path (resolved relative to the script) */
    int gait_is_file;
    char gait_base[KX_PATH_MAX];     /* absolute folder a gait CSV path resolved against ("" if none) */
    char where_gait[KX_SCRIPT_WHERE_MAX]; /* location of `gait:` ("" if not given) */
    int steady;                      /* 1: start and end on the periodic cycle */
    int control;                     /* enum kx_control_mode (session level) */
    kx_ctl ctl;                      /* the session level's control, gains included */
    int initial_given;               /* 1: `initial:` was given (first phase not position) */
    double initial_knee, initial_knee_vel; /* rad, rad/s: the released state */
    kx_script_output output;
    int nphases;
    kx_phase *phases;                /* nphases, owned */
    double total_s;                  /* session length, s (phases' walking + rest) */
    int nwarnings;                   /* warnings found (e.g. knee_deg in radians?) */
    char warnings[KX_SCRIPT_MAX_WARNINGS][KX_SCRIPT_WARNING_MAX]; /* "FILE:LINE:COL: ..." */
    char *text;                      /* the script file's bytes, NUL-terminated, owned */
    size_t text_len;
} kx_script;

/*
** Parses a script file and checks everything that needs neither the gait
** curve nor the mechanism: syntax, keys, types, bounds, limits tightened
** but never loosened against spec->limits, phase ranges inside the
** effective knee range.  Normative ranges are left with normative = 1 for
** kx_script_check to resolve.  Returns KX_OK, or an enum kx_status with
** "FILE:LINE:COL: ..." in err: KX_BAD_INPUT (the file missing or refused),
** KX_IO (reading it failed), KX_INTERNAL (out of memory).
*/
int kx_script_load(const char *path, const kx_model_spec *spec,
                   kx_script *out, char *err, size_t errsz);

/*
** kx_script_load collecting every refusal, up to max_errors: one per
** top-level section and one per phase (a phase or section stops at its
** first), newline-separated in err; the first line is exactly
** kx_script_load's message.  *nerrors is the number found (it may exceed
** max_errors, the lines kept are the first max_errors).  Refusals that
** stop the reading (syntax, a file that cannot be read, no phases list)
** are the only one.
*/
#define KX_SCRIPT_MAX_ERRORS 20
int kx_script_load_all(const char *path, const kx_model_spec *spec, int max_errors,
                       int *nerrors, kx_script *out, char *err, size_t errsz);

/* Same from a buffer: name is used in messages, and a gait CSV path
** resolves relative to name's folder (as for a file; a name without '/':
** the current folder). */
int kx_script_load_buffer(const char *buf, size_t len, const char *name,
                          const kx_model_spec *spec, kx_script *out,
                          char *err, size_t errsz);

/* Same with the folder gait paths resolve against given (base_dir; "" or
** NULL: the current folder): a replay resolves against the recorded one. */
int kx_script_load_text(const char *buf, size_t len, const char *name, const char *base_dir,
                        const kx_model_spec *spec, kx_script *out, char *err, size_t errsz);

/* The paper's case (one steady 2.8 s cycle, 1.70 m, 72 kg, no limb load,
** the normative range), equal to sessions/examples/paper.yaml. */
int kx_script_paper(const kx_model_spec *spec, kx_script *out,
                    char *err, size_t errsz);

/* A stride time in the bounds of a script's cycle_s (KX_BOUND_CYCLE_S, the
** bounds table's row): 0, or -1 with kx_bound_check's words in err. */
int kx_script_check_cycle(double cycle_s, const char *name, char *err, size_t errsz);

void kx_script_free(kx_script *s);

#endif
