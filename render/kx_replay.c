/*
** kx_replay — a run directory back into pictures.  Reads the log
** (kx_runread), builds the model for the run's patient (kx_assets), and for
** each frame time interpolates the log, solves the pose and draws it
** (kx_render); frames go to the encoder thread (kx_video) or to a PNG.
*/
#define _POSIX_C_SOURCE 200809L
#include "kx_clock.h"
#include "kx_replay.h"

#include "kx_base.h"
#include "kx_bounds.h"
#include "kx_kin.h"
#include "kx_path.h"
#include "kx_png.h"
#include "kx_render.h"
#include "kx_runread.h"
#include "kx_assets.h"
#include "kx_design.h"
#include "kx_model_file.h"
#include "kx_video.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>


/* A loaded run, ready to give frames. */
typedef struct replay {
    kx_run_data d;
    kx_model m;
    int have_model;
    int c_phase, c_knee_cmd, c_knee, c_force, c_state;
    int c_hip;                  /* hip_deg (issue 12), -1 in older runs */
    double hip;                 /* rad, at the last replay_at */
    double t0, t1;                /* first and last sample, s */
    const char *cause;            /* the safety stop's cause, or NULL */
    double cause_t;
    kx_pose pose;                 /* last solved pose (continuity) */
    int have_pose;
    int fallbacks;
} replay;

static void replay_free(replay *r)
{
    if (r->have_model) kx_model_free(&r->m);
    kx_runread_free(&r->d);
}

/* Returns a kx_status. */
static int replay_load(const char *dir, replay *r, char *err, size_t errsz)
{
    memset(r, 0, sizeof *r);
    int st = kx_runread_load(dir, &r->d, err, errsz);
    if (st != KX_OK) return st;
    if (r->d.note[0]) fprintf(stderr, "kneexo: note: %s\n", r->d.note);
    static const char *const need[] = { "t_s", "knee_deg" };
    for (int i = 0; i < 2; i++)
        if (kx_runread_col(&r->d, need[i]) < 0) {
            snprintf(err, errsz, "%s/samples.csv: no column %s", dir, need[i]);
            return KX_BAD_INPUT;
        }
    if (r->d.nrows < 1) {
        snprintf(err, errsz, "%s/samples.csv: no samples", dir);
        return KX_BAD_INPUT;
    }
    r->c_knee = kx_runread_col(&r->d, "knee_deg");
    r->c_knee_cmd = kx_runread_col(&r->d, "knee_cmd_deg");
    r->c_force = kx_runread_col(&r->d, "actuator_force_N");
    r->c_phase = kx_runread_col(&r->d, "phase");
    r->c_state = kx_runread_col(&r->d, "state");
    r->c_hip = kx_runread_col(&r->d, "hip_deg");
    r->t0 = r->d.col[0][0];
    r->t1 = r->d.col[0][r->d.nrows - 1];
    for (int i = 0; i < r->d.nevents; i++)
        if (!strcmp(r->d.events[i].kind, "safety_stop")) {
            r->cause = r->d.events[i].detail;
            r->cause_t = r->d.events[i].t;
            break;
        }
    kx_patient p = { r->d.height, r->d.mass, r->d.limb_load };
    char e2[512], mp[KX_PATH_MAX];
    kx_model_spec spec;
    if (kx_path_fmt(mp, sizeof mp, e2, sizeof e2, "%s/kneexo-model.yaml", kx_assets_dir()) != 0 ||
        kx_model_file_load(mp, &spec, e2, sizeof e2) != 0) {
        snprintf(err, errsz, "%s: %s", dir, e2);
        return KX_BAD_INPUT;
    }
    /* the run's design (run.json design:), judged over the run's knee range */
    kx_design des;
    kx_design_of(&spec.geom, &des);
    for (int i = 0; i < KX_NDESIGN; i++)
        if (r->d.design_given & (1u << i)) {
            des.v[i] = r->d.design_mm[i] * 1e-3;
            des.given |= 1u << i;
        }
    kx_limits lim = spec.limits;
    lim.knee_min = r->d.knee_min * KX_DEG;
    lim.knee_max = r->d.knee_max * KX_DEG;
    if (kx_assets_build_design(NULL, &spec, &des, &p, &lim, &r->m, NULL, e2, sizeof e2) != 0) {
        snprintf(err, errsz, "%s: the run's patient and design: %s", dir, e2);
        return KX_BAD_INPUT;
    }
    r->have_model = 1;
    return KX_OK;
}

static double col_at(const replay *r, int c, long i, long j, double a)
{
    if (c < 0) return NAN;
    double x = r->d.col[c][i], y = r->d.col[c][j];
    return x + (y - x) * a;
}

/* The log at time t: the pose into r->pose, the HUD's numbers into *h. */
static void replay_at(replay *r, double t, kx_hud_info *h)
{
    const kx_run_data *d = &r->d;
    long i = kx_runread_row_at(d, t), j = i + 1 < d->nrows ? i + 1 : i;
    double ti = d->col[0][i], tj = d->col[0][j];
    double a = tj > ti ? (t - ti) / (tj - ti) : 0;
    if (a < 0) a = 0;
    if (a > 1) a = 1;
    double knee = col_at(r, r->c_knee, i, j, a);
    if (!isfinite(knee)) knee = r->have_pose ? r->pose.knee / KX_DEG : 0;
    char e[256];
    kx_pose p;
    if (kx_kin_solve_knee(&r->m, knee * KX_DEG, r->have_pose ? r->pose.q : NULL, &p,
                          e, sizeof e) == 0) {
        r->pose = p;
        r->have_pose = 1;
    } else {
        /* A logged pose the solver refuses (at a limit, say): draw the
        ** closed-form assembly; if even that fails keep the last pose. */
        memset(&p, 0, sizeof p);
        if (kx_kin_assemble(&r->m, knee * KX_DEG, p.q, e, sizeof e) == 0) {
            kx_kin_points(&r->m, p.q, p.pt);
            p.knee = knee * KX_DEG;
            r->pose = p;
            r->have_pose = 1;
        } else if (!r->have_pose) {
            kx_kin_solve_knee(&r->m, 0, NULL, &r->pose, e, sizeof e);
            r->have_pose = 1;
        }
        r->fallbacks++;
    }
    memset(h, 0, sizeof *h);
    h->session = d->session[0] ? d->session : NULL;
    int ph = r->c_phase >= 0 && isfinite(d->col[r->c_phase][i]) ? (int)d->col[r->c_phase][i] : -1;
    h->phase_index = ph;
    h->nphases = d->nphases;
    h->phase = ph >= 0 && ph < d->nphases ? d->phase_name[ph] : NULL;
    h->t = t;
    h->t_end = r->t1;
    h->knee_deg = knee;
    h->knee_cmd_deg = col_at(r, r->c_knee_cmd, i, j, a);
    h->force_N = col_at(r, r->c_force, i, j, a);
    h->force_max_N = d->max_force;
    int st = r->c_state >= 0 && isfinite(d->col[r->c_state][i]) ? (int)d->col[r->c_state][i] : 0;
    h->state = st == 1 ? KX_HUD_STOPPING : st == 2 ? KX_HUD_HELD : KX_HUD_OK;
    h->cause = st != 0 ? r->cause : NULL;
    double hip = col_at(r, r->c_hip, i, j, a);
    r->hip = isfinite(hip) ? hip * KX_DEG : 0.0;
}

static int check_opts(const kx_replay_opts *o, char *err, size_t errsz)
{
    const kx_bound *fb = kx_bound_get(KX_BOUND_FPS), *sz = kx_bound_get(KX_BOUND_SIZE_PX);
    if (o->fps < fb->lo || o->fps > fb->hi) {
        snprintf(err, errsz, "fps %d: expected %g..%g", o->fps, fb->lo, fb->hi);
        return -1;
    }
    if (o->width < sz->lo || o->height < sz->lo || o->width > sz->hi || o->height > sz->hi ||
        (o->width | o->height) & 1) {
        snprintf(err, errsz, "size %dx%d: expected even sizes in %g..%g", o->width, o->height,
                 sz->lo, sz->hi);
        return -1;
    }
    if (o->camera < 0 || o->camera >= KX_NCAM) {
        snprintf(err, errsz, "camera %d: unknown", o->camera);
        return -1;
    }
    return 0;
}

int kx_replay_video(const char *dir, const kx_replay_opts *o, char *out_path,
                      size_t out_sz, char *err, size_t errsz)
{
    if (check_opts(o, err, errsz) != 0) return KX_BAD_INPUT;
    double w0 = kx_clock_s();
    replay r;
    int code = replay_load(dir, &r, err, errsz);
    if (code != KX_OK) { replay_free(&r); return code; }
    double from = isnan(o->from) ? r.t0 : o->from, to = isnan(o->to) ? r.t1 : o->to;
    const double eps = 1e-9;
    if (!(from >= r.t0 - eps && to <= r.t1 + eps && to > from)) {
        snprintf(err, errsz, "interval %.3f..%.3f s: the run covers %.3f..%.3f s "
                 "(and --from must come before --to)", from, to, r.t0, r.t1);
        replay_free(&r);
        return KX_BAD_INPUT;
    }
    /* The frame count is the request's, bounded before any cast. */
    double nf = ceil((to - from) * o->fps - 1e-6);
    if (!(nf <= KX_REPLAY_MAX_FRAMES)) {
        snprintf(err, errsz, "interval %.3f..%.3f s at %d fps: %.0f frames, at most %d "
                 "(choose a shorter interval with --from/--to)", from, to, o->fps, nf,
                 KX_REPLAY_MAX_FRAMES);
        replay_free(&r);
        return KX_BAD_INPUT;
    }
    long n = nf < 1 ? 1 : (long)nf;
    char path[KX_PATH_MAX];
    if ((o->out ? kx_path_fmt(path, sizeof path, err, errsz, "%s", o->out)
                : kx_path_fmt(path, sizeof path, err, errsz, "%s/video.mp4", dir)) != 0 ||
        (out_path && kx_path_fmt(out_path, out_sz, err, errsz, "%s", path) != 0)) {
        replay_free(&r);
        return KX_BAD_INPUT;
    }
    if (kx_runread_output_check(path, err, errsz) != 0) { replay_free(&r); return KX_BAD_INPUT; }

    kx_render *rd = NULL;
    kx_video *v = NULL;
    int vst;
    if (kx_render_create(o->width, o->height, &r.m, &rd, err, errsz) != 0) {
        replay_free(&r);
        return KX_INTERNAL;
    }
    kx_render_set_leg(rd, o->leg);
    /* The video opens after the first frame, and its encoder starts (FFmpeg
    ** loaded, libx264 opened) on its own thread while the next frames are
    ** drawn.  Not sooner: Mesa's first frame compiles its shaders, and
    ** LLVM's JIT asks the dynamic loader for symbols, which waits for a
    ** dlopen in progress. */
    kx_video_opts vo = { o->preset, 23, 4 };
    code = KX_OK;
    int shown = -1;
    for (long k = 0; k < n; k++) {
        if (o->interrupt && *o->interrupt) {   /* a signal: no video, no temporary */
            snprintf(err, errsz, "interrupted (signal %d) after %ld of %ld frames: no video "
                     "written", *o->interrupt, k, n);
            code = KX_INTERNAL;     /* the caller knows why: its flag */
            break;
        }
        double t = from + (double)k / o->fps;
        kx_hud_info h;
        replay_at(&r, t, &h);
        kx_render_set_hip(rd, r.hip);
        if (kx_render_draw(rd, &r.pose, o->camera, o->hud ? &h : NULL, err, errsz) != 0) {
            code = KX_INTERNAL;
            break;
        }
        if (!v && (code = kx_video_open(path, o->width, o->height, o->fps, &vo, &v, err,
                                        errsz)) != KX_OK)
            break;
        if ((vst = kx_video_push(v, kx_render_pixels(rd), err, errsz)) != KX_OK) {
            code = vst;
            break;
        }
        int pct = (int)(100 * (k + 1) / n);
        if (o->progress && pct != shown) {
            fprintf(stderr, "\rkneexo render: %ld/%ld frames (%d%%)", k + 1, n, pct);
            shown = pct;
        }
    }
    if (o->progress) fputc('\n', stderr);
    if (code == KX_OK) {
        code = kx_video_close(v, err, errsz);
    } else if (v) {
        kx_video_abort(v);
    }
    if (o->stats) {
        o->stats->frames = code == KX_OK ? n : 0;
        o->stats->seconds = (double)n / o->fps;
        o->stats->wall = kx_clock_s() - w0;
        o->stats->triangles = kx_render_triangles(rd);
        o->stats->pose_fallbacks = r.fallbacks;
    }
    kx_render_destroy(rd);
    replay_free(&r);
    return code;
}

int kx_replay_snapshot(const char *dir, double t, const kx_replay_opts *o,
                        char *out_path, size_t out_sz, char *err, size_t errsz)
{
    kx_replay_opts oo = *o;
    oo.fps = 30;
    if (check_opts(&oo, err, errsz) != 0) return KX_BAD_INPUT;
    replay r;
    int code = replay_load(dir, &r, err, errsz);
    if (code != KX_OK) { replay_free(&r); return code; }
    if (!(t >= r.t0 - 1e-9 && t <= r.t1 + 1e-9)) {
        snprintf(err, errsz, "--t %.3f s: the run covers %.3f..%.3f s", t, r.t0, r.t1);
        replay_free(&r);
        return KX_BAD_INPUT;
    }
    char path[KX_PATH_MAX];
    if (o->out) {
        if (kx_path_fmt(path, sizeof path, err, errsz, "%s", o->out) != 0) {
            replay_free(&r);
            return KX_BAD_INPUT;
        }
    } else {
        char ts[64];
        snprintf(ts, sizeof ts, "%.3f", t);
        char *e = ts + strlen(ts) - 1;
        while (*e == '0') *e-- = 0;
        if (*e == '.') *e = 0;
        if (kx_path_fmt(path, sizeof path, err, errsz, "%s/snapshot_%s.png", dir, ts) != 0) {
            replay_free(&r);
            return KX_BAD_INPUT;
        }
    }
    if (out_path && kx_path_fmt(out_path, out_sz, err, errsz, "%s", path) != 0) {
        replay_free(&r);
        return KX_BAD_INPUT;
    }
    if (kx_runread_output_check(path, err, errsz) != 0) { replay_free(&r); return KX_BAD_INPUT; }
    kx_render *rd = NULL;
    if (kx_render_create(o->width, o->height, &r.m, &rd, err, errsz) != 0) {
        replay_free(&r);
        return KX_INTERNAL;
    }
    kx_render_set_leg(rd, o->leg);
    kx_render_set_antialias(rd, 4);     /* one frame: smooth edges are affordable */
    /* continuity: walk the pose from the start of the run to t, so the
    ** solver stays on the branch a video would show */
    kx_hud_info h;
    long iend = kx_runread_row_at(&r.d, t);
    for (long i = 0; i < iend; i += 20) replay_at(&r, r.d.col[0][i], &h);
    replay_at(&r, t, &h);
    kx_render_set_hip(rd, r.hip);
    code = KX_OK;
    if (kx_render_draw(rd, &r.pose, o->camera, o->hud ? &h : NULL, err, errsz) != 0)
        code = KX_INTERNAL;
    else if (kx_png_write(path, kx_render_pixels(rd), o->width, o->height, err, errsz) != 0)
        code = KX_IO;
    if (o->stats) {
        o->stats->frames = code == KX_OK;
        o->stats->triangles = kx_render_triangles(rd);
        o->stats->pose_fallbacks = r.fallbacks;
    }
    kx_render_destroy(rd);
    replay_free(&r);
    return code;
}
