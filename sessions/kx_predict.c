/*
** kx_predict — per-phase effort forecast (see kx_predict.h).
*/
#include "kx_predict.h"
#include "kx_kin.h"
#include "kx_patient.h"
#include "kx_ref.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int kx_predict_phases(const kx_model *m, const kx_script *s, const kx_gait_curve *c,
                      kx_phase_forecast *out, char *err, size_t errsz)
{
    const kx_script_patient *sp = &s->ptq;
    kx_patient_spec ps = sp->spec;
    ps.nstep = 0;
    ps.step = NULL;
    ps.limb_mass = m->limb.mass;
    ps.limb_com[0] = m->limb.com[0];
    ps.limb_com[1] = m->limb.com[1];
    ps.limb_izz = m->limb.inertia[2][2];
    ps.gravity = m->gravity;
    ps.knee_H[0] = m->geom.H[0];
    ps.knee_H[1] = m->geom.H[1];
    const kx_thigh *th = &sp->thigh;
    for (int i = 0; i < s->nphases; i++) {
        const kx_phase *ph = &s->phases[i];
        kx_phase_forecast *f = &out[i];
        memset(f, 0, sizeof *f);
        double lo = ph->knee_lo, hi = ph->knee_hi, T = ph->cycle_s;
        if (ph->normative && lo == 0.0 && hi == 0.0) { lo = c->fmin; hi = c->fmax; }
        if (sp->steps) memcpy(ps.v0, sp->steps[i].v, sizeof ps.v0);
        /* a phase like an earlier one has its forecast */
        int same = -1;
        for (int j = i - 1; j >= 0 && same < 0; j--) {
            const kx_phase *pj = &s->phases[j];
            if (pj->cycle_s == ph->cycle_s && pj->knee_lo == ph->knee_lo &&
                pj->knee_hi == ph->knee_hi && pj->normative == ph->normative &&
                (!sp->steps || !memcmp(sp->steps[j].v, sp->steps[i].v, sizeof ps.v0)))
                same = j;
        }
        if (same >= 0) {
            *f = out[same];
            continue;
        }
        int active = kx_patient_active(&ps);
        double prev[KX_NQ];
        const double *guess = NULL;
        for (int k = 0; k < KX_PREDICT_SAMPLES; k++) {
            double u = (double)k / KX_PREDICT_SAMPLES;
            double q, q1, q2, qd, v1;
            kx_gait_scaled(c, u, lo, hi, &q, &q1, &q2);
            double thd = q1 / T, thdd = q2 / (T * T);
            /* the command's velocity delay seconds earlier (periodic) */
            kx_gait_scaled(c, u - ps.delay / T, lo, hi, &qd, &v1, NULL);
            double vd = v1 / T;
            kx_ref_load ld = { 0.0, th->hip_fixed, 0.0, 0.0 };
            if (th->curve && th->hip) {
                double h, h1, h2;
                kx_gait_eval(th->hip, u, &h, &h1, &h2);
                ld.hip = h;
                ld.hip_d = h1 / T;
                ld.hip_dd = h2 / (T * T);
                if (th->ankle) {
                    double a;
                    kx_gait_eval(th->ankle, u, &a, NULL, NULL);
                    ps.ankle = -a;
                }
            }
            ps.hip = ld.hip;
            ps.hip_d = ld.hip_d;
            ps.hip_dd = ld.hip_dd;
            kx_patient_torque tq;
            memset(&tq, 0, sizeof tq);
            if (active) {
                kx_patient_eval(&ps, 0.0, q, thd, thdd, vd, q, thd, vd, NULL, &tq);
                ld.knee_torque = tq.total;
            }
            kx_pose p;
            kx_ref_out o;
            char msg[300];
            if (kx_ref_at_knee_load(m, q, thd, thdd, guess, &ld, &p, &o, msg, sizeof msg) != 0) {
                snprintf(err, errsz, "phase %d '%s': %s", i + 1, ph->name, msg);
                return -1;
            }
            memcpy(prev, p.q, sizeof prev);
            guess = prev;
            if (fabs(thd) > f->peak_knee_vel) f->peak_knee_vel = fabs(thd);
            if (fabs(tq.total) > f->peak_patient_torque) f->peak_patient_torque = fabs(tq.total);
            if (fabs(o.actuator_force) > f->peak_force) {
                f->peak_force = fabs(o.actuator_force);
                f->peak_force_u = u;
                f->patient_force = 0.0;
                /* F is linear in the knee torque: dF/dtau = -1/(dS1/dtheta) */
                kx_pose pu = p;
                if (active && kx_kin_rates_knee(m, &pu, 1.0, 0.0, msg, sizeof msg) == 0 &&
                    pu.qd[KX_Q_S1] != 0.0)
                    f->patient_force = -tq.total / pu.qd[KX_Q_S1];
            }
        }
        f->over_limit = f->peak_force >= s->limits.force_max;
    }
    return 0;
}
