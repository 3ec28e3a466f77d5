/*
** kx_html — what the HTML report writer needs on top of io/'s growing
** text buffer (kx_sb.h): HTML escaping, base64, numbers for JSON, and PNG
** images encoded into memory through libpng (for dense overlays embedded
** as data: URLs).
*/
#ifndef KX_HTML_H
#define KX_HTML_H

#include "kx_sb.h"

#include <stddef.h>

/* s with & < > " ' escaped for HTML text and attribute values. */
void kx_sb_html(kx_sb *b, const char *s);
/* s as a JSON string literal, quotes included ("</" written as "<\/" so it
** can sit inside a <script> element). */
void kx_sb_jstr(kx_sb *b, const char *s);
/* A number for JSON: %.*g with sig digits, "null" when not finite. */
void kx_sb_jnum(kx_sb *b, double v, int sig);
/* n bytes as base64 (no line breaks). */
void kx_sb_base64(kx_sb *b, const unsigned char *data, size_t n);

/* Encodes w x h RGBA8 pixels (top row first) as a PNG in memory; *out is
** malloc'd (free with free()).  Returns 0, or -1 with the reason. */
int kx_png_encode(const unsigned char *rgba, int w, int h, unsigned char **out,
                  size_t *outlen, char *err, size_t errsz);

/* Writes text to path atomically (io/kx_file: a temporary beside it
** renamed into place; a failed write leaves no partial file).  Returns 0,
** or -1 with "path: reason". */
int kx_html_write_file(const char *path, const char *text, size_t len,
                       char *err, size_t errsz);

/* "peak_force_N" -> label "peak force", unit "N" (from the key's suffix). */
void kx_html_key_label(const char *key, char *label, size_t lsz, const char **unit);
/* A number with 6 significant digits (as the pages print summaries); "–"
** when not finite. */
void kx_sb_num6(kx_sb *b, double v);
/* The page's start (doctype, title, the style sheet) and its end (the
** footer, the data element holding data's JSON, the page script). */
void kx_html_page_begin(kx_sb *b, const char *title);
void kx_html_page_end(kx_sb *b, kx_sb *data);

#endif
