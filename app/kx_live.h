/*
** kx_live — a live session: the runner with a log, changed by control
** commands as it goes.  Used headless (control file, replay) by
** cmd_live.c and by the window (kx_live_window).
*/
#ifndef KX_LIVE_H
#define KX_LIVE_H

#include "kx_control.h"
#include "kx_log.h"
#include "kx_runlog.h"
#include "kx_runner.h"
#include "kx_runread.h"
#include "kx_session.h"

typedef struct kx_live {
    kx_session s;
    kx_runner *r;
    kx_log *log;
    kx_runlog_ctx ctx;
    kx_run_sink sink;
    char dir[KX_PATH_MAX];
    double wall0;
    double ramp_s;                 /* ramp of every change, s */
    double cycle, lo, hi;          /* the current targets (s, rad) */
    int stopped, ended, refused, quiet;
    int changed;                   /* 1 once a change was applied */
    kx_run_data replay;
    int have_replay;
} kx_live;

/* Opens the session (script, or the run to replay, or the default live
** session), the runner and the run directory.  Returns a KX_EXIT_* code. */
int kx_live_open(kx_live *L, const char *script, const char *replay_dir, const char *out,
                 int quiet, double ramp_s, char *err, size_t errsz);

/* Applies one command (advancing the simulation to its `at` time first).
** A refused command is logged and reported in msg, and returns KX_EXIT_OK;
** only failures of the run return another code. */
int kx_live_apply(kx_live *L, const kx_control *c, int lineno, const char *src,
                  char *msg, size_t msgsz);

/* Ends the control input (ramps down if the session has no end), runs to
** the end, writes run.json.  Returns a KX_EXIT_* code. */
int kx_live_finish(kx_live *L, char *msg, size_t msgsz);
void kx_live_close(kx_live *L);

/* The window: renders the run in real time (speed x), keys change it.
** Returns a KX_EXIT_* code (KX_EXIT_USAGE when no display can be opened). */
int kx_live_window(kx_live *L, double speed, char *msg, size_t msgsz);

#endif
