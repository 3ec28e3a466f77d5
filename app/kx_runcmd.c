/*
** kx_runcmd — the command side of running a session (kneexo run, and the
** programs that run sessions: tests, benchmarks): what is printed, and the
** exit code.  The run directory itself is sessions/kx_session_run's.  Kept
** apart from the commands so programs that only run sessions (the memcheck
** test) link no rendering.
*/
#include "kx_cmd.h"
#include "kx_runlog.h"
#include "kx_runner.h"
#include "kx_session.h"
#include "kx_session_run.h"
#include "kx_signal.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

typedef struct started_ctx { const char *cmd; const kx_session *s; int quiet; } started_ctx;

static void on_started(void *ud, const kx_session_run *res)
{
    const started_ctx *c = ud;
    if (res->warning[0]) fprintf(stderr, "kneexo %s: warning: %s\n", c->cmd, res->warning);
    if (!c->quiet) fprintf(stderr, "kneexo %s: %s -> %s\n", c->cmd, c->s->script.name, res->dir);
}

int kx_cmd_run_session(const char *cmd, kx_session *s, const char *out_dir,
                       int quiet, double rate, char *run_dir, size_t run_dir_sz)
{
    char err[KX_MSG_MAX];
    int tty = !quiet && isatty(2);
    started_ctx sc = { cmd, s, quiet };
    kx_session_run res;
    int st = kx_session_run_dir(s, out_dir, rate, tty, &kx_signal_caught, on_started, &sc,
                                &res, err, sizeof err);
    if (run_dir && res.dir[0]) snprintf(run_dir, run_dir_sz, "%s", res.dir);
    if (st != KX_OK && !res.dir[0])    /* refused, or no run directory made */
        return kx_cmd_fail(cmd, kx_cmd_exit_code(st), err);
    int code = KX_EXIT_OK;
    if (res.status == KX_RUN_FAILED) {
        if (tty) fputc('\n', stderr);
        fprintf(stderr, "kneexo %s: %s\n", cmd, res.failure);
        code = kx_cmd_exit_code(res.failed);
    }
    if (st != KX_OK) {                 /* run.json not finished, or the log not closed */
        fprintf(stderr, "kneexo %s: %s\n", cmd, err);
        kx_session_run_free(&res);
        return KX_EXIT_IO;
    }
    char e2[KX_MSG_MAX];
    if (!quiet && res.status != KX_RUN_FAILED) {
        kx_runlog_print_summary(stdout, res.json, e2, sizeof e2);   /* from run.json itself */
        printf("run directory: %s\n", res.dir);
    } else if (quiet) {
        printf("%s\n", res.dir);       /* all --quiet prints: R=$(kneexo run --quiet) */
    }
    kx_session_run_free(&res);
    if (res.status == KX_RUN_INTERRUPTED) {
        if (tty) fputc('\n', stderr);
        fprintf(stderr, "kneexo %s: interrupted (%s) at %.3f s; run.json has the partial "
                "summary\n", cmd, kx_signal_caught == SIGINT ? "SIGINT" : "SIGTERM",
                res.t_reached);
        code = kx_signal_exit_code();
    }
    if (res.status == KX_RUN_STOPPED && res.stop_cause[0]) {
        fprintf(stderr, "kneexo %s: safety stop at %.3f s: %s\n", cmd, res.stop_t,
                res.stop_cause);
        code = KX_EXIT_SAFETY;
    }
    if (code == KX_EXIT_OK) {
        int f = kx_cmd_finish_stdout(cmd);
        if (f) return f;
    }
    return code;
}
