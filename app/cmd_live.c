/*
** kneexo live — a session changed as it runs: headless from a control file
** (or standard input), or in a window (kx_live_window, in the render module); the session itself
** is sessions/kx_live.c.  Every control is logged as a `control` event whose detail starts with the command's
** canonical text ("at T COMMAND ARGS"), so a run can be replayed:
** `kneexo live --headless --replay RUN_DIR`.
*/
#include "kx_args.h"
#include "kx_cmd.h"
#include "kx_control.h"
#include "kx_live.h"
#include "kx_path.h"
#include "kx_render_load.h"
#include "kx_runlog.h"
#include "kx_runner.h"
#include "kx_runread.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct file_check {
    FILE *f;
    const char *name;
    kx_control_item *items;
    int nitems;
} file_check;

/* The control input applied to the session; returns a kx_status. */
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
            int st = kx_live_apply(L, &c, i + 2, "events.csv", msg, msgsz);
            if (st) return st;
            if (msg[0]) fprintf(stderr, "kneexo live: %s\n", msg);
        }
        /* A stop is logged by the runner as a control event too. */
        return KX_OK;
    }
    const char *src = strcmp(control, "-") ? control : "<stdin>";
    int st = KX_OK;
    if (fc) {
        /* A control file, checked in full before the session started. */
        for (int i = 0; i < fc->nitems; i++) {
            st = kx_live_apply(L, &fc->items[i].c, fc->items[i].lineno, src, msg, msgsz);
            if (st) break;
            if (msg[0]) { fprintf(stderr, "kneexo live: %s\n", msg); msg[0] = 0; }
            if (L->stopped || L->ended) break;
        }
        return st;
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
            st = KX_IO;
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
                st = KX_BAD_INPUT;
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
            if ((st = kx_live_log_control(L, t < 0 ? 0 : t, 0, shown, what, e2, sizeof e2)) !=
                KX_OK) {
                snprintf(msg, msgsz, "%s", e2);
                break;
            }
            L->refused++;
            continue;
        }
        st = kx_live_apply(L, &c, lineno, src, msg, msgsz);
        if (st) break;
        if (msg[0]) { fprintf(stderr, "kneexo live: %s\n", msg); msg[0] = 0; }
        if (L->stopped || L->ended) break;
    }
    return st;
}

/* kx_live_open's check: the control file read and checked in full before
** the run directory is made; returns a kx_status. */
static int check_control_file(kx_live *L, void *ud, char *err, size_t errsz)
{
    file_check *fc = ud;
    int st = kx_control_load(fc->f, fc->name, L->s.script.total_s, &fc->items, &fc->nitems,
                             err, errsz);
    if (st != KX_OK)
        return st;
    return kx_control_check_guidance(fc->items, fc->nitems, &L->s.script, fc->name, err,
                                     errsz);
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
    double ramp = 2.0;
    kx_live_window_opts wo = { 1.0, 0, 0, 0 };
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
            if (kx_arg_window_size(v, &wo.w, &wo.h, err, sizeof err) != 0)
                return kx_cmd_fail("live", KX_EXIT_USAGE, err);
            i++;
        } else if (!strcmp(a, "--realtime")) {
            if (kx_arg_number(a, v, 0.05, 100, &wo.speed, err, sizeof err) != 0)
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
    wo.quiet = quiet;
    const kx_render_api *api = NULL;       /* the window draws: the render module */
    if (!is_headless) {
        api = kx_render_load(err, sizeof err);
        if (!api) return kx_cmd_fail("live", KX_EXIT_INTERNAL, err);
        if (api->live_window_probe(&wo, err, sizeof err) != 0)
            return kx_cmd_fail("live", KX_EXIT_USAGE, err);
    }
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
    kx_live *L = calloc(1, sizeof *L);
    if (!L) {
        if (cf && cf != stdin) fclose(cf);
        return kx_cmd_fail("live", KX_EXIT_INTERNAL, "out of memory");
    }
    static char big[8192 + KX_MSG_MAX];
    int st = kx_live_open(L, script, replay, out, ramp,
                          from_file ? check_control_file : NULL, &fc, big, sizeof big);
    if (L->have_replay && L->replay.note[0])
        fprintf(stderr, "kneexo live: note: %s\n", L->replay.note);
    if (st != KX_OK) {
        if (cf && cf != stdin) fclose(cf);
        free(fc.items);
        kx_live_close(L);
        free(L);
        return fail_lines(kx_cmd_exit_code(st), big);
    }
    if (L->warning[0]) fprintf(stderr, "kneexo live: %s\n", L->warning);
    char msg[1200] = "";
    if (is_headless) st = headless(L, control, cf, from_file ? &fc : NULL, msg, sizeof msg);
    else st = api->live_window(L, &wo, msg, sizeof msg);
    if (cf && cf != stdin) fclose(cf);
    free(fc.items);
    if (st == KX_OK) st = kx_live_finish(L, msg, sizeof msg);
    else {
        char m2[600];
        kx_live_finish(L, m2, sizeof m2);
    }
    /* The exit code: a failure's status, else the run's outcome (a stop,
    ** the operator's or a safety stop, is 3 with its cause in msg). */
    int code = st != KX_OK ? kx_cmd_exit_code(st)
             : L->outcome == KX_RUN_STOPPED ? KX_EXIT_SAFETY : KX_EXIT_OK;
    if (!quiet && L->final_json) {
        char e2[600];
        kx_runlog_print_summary(stdout, L->final_json, e2, sizeof e2);
        printf("run directory: %s\n", L->dir);
    } else if (quiet) {
        printf("%s\n", L->dir);    /* all --quiet prints: R=$(kneexo live ... --quiet) */
    }
    kx_live_close(L);
    free(L);
    if (code) return kx_cmd_fail("live", code, msg);
    if (msg[0]) fprintf(stderr, "kneexo live: %s\n", msg);
    return kx_cmd_finish_stdout("live");
}
