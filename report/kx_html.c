#include "kx_html.h"
#include "kx_file.h"
#include "kx_report_assets.h"

#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void kx_sb_html(kx_sb *b, const char *s)
{
    for (; s && *s; s++) {
        switch (*s) {
        case '&': kx_sb_puts(b, "&amp;"); break;
        case '<': kx_sb_puts(b, "&lt;"); break;
        case '>': kx_sb_puts(b, "&gt;"); break;
        case '"': kx_sb_puts(b, "&quot;"); break;
        case '\'': kx_sb_puts(b, "&#39;"); break;
        default: kx_sb_put(b, s, 1);
        }
    }
}

void kx_sb_jstr(kx_sb *b, const char *s)
{
    kx_sb_put(b, "\"", 1);
    char prev = 0;
    for (; s && *s; prev = *s, s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') { kx_sb_put(b, "\\", 1); kx_sb_put(b, s, 1); }
        else if (c == '/' && prev == '<') kx_sb_puts(b, "\\/");
        else if (c < 0x20) kx_sb_printf(b, "\\u%04x", c);
        else kx_sb_put(b, s, 1);
    }
    kx_sb_put(b, "\"", 1);
}

void kx_sb_jnum(kx_sb *b, double v, int sig)
{
    if (!isfinite(v)) { kx_sb_puts(b, "null"); return; }
    if (v == 0) v = 0;   /* no "-0" */
    kx_sb_printf(b, "%.*g", sig, v);
}

void kx_sb_base64(kx_sb *b, const unsigned char *d, size_t n)
{
    static const char A[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    size_t out = (n + 2) / 3 * 4;
    if (kx_sb_reserve(b, out) != 0) return;
    char *w = b->p + b->len;
    size_t i = 0;
    for (; i + 2 < n; i += 3) {
        unsigned v = (unsigned)d[i] << 16 | (unsigned)d[i + 1] << 8 | d[i + 2];
        *w++ = A[v >> 18]; *w++ = A[(v >> 12) & 63]; *w++ = A[(v >> 6) & 63]; *w++ = A[v & 63];
    }
    if (i < n) {
        unsigned v = (unsigned)d[i] << 16 | (i + 1 < n ? (unsigned)d[i + 1] << 8 : 0);
        *w++ = A[v >> 18]; *w++ = A[(v >> 12) & 63];
        *w++ = i + 1 < n ? A[(v >> 6) & 63] : '=';
        *w++ = '=';
    }
    b->len += out;
    b->p[b->len] = 0;
}

typedef struct membuf { unsigned char *p; size_t len, cap; int failed; } membuf;

static void mem_write(png_structp png, png_bytep data, png_size_t n)
{
    membuf *m = png_get_io_ptr(png);
    if (m->failed) return;
    if (m->len + n > m->cap) {
        size_t cap = m->cap ? m->cap : 8192;
        while (cap < m->len + n) cap *= 2;
        unsigned char *p = realloc(m->p, cap);
        if (!p) { m->failed = 1; return; }
        m->p = p;
        m->cap = cap;
    }
    memcpy(m->p + m->len, data, n);
    m->len += n;
}

static void mem_flush(png_structp png) { (void)png; }

int kx_png_encode(const unsigned char *rgba, int w, int h, unsigned char **out,
                  size_t *outlen, char *err, size_t errsz)
{
    *out = NULL;
    *outlen = 0;
    membuf m = { NULL, 0, 0, 0 };
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!png || !info) {
        png_destroy_write_struct(&png, &info);
        snprintf(err, errsz, "PNG: out of memory");
        return -1;
    }
    png_bytep *rows = malloc(sizeof *rows * (size_t)(h > 0 ? h : 1));
    if (!rows) {
        png_destroy_write_struct(&png, &info);
        snprintf(err, errsz, "PNG: out of memory");
        return -1;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        free(rows);
        free(m.p);
        snprintf(err, errsz, "PNG: libpng failed encoding a %dx%d image", w, h);
        return -1;
    }
    png_set_write_fn(png, &m, mem_write, mem_flush);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_RGBA,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 6);
    for (int y = 0; y < h; y++) rows[y] = (png_bytep)(rgba + (size_t)y * (size_t)w * 4);
    png_write_info(png, info);
    png_write_image(png, rows);
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    free(rows);
    if (m.failed) {
        free(m.p);
        snprintf(err, errsz, "PNG: out of memory");
        return -1;
    }
    *out = m.p;
    *outlen = m.len;
    return 0;
}

int kx_html_write_file(const char *path, const char *text, size_t len, char *err,
                       size_t errsz)
{
    return kx_file_write_atomic(path, text, len, 0, err, errsz);
}

/* ------------------------------------------------------------------ */
/* labels and units from key names                                     */

static const struct { const char *suffix, *unit; } units[] = {
    { "_deg_s2", "deg/s²" }, { "_deg_s", "deg/s" }, { "_deg", "deg" }, { "_mm_s", "mm/s" },
    { "_mm", "mm" }, { "_Nm_s_rad", "N·m·s/rad" }, { "_Nm_rad", "N·m/rad" }, { "_Nm", "N·m" },
    { "_N", "N" }, { "_Wh_per_h", "Wh/h" }, { "_W", "W" }, { "_J", "J" }, { "_s", "s" },
    { "_pct", "%" }, { "_Hz", "Hz" }, { "_kg", "kg" }, { "_m", "m" }, { "_A", "A" },
    { "_V", "V" }, { "_C", "°C" }, { "_K", "K" },
};

/* "peak_force_N" -> label "peak force", unit "N" */
void kx_html_key_label(const char *key, char *label, size_t lsz, const char **unit)
{
    size_t n = strlen(key);
    *unit = "";
    for (size_t u = 0; u < sizeof units / sizeof units[0]; u++) {
        size_t m = strlen(units[u].suffix);
        if (n > m && !strcmp(key + n - m, units[u].suffix)) {
            *unit = units[u].unit;
            n -= m;
            break;
        }
    }
    if (n >= lsz) n = lsz - 1;
    for (size_t i = 0; i < n; i++) label[i] = key[i] == '_' ? ' ' : key[i];
    label[n] = 0;
}

void kx_sb_num6(kx_sb *b, double v)
{
    if (!isfinite(v)) { kx_sb_puts(b, "–"); return; }
    if (v == 0) v = 0;
    kx_sb_printf(b, "%.6g", v);
}

/* ------------------------------------------------------------------ */
/* page frame                                                          */

void kx_html_page_begin(kx_sb *b, const char *title)
{
    kx_sb_puts(b, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
                  "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
                  "<meta name=\"generator\" content=\"kneexo " KX_VERSION "\">\n<title>");
    kx_sb_html(b, title);
    kx_sb_puts(b, "</title>\n<script>performance.mark('kx-head');</script>\n<style>\n");
    kx_sb_puts(b, kx_report_css);
    kx_sb_puts(b, "</style></head>\n<body>\n");
}

void kx_html_page_end(kx_sb *b, kx_sb *data)
{
    kx_sb_puts(b, "<footer>Written by kneexo " KX_VERSION ". This page is self-contained: "
                  "it loads nothing from the network.</footer>\n"
                  "<script type=\"application/json\" id=\"kx-data\">");
    kx_sb_put(b, data->p ? data->p : "{}", data->p ? data->len : 2);
    kx_sb_puts(b, "</script>\n<script>\n");
    kx_sb_puts(b, kx_report_js);
    kx_sb_puts(b, "</script>\n</body></html>\n");
}

