/*
** bench_sim — issue 3's benchmark: Bullet steps per second and real-time
** factor at the default settings on one core, (a) physics alone (motor
** targets precomputed) and (b) with the per-sample readout and reference
** (the session runner on a steady gait, no log).  Median of 5 runs of
** 20 cycles of the paper's 2.8 s gait with the limb load.
** Target: >= 100x real time.
*/
#include "kx_bench.h"
#include "kx_clock.h"
#include "kx_sim.h"
#include "kx_kin.h"
#include "kx_model_file.h"
#include "kx_runner.h"
#include "kx_session.h"
#include "kx_assets.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static int nosample(void *ud, const kx_run_sample *s, char *e, size_t n)
{
    (void)ud; (void)s; (void)e; (void)n;
    return 0;
}

int main(void)
{
    const int cycles = 20;
    const char *yaml =
        "session: bench\nsteady: true\n"
        "patient: {height_m: 1.70, mass_kg: 72, limb_load: true}\n"
        "phases:\n  - {name: steady, cycles: 20, cycle_s: 2.8}\n";
    kx_session s;
    char err[1024];
    if (kx_session_begin(NULL, yaml, strlen(yaml), "bench", &s, err, sizeof err) != 0 ||
        kx_session_prepare(&s, err, sizeof err) != 0) {
        fprintf(stderr, "bench_sim: %s\n", err);
        return 1;
    }
    const kx_model *m = &s.model;
    double dt = m->solver.dt, T = cycles * 2.8;
    long nsteps = (long)llround(T / dt);
    /* Precomputed stroke targets (the command path, outside the timing). */
    double *s1 = malloc(sizeof(double) * (size_t)(nsteps + 2));
    kx_pose pose, p0, ph;
    double q[KX_NQ];
    memcpy(q, m->ref_pose, sizeof q);
    for (long k = 0; k <= nsteps + 1; k++) {
        kx_motion_sample ms;
        kx_motion_eval(s.motion, k * dt, &ms);
        if (kx_kin_solve_knee(m, ms.theta, q, &pose, err, sizeof err) != 0) {
            fprintf(stderr, "bench_sim: %s\n", err);
            return 1;
        }
        memcpy(q, pose.q, sizeof q);
        s1[k] = pose.q[KX_Q_S1];
        if (k == 0) {
            p0 = pose;
            kx_kin_rates_knee(m, &p0, ms.theta_d, ms.theta_dd, err, sizeof err);
        }
    }
    {
        kx_motion_sample ms;
        kx_motion_eval(s.motion, -0.5 * dt, &ms);
        kx_kin_solve_knee(m, ms.theta, p0.q, &ph, err, sizeof err);
        kx_kin_rates_knee(m, &ph, ms.theta_d, ms.theta_dd, err, sizeof err);
    }
    double phys[5], full[5];
    for (int r = 0; r < 5; r++) {
        kx_sim *sim;
        if (kx_sim_create(m, 0.0, &p0, &ph, &sim, err, sizeof err) != 0) {
            fprintf(stderr, "bench_sim: %s\n", err);
            return 1;
        }
        kx_sim_out o;
        double t0 = kx_clock_s();
        for (long k = 0; k < nsteps; k++)
            if (kx_sim_step(sim, s1[k], (s1[k + 1] - s1[k]) / dt, &o, err, sizeof err) != 0) {
                fprintf(stderr, "bench_sim: %s\n", err);
                return 1;
            }
        phys[r] = nsteps / (kx_clock_s() - t0);
        kx_sim_destroy(sim);

        kx_motion_free(s.motion);
        s.motion = NULL;
        if (kx_motion_build(&s.script, &s.curve, &s.motion, err, sizeof err) != 0) return 1;
        kx_run_sink sink = { nosample, NULL, NULL, NULL };
        kx_runner *run;
        if (kx_runner_create(m, &s.script, &s.curve, s.motion, 200, &sink, &run, err,
                             sizeof err) != 0) {
            fprintf(stderr, "bench_sim: %s\n", err);
            return 1;
        }
        t0 = kx_clock_s();
        int st = kx_runner_advance(run, INFINITY, err, sizeof err);
        full[r] = kx_runner_steps(run) / (kx_clock_s() - t0);
        if (st != KX_RUN_COMPLETE) { fprintf(stderr, "bench_sim: %s\n", err); return 1; }
        kx_runner_destroy(run);
    }
    kx_bench_sort(phys, 5);
    kx_bench_sort(full, 5);
    printf("Bullet, dt %.4g s, %s, %d cycles with limb load, median of 5:\n", dt,
           m->solver.solver == KX_SOLVER_DANTZIG ? "Dantzig" :
           m->solver.solver == KX_SOLVER_LEMKE ? "Lemke" : "PGS", cycles);
    printf("  physics alone:              %8.0f steps/s = %6.0fx real time\n",
           phys[2], phys[2] * dt);
    printf("  with readout and reference: %8.0f steps/s = %6.0fx real time "
           "[target >= 100x]\n", full[2], full[2] * dt);
    free(s1);
    kx_session_free(&s);
    return 0;
}
