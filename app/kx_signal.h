/*
** kx_signal — SIGINT and SIGTERM for the commands that write files (run,
** render, plot).  The handler only records the signal; the command stops at
** its next step (a run: the next physics step, a render: the next frame,
** plot: its wait for gnuplot), finishes what it leaves behind (run.json
** with status "interrupted" and the partial summary; temporaries removed,
** children reaped) and exits 130 (SIGINT) or 143 (SIGTERM).  A second
** signal kills at once (the default action).
*/
#ifndef KX_SIGNAL_H
#define KX_SIGNAL_H

#include <signal.h>

enum { KX_EXIT_SIGINT = 130, KX_EXIT_SIGTERM = 143 };

/* 0, or the signal caught (SIGINT or SIGTERM). */
extern volatile sig_atomic_t kx_signal_caught;

/* Installs the handlers (no SA_RESTART: a blocking wait returns EINTR). */
void kx_signal_install(void);

/* 128 + the signal caught (130, 143), or 0 if none. */
int kx_signal_exit_code(void);

#endif
