/*
** test_render — the off-screen renderer, HUD, PNG and video writers.
**
**  - a frame of a known pose (knee 30 deg, side camera, HUD) against the
**    golden tests/golden/render/side_knee30.png, with a tolerance: mean
**    absolute difference per channel and the fraction of pixels that differ
**    by more than 24 in some channel; a frame of another pose must fail the
**    same comparison;
**  - geometry: points I, H, B and E projected with the camera's matrix land
**    on pixels of the element that carries them (tibia, tibia, rocker 3,
**    rocker 5); a point in empty space does not;
**  - the HUD: text-coloured pixels in its panel, none without the HUD;
**  - the leg on and off, PNG round trip, a short MP4 read back
**    (kx_video_probe: codec, pixel format, size, rate, frames, duration), an
**    unwritable video path reported as I/O.
**
** Re-bless the golden image (after a deliberate change to the look):
**     KX_BLESS=1 build/test_render      (from the repository root)
*/
#define _POSIX_C_SOURCE 200809L
#include "kx_test.h"
#include "kx_base.h"

#include "kx_hud.h"
#include "kx_kin.h"
#include "kx_png.h"
#include "kx_render.h"
#include "kx_assets.h"
#include "kx_video.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define W 640
#define H 360
#define GOLDEN "tests/golden/render/side_knee30.png"

typedef struct diff {
    double mean;        /* mean |a - b| over RGB, 0..255 */
    double frac;        /* fraction of pixels with some channel differing by > 24 */
} diff;

static diff compare(const unsigned char *a, const unsigned char *b, int n)
{
    double s = 0;
    long bad = 0;
    for (int i = 0; i < n; i++) {
        int mx = 0;
        for (int c = 0; c < 3; c++) {
            int d = abs(a[4 * i + c] - b[4 * i + c]);
            s += d;
            if (d > mx) mx = d;
        }
        if (mx > 24) bad++;
    }
    diff r = { s / (3.0 * n), (double)bad / n };
    return r;
}

/* Tolerances for the golden comparison. */
static int within(diff d) { return d.mean <= 0.3 && d.frac <= 0.003; }

/* The element whose colour (up to brightness) is nearest the pixel's, by
** the angle between RGB vectors; -1 if no colour is within 8 degrees.  The
** coloured elements (3..7) are told apart reliably; the greys (0..2) and the
** blue-grey background are not. */
static int classify(const unsigned char *px)
{
    int best = -1;
    double bc = 0;
    double p[3] = { px[0], px[1], px[2] };
    double pl = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    if (pl < 20) return -1;
    for (int b = 0; b < KX_NBODY; b++) {
        unsigned char c[3];
        kx_render_body_rgb(b, c);
        double cl = sqrt((double)c[0] * c[0] + (double)c[1] * c[1] + (double)c[2] * c[2]);
        double cosang = (p[0] * c[0] + p[1] * c[1] + p[2] * c[2]) / (pl * cl);
        if (cosang > bc) { bc = cosang; best = b; }
    }
    return bc >= cos(8 * KX_DEG) ? best : -1;
}

static int body_at(const kx_render *r, const double pt[2], double z, double px[2])
{
    double p[3] = { pt[0], pt[1], z };
    kx_render_project(r, KX_CAM_SIDE, p, px);
    int x = (int)floor(px[0]), y = (int)floor(px[1]);
    if (x < 0 || y < 0 || x >= W || y >= H) return -2;
    return classify(kx_render_pixels(r) + ((size_t)y * W + x) * 4);
}

static long hud_pixels(const kx_render *r, const kx_hud *hud)
{
    int x0, y0, x1, y1;
    kx_hud_panel(hud, &x0, &y0, &x1, &y1);
    const unsigned char *p = kx_render_pixels(r);
    long n = 0;
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++) {
            const unsigned char *q = p + ((size_t)y * W + x) * 4;
            if (abs(q[0] - KX_HUD_TEXT_R) < 30 && abs(q[1] - KX_HUD_TEXT_G) < 30 &&
                abs(q[2] - KX_HUD_TEXT_B) < 30)
                n++;
        }
    return n;
}

/* Issue 10, item 14: the tibia is drawn to the patient's size, above the
** floor at full extension for the shortest and tallest supported patients
** (the mesh's 433 mm tibia went through a 1.20 m patient's floor). */
static double knee_y_of(const kx_model *m)
{
#undef H
    double y = m->geom.H[1];
#define H 360
    return y;
}

static void tibia_sizes(void)
{
    static const double hs[] = { 1.34, 1.70, 2.20 };
    for (size_t i = 0; i < sizeof hs / sizeof hs[0]; i++) {
        kx_patient pt = { hs[i], 72, 0 };
        kx_model m;
        char err[1024];
        if (kx_assets_load_model(NULL, &pt, NULL, &m, err, sizeof err) != 0) {
            fprintf(stderr, "test_render: %.2f m: %s\n", hs[i], err);
            CHECK(0);
            continue;
        }
        kx_render *r;
        if (kx_render_create(64, 48, &m, &r, err, sizeof err) != 0) {
            fprintf(stderr, "test_render: %s\n", err);
            CHECK(0);
            kx_model_free(&m);
            continue;
        }
        double end = kx_render_tibia_end(r), sole = 0.246 * hs[i] + 0.039 * hs[i];
        CHECK_NEAR(end, 0.433 * hs[i] / 1.70, 1e-9);
        /* at knee 0 the tibia hangs straight down from H: its end is above the floor */
        double knee_y = knee_y_of(&m);
        CHECK(knee_y - end > kx_render_floor_y(r));
        CHECK(end < sole && end > 0.246 * hs[i]);   /* past the ankle, above the sole */
        printf("tibia drawn %.1f mm for %.2f m (shank %.1f mm, sole %.1f mm)\n", end * 1e3,
               hs[i], 0.246 * hs[i] * 1e3, sole * 1e3);
        kx_render_destroy(r);
        kx_model_free(&m);
    }
}

int main(void)
{
    tibia_sizes();
    kx_model m;
    char err[1024];
    if (kx_assets_load_model(NULL, NULL, NULL, &m, err, sizeof err) != 0) {
        fprintf(stderr, "test_render: %s\n", err);
        return 1;
    }
    kx_render *r;
    if (kx_render_create(W, H, &m, &r, err, sizeof err) != 0) {
        fprintf(stderr, "test_render: %s\n", err);
        return 1;
    }
    CHECK(kx_camera_parse("side") == KX_CAM_SIDE);
    CHECK(kx_camera_parse("three-quarter") == KX_CAM_THREE_QUARTER);
    CHECK(kx_camera_parse("top") == -1);
    kx_render *bad;
    CHECK(kx_render_create(641, 360, &m, &bad, err, sizeof err) == -1);

    kx_pose p30, p60;
    CHECK(kx_kin_solve_knee(&m, 30 * KX_DEG, NULL, &p30, err, sizeof err) == 0);
    CHECK(kx_kin_solve_knee(&m, 60 * KX_DEG, p30.q, &p60, err, sizeof err) == 0);
    kx_hud_info hud = { "golden session", "swing", 1, 3, 1.25, 20.0, 31.0, 30.0,
                        -415.0, 1200.0, KX_HUD_OK, NULL };
    size_t nb = (size_t)W * H * 4;
    unsigned char *frame = malloc(nb), *other = malloc(nb);

    /* --- the golden frame --- */
    CHECK(kx_render_draw(r, &p30, KX_CAM_SIDE, &hud, err, sizeof err) == 0);
    memcpy(frame, kx_render_pixels(r), nb);
    int opaque = 1;
    for (size_t i = 3; i < nb; i += 4) opaque &= frame[i] == 255;
    CHECK(opaque);
    const char *bless = getenv("KX_BLESS");
    if (bless && *bless == '1') {
        CHECK(kx_png_write(GOLDEN, frame, W, H, err, sizeof err) == 0);
        printf("test_render: blessed %s\n", GOLDEN);
    }
    unsigned char *gold = NULL;
    int gw = 0, gh = 0;
    if (kx_png_read(GOLDEN, &gold, &gw, &gh, err, sizeof err) != 0) {
        fprintf(stderr, "test_render: %s (KX_BLESS=1 writes it)\n", err);
        CHECK(0);
    } else {
        CHECK(gw == W && gh == H);
        if (gw == W && gh == H) {
            diff d = compare(frame, gold, W * H);
            printf("golden: mean abs diff %.3f, %.4f%% of pixels differ\n", d.mean, 100 * d.frac);
            CHECK(within(d));
        }
    }
    /* the comparison can fail: another pose is outside the tolerance */
    CHECK(kx_render_draw(r, &p60, KX_CAM_SIDE, &hud, err, sizeof err) == 0);
    memcpy(other, kx_render_pixels(r), nb);
    diff d60 = compare(frame, other, W * H);
    CHECK(!within(d60));
    /* drawing is repeatable */
    CHECK(kx_render_draw(r, &p30, KX_CAM_SIDE, &hud, err, sizeof err) == 0);
    CHECK(memcmp(frame, kx_render_pixels(r), nb) == 0);

    /* --- geometry: projected points land on their elements --- */
    double px[2];
    CHECK(body_at(r, p30.pt[KX_PT_I], 0.046, px) == 7);    /* tibia plate, z 38..46 mm */
    CHECK(body_at(r, p30.pt[KX_PT_H], 0.046, px) == 7);
    CHECK(body_at(r, p30.pt[KX_PT_B], 0.010, px) == 3);    /* rocker 3, z 2..10 mm */
    CHECK(body_at(r, p30.pt[KX_PT_E], 0.010, px) == 5);    /* rocker 5 */
    double empty[2] = { p30.pt[KX_PT_I][0] + 0.20, p30.pt[KX_PT_I][1] };
    int e = body_at(r, empty, 0.046, px);      /* background: no coloured element */
    CHECK(e != 7 && e != 3 && e != 4 && e != 5 && e != 6);
    /* and they move with the pose: I at 60 deg is elsewhere, on the tibia */
    CHECK(kx_render_draw(r, &p60, KX_CAM_SIDE, NULL, err, sizeof err) == 0);
    CHECK(body_at(r, p60.pt[KX_PT_I], 0.046, px) == 7);
    double dI = hypot(p60.pt[KX_PT_I][0] - p30.pt[KX_PT_I][0],
                      p60.pt[KX_PT_I][1] - p30.pt[KX_PT_I][1]);
    CHECK(dI > 0.05);
    CHECK(body_at(r, p30.pt[KX_PT_I], 0.046, px) != 7);    /* where I was is empty now */
    /* the view-projection matrix agrees with kx_render_project */
    double vp[16], q[3] = { 0.1, -0.3, 0.02 }, c[4];
    kx_render_view_proj(r, KX_CAM_SIDE, vp);
    for (int i = 0; i < 4; i++) c[i] = vp[i] * q[0] + vp[4 + i] * q[1] + vp[8 + i] * q[2] + vp[12 + i];
    kx_render_project(r, KX_CAM_SIDE, q, px);
    CHECK_NEAR(px[0], (c[0] / c[3] + 1) * W / 2, 1e-9);
    CHECK_NEAR(px[1], (1 - c[1] / c[3]) * H / 2, 1e-9);

    /* --- the HUD --- */
    kx_hud *hh;
    CHECK(kx_hud_create(W, H, NULL, &hh, err, sizeof err) == 0);
    CHECK(kx_render_draw(r, &p30, KX_CAM_SIDE, &hud, err, sizeof err) == 0);
    long with = hud_pixels(r, hh);
    CHECK(kx_render_draw(r, &p30, KX_CAM_SIDE, NULL, err, sizeof err) == 0);
    long without = hud_pixels(r, hh);
    printf("HUD text pixels: %ld with, %ld without\n", with, without);
    CHECK(with > 300);
    CHECK(without < 10);
    CHECK(kx_hud_text_width(hh, "force") > kx_hud_text_width(hh, "f"));
    kx_hud_destroy(hh);
    kx_hud *missing;
    CHECK(kx_hud_create(W, H, "/nonexistent/font.ttf", &missing, err, sizeof err) == -1);
    CHECK(strstr(err, "/nonexistent/font.ttf") != NULL);

    /* --- the leg and the cameras --- */
    long tri_leg = kx_render_triangles(r);
    kx_render_set_leg(r, 0);
    CHECK(kx_render_triangles(r) < tri_leg);
    CHECK(kx_render_draw(r, &p30, KX_CAM_SIDE, &hud, err, sizeof err) == 0);
    diff dleg = compare(frame, kx_render_pixels(r), W * H);
    CHECK(dleg.frac > 0.01);
    kx_render_set_leg(r, 1);
    CHECK(kx_render_draw(r, &p30, KX_CAM_FRONT, &hud, err, sizeof err) == 0);
    CHECK(compare(frame, kx_render_pixels(r), W * H).frac > 0.01);
    CHECK(kx_render_draw(r, &p30, KX_CAM_THREE_QUARTER, &hud, err, sizeof err) == 0);
    CHECK(compare(frame, kx_render_pixels(r), W * H).frac > 0.01);

    /* --- PNG round trip --- */
    char dir[] = "/tmp/kx_test_render.XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    char path[256];
    snprintf(path, sizeof path, "%s/f.png", dir);
    CHECK(kx_png_write(path, frame, W, H, err, sizeof err) == 0);
    unsigned char *back = NULL;
    int bw, bh;
    CHECK(kx_png_read(path, &back, &bw, &bh, err, sizeof err) == 0);
    CHECK(back && bw == W && bh == H && memcmp(back, frame, nb) == 0);
    free(back);
    remove(path);
    CHECK(kx_png_write("/nonexistent/dir/f.png", frame, W, H, err, sizeof err) == KX_IO);

    /* --- a short video, read back --- */
    snprintf(path, sizeof path, "%s/v.mp4", dir);
    kx_video *v;
    CHECK(kx_video_open(path, W, H, 30, NULL, &v, err, sizeof err) == KX_OK);
    for (int k = 0; k < 45; k++) {
        kx_pose pk;
        kx_kin_solve_knee(&m, k * KX_DEG, NULL, &pk, err, sizeof err);
        kx_render_draw(r, &pk, KX_CAM_SIDE, &hud, err, sizeof err);
        CHECK(kx_video_push(v, kx_render_pixels(r), err, sizeof err) == KX_OK);
    }
    CHECK(kx_video_frames(v) == 45);
    CHECK(kx_video_close(v, err, sizeof err) == KX_OK);
    kx_video_info vi;
    CHECK(kx_video_probe(path, &vi, err, sizeof err) == 0);
    CHECK(!strcmp(vi.codec, "h264"));
    CHECK(!strcmp(vi.pix_fmt, "yuv420p"));
    CHECK(vi.width == W && vi.height == H);
    CHECK_NEAR(vi.fps, 30, 1e-9);
    CHECK(vi.frames == 45);
    CHECK_NEAR(vi.duration, 1.5, 0.002);
    CHECK(kx_video_probe("/nonexistent/v.mp4", &vi, err, sizeof err) == -1);
    remove(path);
    /* no temporary file left beside it */
    char cmd[512];
    snprintf(cmd, sizeof cmd, "test -z \"$(ls -A '%s')\"", dir);
    CHECK(system(cmd) == 0);
    /* an aborted video leaves nothing */
    CHECK(kx_video_open(path, W, H, 30, NULL, &v, err, sizeof err) == KX_OK);
    CHECK(kx_video_push(v, frame, err, sizeof err) == KX_OK);
    kx_video_abort(v);
    CHECK(access(path, F_OK) != 0);
    CHECK(system(cmd) == 0);
    /* an unwritable place is an I/O failure (the status says so, the
    ** message names the file); a bad format is not */
    err[0] = 0;
    CHECK(kx_video_open("/nonexistent/dir/v.mp4", W, H, 30, NULL, &v, err, sizeof err) == KX_IO);
    CHECK(v == NULL && strstr(err, "/nonexistent/dir/v.mp4") != NULL);
    CHECK(kx_video_open("/dev/null", W, H, 30, NULL, &v, err, sizeof err) == KX_IO);
    CHECK(strstr(err, "not a regular file") != NULL);
    CHECK(kx_video_open(path, 641, H, 30, NULL, &v, err, sizeof err) == KX_INTERNAL);
    CHECK(access(path, F_OK) != 0);
    /* the encoder starts on its thread: a start that fails (libx264 refuses
    ** a preset it does not have) comes back from a push or from close, with its reason,
    ** and leaves nothing; frames pushed before it failed are dropped */
    kx_video_opts badp = { "no-such-preset", 23, 2 };
    CHECK(kx_video_open(path, W, H, 30, &badp, &v, err, sizeof err) == KX_OK);
    int st = KX_OK;
    for (int k = 0; k < 200 && st == KX_OK; k++) st = kx_video_push(v, frame, err, sizeof err);
    int cst = kx_video_close(v, err, sizeof err);
    CHECK(st == KX_INTERNAL || cst == KX_INTERNAL);
    CHECK(cst == KX_INTERNAL);
    CHECK(strstr(err, "cannot start libx264") != NULL && strstr(err, path) != NULL);
    CHECK(access(path, F_OK) != 0);
    CHECK(system(cmd) == 0);
    /* frames pushed while the encoder starts are held, not lost: 60 at
    ** once (more than the 2-slot queue) make a 60-frame video */
    kx_video_opts q2 = { NULL, 23, 2 };
    CHECK(kx_video_open(path, W, H, 30, &q2, &v, err, sizeof err) == KX_OK);
    for (int k = 0; k < 60; k++) CHECK(kx_video_push(v, k & 1 ? frame : other, err, sizeof err) == KX_OK);
    CHECK(kx_video_frames(v) == 60);
    CHECK(kx_video_close(v, err, sizeof err) == KX_OK);
    CHECK(kx_video_probe(path, &vi, err, sizeof err) == 0);
    CHECK(vi.frames == 60);
    remove(path);
    rmdir(dir);

    free(gold);
    free(frame);
    free(other);
    kx_render_destroy(r);
    kx_model_free(&m);
    return TEST_DONE();
}
