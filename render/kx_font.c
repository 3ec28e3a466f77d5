/*
** kx_font — the FreeType glyph cache shared by the HUD and the live window.
*/
#include "kx_font.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const unsigned extra_cp[KX_FONT_NEXTRA] = {
    0xB0, 0xB1, 0xD7, 0x2013, 0x2014, 0x2026, 0x2212
};

static int glyph_index(unsigned cp)
{
    if (cp >= 32 && cp <= 126) return (int)cp - 32;
    for (int i = 0; i < KX_FONT_NEXTRA; i++)
        if (extra_cp[i] == cp) return 95 + i;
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

int kx_font_load(kx_font *f, const char *path, int px, char *err, size_t errsz)
{
    memset(f, 0, sizeof *f);
    if (!path || !*path) path = getenv("KNEEXO_FONT");
    if (!path || !*path) path = KX_FONT_DEFAULT;
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        snprintf(err, errsz, "font %s is missing (Debian package fonts-dejavu-core, "
                 "or set KNEEXO_FONT to a TrueType font)", path);
        return -1;
    }
    fclose(fp);
    FT_Library lib;
    FT_Face face;
    if (FT_Init_FreeType(&lib) != 0) {
        snprintf(err, errsz, "font: FreeType failed to start");
        return -1;
    }
    if (FT_New_Face(lib, path, 0, &face) != 0) {
        FT_Done_FreeType(lib);
        snprintf(err, errsz, "font %s: not a font FreeType can read", path);
        return -1;
    }
    FT_Set_Pixel_Sizes(face, 0, (FT_UInt)px);
    f->px = px;
    f->ascent = (int)((face->size->metrics.ascender + 63) >> 6);
    f->height = (int)((face->size->metrics.height + 63) >> 6);
    int fail = 0;
    for (int i = 0; i < KX_FONT_NGLYPH && !fail; i++) {
        unsigned cp = i < 95 ? (unsigned)(i + 32) : extra_cp[i - 95];
        if (FT_Load_Char(face, cp, FT_LOAD_RENDER | FT_LOAD_TARGET_LIGHT) != 0) {
            if (cp < 127) fail = 1;
            continue;                 /* a symbol the font lacks: '?' instead */
        }
        FT_GlyphSlot s = face->glyph;
        kx_glyph *g = &f->g[i];
        g->width = (int)s->bitmap.width;
        g->rows = (int)s->bitmap.rows;
        g->left = s->bitmap_left;
        g->top = s->bitmap_top;
        g->advance = (int)((s->advance.x + 32) >> 6);
        if (g->width > 0 && g->rows > 0) {
            g->bits = malloc((size_t)g->width * (size_t)g->rows);
            if (!g->bits) { fail = 1; break; }
            for (int y = 0; y < g->rows; y++)
                memcpy(g->bits + (size_t)y * (size_t)g->width,
                       s->bitmap.buffer + (ptrdiff_t)y * s->bitmap.pitch, (size_t)g->width);
        }
    }
    FT_Done_Face(face);
    FT_Done_FreeType(lib);
    if (fail) {
        kx_font_free(f);
        snprintf(err, errsz, "font %s: cannot render its ASCII glyphs", path);
        return -1;
    }
    /* Missing symbols fall back to '?' (sharing its bits). */
    for (int i = 95; i < KX_FONT_NGLYPH; i++)
        if (!f->g[i].advance) f->g[i] = f->g['?' - 32], f->g[i].bits = NULL;
    return 0;
}

void kx_font_free(kx_font *f)
{
    for (int i = 0; i < KX_FONT_NGLYPH; i++) free(f->g[i].bits);
    memset(f, 0, sizeof *f);
}

int kx_font_text_width(const kx_font *f, const char *s)
{
    int x = 0;
    while (s && *s) x += f->g[glyph_index(utf8_next(&s))].advance;
    return x;
}

int kx_font_draw(const kx_font *f, unsigned char *rgba, int w, int h, int x, int y,
                 int xmax, const char *s, const unsigned char c[3])
{
    while (s && *s) {
        const kx_glyph *g = &f->g[glyph_index(utf8_next(&s))];
        if (x + g->advance > xmax) break;
        const unsigned char *bits = g->bits ? g->bits : f->g['?' - 32].bits;
        for (int r = 0; r < g->rows; r++) {
            int py = y - g->top + r;
            if (py < 0 || py >= h) continue;
            for (int q = 0; q < g->width; q++) {
                int px = x + g->left + q;
                unsigned a = bits[(size_t)r * (size_t)g->width + (size_t)q];
                if (a && px >= 0 && px < w)
                    kx_rgba_blend(rgba + ((size_t)py * (size_t)w + (size_t)px) * 4, c, a);
            }
        }
        x += g->advance;
    }
    return x;
}

void kx_rgba_fill(unsigned char *rgba, int w, int h, int x0, int y0, int x1, int y1,
                  const unsigned char c[3], unsigned a)
{
    if (x0 < 0) x0 = 0;
    if (y0 < 0) y0 = 0;
    if (x1 > w) x1 = w;
    if (y1 > h) y1 = h;
    for (int y = y0; y < y1; y++) {
        unsigned char *p = rgba + ((size_t)y * (size_t)w + (size_t)x0) * 4;
        for (int x = x0; x < x1; x++, p += 4) kx_rgba_blend(p, c, a);
    }
}
