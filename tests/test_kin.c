/* Kinematics: the paper's check values, the assembly branch, rates against
** finite differences, stroke-driven solving, patient scaling, refusals,
** the closed form along a motion (kx_kin_track_knee). */
#include "kx_test.h"
#include "kx_base.h"
#include "kx_kin.h"
#include "kx_assets.h"

#include <string.h>


static void check_assembly(const kx_model *m)
{
    kx_pose p;
    char err[256];
    CHECK(kx_kin_solve_knee(m, 0.0, NULL, &p, err, sizeof err) == 0);
    static const struct { int k; double x, y; } want[] = {
        { KX_PT_A, 39.15, 1.52 }, { KX_PT_C, -63.75, -2.47 },
        { KX_PT_D, -112.76, -391.40 }, { KX_PT_F, -43.27, -334.20 },
        { KX_PT_G, 7.16, -390.74 }, { KX_PT_I, 0.0, -669.87 },
    };
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        CHECK_NEAR(p.pt[want[i].k][0] * 1e3, want[i].x, 0.006);
        CHECK_NEAR(p.pt[want[i].k][1] * 1e3, want[i].y, 0.006);
    }
    CHECK_NEAR(p.q[KX_Q_PHI7], -90.0 * KX_DEG, 1e-12);
    CHECK(kx_kin_residual(m, p.q) < 1e-12);
}

static void check_values(const kx_model *m)
{
    static const double th[] = { 0, 30, 65 }, s1[] = { 61.46, 55.54, 48.53 };
    char err[256];
    for (int i = 0; i < 3; i++) {
        kx_pose p;
        CHECK(kx_kin_solve_knee(m, th[i] * KX_DEG, NULL, &p, err, sizeof err) == 0);
        CHECK_NEAR(p.q[KX_Q_S1] * 1e3, s1[i], 0.01);
        CHECK_NEAR(p.knee, th[i] * KX_DEG, 1e-12);
    }
    /* Over the device range the stroke stays within 44.7-62.3 mm and the
    ** transmission angles above 38 degrees over [-10, 90]. */
    double smin = 1, smax = 0, trmin = 10;
    kx_pose p;
    const double *g = NULL;
    double prev[KX_NQ];
    for (double t = -10; t <= 90.0001; t += 0.25) {
        int rc = kx_kin_solve_knee(m, t * KX_DEG, g, &p, err, sizeof err);
        CHECK(rc == 0);
        if (rc) { fprintf(stderr, "%s\n", err); break; }
        memcpy(prev, p.q, sizeof prev);
        g = prev;
        for (int k = 0; k < KX_NTR; k++) if (p.transmission[k] < trmin) trmin = p.transmission[k];
        if (t >= -5) {
            if (p.q[KX_Q_S1] < smin) smin = p.q[KX_Q_S1];
            if (p.q[KX_Q_S1] > smax) smax = p.q[KX_Q_S1];
        }
    }
    CHECK(smin >= 44.6e-3 && smin <= 44.8e-3);
    CHECK(smax >= 62.2e-3 && smax <= 62.4e-3);
    CHECK(trmin > 38.0 * KX_DEG);
}

static void check_rates(const kx_model *m)
{
    char err[256];
    double h = 1e-5;
    for (double t = 0; t <= 80; t += 20) {
        kx_pose p, pp, pm;
        double th = t * KX_DEG, thd = 2.1, thdd = -7.3;
        CHECK(kx_kin_solve_knee(m, th, NULL, &p, err, sizeof err) == 0);
        CHECK(kx_kin_rates_knee(m, &p, thd, thdd, err, sizeof err) == 0);
        /* q(t +- h) along theta(t) = th + thd t + thdd t^2 / 2 */
        double thp = th + thd * h + 0.5 * thdd * h * h;
        double thm = th - thd * h + 0.5 * thdd * h * h;
        CHECK(kx_kin_solve_knee(m, thp, p.q, &pp, err, sizeof err) == 0);
        CHECK(kx_kin_solve_knee(m, thm, p.q, &pm, err, sizeof err) == 0);
        for (int j = 0; j < KX_NQ; j++) {
            double fd = (pp.q[j] - pm.q[j]) / (2 * h);
            double fdd = (pp.q[j] - 2 * p.q[j] + pm.q[j]) / (h * h);
            CHECK_NEAR(p.qd[j], fd, 1e-7 * (1 + fabs(fd)));
            CHECK_NEAR(p.qdd[j], fdd, 2e-3 * (1 + fabs(fdd)));
        }
        CHECK_NEAR(p.knee_vel, thd, 1e-12);
        CHECK_NEAR(p.knee_acc, thdd, 1e-12);
        /* Element-frame velocities against differences of the points. */
        kx_frame_state f, fp, fm;
        for (int b = 1; b < KX_NBODY; b++) {
            kx_kin_frame(m, &p, b, &f);
            kx_kin_frame(m, &pp, b, &fp);
            kx_kin_frame(m, &pm, b, &fm);
            for (int k = 0; k < 2; k++) {
                CHECK_NEAR(f.v[k], (fp.p[k] - fm.p[k]) / (2 * h), 1e-7);
                CHECK_NEAR(f.a[k], (fp.p[k] - 2 * f.p[k] + fm.p[k]) / (h * h), 2e-3);
            }
        }
        /* Stroke-driven rates agree with knee-driven ones. */
        kx_pose ps = p;
        CHECK(kx_kin_rates_stroke(m, &ps, p.qd[KX_Q_S1], p.qdd[KX_Q_S1], err, sizeof err) == 0);
        for (int j = 0; j < KX_NQ; j++) {
            CHECK_NEAR(ps.qd[j], p.qd[j], 1e-9);
            CHECK_NEAR(ps.qdd[j], p.qdd[j], 1e-6);
        }
    }
}

static void check_stroke(const kx_model *m)
{
    char err[256];
    kx_pose p, ps;
    CHECK(kx_kin_solve_knee(m, 42 * KX_DEG, NULL, &p, err, sizeof err) == 0);
    CHECK(kx_kin_solve_stroke(m, p.q[KX_Q_S1], NULL, &ps, err, sizeof err) == 0);
    CHECK_NEAR(ps.knee, 42 * KX_DEG, 1e-9);
    /* Outside the stroke limits: refused with a message naming them. */
    CHECK(kx_kin_solve_stroke(m, 0.005, NULL, &ps, err, sizeof err) == -1);
    CHECK(strstr(err, "outside") != NULL);
    CHECK(kx_kin_solve_stroke(m, NAN, NULL, &ps, err, sizeof err) == -1);
}

static void check_refusals(const kx_model *m)
{
    char err[256];
    kx_pose p;
    CHECK(kx_kin_solve_knee(m, NAN, NULL, &p, err, sizeof err) == -1);
    /* Far past the range: the loop cannot close or a transmission angle
    ** collapses; either way a clear refusal. */
    CHECK(kx_kin_solve_knee(m, 150 * KX_DEG, NULL, &p, err, sizeof err) == -1);
    CHECK(strlen(err) > 10);
    /* A narrowed stroke makes a reachable knee angle out of reach. */
    kx_model n = *m;
    n.limits.stroke_min = 0.050;
    CHECK(kx_kin_solve_knee(&n, 0.0, NULL, &p, err, sizeof err) == 0);
    CHECK(kx_kin_solve_knee(&n, 80 * KX_DEG, NULL, &p, err, sizeof err) == -1);
    CHECK(strstr(err, "stroke") != NULL);
    /* A transmission angle under 20 degrees is refused: find where G's
    ** angle drops below it by walking past 90. */
    int refused_tr = 0;
    for (double t = 90; t < 180 && !refused_tr; t += 1) {
        if (kx_kin_solve_knee(m, t * KX_DEG, NULL, &p, err, sizeof err) != 0 &&
            strstr(err, "transmission")) refused_tr = 1;
    }
    CHECK(refused_tr);
}

/* kx_kin_track_knee: the pose of kx_kin_solve_knee from the same guess (to
** the last bits) along a walk over the range and past it, with the same
** refusals, from near and from far guesses. */
static void check_track(const kx_model *m)
{
    char e1[256], e2[256];
    kx_pose a, b, prev;
    CHECK(kx_kin_solve_knee(m, -5 * KX_DEG, NULL, &prev, e1, sizeof e1) == 0);
    int n_ok = 0, n_refused = 0;
    double dq = 0, dpt = 0, dtr = 0;
    for (double t = -5; t <= 150; t += 0.4) {
        int r1 = kx_kin_solve_knee(m, t * KX_DEG, prev.q, &a, e1, sizeof e1);
        int r2 = kx_kin_track_knee(m, t * KX_DEG, prev.q, &b, e2, sizeof e2);
        CHECK(r1 == r2);
        if (r1 != 0 || r2 != 0) {
            n_refused++;
            if (r1 != 0 && r2 != 0) CHECK(strcmp(e1, e2) == 0);
            continue;
        }
        n_ok++;
        for (int j = 0; j < KX_NQ; j++) dq = fmax(dq, fabs(kx_wrap_angle(a.q[j] - b.q[j])));
        for (int k = 0; k < KX_NPOINT; k++)
            dpt = fmax(dpt, hypot(a.pt[k][0] - b.pt[k][0], a.pt[k][1] - b.pt[k][1]));
        for (int k = 0; k < KX_NTR; k++) dtr = fmax(dtr, fabs(a.transmission[k] - b.transmission[k]));
        CHECK(kx_kin_residual(m, b.q) < 1e-13);
        CHECK_NEAR(b.knee, t * KX_DEG, 1e-12);
        prev = a;
    }
    CHECK(n_ok > 200 && n_refused > 0);   /* the range and a refusal past it */
    CHECK(dq < 1e-12);
    CHECK(dpt < 1e-12);
    CHECK(dtr < 1e-9);
    /* a far guess (the straight knee's pose for 100 degrees) */
    kx_pose z;
    CHECK(kx_kin_solve_knee(m, 0.0, NULL, &z, e1, sizeof e1) == 0);
    CHECK(kx_kin_solve_knee(m, 100 * KX_DEG, z.q, &a, e1, sizeof e1) == 0);
    CHECK(kx_kin_track_knee(m, 100 * KX_DEG, z.q, &b, e2, sizeof e2) == 0);
    for (int j = 0; j < KX_NQ; j++) CHECK(fabs(kx_wrap_angle(a.q[j] - b.q[j])) < 1e-12);
    /* the guess may be the output's q */
    b = z;
    CHECK(kx_kin_track_knee(m, 1 * KX_DEG, b.q, &b, e2, sizeof e2) == 0);
    CHECK(kx_kin_solve_knee(m, 1 * KX_DEG, z.q, &a, e1, sizeof e1) == 0);
    CHECK(fabs(a.q[KX_Q_S1] - b.q[KX_Q_S1]) < 1e-15);
    CHECK(kx_kin_track_knee(m, NAN, z.q, &b, e2, sizeof e2) == -1);
}

static void check_scaling(void)
{
    kx_model m;
    char err[512];
    kx_patient tall = { 1.90, 90.0, 0 };
    CHECK(kx_assets_load_model(NULL, &tall, NULL, &m, err, sizeof err) == 0);
    double d = 245.0 * (1.90 - 1.70);
    CHECK_NEAR(m.geom.E[1] * 1e3, -385.74 - d, 1e-9);
    CHECK_NEAR(m.geom.H[1] * 1e3, -419.87 - d, 1e-9);
    CHECK_NEAR(m.geom.CD * 1e3, 392.0 + d, 1e-9);
    CHECK_NEAR(m.geom.O[1] * 1e3, -257.91, 1e-9);
    kx_pose p;
    CHECK(kx_kin_solve_knee(&m, 30 * KX_DEG, NULL, &p, err, sizeof err) == 0);
    CHECK(kx_kin_residual(&m, p.q) < 1e-12);
    kx_model_free(&m);
}

int main(void)
{
    kx_model m;
    char err[512];
    if (kx_assets_load_model(NULL, NULL, NULL, &m, err, sizeof err) != 0) {
        fprintf(stderr, "model: %s\n", err);
        return 1;
    }
    CHECK_NEAR(m.alpha / KX_DEG, 129.096, 0.001);
    check_assembly(&m);
    check_values(&m);
    check_rates(&m);
    check_stroke(&m);
    check_refusals(&m);
    check_track(&m);
    check_scaling();
    CHECK_NEAR(kx_wrap_angle(3 * KX_PI), KX_PI, 1e-12);
    CHECK_NEAR(kx_wrap_angle(-KX_PI), KX_PI, 1e-12);
    kx_model_free(&m);
    return TEST_DONE();
}
