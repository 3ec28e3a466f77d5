/*
** kx_png — libpng writer and reader.  libpng reports errors by longjmp; each
** function keeps every object it must release in volatile locals so the
** error path can free them.
*/
#include "kx_png.h"
#include "kx_base.h"
#include "kx_file.h"

#include <errno.h>
#include <png.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct png_ctx {
    char msg[256];
} png_ctx;

static void on_error(png_structp png, png_const_charp msg)
{
    png_ctx *c = png_get_error_ptr(png);
    if (c) snprintf(c->msg, sizeof c->msg, "%s", msg);
    png_longjmp(png, 1);
}

static void on_warning(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg;
}

int kx_png_write(const char *path, const unsigned char *rgba, int w, int h,
                 char *err, size_t errsz)
{
    if (w <= 0 || h <= 0 || !rgba) {
        snprintf(err, errsz, "%s: no image to write (%dx%d)", path, w, h);
        return KX_INTERNAL;
    }
    /* Written to a temporary beside the target and renamed over it, only
    ** onto a regular file (kx_file.h: never /dev/full or /dev/null). */
    kx_file_replace r;
    int rc = kx_file_replace_begin(&r, path, err, errsz);
    if (rc != KX_OK) return rc;
    FILE *volatile f = kx_file_replace_stream(&r, err, errsz);
    if (!f) { kx_file_replace_abort(&r); return KX_IO; }
    png_ctx ctx = { "" };
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &ctx,
                                              on_error, on_warning);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!png || !info) {
        png_destroy_write_struct(&png, NULL);
        kx_file_replace_abort(&r);
        snprintf(err, errsz, "%s: out of memory", path);
        return KX_INTERNAL;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        kx_file_replace_abort(&r);
        snprintf(err, errsz, "%s: writing failed: %s", path, ctx.msg);
        return KX_IO;
    }
    png_init_io(png, f);
    png_set_compression_level(png, 6);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_RGBA,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < h; y++)
        png_write_row(png, (png_const_bytep)(rgba + (size_t)y * (size_t)w * 4));
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    return kx_file_replace_commit(&r, 0, err, errsz);
}

int kx_png_read(const char *path, unsigned char **rgba, int *w, int *h,
                char *err, size_t errsz)
{
    *rgba = NULL;
    FILE *volatile f = fopen(path, "rb");
    if (!f) {
        int e = errno;
        snprintf(err, errsz, "%s: cannot open: %s", path, strerror(e));
        return e == EIO || e == EMFILE || e == ENFILE ? KX_IO : KX_BAD_INPUT;
    }
    unsigned char sig[8];
    if (fread(sig, 1, 8, f) != 8 || png_sig_cmp(sig, 0, 8) != 0) {
        fclose(f);
        snprintf(err, errsz, "%s: not a PNG file", path);
        return KX_BAD_INPUT;
    }
    png_ctx ctx = { "" };
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &ctx,
                                             on_error, on_warning);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    unsigned char *volatile buf = NULL;
    png_bytep *volatile rows = NULL;
    if (!png || !info) {
        png_destroy_read_struct(&png, NULL, NULL);
        fclose(f);
        snprintf(err, errsz, "%s: out of memory", path);
        return KX_INTERNAL;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, NULL);
        fclose(f);
        free(buf);
        free(rows);
        snprintf(err, errsz, "%s: bad PNG: %s", path, ctx.msg);
        return KX_BAD_INPUT;
    }
    png_init_io(png, f);
    png_set_sig_bytes(png, 8);
    png_read_info(png, info);
    png_uint_32 pw = png_get_image_width(png, info);
    png_uint_32 ph = png_get_image_height(png, info);
    int ct = png_get_color_type(png, info);
    int bd = png_get_bit_depth(png, info);
    if (bd == 16) png_set_strip_16(png);
    if (ct == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
    if (ct == PNG_COLOR_TYPE_GRAY && bd < 8) png_set_expand_gray_1_2_4_to_8(png);
    if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
    if (ct == PNG_COLOR_TYPE_GRAY || ct == PNG_COLOR_TYPE_GRAY_ALPHA)
        png_set_gray_to_rgb(png);
    if (!(ct & PNG_COLOR_MASK_ALPHA) && !png_get_valid(png, info, PNG_INFO_tRNS))
        png_set_filler(png, 0xff, PNG_FILLER_AFTER);
    png_read_update_info(png, info);
    if (pw == 0 || ph == 0 || pw > 16384 || ph > 16384 ||
        png_get_rowbytes(png, info) != (size_t)pw * 4) {
        png_destroy_read_struct(&png, &info, NULL);
        fclose(f);
        snprintf(err, errsz, "%s: unsupported PNG (%ux%u)", path, (unsigned)pw,
                 (unsigned)ph);
        return KX_BAD_INPUT;
    }
    buf = malloc((size_t)pw * ph * 4);
    rows = malloc(sizeof(png_bytep) * ph);
    if (!buf || !rows) png_error(png, "out of memory");
    for (png_uint_32 y = 0; y < ph; y++) rows[y] = buf + (size_t)y * pw * 4;
    png_read_image(png, rows);
    png_read_end(png, NULL);
    png_destroy_read_struct(&png, &info, NULL);
    fclose(f);
    free(rows);
    *rgba = buf;
    *w = (int)pw;
    *h = (int)ph;
    return 0;
}
