/*
** kx_session_run — a prepared session run into a new run directory: the
** output folder checked, the runner made, the log opened, run.json written
** "incomplete" before the first sample, the latest link, the run, run.json
** final, the log closed.  Prints nothing: app/kx_runcmd.c reports it and
** maps it to an exit code.
*/
#ifndef KX_SESSION_RUN_H
#define KX_SESSION_RUN_H

#include <stddef.h>
#include "kx_base.h"
#include "kx_path.h"
#include "kx_session.h"

typedef struct kx_session_run {
    char dir[KX_PATH_MAX];       /* the run directory ("" if none was made) */
    int status;                  /* enum kx_run_status, once the run ran */
    int failed;                  /* KX_RUN_FAILED: enum kx_status of the failure */
    char failure[KX_MSG_MAX];    /* KX_RUN_FAILED: why (also in run.json) */
    char warning[KX_MSG_MAX];    /* the latest link not updated ("" if it was) */
    char *json;                  /* the final run.json text (free it) */
    double t_reached;            /* simulated time at the end, s */
    double stop_t;               /* a safety stop's time, s */
    char stop_cause[512];        /* a safety stop's cause ("" if none) */
} kx_session_run;

/* Called once the run directory exists with its "incomplete" run.json,
** before the first step. */
typedef void (*kx_session_run_started)(void *ctx, const kx_session_run *res);

/*
** Runs s into a new run directory under out_dir, samples logged at rate Hz,
** a progress bar on stderr when progress != 0; interrupt (may be NULL) is
** polled every step.  Returns KX_OK when the run directory is whole (the
** run itself may have failed, stopped or been interrupted: res->status),
** else the enum kx_status with err: KX_BAD_INPUT (the folder or the session
** refused, nothing made), KX_IO (the run directory could not be made or
** finished).  res->json is set whenever run.json was finished; free it
** with kx_session_run_free.
*/
int kx_session_run_dir(kx_session *s, const char *out_dir, double rate, int progress,
                       const volatile int *interrupt, kx_session_run_started started,
                       void *ctx, kx_session_run *res, char *err, size_t errsz);
void kx_session_run_free(kx_session_run *res);

#endif
