/* test_drive — the drive model: force and current both ways, self-locking,
** R(T), thermal steady state, the I^2 t trip time, energy bookkeeping. */
#include "kx_drive.h"
#include "kx_base.h"
#include "kx_test.h"

#include <math.h>
#include <string.h>


static kx_drive_param ball(void)
{
    kx_drive_param d;
    memset(&d, 0, sizeof d);
    strcpy(d.name, "test");
    d.kt = 0.0281; d.r25 = 2.37; d.rotor_j = 5.54e-7; d.v_supply = 48;
    d.i_peak = 8; d.i_cont = 3; d.t_peak = 4;
    d.ratio = 4.8; d.eta_gear = 0.9; d.lead = 0.002; d.eta_screw = 0.9;
    d.eta_screw_back = 0.8; d.visc = 50; d.coulomb = 5;
    d.r_wh = 1.07; d.r_ha = 1.94; d.c_w = 16.3; d.c_h = 512;
    d.t_amb = 25; d.t_w_max = 115;
    return d;
}

int main(void)
{
    kx_drive_param d = ball();
    double g = 2 * KX_PI * 4.8 / 0.002;
    CHECK_NEAR(kx_drive_gain(&d), g, 1e-9);
    /* the figure: 5.5 g cm^2 at 2 mm without gearhead ~ 5.4 kg */
    kx_drive_param d1 = d;
    d1.ratio = 1; d1.rotor_j = 5.5e-7;
    CHECK_NEAR(kx_drive_rotor_mass(&d1), 5.43, 0.01);
    CHECK_NEAR(kx_drive_rotor_mass(&d), 5.54e-7 * g * g, 1e-9);

    /* driving: F = eta 2 pi i kt I / p */
    double eta = 0.81, etab = 0.72;
    CHECK_NEAR(kx_drive_thrust(&d, 2.0, 0.05), eta * g * 0.0281 * 2.0, 1e-9);
    CHECK_NEAR(kx_drive_current(&d, 300, 0.05), 300 / (eta * g * 0.0281), 1e-12);
    CHECK_NEAR(kx_drive_current(&d, -300, -0.05), -300 / (eta * g * 0.0281), 1e-12);
    CHECK_NEAR(kx_drive_current(&d, 300, 0.0), 300 / (eta * g * 0.0281), 1e-12);
    /* back-driven: F = 2 pi i kt I / (p eta_b) */
    CHECK_NEAR(kx_drive_current(&d, 300, -0.05), 300 * etab / (g * 0.0281), 1e-12);
    CHECK_NEAR(kx_drive_thrust(&d, 300 * etab / (g * 0.0281), -0.05), 300, 1e-9);
    /* standstill: a speed that is round-off of zero (either sign) is driving,
    ** so the branch does not flip with the noise (the holding current with the
    ** driving efficiency; the motoring limits) */
    double i0 = kx_drive_current(&d, 300, 0.0);
    CHECK_NEAR(kx_drive_current(&d, 300, -1e-12), i0, 1e-12);
    CHECK_NEAR(kx_drive_current(&d, 300, 1e-12), i0, 1e-12);
    CHECK_NEAR(kx_drive_current(&d, -300, 0.5 * KX_DRIVE_V_STANDSTILL), -i0, 1e-12);
    CHECK_NEAR(kx_drive_current(&d, 300, -2 * KX_DRIVE_V_STANDSTILL), 300 * etab / (g * 0.0281), 1e-12);
    CHECK_NEAR(kx_drive_thrust(&d, i0, -1e-12), 300, 1e-9);
    {
        kx_drive_state s0;
        kx_drive_init(&d, &s0);
        CHECK_NEAR(kx_drive_thrust_limit(&d, &s0, -1e-12, 1),
                   kx_drive_thrust_limit(&d, &s0, 0.0, 1), 1e-9);
        CHECK_NEAR(kx_drive_thrust_limit(&d, &s0, 1e-12, -1),
                   kx_drive_thrust_limit(&d, &s0, 0.0, -1), 1e-9);
    }
    /* round trips */
    for (double f = -500; f <= 500; f += 125)
        for (double v = -0.1; v <= 0.1; v += 0.05) {
            double i = kx_drive_current(&d, f, v);
            CHECK_NEAR(kx_drive_thrust(&d, i, v), f, 1e-9);
        }

    /* self-locking: eta_b <= 0; a load aiding the motion needs a current
    ** along the motion (the motor lowers the load), power drawn, loss > 0 */
    kx_drive_param sl = d;
    sl.eta_screw_back = -0.3;
    CHECK(kx_drive_self_locking(&sl));
    CHECK(!kx_drive_self_locking(&d));
    double isl = kx_drive_current(&sl, 300, -0.05);
    CHECK(isl < 0);                         /* along v */
    kx_drive_state st;
    kx_drive_out o;
    kx_drive_init(&sl, &st);
    kx_drive_step(&sl, &st, 300, -0.05, 0.001, &o);
    CHECK(o.p_el > 0);
    CHECK(o.p_gs > 0);
    CHECK_NEAR(o.p_gs, 300 * 0.05 * (1 + 0.9 * 0.3), 1e-9);
    kx_drive_param sl0 = d;
    sl0.eta_screw_back = 0;
    CHECK(isinf(kx_drive_thrust_limit(&sl0, &st, -0.05, 1)));

    /* R(T) */
    CHECK_NEAR(kx_drive_resistance(&d, 25), 2.37, 1e-12);
    CHECK_NEAR(kx_drive_resistance(&d, 125), 2.37 * 1.393, 1e-12);

    /* limits: current-limited at rest, voltage-limited at speed */
    kx_drive_init(&d, &st);
    CHECK_NEAR(kx_drive_thrust_limit(&d, &st, 0, 1), eta * g * 0.0281 * 8, 1e-9);
    double v_fast = 0.1;   /* w = 1508 rad/s: back-EMF 42.4 V */
    double iv = (48 - 0.0281 * g * v_fast) / 2.37;
    CHECK(iv < 8);
    CHECK_NEAR(kx_drive_thrust_limit(&d, &st, v_fast, 1), eta * g * 0.0281 * iv, 1e-9);
    CHECK_NEAR(kx_drive_thrust_limit(&d, &st, -v_fast, -1), eta * g * 0.0281 * iv, 1e-9);
    /* braking at speed: current-limited (the back-EMF helps) */
    CHECK_NEAR(kx_drive_thrust_limit(&d, &st, v_fast, -1), g * 0.0281 * 8 / etab, 1e-9);
    /* faster than the no-load speed: nothing */
    CHECK(kx_drive_thrust_limit(&d, &st, 0.2, 1) == 0.0);

    /* thermal steady state at a constant current against the analytic value */
    double I = 2.5;
    double thrust = kx_drive_thrust(&d, I, 0.0);
    kx_drive_init(&d, &st);
    for (long k = 0; k < 20000 * 100; k++) kx_drive_step(&d, &st, thrust, 0.0, 0.01, &o);
    double tss = kx_drive_steady_winding(&d, I);
    double a = 0.00393, rt = 1.07 + 1.94;
    /* T = Ta + I^2 R(T) Rt */
    CHECK_NEAR(tss, 25 + I * I * 2.37 * (1 + a * (tss - 25)) * rt, 1e-9);
    CHECK_NEAR(st.t_w, tss, 1e-3);
    CHECK_NEAR(st.t_h, 25 + I * I * kx_drive_resistance(&d, tss) * 1.94, 1e-3);
    CHECK(isinf(kx_drive_steady_winding(&d, 100)));

    /* I^2 t: constant 5 A from cold: trip after (8^2 - 3^2) 4 / (5^2 - 3^2) s */
    {
        double dt = 1e-4, t_trip = (64.0 - 9.0) * 4.0 / (25.0 - 9.0);
        kx_drive_init(&d, &st);
        double f5 = kx_drive_thrust(&d, 5.0, 0.0), t = 0;
        while (st.i2t <= kx_drive_i2t_limit(&d) && t < 100) {
            kx_drive_step(&d, &st, f5, 0.0, dt, &o);
            t += dt;
        }
        CHECK_NEAR(t, t_trip, 2 * dt);
        /* below the continuous rating it never trips */
        kx_drive_init(&d, &st);
        double f2 = kx_drive_thrust(&d, 2.9, 0.0);
        for (int k = 0; k < 100000; k++) kx_drive_step(&d, &st, f2, 0.0, 0.01, &o);
        CHECK(st.i2t == 0.0);
    }

    /* energy bookkeeping: P_el = P_cu + P_gs + F v in every quadrant */
    kx_drive_init(&d, &st);
    st.t_w = 60;
    for (double f = -400; f <= 400; f += 100)
        for (double v = -0.08; v <= 0.08; v += 0.04) {
            kx_drive_state s2 = st;
            kx_drive_step(&d, &s2, f, v, 0.001, &o);
            CHECK_NEAR(o.p_el, o.p_cu + o.p_gs + f * v, 1e-9);
            CHECK(o.p_gs >= -1e-12);
            CHECK_NEAR(o.p_cu, o.current * o.current * kx_drive_resistance(&d, 60), 1e-9);
            CHECK_NEAR(o.voltage, o.resistance * o.current + 0.0281 * g * v, 1e-9);
        }
    /* regenerating: braking a fast motion returns energy */
    kx_drive_step(&d, &st, -50, 0.08, 0.001, &o);
    CHECK(o.p_el < 0);

    /* friction: odd, viscous plus a saturated Coulomb term */
    CHECK_NEAR(kx_drive_friction(&d, 0.1), 50 * 0.1 + 5 * tanh(100), 1e-12);
    CHECK_NEAR(kx_drive_friction(&d, -0.1), -kx_drive_friction(&d, 0.1), 1e-12);
    CHECK(kx_drive_friction(&d, 0) == 0);
    return TEST_DONE();
}
