/*
** kx_thigh — the thigh's hip flexion psi over a session (issue 12):
** fixed at hip_deg, or following the gait data's hip column at the knee's
** gait phase with the knee's ramps:
**
**     psi(t) = h0 + a(t) (h(u(t)) - h0),   h0 = h(0), the curve's 0 % pose,
**
** with u, nu, a from the motion law (so it starts and ends at rest in the
** 0 % pose and is C2 wherever the knee is):
**     psi'  = a' (h - h0) + a h' nu
**     psi'' = a'' (h - h0) + 2 a' h' nu + a (h'' nu^2 + h' nu').
** In a controlled stop the thigh stops with the knee's polynomial from its
** own state at the stop (kx_motion.h), over the same time.  The ankle for
** the passive knee model follows the data's ankle column likewise
** (plantarflexion positive: CGM23's column is dorsiflexion-positive, so
** phiA = -ankle of the data), or is the fixed ankle_deg.
*/
#ifndef KX_THIGH_H
#define KX_THIGH_H

#include "kx_gait.h"

struct kx_motion_sample;   /* kx_motion_sample.h */

typedef struct kx_thigh {
    int curve;                    /* 1: psi follows hip */
    double hip_fixed;             /* rad, when not */
    const kx_gait_curve *hip;     /* hip flexion curve, rad (curve only) */
    const kx_gait_curve *ankle;   /* ankle curve, rad, dorsiflexion positive (NULL: fixed) */
    double ankle_fixed;           /* rad, plantarflexion positive */
    double h0, a0;                /* hip(0), ankle(0), rad */
    /* a controlled stop (set by kx_thigh_stop) */
    int stopped;
    double t_stop, tau, ps, V, A;
} kx_thigh;

/* psi, psi', psi'' (rad, rad/s, rad/s^2) and the ankle (rad, plantarflexion
** positive) for the motion's sample ms at time ms->t. */
void kx_thigh_eval(const kx_thigh *th, const struct kx_motion_sample *ms, double psi[3],
                   double *ankle);

/* The stop: from the state of sample at_stop (at t_stop, before the stop
** applies) to rest over tau seconds. */
void kx_thigh_stop(kx_thigh *th, const struct kx_motion_sample *at_stop, double t_stop, double tau);

#endif
