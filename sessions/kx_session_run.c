#include "kx_session_run.h"
#include "kx_clock.h"
#include "kx_latest.h"
#include "kx_log.h"
#include "kx_runlog.h"
#include "kx_runner.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Writes run.json; the text goes to *keep (the caller frees it) if asked.
** Returns a kx_status. */
static int write_json(kx_log *log, const kx_session *s, const kx_runner *r,
                      const char *status, double wall, const char *failure,
                      char **keep, char *err, size_t errsz)
{
    char *text = kx_runlog_json(s, r, status, kx_log_dir(log), wall, failure);
    if (!text) return kx_fail_as(KX_INTERNAL, err, errsz, "out of memory for run.json");
    int rc = kx_log_write_json(log, text, err, errsz);
    if (keep) *keep = text;
    else free(text);
    return rc;
}

int kx_session_run_dir(kx_session *s, const char *out_dir, double rate, int progress,
                       const volatile int *interrupt, kx_session_run_started started,
                       void *ctx, kx_session_run *res, char *err, size_t errsz)
{
    memset(res, 0, sizeof *res);
    kx_log *log = NULL;
    /* Everything that can refuse the input comes before the run directory
    ** exists, so a refused run leaves nothing behind. */
    kx_runlog_ctx lc = { NULL, &s->script, progress, 0, NULL };
    kx_run_sink sink;
    kx_runlog_sink(&lc, &sink);
    int rc = kx_log_check_out(out_dir, err, errsz);
    if (rc != KX_OK) return rc;
    kx_runner *r;
    if (kx_runner_create(&s->model, &s->script, &s->curve, s->motion, rate, &sink, &r,
                         err, errsz) != 0)
        return KX_BAD_INPUT;
    if ((rc = kx_log_open(out_dir, s->script.name, kx_runlog_header_for(&s->model), &log,
                          res->dir, sizeof res->dir, err, errsz)) != KX_OK) {
        kx_runner_destroy(r);
        res->dir[0] = 0;
        return rc;
    }
    lc.log = log;
    if (interrupt) kx_runner_set_interrupt(r, interrupt);
    double w0 = kx_clock_s();
    /* run.json (incomplete) exists before the first sample; a run that
    ** cannot write it leaves no folder. */
    if ((rc = write_json(log, s, NULL, "incomplete", 0, NULL, NULL, err, errsz)) != KX_OK) {
        kx_log_discard(log);
        kx_runner_destroy(r);
        res->dir[0] = 0;
        return rc;
    }
    /* latest: only a run directory that holds its run.json (a discarded one
    ** is not pointed at) */
    (void)kx_latest_update(out_dir, res->dir, res->warning, sizeof res->warning);
    if (started) started(ctx, res);
    int st = kx_runner_advance(r, INFINITY, res->failure, sizeof res->failure);
    double wall = kx_clock_s() - w0;
    res->status = st;
    if (st == KX_RUN_FAILED) res->failed = kx_runner_failure(r);
    else res->failure[0] = 0;
    char e2[KX_MSG_MAX];
    int jrc = write_json(log, s, r, kx_run_status_name[st],
                         wall, st == KX_RUN_FAILED ? res->failure : NULL, &res->json, e2,
                         sizeof e2);
    int crc = kx_log_close(log, e2 + 512, 512);
    res->t_reached = kx_runner_total(r)->t1;
    const char *cause = kx_runner_stop_cause(r, &res->stop_t);
    snprintf(res->stop_cause, sizeof res->stop_cause, "%s", cause);
    kx_runner_destroy(r);
    if (jrc != 0 || crc != 0) {
        snprintf(err, errsz, "%s", jrc != 0 ? e2 : e2 + 512);
        free(res->json);
        res->json = NULL;
        return jrc != KX_OK ? jrc : crc;
    }
    return KX_OK;
}

void kx_session_run_free(kx_session_run *res)
{
    free(res->json);
    res->json = NULL;
}
