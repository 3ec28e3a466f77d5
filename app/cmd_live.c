/*
** kneexo live — a session changed as it runs: headless from a control file
** (or standard input), or in a window (kx_live_window); the session itself
** is sessions/kx_live.c.  Every control is logged as a `control` event whose detail starts with the command's
** canonical text ("at T COMMAND ARGS"), so a run can be replayed:
** `kneexo live --headless --replay RUN_DIR`.
*/
#include "kx_args.h"
#include "kx_cmd.h"
#include "kx_control.h"
#include "kx_live.h"
#include "kx_live_window.h"
#include "kx_runlog.h"
#include "kx_runner.h"
#include "kx_runread.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static int headless(kx_live *L, const char *control, FILE *f, char *msg, size_t msgsz)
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
    char line[1024];
    int lineno = 0, code = KX_EXIT_OK;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        kx_control c;
        char err[300];
        int r = kx_control_parse(line, &c, err, sizeof err);
        if (r == 0) continue;
        if (r < 0) {
            fprintf(stderr, "kneexo live: %s:%d: %s (line ignored)\n", src, lineno, err);
            char what[400], e2[400];
            snprintf(what, sizeof what, "refused: line %d: %s", lineno, err);
            line[strcspn(line, "\r\n")] = 0;
            double t = kx_runner_time(L->r);
            if (kx_live_log_control(L, t, 0, line, what, e2, sizeof e2) != 0) {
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
    if (f != stdin) fclose(f);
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
            if (kx_live_window_size(v, &wo.w, &wo.h, err, sizeof err) != 0)
                return kx_cmd_fail("live", KX_EXIT_USAGE, err);
            i++;
        } else if (!strcmp(a, "--realtime")) {
            if (kx_arg_number(a, v, 0.05, 100, &wo.speed, err, sizeof err) != 0)
                return kx_cmd_fail("live", KX_EXIT_USAGE, err);
            i++;
        } else if (a[0] == '-' && a[1]) {
            snprintf(err, sizeof err, "unknown option '%s'", a);
            return kx_cmd_fail("live", KX_EXIT_USAGE, err);
        } else if (!script) script = a;
        else return kx_cmd_fail("live", KX_EXIT_USAGE, "more than one session script given");
    }
    if (is_headless && !control && !replay)
        return kx_cmd_fail("live", KX_EXIT_USAGE, "--headless needs --control FILE (or -) or --replay RUN_DIR");
    if (replay && script)
        return kx_cmd_fail("live", KX_EXIT_USAGE, "--replay takes the script from the run; give no SESSION.yaml");
    /* No display: refuse before a run directory is made. */
    wo.quiet = quiet;
    if (!is_headless && kx_live_window_probe(&wo, err, sizeof err) != 0)
        return kx_cmd_fail("live", KX_EXIT_USAGE, err);
    /* The control file is checked before anything runs. */
    FILE *cf = NULL;
    if (is_headless && control && !replay) {
        struct stat st;
        if (strcmp(control, "-") && stat(control, &st) == 0 && S_ISDIR(st.st_mode)) {
            snprintf(err, sizeof err, "%s: is a directory, not a control file", control);
            return kx_cmd_fail("live", KX_EXIT_USAGE, err);
        }
        cf = strcmp(control, "-") ? fopen(control, "r") : stdin;
        if (!cf) {
            snprintf(err, sizeof err, "%s: %s", control, strerror(errno));
            return kx_cmd_fail("live", KX_EXIT_USAGE, err);
        }
    }
    kx_live *L = calloc(1, sizeof *L);
    if (!L) {
        if (cf && cf != stdin) fclose(cf);
        return kx_cmd_fail("live", KX_EXIT_INTERNAL, "out of memory");
    }
    int code = kx_live_open(L, script, replay, out, ramp, err, sizeof err);
    if (L->have_replay && L->replay.note[0])
        fprintf(stderr, "kneexo live: note: %s\n", L->replay.note);
    if (code) {
        if (cf && cf != stdin) fclose(cf);
        kx_live_close(L);
        free(L);
        return kx_cmd_fail("live", code, err);
    }
    char msg[1200] = "";
    if (is_headless) code = headless(L, control, cf, msg, sizeof msg);
    else code = kx_live_window(L, &wo, msg, sizeof msg);
    if (code == KX_EXIT_OK) code = kx_live_finish(L, msg, sizeof msg);
    else {
        char m2[600];
        kx_live_finish(L, m2, sizeof m2);
    }
    if (!quiet && L->final_json) {
        char e2[600];
        kx_runlog_print_summary(stdout, L->final_json, e2, sizeof e2);
        printf("run directory: %s\n", L->dir);
    }
    kx_live_close(L);
    free(L);
    if (code) return kx_cmd_fail("live", code, msg);
    if (msg[0]) fprintf(stderr, "kneexo live: %s\n", msg);
    return kx_cmd_finish_stdout("live");
}
