#include "kx_base.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stddef.h>
#include <string.h>

const char *const kx_camera_name[KX_NCAM] = { KX_CAM_SIDE_NAME, KX_CAM_FRONT_NAME,
                                              KX_CAM_THREE_QUARTER_NAME };

int kx_camera_parse(const char *name)
{
    for (int i = 0; name && i < KX_NCAM; i++)
        if (!strcmp(name, kx_camera_name[i])) return i;
    return -1;
}

void kx_camera_list(char *buf, size_t bufsz)
{
    size_t k = 0;
    if (bufsz) buf[0] = 0;
    for (int i = 0; i < KX_NCAM && k < bufsz; i++) {
        int w = snprintf(buf + k, bufsz - k, "%s%s", i ? ", " : "", kx_camera_name[i]);
        if (w < 0) break;
        k += (size_t)w;
    }
}

int kx_chars_ok(const char *s, const char *extra)
{
    for (; *s; s++) {
        char c = *s;
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
              strchr(extra, c)))
            return 0;
    }
    return 1;
}

const char *kx_status_name(int status)
{
    static const char *const name[] = { "ok", "bad input", "I/O failure", "internal failure" };
    return status >= 0 && status <= KX_INTERNAL ? name[status] : "unknown status";
}

static int vfail(int status, char *err, size_t errsz, const char *fmt, va_list ap)
{
    if (err && errsz) vsnprintf(err, errsz, fmt, ap);
    return status;
}

int kx_fail(char *err, size_t errsz, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int rc = vfail(-1, err, errsz, fmt, ap);
    va_end(ap);
    return rc;
}

int kx_fail_as(int status, char *err, size_t errsz, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int rc = vfail(status, err, errsz, fmt, ap);
    va_end(ap);
    return rc;
}

double kx_wrap_angle(double a)
{
    const double pi = KX_PI;
    if (a > -pi && a <= pi) return a;   /* what the rest gives it (fmod is exact) */
    if (!isfinite(a)) return a;
    a = fmod(a, 2.0 * pi);
    if (a <= -pi) a += 2.0 * pi;
    else if (a > pi) a -= 2.0 * pi;
    return a;
}

/* The elimination; inlined with n and stride constant for the two sizes
** the physics solves (7: kinematics, 21: the reference), where the compiler
** unrolls and vectorises it.  The same operations in the same order at
** every size, so the results are the same to the bit. */
static inline __attribute__((always_inline))
int dense(int n, int stride, double *A, double *b, double *x, double tiny)
{
#define AT(i, j) A[(size_t)(i) * (size_t)stride + (size_t)(j)]
    for (int k = 0; k < n; k++) {
        int piv = k;
        double best = fabs(AT(k, k));
        for (int i = k + 1; i < n; i++)
            if (fabs(AT(i, k)) > best) { best = fabs(AT(i, k)); piv = i; }
        if (!(best > tiny)) return -1;
        if (piv != k) {
            for (int j = k; j < n; j++) {
                double t = AT(k, j); AT(k, j) = AT(piv, j); AT(piv, j) = t;
            }
            double t = b[k]; b[k] = b[piv]; b[piv] = t;
        }
        for (int i = k + 1; i < n; i++) {
            double f = AT(i, k) / AT(k, k);
            if (f == 0.0) continue;
            for (int j = k + 1; j < n; j++) AT(i, j) -= f * AT(k, j);
            b[i] -= f * b[k];
        }
    }
    for (int i = n - 1; i >= 0; i--) {
        double s = b[i];
        for (int j = i + 1; j < n; j++) s -= AT(i, j) * x[j];
        x[i] = s / AT(i, i);
    }
    return 0;
#undef AT
}

static int dense7(double *A, double *b, double *x, double tiny)
{
    return dense(7, 7, A, b, x, tiny);
}

static int dense21(double *A, double *b, double *x, double tiny)
{
    return dense(21, 21, A, b, x, tiny);
}

int kx_solve_dense(int n, int stride, double *A, double *b, double *x, double tiny)
{
    if (n == 7 && stride == 7) return dense7(A, b, x, tiny);
    if (n == 21 && stride == 21) return dense21(A, b, x, tiny);
    return dense(n, stride, A, b, x, tiny);
}
