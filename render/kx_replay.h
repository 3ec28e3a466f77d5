/*
** kx_replay — renders a run directory again from its log: the knee angle
** of each logged sample through the kinematics (Newton-Raphson from the
** previous frame's pose, for continuity), the HUD from the same row, frames
** at t = from + k / fps with the log interpolated linearly between the two
** nearest samples.  Behind `kneexo render`, `kneexo snapshot` and
** `kneexo run --video`.
*/
#ifndef KX_REPLAY_H
#define KX_REPLAY_H

/* A video is at most this many frames (9.3 h at 30 fps): a render of a
** longer interval is refused before anything is drawn. */
#define KX_REPLAY_MAX_FRAMES 1000000

#include <math.h>
#include <stddef.h>
#include <string.h>
#include "kx_base.h"

typedef struct kx_replay_stats {
    long frames;             /* frames written */
    double seconds;          /* video duration, s */
    double wall;             /* wall time of the export, s */
    long triangles;          /* triangles drawn a frame */
    int pose_fallbacks;      /* frames whose knee angle the solver refused
                                (drawn from the closed-form assembly) */
} kx_replay_stats;

typedef struct kx_replay_opts {
    const char *out;         /* NULL: RUN_DIR/video.mp4 (snapshot: RUN_DIR/snapshot_T.png) */
    int fps;                 /* in KX_BOUND_FPS */
    int width, height;       /* even, in KX_BOUND_SIZE_PX */
    int camera;              /* enum kx_camera */
    double from, to;         /* s; NaN: the log's first / last sample */
    int leg;                 /* 1: the translucent patient leg */
    int hud;                 /* 1: the HUD */
    int progress;            /* 1: a progress line on stderr (the caller checks for a TTY) */
    const char *preset;      /* x264 preset; NULL: veryfast */
    kx_replay_stats *stats;  /* filled if non-NULL */
    const volatile int *interrupt;  /* nonzero (a signal's number): stop at the next
                             ** frame, no video, return KX_INTERNAL; NULL: none */
} kx_replay_opts;

/* 30 fps, 1280x720, side camera, the whole run, leg and HUD on, no progress.
** Inline: app/ fills the options before it loads the render module. */
static inline void kx_replay_opts_default(kx_replay_opts *o)
{
    memset(o, 0, sizeof *o);
    o->fps = 30;
    o->width = 1280;
    o->height = 720;
    o->camera = KX_CAM_SIDE;
    o->from = NAN;
    o->to = NAN;
    o->leg = 1;
    o->hud = 1;
}

/*
** Renders RUN_DIR (or o->from..o->to of it) to an H.264 MP4.  Returns an
** enum kx_status (kx_base.h): KX_OK; KX_BAD_INPUT for a run directory that
** cannot be read or an interval outside it; KX_IO when the video cannot be
** written; KX_INTERNAL for a renderer or encoder failure, or when
** o->interrupt cut it short (the caller tells that by its flag).  The
** reason goes to err; the file written (its path) to out_path if non-NULL.
*/
int kx_replay_video(const char *dir, const kx_replay_opts *o, char *out_path,
                      size_t out_sz, char *err, size_t errsz);

/* One PNG still at time t (s) of RUN_DIR; o's fps, from, to unused.  Same
** statuses (KX_IO: the PNG cannot be written). */
int kx_replay_snapshot(const char *dir, double t, const kx_replay_opts *o,
                        char *out_path, size_t out_sz, char *err, size_t errsz);

#endif
