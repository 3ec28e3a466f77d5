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

static const double p10[] = { 1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9 };
static const uint64_t u10[] = { 1ull, 10ull, 100ull, 1000ull, 10000ull, 100000ull,
                                1000000ull, 10000000ull, 100000000ull, 1000000000ull };

char *kx_fmt_fixed(char *p, double x, int decimals)
{
    if (decimals < 0 || decimals > 9 || !isfinite(x)) {
        int n = snprintf(p, KX_FMT_FIXED_MAX, "%.*f", decimals, x);
        return p + (n > 0 ? n : 0);
    }
    double a = fabs(x);
    double y = a * p10[decimals];
    if (!(y < 0x1p52)) {
        int n = snprintf(p, KX_FMT_FIXED_MAX, "%.*f", decimals, x);
        return p + (n > 0 ? n : 0);
    }
    double fl = floor(y);
    double fr = y - fl;                 /* exact: y < 2^52 */
    double tol = y * 0x1p-51 + 0x1p-1074;
    if (fabs(fr - 0.5) <= tol) {
        int n = snprintf(p, KX_FMT_FIXED_MAX, "%.*f", decimals, x);
        return p + (n > 0 ? n : 0);
    }
    uint64_t r = (uint64_t)fl + (fr > 0.5);
    uint64_t ip = r / u10[decimals], fp = r % u10[decimals];
    char *q = p;
    if (signbit(x)) *q++ = '-';
    char tmp[24];
    int k = 0;
    do { tmp[k++] = (char)('0' + ip % 10); ip /= 10; } while (ip);
    while (k) *q++ = tmp[--k];
    if (decimals > 0) {
        *q++ = '.';
        for (int i = decimals - 1; i >= 0; i--) {
            q[i] = (char)('0' + fp % 10);
            fp /= 10;
        }
        q += decimals;
    }
    *q = 0;
    return q;
}
