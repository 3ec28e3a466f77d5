/*
** kx_live — a live session changed as it runs (kx_live.h).  Every control
** is logged as a `control` event whose detail starts with the command's
** canonical text ("at T COMMAND ARGS"), so a run can be replayed.
*/
#include "kx_live.h"
#include "kx_ctl_sched.h"

#include "kx_base.h"
#include "kx_clock.h"
#include "kx_control.h"
#include "kx_latest.h"
#include "kx_log.h"
#include "kx_runlog.h"
#include "kx_runner.h"
#include "kx_runread.h"
#include "kx_script.h"
#include "kx_session.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


static const char live_default_yaml[] =
    "# kneexo live: the default session, an hour of walking at the paper's\n"
    "# 2.8 s cycle over the normative range, to be changed as it goes.\n"
    "session: live\n"
    "phases:\n"
    "  - {name: walk, duration_s: 3600, cycle_s: 2.8, knee_deg: normative, ramp_s: 2}\n";

/* The script's text from a run.json (caller frees). */
static char *script_from_json(const char *json)
{
    cJSON *root = cJSON_Parse(json);
    const cJSON *t = cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(root, "script"), "text");
    char *out = cJSON_IsString(t) ? strdup(t->valuestring) : NULL;
    cJSON_Delete(root);
    return out;
}

/* The runner's sink: the observer sees each sample, then the log takes it. */
static int fwd_sample(void *ud, const kx_run_sample *s, char *err, size_t errsz)
{
    kx_live *L = ud;
    if (L->obs.sample) L->obs.sample(L->obs.ud, s);
    return L->sink.sample ? L->sink.sample(L->sink.ud, s, err, errsz) : 0;
}

static int fwd_event(void *ud, double t, const char *kind, int phase, const char *detail,
                     char *err, size_t errsz)
{
    kx_live *L = ud;
    return L->sink.event ? L->sink.event(L->sink.ud, t, kind, phase, detail, err, errsz) : 0;
}

static void fwd_progress(void *ud, double t, double t_end, int phase)
{
    kx_live *L = ud;
    if (L->sink.progress) L->sink.progress(L->sink.ud, t, t_end, phase);
}

void kx_live_observe(kx_live *L, const kx_live_observer *obs)
{
    if (obs) L->obs = *obs;
    else memset(&L->obs, 0, sizeof L->obs);
}

int kx_live_open(kx_live *L, const char *script, const char *replay_dir, const char *out,
                 double ramp_s, kx_live_check check, void *check_ud,
                 char *err, size_t errsz)
{
    memset(L, 0, sizeof *L);
    L->ramp_s = ramp_s;
    kx_session *s = &L->s;
    int rc;
    if (replay_dir) {
        if ((rc = kx_runread_load(replay_dir, &L->replay, err, errsz)) != KX_OK) return rc;
        L->have_replay = 1;
        /* the script's text is in run.json */
        char *t = L->replay.json_text ? script_from_json(L->replay.json_text) : NULL;
        if (!t) {
            snprintf(err, errsz, "%s/run.json: no script text to replay", replay_dir);
            return KX_BAD_INPUT;
        }
        char name[KX_PATH_MAX + 16];
        snprintf(name, sizeof name, "%s/run.json (script)", replay_dir);
        /* the gait CSV resolved where the run resolved it (checked below) */
        rc = kx_session_begin_replay(L->replay.json_text, t, name, s, err, errsz);
        free(t);
    } else if (script) {
        rc = kx_session_begin(script, NULL, 0, NULL, s, err, errsz);
    } else {
        rc = kx_session_begin(NULL, live_default_yaml, strlen(live_default_yaml),
                              "live (default)", s, err, errsz);
    }
    if (rc != KX_OK) return rc;
    if ((rc = kx_session_prepare(s, err, errsz)) != KX_OK) return rc;
    if (replay_dir) {
        char where[KX_PATH_MAX + 16];
        snprintf(where, sizeof where, "%s/run.json", replay_dir);
        if (kx_session_check_gait(s, L->replay.json_text, where, err, errsz) != 0)
            return KX_BAD_INPUT;
    }
    L->ctx.script = &s->script;
    L->ctx.tty = 0;
    kx_runlog_sink(&L->ctx, &L->sink);
    L->fwd = (kx_run_sink){ fwd_sample, fwd_event, fwd_progress, L };
    if (kx_runner_create(&s->model, &s->script, &s->curve, s->motion,
                         s->script.output.log_rate_hz, &L->fwd, &L->r, err, errsz) != 0)
        return KX_BAD_INPUT;
    if ((rc = kx_log_check_out(out, err, errsz)) != KX_OK) return rc;
    if (check && (rc = check(L, check_ud, err, errsz)) != KX_OK) return rc;
    if ((rc = kx_log_open(out, s->script.name, kx_runlog_header_for(&s->model), &L->log, L->dir,
                          sizeof L->dir, err, errsz)) != KX_OK)
        return rc;
    L->ctx.log = L->log;
    L->wall0 = kx_clock_s();
    char *text = kx_runlog_json(s, NULL, "incomplete", L->dir, 0, NULL);
    rc = text ? kx_log_write_json(L->log, text, err, errsz)
              : kx_fail_as(KX_INTERNAL, err, errsz, "out of memory for run.json");
    if (rc != KX_OK) {
        free(text);
        kx_log_discard(L->log);     /* no folder for a run that could not start */
        L->log = NULL;
        return rc;
    }
    free(text);
    /* latest: only a run directory that holds its run.json */
    char w[KX_MSG_MAX];
    if (kx_latest_update(out, L->dir, w, sizeof w) != 0)
        snprintf(L->warning, sizeof L->warning, "warning: %s", w);
    else
        L->warning[0] = 0;
    /* The targets a relative command starts from: the script's first phase. */
    const kx_phase *ph = &s->script.phases[0];
    L->cycle = ph->cycle_s;
    L->lo = ph->knee_lo;
    L->hi = ph->knee_hi;
    return KX_OK;
}

/* Logs a control event: "COMMAND | what the motion made of it". */
int kx_live_log_control(kx_live *L, double t, int phase, const char *cmd, const char *what,
                       char *err, size_t errsz)
{
    char detail[2048];
    snprintf(detail, sizeof detail, "%.400s | %.1500s", cmd, what);
    const char *pn = (phase >= 0 && phase < L->s.script.nphases)
                   ? L->s.script.phases[phase].name : "";
    return kx_log_event(L->log, t, "control", pn, detail, err, errsz);
}

int kx_live_apply(kx_live *L, const kx_control *c, int lineno, const char *src,
                  char *msg, size_t msgsz)
{
    char err[600];
    kx_session *s = &L->s;
    double dt = s->model.solver.dt;
    msg[0] = 0;
    /* Time: at T (not before the simulation's present), else now; never
    ** before the session's start (the runner's pre-roll runs before t = 0). */
    double t = kx_runner_time(L->r);
    if (t < 0) t = 0;
    if (c->has_at && fabs(c->at - t) <= 1e-9 && c->at >= kx_motion_last_control(s->motion)) {
        /* the present to rounding (a step's time k*dt is 3.8000000000000003
        ** where the command says 3.8): the command's own time, whether the
        ** simulation stopped just short of it or on it -- never before a
        ** command already applied (the motion refuses going back) */
        t = c->at;
    } else if (c->has_at && c->at > t) {
        int st = kx_runner_advance(L->r, c->at - dt, err, sizeof err);
        if (st == KX_RUN_FAILED) {
            snprintf(msg, msgsz, "%s", err);
            return kx_runner_failure(L->r);
        }
        if (st != KX_RUN_RUNNING) {
            snprintf(msg, msgsz, "%s:%d: the run ended before t = %g s; command ignored",
                     src, lineno, c->at);
            return KX_OK;
        }
        t = c->at;
    }
    kx_motion_sample ms;
    kx_motion_eval(s->motion, t, &ms);
    kx_control applied = *c;
    applied.has_at = 1;
    applied.at = t;
    char text[200];
    kx_control_format(&applied, text, sizeof text);
    int rc = 0;
    if (!L->changed) {
        /* Until the first change the script drives: start from the phase in
        ** progress, not from the first one. */
        int ph = ms.phase >= 0 && ms.phase < s->script.nphases ? ms.phase : 0;
        L->cycle = s->script.phases[ph].cycle_s;
        L->lo = s->script.phases[ph].knee_lo;
        L->hi = s->script.phases[ph].knee_hi;
    }
    double cycle = L->cycle, lo = L->lo, hi = L->hi;
    switch (c->kind) {
    case KX_CTL_SPEED: {
        int ph = ms.phase >= 0 && ms.phase < s->script.nphases ? ms.phase : 0;
        cycle = s->script.phases[ph].cycle_s / c->a;
        char what[120];
        snprintf(what, sizeof what, "the cycle time (%g s / %g)", s->script.phases[ph].cycle_s,
                 c->a);
        rc = kx_script_check_cycle(cycle, what, err, sizeof err);
        if (rc == 0)
            rc = kx_motion_change(s->motion, t, cycle, lo, hi, L->ramp_s, err, sizeof err);
        break;
    }
    case KX_CTL_CYCLE:
        cycle = c->a;
        rc = kx_motion_change(s->motion, t, cycle, lo, hi, L->ramp_s, err, sizeof err);
        break;
    case KX_CTL_RANGE:
        lo = c->a * KX_DEG;
        hi = c->b * KX_DEG;
        rc = kx_motion_change(s->motion, t, cycle, lo, hi, L->ramp_s, err, sizeof err);
        break;
    case KX_CTL_PAUSE:
        rc = kx_motion_pause(s->motion, t, L->ramp_s, err, sizeof err);
        break;
    case KX_CTL_RESUME:
        rc = kx_motion_resume(s->motion, t, L->ramp_s, err, sizeof err);
        break;
    case KX_CTL_END:
        rc = kx_motion_finish(s->motion, t, c->a, err, sizeof err);
        break;
    case KX_CTL_STOP:
        rc = kx_runner_request_stop(L->r, text, err, sizeof err);
        if (rc == 0) { L->stopped = 1; return KX_OK; }   /* logged by the runner */
        break;
    case KX_CTL_GUIDANCE:
        rc = kx_runner_set_guidance(L->r, c->a, err, sizeof err);
        break;
    }
    char e2[600];
    if (rc != 0) {
        snprintf(msg, msgsz, "%s:%d: %s: refused: %s", src, lineno, text, err);
        char what[700];
        snprintf(what, sizeof what, "refused: %s", err);
        if ((rc = kx_live_log_control(L, t, ms.phase, text, what, e2, sizeof e2)) != KX_OK) {
            snprintf(msg, msgsz, "%s", e2);
            return rc;
        }
        L->refused++;
        return KX_OK;
    }
    if (c->kind != KX_CTL_GUIDANCE) {   /* guidance leaves the motion to the script */
        L->cycle = cycle;
        L->lo = lo;
        L->hi = hi;
        L->changed = 1;
    }
    if (c->kind == KX_CTL_END) L->ended = 1;
    /* What the motion recorded (its last control event). */
    int n;
    const kx_motion_event *ev = kx_motion_events(s->motion, &n);
    const char *what = "";
    char gwhat[160];
    for (int i = n - 1; i >= 0; i--)
        if (ev[i].kind == KX_MOTION_EV_CONTROL) { what = ev[i].detail; break; }
    if (c->kind == KX_CTL_GUIDANCE) {
        snprintf(gwhat, sizeof gwhat, "guidance %g, ramped over %g s", c->a,
                 KX_CTL_GUIDANCE_RAMP_S);
        what = gwhat;
    }
    if ((rc = kx_live_log_control(L, t, ms.phase, text, what, e2, sizeof e2)) != KX_OK) {
        snprintf(msg, msgsz, "%s", e2);
        return rc;
    }
    return KX_OK;
}

int kx_live_finish(kx_live *L, char *msg, size_t msgsz)
{
    char err[1024];
    int ret = KX_OK;
    kx_session *s = &L->s;
    L->outcome = KX_RUN_FAILED;
    /* The control input is over: a session changed live has no scripted end
    ** any more, so it ramps down to rest and ends now. */
    if (!L->stopped && !isfinite(kx_motion_end_time(s->motion)) &&
        kx_runner_status(L->r) == KX_RUN_RUNNING) {
        /* It keeps the script's length: the ramp-down ends at the script's
        ** end time, or starts now if that has passed. */
        double t_end = s->script.total_s - L->ramp_s;
        kx_control c = { t_end > kx_runner_time(L->r), t_end, KX_CTL_END, L->ramp_s, 0, 1 };
        ret = kx_live_apply(L, &c, 0, "(end of control input)", msg, msgsz);
        if (ret) return ret;
    }
    int st = kx_runner_advance(L->r, INFINITY, err, sizeof err);
    const char *status = st == KX_RUN_COMPLETE ? "complete"
                       : st == KX_RUN_STOPPED ? "stopped" : "failed";
    if (st == KX_RUN_FAILED) {
        snprintf(msg, msgsz, "%s", err);
        ret = kx_runner_failure(L->r);
    }
    char *text = kx_runlog_json(s, L->r, status, L->dir, kx_clock_s() - L->wall0,
                                st == KX_RUN_FAILED ? err : NULL);
    char e2[600];
    int wst = text ? kx_log_write_json(L->log, text, e2, sizeof e2)
                   : kx_fail_as(KX_INTERNAL, e2, sizeof e2, "out of memory for run.json");
    if (wst != KX_OK) {
        snprintf(msg, msgsz, "%s", e2);
        free(text);
        return wst;
    }
    if (st != KX_RUN_FAILED) {
        free(L->final_json);
        L->final_json = text;
    } else {
        free(text);
    }
    L->outcome = st;
    if (st == KX_RUN_STOPPED) {
        double ts;
        const char *command;
        if (kx_runner_operator_stop(L->r, &ts, &command)) {
            snprintf(msg, msgsz, "stopped at %.3f s by the operator (%.200s)", ts, command);
        } else {
            const char *cause = kx_runner_stop_cause(L->r, &ts);
            snprintf(msg, msgsz, "safety stop at %.3f s: %s", ts, cause);
        }
    }
    return ret;
}

void kx_live_close(kx_live *L)
{
    char e[256];
    if (L->log) kx_log_close(L->log, e, sizeof e);
    kx_runner_destroy(L->r);
    kx_session_free(&L->s);
    if (L->have_replay) kx_runread_free(&L->replay);
    free(L->final_json);
    memset(L, 0, sizeof *L);
}


