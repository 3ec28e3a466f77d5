/*
** bench_ref — reference-dynamics samples per second on one core: for each
** sample, the pose by Newton-Raphson from the previous one, its rates and
** the 21 x 21 Newton-Euler solve, over the paper's 2.8 s cycle.
** Median of 7 runs.  Target (issue 2): >= 100,000 samples/s.
*/
#include "kx_gait_csv.h"
#include "kx_ref.h"
#include "kx_setup.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(void)
{
    kx_model m;
    static kx_gait_curve g;
    char err[512];
    if (kx_setup_model(NULL, NULL, NULL, &m, err, sizeof err) != 0 ||
        kx_gait_builtin(kx_asset_dir(), NULL, &g, err, sizeof err) != 0) {
        fprintf(stderr, "bench_ref: %s\n", err);
        return 1;
    }
    const int n = 200000;
    double rates[7], sink = 0;
    for (int r = 0; r < 7; r++) {
        kx_pose p;
        kx_ref_out o;
        double q[KX_NQ];
        const double *gp = NULL;
        double t0 = now();
        for (int k = 0; k < n; k++) {
            double t = 2.8 * (k % 2800) / 2800.0, th, thd, thdd;
            kx_gait_at_time(&g, t, 2.8, &th, &thd, &thdd);
            if (kx_ref_at_knee(&m, th, thd, thdd, gp, &p, &o, err, sizeof err) != 0) {
                fprintf(stderr, "bench_ref: %s\n", err);
                return 1;
            }
            memcpy(q, p.q, sizeof q);
            gp = q;
            sink += o.actuator_force;
        }
        rates[r] = n / (now() - t0);
    }
    qsort(rates, 7, sizeof rates[0], cmp);
    printf("reference dynamics (pose + rates + 21x21 solve): median %.0f samples/s "
           "(min %.0f, max %.0f, 7 runs of %d) [target >= 100000]%s\n",
           rates[3], rates[0], rates[6], n, sink == 12345.0 ? " " : "");
    kx_model_free(&m);
    return 0;
}
