/* kx_test — a small harness: CHECK counts failures, main returns them. */
#ifndef KX_TEST_H
#define KX_TEST_H
#include <math.h>
#include <stdio.h>

static int kx_test_failures;
static int kx_test_checks;

#define CHECK(cond) do { kx_test_checks++; if (!(cond)) { kx_test_failures++; \
    fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); } } while (0)
#define CHECK_NEAR(a, b, tol) do { double kx_a_ = (a), kx_b_ = (b); kx_test_checks++; \
    if (!(fabs(kx_a_ - kx_b_) <= (tol))) { kx_test_failures++; \
    fprintf(stderr, "%s:%d: CHECK_NEAR failed: %s = %.12g, %s = %.12g, tol %g\n", \
            __FILE__, __LINE__, #a, kx_a_, #b, kx_b_, (double)(tol)); } } while (0)
#define TEST_DONE() (printf("%d checks, %d failed\n", kx_test_checks, kx_test_failures), \
                     kx_test_failures ? 1 : 0)
#endif
