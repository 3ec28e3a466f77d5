/* Bullet multibody simulation (physics/kx_sim.cpp) against the reference
** dynamics (physics/kx_ref.c): one steady 2.8 s cycle with and without the
** limb load, the 2 ms step, a static hold against virtual work, the force
** limit, loops over 100 cycles, MLCP fallbacks, refusals. */
#define _POSIX_C_SOURCE 200809L
#include "kx_test.h"
#include "kx_base.h"
#include "kx_sim.h"
#include "kx_ref.h"
#include "kx_assets.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

#define CYCLE_S 2.8

/* Stand-in knee law, smooth and periodic with exact derivatives:
** theta(t) = 35 deg - 30 deg cos(2 pi t / T) (5..65 degrees). */
static void knee_law(double t, double *th, double *thd, double *thdd)
{
    double w = 2.0 * KX_PI / CYCLE_S;
    *th = 35.0 * KX_DEG - 30.0 * KX_DEG * cos(w * t);
    *thd = 30.0 * KX_DEG * w * sin(w * t);
    *thdd = 30.0 * KX_DEG * w * w * cos(w * t);
}

/* Pose, rates and reference dynamics at t; guess may alias pose->q. */
static int ref_at(const kx_model *m, double t, const double *guess,
                  kx_pose *pose, kx_ref_out *ref)
{
    double th, thd, thdd, g[KX_NQ];
    char err[256];
    kx_ref_out dummy;
    knee_law(t, &th, &thd, &thdd);
    if (guess) memcpy(g, guess, sizeof g);
    if (kx_ref_at_knee(m, th, thd, thdd, guess ? g : NULL, pose,
                       ref ? ref : &dummy, err, sizeof err) != 0) {
        fprintf(stderr, "reference at t = %g s: %s\n", t, err);
        return -1;
    }
    return 0;
}

static double wall(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

enum { V_FORCE, V_BX, V_BY, V_IX, V_IY, NV };
static const char *const v_name[NV] = {"actuator", "B_x", "B_y", "I_x", "I_y"};

typedef struct cycle_result {
    double err_pct[NV];                /* max |sim - ref| / (max ref - min ref), % */
    double joint_pct[KX_NJOINT][2];    /* same for every joint's reaction */
    double loop_max;                   /* m */
    double knee_max;                   /* rad, |knee - knee_cmd| */
    double force_abs_max;              /* N */
    int saturated;                     /* samples at the force limit */
    double sat_force_dev;              /* max | |F| - limit | over saturated samples, N */
    int fallbacks;
    double steps_per_s;                /* sim + reference + kinematics */
    int ok;
} cycle_result;

/* One cycle from t0 = 0, pre-rolled by the model's preroll_steps. */
static void run_cycle(const kx_model *m, double force_limit, cycle_result *r)
{
    memset(r, 0, sizeof *r);
    double dt = m->solver.dt;
    int pre = m->solver.preroll_steps, n_cycle = (int)lround(CYCLE_S / dt);
    double ts = -pre * dt;
    kx_pose p, ph, pn;
    kx_ref_out ref;
    char err[256];
    if (ref_at(m, ts, NULL, &p, NULL) || ref_at(m, ts - 0.5 * dt, p.q, &ph, NULL))
        return;
    kx_sim *s;
    if (kx_sim_create(m, ts, &p, &ph, &s, err, sizeof err) != 0) {
        fprintf(stderr, "kx_sim_create: %s\n", err);
        return;
    }
    if (force_limit > 0) kx_sim_set_force_limit(s, force_limit);
    double lo[NV], hi[NV], jlo[KX_NJOINT][2], jhi[KX_NJOINT][2];
    double e[NV] = {0}, je[KX_NJOINT][2] = {{0}};
    for (int k = 0; k < NV; k++) { lo[k] = 1e300; hi[k] = -1e300; }
    for (int j = 0; j < KX_NJOINT; j++)
        for (int c = 0; c < 2; c++) { jlo[j][c] = 1e300; jhi[j][c] = -1e300; }
    double t_start = wall();
    for (int n = 0; n < pre + n_cycle; n++) {
        double tn = ts + n * dt;
        kx_sim_out o;
        if (ref_at(m, tn, p.q, &p, &ref) || ref_at(m, tn + dt, p.q, &pn, NULL))
            goto done;
        if (kx_sim_step(s, p.q[KX_Q_S1], (pn.q[KX_Q_S1] - p.q[KX_Q_S1]) / dt,
                        &o, err, sizeof err) != 0) {
            fprintf(stderr, "kx_sim_step: %s\n", err);
            goto done;
        }
        if (n < pre) continue;
        double sim[NV] = {o.actuator_force, o.reaction[KX_J_B][0],
                          o.reaction[KX_J_B][1], o.pt[KX_PT_I][0], o.pt[KX_PT_I][1]};
        double rv[NV] = {ref.actuator_force, ref.joint[KX_J_B][0], ref.joint[KX_J_B][1],
                         p.pt[KX_PT_I][0], p.pt[KX_PT_I][1]};
        for (int k = 0; k < NV; k++) {
            e[k] = fmax(e[k], fabs(sim[k] - rv[k]));
            lo[k] = fmin(lo[k], rv[k]);
            hi[k] = fmax(hi[k], rv[k]);
        }
        for (int j = 0; j < KX_NJOINT; j++)
            for (int c = 0; c < 2; c++) {
                je[j][c] = fmax(je[j][c], fabs(o.reaction[j][c] - ref.joint[j][c]));
                jlo[j][c] = fmin(jlo[j][c], ref.joint[j][c]);
                jhi[j][c] = fmax(jhi[j][c], ref.joint[j][c]);
            }
        r->loop_max = fmax(r->loop_max, o.loop_err_max);
        r->knee_max = fmax(r->knee_max, fabs(o.knee - p.knee));
        r->force_abs_max = fmax(r->force_abs_max, fabs(o.actuator_force));
        if (o.saturated) {
            r->saturated++;
            r->sat_force_dev = fmax(r->sat_force_dev,
                                    fabs(fabs(o.actuator_force) - force_limit));
        }
        r->fallbacks = o.fallbacks;
    }
    r->steps_per_s = (pre + n_cycle) / (wall() - t_start);
    for (int k = 0; k < NV; k++) r->err_pct[k] = 100.0 * e[k] / (hi[k] - lo[k]);
    for (int j = 0; j < KX_NJOINT; j++)
        for (int c = 0; c < 2; c++)
            r->joint_pct[j][c] = 100.0 * je[j][c] / (jhi[j][c] - jlo[j][c]);
    r->ok = 1;
done:
    kx_sim_destroy(s);
}

static void print_cycle(const char *what, const kx_model *m, const cycle_result *r)
{
    printf("%s (dt %g ms, %s, %s):", what, m->solver.dt * 1e3,
           m->solver.layout == KX_LAYOUT_CHAINS ? "chains" : "single",
           m->solver.solver == KX_SOLVER_DANTZIG ? "Dantzig"
           : m->solver.solver == KX_SOLVER_LEMKE ? "Lemke" : "PGS");
    for (int k = 0; k < NV; k++) printf(" %s %.2e %%", v_name[k], r->err_pct[k]);
    printf("; loop %.2e mm, knee %.2e deg, fallbacks %d, %.0f steps/s with reference\n",
           r->loop_max * 1e3, r->knee_max / KX_DEG, r->fallbacks, r->steps_per_s);
}

/* The validation: <= 0.1 % of range on the five quantities (and far less
** on every joint), loops <= 0.001 mm, knee <= 0.05 degrees, no fallback. */
static void check_validation(const kx_model *m, const char *what)
{
    cycle_result r;
    run_cycle(m, 0.0, &r);
    CHECK(r.ok);
    print_cycle(what, m, &r);
    for (int k = 0; k < NV; k++) CHECK(r.err_pct[k] <= 0.1);
    for (int j = 0; j < KX_NJOINT; j++)
        for (int c = 0; c < 2; c++) CHECK(r.joint_pct[j][c] <= 0.01);
    CHECK(r.loop_max <= 1e-6);
    CHECK(r.knee_max <= 0.05 * KX_DEG);
    CHECK(r.fallbacks == 0);
    CHECK(r.saturated == 0);
}

/* Static hold at knee 30 degrees: force against virtual work, F = g sum
** m_i dy_ci/dS1, and the thigh's reactions against the total weight. */
static void check_static_hold(const kx_model *m)
{
    char err[256];
    kx_pose p, dp;
    CHECK(kx_kin_solve_knee(m, 30.0 * KX_DEG, NULL, &p, err, sizeof err) == 0);
    dp = p;
    CHECK(kx_kin_rates_stroke(m, &dp, 1.0, 0.0, err, sizeof err) == 0);
    double f_vw = 0.0, weight = 0.0;
    for (int i = 1; i < KX_NBODY; i++) {
        kx_frame_state f;
        kx_kin_frame(m, &dp, i, &f);
        const double *c = m->body[i].com;
        double rx = cos(f.ang) * c[0] - sin(f.ang) * c[1];
        f_vw += m->gravity * m->body[i].mass * (f.v[1] + f.w * rx);
        weight += m->gravity * m->body[i].mass;
    }
    kx_pose rest;
    CHECK(kx_kin_solve_knee(m, 30.0 * KX_DEG, p.q, &rest, err, sizeof err) == 0);
    kx_sim *s;
    CHECK(kx_sim_create(m, 0.0, &rest, &rest, &s, err, sizeof err) == 0);
    if (!s) return;
    kx_sim_out o;
    double fdev = 0.0, kdev = 0.0, gdev = 0.0;
    int rc = 0;
    /* the caller's pre-roll: the first steps settle the closures' cfm sag */
    for (int n = 0; n < m->solver.preroll_steps; n++)
        rc |= kx_sim_step(s, rest.q[KX_Q_S1], 0.0, NULL, err, sizeof err);
    for (int n = 0; n < 1000; n++) {
        rc |= kx_sim_step(s, rest.q[KX_Q_S1], 0.0, &o, err, sizeof err);
        fdev = fmax(fdev, fabs(o.actuator_force - f_vw));
        kdev = fmax(kdev, fabs(o.knee - 30.0 * KX_DEG));
        double sx = 0, sy = 0;
        static const int ground[] = {KX_J_O, KX_J_B, KX_J_E, KX_J_H};
        for (int j = 0; j < 4; j++) {
            sx += o.reaction[ground[j]][0];
            sy += o.reaction[ground[j]][1];
        }
        gdev = fmax(gdev, fmax(fabs(sx), fabs(sy - weight)));
    }
    CHECK(rc == 0);
    printf("static hold at 30 deg: virtual work %.6f N, sim %.6f N (max dev %.2e N), "
           "knee drift %.2e deg, ground-force balance %.2e N\n",
           f_vw, o.actuator_force, fdev, kdev / KX_DEG, gdev);
    CHECK(fabs(f_vw) > 1e-3);                 /* the hold is not trivial */
    CHECK(fdev <= 1e-6 * fabs(f_vw) + 1e-9);
    CHECK(kdev <= 1e-6 * KX_DEG);
    CHECK(gdev <= 1e-6 * weight);
    kx_sim_destroy(s);
}

/* A low force limit: |F| never exceeds it, reaches it, and the knee lags. */
static void check_force_limit(const kx_model *m)
{
    cycle_result free_run, lim;
    run_cycle(m, 0.0, &free_run);
    CHECK(free_run.ok);
    double limit = 0.5 * free_run.force_abs_max;
    run_cycle(m, limit, &lim);
    CHECK(lim.ok);
    printf("force limit %.1f N (free run peaks at %.1f N): %d saturated samples, "
           "max |F| %.3f N, knee off by up to %.3f deg\n", limit,
           free_run.force_abs_max, lim.saturated, lim.force_abs_max, lim.knee_max / KX_DEG);
    CHECK(lim.saturated > 10);
    CHECK(lim.force_abs_max <= limit * (1.0 + 1e-9));
    CHECK(lim.sat_force_dev <= 1e-6 * limit);
    CHECK(lim.knee_max > 0.5 * KX_DEG);
}

/* 100 cycles with a tabulated stroke: the loops stay closed, no drift. */
static void check_long_run(const kx_model *m)
{
    double dt = m->solver.dt;
    int n_cycle = (int)lround(CYCLE_S / dt);
    double *s1 = malloc(sizeof(double) * (n_cycle + 1));
    CHECK(s1 != NULL);
    if (!s1) return;
    kx_pose p, ph;
    char err[256];
    for (int n = 0; n <= n_cycle; n++) {
        if (ref_at(m, n * dt, n ? p.q : NULL, &p, NULL)) { CHECK(0); free(s1); return; }
        s1[n] = p.q[KX_Q_S1];
    }
    if (ref_at(m, 0.0, NULL, &p, NULL) || ref_at(m, -0.5 * dt, p.q, &ph, NULL)) {
        CHECK(0);
        free(s1);
        return;
    }
    kx_sim *s;
    CHECK(kx_sim_create(m, 0.0, &p, &ph, &s, err, sizeof err) == 0);
    if (!s) { free(s1); return; }
    double loop = 0.0, knee_end = 0.0;
    kx_sim_out o;
    double t0 = wall();
    for (int c = 0; c < 100; c++)
        for (int n = 0; n < n_cycle; n++) {
            if (kx_sim_step(s, s1[n], (s1[n + 1] - s1[n]) / dt, &o, err, sizeof err)) {
                CHECK(0);
                goto out;
            }
            loop = fmax(loop, o.loop_err_max);
        }
    {
        double el = wall() - t0, th, thd, thdd;
        knee_law(-dt, &th, &thd, &thdd);   /* the last sample: t = 100 T - dt */
        knee_end = fabs(o.knee - th);
        printf("100 cycles: loop max %.2e mm, knee error at the end %.2e deg, "
               "%.0f steps/s with readout (%.0fx real time), fallbacks %d\n",
               loop * 1e3, knee_end / KX_DEG, 100.0 * n_cycle / el,
               100.0 * CYCLE_S / el, kx_sim_fallbacks(s));
        CHECK(loop <= 1e-6);
        CHECK(knee_end <= 0.05 * KX_DEG);
        CHECK(kx_sim_fallbacks(s) == 0);
        CHECK(fabs(kx_sim_time(s) - 100.0 * n_cycle * dt) < 1e-9);
        CHECK(kx_sim_steps(s) == 100L * n_cycle);
    }
out:
    kx_sim_destroy(s);
    free(s1);
}

/* Settings that would fail silently are made visible (MLCP fallback), and
** bad settings are refused. */
static void check_settings(const kx_model *m0)
{
    kx_model m = *m0;  /* shallow copy: read-only use */
    cycle_result r;
    char err[256] = "";
    kx_pose p;
    kx_sim *s = NULL;

    /* cfm 0: with Bullet's btMultiBodyPoint2Point (three rows per closure)
       the out-of-plane rows made the MLCP singular and every step fell back
       to PGS; kx_sim's closures have the two in-plane rows only, so the
       MLCP is regular and solves exactly without cfm */
    m.solver.cfm = 0.0;
    run_cycle(&m, 0.0, &r);
    print_cycle("cfm 0", &m, &r);
    CHECK(r.ok && r.err_pct[V_FORCE] <= 0.1 && r.fallbacks == 0);

    /* MLCP inside one multibody: the solver fails, and it shows */
    m = *m0;
    m.solver.layout = KX_LAYOUT_SINGLE;
    run_cycle(&m, 0.0, &r);
    print_cycle("one multibody, Dantzig (for the record)", &m, &r);
    CHECK(r.fallbacks > 0);

    m = *m0;
    m.solver.layout = KX_LAYOUT_SINGLE;
    m.solver.solver = KX_SOLVER_PGS;
    m.solver.iterations = 10;
    run_cycle(&m, 0.0, &r);
    print_cycle("one multibody, PGS 10 iterations (for the record)", &m, &r);

    m = *m0;
    m.solver.solver = KX_SOLVER_LEMKE;
    run_cycle(&m, 0.0, &r);
    print_cycle("Lemke", &m, &r);
    CHECK(r.ok && r.err_pct[V_FORCE] <= 0.1 && r.fallbacks == 0);

    CHECK(kx_kin_solve_knee(m0, 30.0 * KX_DEG, NULL, &p, err, sizeof err) == 0);
    m = *m0;
    m.solver.dt = 0.0;
    CHECK(kx_sim_create(&m, 0.0, &p, &p, &s, err, sizeof err) == -1 && s == NULL);
    CHECK(strstr(err, "time step") != NULL);
    m = *m0;
    m.body[4].mass = 0.0;
    CHECK(kx_sim_create(&m, 0.0, &p, &p, &s, err, sizeof err) == -1 && s == NULL);
    CHECK(strstr(err, "element 4") != NULL);
    m = *m0;
    m.solver.solver = 7;
    CHECK(kx_sim_create(&m, 0.0, &p, &p, &s, err, sizeof err) == -1);
    kx_pose bad = p;
    bad.q[KX_Q_S1] = NAN;
    CHECK(kx_sim_create(m0, 0.0, &bad, &p, &s, err, sizeof err) == -1);
    CHECK(kx_sim_create(m0, 0.0, &p, &p, &s, err, sizeof err) == 0 && s != NULL);
    if (s) {
        CHECK(kx_sim_step(s, NAN, 0.0, NULL, err, sizeof err) == -1);
        CHECK(strstr(err, "non-finite") != NULL);
        kx_sim_destroy(s);
    }
}

int main(void)
{
    char err[512];
    kx_model m, ml;
    kx_patient pat = {1.70, 72.0, 0}, patl = {1.70, 72.0, 1};
    if (kx_assets_load_model(NULL, &pat, NULL, &m, err, sizeof err) != 0 ||
        kx_assets_load_model(NULL, &patl, NULL, &ml, err, sizeof err) != 0) {
        fprintf(stderr, "model: %s\n", err);
        CHECK(0);
        return TEST_DONE();
    }
    check_validation(&m, "exoskeleton only");
    check_validation(&ml, "with limb load");
    {
        kx_model m2 = ml;
        m2.solver.dt = 2e-3;
        check_validation(&m2, "with limb load, 2 ms");
        m2 = m;
        m2.solver.dt = 2e-3;
        check_validation(&m2, "exoskeleton only, 2 ms");
    }
    check_static_hold(&m);
    check_static_hold(&ml);
    check_force_limit(&ml);
    check_long_run(&ml);
    check_settings(&m);
    kx_model_free(&m);
    kx_model_free(&ml);
    return TEST_DONE();
}
