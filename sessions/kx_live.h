/*
** kx_live — a live session: the runner with a log, changed by control
** commands as it goes.  Used headless (control file, replay) by
** app/cmd_live.c and by the window (render/kx_live_window.c), which follows
** the run through an observer.  No output: the caller prints.
*/
#ifndef KX_LIVE_H
#define KX_LIVE_H

#include "kx_control.h"
#include "kx_log.h"
#include "kx_runlog.h"
#include "kx_runner.h"
#include "kx_runread.h"
#include "kx_session.h"

/* Sees every logged sample as the run makes it (the window's chart). */
typedef struct kx_live_observer {
    void (*sample)(void *ud, const kx_run_sample *s);
    void *ud;
} kx_live_observer;

typedef struct kx_live {
    kx_session s;
    kx_runner *r;
    kx_log *log;
    kx_runlog_ctx ctx;
    kx_run_sink sink;              /* to the run log */
    kx_run_sink fwd;               /* the runner's: the observer, then sink */
    kx_live_observer obs;
    char dir[KX_PATH_MAX];
    double wall0;
    double ramp_s;                 /* ramp of every change, s */
    double cycle, lo, hi;          /* the current targets (s, rad) */
    int stopped, ended, refused;
    int changed;                   /* 1 once a change was applied */
    int outcome;                   /* the run's enum kx_run_status, set by kx_live_finish */
    kx_run_data replay;
    int have_replay;
    char *final_json;              /* run.json's text after kx_live_finish, unless failed */
    char warning[KX_MSG_MAX + 16]; /* "" or a warning for the caller to print */
} kx_live;

/* Opens the session (script, or the run to replay, or the default live
** session), the runner and the run directory.  L must stay where it is
** until kx_live_close (the runner's sink points into it).  Returns an
** enum kx_status (kx_base.h): KX_BAD_INPUT for a session that cannot be
** read or prepared, KX_IO when the run directory cannot be made. */
typedef int (*kx_live_check)(kx_live *L, void *ud, char *err, size_t errsz);
/* check (if not NULL) runs once the session is prepared and before the run
** directory is made; a status other than KX_OK refuses the session (and is
** what kx_live_open returns).
** Once the run directory exists, out/latest points at it (kx_latest); a
** failure there is a warning in L->warning, not a refusal. */
int kx_live_open(kx_live *L, const char *script, const char *replay_dir, const char *out,
                 double ramp_s, kx_live_check check, void *check_ud,
                 char *err, size_t errsz);

/* Attaches an observer (NULL: detaches it); it is called for each sample
** the run logs from then on. */
void kx_live_observe(kx_live *L, const kx_live_observer *obs);

/* Applies one command (advancing the simulation to its `at` time first).
** A refused command is logged and reported in msg, and returns KX_OK; only
** failures of the run return another status (KX_IO: the log; KX_INTERNAL:
** the simulation). */
int kx_live_apply(kx_live *L, const kx_control *c, int lineno, const char *src,
                  char *msg, size_t msgsz);

/* Ends the control input (ramps down if the session has no end), runs to
** the end, writes run.json (its text stays in L->final_json unless the run
** failed, for the caller's summary).  Returns a kx_status: KX_OK when
** the run ended and run.json was written, whatever the run's outcome, which
** is in L->outcome (enum kx_run_status; a stop, the operator's or a safety
** stop, is KX_RUN_STOPPED with its cause in msg). */
int kx_live_finish(kx_live *L, char *msg, size_t msgsz);
void kx_live_close(kx_live *L);

/* Logs a control event "COMMAND | WHAT" at time t in phase (for a refused
** line of control input).  A kx_status (kx_log_event's). */
int kx_live_log_control(kx_live *L, double t, int phase, const char *cmd, const char *what,
                        char *err, size_t errsz);

#endif
