/* report/kx_cycles.c: a synthetic log of 5.5 cycles of 1 s at 100 Hz
** (gait_pct a sawtooth from 0), a phase change inside the third cycle and
** a stop inside the fifth: the cycles found, which are full, their peak
** and RMS force, peak knee and work, resampling by gait_pct; and a log
** without gait_pct refused. */
#include "kx_test.h"
#include "kx_base.h"
#include "kx_cycles.h"

#include <string.h>

#define N 551

static double col[7][N];
static char *names[7] = { "t_s", "phase", "state", "gait_pct", "actuator_force_N",
                          "actuator_power_W", "knee_deg" };

int main(void)
{
    kx_run_data d;
    memset(&d, 0, sizeof d);
    snprintf(d.dir, sizeof d.dir, "synthetic");
    d.ncols = 7;
    d.nrows = N;
    for (int j = 0; j < 7; j++) { d.col_name[j] = names[j]; d.col[j] = col[j]; }
    for (int k = 0; k < N; k++) {
        double t = k * 0.01;
        col[0][k] = t;
        col[1][k] = t >= 2.5 ? 1 : 0;
        col[2][k] = (t >= 4.5 && t < 4.6) ? 1 : 0;
        col[3][k] = k % 100;
        col[4][k] = 100 * sin(2 * KX_PI * t);
        col[5][k] = 10;
        col[6][k] = 30 + 20 * sin(2 * KX_PI * t);
    }
    kx_cycles cy;
    char err[256];
    CHECK(kx_cycles_find(&d, &cy, err, sizeof err) == 0);
    CHECK(cy.n == 5);
    CHECK(cy.nfull == 3);
    if (cy.n == 5) {
        CHECK(cy.c[0].full && cy.c[1].full && !cy.c[2].full && cy.c[3].full && !cy.c[4].full);
        CHECK(cy.c[0].i0 == 0 && cy.c[0].i1 == 100 && cy.c[4].i1 == 500);
        CHECK(cy.c[3].phase == 1 && cy.c[0].phase == 0);
        CHECK_NEAR(cy.c[0].t0, 0, 1e-12);
        CHECK_NEAR(cy.c[1].t1, 2, 1e-12);
        CHECK_NEAR(cy.c[1].peak_force, 100, 1e-9);        /* sin = 1 at a sample */
        CHECK_NEAR(cy.c[1].rms_force, 100 / sqrt(2), 1e-9);
        CHECK_NEAR(cy.c[3].peak_knee, 50, 1e-9);
        CHECK_NEAR(cy.c[0].work, 10, 1e-9);               /* 10 W for 1 s */
        double y[101];
        kx_cycles_resample(&d, col[6], &cy.c[1], 101, y);
        CHECK_NEAR(y[25], 50, 1e-9);
        CHECK_NEAR(y[75], 10, 1e-9);
        CHECK_NEAR(y[100], 30, 1e-9);                     /* the next cycle's first row */
        double z[5];
        kx_cycles_resample(&d, col[3], &cy.c[3], 5, z);   /* gait_pct itself, 0..100 */
        CHECK_NEAR(z[0], 0, 1e-9);
        CHECK_NEAR(z[2], 50, 1e-9);
    }
    kx_cycles_free(&cy);

    /* a cycle longer than 1.5 x its phase's median (a rest in it) is not full */
    for (int k = 0; k < N; k++) { col[1][k] = 0; col[2][k] = 0; }
    for (int k = 250; k < N; k++) col[3][k] = k < 350 ? 50 : (k - 100) % 100;
    CHECK(kx_cycles_find(&d, &cy, err, sizeof err) == 0);
    CHECK(cy.n == 4);
    if (cy.n == 4) CHECK(cy.c[0].full && cy.c[1].full && !cy.c[2].full && cy.c[3].full);
    kx_cycles_free(&cy);

    /* no gait_pct: refused with the file named */
    d.ncols = 3;
    CHECK(kx_cycles_find(&d, &cy, err, sizeof err) == -1);
    CHECK(strstr(err, "synthetic/samples.csv: no gait_pct") != NULL);
    return TEST_DONE();
}
