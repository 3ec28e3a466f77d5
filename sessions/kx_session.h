/*
** kx_session — everything a session needs, loaded and checked before
** anything runs: the script, its gait curve, the model for its patient, the
** script's checks against the mechanism, and the motion law.
*/
#ifndef KX_SESSION_H
#define KX_SESSION_H

#include <stddef.h>
#include "kx_gait.h"
#include "kx_model.h"
#include "kx_motion.h"
#include "kx_script.h"
#include "kx_path.h"

typedef struct kx_session {
    kx_model_spec spec;
    kx_script script;
    kx_gait_curve curve;
    kx_model model;
    kx_design_report design_rep;     /* what the script's design: did (kx_design) */
    kx_motion *motion;
    int have_script, have_model;
    /* With --set overrides (kx_session_set.h): the file's own bytes and the
    ** overrides as given ("KEY=VALUE"); script.text is then the effective
    ** script.  NULL / 0 without overrides.  Owned, freed by kx_session_free. */
    char *file_text;
    size_t file_len;
    char **sets;
    int nsets;
    /* a gait CSV (script.gait_is_file): its absolute path and SHA-256, for
    ** run.json; "" for a built-in curve */
    char gait_file[KX_PATH_MAX];
    char gait_sha256[65];
} kx_session;

/*
** The model file into s->spec and the script into s->script, nothing built
** yet (a caller may adjust s->spec, e.g. the time step, then call
** kx_session_prepare): the script from the file `path`, else from `text`
** (len bytes, `name` for messages), else the paper's case.  Returns KX_OK,
** or an enum kx_status with the message: KX_BAD_INPUT (a file missing or
** refused), KX_IO (reading the model file or the script failed),
** KX_INTERNAL (out of memory).  kx_session_free in either case.
*/
int kx_session_begin(const char *path, const char *text, size_t len, const char *name,
                     kx_session *s, char *err, size_t errsz);

/* kx_session_begin from text standing for the file `path` (messages name
** it, gait files resolve relative to its folder). */
int kx_session_begin_text(const char *path, const char *text, size_t len,
                          kx_session *s, char *err, size_t errsz);

/* kx_session_begin (path NULL: the paper's case) then kx_session_prepare.
** Returns KX_OK, or the status of the one that failed (as
** kx_session_begin's). */
int kx_session_load(const char *path, kx_session *s, char *err, size_t errsz);

/* kx_session_load of a file, collecting up to max_errors refusals of the
** script (kx_script_load_all; newline-separated in err, *nerrors found);
** the checks against the mechanism add one.  Returns KX_OK (*nerrors = 0)
** or an enum kx_status (as kx_session_begin's). */
int kx_session_validate(const char *path, int max_errors, kx_session *s, int *nerrors,
                        char *err, size_t errsz);

/* Same from a script already parsed into s->script (with s->spec filled). */
int kx_session_prepare(kx_session *s, char *err, size_t errsz);

/* kx_session_begin for a replay: the script text of a run's run.json
** (json_text), its gait CSV path resolved against the folder the run
** recorded.  Then kx_session_prepare and kx_session_check_gait. */
int kx_session_begin_replay(const char *json_text, const char *text, const char *name,
                            kx_session *s, char *err, size_t errsz);

/* After kx_session_prepare of a replay: the gait curve must be the run's
** (run.json's gait.file and gait.sha256); a changed or missing file is
** refused (-1, bad input). */
int kx_session_check_gait(const kx_session *s, const char *json_text, const char *where,
                          char *err, size_t errsz);

void kx_session_free(kx_session *s);

#endif
