/*
** kx_patient — the patient's knee torques (see kx_patient.h).
*/
#include "kx_patient.h"
#include "kx_base.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define RES_V0 (10.0 * KX_DEG)      /* resistance: tanh(theta'/(10 deg/s)) */

int kx_patient_active(const kx_patient_spec *p)
{
    if (p->passive_model != KX_PASSIVE_NONE) return 1;
    for (int c = KX_PAT_GAIN; c < KX_PAT_NCHAN; c++) {
        if (p->v0[c] != 0.0) return 1;
        for (int i = 0; i < p->nstep; i++)
            if (p->step[i].v[c] != 0.0) return 1;
    }
    return 0;
}

double kx_patient_riener(double knee, double hip, double ankle)
{
    double k = knee / KX_DEG, h = hip / KX_DEG, a = ankle / KX_DEG;
    return exp(1.800 - 0.0460 * a - 0.0352 * k + 0.0217 * h)
         - exp(-3.971 - 0.0004 * a + 0.0495 * k - 0.0128 * h)
         - 4.820 + exp(2.220 - 0.150 * k);
}

/* The quintic smoothstep (kx_base), clamped to [0, 1]. */
static double smooth(double x)
{
    if (x <= 0) return 0;
    if (x >= 1) return 1;
    return kx_smoothstep5(x);
}

void kx_patient_values(const kx_patient_spec *p, double t, double v[KX_PAT_NCHAN])
{
    /* the last step with t0 <= t (steps are few; binary search) */
    int lo = 0, hi = p->nstep - 1, k = -1;
    while (lo <= hi) {
        int mid = (lo + hi) / 2;
        if (p->step[mid].t0 <= t) { k = mid; lo = mid + 1; } else hi = mid - 1;
    }
    if (k < 0) {
        memcpy(v, p->v0, sizeof p->v0);
        return;
    }
    const double *prev = k > 0 ? p->step[k - 1].v : p->v0;
    const kx_pat_step *s = &p->step[k];
    double x = s->tau > 0 ? smooth((t - s->t0) / s->tau) : 1.0;
    for (int c = 0; c < KX_PAT_NCHAN; c++)
        v[c] = prev[c] + x * (s->v[c] - prev[c]);
}

double kx_patient_passive(const kx_patient_spec *p, double scale, double theta,
                          double theta_d)
{
    if (p->passive_model == KX_PASSIVE_NONE) return 0.0;
    return scale * kx_patient_riener(theta, p->hip, p->ankle) - p->damping * theta_d;
}

double kx_patient_spastic(const kx_patient_spec *p, double K, double v)
{
    double e = fabs(v) - p->threshold;
    if (K == 0.0 || e <= 0.0) return 0.0;
    return v > 0 ? -K * e : K * e;
}

double kx_patient_leg(const kx_patient_spec *p, double theta, double theta_d,
                      double theta_dd)
{
    if (!(p->limb_mass > 0)) return 0.0;
    double m = p->limb_mass;
    double phi7 = -0.5 * KX_PI - theta, w7 = -theta_d, dw7 = -theta_dd;
    double c = cos(phi7), s = sin(phi7);
    double rx = c * p->limb_com[0] - s * p->limb_com[1];
    double ry = s * p->limb_com[0] + c * p->limb_com[1];
    /* CoM kinematics in the thigh frame (H fixed in it) */
    double vx = -w7 * ry, vy = w7 * rx;
    double ax = -dw7 * ry - w7 * w7 * rx, ay = dw7 * rx - w7 * w7 * ry;
    /* external force: gravity and the frame's fictitious force */
    double fx = -m * p->gravity * sin(p->hip), fy = -m * p->gravity * cos(p->hip);
    double W = p->hip_d, dW = p->hip_dd;
    if (W != 0.0 || dW != 0.0) {
        double cx = p->knee_H[0] + rx, cy = p->knee_H[1] + ry;
        fx -= m * (-dW * cy - W * W * cx - 2.0 * W * vy);
        fy -= m * (dW * cx - W * W * cy + 2.0 * W * vx);
    }
    /* force at H on the limb, then moments about its CoM */
    double Hx = m * ax - fx, Hy = m * ay - fy;
    double Mk = p->limb_izz * (dw7 + dW) + (rx * Hy - ry * Hx);
    return -Mk;
}

void kx_patient_eval(const kx_patient_spec *p, double t, double theta, double theta_d,
                     double theta_dd, double vd_cmd, double theta_m, double theta_m_d,
                     double vd_m, kx_patient_torque *meas, kx_patient_torque *cmd)
{
    double v[KX_PAT_NCHAN];
    kx_patient_values(p, t, v);
    double pas_c = kx_patient_passive(p, v[KX_PAT_SCALE], theta, theta_d);
    double spa_c = kx_patient_spastic(p, v[KX_PAT_GAIN], vd_cmd);
    double vol = 0.0;
    if (v[KX_PAT_EFFORT] != 0.0)
        vol = v[KX_PAT_EFFORT] * (kx_patient_leg(p, theta, theta_d, theta_dd) - pas_c - spa_c);
    double res = v[KX_PAT_RESIST] != 0.0 ? -v[KX_PAT_RESIST] * tanh(theta_d / RES_V0) : 0.0;
    if (cmd) {
        cmd->passive = pas_c;
        cmd->spastic = spa_c;
        cmd->voluntary = vol;
        cmd->resistance = res;
        cmd->total = pas_c + spa_c + vol + res;
    }
    if (meas) {
        meas->passive = kx_patient_passive(p, v[KX_PAT_SCALE], theta_m, theta_m_d);
        meas->spastic = kx_patient_spastic(p, v[KX_PAT_GAIN], vd_m);
        meas->voluntary = vol;
        meas->resistance = res;
        meas->total = meas->passive + meas->spastic + vol + res;
    }
}

int kx_patient_delay_init(kx_patient_delay *d, int n)
{
    memset(d, 0, sizeof *d);
    if (n < 0) n = 0;
    d->v = calloc((size_t)n + 1, sizeof *d->v);
    if (!d->v) return -1;
    d->n = n;
    return 0;
}

void kx_patient_delay_free(kx_patient_delay *d)
{
    free(d->v);
    memset(d, 0, sizeof *d);
}

void kx_patient_delay_push(kx_patient_delay *d, double v)
{
    d->head = (d->head + 1) % (d->n + 1);
    d->v[d->head] = v;
    d->pushed++;
}

double kx_patient_delay_get(const kx_patient_delay *d, int back)
{
    if (back < 0 || back > d->n || d->pushed <= back) return 0.0;
    return d->v[(d->head - back + d->n + 1) % (d->n + 1)];
}

int kx_patient_run_init(kx_patient_run *r, const kx_patient_spec *spec, double dt)
{
    memset(r, 0, sizeof *r);
    r->spec = *spec;
    r->nd = (int)lround(spec->delay / dt);
    if (r->nd < 0) r->nd = 0;
    if (kx_patient_delay_init(&r->cmd, r->nd) != 0 ||
        kx_patient_delay_init(&r->meas, r->nd > 0 ? r->nd - 1 : 0) != 0) {
        kx_patient_run_free(r);
        return -1;
    }
    return 0;
}

void kx_patient_run_free(kx_patient_run *r)
{
    kx_patient_delay_free(&r->cmd);
    kx_patient_delay_free(&r->meas);
}

void kx_patient_run_frame(kx_patient_run *r, const double psi[3], double ankle)
{
    r->spec.hip = psi[0];
    r->spec.hip_d = psi[1];
    r->spec.hip_dd = psi[2];
    r->spec.ankle = ankle;
}

void kx_patient_run_step(kx_patient_run *r, double t, double theta, double theta_d,
                         double theta_dd, double theta_m, double theta_m_vhalf,
                         kx_patient_torque *meas, kx_patient_torque *cmd)
{
    double vm = r->have_prev ? 1.5 * theta_m_vhalf - 0.5 * r->vhalf_prev : theta_m_vhalf;
    r->vhalf_prev = theta_m_vhalf;
    r->have_prev = 1;
    double vd_cmd = 0.0, vd_m = 0.0;
    if (t >= -1e-12) {
        kx_patient_delay_push(&r->cmd, theta_d);
        vd_cmd = kx_patient_delay_get(&r->cmd, r->nd);
        vd_m = r->nd == 0 ? vm : kx_patient_delay_get(&r->meas, r->nd - 1);
    }
    kx_patient_eval(&r->spec, t, theta, theta_d, theta_dd, vd_cmd, theta_m, vm, vd_m,
                    meas, cmd);
}

void kx_patient_run_measured(kx_patient_run *r, double t, double theta_m_vel)
{
    if (t >= -1e-12 && r->nd > 0) kx_patient_delay_push(&r->meas, theta_m_vel);
}
