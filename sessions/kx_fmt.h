/*
** kx_fmt — fast exact number formatting for the log rows: the same text as
** printf's "%.*f", several times faster (samples.csv has 22 numbers a row).
*/
#ifndef KX_FMT_H
#define KX_FMT_H

#include <stddef.h>

/* Longest text kx_fmt_fixed writes, with its terminating 0. */
#define KX_FMT_FIXED_MAX 340

/*
** Writes x with `decimals` digits after the point (0..9), exactly as
** snprintf(p, KX_FMT_FIXED_MAX, "%.*f", decimals, x) does in the C locale
** (correct rounding of the binary value, ties to even, "-" whenever the sign
** bit is set, also for -0 and for values that round to zero; inf and nan as
** printf spells them).  p must hold KX_FMT_FIXED_MAX bytes.  Returns the
** end of the text (the terminating 0).
*/
char *kx_fmt_fixed(char *p, double x, int decimals);

/*
** The same for printf's "%.*e" (decimals 0..9): one digit, the point, the
** decimals, "e", the exponent's sign and at least two digits; hard cases
** (near a rounding tie or a power of ten, extreme magnitudes, inf, nan) by
** snprintf itself.  p must hold KX_FMT_FIXED_MAX bytes.
*/
char *kx_fmt_exp(char *p, double x, int decimals);

#endif
