#include "kx_args.h"
#include "kx_base.h"
#include "kx_bounds.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int plain_number_text(const char *s)
{
    /* digits, one sign, one point, an exponent: no hex, no inf/nan words */
    if (!*s) return 0;
    for (const char *p = s; *p; p++)
        if (!(isdigit((unsigned char)*p) || *p == '.' || *p == '-' ||
              *p == '+' || *p == 'e' || *p == 'E'))
            return 0;
    return 1;
}

int kx_arg_number(const char *flag, const char *text, double lo, double hi,
                  double *out, char *err, size_t errsz)
{
    if (!text) {
        snprintf(err, errsz, "%s: missing value (expected a number in [%g, %g])",
                 flag, lo, hi);
        return KX_BAD_INPUT;
    }
    char *end;
    errno = 0;
    double v = plain_number_text(text) ? strtod(text, &end) : NAN;
    if (!plain_number_text(text) || *end || errno == ERANGE || !isfinite(v)) {
        snprintf(err, errsz, "%s: expected a number in [%g, %g], got '%.40s'",
                 flag, lo, hi, text);
        return KX_BAD_INPUT;
    }
    if (v < lo || v > hi) {
        snprintf(err, errsz, "%s: expected a number in [%g, %g], got %g",
                 flag, lo, hi, v);
        return KX_BAD_INPUT;
    }
    *out = v;
    return KX_OK;
}

int kx_arg_int(const char *flag, const char *text, long lo, long hi,
               long *out, char *err, size_t errsz)
{
    if (!text) {
        snprintf(err, errsz, "%s: missing value (expected an integer in [%ld, %ld])",
                 flag, lo, hi);
        return KX_BAD_INPUT;
    }
    char *end;
    errno = 0;
    long v = strtol(text, &end, 10);
    if (!*text || *end || errno == ERANGE || isspace((unsigned char)*text)) {
        snprintf(err, errsz, "%s: expected an integer in [%ld, %ld], got '%.40s'",
                 flag, lo, hi, text);
        return KX_BAD_INPUT;
    }
    if (v < lo || v > hi) {
        snprintf(err, errsz, "%s: expected an integer in [%ld, %ld], got %ld",
                 flag, lo, hi, v);
        return KX_BAD_INPUT;
    }
    *out = v;
    return KX_OK;
}

int kx_arg_range(const char *flag, const char *text_lo, const char *text_hi,
                 double lo, double hi, double *a, double *b, char *err, size_t errsz)
{
    char name[96];
    snprintf(name, sizeof name, "%s LO", flag);
    if (kx_arg_number(name, text_lo, lo, hi, a, err, errsz) != 0) return KX_BAD_INPUT;
    snprintf(name, sizeof name, "%s HI", flag);
    if (kx_arg_number(name, text_hi, lo, hi, b, err, errsz) != 0) return KX_BAD_INPUT;
    if (!(*a < *b)) {
        snprintf(err, errsz, "%s: expected LO < HI", flag);
        return KX_BAD_INPUT;
    }
    return KX_OK;
}

int kx_parse_wxh(const char *t, long *w, long *h)
{
    long v[2];
    const char *p = t;
    if (!p) return KX_BAD_INPUT;
    for (int k = 0; k < 2; k++) {
        const char *d0 = p;
        long x = 0;
        while (*p >= '0' && *p <= '9' && p - d0 < 5)
            x = 10 * x + (*p++ - '0');
        if (p == d0 || (p - d0 > 1 && *d0 == '0'))
            return KX_BAD_INPUT;
        if (k == 0 && *p++ != 'x')
            return KX_BAD_INPUT;
        v[k] = x;
    }
    if (*p) return KX_BAD_INPUT;
    *w = v[0];
    *h = v[1];
    return KX_OK;
}

int kx_arg_size(const char *flag, const char *text, int lo, int hi,
                int *w, int *h, char *err, size_t errsz)
{
    long v[2];
    if (kx_parse_wxh(text, &v[0], &v[1]) != 0) {
        snprintf(err, errsz, "%s: expected WIDTHxHEIGHT, got '%.40s'", flag,
                 text ? text : "");
        return KX_BAD_INPUT;
    }
    for (int k = 0; k < 2; k++)
        if (v[k] < lo || v[k] > hi) {
            snprintf(err, errsz, "%s: expected an integer in [%d, %d], got %ld",
                     flag, lo, hi, v[k]);
            return KX_BAD_INPUT;
        }
    *w = (int)v[0];
    *h = (int)v[1];
    return KX_OK;
}

int kx_video_size(const char *text, int *w, int *h, char *err, size_t errsz)
{
    const kx_bound *b = kx_bound_get(KX_BOUND_SIZE_PX);
    long v[2];
    int ok = text && kx_parse_wxh(text, &v[0], &v[1]) == 0;
    for (int k = 0; ok && k < 2; k++)
        ok = v[k] >= b->lo && v[k] <= b->hi && v[k] % 2 == 0;
    if (!ok) {
        snprintf(err, errsz, "expected \"WxH\" with W and H even integers in [%g, %g] "
                 "(e.g. 1280x720)", b->lo, b->hi);
        return KX_BAD_INPUT;
    }
    *w = (int)v[0];
    *h = (int)v[1];
    return KX_OK;
}

int kx_arg_bound(const char *flag, const char *text, int id, double *out,
                 char *err, size_t errsz)
{
    const kx_bound *b = kx_bound_get(id);
    double v;
    if (!b) {
        snprintf(err, errsz, "%s: unknown bound", flag);
        return KX_BAD_INPUT;
    }
    if (kx_arg_number(flag, text, -INFINITY, INFINITY, &v, err, errsz) != 0) return KX_BAD_INPUT;
    if (kx_bound_check(id, v, flag, err, errsz) != 0) return KX_BAD_INPUT;
    *out = v;
    return KX_OK;
}

int kx_arg_window_size(const char *arg, int *w_out, int *h_out, char *err, size_t errsz)
{
    int w, h;
    int hi = (int)kx_bound_get(KX_BOUND_SIZE_PX)->hi;
    if (kx_arg_size("--size", arg, 240, hi, &w, &h, err, errsz) != 0) return KX_BAD_INPUT;
    if (w < 320 || w % 2 || h % 2) {
        snprintf(err, errsz, "--size %s: width 320..%d and height 240..%d, both even", arg, hi,
                 hi);
        return KX_BAD_INPUT;
    }
    *w_out = w;
    *h_out = h;
    return KX_OK;
}
