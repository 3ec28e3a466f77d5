/*
** kx_hud — FreeType text and a few rectangles blended into an RGBA frame.
** The glyphs the HUD can show (ASCII and a handful of symbols) are rendered
** once at create; drawing is then only alpha blending.
*/
#include "kx_hud.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Code points cached beyond ASCII 32..126; anything else shows as '?'. */
static const unsigned extra_cp[] = { 0xB0, 0xB1, 0xD7, 0x2013, 0x2014, 0x2026, 0x2212 };
#define NEXTRA (sizeof extra_cp / sizeof extra_cp[0])
#define NGLYPH (95 + NEXTRA)

typedef struct glyph {
    unsigned char *bits;        /* coverage, rows x width */
    int width, rows, left, top, advance;
} glyph;

struct kx_hud {
    int w, h;                   /* frame size */
    int px;                     /* font size, pixels */
    int ascent, line;           /* pixels */
    int x0, y0, x1, y1;         /* panel */
    int pad;
    glyph g[NGLYPH];
};

static int glyph_index(unsigned cp)
{
    if (cp >= 32 && cp <= 126) return (int)cp - 32;
    for (size_t i = 0; i < NEXTRA; i++)
        if (extra_cp[i] == cp) return 95 + (int)i;
    return '?' - 32;
}

/* Next code point of UTF-8 text; malformed bytes come back as '?'. */
static unsigned utf8_next(const char **s)
{
    const unsigned char *p = (const unsigned char *)*s;
    unsigned c = p[0];
    int n = c < 0x80 ? 0 : (c & 0xE0) == 0xC0 ? 1 : (c & 0xF0) == 0xE0 ? 2
          : (c & 0xF8) == 0xF0 ? 3 : -1;
    if (n < 0) { (*s)++; return '?'; }
    unsigned cp = n == 0 ? c : c & (0x3Fu >> n);
    for (int i = 1; i <= n; i++) {
        if ((p[i] & 0xC0) != 0x80) { *s += i; return '?'; }
        cp = (cp << 6) | (p[i] & 0x3F);
    }
    *s += n + 1;
    return cp;
}

int kx_hud_create(int w, int h, const char *font_path, kx_hud **out,
                  char *err, size_t errsz)
{
    *out = NULL;
    if (!font_path) font_path = getenv("KNEEXO_FONT");
    if (!font_path || !*font_path) font_path = KX_HUD_FONT_DEFAULT;
    FILE *f = fopen(font_path, "rb");
    if (!f) {
        snprintf(err, errsz, "HUD font %s is missing (Debian package fonts-dejavu-core, "
                 "or set KNEEXO_FONT to a TrueType font)", font_path);
        return -1;
    }
    fclose(f);
    kx_hud *hud = calloc(1, sizeof *hud);
    if (!hud) { snprintf(err, errsz, "HUD: out of memory"); return -1; }
    FT_Library lib;
    FT_Face face;
    if (FT_Init_FreeType(&lib) != 0) {
        free(hud);
        snprintf(err, errsz, "HUD: FreeType failed to start");
        return -1;
    }
    if (FT_New_Face(lib, font_path, 0, &face) != 0) {
        FT_Done_FreeType(lib);
        free(hud);
        snprintf(err, errsz, "HUD font %s: not a font FreeType can read", font_path);
        return -1;
    }
    hud->w = w;
    hud->h = h;
    hud->px = (int)lround(h * 0.026);
    if (hud->px < 11) hud->px = 11;
    FT_Set_Pixel_Sizes(face, 0, (FT_UInt)hud->px);
    hud->ascent = (int)((face->size->metrics.ascender + 63) >> 6);
    hud->line = (int)lround(hud->px * 1.42);
    int fail = 0;
    for (int i = 0; i < (int)NGLYPH && !fail; i++) {
        unsigned cp = i < 95 ? (unsigned)(i + 32) : extra_cp[i - 95];
        if (FT_Load_Char(face, cp, FT_LOAD_RENDER | FT_LOAD_TARGET_LIGHT) != 0) {
            if (cp < 127) fail = 1;
            continue;                 /* a symbol the font lacks: '?' instead */
        }
        FT_GlyphSlot s = face->glyph;
        glyph *g = &hud->g[i];
        g->width = (int)s->bitmap.width;
        g->rows = (int)s->bitmap.rows;
        g->left = s->bitmap_left;
        g->top = s->bitmap_top;
        g->advance = (int)((s->advance.x + 32) >> 6);
        if (g->width > 0 && g->rows > 0) {
            g->bits = malloc((size_t)g->width * g->rows);
            if (!g->bits) { fail = 1; break; }
            for (int y = 0; y < g->rows; y++)
                memcpy(g->bits + (size_t)y * g->width,
                       s->bitmap.buffer + (ptrdiff_t)y * s->bitmap.pitch, (size_t)g->width);
        }
    }
    FT_Done_Face(face);
    FT_Done_FreeType(lib);
    if (fail) {
        kx_hud_destroy(hud);
        snprintf(err, errsz, "HUD font %s: cannot render its ASCII glyphs", font_path);
        return -1;
    }
    /* Missing symbols fall back to '?'. */
    for (int i = 95; i < (int)NGLYPH; i++)
        if (!hud->g[i].advance) hud->g[i] = hud->g['?' - 32], hud->g[i].bits = NULL;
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
    for (int i = 0; i < 95; i++) free(hud->g[i].bits);
    for (int i = 95; i < (int)NGLYPH; i++)
        if (hud->g[i].bits != hud->g['?' - 32].bits) free(hud->g[i].bits);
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
    int x = 0;
    while (s && *s) x += hud->g[glyph_index(utf8_next(&s))].advance;
    return x;
}

/* Blends colour c at coverage a (0..255) into pixel p. */
static inline void blend(unsigned char *p, const unsigned char c[3], unsigned a)
{
    for (int k = 0; k < 3; k++)
        p[k] = (unsigned char)((c[k] * a + p[k] * (255 - a) + 127) / 255);
}

static void fill(const kx_hud *hud, unsigned char *rgba, int x0, int y0, int x1,
                 int y1, const unsigned char c[3], unsigned a)
{
    if (x0 < 0) x0 = 0;
    if (y0 < 0) y0 = 0;
    if (x1 > hud->w) x1 = hud->w;
    if (y1 > hud->h) y1 = hud->h;
    for (int y = y0; y < y1; y++) {
        unsigned char *p = rgba + ((size_t)y * hud->w + x0) * 4;
        for (int x = x0; x < x1; x++, p += 4) blend(p, c, a);
    }
}

/* Draws text with its baseline at y, from x, clipped at xmax; returns the
** pen position after it. */
static int text(const kx_hud *hud, unsigned char *rgba, int x, int y, int xmax,
                const char *s, const unsigned char c[3])
{
    while (s && *s) {
        const glyph *g = &hud->g[glyph_index(utf8_next(&s))];
        if (x + g->advance > xmax) break;     /* clipped at the panel's edge */
        for (int r = 0; r < g->rows; r++) {
            int py = y - g->top + r;
            if (py < 0 || py >= hud->h) continue;
            for (int q = 0; q < g->width; q++) {
                int px = x + g->left + q;
                unsigned a = g->bits[(size_t)r * g->width + q];
                if (a && px >= 0 && px < hud->w)
                    blend(rgba + ((size_t)py * hud->w + px) * 4, c, a);
            }
        }
        x += g->advance;
    }
    return x;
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
