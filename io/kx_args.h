/*
** kx_args — command-line values, range-checked in one place.  Every number
** from a flag goes through here, and a refusal names the flag.  Each
** returns KX_OK, or KX_BAD_INPUT (kx_base.h) with the message in err.
*/
#ifndef KX_ARGS_H
#define KX_ARGS_H

#include <stddef.h>

/* Strict decimal number (whole text, finite) in [lo, hi]. */
int kx_arg_number(const char *flag, const char *text, double lo, double hi,
                  double *out, char *err, size_t errsz);
/* Strict integer in [lo, hi]. */
int kx_arg_int(const char *flag, const char *text, long lo, long hi,
               long *out, char *err, size_t errsz);
/* A number in the bounds table's row id (kx_bounds.h). */
int kx_arg_bound(const char *flag, const char *text, int id, double *out,
                 char *err, size_t errsz);
/* A range flag's two values "LO HI", each in [lo, hi], with LO < HI. */
int kx_arg_range(const char *flag, const char *text_lo, const char *text_hi,
                 double lo, double hi, double *a, double *b, char *err, size_t errsz);

/* The one "WxH" syntax (flags, scripts, KX_LIVE_SIZE): two decimal
** integers of 1 to 5 digits, no sign, no leading zero, joined by 'x'.
** KX_OK with *w, *h; KX_BAD_INPUT when text is not of that form. */
int kx_parse_wxh(const char *text, long *w, long *h);

/* "WxH" (kx_parse_wxh), each in [lo, hi]. */
int kx_arg_size(const char *flag, const char *text, int lo, int hi,
                int *w, int *h, char *err, size_t errsz);
/* A video's size "WxH" (`--size`, a script's output.size): W and H even
** (H.264 4:2:0) integers in KX_BOUND_SIZE_PX.  KX_OK with *w, *h, or
** KX_BAD_INPUT with "expected ..." in err (text NULL: that message); the
** caller adds the flag or key and what it got. */
int kx_video_size(const char *text, int *w, int *h, char *err, size_t errsz);

/* A live window's size "WxH" (`--size`, $KX_LIVE_SIZE): width at least 320,
** height at least 240, both even, at most KX_BOUND_SIZE_PX's maximum. */
int kx_arg_window_size(const char *arg, int *w, int *h, char *err, size_t errsz);

#endif
