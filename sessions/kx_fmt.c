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

/* 10^k, k = 0..22: exact doubles */
static const double e10[23] = { 1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10,
                                1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19,
                                1e20, 1e21, 1e22 };

static char *exp_printf(char *p, double x, int decimals)
{
    int n = snprintf(p, KX_FMT_FIXED_MAX, "%.*e", decimals, x);
    return p + (n > 0 ? n : 0);
}

/* a 10^k in one rounding (|k| <= 22) */
static double scale10(double a, int k)
{
    return k >= 0 ? a * e10[k] : a / e10[-k];
}

char *kx_fmt_exp(char *p, double x, int decimals)
{
    if (decimals < 0 || decimals > 9 || !isfinite(x)) return exp_printf(p, x, decimals);
    double a = fabs(x);
    int e;
    uint64_t r;
    if (a == 0.0) {
        e = 0;
        r = 0;
    } else {
        if (!(a >= 1e-280 && a < 1e280)) return exp_printf(p, x, decimals);
        e = (int)floor(log10(a));             /* printf's exponent, or one off */
        int k = decimals - e;
        if (k < -22 || k > 22) return exp_printf(p, x, decimals);
        double lo = e10[decimals], hi = e10[decimals + 1];
        double y = scale10(a, k);
        double tol = y * 0x1p-51 + 0x1p-1074;
        if (y < lo) {
            if (lo - y <= tol || k + 1 > 22) return exp_printf(p, x, decimals);
            e--; k++;
            y = scale10(a, k);
            tol = y * 0x1p-51 + 0x1p-1074;
        } else if (y >= hi) {
            if (y - hi <= tol || k - 1 < -22) return exp_printf(p, x, decimals);
            e++; k--;
            y = scale10(a, k);
            tol = y * 0x1p-51 + 0x1p-1074;
        }
        /* 10^d <= y < 10^(d+1), clear of both ends */
        if (!(y - lo > tol && hi - y > tol)) return exp_printf(p, x, decimals);
        double fl = (double)(uint64_t)y;
        double fr = y - fl;
        if (fabs(fr - 0.5) <= tol) return exp_printf(p, x, decimals);
        r = (uint64_t)fl + (fr > 0.5);
        if (r == (uint64_t)hi) { r = (uint64_t)lo; e++; }   /* 9.9996 -> 1.000e+1 */
    }
    char buf[40];
    char *e0 = buf + sizeof buf, *w = e0;
    /* the exponent: sign and at least two digits */
    unsigned ue = e < 0 ? (unsigned)-e : (unsigned)e;
    do { *--w = (char)('0' + ue % 10); ue /= 10; } while (ue);
    if (w > e0 - 2) *--w = '0';
    *--w = e < 0 ? '-' : '+';
    *--w = 'e';
    for (int i = 0; i < decimals; i++) {
        *--w = (char)('0' + r % 10);
        r /= 10;
    }
    if (decimals > 0) *--w = '.';
    *--w = (char)('0' + r);
    if (signbit(x)) *--w = '-';
    size_t n = (size_t)(e0 - w);
    memcpy(p, w, n);
    p[n] = 0;
    return p + n;
}
