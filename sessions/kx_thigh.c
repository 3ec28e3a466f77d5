/*
** kx_thigh — the thigh's hip flexion over a session (see kx_thigh.h).
*/
#include "kx_thigh.h"
#include "kx_motion_sample.h"

#include <math.h>

static void curve_state(const kx_thigh *th, const kx_motion_sample *ms, double psi[3])
{
    double h, h1, h2;
    kx_gait_eval(th->hip, ms->u, &h, &h1, &h2);
    double g = h - th->h0, a = ms->a, nu = ms->nu;
    psi[0] = th->h0 + a * g;
    psi[1] = ms->a_d * g + a * h1 * nu;
    psi[2] = ms->a_dd * g + 2.0 * ms->a_d * h1 * nu + a * (h2 * nu * nu + h1 * ms->nu_d);
}

void kx_thigh_eval(const kx_thigh *th, const kx_motion_sample *ms, double psi[3],
                   double *ankle)
{
    if (ankle) {
        if (th->curve && th->ankle) {
            double v;
            kx_gait_eval(th->ankle, ms->u, &v, NULL, NULL);
            *ankle = -(th->a0 + ms->a * (v - th->a0));
        } else {
            *ankle = th->ankle_fixed;
        }
    }
    if (!th->curve) {
        psi[0] = th->hip_fixed;
        psi[1] = psi[2] = 0.0;
        return;
    }
    if (th->stopped && ms->t >= th->t_stop) {
        double x = (ms->t - th->t_stop) / th->tau, tau = th->tau, V = th->V, A = th->A;
        double c3 = -V - 2.0 * A / 3.0, c4 = 0.25 * (2.0 * V + A);
        if (x >= 1.0) x = 1.0;
        psi[0] = th->ps + x * (V + x * (0.5 * A + x * (c3 + x * c4)));
        psi[1] = (V + x * (A + x * (3.0 * c3 + x * 4.0 * c4))) / tau;
        psi[2] = x >= 1.0 ? 0.0 : (A + x * (6.0 * c3 + x * 12.0 * c4)) / (tau * tau);
        if (x >= 1.0) psi[1] = 0.0;
        return;
    }
    curve_state(th, ms, psi);
}

void kx_thigh_stop(kx_thigh *th, const kx_motion_sample *at_stop, double t_stop, double tau)
{
    if (!th->curve || th->stopped) return;
    double psi[3];
    curve_state(th, at_stop, psi);
    th->stopped = 1;
    th->t_stop = t_stop;
    th->tau = tau;
    th->ps = psi[0];
    th->V = psi[1] * tau;
    th->A = psi[2] * tau * tau;
}
