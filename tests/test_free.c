/* Control `free` (issue 13): Bullet with the prismatic joint unactuated
** against the forward reference (kx_fwd), the free swing: released
** at rest at 60 degrees flexion, limb load, the passive model (Riener &
** Edrich 1999) with damping 2 N m s/rad, 10 s: knee within 0.05 degrees;
** and again with a drive's rotor (issue 13) geared to the slide in Bullet
** against the reference with m_r (dS1/dtheta)^2 in M. */
#include "kx_test.h"
#include "kx_base.h"
#include "kx_fwd.h"
#include "kx_kin.h"
#include "kx_patient.h"
#include "kx_sim.h"
#include "kx_assets.h"

#include <string.h>


static char err[512];
static kx_patient_spec pat;

static void passive_drive(void *ctx, double time, double theta, double theta_d,
                          double *tau, double *force)
{
    (void)ctx; (void)time;
    *tau = kx_patient_passive(&pat, 1.0, theta, theta_d);
    *force = 0.0;
}

/* The swing in Bullet against the reference; the model's drive decides the
** rotor (kx_model_set_drive before).  Returns the reference's lowest knee. */
static double swing(kx_model *m, int rotor)
{
    kx_fwd_table t;
    CHECK(kx_fwd_build(m, 0.0, m->limits.knee_min - 10 * KX_DEG, m->limits.knee_max,
                       0.1 * KX_DEG, &t, err, sizeof err) == 0);
    kx_pose rest;
    CHECK(kx_kin_solve_knee(m, 60 * KX_DEG, NULL, &rest, err, sizeof err) == 0);
    /* Bullet's state holds the rates at t0 - dt/2: those of the released
    ** motion, theta'(-dt/2) = theta'(0) - theta''(0) dt/2, from the forward
    ** equation (rates 0 there would be a first-order start error). */
    double a0, dt = m->solver.dt;
    CHECK(kx_fwd_accel(&t, 60 * KX_DEG, 0.0, kx_patient_passive(&pat, 1.0, 60 * KX_DEG, 0.0),
                       0.0, &a0) == 0);
    kx_pose half = rest;
    CHECK(kx_kin_rates_knee(m, &half, -0.5 * a0 * dt, 0.0, err, sizeof err) == 0);
    kx_sim *s = NULL;
    CHECK(kx_sim_create(m, 0.0, &rest, &half, &s, err, sizeof err) == 0);
    if (!s) { fprintf(stderr, "%s\n", err); return NAN; }
    kx_sim_set_free(s, 1);

    double th = 60 * KX_DEG, w = 0, maxe = 0, maxf = 0, maxm = 0, maxr = 0;
    double thmin = th, vprev = -1.5 * a0 * dt;   /* theta'(-3dt/2) */
    int sub = 10, nsteps = (int)(10.0 / dt + 0.5);
    for (int n = 0; n <= nsteps; n++) {
        double tb, vhalf;
        kx_sim_knee_now(s, &tb, &vhalf);
        /* the rate at t_n extrapolated from the half steps (as the runner) */
        double vnow = 1.5 * vhalf - 0.5 * vprev;
        vprev = vhalf;
        kx_sim_set_knee_torque(s, kx_patient_passive(&pat, 1.0, tb, vnow));
        kx_sim_out o;
        CHECK(kx_sim_step(s, 0.0, 0.0, &o, err, sizeof err) == 0);
        double e = fabs(o.knee - th);
        if (e > maxe) maxe = e;
        /* with the rotor the net force on the linkage is its inertial force */
        double fr = fabs(o.actuator_force + o.rotor_force);
        if (fr > maxf) maxf = fr;
        if (fabs(o.motor_force) > maxm) maxm = fabs(o.motor_force);
        if (fabs(o.rotor_force) > maxr) maxr = fabs(o.rotor_force);
        if (th < thmin) thmin = th;
        for (int k = 0; k < sub; k++)
            CHECK(kx_fwd_step(&t, n * dt + k * dt / sub, dt / sub, &th, &w,
                              passive_drive, NULL, err, sizeof err) == 0);
    }
    printf("free swing from 60 deg, 10 s%s: reference lowest %.3f deg, end %.3f deg; "
           "Bullet within %.4f deg; actuator force max %.3g N (rotor's inertial force "
           "max %.3g N)\n", rotor ? " with a rotor" : "", thmin / KX_DEG, th / KX_DEG, maxe / KX_DEG,
           maxf, maxr);
    CHECK(maxe < 0.05 * KX_DEG);
    CHECK(maxf < 1e-6 && maxm == 0.0);
    if (rotor) CHECK(maxr > 10.0); else CHECK(maxr == 0.0);
    CHECK(thmin < 0.0 && thmin > -5 * KX_DEG);     /* the issue: swings to about -2.5 */
    CHECK(fabs(th - 9 * KX_DEG) < 1.5 * KX_DEG);      /* and settles near 9 */
    kx_sim_destroy(s);
    kx_fwd_free(&t);
    return thmin;
}

int main(void)
{
    kx_model m;
    kx_patient pl = { 1.70, 72.0, 1 };
    if (kx_assets_load_model(NULL, &pl, NULL, &m, err, sizeof err) != 0) {
        fprintf(stderr, "setup: %s\n", err);
        return 1;
    }
    memset(&pat, 0, sizeof pat);
    pat.passive_model = KX_PASSIVE_RIENER1999;
    pat.damping = 2.0;
    pat.v0[KX_PAT_SCALE] = 1.0;
    double lo_ideal = swing(&m, 0);
    /* issue 13: a back-drivable drive's rotor, J (2 pi i / p)^2 = 256 kg at
    ** the slide, on the slide's degree of freedom only (no friction here:
    ** the rotor alone), against the reference with m_r dS1^2 in M */
    kx_drive_param d;
    memset(&d, 0, sizeof d);
    strcpy(d.name, "rotor");
    d.kt = 0.0271; d.r25 = 1.27; d.rotor_j = 8.91e-7; d.v_supply = 48;
    d.i_peak = 10; d.i_cont = 4; d.t_peak = 1; d.ratio = 5.4; d.eta_gear = 0.85;
    d.lead = 0.002; d.eta_screw = 0.9; d.eta_screw_back = 0.8;
    d.r_wh = 1.07; d.r_ha = 1.94; d.c_w = 16.3; d.c_h = 512; d.t_amb = 25; d.t_w_max = 115;
    kx_model_set_drive(&m, &d);
    CHECK_NEAR(m.rotor_mass, 256.43, 0.01);
    double lo_rotor = swing(&m, 1);
    /* the rotor's inertia changes the swing (it overshoots further: -2.82 deg) */
    CHECK(fabs(lo_rotor - lo_ideal) > 0.05 * KX_DEG);
    kx_model_free(&m);
    return TEST_DONE();
}
