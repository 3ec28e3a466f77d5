/*
** kx_live_window — `kneexo live` in an X11 window.
**
** One renderer only: OSMesa draws every frame (kx_render, with the HUD), this
** file adds a strip chart of the last 10 s (knee commanded and achieved,
** actuator force), the list of keys and the messages on the CPU, and shows
** the frame in a plain Xlib window that has no GL context (XPutImage of an
** XImage in the visual's own pixel format).  A second GL context through
** libGL in the same process could resolve GL calls to the wrong library
** (OSMesa exports the GL entry points itself); this way the question never
** arises.
**
** Real time: each frame (at most 30 a second) the simulation advances to
** t0 + wall time x speed (`--realtime`).  If the simulation cannot keep up
** it runs slower than asked rather than skipping.
**
** Keys (each change is a control command through kx_live_apply, so it is
** ramped, checked against the device limits and logged as a `control`
** event; a refused one is shown on screen for 4 s):
**     Up, Right, '+'   faster: walking speed x 1.05 (a `speed` command;
**                      speed is relative to the script's phase, so the
**                      factor sent is the current one x 1.05)
**     Down, Left, '-'  slower: walking speed / 1.05
**     ']'  '['         wider / narrower: upper bound of the range +-5 deg
**     space            pause / resume
**     'G'  'g'         guidance +-0.1 (a `guidance` command; a phase in
**                      impedance or transparent control only, issue 13)
**     's'              screenshot of the window's image, PNG in the run
**                      directory (screenshot-NNN.png), logged as a
**                      `screenshot` event
**     'v'              start / stop recording a video of the window (H.264,
**                      30 fps, video-NNN.mp4 in the run directory), logged
**                      as `video` events ("start FILE", "stop FILE (N
**                      frames)"); a recording still on at the end is
**                      finished
**     'c'              next camera (side, front, three-quarter)
**     'q', Escape      stop: a controlled stop; the window closes after the
**                      hold.  Closing the window does the same.
** When the run ends by itself the last frame stays up 1.5 s (any key
** closes it sooner).
**
** The live run's samples reach the window through an observer of the live
** session (kx_live_observe, sessions/kx_live.h): the runner kx_live_open
** created keeps logging, and each sample is also handed to the window
** (tap_install below); nothing is created twice.
**
** Environment, for tests (times are simulated seconds, so a run is the same
** whatever the frame rate):
**   KX_LIVE_SCRIPT_KEYS="T:KEY,T:KEY,..."   key presses injected at those
**       times.  KEY: + - up down left right ] [ space s v c q esc close
**       (close: the window's close button).  Applied at exactly T (a
**       control "at T ..."), so the run is reproducible.
**   KX_LIVE_SCREENSHOT="T:FILE,T:FILE,..."   at simulated time T the
**       window's content as the X server holds it (XGetImage) is saved to
**       FILE: PNG, or a plain PPM (P3, one pixel a line) when FILE ends in
**       ".ppm".  A line "kneexo live: screenshot T s: FILE (WxH, HUD panel
**       X0 Y0 X1 Y1)" goes to stderr.
**   KX_LIVE_SIZE="WxH"   the window's size when `--size` was not
**       called (`--size`).
*/
#define _POSIX_C_SOURCE 200809L      /* clock_gettime, nanosleep, strdup, strtok_r */
#include "kx_clock.h"
#include "kx_live_window.h"
#include "kx_args.h"
#include "kx_path.h"

#include "kx_base.h"       /* enum kx_status */
#include "kx_control.h"
#include "kx_font.h"
#include "kx_hud.h"
#include "kx_kin.h"
#include "kx_live.h"
#include "kx_log.h"
#include "kx_png.h"
#include "kx_render.h"
#include "kx_runner.h"
#include "kx_video.h"

#include <X11/Xlib.h>
#include <X11/Xutil.h>
#include <X11/keysym.h>

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define FPS_MAX 30.0
#define CHART_S 10.0            /* strip chart span, s */
#define MSG_S 4.0               /* how long a message stays, wall s */
#define LINGER_S 1.5            /* last frame after the run ends by itself */
#define SPEED_STEP 1.05
#define RANGE_STEP_DEG 5.0
#define GUIDE_STEP 0.1          /* 'G' / 'g': interaction control's guidance step */

static void no_display_msg(char *err, size_t errsz)
{
    const char *d = getenv("DISPLAY");
    if (!d || !*d)
        snprintf(err, errsz, "cannot open the X display ($DISPLAY is not set); use --headless");
    else
        snprintf(err, errsz, "cannot open the X display '%s'; use --headless", d);
}

typedef struct timed { double t; int act; char file[1024]; } timed;
static int parse_timed(const char *var, int is_keys, timed **out, int *n,
                       char *err, size_t errsz);

int kx_live_window_probe(kx_live_window_opts *o, char *err, size_t errsz)
{
    timed *t;
    int n;
    if (parse_timed("KX_LIVE_SCRIPT_KEYS", 1, &t, &n, err, errsz) != 0) return -1;
    free(t);
    if (parse_timed("KX_LIVE_SCREENSHOT", 0, &t, &n, err, errsz) != 0) return -1;
    free(t);
    const char *e = getenv("KX_LIVE_SIZE");
    if (!o->w && e && *e) {
        char m[300];
        if (kx_arg_window_size(e, &o->w, &o->h, m, sizeof m) != 0) {
            snprintf(err, errsz, "$KX_LIVE_SIZE: %s", m);
            return -1;
        }
    }
    const char *d = getenv("DISPLAY");
    if (!d || !*d) { no_display_msg(err, errsz); return -1; }
    Display *dpy = XOpenDisplay(NULL);
    if (!dpy) { no_display_msg(err, errsz); return -1; }
    XCloseDisplay(dpy);
    return 0;
}

/* ---- the tap: the samples the run logs, kept for the chart (the window's
** observer of the live session, kx_live_observe) ---- */

typedef struct chart_pt { double t; float cmd, knee, force; } chart_pt;

typedef struct tap {
    chart_pt *ring;
    int cap, n, head;           /* head: next slot */
    kx_run_sample last;
    int have_last;
} tap;

static void tap_sample(void *ud, const kx_run_sample *s)
{
    tap *T = ud;
    T->last = *s;
    T->have_last = 1;
    chart_pt *p = &T->ring[T->head];
    p->t = s->t;
    p->cmd = (float)(s->knee_cmd / KX_DEG);
    p->knee = (float)(s->knee / KX_DEG);
    p->force = (float)s->force;
    T->head = (T->head + 1) % T->cap;
    if (T->n < T->cap) T->n++;
}

/* Attaches the tap to the live session (detached by tap_detach before the
** window returns: the run goes on to its end without it). */
static int tap_install(kx_live *L, tap *T, char *err, size_t errsz)
{
    double rate = L->s.script.output.log_rate_hz;
    int cap = (int)ceil(rate * (CHART_S + 2.0)) + 16;
    chart_pt *ring = calloc((size_t)cap, sizeof *ring);
    if (!ring) { snprintf(err, errsz, "out of memory"); return -1; }
    memset(T, 0, sizeof *T);
    T->ring = ring;
    T->cap = cap;
    kx_live_observer obs = { tap_sample, T };
    kx_live_observe(L, &obs);
    return 0;
}

static void tap_detach(kx_live *L, tap *T)
{
    kx_live_observe(L, NULL);
    free(T->ring);
    T->ring = NULL;
}

/* ---- drawing into the RGBA frame (text: kx_font, the HUD's font) ---- */

typedef struct frame { unsigned char *px; int w, h; } frame;
typedef kx_font wfont;

static void fill(frame *F, int x0, int y0, int x1, int y1, const unsigned char c[3], unsigned a)
{
    kx_rgba_fill(F->px, F->w, F->h, x0, y0, x1, y1, c, a);
}

static int text_width(const wfont *f, const char *s)
{
    return kx_font_text_width(f, s);
}

/* Text with its baseline at y; returns the x after it. */
static int text(frame *F, const wfont *f, int x, int y, const char *s, const unsigned char c[3])
{
    return kx_font_draw(f, F->px, F->w, F->h, x, y, INT_MAX, s, c);
}

static void dot(frame *F, int x, int y, const unsigned char c[3])
{
    if (x < 0 || y < 0 || x >= F->w || y >= F->h) return;
    unsigned char *p = F->px + ((size_t)y * (size_t)F->w + (size_t)x) * 4;
    p[0] = c[0]; p[1] = c[1]; p[2] = c[2];
}

/* A 2-pixel line (Bresenham, doubled vertically). */
static void line(frame *F, int x0, int y0, int x1, int y1, const unsigned char c[3])
{
    int dx = abs(x1 - x0), sx = x0 < x1 ? 1 : -1;
    int dy = -abs(y1 - y0), sy = y0 < y1 ? 1 : -1;
    int e = dx + dy;
    for (;;) {
        dot(F, x0, y0, c);
        dot(F, x0, y0 + 1, c);
        if (x0 == x1 && y0 == y1) break;
        int e2 = 2 * e;
        if (e2 >= dy) { e += dy; x0 += sx; }
        if (e2 <= dx) { e += dx; y0 += sy; }
    }
}

/* ---- the window ---- */

enum act { ACT_NONE, ACT_FASTER, ACT_SLOWER, ACT_WIDER, ACT_NARROWER, ACT_PAUSE,
           ACT_SHOT, ACT_VIDEO, ACT_CAMERA, ACT_STOP, ACT_CLOSE, ACT_GUIDE_UP, ACT_GUIDE_DOWN };

typedef struct win {
    kx_live *L;
    tap tap;                      /* the run's samples, for the chart */
    int quiet;
    double speed;                 /* real-time factor */
    int w, h;
    Display *dpy;
    Window win;
    Atom wm_delete;
    GC gc;
    XImage *img;
    int fast32;                   /* 32 bpp with 8-bit channels */
    int rs, gs, bs;               /* channel shifts (fast path) */
    kx_render *rend;
    frame F;                      /* the composed frame, RGBA */
    wfont font;
    int camera;
    int hud[4];                   /* the HUD panel: x0 y0 x1 y1 */
    kx_pose pose;
    int have_pose;
    int paused, changed, nkeys, nshots, nvideos;
    kx_video *video;              /* recording, or NULL */
    char video_name[64];
    char note[600];
    int note_bad;
    double note_until;
    timed *keys; int nkey, ikey;
    timed *shots; int nshot, ishot;
    int status;                   /* a fatal kx_status from a command */
    char *msg; size_t msgsz;
    /* statistics */
    long frames;
    double t_render, t_put, t_sim, t_gl, t_compose, wall_first, wall_last;
} win;

static void sleep_s(double s)
{
    if (s <= 0) return;
    struct timespec ts = { (time_t)s, (long)((s - floor(s)) * 1e9) };
    while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {}
}

/* The on-screen message: prefix and text, truncated to fit. */
static void note(win *W, int bad, const char *prefix, const char *a)
{
    size_t n = strlen(prefix), cap = sizeof W->note - 1;
    if (n > cap) n = cap;
    memcpy(W->note, prefix, n);
    size_t k = strlen(a);
    if (k > cap - n) k = cap - n;
    memcpy(W->note + n, a, k);
    W->note[n + k] = 0;
    W->note_bad = bad;
    W->note_until = kx_clock_s() + MSG_S;
}

static int key_by_name(const char *k)
{
    static const struct { const char *name; int act; } names[] = {
        { "+", ACT_FASTER }, { "up", ACT_FASTER }, { "right", ACT_FASTER },
        { "-", ACT_SLOWER }, { "down", ACT_SLOWER }, { "left", ACT_SLOWER },
        { "]", ACT_WIDER }, { "[", ACT_NARROWER }, { "space", ACT_PAUSE },
        { "s", ACT_SHOT }, { "v", ACT_VIDEO }, { "c", ACT_CAMERA },
        { "q", ACT_STOP }, { "esc", ACT_STOP }, { "escape", ACT_STOP },
        { "close", ACT_CLOSE }, { "G", ACT_GUIDE_UP }, { "g", ACT_GUIDE_DOWN },
    };
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (!strcmp(k, names[i].name)) return names[i].act;
    return ACT_NONE;
}

static int cmp_timed(const void *a, const void *b)
{
    double x = ((const timed *)a)->t, y = ((const timed *)b)->t;
    return x < y ? -1 : x > y;
}

/* Parses "T:WORD,T:WORD" (keys: WORD a key name; shots: a file). */
static int parse_timed(const char *var, int is_keys, timed **out, int *n,
                       char *err, size_t errsz)
{
    *out = NULL;
    *n = 0;
    const char *v = getenv(var);
    if (!v || !*v) return 0;
    char *copy = strdup(v);
    if (!copy) { snprintf(err, errsz, "out of memory"); return -1; }
    int cap = 1;
    for (const char *p = v; *p; p++) cap += *p == ',';
    timed *a = calloc((size_t)cap, sizeof *a);
    if (!a) { free(copy); snprintf(err, errsz, "out of memory"); return -1; }
    int k = 0, rc = 0;
    char *save = NULL;
    for (char *item = strtok_r(copy, ",", &save); item; item = strtok_r(NULL, ",", &save)) {
        char *colon = strchr(item, ':');
        char *end = NULL;
        double t = colon ? strtod(item, &end) : NAN;
        if (!colon || end != colon || !isfinite(t) || t < 0 || !colon[1]) {
            snprintf(err, errsz, "$%s: item '%s': expected T:%s with T >= 0 (simulated s)",
                     var, item, is_keys ? "KEY" : "FILE");
            rc = -1;
            break;
        }
        a[k].t = t;
        if (is_keys) {
            a[k].act = key_by_name(colon + 1);
            if (a[k].act == ACT_NONE) {
                snprintf(err, errsz, "$%s: unknown key '%s' (+ - up down left right ] [ "
                         "space s v c q esc close)", var, colon + 1);
                rc = -1;
                break;
            }
        } else {
            snprintf(a[k].file, sizeof a[k].file, "%s", colon + 1);
        }
        k++;
    }
    free(copy);
    if (rc) { free(a); return -1; }
    qsort(a, (size_t)k, sizeof *a, cmp_timed);   /* stable enough: equal times keep no order promise */
    *out = a;
    *n = k;
    return 0;
}

/* The phase index the motion is in at the simulation's present. */
static int current_phase(const kx_live *L)
{
    kx_motion_sample ms;
    kx_motion_eval(L->s.motion, kx_runner_time(L->r), &ms);
    return ms.phase >= 0 && ms.phase < L->s.script.nphases ? ms.phase : 0;
}

/*
** Until the first live change, the targets a relative command starts from
** are the script's phase in progress (kx_live_open sets phase 0's; in a
** later phase they would be stale).
*/
static void sync_targets(win *W)
{
    kx_live *L = W->L;
    if (W->changed) return;
    const kx_phase *ph = &L->s.script.phases[current_phase(L)];
    L->cycle = ph->cycle_s;
    L->lo = ph->knee_lo;
    L->hi = ph->knee_hi;
}

/* Walking speed relative to the script's phase in progress. */
static double speed_factor(const win *W)
{
    const kx_live *L = W->L;
    const kx_phase *ph = &L->s.script.phases[current_phase(L)];
    return L->cycle > 0 ? ph->cycle_s / L->cycle : 1.0;
}

static int apply(win *W, kx_control *c, int has_at, double at)
{
    c->has_at = has_at;
    c->at = at;
    char m[1200];
    W->nkeys++;
    int code = kx_live_apply(W->L, c, W->nkeys, "window", m, sizeof m);
    if (code != KX_OK) {
        snprintf(W->msg, W->msgsz, "%s", m);
        W->status = code;
        return -1;
    }
    if (m[0]) {                       /* refused (logged by kx_live_apply) */
        fprintf(stderr, "kneexo live: %s\n", m);
        const char *r = strstr(m, "refused");
        note(W, 1, "", r ? r : m);
        return 1;
    }
    if (c->kind != KX_CTL_STOP) W->changed = 1;
    return 0;
}

static int draw(win *W, double fps, char *err, size_t errsz);

/* Logs a screenshot or video event at the simulation's present. */
static int media_event(win *W, const char *kind, const char *detail)
{
    kx_live *L = W->L;
    char err[1300];
    const char *pn = L->s.script.phases[current_phase(L)].name;
    int st = kx_log_event(L->log, kx_runner_time(L->r), kind, pn, detail, err, sizeof err);
    if (st != KX_OK) {
        snprintf(W->msg, W->msgsz, "%s", err);
        W->status = st;
        return -1;
    }
    return 0;
}

/* Starts or stops recording into the run directory (video-NNN.mp4). */
static void video_toggle(win *W)
{
    kx_live *L = W->L;
    char err[1300], detail[200];
    if (W->video) {
        long n = kx_video_frames(W->video);
        int rc = kx_video_close(W->video, err, sizeof err);
        W->video = NULL;
        if (rc != 0) {
            note(W, 1, "video: ", err);
            fprintf(stderr, "kneexo live: video %s: %s\n", W->video_name, err);
            snprintf(detail, sizeof detail, "failed %s", W->video_name);
        } else {
            snprintf(detail, sizeof detail, "stop %s (%ld frames)", W->video_name, n);
            note(W, 0, "video saved: ", W->video_name);
        }
        media_event(W, "video", detail);
        return;
    }
    char path[KX_PATH_MAX];
    snprintf(W->video_name, sizeof W->video_name, "video-%03d.mp4", ++W->nvideos);
    if (kx_path_fmt(path, sizeof path, err, sizeof err, "%s/%s", L->dir, W->video_name) != 0) {
        fprintf(stderr, "kneexo live: %s\n", err);
        return;
    }
    if (kx_video_open(path, W->w, W->h, (int)FPS_MAX, NULL, &W->video, err, sizeof err) != KX_OK) {
        W->video = NULL;
        note(W, 1, "video: ", err);
        fprintf(stderr, "kneexo live: %s\n", err);
        return;
    }
    snprintf(detail, sizeof detail, "start %s", W->video_name);
    if (media_event(W, "video", detail) == 0) note(W, 0, "recording: ", W->video_name);
}

static void do_act(win *W, int act, int has_at, double at)
{
    kx_live *L = W->L;
    char buf[300];
    if (act == ACT_NONE || W->status) return;
    /* stopping or over: only looking and recording */
    int control = act != ACT_SHOT && act != ACT_CAMERA && act != ACT_VIDEO;
    if (control && (L->stopped || kx_runner_status(L->r) != KX_RUN_RUNNING)) return;
    if (has_at && (act == ACT_SHOT || act == ACT_VIDEO || act == ACT_CAMERA) &&
        kx_runner_status(L->r) == KX_RUN_RUNNING) {
        /* an injected key that is no command: the simulation reaches its time first */
        char err[600];
        if (kx_runner_advance(L->r, at - L->s.model.solver.dt, err, sizeof err) == KX_RUN_FAILED) {
            snprintf(W->msg, W->msgsz, "%s", err);
            W->status = kx_runner_failure(L->r);
            return;
        }
    }
    kx_control c = { 0 };
    switch (act) {
    case ACT_FASTER:
    case ACT_SLOWER: {
        sync_targets(W);
        double f = speed_factor(W) * (act == ACT_FASTER ? SPEED_STEP : 1.0 / SPEED_STEP);
        c.kind = KX_CTL_SPEED; c.a = f; c.nargs = 1;
        if (apply(W, &c, has_at, at) == 0) {
            snprintf(buf, sizeof buf, "walking speed \xc3\x97%.3f (cycle %.2f s)", f, L->cycle);
            note(W, 0, "", buf);
        }
        break;
    }
    case ACT_GUIDE_UP:
    case ACT_GUIDE_DOWN: {
        /* interaction control (issue 13): guidance +-0.1 in [0, 1] */
        int mode;
        double g = kx_runner_guidance(L->r, &mode);
        g = round((g + (act == ACT_GUIDE_UP ? GUIDE_STEP : -GUIDE_STEP)) * 1e6) / 1e6;
        if (g < 0) g = 0;
        if (g > 1) g = 1;
        c.kind = KX_CTL_GUIDANCE; c.a = g; c.nargs = 1;
        if (apply(W, &c, has_at, at) == 0) {
            snprintf(buf, sizeof buf, "guidance %.1f", g);
            note(W, 0, "", buf);
        }
        break;
    }
    case ACT_WIDER:
    case ACT_NARROWER: {
        sync_targets(W);
        double lo = L->lo / KX_DEG, hi = L->hi / KX_DEG;
        hi += act == ACT_WIDER ? RANGE_STEP_DEG : -RANGE_STEP_DEG;
        c.kind = KX_CTL_RANGE; c.a = round(lo * 1e6) / 1e6; c.b = round(hi * 1e6) / 1e6;
        c.nargs = 2;
        if (apply(W, &c, has_at, at) == 0) {
            snprintf(buf, sizeof buf, "knee range %.0f\xe2\x80\x93%.0f\xc2\xb0", c.a, c.b);
            note(W, 0, "", buf);
        }
        break;
    }
    case ACT_PAUSE:
        c.kind = W->paused ? KX_CTL_RESUME : KX_CTL_PAUSE;
        if (apply(W, &c, has_at, at) == 0) {
            W->paused = !W->paused;
            note(W, 0, "", W->paused ? "paused (space resumes)" : "resumed");
        }
        break;
    case ACT_STOP:
    case ACT_CLOSE:
        c.kind = KX_CTL_STOP;
        if (apply(W, &c, has_at, at) == 0) note(W, 0, "", "stopping");
        break;
    case ACT_SHOT: {
        char path[KX_PATH_MAX], err[KX_MSG_MAX];
        if (has_at) {
            /* an injected key: the frame of its time */
            if (draw(W, 0, err, sizeof err) != 0) {
                snprintf(W->msg, W->msgsz, "live window: %s", err);
                W->status = KX_INTERNAL;
                break;
            }
        }
        if (kx_path_fmt(path, sizeof path, err, sizeof err, "%s/screenshot-%03d.png", L->dir,
                        ++W->nshots) != 0 ||
            kx_png_write(path, W->F.px, W->w, W->h, err, sizeof err) != 0) {
            note(W, 1, "", err);
            fprintf(stderr, "kneexo live: %s\n", err);
            break;
        }
        const char *base = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
        if (media_event(W, "screenshot", base) == 0) note(W, 0, "screenshot: ", base);
        break;
    }
    case ACT_VIDEO:
        video_toggle(W);
        break;
    case ACT_CAMERA:
        W->camera = (W->camera + 1) % KX_NCAM;
        note(W, 0, "camera: ", kx_camera_name[W->camera]);
        break;
    }
}

/* ---- pixels to and from the X server ---- */

static int mask_shift(unsigned long m)
{
    int s = 0;
    if (!m) return 0;
    while (!(m & 1)) { m >>= 1; s++; }
    return s;
}

static int mask_bits(unsigned long m)
{
    int n = 0;
    while (m) { n += (int)(m & 1); m >>= 1; }
    return n;
}

static void to_ximage(win *W)
{
    XImage *im = W->img;
    const unsigned char *p = W->F.px;
    if (W->fast32) {
        for (int y = 0; y < W->h; y++) {
            uint32_t *row = (uint32_t *)(void *)(im->data + (size_t)y * (size_t)im->bytes_per_line);
            for (int x = 0; x < W->w; x++, p += 4)
                row[x] = ((uint32_t)p[0] << W->rs) | ((uint32_t)p[1] << W->gs) |
                         ((uint32_t)p[2] << W->bs);
        }
        return;
    }
    /* Any other TrueColor format: scale each channel to its mask. */
    unsigned long m[3] = { im->red_mask, im->green_mask, im->blue_mask };
    int sh[3], bits[3];
    for (int k = 0; k < 3; k++) { sh[k] = mask_shift(m[k]); bits[k] = mask_bits(m[k]); }
    for (int y = 0; y < W->h; y++)
        for (int x = 0; x < W->w; x++, p += 4) {
            unsigned long v = 0;
            for (int k = 0; k < 3; k++)
                v |= ((unsigned long)(p[k] >> (8 - (bits[k] > 8 ? 8 : bits[k]))) << sh[k]) & m[k];
            XPutPixel(im, x, y, v);
        }
}

/* The window's content from the server, RGBA (caller frees). */
static unsigned char *grab(win *W, char *err, size_t errsz)
{
    XSync(W->dpy, False);
    XImage *im = XGetImage(W->dpy, W->win, 0, 0, (unsigned)W->w, (unsigned)W->h, AllPlanes, ZPixmap);
    if (!im) { snprintf(err, errsz, "XGetImage of the window failed"); return NULL; }
    unsigned char *out = malloc((size_t)W->w * (size_t)W->h * 4);
    if (!out) { XDestroyImage(im); snprintf(err, errsz, "out of memory"); return NULL; }
    unsigned long m[3] = { im->red_mask, im->green_mask, im->blue_mask };
    int sh[3], bits[3];
    for (int k = 0; k < 3; k++) { sh[k] = mask_shift(m[k]); bits[k] = mask_bits(m[k]); }
    unsigned char *q = out;
    for (int y = 0; y < W->h; y++)
        for (int x = 0; x < W->w; x++, q += 4) {
            unsigned long v = XGetPixel(im, x, y);
            for (int k = 0; k < 3; k++) {
                unsigned long c = (v & m[k]) >> sh[k];
                int b = bits[k] ? bits[k] : 8;
                q[k] = (unsigned char)(b >= 8 ? c >> (b - 8) : (c * 255 + ((1u << b) - 1) / 2) / ((1u << b) - 1));
            }
            q[3] = 255;
        }
    XDestroyImage(im);
    return out;
}

static int write_ppm(const char *path, const unsigned char *rgba, int w, int h,
                     char *err, size_t errsz)
{
    FILE *f = fopen(path, "w");
    if (!f) { snprintf(err, errsz, "%s: %s", path, strerror(errno)); return -1; }
    fprintf(f, "P3\n%d %d\n255\n", w, h);
    for (long i = 0; i < (long)w * h; i++)
        fprintf(f, "%u %u %u\n", rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2]);
    int bad = ferror(f);
    if (fclose(f) != 0 || bad) {
        snprintf(err, errsz, "%s: write failed", path);
        return -1;
    }
    return 0;
}

static void take_env_shot(win *W, const timed *s)
{
    char err[1300];
    unsigned char *px = grab(W, err, sizeof err);
    int rc = -1;
    if (px) {
        size_t n = strlen(s->file);
        rc = n > 4 && !strcmp(s->file + n - 4, ".ppm")
           ? write_ppm(s->file, px, W->w, W->h, err, sizeof err)
           : kx_png_write(s->file, px, W->w, W->h, err, sizeof err);
        free(px);
    }
    if (rc != 0) {
        fprintf(stderr, "kneexo live: screenshot at %g s: %s\n", s->t, err);
        return;
    }
    fprintf(stderr, "kneexo live: screenshot %g s: %s (%dx%d, HUD panel %d %d %d %d)\n",
            s->t, s->file, W->w, W->h, W->hud[0], W->hud[1], W->hud[2], W->hud[3]);
}

/* ---- composing a frame ---- */

static const unsigned char C_PANEL[3] = { 12, 14, 18 };
static const unsigned char C_TEXT[3] = { 200, 214, 235 };   /* not the HUD's colour */
static const unsigned char C_DIM[3] = { 140, 150, 165 };
static const unsigned char C_GRID[3] = { 70, 76, 88 };
static const unsigned char C_CMD[3] = { 150, 160, 175 };
static const unsigned char C_KNEE[3] = { 255, 160, 40 };
static const unsigned char C_FORCE[3] = { 80, 200, 255 };
static const unsigned char C_BAD[3] = { 255, 110, 90 };
static const unsigned char C_GOOD[3] = { 140, 230, 140 };

/* The smallest 1, 2 or 5 x 10^k at or above x > 0. */
static double nice_step(double x)
{
    double e = pow(10, floor(log10(x)));
    double m = x / e;
    return (m <= 1 + 1e-9 ? 1 : m <= 2 + 1e-9 ? 2 : m <= 5 + 1e-9 ? 5 : 10) * e;
}

/* One strip-chart plot in [x0, x1) x [y0, y1). */
static void plot(win *W, int x0, int y0, int x1, int y1, double t_now, double vmin,
                 double vmax, double step, int which, const char *title, const char *unit)
{
    frame *F = &W->F;
    const wfont *f = &W->font;
    fill(F, x0, y0, x1, y1, C_PANEL, 170);
    int pad = f->px / 2;
    int ty = y0 + pad + f->ascent;
    int tx = text(F, f, x0 + pad, ty, title, C_TEXT);
    if (which == 0) {
        tx = text(F, f, tx + f->px, ty, "\xe2\x80\x93 cmd", C_CMD);
        text(F, f, tx + f->px, ty, "\xe2\x80\x93 achieved", C_KNEE);
    }
    int gx0 = x0 + pad + text_width(f, "-0000") + pad, gx1 = x1 - pad;
    int gy0 = ty + pad, gy1 = y1 - pad - f->height;
    if (gx1 - gx0 < 20 || gy1 - gy0 < 20) return;
    /* grid: a value line each `step` with labels, a line each 2 s */
    char b[64];
    for (double v = vmin; v <= vmax + 1e-9 * step; v += step) {
        int y = gy1 - (int)lround((v - vmin) / (vmax - vmin) * (gy1 - gy0));
        for (int x = gx0; x < gx1; x += 3) dot(F, x, y, C_GRID);
        snprintf(b, sizeof b, "%.0f", v);
        text(F, f, gx0 - pad - text_width(f, b), y + f->ascent / 2, b, C_DIM);
    }
    for (int s = 0; s <= (int)CHART_S; s += 2) {
        int x = gx1 - (int)lround((double)(gx1 - gx0) * s / CHART_S);
        for (int y = gy0; y < gy1; y += 3) dot(F, x, y, C_GRID);
        snprintf(b, sizeof b, s ? "-%d s" : "now", s);
        int tw = text_width(f, b);
        int lx = x - tw / 2;
        if (lx < gx0 - pad) lx = gx0 - pad;
        if (lx + tw > x1 - pad) lx = x1 - pad - tw;
        text(F, f, lx, gy1 + f->height - f->px / 4, b, C_DIM);
    }
    text(F, f, x1 - pad - text_width(f, unit), ty, unit, C_DIM);
    /* the series, newest last */
    const tap *T = &W->tap;
    if (!T->ring || T->n < 2) return;
    for (int series = 0; series < (which == 0 ? 2 : 1); series++) {
        const unsigned char *c = which ? C_FORCE : series == 0 ? C_CMD : C_KNEE;
        int have = 0, px = 0, py = 0;
        for (int k = 0; k < T->n; k++) {
            const chart_pt *p = &T->ring[(T->head - T->n + k + 2 * T->cap) % T->cap];
            if (p->t < t_now - CHART_S) continue;
            double v = which ? p->force : series == 0 ? p->cmd : p->knee;
            if (!isfinite(v)) { have = 0; continue; }
            if (v < vmin) v = vmin;
            if (v > vmax) v = vmax;
            int x = gx1 - (int)lround((t_now - p->t) / CHART_S * (gx1 - gx0));
            int y = gy1 - (int)lround((v - vmin) / (vmax - vmin) * (gy1 - gy0));
            if (have && (x != px || y != py)) line(F, px, py, x, y, c);
            else if (!have) dot(F, x, y, c);
            have = 1; px = x; py = y;
        }
    }
}

static void compose(win *W, double fps)
{
    kx_live *L = W->L;
    frame *F = &W->F;
    const wfont *f = &W->font;
    memcpy(F->px, kx_render_pixels(W->rend), (size_t)W->w * (size_t)W->h * 4);
    int m = W->h / 48 > 6 ? W->h / 48 : 6;
    double t = W->tap.have_last ? W->tap.last.t : kx_runner_time(L->r);
    /* strip chart along the bottom: knee | force */
    int ch = (int)lround(W->h * 0.27);
    int cy0 = W->h - m - ch, cy1 = W->h - m, cmid = W->w / 2;
    const kx_limits *lim = &L->s.script.limits;
    double kmin = lim->knee_max > lim->knee_min ? lim->knee_min / KX_DEG : -10;
    double kmax = lim->knee_max > lim->knee_min ? lim->knee_max / KX_DEG : 120;
    double kstep = nice_step((kmax - kmin) / 5);
    kmin = floor(kmin / kstep) * kstep;
    kmax = ceil(kmax / kstep) * kstep;
    /* force: symmetric, scaled to the largest |F| of the last 10 s */
    double fpeak = 0;
    for (int k = 0; k < W->tap.n; k++) {
        const chart_pt *p = &W->tap.ring[(W->tap.head - W->tap.n + k + 2 * W->tap.cap) % W->tap.cap];
        if (p->t >= t - CHART_S && fabs(p->force) > fpeak) fpeak = fabs(p->force);
    }
    double fstep = nice_step(fpeak > 10 ? fpeak / 2 : 5);
    double fmax = 2 * fstep;
    plot(W, m, cy0, cmid - m / 2, cy1, t, kmin, kmax, kstep, 0, "knee", "deg");
    plot(W, cmid + m / 2, cy0, W->w - m, cy1, t, -fmax, fmax, fstep, 1, "actuator force", "N");
    /* keys and the live state, top right */
    static const char *const keys[][2] = {
        { "Up / + / Right", "faster (\xc3\x97" "1.05)" }, { "Down / - / Left", "slower" },
        { "]  [", "range \xc2\xb1" "5\xc2\xb0" }, { "space", "pause / resume" },
        { "s", "screenshot" }, { "v", "video" }, { "c", "camera" }, { "q  Esc", "stop" },
    };
    int nk = (int)(sizeof keys / sizeof keys[0]);
    int kw = text_width(f, "Down / - / Left") + f->px + text_width(f, "pause / resume");
    int sw = text_width(f, "cycle 2.00 s  range 100\xe2\x80\x93" "100\xc2\xb0");
    if (sw > kw) kw = sw;
    int pad = f->px / 2 + 2;
    int kx1 = W->w - m, kx0 = kx1 - kw - 2 * pad;
    int ky0 = m, ky1 = m + 2 * pad + (nk + 4) * f->height;
    fill(F, kx0, ky0, kx1, ky1, C_PANEL, 170);
    int y = ky0 + pad + f->ascent;
    int xv = kx0 + pad + text_width(f, "Down / - / Left") + f->px;
    for (int i = 0; i < nk; i++, y += f->height) {
        text(F, f, kx0 + pad, y, keys[i][0], C_DIM);
        text(F, f, xv, y, keys[i][1], C_TEXT);
    }
    char b[200];
    y += f->height / 2;
    kx_motion_sample ms;
    kx_motion_eval(L->s.motion, t, &ms);
    snprintf(b, sizeof b, "speed \xc3\x97%.3f   real time \xc3\x97%g", speed_factor(W), W->speed);
    text(F, f, kx0 + pad, y, b, C_TEXT);
    y += f->height;
    snprintf(b, sizeof b, "cycle %.2f s  range %.0f\xe2\x80\x93%.0f\xc2\xb0",
             ms.cycle_s, ms.lo / KX_DEG, ms.hi / KX_DEG);
    text(F, f, kx0 + pad, y, b, C_TEXT);
    y += f->height;
    const char *st = W->paused ? "paused" : L->stopped ? "stopping" : ms.ramping ? "ramping" : "";
    snprintf(b, sizeof b, "%.0f fps  %s", fps, st);
    text(F, f, kx0 + pad, y, b, C_DIM);
    /* the message of the last change */
    if (W->note[0] && kx_clock_s() < W->note_until) {
        int tw = text_width(f, W->note);
        if (tw > W->w - 2 * m - 2 * pad) tw = W->w - 2 * m - 2 * pad;
        int nx0 = (W->w - tw) / 2 - pad, ny1 = cy0 - m, ny0 = ny1 - f->height - 2 * pad;
        fill(F, nx0, ny0, nx0 + tw + 2 * pad, ny1, C_PANEL, 200);
        text(F, f, nx0 + pad, ny0 + pad + f->ascent, W->note, W->note_bad ? C_BAD : C_GOOD);
    }
}

/* Renders the present state into W->F. */
static int draw(win *W, double fps, char *err, size_t errsz)
{
    kx_live *L = W->L;
    const kx_session *s = &L->s;
    kx_run_sample smp;
    if (W->tap.have_last) smp = W->tap.last;
    else {
        kx_motion_sample ms;
        kx_motion_eval(s->motion, 0, &ms);
        memset(&smp, 0, sizeof smp);
        smp.t = kx_runner_time(L->r);
        smp.knee_cmd = smp.knee = ms.theta;
        smp.phase = ms.phase;
    }
    kx_pose p;
    char e[300];
    if (isfinite(smp.knee) &&
        kx_kin_solve_knee(&s->model, smp.knee, W->have_pose ? W->pose.q : NULL, &p, e, sizeof e) == 0) {
        W->pose = p;
        W->have_pose = 1;
    }
    if (!W->have_pose) {
        snprintf(err, errsz, "no pose for the knee at %.2f deg: %s", smp.knee / KX_DEG, e);
        return -1;
    }
    int ph = smp.phase >= 0 && smp.phase < s->script.nphases ? smp.phase : 0;
    double t_stop;
    const char *cause = kx_runner_stop_cause(L->r, &t_stop);
    kx_hud_info hi = {
        .session = s->script.name,
        .phase = s->script.phases[ph].name,
        .phase_index = ph, .nphases = s->script.nphases,
        .t = smp.t < 0 ? 0 : smp.t,
        .t_end = kx_motion_end_time(s->motion),
        .knee_cmd_deg = smp.knee_cmd / KX_DEG, .knee_deg = smp.knee / KX_DEG,
        .force_N = smp.force, .force_max_N = s->script.limits.force_max,
        .state = smp.state == 2 ? KX_HUD_HELD : smp.state == 1 ? KX_HUD_STOPPING : KX_HUD_OK,
        .cause = cause && cause[0] ? cause : (L->stopped ? "stop requested" : NULL),
    };
    double c0 = kx_clock_s();
    if (kx_render_draw(W->rend, &W->pose, W->camera, &hi, err, errsz) != 0) return -1;
    double c1 = kx_clock_s();
    compose(W, fps);
    W->t_compose += kx_clock_s() - c1;
    W->t_gl += c1 - c0;
    return 0;
}

static void show(win *W)
{
    to_ximage(W);
    XPutImage(W->dpy, W->win, W->gc, W->img, 0, 0, 0, 0, (unsigned)W->w, (unsigned)W->h);
    XFlush(W->dpy);
}

static int key_act(Display *dpy, XKeyEvent *ev)
{
    char buf[8] = "";
    KeySym ks = NoSymbol;
    int n = XLookupString(ev, buf, sizeof buf - 1, &ks, NULL);
    (void)dpy;
    switch (ks) {
    case XK_Up: case XK_Right: case XK_KP_Add: return ACT_FASTER;
    case XK_Down: case XK_Left: case XK_KP_Subtract: return ACT_SLOWER;
    case XK_Escape: return ACT_STOP;
    default: break;
    }
    if (n != 1) return ACT_NONE;
    switch (buf[0]) {
    case '+': case '=': return ACT_FASTER;
    case '-': case '_': return ACT_SLOWER;
    case ']': return ACT_WIDER;
    case 'G': return ACT_GUIDE_UP;
    case 'g': return ACT_GUIDE_DOWN;
    case '[': return ACT_NARROWER;
    case ' ': return ACT_PAUSE;
    case 's': case 'S': return ACT_SHOT;
    case 'v': case 'V': return ACT_VIDEO;
    case 'c': case 'C': return ACT_CAMERA;
    case 'q': case 'Q': return ACT_STOP;
    default: return ACT_NONE;
    }
}

/* Opens the window and its image; 0 or -1. */
static int open_window(win *W, char *err, size_t errsz)
{
    W->dpy = XOpenDisplay(NULL);
    if (!W->dpy) { no_display_msg(err, errsz); return -1; }
    int scr = DefaultScreen(W->dpy);
    XVisualInfo vi;
    if (!XMatchVisualInfo(W->dpy, scr, 24, TrueColor, &vi) &&
        !XMatchVisualInfo(W->dpy, scr, 32, TrueColor, &vi) &&
        !XMatchVisualInfo(W->dpy, scr, 16, TrueColor, &vi)) {
        snprintf(err, errsz, "the X display has no TrueColor visual (depth 24, 32 or 16)");
        return -1;
    }
    XSetWindowAttributes wa;
    memset(&wa, 0, sizeof wa);
    wa.colormap = XCreateColormap(W->dpy, RootWindow(W->dpy, scr), vi.visual, AllocNone);
    wa.background_pixel = 0;
    wa.border_pixel = 0;
    wa.event_mask = KeyPressMask | ExposureMask | StructureNotifyMask;
    W->win = XCreateWindow(W->dpy, RootWindow(W->dpy, scr), 0, 0, (unsigned)W->w,
                           (unsigned)W->h, 0, vi.depth, InputOutput, vi.visual,
                           CWColormap | CWBackPixel | CWBorderPixel | CWEventMask, &wa);
    XSizeHints *sh = XAllocSizeHints();
    if (sh) {
        sh->flags = PMinSize | PMaxSize;
        sh->min_width = sh->max_width = W->w;
        sh->min_height = sh->max_height = W->h;
        XSetWMNormalHints(W->dpy, W->win, sh);
        XFree(sh);
    }
    char title[300];
    snprintf(title, sizeof title, "kneexo live \xe2\x80\x93 %s", W->L->s.script.name);
    XStoreName(W->dpy, W->win, title);
    W->wm_delete = XInternAtom(W->dpy, "WM_DELETE_WINDOW", False);
    XSetWMProtocols(W->dpy, W->win, &W->wm_delete, 1);
    W->gc = XCreateGC(W->dpy, W->win, 0, NULL);
    W->img = XCreateImage(W->dpy, vi.visual, (unsigned)vi.depth, ZPixmap, 0, NULL,
                          (unsigned)W->w, (unsigned)W->h, 32, 0);
    if (!W->img) { snprintf(err, errsz, "XCreateImage %dx%d failed", W->w, W->h); return -1; }
    W->img->data = malloc((size_t)W->img->bytes_per_line * (size_t)W->h);
    if (!W->img->data) { snprintf(err, errsz, "out of memory"); return -1; }
    /* Our own byte order: Xlib swaps if the server's differs. */
    unsigned one = 1;
    W->img->byte_order = *(unsigned char *)&one ? LSBFirst : MSBFirst;
    XImage *im = W->img;
    W->fast32 = im->bits_per_pixel == 32 && mask_bits(im->red_mask) == 8 &&
                mask_bits(im->green_mask) == 8 && mask_bits(im->blue_mask) == 8;
    W->rs = mask_shift(im->red_mask);
    W->gs = mask_shift(im->green_mask);
    W->bs = mask_shift(im->blue_mask);
    XMapWindow(W->dpy, W->win);
    /* Wait (up to 2 s) for the window to be mapped, so the first frame shows. */
    double t0 = kx_clock_s();
    for (;;) {
        XEvent ev;
        if (XCheckTypedWindowEvent(W->dpy, W->win, MapNotify, &ev)) break;
        if (kx_clock_s() - t0 > 2.0) break;
        sleep_s(0.005);
    }
    return 0;
}

static void close_window(win *W)
{
    if (!W->dpy) return;
    if (W->img) XDestroyImage(W->img);          /* frees data too */
    if (W->gc) XFreeGC(W->dpy, W->gc);
    if (W->win) XDestroyWindow(W->dpy, W->win);
    XCloseDisplay(W->dpy);
    W->dpy = NULL;
}

static int run(win *W)
{
    kx_live *L = W->L;
    char err[1200];
    double frame_dt = 1.0 / FPS_MAX;
    double base_wall = kx_clock_s(), base_sim = kx_runner_time(L->r);
    if (base_sim < 0) base_sim = 0;
    double end_wall = -1, fps = 0, fps_wall = base_wall;
    long fps_frames = 0;
    W->wall_first = base_wall;
    for (;;) {
        double wall = kx_clock_s();
        /* keys from the server */
        while (XPending(W->dpy)) {
            XEvent ev;
            XNextEvent(W->dpy, &ev);
            if (ev.type == KeyPress) {
                int a = key_act(W->dpy, &ev.xkey);
                if (end_wall >= 0 && a != ACT_NONE) return 0;      /* closes the last frame */
                do_act(W, a, 0, 0);
            } else if (ev.type == ClientMessage && (Atom)ev.xclient.data.l[0] == W->wm_delete) {
                if (end_wall >= 0 || L->stopped) return 0;
                do_act(W, ACT_CLOSE, 0, 0);
            } else if (ev.type == DestroyNotify) {
                W->win = 0;
                if (!L->stopped) do_act(W, ACT_CLOSE, 0, 0);
                return 0;
            }
        }
        if (W->status) return -1;
        int running = kx_runner_status(L->r) == KX_RUN_RUNNING;
        double t_frame = base_sim + (wall - base_wall) * W->speed;
        double t_now = kx_runner_time(L->r);
        if (running && t_frame - t_now > 0.25 * W->speed) {
            /* behind: run slower than asked rather than jump */
            base_sim = t_now;
            base_wall = wall;
            t_frame = t_now + frame_dt * W->speed;
        }
        const timed *shot = NULL;
        if (W->ishot < W->nshot && W->shots[W->ishot].t <= t_frame) {
            shot = &W->shots[W->ishot++];
            t_frame = shot->t;
        }
        while (running && W->ikey < W->nkey && W->keys[W->ikey].t <= t_frame) {
            const timed *k = &W->keys[W->ikey++];
            do_act(W, k->act, 1, k->t);
            if (W->status) return -1;
            running = kx_runner_status(L->r) == KX_RUN_RUNNING;
        }
        double c0 = kx_clock_s();
        if (running) {
            int st = kx_runner_advance(L->r, t_frame, err, sizeof err);
            if (st == KX_RUN_FAILED) {
                snprintf(W->msg, W->msgsz, "%s", err);
                W->status = kx_runner_failure(L->r);
                return -1;
            }
        }
        double c1 = kx_clock_s();
        if (draw(W, fps, err, sizeof err) != 0) {
            snprintf(W->msg, W->msgsz, "live window: %s", err);
            W->status = KX_INTERNAL;
            return -1;
        }
        double c2 = kx_clock_s();
        show(W);
        double c3 = kx_clock_s();
        if (shot) take_env_shot(W, shot);
        if (W->video) {
            if (kx_video_push(W->video, W->F.px, err, sizeof err) != KX_OK) {
                /* the encoder failed (or could not start: kx_video_open
                ** returns before it has) */
                fprintf(stderr, "kneexo live: video %s: %s\n", W->video_name, err);
                kx_video_abort(W->video);
                W->video = NULL;
                note(W, 1, "video: ", err);
                char detail[200];
                snprintf(detail, sizeof detail, "failed %s", W->video_name);
                media_event(W, "video", detail);
            }
        }
        W->frames++;
        W->t_sim += c1 - c0;
        W->t_render += c2 - c1;
        W->t_put += c3 - c2;
        W->wall_last = c3;
        fps_frames++;
        if (c3 - fps_wall >= 1.0) {
            fps = fps_frames / (c3 - fps_wall);
            fps_frames = 0;
            fps_wall = c3;
        }
        if (kx_runner_status(L->r) != KX_RUN_RUNNING && !shot) {
            /* shots due later than the end are taken from the last frame */
            while (W->ishot < W->nshot) take_env_shot(W, &W->shots[W->ishot++]);
            if (L->stopped) return 0;              /* closes after the hold */
            if (end_wall < 0) end_wall = c3;
            else if (c3 - end_wall >= LINGER_S) return 0;
        }
        sleep_s(wall + frame_dt - kx_clock_s());
    }
}

static int window(win *W, kx_live *L, const kx_live_window_opts *o, char *msg, size_t msgsz)
{
    W->L = L;
    W->speed = o->speed > 0 ? o->speed : 1.0;
    W->quiet = o->quiet;
    W->msg = msg;
    W->msgsz = msgsz;
    W->w = o->w ? o->w : KX_LIVE_WIN_W;
    W->h = o->h ? o->h : KX_LIVE_WIN_H;
    msg[0] = 0;
    char err[1200];
    const char *env_size = getenv("KX_LIVE_SIZE");
    if (!o->w && env_size && *env_size) {
        if (kx_arg_window_size(env_size, &W->w, &W->h, err, sizeof err) != 0) {
            snprintf(msg, msgsz, "$KX_LIVE_SIZE: %s", err);
            return KX_BAD_INPUT;
        }
    }
    if (parse_timed("KX_LIVE_SCRIPT_KEYS", 1, &W->keys, &W->nkey, err, sizeof err) != 0 ||
        parse_timed("KX_LIVE_SCREENSHOT", 0, &W->shots, &W->nshot, err, sizeof err) != 0) {
        snprintf(msg, msgsz, "%s", err);
        free(W->keys);
        return KX_BAD_INPUT;
    }
    int code = KX_OK;
    kx_hud *probe = NULL;
    if (open_window(W, err, sizeof err) != 0) {
        snprintf(msg, msgsz, "%s", err);
        code = W->dpy ? KX_INTERNAL : KX_BAD_INPUT;
        goto done;
    }
    if (tap_install(L, &W->tap, err, sizeof err) != 0 ||
        kx_render_create(W->w, W->h, &L->s.model, &W->rend, err, sizeof err) != 0 ||
        kx_hud_create(W->w, W->h, NULL, &probe, err, sizeof err) != 0 ||
        kx_font_load(&W->font, NULL, W->h / 48 > 10 ? W->h / 48 : 10, err, sizeof err) != 0) {
        snprintf(msg, msgsz, "live window: %s", err);
        code = KX_INTERNAL;
        goto done;
    }
    kx_hud_panel(probe, &W->hud[0], &W->hud[1], &W->hud[2], &W->hud[3]);
    W->F.w = W->w;
    W->F.h = W->h;
    W->F.px = calloc((size_t)W->w * (size_t)W->h, 4);
    if (!W->F.px) { snprintf(msg, msgsz, "out of memory"); code = KX_INTERNAL; goto done; }
    if (run(W) != 0) code = W->status ? W->status : KX_INTERNAL;
    if (W->video) {
        if (code == KX_OK) video_toggle(W);      /* finishes and logs it */
        else { kx_video_abort(W->video); W->video = NULL; }
        if (W->status && code == KX_OK) code = W->status;
    }
    if (!W->quiet && W->frames > 1) {
        double span = W->wall_last - W->wall_first;
        printf("window: %ld frames in %.2f s (%.1f fps); per frame: simulation %.1f ms, "
               "render %.1f ms (OSMesa %.1f, overlay %.1f), display %.1f ms\n", W->frames, span,
               span > 0 ? (W->frames - 1) / span : 0.0, 1e3 * W->t_sim / W->frames,
               1e3 * W->t_render / W->frames, 1e3 * W->t_gl / W->frames,
               1e3 * W->t_compose / W->frames, 1e3 * W->t_put / W->frames);
    }
done:
    kx_hud_destroy(probe);
    tap_detach(L, &W->tap);
    close_window(W);
    kx_render_destroy(W->rend);
    kx_font_free(&W->font);
    free(W->F.px);
    free(W->keys);
    free(W->shots);
    return code;
}

int kx_live_window(kx_live *L, const kx_live_window_opts *o, char *msg, size_t msgsz)
{
    win *W = calloc(1, sizeof *W);
    if (!W) { snprintf(msg, msgsz, "out of memory"); return KX_INTERNAL; }
    int code = window(W, L, o, msg, msgsz);
    free(W);
    return code;
}
