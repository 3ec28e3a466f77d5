/* kx_solve_dense against the textbook elimination with partial pivoting
** (written out here): the same x to the bit (an exact zero may differ in
** sign) and the same singular verdicts, on random sparse systems with ties
** (entries of +-1, +-0.5: the reference's unit forces), tiny pivots and
** fill-in, at n = 7, 21 (the kinematics' and the reference's) and others. */
#include "kx_test.h"
#include "kx_base.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define NMAX 40

static int textbook(int n, double *A, double *b, double *x, double tiny)
{
#define AT(i, j) A[(i) * n + (j)]
    for (int k = 0; k < n; k++) {
        int piv = k;
        double best = fabs(AT(k, k));
        for (int i = k + 1; i < n; i++)
            if (fabs(AT(i, k)) > best) { best = fabs(AT(i, k)); piv = i; }
        if (!(best > tiny)) return -1;
        for (int j = k; j < n; j++) {
            double t = AT(k, j); AT(k, j) = AT(piv, j); AT(piv, j) = t;
        }
        double t = b[k]; b[k] = b[piv]; b[piv] = t;
        for (int i = k + 1; i < n; i++) {
            double f = AT(i, k) / AT(k, k);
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

static uint64_t rng = 88172645463325252ull;
static double urand(void)
{
    rng ^= rng << 13; rng ^= rng >> 7; rng ^= rng << 17;
    return (double)(rng >> 11) * 0x1p-53;
}

int main(void)
{
    static const int sizes[] = { 1, 2, 7, 21, 32, 33, 40 };
    long solved = 0, singular = 0, verdicts = 0, bits = 0;
    for (int it = 0; it < 60000; it++) {
        int n = sizes[it % 7];
        double density = 0.05 + 0.5 * urand();
        int kind = (it / 7) % 4;
        double A[NMAX * NMAX], A2[NMAX * NMAX], b[NMAX], b2[NMAX], x[NMAX], x2[NMAX];
        for (int i = 0; i < n * n; i++) {
            double v = 0.0;
            if (urand() < density || (i % (n + 1) == 0 && urand() < 0.7)) {
                v = 2.0 * urand() - 1.0;
                if (kind == 1) v = (double)((int)(urand() * 5) - 2) * 0.5;   /* ties */
                if (kind == 2 && urand() < 0.1) v = 1e-15;                  /* tiny */
                if (kind == 3 && urand() < 0.1) v = -0.0;
            }
            A[i] = v;
        }
        for (int i = 0; i < n; i++) b[i] = urand() < 0.2 ? 0.0 : 2.0 * urand() - 1.0;
        memcpy(A2, A, sizeof(double) * (size_t)(n * n));
        memcpy(b2, b, sizeof(double) * (size_t)n);
        int r1 = kx_solve_dense(n, n, A, b, x, 1e-14);
        int r2 = textbook(n, A2, b2, x2, 1e-14);
        if (r1 != r2) { verdicts++; continue; }
        if (r1 != 0) { singular++; continue; }
        solved++;
        for (int j = 0; j < n; j++)
            if (!(x[j] == x2[j]) && !(isnan(x[j]) && isnan(x2[j]))) { bits++; break; }
    }
    printf("%ld solved, %ld singular\n", solved, singular);
    CHECK(verdicts == 0);
    CHECK(bits == 0);
    CHECK(solved > 20000 && singular > 1000);   /* both cases exercised */
    /* a stride wider than n */
    double A[3][5] = { { 2, 1, 0, 9, 9 }, { 1, 3, 1, 9, 9 }, { 0, 1, 4, 9, 9 } };
    double b[3] = { 3, 5, 5 }, x[3];
    CHECK(kx_solve_dense(3, 5, &A[0][0], b, x, 1e-14) == 0);
    CHECK_NEAR(x[0], 1.0, 1e-15);
    CHECK_NEAR(x[1], 1.0, 1e-15);
    CHECK_NEAR(x[2], 1.0, 1e-15);
    return TEST_DONE();
}
