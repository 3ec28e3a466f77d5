/*
** test_fmt — kx_fmt_fixed gives printf's "%.*f" text, byte for byte: ties
** (0.25 at one decimal), signed zeros and values rounding to zero, values
** next to every rounding boundary, huge values, inf and nan, and a few
** million random doubles over the magnitudes the log writes; kx_fmt_exp
** the same against "%.*e".
*/
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "kx_fmt.h"
#include "kx_test.h"

static long mismatches;

static void one(double x, int d)
{
    char a[KX_FMT_FIXED_MAX], b[KX_FMT_FIXED_MAX];
    char *end = kx_fmt_fixed(a, x, d);
    snprintf(b, sizeof b, "%.*f", d, x);
    if (strcmp(a, b) != 0 || end != a + strlen(a)) {
        if (mismatches++ < 10)
            fprintf(stderr, "%%.%df of %.17g: kx_fmt '%s', printf '%s'\n", d, x, a, b);
    }
}

static long exp_mismatches;

static void one_exp(double x, int d)
{
    char a[KX_FMT_FIXED_MAX], b[KX_FMT_FIXED_MAX];
    char *end = kx_fmt_exp(a, x, d);
    snprintf(b, sizeof b, "%.*e", d, x);
    if (strcmp(a, b) != 0 || end != a + strlen(a)) {
        if (exp_mismatches++ < 10)
            fprintf(stderr, "%%.%de of %.17g: kx_fmt '%s', printf '%s'\n", d, x, a, b);
    }
}

static uint64_t rng = 0x9e3779b97f4a7c15ull;
static uint64_t next(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
}

int main(void)
{
    const double special[] = { 0.0, -0.0, 0.25, -0.25, 0.125, 0.375, 2.5, 0.5, 1.5,
                               -0.00001, 0.00005, 0.000049999, 1e-300, -1e-300,
                               4.35, 1.005, 2.675, 1e15, 4503599627370495.5,
                               4503599627370496.0, 1e300, -1e300, 123456789.123456789,
                               INFINITY, -INFINITY, NAN, -NAN };
    for (size_t i = 0; i < sizeof special / sizeof special[0]; i++)
        for (int d = 0; d <= 9; d++) one(special[i], d);
    /* Every boundary k + 0.5 (in units of the last digit) and its
    ** neighbours, for small k. */
    for (int d = 0; d <= 6; d++)
        for (int k = 0; k < 20000; k++) {
            double x = (k + 0.5) / pow(10.0, d);
            one(x, d);
            one(nextafter(x, 0), d);
            one(nextafter(x, INFINITY), d);
            one(-x, d);
        }
    /* Random doubles from 1e-8 to 1e8, both signs, the decimals the log
    ** uses (4, 5, 6) and the others. */
    for (long i = 0; i < 1000000; i++) {
        uint64_t u = next();
        double mant = (double)(u >> 11) * 0x1p-53;
        double x = mant * pow(10.0, (double)((int)(next() % 17) - 8));
        if (u & 1) x = -x;
        one(x, (int)(next() % 10));
    }
    /* Random bit patterns (any magnitude). */
    for (long i = 0; i < 300000; i++) {
        uint64_t u = next();
        double x;
        memcpy(&x, &u, sizeof x);
        one(x, (int)(next() % 10));
    }
    char buf[KX_FMT_FIXED_MAX];
    /* "%.*e": the specials, every power of ten and its neighbours, the
    ** boundaries where the rounding carries into the exponent (9.9995e-5 at
    ** three decimals), ties, random magnitudes and bit patterns. */
    for (size_t i = 0; i < sizeof special / sizeof special[0]; i++)
        for (int d = 0; d <= 9; d++) one_exp(special[i], d);
    for (int e = -300; e <= 300; e++) {
        double x = pow(10.0, e);
        for (int d = 0; d <= 9; d++) {
            one_exp(x, d);
            one_exp(nextafter(x, 0), d);
            one_exp(-nextafter(x, INFINITY), d);
            double c = x * (1.0 - 0.5 * pow(10.0, -d - 1));   /* carries into e */
            one_exp(c, d);
            one_exp(nextafter(c, 0), d);
            one_exp(nextafter(c, INFINITY), d);
        }
    }
    for (int d = 0; d <= 6; d++)
        for (int k = 1000; k < 30000; k++) {
            double x = (k + 0.5) * pow(10.0, -d - 7);              /* near ties */
            one_exp(x, d);
            one_exp(nextafter(x, 0), d);
            one_exp(nextafter(x, INFINITY), d);
        }
    for (long i = 0; i < 1000000; i++) {
        uint64_t u = next();
        double mant = (double)(u >> 11) * 0x1p-53;
        double x = mant * pow(10.0, (double)((int)(next() % 41) - 20));
        if (u & 1) x = -x;
        one_exp(x, i % 3 ? 3 : (int)(next() % 10));
    }
    for (long i = 0; i < 300000; i++) {
        uint64_t u = next();
        double x;
        memcpy(&x, &u, sizeof x);
        one_exp(x, (int)(next() % 10));
    }
    CHECK(kx_fmt_exp(buf, 3.0e-4, 3) == buf + 9 && strcmp(buf, "3.000e-04") == 0);
    CHECK(exp_mismatches == 0);
    if (exp_mismatches) fprintf(stderr, "%ld %%e mismatches\n", exp_mismatches);
    /* The fast path is taken (it is not all snprintf): a fixed value. */
    CHECK(kx_fmt_fixed(buf, -3.41295, 5) == buf + 8 && strcmp(buf, "-3.41295") == 0);
    CHECK(mismatches == 0);
    if (mismatches) fprintf(stderr, "%ld mismatches\n", mismatches);
    return TEST_DONE();
}
