/*
** kx_fmt — "%.*f" without printf.
**
** y = |x| 10^d is computed in double (10^d exact for d <= 9) with an error
** of at most half an ulp of y.  Unless the fraction of y lies within two
** ulps of 0.5 (where that error could decide the rounding), rounding y to
** the nearest integer gives the same digits as rounding the exact product;
** then the integer is printed.  Every other case (near a tie, |y| >= 2^52,
** inf, nan, d out of range) goes to snprintf, so the text is always what
** printf gives.
*/
#include "kx_fmt.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

static const double p10[] = { 1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9 };

/* "00" .. "99" */
static const char two[201] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

static char *fmt_printf(char *p, double x, int decimals)
{
    int n = snprintf(p, KX_FMT_FIXED_MAX, "%.*f", decimals, x);
    return p + (n > 0 ? n : 0);
}

char *kx_fmt_fixed(char *p, double x, int decimals)
{
    if (decimals < 0 || decimals > 9 || !isfinite(x)) return fmt_printf(p, x, decimals);
    double a = fabs(x);
    double y = a * p10[decimals];
    if (!(y < 0x1p52)) return fmt_printf(p, x, decimals);
    double fl = (double)(uint64_t)y;    /* floor: 0 <= y < 2^52 */
    double fr = y - fl;                 /* exact: y < 2^52 */
    double tol = y * 0x1p-51 + 0x1p-1074;
    if (fabs(fr - 0.5) <= tol) return fmt_printf(p, x, decimals);
    uint64_t r = (uint64_t)fl + (fr > 0.5);
    /* the digits from the last, two at a time: the decimals, the point, the
    ** integer part (at least one digit), the sign */
    char buf[32];
    char *e = buf + sizeof buf, *w = e;
    int fd = decimals;
    for (; fd >= 2; fd -= 2) {
        uint64_t q = r / 100;
        w -= 2;
        memcpy(w, two + 2 * (r - q * 100), 2);
        r = q;
    }
    if (fd) {
        uint64_t q = r / 10;
        *--w = (char)('0' + (r - q * 10));
        r = q;
    }
    if (decimals > 0) *--w = '.';
    while (r >= 100) {
        uint64_t q = r / 100;
        w -= 2;
        memcpy(w, two + 2 * (r - q * 100), 2);
        r = q;
    }
    if (r >= 10) {
        w -= 2;
        memcpy(w, two + 2 * r, 2);
    } else {
        *--w = (char)('0' + r);
    }
    if (signbit(x)) *--w = '-';
    size_t n = (size_t)(e - w);
    memcpy(p, w, n);
    p[n] = 0;
    return p + n;
}
