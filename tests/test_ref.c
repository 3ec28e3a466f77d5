/* Reference inverse dynamics: power balance, static hold against virtual
** work, constraint rank, global balance and sign conventions. */
#include "kx_test.h"
#include "kx_base.h"
#include "kx_gait_csv.h"
#include "kx_ref.h"
#include "kx_assets.h"

#include <string.h>


/* Potential energy of the mechanism at a pose (J). */
static double potential(const kx_model *m, const kx_pose *p)
{
    double V = 0;
    for (int i = 1; i < KX_NBODY; i++) {
        kx_frame_state f;
        kx_kin_frame(m, p, i, &f);
        const double *c = m->body[i].com;
        double y = f.p[1] + sin(f.ang) * c[0] + cos(f.ang) * c[1];
        V += m->body[i].mass * m->gravity * y;
    }
    return V;
}

static void check_cycle(const kx_model *m, const kx_gait_curve *g)
{
    char err[256];
    double T = 2.8, maxp = 0, maxerr = 0;
    kx_pose p;
    kx_ref_out o;
    double prev[KX_NQ];
    const double *gp = NULL;
    for (int k = 0; k <= 2800; k++) {
        double t = k * 1e-3, th, thd, thdd;
        kx_gait_at_time(g, t, T, &th, &thd, &thdd);
        int rc = kx_ref_at_knee(m, th, thd, thdd, gp, &p, &o, err, sizeof err);
        CHECK(rc == 0);
        if (rc) { fprintf(stderr, "%s\n", err); return; }
        memcpy(prev, p.q, sizeof prev);
        gp = prev;
        if (fabs(o.power_dTV) > maxp) maxp = fabs(o.power_dTV);
        double e = fabs(o.actuator_power - o.power_dTV);
        if (e > maxerr) maxerr = e;
        /* Whole mechanism: ground forces = sum m a - sum m g. */
        double sum[2] = { 0, 0 };
        static const int ground[] = { KX_J_O, KX_J_B, KX_J_E, KX_J_H };
        for (int j = 0; j < 4; j++) {
            sum[0] += o.joint[ground[j]][0];
            sum[1] += o.joint[ground[j]][1];
        }
        double ma[2] = { 0, 0 };
        for (int i = 1; i < KX_NBODY; i++) {
            kx_frame_state f;
            kx_kin_frame(m, &p, i, &f);
            const double *c = m->body[i].com;
            double cs = cos(f.ang), sn = sin(f.ang);
            double r[2] = { cs * c[0] - sn * c[1], sn * c[0] + cs * c[1] };
            double a[2] = { f.a[0] - f.dw * r[1] - f.w * f.w * r[0],
                            f.a[1] + f.dw * r[0] - f.w * f.w * r[1] };
            ma[0] += m->body[i].mass * a[0];
            ma[1] += m->body[i].mass * (a[1] + m->gravity);
        }
        CHECK_NEAR(sum[0], ma[0], 1e-9 * (1 + fabs(ma[0])));
        CHECK_NEAR(sum[1], ma[1], 1e-9 * (1 + fabs(ma[1])));
    }
    printf("power balance: max |F dS1/dt - d(T+V)/dt| = %.3g W of %.3g W\n", maxerr, maxp);
    /* The same balance against an independent derivative: T + V from the
    ** poses at t +- h (velocities only, no accelerations), differenced in
    ** time, against the actuator's power from the solve at t. */
    double maxfd = 0;
    for (int k = 1; k < 28; k++) {
        double t = k * 0.1, h = 1e-5, E[2];
        for (int side = 0; side < 2; side++) {
            double ts = t + (side ? h : -h), th, thd, thdd;
            kx_gait_at_time(g, ts, T, &th, &thd, &thdd);
            CHECK(kx_ref_at_knee(m, th, thd, thdd, NULL, &p, &o, err, sizeof err) == 0);
            E[side] = o.energy_kinetic + o.energy_potential;
        }
        double th, thd, thdd;
        kx_gait_at_time(g, t, T, &th, &thd, &thdd);
        CHECK(kx_ref_at_knee(m, th, thd, thdd, NULL, &p, &o, err, sizeof err) == 0);
        double fd = (E[1] - E[0]) / (2 * h);
        if (fabs(fd - o.actuator_power) > maxfd) maxfd = fabs(fd - o.actuator_power);
    }
    printf("power balance against d(T+V)/dt by central differences: max error %.3g W of %.3g W\n",
           maxfd, maxp);
    CHECK(maxfd <= 1e-6 * maxp + 1e-9);
    CHECK(maxp > 0.01);
    CHECK(maxerr <= 1e-6 * maxp);
}

static void check_static(const kx_model *m)
{
    char err[256];
    for (double t = -5; t <= 90; t += 19) {
        kx_pose p, pp, pm;
        kx_ref_out o;
        CHECK(kx_ref_at_knee(m, t * KX_DEG, 0, 0, NULL, &p, &o, err, sizeof err) == 0);
        double s = p.q[KX_Q_S1], h = 1e-6;
        CHECK(kx_kin_solve_stroke(m, s + h, p.q, &pp, err, sizeof err) == 0);
        CHECK(kx_kin_solve_stroke(m, s - h, p.q, &pm, err, sizeof err) == 0);
        double dVds = (potential(m, &pp) - potential(m, &pm)) / (2 * h);
        /* Virtual work at rest: F dS1 = dV. */
        CHECK_NEAR(o.actuator_force, dVds, 1e-6 * (1 + fabs(dVds)));
        CHECK(fabs(o.power_dTV) < 1e-12);
        CHECK(kx_ref_constraint_rank(m, &p, 0, 1e-10) == 20);
        CHECK(kx_ref_constraint_rank(m, &p, 1, 1e-10) == 21);
    }
}

int main(void)
{
    kx_model m, ml;
    char err[512];
    static kx_gait_curve g;
    if (kx_assets_load_model(NULL, NULL, NULL, &m, err, sizeof err) != 0 ||
        kx_gait_builtin(kx_assets_dir(), NULL, &g, err, sizeof err) != 0) {
        fprintf(stderr, "setup: %s\n", err);
        return 1;
    }
    kx_patient pl = { 1.70, 72.0, 1 };
    CHECK(kx_assets_load_model(NULL, &pl, NULL, &ml, err, sizeof err) == 0);
    check_cycle(&m, &g);
    check_cycle(&ml, &g);
    check_static(&m);
    check_static(&ml);
    /* At rest at knee 45 degrees the limb's weight has a moment about H
    ** (at knee 0 it hangs through H and has none): it adds to the load. */
    kx_pose p;
    kx_ref_out a, b;
    CHECK(kx_ref_at_knee(&m, 45 * KX_DEG, 0, 0, NULL, &p, &a, err, sizeof err) == 0);
    CHECK(kx_ref_at_knee(&ml, 45 * KX_DEG, 0, 0, NULL, &p, &b, err, sizeof err) == 0);
    CHECK(fabs(b.actuator_force) > fabs(a.actuator_force) + 10.0);
    printf("static hold at knee 45 deg: %.3f N (exoskeleton), %.3f N (with limb)\n",
           a.actuator_force, b.actuator_force);
    kx_model_free(&m);
    kx_model_free(&ml);
    return TEST_DONE();
}
