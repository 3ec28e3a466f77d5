/*
** bench_sweep — what each Bullet setting costs and buys, on the paper's case
** with the limb load (one steady 2.8 s cycle): Bullet-vs-reference error
** (worst of force, B_x, B_y, I_x, I_y, % of range), loop violation, MLCP
** fallbacks and steps per second with readout.  The README's sweep table.
*/
#include "kx_clock.h"
#include "kx_model_file.h"
#include "kx_runner.h"
#include "kx_session.h"
#include "kx_assets.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

static int nosample(void *ud, const kx_run_sample *s, char *e, size_t n)
{
    (void)ud; (void)s; (void)e; (void)n;
    return 0;
}

typedef struct setting {
    const char *label;
    double dt, erp, cfm;
    int solver, layout, iterations;
} setting;

int main(void)
{
    static const setting S[] = {
        { "default: chains, Dantzig, dt 2.5 ms, ERP 1, cfm 1e-12", 0.0025, 1.0, 1e-12, KX_SOLVER_DANTZIG, KX_LAYOUT_CHAINS, 50 },
        { "dt 1 ms", 0.001, 1.0, 1e-12, KX_SOLVER_DANTZIG, KX_LAYOUT_CHAINS, 50 },
        { "dt 5 ms", 0.005, 1.0, 1e-12, KX_SOLVER_DANTZIG, KX_LAYOUT_CHAINS, 50 },
        { "ERP 0.2", 0.0025, 0.2, 1e-12, KX_SOLVER_DANTZIG, KX_LAYOUT_CHAINS, 50 },
        { "ERP 0.2, dt 1 ms", 0.001, 0.2, 1e-12, KX_SOLVER_DANTZIG, KX_LAYOUT_CHAINS, 50 },
        { "Lemke", 0.0025, 1.0, 1e-12, KX_SOLVER_LEMKE, KX_LAYOUT_CHAINS, 50 },
        { "cfm 1e-9", 0.0025, 1.0, 1e-9, KX_SOLVER_DANTZIG, KX_LAYOUT_CHAINS, 50 },
        { "cfm 1e-6", 0.0025, 1.0, 1e-6, KX_SOLVER_DANTZIG, KX_LAYOUT_CHAINS, 50 },
        { "cfm 0", 0.0025, 1.0, 0.0, KX_SOLVER_DANTZIG, KX_LAYOUT_CHAINS, 50 },
        { "chains, PGS 50 iterations", 0.0025, 1.0, 1e-12, KX_SOLVER_PGS, KX_LAYOUT_CHAINS, 50 },
        { "one multibody, PGS 10 iterations", 0.0025, 1.0, 1e-12, KX_SOLVER_PGS, KX_LAYOUT_SINGLE, 10 },
        { "one multibody, PGS 100 iterations", 0.0025, 1.0, 1e-12, KX_SOLVER_PGS, KX_LAYOUT_SINGLE, 100 },
        { "one multibody, PGS 1000 iterations", 0.0025, 1.0, 1e-12, KX_SOLVER_PGS, KX_LAYOUT_SINGLE, 1000 },
        { "one multibody, Dantzig", 0.0025, 1.0, 1e-12, KX_SOLVER_DANTZIG, KX_LAYOUT_SINGLE, 50 },
    };
    const char *yaml =
        "session: sweep\nsteady: true\n"
        "patient: {height_m: 1.70, mass_kg: 72, limb_load: true}\n"
        "device: {max_force_N: 2500}\n"
        "phases:\n  - {name: cycle, cycles: 1, cycle_s: 2.8}\n"
        "output: {log_rate_hz: 200}\n";
    printf("| setting | worst error vs reference, %% of range | loop violation, mm | MLCP fallbacks | steps/s with readout |\n");
    printf("|---|---|---|---|---|\n");
    for (size_t i = 0; i < sizeof S / sizeof S[0]; i++) {
        kx_session s;
        char err[1024];
        if (kx_session_begin(NULL, yaml, strlen(yaml), "sweep", &s, err, sizeof err) != 0) {
            fprintf(stderr, "bench_sweep: %s\n", err);
            return 1;
        }
        s.spec.solver.dt = S[i].dt;
        s.spec.solver.erp = S[i].erp;
        s.spec.solver.cfm = S[i].cfm;
        s.spec.solver.solver = S[i].solver;
        s.spec.solver.layout = S[i].layout;
        s.spec.solver.iterations = S[i].iterations;
        if (kx_session_prepare(&s, err, sizeof err) != 0) {
            fprintf(stderr, "bench_sweep: %s\n", err);
            return 1;
        }
        kx_run_sink sink = { nosample, NULL, NULL, NULL };
        kx_runner *r;
        double rate = S[i].dt > 0.004 ? 200 : 200;
        if (kx_runner_create(&s.model, &s.script, &s.curve, s.motion, rate, &sink, &r,
                             err, sizeof err) != 0) {
            printf("| %s | %s | | | |\n", S[i].label, err);
            kx_session_free(&s);
            continue;
        }
        double t0 = kx_clock_s();
        int st = kx_runner_advance(r, INFINITY, err, sizeof err);
        double sps = kx_runner_steps(r) / (kx_clock_s() - t0);
        const kx_run_summary *u = kx_runner_total(r);
        double worst = 0;
        for (int j = 0; j < KX_NVAL; j++) if (u->val_err_pct[j] > worst) worst = u->val_err_pct[j];
        if (st == KX_RUN_FAILED)
            printf("| %s | failed: %s | | %d | |\n", S[i].label, err, kx_runner_fallbacks(r));
        else
            printf("| %s | %.2g%s | %.2g | %d | %.0f |\n", S[i].label, worst,
                   st == KX_RUN_STOPPED ? " (safety stop)" : "", u->max_loop_err * 1e3,
                   kx_runner_fallbacks(r), sps);
        fflush(stdout);
        kx_runner_destroy(r);
        kx_session_free(&s);
    }
    return 0;
}
