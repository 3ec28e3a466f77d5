/*
** kx_fwd — the reduced one-degree-of-freedom forward reference (see the
** header for the equation and the tabulation).
*/
#include "kx_fwd.h"
#include "kx_base.h"
#include "kx_kin.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


void kx_fwd_free(kx_fwd_table *t)
{
    free(t->M);
    memset(t, 0, sizeof *t);
}

/* The ten values at one pose solved with theta' = 1, theta'' = 0. */
static void coefficients(const kx_model *m, const kx_pose *p, double psi,
                         double out[10])
{
    double gx = -m->gravity * sin(psi), gy = -m->gravity * cos(psi);
    double M = 0, dM = 0, V = 0, dV = 0, Gx = 0, Gy = 0, J = 0, E = 0;
    for (int i = 1; i < KX_NBODY; i++) {
        kx_frame_state f;
        kx_kin_frame(m, p, i, &f);
        const kx_body *b = &m->body[i];
        double cs = cos(f.ang), sn = sin(f.ang);
        double r[2] = { cs * b->com[0] - sn * b->com[1], sn * b->com[0] + cs * b->com[1] };
        double rc[2] = { f.p[0] + r[0], f.p[1] + r[1] };
        double v[2] = { f.v[0] - f.w * r[1], f.v[1] + f.w * r[0] };
        double a[2] = { f.a[0] - f.dw * r[1] - f.w * f.w * r[0],
                        f.a[1] + f.dw * r[0] - f.w * f.w * r[1] };
        double I = b->inertia[2][2];
        M += b->mass * (v[0] * v[0] + v[1] * v[1]) + I * f.w * f.w;
        dM += 2 * b->mass * (v[0] * a[0] + v[1] * a[1]) + 2 * I * f.w * f.dw;
        V -= b->mass * (gx * rc[0] + gy * rc[1]);
        dV -= b->mass * (gx * v[0] + gy * v[1]);
        Gx += b->mass * v[0];
        Gy += b->mass * v[1];
        J += b->mass * (rc[0] * v[0] + rc[1] * v[1]);
        E += b->mass * (rc[0] * v[1] - rc[1] * v[0]) + I * f.w;
    }
    /* the drive's rotor (issue 13): m_r (dS1/dtheta)^2 */
    if (m->rotor_mass > 0.0) {
        double d1 = p->qd[KX_Q_S1], d2 = p->qdd[KX_Q_S1];
        M += m->rotor_mass * d1 * d1;
        dM += 2.0 * m->rotor_mass * d1 * d2;
    }
    out[6] = Gx; out[7] = Gy; out[8] = J; out[9] = E;
    out[0] = M; out[1] = dM; out[2] = V; out[3] = dV;
    out[4] = p->q[KX_Q_S1];
    out[5] = p->qd[KX_Q_S1];
}

int kx_fwd_build(const kx_model *m, double psi, double th_lo, double th_hi,
                 double step, kx_fwd_table *t, char *err, size_t errsz)
{
    memset(t, 0, sizeof *t);
    if (!(th_hi > th_lo) || !(step > 0) || !isfinite(psi)) {
        snprintf(err, errsz, "forward reference: bad table range");
        return -1;
    }
    int n = (int)ceil((th_hi - th_lo) / step) + 1;
    if (n < 2 || n > 1000000) {
        snprintf(err, errsz, "forward reference: %d grid points", n);
        return -1;
    }
    double *buf = malloc(sizeof(double) * 10 * (size_t)n);
    if (!buf) {
        snprintf(err, errsz, "forward reference: out of memory");
        return -1;
    }
    t->M = buf; t->dM = buf + n; t->V = buf + 2 * n; t->dV = buf + 3 * n;
    t->S = buf + 4 * n; t->dS = buf + 5 * n;
    t->Gx = buf + 6 * n; t->Gy = buf + 7 * n; t->J = buf + 8 * n; t->E = buf + 9 * n;
    t->n = n;
    t->th0 = th_lo;
    t->h = (th_hi - th_lo) / (n - 1);
    t->psi = psi;
    kx_pose p;
    double prev[KX_NQ];
    const double *guess = NULL;
    for (int k = 0; k < n; k++) {
        double th = th_lo + k * t->h;
        char msg[200];
        if (kx_kin_solve_knee(m, th, guess, &p, msg, sizeof msg) != 0 ||
            kx_kin_rates_knee(m, &p, 1.0, 0.0, msg, sizeof msg) != 0) {
            snprintf(err, errsz, "forward reference: knee %.3f deg: %s",
                     th / KX_DEG, msg);
            kx_fwd_free(t);
            return -1;
        }
        memcpy(prev, p.q, sizeof prev);
        guess = prev;
        double c[10];
        coefficients(m, &p, psi, c);
        t->M[k] = c[0]; t->dM[k] = c[1]; t->V[k] = c[2]; t->dV[k] = c[3];
        t->S[k] = c[4]; t->dS[k] = c[5];
        t->Gx[k] = c[6]; t->Gy[k] = c[7]; t->J[k] = c[8]; t->E[k] = c[9];
        t->g = m->gravity;
    }
    return 0;
}

/* Cubic Hermite value and derivative on [0, 1] scaled by h. */
static void hermite(double y0, double d0, double y1, double d1, double s,
                    double h, double *y, double *dy)
{
    double s2 = s * s, s3 = s2 * s;
    double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
    double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    *y = h00 * y0 + h10 * h * d0 + h01 * y1 + h11 * h * d1;
    double g00 = 6 * s2 - 6 * s, g10 = 3 * s2 - 4 * s + 1;
    double g01 = -6 * s2 + 6 * s, g11 = 3 * s2 - 2 * s;
    *dy = (g00 * y0 + g01 * y1) / h + g10 * d0 + g11 * d1;
}

int kx_fwd_eval(const kx_fwd_table *t, double theta, kx_fwd_coef *c)
{
    double x = (theta - t->th0) / t->h;
    if (!(x >= 0) || x > t->n - 1) return -1;
    int k = (int)x;
    if (k > t->n - 2) k = t->n - 2;
    double s = x - k;
    hermite(t->M[k], t->dM[k], t->M[k + 1], t->dM[k + 1], s, t->h, &c->M, &c->dM);
    hermite(t->V[k], t->dV[k], t->V[k + 1], t->dV[k + 1], s, t->h, &c->V, &c->dV);
    hermite(t->S[k], t->dS[k], t->S[k + 1], t->dS[k + 1], s, t->h, &c->S1, &c->dS1);
    c->Gx = t->Gx[k] + s * (t->Gx[k + 1] - t->Gx[k]);
    c->Gy = t->Gy[k] + s * (t->Gy[k + 1] - t->Gy[k]);
    c->J = t->J[k] + s * (t->J[k + 1] - t->J[k]);
    c->E = t->E[k] + s * (t->E[k + 1] - t->E[k]);
    return 0;
}

double kx_fwd_frame_load(const kx_fwd_table *t, const kx_fwd_coef *c, const double psi[3])
{
    return t->g * (sin(psi[0]) * c->Gx + cos(psi[0]) * c->Gy) - psi[1] * psi[1] * c->J +
           psi[2] * c->E;
}

int kx_fwd_accel_frame(const kx_fwd_table *t, double theta, double theta_d, double tau,
                       double force, const double *psi, double *theta_dd)
{
    if (!psi) return kx_fwd_accel(t, theta, theta_d, tau, force, theta_dd);
    kx_fwd_coef c;
    if (kx_fwd_eval(t, theta, &c) != 0) return -1;
    *theta_dd = (tau + force * c.dS1 - 0.5 * c.dM * theta_d * theta_d -
                 kx_fwd_frame_load(t, &c, psi)) / c.M;
    return 0;
}

double kx_fwd_energy(const kx_fwd_table *t, double theta, double theta_d)
{
    kx_fwd_coef c;
    if (kx_fwd_eval(t, theta, &c) != 0) return NAN;
    return 0.5 * c.M * theta_d * theta_d + c.V;
}

int kx_fwd_accel(const kx_fwd_table *t, double theta, double theta_d, double tau,
                 double force, double *theta_dd)
{
    kx_fwd_coef c;
    if (kx_fwd_eval(t, theta, &c) != 0) return -1;
    *theta_dd = (tau + force * c.dS1 - 0.5 * c.dM * theta_d * theta_d - c.dV) / c.M;
    return 0;
}

static int deriv(const kx_fwd_table *t, double time, double th, double thd,
                 kx_fwd_drive_fn drive, kx_fwd_frame_fn frame, void *ctx, double *acc)
{
    double tau = 0, force = 0, psi[3];
    if (drive) drive(ctx, time, th, thd, &tau, &force);
    if (frame) {
        frame(ctx, time, psi);
        return kx_fwd_accel_frame(t, th, thd, tau, force, psi, acc);
    }
    return kx_fwd_accel(t, th, thd, tau, force, acc);
}

int kx_fwd_step(const kx_fwd_table *t, double time, double h, double *theta,
                double *theta_d, kx_fwd_drive_fn drive, void *ctx,
                char *err, size_t errsz)
{
    return kx_fwd_step_frame(t, time, h, theta, theta_d, drive, NULL, ctx, err, errsz);
}

int kx_fwd_step_frame(const kx_fwd_table *t, double time, double h, double *theta,
                      double *theta_d, kx_fwd_drive_fn drive, kx_fwd_frame_fn frame,
                      void *ctx, char *err, size_t errsz)
{
    double th = *theta, w = *theta_d;
    double k1x, k1v = 0, k2x = 0, k2v = 0, k3x = 0, k3v = 0, k4x = 0, k4v = 0;
    int rc = 0;
    k1x = w;
    rc |= deriv(t, time, th, w, drive, frame, ctx, &k1v);
    if (!rc) {
        k2x = w + 0.5 * h * k1v;
        rc |= deriv(t, time + 0.5 * h, th + 0.5 * h * k1x, k2x, drive, frame, ctx, &k2v);
    }
    if (!rc) {
        k3x = w + 0.5 * h * k2v;
        rc |= deriv(t, time + 0.5 * h, th + 0.5 * h * k2x, k3x, drive, frame, ctx, &k3v);
    }
    if (!rc) {
        k4x = w + h * k3v;
        rc |= deriv(t, time + h, th + h * k3x, k4x, drive, frame, ctx, &k4v);
    }
    if (rc) {
        snprintf(err, errsz, "forward reference: knee %.3f deg at t = %.4f s is "
                 "outside the tabulated %.1f..%.1f deg", th / KX_DEG, time,
                 t->th0 / KX_DEG, (t->th0 + (t->n - 1) * t->h) / KX_DEG);
        return -1;
    }
    *theta = th + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    *theta_d = w + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    return 0;
}
