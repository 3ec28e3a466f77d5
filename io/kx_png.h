/*
** kx_png — RGBA8 PNG files through libpng: stills and the render test's
** golden images.  Pixels are top row first, 4 bytes a pixel, no padding.
*/
#ifndef KX_PNG_H
#define KX_PNG_H

#include <stddef.h>

/*
** Writes w x h RGBA pixels (alpha written as is) to path, through a
** temporary file renamed into place, so a failed write leaves no partial
** image.  Returns KX_OK, or with "path: reason" in err KX_IO (the folder,
** the disk) or KX_INTERNAL (out of memory, no image).
*/
int kx_png_write(const char *path, const unsigned char *rgba, int w, int h,
                 char *err, size_t errsz);

/*
** Reads a PNG of any colour type and bit depth as RGBA8 (malloc'd; free
** with free()).  Returns KX_OK, or with "path: reason" in err KX_BAD_INPUT
** (no such file, not a PNG, a bad or unsupported one), KX_IO (the system
** failed), KX_INTERNAL (out of memory).
*/
int kx_png_read(const char *path, unsigned char **rgba, int *w, int *h,
                char *err, size_t errsz);

#endif
