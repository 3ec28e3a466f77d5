/*
** kx_runcmd — runs a prepared session into a new run directory: the log,
** run.json (incomplete, then final), the summary table, the exit code.
** Kept apart from the commands so programs that only run sessions (the
** memcheck test) link no rendering.
*/
#include "kx_clock.h"
#include "kx_cmd.h"
#include "kx_latest.h"
#include "kx_log.h"
#include "kx_path.h"
#include "kx_runlog.h"
#include "kx_runner.h"
#include "kx_session.h"
#include "kx_signal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* Writes run.json; the text goes to *keep (the caller frees it) if asked. */
static int write_json(kx_log *log, const kx_session *s, const kx_runner *r,
                      const char *status, double wall, const char *failure,
                      char **keep, char *err, size_t errsz)
{
    char *text = kx_runlog_json(s, r, status, kx_log_dir(log), wall, failure);
    if (!text) { snprintf(err, errsz, "out of memory"); return -1; }
    int rc = kx_log_write_json(log, text, err, errsz);
    if (keep) *keep = text;
    else free(text);
    return rc;
}

/* Runs a prepared session into a new run directory under out_dir. */
int kx_cmd_run_session(const char *cmd, kx_session *s, const char *out_dir,
                       int quiet, double rate, char *run_dir, size_t run_dir_sz)
{
    char err[KX_MSG_MAX], dir[KX_PATH_MAX];
    kx_log *log = NULL;
    /* Everything that can refuse the input comes before the run directory
    ** exists, so a refused run leaves nothing behind. */
    kx_runlog_ctx ctx = { NULL, &s->script, !quiet && isatty(2), 0, NULL };
    kx_run_sink sink;
    kx_runlog_sink(&ctx, &sink);
    if (kx_log_check_out(out_dir, err, sizeof err) != 0)
        return kx_cmd_fail(cmd, KX_EXIT_USAGE, err);
    kx_runner *r;
    if (kx_runner_create(&s->model, &s->script, &s->curve, s->motion, rate, &sink, &r,
                         err, sizeof err) != 0)
        return kx_cmd_fail(cmd, KX_EXIT_USAGE, err);
    if (kx_log_open(out_dir, s->script.name, kx_runlog_header_for(&s->model), &log, dir, sizeof dir,
                    err, sizeof err) != 0) {
        kx_runner_destroy(r);
        return kx_cmd_fail(cmd, KX_EXIT_IO, err);
    }
    ctx.log = log;
    kx_runner_set_interrupt(r, &kx_signal_caught);   /* SIGINT/SIGTERM: stop at the next step */
    if (run_dir) snprintf(run_dir, run_dir_sz, "%s", dir);
    double w0 = kx_clock_s();
    /* run.json (incomplete) exists before the first sample; a run that
    ** cannot write it leaves no folder. */
    if (write_json(log, s, NULL, "incomplete", 0, NULL, NULL, err, sizeof err) != 0) {
        kx_log_discard(log);
        kx_runner_destroy(r);
        return kx_cmd_fail(cmd, KX_EXIT_IO, err);
    }
    /* latest: only a run directory that holds its run.json (a discarded one
    ** is not pointed at) */
    if (kx_latest_update(out_dir, dir, err, sizeof err) != 0)
        fprintf(stderr, "kneexo %s: warning: %s\n", cmd, err);
    if (!quiet) fprintf(stderr, "kneexo %s: %s -> %s\n", cmd, s->script.name, dir);
    int io = 0;
    int st = kx_runner_advance(r, INFINITY, &io, err, sizeof err);
    double wall = kx_clock_s() - w0;
    const char *status = kx_run_status_name[st];
    char e2[KX_MSG_MAX];
    int code = KX_EXIT_OK;
    if (st == KX_RUN_FAILED) {
        if (ctx.tty) fputc('\n', stderr);
        fprintf(stderr, "kneexo %s: %s\n", cmd, err);
        code = io ? KX_EXIT_IO : KX_EXIT_INTERNAL;
    }
    char *text = NULL;
    int jrc = write_json(log, s, r, status, wall, st == KX_RUN_FAILED ? err : NULL,
                         &text, e2, sizeof e2);
    int crc = kx_log_close(log, e2 + 512, 512);
    if (jrc != 0 || crc != 0) {
        fprintf(stderr, "kneexo %s: %s\n", cmd, jrc != 0 ? e2 : e2 + 512);
        free(text);
        kx_runner_destroy(r);
        return KX_EXIT_IO;
    }
    if (!quiet && st != KX_RUN_FAILED) {
        kx_runlog_print_summary(stdout, text, e2, sizeof e2);   /* from run.json itself */
        printf("run directory: %s\n", dir);
    } else if (quiet) {
        printf("%s\n", dir);       /* all --quiet prints: R=$(kneexo run --quiet) */
    }
    free(text);
    if (st == KX_RUN_INTERRUPTED) {
        if (ctx.tty) fputc('\n', stderr);
        fprintf(stderr, "kneexo %s: interrupted (%s) at %.3f s; run.json has the partial "
                "summary\n", cmd, kx_signal_caught == SIGINT ? "SIGINT" : "SIGTERM",
                kx_runner_total(r)->t1);
        code = kx_signal_exit_code();
    }
    if (st == KX_RUN_STOPPED) {
        double ts;
        const char *cause = kx_runner_stop_cause(r, &ts);
        if (cause[0]) {
            fprintf(stderr, "kneexo %s: safety stop at %.3f s: %s\n", cmd, ts, cause);
            code = KX_EXIT_SAFETY;
        }
    }
    kx_runner_destroy(r);
    if (code == KX_EXIT_OK) {
        int f = kx_cmd_finish_stdout(cmd);
        if (f) return f;
    }
    return code;
}

