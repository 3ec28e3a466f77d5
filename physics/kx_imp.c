/*
** kx_imp — the interaction control law (see kx_imp.h).
*/
#include "kx_imp.h"

#include <math.h>
#include <string.h>

int kx_imp_device_table(const kx_model *m, double psi, double th_lo, double th_hi,
                        double step, kx_fwd_table *t, char *err, size_t errsz)
{
    /* a shallow copy: kx_fwd_build only reads the geometry and the bodies */
    kx_model dev = *m;
    memcpy(dev.body, m->structure, sizeof dev.body);
    return kx_fwd_build(&dev, psi, th_lo, th_hi, step, t, err, errsz);
}

/* The model terms M theta_r'' + 1/2 M' theta'^2 + V' (+ the frame's). */
static double model_terms(const kx_fwd_table *t, const kx_fwd_coef *c, const kx_imp_ref *r,
                          double theta_d, const double *psi)
{
    return c->M * r->thdd + 0.5 * c->dM * theta_d * theta_d +
           (psi ? kx_fwd_frame_load(t, c, psi) : c->dV);
}

int kx_imp_force_ff(const kx_fwd_table *dev, const kx_fwd_table *full,
                    const kx_imp_gains *g, const kx_imp_ref *r, double theta,
                    double theta_d, const double *psi, double *force)
{
    kx_fwd_coef c;
    if (kx_fwd_eval(dev, theta, &c) != 0 || c.dS1 == 0.0) return -1;
    double tau = g->K * (r->th - theta) + g->D * (r->thd - theta_d);
    if (g->comp != 0.0)
        tau += g->comp * model_terms(dev, &c, r, theta_d, psi);
    if (full && g->ff != 0.0) {
        kx_fwd_coef cf;
        if (kx_fwd_eval(full, theta, &cf) != 0) return -1;
        tau += g->ff * (model_terms(full, &cf, r, theta_d, psi) -
                        model_terms(dev, &c, r, theta_d, psi));
    }
    *force = tau / c.dS1;
    return 0;
}

int kx_imp_force(const kx_fwd_table *dev, const kx_imp_gains *g, const kx_imp_ref *r,
                 double theta, double theta_d, const double *psi, double *force)
{
    return kx_imp_force_ff(dev, NULL, g, r, theta, theta_d, psi, force);
}

double kx_imp_limit(double force, double f_max, int *saturated)
{
    int sat = 0;
    if (force > f_max) { force = f_max; sat = 1; }
    else if (force < -f_max) { force = -f_max; sat = 1; }
    if (saturated) *saturated = sat;
    return force;
}
