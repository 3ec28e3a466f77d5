/*
** kneexo run | validate | summary | simulate
*/
#include "kx_args.h"
#include "kx_base.h"
#include "kx_bounds.h"
#include "kx_file.h"
#include "kx_cmd.h"
#include "kx_kin.h"
#include "kx_log.h"
#include "kx_path.h"
#include "kx_runlog.h"
#include "kx_runner.h"
#include "kx_script_check.h"
#include "kx_session.h"
#include "kx_session_set.h"
#include "kx_signal.h"
#include "kx_assets.h"
#include "kx_model_file.h"
#include "kx_render_load.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include "kx_predict.h"
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>


/* The per-phase effort forecast (kx_predict): the table on `table` (NULL:
** none) and a warning on stderr, with the phase's FILE:LINE:COL, for every
** phase that will reach the force limit.  Returns the number of warnings,
** or -1 with err. */
static int forecast(const kx_session *s, FILE *table, char *err, size_t errsz)
{
    int n = s->script.nphases, warned = 0;
    kx_phase_forecast *f = calloc((size_t)(n > 0 ? n : 1), sizeof *f);
    if (!f) { snprintf(err, errsz, "out of memory"); return -1; }
    if (kx_predict_phases(&s->model, &s->script, &s->curve, f, err, errsz) != 0) {
        free(f);
        return -1;
    }
    if (table)
        fprintf(table, "forecast (reference, one steady cycle per phase, %d samples):\n"
                "%-20s %12s %14s %16s %12s\n", KX_PREDICT_SAMPLES, "phase", "peak_F_N",
                "peak_vel_deg_s", "patient_part_N", "patient_Nm");
    for (int i = 0; i < n; i++) {
        const kx_phase *p = &s->script.phases[i];
        if (table)
            fprintf(table, "%-20.20s %12.1f %14.1f %16.1f %12.2f\n", p->name, f[i].peak_force,
                    f[i].peak_knee_vel / KX_DEG, f[i].patient_force, f[i].peak_patient_torque);
        /* the forecast is the position servo's force; in a force mode (issue
        ** 13) the patient's torques move the knee instead */
        if (f[i].over_limit && p->ctl.mode == KX_MODE_POSITION) {
            fprintf(stderr, "%s: warning: phase '%s' is predicted to need %.0f N (steady "
                    "cycle, at %.0f %% of it; patient torques %.0f N of it), reaching the "
                    "%.0f N force limit: expect a safety stop\n", p->where, p->name,
                    f[i].peak_force, 100.0 * f[i].peak_force_u, f[i].patient_force,
                    s->script.limits.force_max);
            warned++;
        }
    }
    free(f);
    return warned;
}

static void print_warnings(const kx_script *sc);

/* --set KEY=VALUE (or --set=KEY=VALUE): 1 taken, 0 not this flag, -1 error. */
static int set_flag(int argc, char **argv, int *i, kx_override *ov, int *nov,
                    char *err, size_t errsz)
{
    const char *a = argv[*i], *v;
    if (!strcmp(a, "--set")) {
        if (*i + 1 >= argc) { snprintf(err, errsz, "--set: missing KEY=VALUE"); return -1; }
        v = argv[++*i];
    } else if (!strncmp(a, "--set=", 6)) {
        v = a + 6;
    } else {
        return 0;
    }
    if (*nov >= KX_OVERRIDE_MAX) {
        snprintf(err, errsz, "--set: more than %d overrides", KX_OVERRIDE_MAX);
        return -1;
    }
    if (kx_override_parse(v, &ov[*nov], err, errsz) != 0) return -1;
    (*nov)++;
    return 1;
}

int kx_cmd_run(int argc, char **argv)
{
    const char *script = NULL, *out = "runs";
    int quiet = 0, video = 0;
    double rate = 0;
    char err[KX_MSG_MAX];
    static kx_override ov[KX_OVERRIDE_MAX];
    int nov = 0;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        int sr = set_flag(argc, argv, &i, ov, &nov, err, sizeof err);
        if (sr < 0) return kx_cmd_fail("run", KX_EXIT_USAGE, err);
        if (sr > 0) continue;
        if (!strcmp(a, "--out")) {
            if (!v || !*v) return kx_cmd_fail("run", KX_EXIT_USAGE, "--out: missing folder");
            out = v;
            i++;
        } else if (!strcmp(a, "--quiet")) {
            quiet = 1;
        } else if (!strcmp(a, "--video")) {
            video = 1;
        } else if (!strcmp(a, "--rate")) {
            if (kx_arg_number(a, v, 1, 1000, &rate, err, sizeof err) != 0)
                return kx_cmd_fail("run", KX_EXIT_USAGE, err);
            i++;
        } else if (a[0] == '-' && a[1]) {
            return kx_cmd_unknown_option("run", a);
        } else if (!script) {
            script = a;
        } else {
            return kx_cmd_fail("run", KX_EXIT_USAGE, "more than one session script given");
        }
    }
    if (!script && nov > 0)
        return kx_cmd_fail("run", KX_EXIT_USAGE, "--set needs a session script");
    kx_session s;
    int lst = kx_session_load_set(script, ov, nov, &s, err, sizeof err);
    if (lst != KX_OK) {
        kx_session_free(&s);
        return kx_cmd_fail("run", kx_cmd_exit_code(lst), err);
    }
    /* the forecast's warnings, before the run starts */
    if (forecast(&s, NULL, err, sizeof err) < 0) {
        kx_session_free(&s);
        return kx_cmd_fail("run", KX_EXIT_USAGE, err);
    }
    if (!quiet) print_warnings(&s.script);
    if (rate <= 0) rate = s.script.output.log_rate_hz;
    s.script.output.log_rate_hz = rate;   /* run.json records the rate used */
    char dir[KX_PATH_MAX] = "";
    kx_signal_install();
    int rc = kx_cmd_run_session("run", &s, out, quiet, rate, dir, sizeof dir);
    /* The video of the run (--video, or output: video: true), rendered from
    ** its log like `kneexo render` would; a stopped run is rendered too. */
    if ((video || s.script.output.video) && dir[0] &&
        (rc == KX_EXIT_OK || rc == KX_EXIT_SAFETY)) {
        kx_replay_opts o;
        kx_replay_opts_default(&o);
        o.fps = s.script.output.fps;
        o.width = s.script.output.width;
        o.height = s.script.output.height;
        o.camera = kx_camera_parse(s.script.output.camera);
        if (o.camera < 0) o.camera = 0;
        o.progress = !quiet && isatty(2);
        o.interrupt = &kx_signal_caught;
        char path[KX_PATH_MAX];
        const kx_render_api *api = kx_render_load(err, sizeof err);
        int vr = api ? api->replay_video(dir, &o, path, sizeof path, err, sizeof err)
                     : KX_INTERNAL;
        if (vr != KX_OK) {    /* a signal's exit code first: it cut the video short */
            kx_session_free(&s);
            return kx_cmd_fail("run", kx_signal_exit_code() ? kx_signal_exit_code()
                                                            : kx_cmd_exit_code(vr), err);
        }
        if (!quiet) printf("video: %s\n", path);
    }
    kx_session_free(&s);
    if (rc == KX_EXIT_OK) return kx_cmd_finish_stdout("run");
    return rc;
}

/* Prints err's lines (newline-separated) as "kneexo CMD: LINE". */
static void print_lines(const char *cmd, const char *err)
{
    const char *p = err;
    while (*p) {
        size_t n = strcspn(p, "\n");
        fprintf(stderr, "kneexo %s: %.*s\n", cmd, (int)n, p);
        p += n;
        if (*p) p++;
    }
}

/* Prints the script's warnings to stderr. */
static void print_warnings(const kx_script *sc)
{
    int n = sc->nwarnings < KX_SCRIPT_MAX_WARNINGS ? sc->nwarnings : KX_SCRIPT_MAX_WARNINGS;
    for (int i = 0; i < n; i++) fprintf(stderr, "%s\n", sc->warnings[i]);
    if (sc->nwarnings > n)
        fprintf(stderr, "%s: and %d more warnings\n", sc->path, sc->nwarnings - n);
}

int kx_cmd_validate(int argc, char **argv)
{
    static const char use[] =
        "usage: kneexo validate SESSION.yaml [SESSION.yaml ...] [--set KEY=VALUE ...]";
    static kx_override ov[KX_OVERRIDE_MAX];
    int nov = 0, nscripts = 0;
    static char err[KX_SCRIPT_MAX_ERRORS * 1100 + KX_MSG_MAX];
    /* the scripts, in order; --set applies to each of them */
    const char **scripts = calloc((size_t)(argc > 0 ? argc : 1), sizeof *scripts);
    if (!scripts) return kx_cmd_fail("validate", KX_EXIT_INTERNAL, "out of memory");
    for (int i = 0; i < argc; i++) {
        int sr = set_flag(argc, argv, &i, ov, &nov, err, sizeof err);
        if (sr < 0) { free(scripts); return kx_cmd_fail("validate", KX_EXIT_USAGE, err); }
        if (sr > 0) continue;
        if (argv[i][0] == '-' && argv[i][1]) {
            free(scripts);
            return kx_cmd_unknown_option("validate", argv[i]);
        }
        scripts[nscripts++] = argv[i];
    }
    if (nscripts == 0) { free(scripts); return kx_cmd_fail("validate", KX_EXIT_USAGE, use); }
    int bad = 0;
    for (int k = 0; k < nscripts; k++) {
        kx_session s;
        int nerr = 0;
        /* without --set every refusal of the file (up to 20); with --set the
        ** first, located in the file or in the --set that wrote the value */
        int lr = nov == 0
            ? kx_session_validate(scripts[k], KX_SCRIPT_MAX_ERRORS, &s, &nerr, err, sizeof err)
            : kx_session_load_set(scripts[k], ov, nov, &s, err, sizeof err);
        if (lr != 0) {
            print_lines("validate", err);
            if (nerr > KX_SCRIPT_MAX_ERRORS)
                fprintf(stderr, "kneexo validate: %s: and %d more errors\n", scripts[k],
                        nerr - KX_SCRIPT_MAX_ERRORS);
            kx_session_free(&s);
            /* the exit code of the worst: I/O, then internal, then bad input */
            int c = kx_cmd_exit_code(lr);
            if (!bad || c == KX_EXIT_IO || (c == KX_EXIT_INTERNAL && bad == KX_EXIT_USAGE))
                bad = c;
            continue;
        }
        printf("%s%s: valid: session '%s', %d phase%s, %.1f s, patient %.2f m %.1f kg%s\n",
               scripts[k], nov ? " (with --set)" : "", s.script.name, s.script.nphases,
               s.script.nphases == 1 ? "" : "s", s.script.total_s, s.script.patient.height,
               s.script.patient.mass, s.script.patient.limb_load ? ", limb load" : "");
        if (s.design_rep.applied) {
            /* the design: what applying it found (kx_design) */
            const kx_design_report *d = &s.design_rep;
            printf("design:");
            for (int i = 0; i < KX_NDESIGN; i++)
                if (s.script.design.given & (1u << i))
                    printf(" %s %.6g", kx_design_key[i], s.script.design.v[i] * 1e3);
            printf("; re-solved from the shipped design in %d steps; meshes regenerated:",
                   d->steps);
            for (int i = 0; i < KX_NBODY; i++)
                if (d->regenerated & (1u << i)) printf(" %s", kx_body_name[i]);
            printf("; over the knee range: stroke %.2f-%.2f mm, least transmission angle "
                   "%.1f deg, least clearance %.2f mm\n", d->stroke_min * 1e3,
                   d->stroke_max * 1e3, d->min_transmission / KX_DEG, d->min_clearance * 1e3);
        }
        print_warnings(&s.script);
        for (int i = 0; i < s.script.nphases; i++) {
            const kx_phase *p = &s.script.phases[i];
            double v = kx_script_phase_peak_velocity(p, &s.curve);
            if (v > s.script.limits.knee_vel_max)
                fprintf(stderr, "%s: warning: phase '%s' peaks at %.0f deg/s, over the "
                        "%.0f deg/s limit: expect a safety stop\n", p->where, p->name,
                        v / KX_DEG, s.script.limits.knee_vel_max / KX_DEG);
        }
        if (forecast(&s, stdout, err, sizeof err) < 0) {
            print_lines("validate", err);
            bad = 1;
        }
        kx_session_free(&s);
    }
    free(scripts);
    int f = kx_cmd_finish_stdout("validate");
    return bad ? bad : f;
}

int kx_cmd_summary(int argc, char **argv)
{
    if (argc != 1) return kx_cmd_fail("summary", KX_EXIT_USAGE, "usage: kneexo summary RUN_DIR");
    char path[KX_PATH_MAX], err[KX_PATH_MAX + 512];
    if (kx_path_fmt(path, sizeof path, err, sizeof err, "%s/run.json", argv[0]) != 0)
        return kx_cmd_fail("summary", KX_EXIT_USAGE, err);
    char *buf = kx_read_regular(path, "a run.json", 64u << 20, NULL, err, sizeof err);
    if (!buf) return kx_cmd_fail("summary", KX_EXIT_USAGE, err);
    int rc = kx_runlog_print_summary(stdout, buf, err, sizeof err);
    free(buf);
    if (rc != 0) {
        char m[2 * KX_PATH_MAX + 1024];
        snprintf(m, sizeof m, "%s: %s", path, err);
        return kx_cmd_fail("summary", KX_EXIT_USAGE, m);
    }
    return kx_cmd_finish_stdout("summary");
}

/* --- simulate: a steady gait on the Bullet model, CSV on stdout. --- */

typedef struct sim_ctx { long rows; } sim_ctx;

static int sim_sample(void *ud, const kx_run_sample *s, char *err, size_t errsz)
{
    (void)err; (void)errsz;
    sim_ctx *c = ud;
    char row[1024];
    kx_runlog_row(s, row, sizeof row);
    fputs(row, stdout);
    /* and every joint's reaction, Bullet then reference */
    for (int j = 0; j < KX_NJOINT; j++) printf(",%.5f,%.5f", s->react[j][0], s->react[j][1]);
    for (int j = 0; j < KX_NJOINT; j++) printf(",%.5f,%.5f", s->ref_react[j][0], s->ref_react[j][1]);
    fputc('\n', stdout);
    c->rows++;
    return 0;
}

int kx_cmd_simulate(int argc, char **argv)
{
    kx_session s;
    memset(&s, 0, sizeof s);
    kx_patient pt = { 1.70, 72.0, 0 };
    double T = 2.8, lo = 0, hi = 0, dt = 0, rate = 200;
    long cycles = 1;
    int scaled = 0;
    char err[KX_MSG_MAX];
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        int r = kx_cmd_patient_flag(argc, argv, &i, &pt, err, sizeof err);
        if (r < 0) return kx_cmd_fail("simulate", KX_EXIT_USAGE, err);
        if (r > 0) continue;
        if (!strcmp(a, "--cycle-s")) {
            if (kx_arg_bound(a, v, KX_BOUND_CYCLE_S, &T, err, sizeof err) != 0)
                return kx_cmd_fail("simulate", KX_EXIT_USAGE, err);
            i++;
        } else if (!strcmp(a, "--cycles")) {
            if (kx_arg_int(a, v, 1, 100000, &cycles, err, sizeof err) != 0)
                return kx_cmd_fail("simulate", KX_EXIT_USAGE, err);
            i++;
        } else if (!strcmp(a, "--dt")) {
            if (kx_arg_number(a, v, 1e-5, 0.01, &dt, err, sizeof err) != 0)
                return kx_cmd_fail("simulate", KX_EXIT_USAGE, err);
            i++;
        } else if (!strcmp(a, "--rate")) {
            if (kx_arg_number(a, v, 1, 100000, &rate, err, sizeof err) != 0)
                return kx_cmd_fail("simulate", KX_EXIT_USAGE, err);
            i++;
        } else if (!strcmp(a, "--knee-range-deg")) {
            const char *v2 = i + 2 < argc ? argv[i + 2] : NULL;
            if (kx_arg_range(a, v, v2, -180, 180, &lo, &hi, err, sizeof err) != 0)
                return kx_cmd_fail("simulate", KX_EXIT_USAGE, err);
            scaled = 1;
            i += 2;
        } else {
            return kx_cmd_unknown_option("simulate", a);
        }
    }
    /* The steady gait as a session script, through the same parser. */
    char yaml[1024];
    char range[64] = "normative";
    if (scaled) snprintf(range, sizeof range, "[%.17g, %.17g]", lo, hi);
    snprintf(yaml, sizeof yaml,
             "session: simulate\nsteady: true\n"
             "patient: {height_m: %.17g, mass_kg: %.17g, limb_load: %s}\n"
             "phases:\n  - {name: steady, cycles: %ld, cycle_s: %.17g, knee_deg: %s}\n",
             pt.height, pt.mass, pt.limb_load ? "true" : "false", cycles, T, range);
    int bst = kx_session_begin(NULL, yaml, strlen(yaml), "simulate", &s, err, sizeof err);
    if (bst != KX_OK) {
        kx_session_free(&s);
        return kx_cmd_fail("simulate", kx_cmd_exit_code(bst), err);
    }
    if (dt > 0) s.spec.solver.dt = dt;
    if ((bst = kx_session_prepare(&s, err, sizeof err)) != KX_OK) {
        kx_session_free(&s);
        return kx_cmd_fail("simulate", kx_cmd_exit_code(bst), err);
    }
    printf("%s", kx_runlog_header);
    static const char jn[] = "oabcdefgh";
    for (int pass = 0; pass < 2; pass++)
        for (int j = 0; j < KX_NJOINT; j++)
            printf(",%sjoint_%c_fx_N,%sjoint_%c_fy_N", pass ? "ref_" : "", jn[j],
                   pass ? "ref_" : "", jn[j]);
    printf("\n");
    sim_ctx ctx = { 0 };
    kx_run_sink sink = { sim_sample, NULL, NULL, &ctx };
    kx_runner *r;
    if (kx_runner_create(&s.model, &s.script, &s.curve, s.motion, rate, &sink, &r, err,
                         sizeof err) != 0) {
        kx_session_free(&s);
        return kx_cmd_fail("simulate", KX_EXIT_USAGE, err);
    }
    int st = kx_runner_advance(r, INFINITY, err, sizeof err);
    int code = KX_EXIT_OK;
    if (st == KX_RUN_FAILED) {
        code = kx_cmd_fail("simulate", KX_EXIT_INTERNAL, err);
    } else {
        const kx_run_summary *u = kx_runner_total(r);
        fprintf(stderr, "kneexo simulate: %ld samples; Bullet vs reference:", ctx.rows);
        for (int j = 0; j < KX_NVAL; j++)
            fprintf(stderr, " %s %.2e %%", kx_val_name[j], u->val_err_pct[j]);
        fprintf(stderr, "; loop %.2e mm; knee tracking %.2e deg; fallbacks %d\n",
                u->max_loop_err * 1e3, u->max_track_err / KX_DEG, kx_runner_fallbacks(r));
        if (st == KX_RUN_STOPPED) {
            double ts = 0;
            const char *cause = kx_runner_stop_cause(r, &ts);   /* fills ts first */
            fprintf(stderr, "kneexo simulate: safety stop at %.3f s: %s\n", ts, cause);
            code = KX_EXIT_SAFETY;
        }
    }
    kx_runner_destroy(r);
    kx_session_free(&s);
    int f = kx_cmd_finish_stdout("simulate");
    return code ? code : f;
}
