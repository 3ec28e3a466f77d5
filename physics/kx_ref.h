/*
** kx_ref — the reference inverse dynamics (the paper's Maple side).
**
** Newton-Euler with Lagrange multipliers, eq. (7), in body coordinates:
** (x, y, phi) of the seven moving elements (21 coordinates), a revolute
** pair at each of O, A, B, C, D, E, F, G, H, the prismatic pair 1-2 (a
** transverse force and a couple) and the driving constraint on S1(t),
** whose multiplier is the actuator force: 21 equations, 21 unknowns, solved
** per sample.  Gravity along -y; friction and ground contact neglected.
**
** Sign convention for joint reactions (thigh frame, N): the force at a joint
** acting ON THE HIGHER-NUMBERED ELEMENT FROM THE LOWER-NUMBERED ONE, the
** thigh frame being element 0:
**   O on 1 from the thigh   A on 3 from 2   B on 3 from the thigh
**   C on 4 from 3           D on 5 from 4   E on 5 from the thigh
**   F on 6 from 5           G on 7 from 6   H on 7 from the thigh
** The actuator force is positive when it pushes A away from O (the force on
** rod 2 from cylinder 1 along O->A).
*/
#ifndef KX_REF_H
#define KX_REF_H

#include <stddef.h>
#include "kx_model.h"
#include "kx_kin.h"

/* The joints: enum kx_joint, kx_joint_name, kx_joint_body (kx_model.h). */

typedef struct kx_ref_out {
    double actuator_force;            /* N, + pushes A away from O */
    double joint[KX_NJOINT][2];       /* N, thigh frame, convention above */
    double prismatic_normal;          /* N, on rod 2 from cylinder 1, along the normal z x (O->A), at A */
    double prismatic_moment;          /* N m, couple on rod 2 from cylinder 1 */
    double energy_kinetic;            /* J */
    double energy_potential;          /* J, zero at y = 0 */
    double power_dTV;                 /* d/dt (T + V), W */
    double actuator_power;            /* F * dS1/dt, W */
    double knee_torque_power;         /* tau * dtheta/dt of the added knee torque, W */
    double hip_power;                 /* the moving thigh's power on the linkage: psi' times
                                         the moment about the hip of the ground joints' forces
                                         (O, B, E, H) and the knee torque's couple, W */
} kx_ref_out;

/*
** What acts besides the actuator (issue 12): a knee torque from the patient
** and the thigh's pose about the hip.  The thigh frame rotates with the hip
** flexion psi (counter-clockwise about +z); gravity in it is
** g (-sin psi, -cos psi), and with psi' or psi'' != 0 every element carries
** the fictitious force -m (psi'' z x r + psi' z x (psi' z x r) + 2 psi' z x v)
** (r its CoM from the thigh frame's origin, v its velocity in the frame) and
** the moment -Izz psi''.  All zero: the paper's case.
*/
typedef struct kx_ref_load {
    double knee_torque;               /* N m, flexing positive: a -z moment on 7 from the thigh */
    double hip, hip_d, hip_dd;        /* rad, rad/s, rad/s^2 */
} kx_ref_load;

/*
** Solves the inverse dynamics for a pose whose rates are filled (kx_kin_*,
** then kx_kin_rates_*).  Returns 0, or -1 at a singular configuration.
*/
int kx_ref_solve(const kx_model *m, const kx_pose *p, kx_ref_out *out,
                 char *err, size_t errsz);
/* The same with a load (NULL: none). */
int kx_ref_solve_load(const kx_model *m, const kx_pose *p, const kx_ref_load *ld,
                      kx_ref_out *out, char *err, size_t errsz);

/*
** Convenience for a knee-driven motion: solves the pose for theta (rad) from
** `guess` (previous q or NULL), its rates for theta_d, theta_dd, then the
** dynamics.  Returns 0, or -1 with the reason (pose out of reach, ...).
*/
int kx_ref_at_knee(const kx_model *m, double theta, double theta_d,
                   double theta_dd, const double *guess, kx_pose *pose,
                   kx_ref_out *out, char *err, size_t errsz);
int kx_ref_at_knee_load(const kx_model *m, double theta, double theta_d,
                        double theta_dd, const double *guess, const kx_ref_load *ld,
                        kx_pose *pose, kx_ref_out *out, char *err, size_t errsz);

/*
** Rank of the constraint Jacobian in body coordinates at a pose: the 20
** joint constraints alone (with_driver = 0; 20 for a one-degree-of-freedom
** linkage) or with the driving constraint (21).  tol is relative to the
** largest pivot.
*/
int kx_ref_constraint_rank(const kx_model *m, const kx_pose *p, int with_driver,
                           double tol);

#endif
