/*
** kneexo live — a session changed as it runs: headless from a control file
** (or standard input), or in a window (kx_live_window).  Every control is
** logged as a `control` event whose detail starts with the command's
** canonical text ("at T COMMAND ARGS"), so a run can be replayed:
** `kneexo live --headless --replay RUN_DIR`.
*/
#include "kx_clock.h"
#include "kx_args.h"
#include "kx_cmd.h"
#include "kx_control.h"
#include "kx_latest.h"
#include "kx_live.h"
#include "kx_live_window.h"
#include "kx_log.h"
#include "kx_model_file.h"
#include "kx_runlog.h"
#include "kx_runner.h"
#include "kx_runread.h"
#include "kx_script.h"
#include "kx_session.h"
#include "kx_setup.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include <sys/stat.h>

#define DEG (3.14159265358979323846 / 180.0)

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

int kx_live_open(kx_live *L, const char *script, const char *replay_dir, const char *out,
                 int quiet, double ramp_s, kx_live_check check, void *check_ud,
                 char *err, size_t errsz)
{
    memset(L, 0, sizeof *L);
    L->ramp_s = ramp_s;
    L->quiet = quiet;
    kx_session *s = &L->s;
    int rc;
    if (replay_dir) {
        if (kx_runread_load(replay_dir, &L->replay, err, errsz) != 0) return KX_EXIT_USAGE;
        L->have_replay = 1;
        /* the script's text is in run.json */
        char *t = L->replay.json_text ? script_from_json(L->replay.json_text) : NULL;
        if (!t) {
            snprintf(err, errsz, "%s/run.json: no script text to replay", replay_dir);
            return KX_EXIT_USAGE;
        }
        char name[1100];
        snprintf(name, sizeof name, "%s/run.json (script)", replay_dir);
        rc = kx_session_begin(NULL, t, strlen(t), name, s, err, errsz);
        free(t);
    } else if (script) {
        rc = kx_session_begin(script, NULL, 0, NULL, s, err, errsz);
    } else {
        rc = kx_session_begin(NULL, live_default_yaml, strlen(live_default_yaml),
                              "live (default)", s, err, errsz);
    }
    if (rc != 0) return KX_EXIT_USAGE;
    if (kx_session_prepare(s, err, errsz) != 0) return KX_EXIT_USAGE;
    L->ctx.script = &s->script;
    L->ctx.tty = 0;
    kx_runlog_sink(&L->ctx, &L->sink);
    if (kx_runner_create(&s->model, &s->script, &s->curve, s->motion,
                         s->script.output.log_rate_hz, &L->sink, &L->r, err, errsz) != 0)
        return KX_EXIT_USAGE;
    if (check && (rc = check(L, check_ud, err, errsz)) != 0) return rc;
    if (kx_log_open(out, s->script.name, kx_runlog_header, &L->log, L->dir, sizeof L->dir,
                    err, errsz) != 0)
        return KX_EXIT_IO;
    L->ctx.log = L->log;
    char e3[1200];
    if (kx_latest_update(out, L->dir, e3, sizeof e3) != 0)
        fprintf(stderr, "kneexo live: warning: %s\n", e3);
    L->wall0 = kx_clock_s();
    char *text = kx_runlog_json(s, NULL, "incomplete", L->dir, 0, NULL);
    if (!text || kx_log_write_json(L->log, text, err, errsz) != 0) {
        free(text);
        return KX_EXIT_IO;
    }
    free(text);
    /* The targets a relative command starts from: the script's first phase. */
    const kx_phase *ph = &s->script.phases[0];
    L->cycle = ph->cycle_s;
    L->lo = ph->knee_lo;
    L->hi = ph->knee_hi;
    return KX_EXIT_OK;
}

/* Logs a control event: "COMMAND | what the motion made of it". */
static int log_control(kx_live *L, double t, int phase, const char *cmd, const char *what,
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
    if (c->has_at && c->at > t) {
        int io = 0;
        int st = kx_runner_advance(L->r, c->at - dt, &io, err, sizeof err);
        if (st == KX_RUN_FAILED) {
            snprintf(msg, msgsz, "%s", err);
            return io ? KX_EXIT_IO : KX_EXIT_INTERNAL;
        }
        if (st != KX_RUN_RUNNING) {
            snprintf(msg, msgsz, "%s:%d: the run ended before t = %g s; command ignored",
                     src, lineno, c->at);
            return KX_EXIT_OK;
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
        lo = c->a * DEG;
        hi = c->b * DEG;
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
        if (rc == 0) { L->stopped = 1; return KX_EXIT_OK; }   /* logged by the runner */
        break;
    }
    char e2[600];
    if (rc != 0) {
        snprintf(msg, msgsz, "%s:%d: %s: refused: %s", src, lineno, text, err);
        char what[700];
        snprintf(what, sizeof what, "refused: %s", err);
        if (log_control(L, t, ms.phase, text, what, e2, sizeof e2) != 0) {
            snprintf(msg, msgsz, "%s", e2);
            return KX_EXIT_IO;
        }
        L->refused++;
        return KX_EXIT_OK;
    }
    L->cycle = cycle;
    L->lo = lo;
    L->hi = hi;
    L->changed = 1;
    if (c->kind == KX_CTL_END) L->ended = 1;
    /* What the motion recorded (its last control event). */
    int n;
    const kx_motion_event *ev = kx_motion_events(s->motion, &n);
    const char *what = "";
    for (int i = n - 1; i >= 0; i--)
        if (ev[i].kind == KX_MOTION_EV_CONTROL) { what = ev[i].detail; break; }
    if (log_control(L, t, ms.phase, text, what, e2, sizeof e2) != 0) {
        snprintf(msg, msgsz, "%s", e2);
        return KX_EXIT_IO;
    }
    return KX_EXIT_OK;
}

int kx_live_finish(kx_live *L, char *msg, size_t msgsz)
{
    char err[1024];
    int code = KX_EXIT_OK;
    kx_session *s = &L->s;
    /* The control input is over: a session changed live has no scripted end
    ** any more, so it ramps down to rest and ends now. */
    if (!L->stopped && !isfinite(kx_motion_end_time(s->motion)) &&
        kx_runner_status(L->r) == KX_RUN_RUNNING) {
        /* It keeps the script's length: the ramp-down ends at the script's
        ** end time, or starts now if that has passed. */
        double t_end = s->script.total_s - L->ramp_s;
        kx_control c = { t_end > kx_runner_time(L->r), t_end, KX_CTL_END, L->ramp_s, 0, 1 };
        code = kx_live_apply(L, &c, 0, "(end of control input)", msg, msgsz);
        if (code) return code;
    }
    int io = 0;
    int st = kx_runner_advance(L->r, INFINITY, &io, err, sizeof err);
    const char *status = st == KX_RUN_COMPLETE ? "complete"
                       : st == KX_RUN_STOPPED ? "stopped" : "failed";
    if (st == KX_RUN_FAILED) {
        snprintf(msg, msgsz, "%s", err);
        code = io ? KX_EXIT_IO : KX_EXIT_INTERNAL;
    }
    char *text = kx_runlog_json(s, L->r, status, L->dir, kx_clock_s() - L->wall0,
                                st == KX_RUN_FAILED ? err : NULL);
    char e2[600];
    if (!text || kx_log_write_json(L->log, text, e2, sizeof e2) != 0) {
        snprintf(msg, msgsz, "%s", text ? e2 : "out of memory");
        free(text);
        return KX_EXIT_IO;
    }
    if (!L->quiet && st != KX_RUN_FAILED) {
        kx_runlog_print_summary(stdout, text, e2, sizeof e2);
        printf("run directory: %s\n", L->dir);
    } else if (L->quiet) {
        printf("%s\n", L->dir);    /* all --quiet prints */
    }
    free(text);
    if (st == KX_RUN_STOPPED && code == KX_EXIT_OK) {
        double ts;
        const char *command;
        if (kx_runner_operator_stop(L->r, &ts, &command)) {
            snprintf(msg, msgsz, "stopped at %.3f s by the operator (%.200s)", ts, command);
        } else {
            const char *cause = kx_runner_stop_cause(L->r, &ts);
            snprintf(msg, msgsz, "safety stop at %.3f s: %s", ts, cause);
        }
        code = KX_EXIT_SAFETY;
    }
    return code;
}

void kx_live_close(kx_live *L)
{
    char e[256];
    if (L->log) kx_log_close(L->log, e, sizeof e);
    kx_runner_destroy(L->r);
    kx_session_free(&L->s);
    if (L->have_replay) kx_runread_free(&L->replay);
    memset(L, 0, sizeof *L);
}


/* The control file, read and checked in full once the script is known (its
** length bounds the `at` times) and before the run directory is made. */
typedef struct file_check {
    FILE *f;
    const char *name;
    kx_control_item *items;
    int nitems;
} file_check;

static int headless(kx_live *L, const char *control, FILE *f, const file_check *fc,
                    char *msg, size_t msgsz)
{
    if (L->have_replay) {
        /* The control events of the run, as they were applied. */
        for (int i = 0; i < L->replay.nevents; i++) {
            const kx_run_event *e = &L->replay.events[i];
            if (strcmp(e->kind, "control") != 0) continue;
            char line[400];
            snprintf(line, sizeof line, "%s", e->detail);
            /* "COMMAND | what it did"; a stop is logged as the bare command */
            char *bar = strstr(line, " | ");
            if (bar && strstr(bar, "| refused")) continue;
            if (bar) *bar = 0;
            kx_control c;
            char err[300];
            if (kx_control_parse(line, &c, err, sizeof err) != 1) continue;
            int code = kx_live_apply(L, &c, i + 2, "events.csv", msg, msgsz);
            if (code) return code;
            if (msg[0]) fprintf(stderr, "kneexo live: %s\n", msg);
        }
        /* A stop is logged by the runner as a control event too. */
        return KX_EXIT_OK;
    }
    const char *src = strcmp(control, "-") ? control : "<stdin>";
    int code = KX_EXIT_OK;
    if (fc) {
        /* A control file, checked in full before the session started. */
        for (int i = 0; i < fc->nitems; i++) {
            code = kx_live_apply(L, &fc->items[i].c, fc->items[i].lineno, src, msg, msgsz);
            if (code) break;
            if (msg[0]) { fprintf(stderr, "kneexo live: %s\n", msg); msg[0] = 0; }
            if (L->stopped || L->ended) break;
        }
        return code;
    }
    /* A stream (standard input, a pipe): line by line, the same rules; a
    ** refused line is reported, logged, and changes nothing. */
    kx_control_line line;
    kx_control_seq seq;
    kx_control_seq_init(&seq, L->s.script.total_s);
    int lineno = 0;
    for (;;) {
        int got = kx_control_read_line(f, &line);
        if (got < 0) {
            snprintf(msg, msgsz, "%s: reading failed: %s", src, strerror(errno));
            code = KX_EXIT_IO;
            break;
        }
        if (got == 0) break;
        lineno++;
        kx_control c;
        char err[400];
        int r = kx_control_check(&line, &seq, &c, err, sizeof err);
        if (r == 0) continue;
        if (r < 0) {
            if (line.binary) {
                /* the input ends here; the session ends as at the input's end */
                snprintf(msg, msgsz, "%s:%d: %s: control input refused from here", src,
                         lineno, err);
                code = KX_EXIT_USAGE;
                break;
            }
            fprintf(stderr, "kneexo live: %s:%d: %s (line ignored)\n", src, lineno, err);
            char what[500], e2[400], shown[80];
            snprintf(what, sizeof what, "refused: line %d: %s", lineno, err);
            /* the line as text: printable bytes of its start */
            size_t k = 0;
            for (; k + 1 < sizeof shown && line.text[k]; k++)
                shown[k] = (unsigned char)line.text[k] >= 32 && line.text[k] != 127
                         ? line.text[k] : '?';
            shown[k] = 0;
            shown[strcspn(shown, "\r")] = 0;
            double t = kx_runner_time(L->r);
            if (log_control(L, t < 0 ? 0 : t, 0, shown, what, e2, sizeof e2) != 0) {
                snprintf(msg, msgsz, "%s", e2);
                code = KX_EXIT_IO;
                break;
            }
            L->refused++;
            continue;
        }
        code = kx_live_apply(L, &c, lineno, src, msg, msgsz);
        if (code) break;
        if (msg[0]) { fprintf(stderr, "kneexo live: %s\n", msg); msg[0] = 0; }
        if (L->stopped || L->ended) break;
    }
    return code;
}

static int check_control_file(kx_live *L, void *ud, char *err, size_t errsz)
{
    file_check *fc = ud;
    int io = 0;
    if (kx_control_load(fc->f, fc->name, L->s.script.total_s, &fc->items, &fc->nitems, &io,
                        err, errsz) != 0)
        return io ? KX_EXIT_IO : KX_EXIT_USAGE;
    return KX_EXIT_OK;
}

/* Prints a message of several lines, each as "kneexo live: LINE". */
static int fail_lines(int code, const char *msg)
{
    const char *p = msg;
    do {
        size_t n = strcspn(p, "\n");
        fprintf(stderr, "kneexo live: %.*s\n", (int)n, p);
        p += n;
    } while (*p && *++p);
    return code;
}

int kx_cmd_live(int argc, char **argv)
{
    const char *script = NULL, *control = NULL, *out = "runs", *replay = NULL;
    int is_headless = 0, quiet = 0;
    double ramp = 2.0, speed = 1.0;
    char err[1024];
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--headless")) is_headless = 1;
        else if (!strcmp(a, "--quiet")) quiet = 1;
        else if (!strcmp(a, "--control")) {
            if (!v) return kx_cmd_fail("live", KX_EXIT_USAGE, "--control: missing FILE (or -)");
            control = v; i++;
        } else if (!strcmp(a, "--out")) {
            if (!v || !*v) return kx_cmd_fail("live", KX_EXIT_USAGE, "--out: missing folder");
            out = v; i++;
        } else if (!strcmp(a, "--replay")) {
            if (!v) return kx_cmd_fail("live", KX_EXIT_USAGE, "--replay: missing RUN_DIR");
            replay = v; i++;
        } else if (!strcmp(a, "--ramp-s")) {
            if (kx_arg_number(a, v, 0.05, 60, &ramp, err, sizeof err) != 0)
                return kx_cmd_fail("live", KX_EXIT_USAGE, err);
            i++;
        } else if (!strcmp(a, "--size")) {
            if (kx_live_window_size(v, err, sizeof err) != 0)
                return kx_cmd_fail("live", KX_EXIT_USAGE, err);
            i++;
        } else if (!strcmp(a, "--realtime")) {
            if (kx_arg_number(a, v, 0.05, 100, &speed, err, sizeof err) != 0)
                return kx_cmd_fail("live", KX_EXIT_USAGE, err);
            i++;
        } else if (a[0] == '-' && a[1]) {
            return kx_cmd_unknown_option("live", a);
        } else if (!script) script = a;
        else return kx_cmd_fail("live", KX_EXIT_USAGE, "more than one session script given");
    }
    if (is_headless && !control && !replay)
        return kx_cmd_fail("live", KX_EXIT_USAGE, "--headless needs --control FILE (or -) or --replay RUN_DIR");
    if (replay && script)
        return kx_cmd_fail("live", KX_EXIT_USAGE, "--replay takes the script from the run; give no SESSION.yaml");
    /* No display: refuse before a run directory is made. */
    if (!is_headless && kx_live_window_probe(err, sizeof err) != 0)
        return kx_cmd_fail("live", KX_EXIT_USAGE, err);
    /* The control input: a regular file is read and checked in full before
    ** anything runs; standard input, a pipe or a terminal is read line by
    ** line as the session goes; anything else (a device) is refused. */
    FILE *cf = NULL;
    file_check fc = { 0 };
    int from_file = 0;
    if (is_headless && control && !replay) {
        int is_stdin = !strcmp(control, "-");
        struct stat st;
        if (!is_stdin && stat(control, &st) == 0 && S_ISDIR(st.st_mode)) {
            snprintf(err, sizeof err, "%s: is a directory, not a control file", control);
            return kx_cmd_fail("live", KX_EXIT_USAGE, err);
        }
        cf = is_stdin ? stdin : fopen(control, "r");
        if (!cf) {
            snprintf(err, sizeof err, "%s: %s", control, strerror(errno));
            return kx_cmd_fail("live", KX_EXIT_USAGE, err);
        }
        const char *name = is_stdin ? "standard input" : control;
        if (fstat(fileno(cf), &st) != 0) {
            snprintf(err, sizeof err, "%s: %s", name, strerror(errno));
            if (!is_stdin) fclose(cf);
            return kx_cmd_fail("live", KX_EXIT_IO, err);
        }
        struct stat nul;
        int is_null = S_ISCHR(st.st_mode) && stat("/dev/null", &nul) == 0 &&
                      st.st_rdev == nul.st_rdev;    /* empty input: no control */
        int stream = S_ISFIFO(st.st_mode) || S_ISSOCK(st.st_mode) || isatty(fileno(cf)) ||
                     is_null;
        if (!S_ISREG(st.st_mode) && !stream) {
            snprintf(err, sizeof err, "%s: not a regular file, a pipe or a terminal "
                     "(a device?); refused", name);
            if (!is_stdin) fclose(cf);
            return kx_cmd_fail("live", KX_EXIT_USAGE, err);
        }
        from_file = !is_stdin && S_ISREG(st.st_mode);
        fc.f = cf;
        fc.name = control;
    }
    static kx_live L;
    static char big[8192];
    int code = kx_live_open(&L, script, replay, out, quiet, ramp,
                            from_file ? check_control_file : NULL, &fc, big, sizeof big);
    if (code) {
        if (cf && cf != stdin) fclose(cf);
        free(fc.items);
        kx_live_close(&L);
        return fail_lines(code, big);
    }
    char msg[1200] = "";
    if (is_headless) code = headless(&L, control, cf, from_file ? &fc : NULL, msg, sizeof msg);
    else code = kx_live_window(&L, speed, msg, sizeof msg);
    if (cf && cf != stdin) fclose(cf);
    free(fc.items);
    if (code == KX_EXIT_OK) code = kx_live_finish(&L, msg, sizeof msg);
    else {
        char m2[600];
        kx_live_finish(&L, m2, sizeof m2);
    }
    kx_live_close(&L);
    if (code) return kx_cmd_fail("live", code, msg);
    if (msg[0]) fprintf(stderr, "kneexo live: %s\n", msg);
    return kx_cmd_finish_stdout("live");
}
