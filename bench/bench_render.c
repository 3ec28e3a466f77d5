/*
** bench_render — video export speed (issue 5, item 7).  Runs a 60 s
** session into a temporary directory, then exports it (kx_replay_video:
** log -> kinematics -> OSMesa frame + HUD -> x264 on the encoding thread ->
** MP4) at 1280x720 and 640x480, 30 fps, three times each; prints the median
** frames per second and real-time factor, and the renderer alone (no
** encoding) for comparison.  Targets: >= 3x real time at 720p, >= 6x at
** 640x480.
**
** usage: bench_render [SECONDS]   (session length, default 60)
*/
#define _POSIX_C_SOURCE 200809L
#include "kx_bench.h"
#include "kx_base.h"
#include "kx_clock.h"
#include "kx_cmd.h"
#include "kx_kin.h"
#include "kx_render.h"
#include "kx_replay.h"
#include "kx_session.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

static double cpu_s(void)
{
    struct rusage u;
    getrusage(RUSAGE_SELF, &u);
    return u.ru_utime.tv_sec + u.ru_utime.tv_usec * 1e-6 + u.ru_stime.tv_sec +
           u.ru_stime.tv_usec * 1e-6;
}

/* Renderer alone: n frames of a swinging knee, with the HUD. */
static double render_only_fps(const kx_model *m, int w, int h, int n)
{
    kx_render *r;
    char err[512];
    if (kx_render_create(w, h, m, &r, err, sizeof err) != 0) {
        fprintf(stderr, "bench_render: %s\n", err);
        return 0;
    }
    kx_pose p;
    kx_hud_info hud = { "bench", "walk", 0, 1, 0, 60, 0, 0, 100, 2500, 0, NULL };
    double t0 = kx_clock_s();
    for (int k = 0; k < n; k++) {
        double th = 0.5 * (1 - cos(k * 0.1)) * 60 * KX_DEG;
        kx_kin_solve_knee(m, th, k ? p.q : NULL, &p, err, sizeof err);
        hud.t = k / 30.0;
        if (kx_render_draw(r, &p, KX_CAM_SIDE, &hud, err, sizeof err) != 0) break;
    }
    double fps = n / (kx_clock_s() - t0);
    kx_render_destroy(r);
    return fps;
}

int main(int argc, char **argv)
{
    double T = argc > 1 ? atof(argv[1]) : 60;
    if (!(T >= 1 && T <= 600)) {
        fprintf(stderr, "usage: bench_render [SECONDS 1..600]\n");
        return 2;
    }
    char dir[] = "/tmp/kx_bench_render.XXXXXX";
    if (!mkdtemp(dir)) { perror("bench_render: mkdtemp"); return 1; }
    char script[1200], rundir[1024], err[1024];
    snprintf(script, sizeof script, "%s/bench.yaml", dir);
    FILE *f = fopen(script, "w");
    if (!f) { perror("bench_render"); return 1; }
    fprintf(f, "session: render bench\nphases:\n  - name: walk\n    duration_s: %g\n"
            "    cycle_s: 2.0\n    knee_deg: [0, 60]\n    ramp_s: 2\n", T);
    fclose(f);
    kx_session s;
    if (kx_session_load(script, &s, err, sizeof err) != 0) {
        fprintf(stderr, "bench_render: %s\n", err);
        return 1;
    }
    if (kx_cmd_run_session("bench_render", &s, dir, 1, 200, rundir, sizeof rundir) != 0) {
        kx_session_free(&s);
        return 1;
    }
    printf("bench_render: %.0f s session, 30 fps, x264 veryfast crf 23, median of 3\n", T);
    static const int size[2][2] = { { 1280, 720 }, { 640, 480 } };
    static const double target[2] = { 3, 6 };
    int fail = 0;
    for (int z = 0; z < 2; z++) {
        double wall[3], cpu[3];
        long tris = 0, frames = 0;
        char out[1300];
        snprintf(out, sizeof out, "%s/bench.mp4", dir);
        for (int k = 0; k < 3; k++) {
            kx_replay_opts o;
            kx_replay_stats st;
            kx_replay_opts_default(&o);
            o.width = size[z][0];
            o.height = size[z][1];
            o.out = out;
            o.stats = &st;
            double c0 = cpu_s(), t0 = kx_clock_s();
            int rc = kx_replay_video(rundir, &o, NULL, 0, err, sizeof err);
            wall[k] = kx_clock_s() - t0;
            cpu[k] = cpu_s() - c0;
            if (rc != 0) {
                fprintf(stderr, "bench_render: %s\n", err);
                return 1;
            }
            tris = st.triangles;
            frames = st.frames;
        }
        double ws[3];
        memcpy(ws, wall, sizeof ws);
        kx_bench_sort(ws, 3);
        kx_bench_sort(cpu, 3);
        double rt = frames / 30.0 / ws[1];
        double ro = render_only_fps(&s.model, size[z][0], size[z][1], 300);
        printf("  %4dx%-4d  %ld frames  %.2f s (runs %.2f %.2f %.2f)  %.1f fps  %.2fx real time"
               "  (target %.0fx: %s)  cpu %.2f s  render alone %.1f fps  %ld triangles\n",
               size[z][0], size[z][1], frames, ws[1], wall[0], wall[1], wall[2],
               frames / ws[1], rt, target[z], rt >= target[z] ? "met" : "MISSED", cpu[1],
               ro, tris);
        if (rt < target[z]) fail = 1;
    }
    kx_session_free(&s);
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) fprintf(stderr, "bench_render: could not remove %s\n", dir);
    return fail;
}
