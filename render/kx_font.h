/*
** kx_font — one FreeType glyph cache for what kneexo draws on the CPU into
** RGBA frames (the HUD of rendered frames and the live window's panels):
** ASCII 32..126 and a handful of symbols, rendered once at load; drawing is
** then only alpha blending.  Code points the cache lacks show as '?'.
*/
#ifndef KX_FONT_H
#define KX_FONT_H

#include <stddef.h>

/* The default font; $KNEEXO_FONT overrides it. */
#define KX_FONT_DEFAULT "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"

/* ASCII 32..126, then degree, plus-minus, times, en dash, em dash,
** ellipsis, minus. */
#define KX_FONT_NEXTRA 7
#define KX_FONT_NGLYPH (95 + KX_FONT_NEXTRA)

typedef struct kx_glyph {
    unsigned char *bits;        /* coverage, rows x width */
    int width, rows, left, top, advance;    /* pixels */
} kx_glyph;

typedef struct kx_font {
    int px;                     /* size asked for, pixels */
    int ascent, height;         /* the face's ascender and line height, pixels */
    kx_glyph g[KX_FONT_NGLYPH];
} kx_font;

/*
** Loads the font at path (NULL or "": $KNEEXO_FONT, else KX_FONT_DEFAULT)
** at px pixels and caches its glyphs.  Returns 0, or -1 with the reason in
** err (a missing font names the file and the package that provides it; a
** font that cannot render ASCII is refused).  Symbols the font lacks fall
** back to '?'.
*/
int kx_font_load(kx_font *f, const char *path, int px, char *err, size_t errsz);
void kx_font_free(kx_font *f);

/* Width in pixels of UTF-8 text. */
int kx_font_text_width(const kx_font *f, const char *utf8);

/*
** Blends UTF-8 text in colour c into rgba (w x h, 4 bytes a pixel, top row
** first) with its baseline at y, from x; a glyph that would pass xmax is
** not drawn, nor anything after it.  Returns the pen position after it.
*/
int kx_font_draw(const kx_font *f, unsigned char *rgba, int w, int h, int x, int y,
                 int xmax, const char *utf8, const unsigned char c[3]);

/* Blends colour c at coverage a (0..255) over [x0, x1) x [y0, y1) of rgba
** (w x h), clipped to the frame. */
void kx_rgba_fill(unsigned char *rgba, int w, int h, int x0, int y0, int x1, int y1,
                  const unsigned char c[3], unsigned a);

/* Blends colour c at coverage a (0..255) into the pixel at p. */
static inline void kx_rgba_blend(unsigned char *p, const unsigned char c[3], unsigned a)
{
    for (int k = 0; k < 3; k++)
        p[k] = (unsigned char)((c[k] * a + p[k] * (255 - a) + 127) / 255);
}

#endif
