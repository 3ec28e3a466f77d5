/*
** kx_hud — text (kx_font's glyph cache) and a few rectangles blended into
** an RGBA frame.
*/
#include "kx_hud.h"

#include "kx_font.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct kx_hud {
    int w, h;                   /* frame size */
    int px;                     /* font size, pixels */
    int ascent, line;           /* pixels */
    int x0, y0, x1, y1;         /* panel */
    int pad;
    kx_font font;
};

int kx_hud_create(int w, int h, const char *font_path, kx_hud **out,
                  char *err, size_t errsz)
{
    *out = NULL;
    kx_hud *hud = calloc(1, sizeof *hud);
    if (!hud) { snprintf(err, errsz, "HUD: out of memory"); return -1; }
    hud->w = w;
    hud->h = h;
    hud->px = (int)lround(h * 0.026);
    if (hud->px < 11) hud->px = 11;
    char why[1024];
    if (kx_font_load(&hud->font, font_path, hud->px, why, sizeof why) != 0) {
        free(hud);
        snprintf(err, errsz, "HUD %s", why);
        return -1;
    }
    hud->ascent = hud->font.ascent;
    hud->line = (int)lround(hud->px * 1.42);
    int m = h / 48 > 6 ? h / 48 : 6;
    hud->pad = (int)lround(hud->px * 0.6);
    int pw = (int)lround(0.36 * w);
    if (pw < 22 * hud->px) pw = 22 * hud->px;
    if (pw > w - 2 * m) pw = w - 2 * m;
    hud->x0 = m;
    hud->y0 = m;
    hud->x1 = m + pw;
    hud->y1 = m + 2 * hud->pad + 8 * hud->line;
    if (hud->y1 > h - m) hud->y1 = h - m;
    *out = hud;
    return 0;
}

void kx_hud_destroy(kx_hud *hud)
{
    if (!hud) return;
    kx_font_free(&hud->font);
    free(hud);
}

void kx_hud_panel(const kx_hud *hud, int *x0, int *y0, int *x1, int *y1)
{
    *x0 = hud->x0;
    *y0 = hud->y0;
    *x1 = hud->x1;
    *y1 = hud->y1;
}

int kx_hud_text_width(const kx_hud *hud, const char *s)
{
    return kx_font_text_width(&hud->font, s);
}

static void fill(const kx_hud *hud, unsigned char *rgba, int x0, int y0, int x1,
                 int y1, const unsigned char c[3], unsigned a)
{
    kx_rgba_fill(rgba, hud->w, hud->h, x0, y0, x1, y1, c, a);
}

/* Draws text with its baseline at y, from x, clipped at xmax; returns the
** pen position after it. */
static int text(const kx_hud *hud, unsigned char *rgba, int x, int y, int xmax,
                const char *s, const unsigned char c[3])
{
    return kx_font_draw(&hud->font, rgba, hud->w, hud->h, x, y, xmax, s, c);
}

void kx_hud_draw(const kx_hud *hud, unsigned char *rgba, const kx_hud_info *in)
{
    static const unsigned char panel[3] = { 12, 14, 18 };
    static const unsigned char fg[3] = { KX_HUD_TEXT_R, KX_HUD_TEXT_G, KX_HUD_TEXT_B };
    static const unsigned char dim[3] = { 150, 160, 175 };
    static const unsigned char green[3] = { 80, 210, 110 };
    static const unsigned char amber[3] = { 250, 180, 40 };
    static const unsigned char red[3] = { 245, 70, 60 };
    static const unsigned char frame[3] = { 90, 96, 108 };
    char buf[256];
    fill(hud, rgba, hud->x0, hud->y0, hud->x1, hud->y1, panel, 170);
    int xl = hud->x0 + hud->pad, xr = hud->x1 - hud->pad;
    int xv = xl + 5 * hud->px;            /* value column */
    int y = hud->y0 + hud->pad + hud->ascent;
    int L = hud->line;

    text(hud, rgba, xl, y, xr, in->session ? in->session : "-", fg);
    y += L;
    text(hud, rgba, xl, y, xr, "phase", dim);
    if (in->nphases > 0)
        snprintf(buf, sizeof buf, "%d/%d  %s", in->phase_index + 1, in->nphases,
                 in->phase ? in->phase : "-");
    else
        snprintf(buf, sizeof buf, "%s", in->phase ? in->phase : "-");
    text(hud, rgba, xv, y, xr, buf, fg);
    y += L;
    text(hud, rgba, xl, y, xr, "time", dim);
    if (isfinite(in->t_end))
        snprintf(buf, sizeof buf, "%.2f s  of %.2f s", in->t, in->t_end);
    else   /* a live session changed as it goes has no end yet */
        snprintf(buf, sizeof buf, "%.2f s  (live)", in->t);
    text(hud, rgba, xv, y, xr, buf, fg);
    y += L;
    text(hud, rgba, xl, y, xr, "knee", dim);
    snprintf(buf, sizeof buf, "cmd %.1f\xc2\xb0   act %.1f\xc2\xb0", in->knee_cmd_deg,
             in->knee_deg);
    text(hud, rgba, xv, y, xr, buf, fg);
    y += L;
    text(hud, rgba, xl, y, xr, "force", dim);
    if (in->force_max_N > 0)
        snprintf(buf, sizeof buf, "%.0f N   limit %.0f N", in->force_N, in->force_max_N);
    else
        snprintf(buf, sizeof buf, "%.0f N", in->force_N);
    text(hud, rgba, xv, y, xr, buf, fg);
    y += L;
    /* The force bar: centred on zero, full width = +/- the limit. */
    if (in->force_max_N > 0) {
        int by0 = y - hud->ascent + hud->px / 4, by1 = by0 + (int)lround(hud->px * 0.8);
        int bx0 = xl, bx1 = xr, bc = (bx0 + bx1) / 2;
        fill(hud, rgba, bx0, by0, bx1, by1, frame, 110);
        double f = in->force_N / in->force_max_N;
        double af = fabs(f);
        if (f > 1) f = 1;
        if (f < -1) f = -1;
        int xe = bc + (int)lround(f * (bx1 - bx0) / 2.0);
        const unsigned char *c = af < 0.7 ? green : af < 0.9 ? amber : red;
        if (xe >= bc) fill(hud, rgba, bc, by0 + 1, xe, by1 - 1, c, 255);
        else fill(hud, rgba, xe, by0 + 1, bc, by1 - 1, c, 255);
        fill(hud, rgba, bc, by0 - 2, bc + 1, by1 + 2, fg, 255);          /* zero */
        fill(hud, rgba, bx0, by0 - 2, bx0 + 1, by1 + 2, red, 255);       /* -limit */
        fill(hud, rgba, bx1 - 1, by0 - 2, bx1, by1 + 2, red, 255);       /* +limit */
    }
    y += L;
    text(hud, rgba, xl, y, xr, "safety", dim);
    const char *st = in->state == KX_HUD_HELD ? "HELD"
                   : in->state == KX_HUD_STOPPING ? "STOPPING" : "OK";
    const unsigned char *sc = in->state == KX_HUD_HELD ? red
                            : in->state == KX_HUD_STOPPING ? amber : green;
    text(hud, rgba, xv, y, xr, st, sc);
    y += L;
    if (in->state != KX_HUD_OK && in->cause && *in->cause)
        text(hud, rgba, xl, y, xr, in->cause, sc);
}
