/*
** kneexo render | snapshot — a run directory to an MP4 video or a PNG still,
** drawn by the render module (kx_render_load), opened once the flags are
** checked.
*/
#include "kx_args.h"
#include "kx_bounds.h"
#include "kx_cmd.h"
#include "kx_path.h"
#include "kx_render_load.h"
#include "kx_replay.h"
#include "kx_signal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#define RENDER_USAGE "usage: kneexo render RUN_DIR [--out FILE.mp4] [--fps N] [--size WxH] " \
    "[--camera " KX_CAM_NAMES_BAR "] [--from T] [--to T] [--no-leg] [--no-hud] " \
    "[--preset P] [--quiet]"
#define SNAPSHOT_USAGE "usage: kneexo snapshot RUN_DIR --t SECONDS [--out FILE.png] " \
    "[--size WxH] [--camera " KX_CAM_NAMES_BAR "] [--no-leg] [--no-hud]"

/* The flags render and snapshot share.  Returns 1 if argv[*i] was one, 0
** if not, -1 on a bad value (message in err). */
static int common_flag(int argc, char **argv, int *i, kx_replay_opts *o,
                       char *err, size_t errsz)
{
    const char *a = argv[*i], *v = *i + 1 < argc ? argv[*i + 1] : NULL;
    if (!strcmp(a, "--out")) {
        if (!v || !*v) { snprintf(err, errsz, "--out: expected a file name"); return -1; }
        o->out = v;
    } else if (!strcmp(a, "--size")) {
        char why[128];
        if (kx_video_size(v, &o->width, &o->height, why, sizeof why) != KX_OK) {
            snprintf(err, errsz, "--size: %s, got '%.40s'", why, v ? v : "");
            return -1;
        }
    } else if (!strcmp(a, "--camera")) {
        o->camera = kx_camera_parse(v);
        if (o->camera < 0) {
            char names[64];
            kx_camera_list(names, sizeof names);
            snprintf(err, errsz, "--camera: expected one of %s, got '%.40s'", names, v ? v : "");
            return -1;
        }
    } else if (!strcmp(a, "--no-leg")) {
        o->leg = 0;
        return 1;
    } else if (!strcmp(a, "--no-hud")) {
        o->hud = 0;
        return 1;
    } else {
        return 0;
    }
    (*i)++;
    return 1;
}

int kx_cmd_render(int argc, char **argv)
{
    const char *cmd = "render";
    char err[KX_MSG_MAX];
    kx_replay_opts o;
    kx_replay_opts_default(&o);
    const char *dir = NULL;
    int quiet = 0;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int c = common_flag(argc, argv, &i, &o, err, sizeof err);
        if (c < 0) return kx_cmd_fail(cmd, KX_EXIT_USAGE, err);
        if (c > 0) continue;
        if (!strcmp(a, "--fps")) {
            long f;
            if (kx_arg_int(a, v, (long)kx_bound_get(KX_BOUND_FPS)->lo,
                           (long)kx_bound_get(KX_BOUND_FPS)->hi, &f, err, sizeof err) != 0)
                return kx_cmd_fail(cmd, KX_EXIT_USAGE, err);
            o.fps = (int)f;
            i++;
        } else if (!strcmp(a, "--from") || !strcmp(a, "--to")) {
            double t;
            if (kx_arg_number(a, v, 0, 1e6, &t, err, sizeof err) != 0)
                return kx_cmd_fail(cmd, KX_EXIT_USAGE, err);
            if (a[2] == 'f') o.from = t; else o.to = t;
            i++;
        } else if (!strcmp(a, "--preset")) {
            static const char *const ok[] = { "ultrafast", "superfast", "veryfast", "faster",
                                              "fast", "medium", NULL };
            int k = 0;
            while (ok[k] && (!v || strcmp(ok[k], v))) k++;
            if (!ok[k]) {
                snprintf(err, sizeof err, "--preset: expected ultrafast, superfast, veryfast, "
                         "faster, fast or medium, got '%.40s'", v ? v : "");
                return kx_cmd_fail(cmd, KX_EXIT_USAGE, err);
            }
            o.preset = ok[k];
            i++;
        } else if (!strcmp(a, "--quiet")) {
            quiet = 1;
        } else if (a[0] == '-' && a[1]) {
            return kx_cmd_unknown_option(cmd, a);
        } else if (!dir) {
            dir = a;
        } else {
            snprintf(err, sizeof err, "one run directory only ('%.60s')\n" RENDER_USAGE, a);
            return kx_cmd_fail(cmd, KX_EXIT_USAGE, err);
        }
    }
    if (!dir) return kx_cmd_fail(cmd, KX_EXIT_USAGE, "no run directory\n" RENDER_USAGE);
    if (o.out) {
        size_t n = strlen(o.out);
        if (n < 5 || strcasecmp(o.out + n - 4, ".mp4") != 0) {
            snprintf(err, sizeof err, "--out: expected a FILE.mp4 (the video is MP4, "
                     "H.264), got '%.200s'", o.out);
            return kx_cmd_fail(cmd, KX_EXIT_USAGE, err);
        }
    }
    o.progress = !quiet && isatty(2);
    kx_replay_stats st;
    o.stats = &st;
    const kx_render_api *api = kx_render_load(err, sizeof err);
    if (!api) return kx_cmd_fail(cmd, KX_EXIT_INTERNAL, err);
    char path[KX_PATH_MAX];
    kx_signal_install();
    o.interrupt = &kx_signal_caught;
    int rs = api->replay_video(dir, &o, path, sizeof path, err, sizeof err);
    if (rs != KX_OK)     /* a signal's exit code first: it cut the video short */
        return kx_cmd_fail(cmd, kx_signal_exit_code() ? kx_signal_exit_code()
                                                      : kx_cmd_exit_code(rs), err);
    if (!quiet)
        fprintf(stderr, "kneexo render: %ld frames, %.2f s at %d fps, %dx%d, in %.1f s "
                "(%.1fx real time)\n", st.frames, st.seconds, o.fps, o.width, o.height,
                st.wall, st.wall > 0 ? st.seconds / st.wall : 0.0);
    printf("%s\n", path);
    return kx_cmd_finish_stdout(cmd);
}

int kx_cmd_snapshot(int argc, char **argv)
{
    const char *cmd = "snapshot";
    char err[KX_MSG_MAX];
    kx_replay_opts o;
    kx_replay_opts_default(&o);
    const char *dir = NULL;
    double t = NAN;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int c = common_flag(argc, argv, &i, &o, err, sizeof err);
        if (c < 0) return kx_cmd_fail(cmd, KX_EXIT_USAGE, err);
        if (c > 0) continue;
        if (!strcmp(a, "--t")) {
            if (kx_arg_number(a, v, 0, 1e6, &t, err, sizeof err) != 0)
                return kx_cmd_fail(cmd, KX_EXIT_USAGE, err);
            i++;
        } else if (a[0] == '-' && a[1]) {
            return kx_cmd_unknown_option(cmd, a);
        } else if (!dir) {
            dir = a;
        } else {
            snprintf(err, sizeof err, "one run directory only ('%.60s')\n" SNAPSHOT_USAGE, a);
            return kx_cmd_fail(cmd, KX_EXIT_USAGE, err);
        }
    }
    if (!dir) return kx_cmd_fail(cmd, KX_EXIT_USAGE, "no run directory\n" SNAPSHOT_USAGE);
    if (isnan(t)) return kx_cmd_fail(cmd, KX_EXIT_USAGE, "--t SECONDS is required\n" SNAPSHOT_USAGE);
    const kx_render_api *api = kx_render_load(err, sizeof err);
    if (!api) return kx_cmd_fail(cmd, KX_EXIT_INTERNAL, err);
    char path[KX_PATH_MAX];
    int rs = api->replay_snapshot(dir, t, &o, path, sizeof path, err, sizeof err);
    if (rs != KX_OK) return kx_cmd_fail(cmd, kx_cmd_exit_code(rs), err);
    printf("%s\n", path);
    return kx_cmd_finish_stdout(cmd);
}
