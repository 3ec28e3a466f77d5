/* Forward reference (issue 13): the tabulated M and V against the inverse
** reference's energies, energy conservation in an undamped free swing, and
** the inverse reference's actuator force replayed forward reproducing the
** commanded motion. */
#include "kx_test.h"
#include "kx_base.h"
#include "kx_gait_csv.h"
#include "kx_fwd.h"
#include "kx_ref.h"
#include "kx_assets.h"

#include <string.h>


static char err[512];

/* M and V against the inverse reference's kinetic and potential energy. */
static void table_vs_ref(const kx_model *m, const kx_fwd_table *t)
{
    double worst_T = 0, worst_V = 0;
    for (double th = -4 * KX_DEG; th < 89 * KX_DEG; th += 3.7 * KX_DEG) {
        kx_pose p;
        kx_ref_out o;
        double w = 1.3;
        CHECK(kx_ref_at_knee(m, th, w, 0, NULL, &p, &o, err, sizeof err) == 0);
        kx_fwd_coef c;
        CHECK(kx_fwd_eval(t, th, &c) == 0);
        double eT = fabs(0.5 * c.M * w * w - o.energy_kinetic) / o.energy_kinetic;
        double eV = fabs(c.V - o.energy_potential);
        if (eT > worst_T) worst_T = eT;
        if (eV > worst_V) worst_V = eV;
        CHECK_NEAR(c.S1, p.q[KX_Q_S1], 1e-9);
    }
    printf("table vs inverse reference: kinetic %.2e relative, potential %.2e J\n",
           worst_T, worst_V);
    CHECK(worst_T < 1e-8);
    CHECK(worst_V < 1e-9);
}

/* Released at rest at 60 degrees, unforced, 10 s: energy stays. */
static void free_swing(const kx_fwd_table *t)
{
    double th = 15 * KX_DEG, w = 0, E0 = kx_fwd_energy(t, th, w), dEmax = 0;
    double thmin = th;
    for (int k = 0; k < 10000; k++) {
        int rc = kx_fwd_step(t, k * 1e-3, 1e-3, &th, &w, NULL, NULL, err, sizeof err);
        CHECK(rc == 0);
        if (rc) { fprintf(stderr, "%s\n", err); return; }
        double dE = fabs(kx_fwd_energy(t, th, w) - E0);
        if (dE > dEmax) dEmax = dE;
        if (th < thmin) thmin = th;
    }
    kx_fwd_coef c;
    CHECK(kx_fwd_eval(t, 0.0, &c) == 0);  /* the bottom: the largest kinetic energy */
    printf("free swing 10 s from 15 deg: lowest %.3f deg, energy drift %.3e J "
           "(swing energy %.3f J)\n", thmin / KX_DEG, dEmax, E0 - c.V);
    CHECK(thmin < -14.5 * KX_DEG);           /* through the bottom (0 deg) to the other side */
    CHECK(dEmax < 1e-9 * fabs(E0 - c.V) + 1e-12);
}

typedef struct replay {
    const kx_model *m;
    const kx_gait_curve *g;
    double T;
} replay;

static double knee_torque(double time) { return 4.0 * sin(2.0 * time) - 1.5; }

/* The inverse reference's force at the COMMANDED motion at time (open loop). */
static void replay_drive(void *ctx, double time, double theta, double theta_d,
                         double *tau, double *force)
{
    (void)theta; (void)theta_d;
    const replay *r = ctx;
    double th, thd, thdd;
    kx_gait_at_time(r->g, time, r->T, &th, &thd, &thdd);
    kx_ref_load ld = { knee_torque(time), 0, 0, 0 };
    kx_pose p;
    kx_ref_out o;
    if (kx_ref_at_knee_load(r->m, th, thd, thdd, NULL, &ld, &p, &o, err, sizeof err) != 0)
        o.actuator_force = NAN;
    *tau = ld.knee_torque;
    *force = o.actuator_force;
}

static void replay_motion(const kx_model *m, const kx_fwd_table *t,
                          const kx_gait_curve *g)
{
    replay r = { m, g, 2.8 };
    double th, w, thdd, maxe = 0, maxres = 0;
    kx_gait_at_time(g, 0, r.T, &th, &w, &thdd);
    double h = 1e-3;
    for (int k = 0; k < 2800; k++) {
        double time = k * h, tc, wc, ac;
        kx_gait_at_time(g, time, r.T, &tc, &wc, &ac);
        double e = fabs(th - tc);
        if (e > maxe) maxe = e;
        /* the equation at the commanded state with the inverse force */
        double tau, f, a;
        replay_drive(&r, time, tc, wc, &tau, &f);
        CHECK(kx_fwd_accel(t, tc, wc, tau, f, &a) == 0);
        if (fabs(a - ac) > maxres) maxres = fabs(a - ac);
        int rc = kx_fwd_step(t, time, h, &th, &w, replay_drive, &r, err, sizeof err);
        CHECK(rc == 0);
        if (rc) { fprintf(stderr, "%s\n", err); return; }
    }
    printf("inverse force replayed forward over a 2.8 s cycle: knee within %.3e deg, "
           "acceleration residual %.3e rad/s^2\n", maxe / KX_DEG, maxres);
    CHECK(maxe < 1e-4 * KX_DEG);
    CHECK(maxres < 1e-4);
}

int main(void)
{
    kx_model m, ml;
    static kx_gait_curve g;
    if (kx_assets_load_model(NULL, NULL, NULL, &m, err, sizeof err) != 0 ||
        kx_gait_builtin(kx_assets_dir(), NULL, &g, err, sizeof err) != 0) {
        fprintf(stderr, "setup: %s\n", err);
        return 1;
    }
    kx_patient pl = { 1.70, 72.0, 1 };
    CHECK(kx_assets_load_model(NULL, &pl, NULL, &ml, err, sizeof err) == 0);
    const kx_model *ms[2] = { &m, &ml };
    for (int i = 0; i < 2; i++) {
        kx_fwd_table t;
        int rc = kx_fwd_build(ms[i], 0.0, ms[i]->limits.knee_min - 15 * KX_DEG,
                              ms[i]->limits.knee_max,
                              0.1 * KX_DEG, &t, err, sizeof err);
        CHECK(rc == 0);
        if (rc) { fprintf(stderr, "%s\n", err); continue; }
        CHECK(kx_fwd_eval(&t, ms[i]->limits.knee_max + 1 * KX_DEG, &(kx_fwd_coef){0}) == -1);
        table_vs_ref(ms[i], &t);
        free_swing(&t);
        replay_motion(ms[i], &t, &g);
        kx_fwd_free(&t);
    }
    kx_model_free(&m);
    kx_model_free(&ml);
    return TEST_DONE();
}
