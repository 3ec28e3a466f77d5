/*
** bench_ref — reference-dynamics samples per second on one core: for each
** sample, the pose by Newton-Raphson from the previous one, its rates and
** the 21 x 21 Newton-Euler solve, over the paper's 2.8 s cycle.
** Median of 7 runs.  Target (issue 2): >= 100,000 samples/s.
*/
#include "kx_bench.h"
#include "kx_clock.h"
#include "kx_gait_csv.h"
#include "kx_ref.h"
#include "kx_assets.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

int main(void)
{
    kx_model m;
    static kx_gait_curve g;
    char err[512];
    if (kx_assets_load_model(NULL, NULL, NULL, &m, err, sizeof err) != 0 ||
        kx_gait_builtin(kx_assets_dir(), NULL, &g, err, sizeof err) != 0) {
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
        double t0 = kx_clock_s();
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
        rates[r] = n / (kx_clock_s() - t0);
    }
    kx_bench_sort(rates, 7);
    printf("reference dynamics (pose + rates + 21x21 solve): median %.0f samples/s "
           "(min %.0f, max %.0f, 7 runs of %d) [target >= 100000]%s\n",
           rates[3], rates[0], rates[6], n, sink == 12345.0 ? " " : "");
    kx_model_free(&m);
    return 0;
}
