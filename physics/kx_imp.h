/*
** kx_imp — the interaction control law of issue 13, one function used by
** both sides (Bullet's drive on the measured state, the forward reference
** on its own state), SI throughout.
**
** A knee-space impedance about the commanded trajectory, turned into an
** actuator force through the transmission at the knee angle theta the law
** is evaluated at, plus a model-based compensation of the DEVICE's own
** gravity and inertia:
**
**   tau_imp = K (theta_r - theta) + D (theta_r' - theta')
**   F       = tau_imp / S1'(theta)
**           + c (M_d(theta) theta_r'' + 1/2 M_d'(theta) theta'^2 + V_d'(theta)) / S1'(theta)
**
** K = guidance x stiffness, D = guidance x damping; c = 1 in impedance and
** transparent (guidance 0: only the compensation), 0 in free.  M_d, M_d',
** V_d' are the reduced inertia, its slope and the gravity's generalized
** force of the device's seven elements WITHOUT the patient's limb (a
** kx_fwd table built on the model's `structure` mass properties, see
** kx_imp_device_table): the patient's shank and foot are the patient's to
** carry (their weight and inertia are what the guidance, or the voluntary
** effort, supplies).  The compensation uses the commanded acceleration (an
** acceleration is not measured) and the measured velocity.  With a moving
** thigh (psi given) V_d' is the gravity at the thigh's present flexion and
** the device's frame terms are compensated too: V_d' - psi'^2 J_d +
** psi'' E_d (kx_fwd.h), from the thigh's measured motion.
**
** The force is then limited to +-f_max (the drive's limit, max_force_N):
** the limited force is what the drive applies; reaching the limit is a
** safety stop in the runner, as in position control.
*/
#ifndef KX_IMP_H
#define KX_IMP_H

#include <stddef.h>
#include "kx_fwd.h"
#include "kx_model.h"

typedef struct kx_imp_gains {
    double K;           /* N m/rad */
    double D;           /* N m s/rad */
    double comp;        /* 0..1, weight of the device compensation */
    double ff;          /* 0..1, weight of the limb's feed-forward (below) */
} kx_imp_gains;

/* The command the law follows at one instant: rad, rad/s, rad/s^2. */
typedef struct kx_imp_ref {
    double th, thd, thdd;
} kx_imp_ref;

/* The device-only table: kx_fwd_build on a copy of m whose bodies are the
** structure's (no limb load), over [th_lo, th_hi] rad at `step` rad. */
int kx_imp_device_table(const kx_model *m, double psi, double th_lo, double th_hi,
                        double step, kx_fwd_table *t, char *err, size_t errsz);

/*
** The limb's feed-forward, for the ramp out of position control only: the
** same model terms for the mechanism WITH the limb minus the device's
** (full - dev tables), times ff, so that leaving the servo (which carried
** the limb) the force does not step; ff fades from 1 to 0 over the ramp.
** kx_imp_force_ff takes the full table (NULL: no feed-forward).
*/
int kx_imp_force_ff(const kx_fwd_table *dev, const kx_fwd_table *full,
                    const kx_imp_gains *g, const kx_imp_ref *r, double theta,
                    double theta_d, const double *psi, double *force);

/* The law's force (N, before the limit) at the state (theta, theta_d); psi
** {psi, psi', psi''} of a moving thigh or NULL (the table's fixed hip); -1
** when theta is outside the table or S1' vanishes. */
int kx_imp_force(const kx_fwd_table *dev, const kx_imp_gains *g, const kx_imp_ref *r,
                 double theta, double theta_d, const double *psi, double *force);

/* F limited to +-f_max; *saturated (may be NULL) is 1 when it was. */
double kx_imp_limit(double force, double f_max, int *saturated);

#endif
