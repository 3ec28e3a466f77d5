/*
** kx_fwd — the forward reference (issue 13): the mechanism has one degree
** of freedom, the knee flexion theta, and obeys the reduced equation
**
**   M(theta) theta'' + 1/2 M'(theta) theta'^2 + V'(theta) = tau + F dS1/dtheta
**
** (Lagrange's equation for T = 1/2 M theta'^2, V), where from the element
** kinematics (kx_kin, a pose solve with theta' = 1, theta'' = 0 gives the
** partial derivatives as the rates):
**   M(theta) = sum_i m_i |d r_ci/d theta|^2 + Izz_i (d phi_i/d theta)^2
**   M'       = 2 sum_i m_i (d r_ci . d^2 r_ci) + 2 Izz_i (d phi_i)(d^2 phi_i)
**   V(theta) = - sum_i m_i g . r_ci,  g = g (-sin psi, -cos psi)
**   V'       = - sum_i m_i g . d r_ci
** over the seven moving elements (element 7 with the limb load when it is
** on) plus, with a drive (issue 13), the rotor's m_r (dS1/dtheta)^2 in M
** and 2 m_r dS1 d2S1 in M' (model->rotor_mass), psi a FIXED hip flexion.
** tau is the knee torque (flexing positive, the patient's), F the actuator
** force (N, + pushes A away from O), so F dS1/dtheta is its generalized force.
**
** A moving thigh (the thigh frame turning about its origin, the hip, at
** psi', psi''): the frame's fictitious forces on each element,
** -m (psi'' z x r + psi' z x (psi' z x r) + 2 psi' z x v) and the moment
** -Izz psi'' (as kx_sim applies them), give the generalized force
** psi'^2 J(theta) - psi'' E(theta) (the Coriolis part vanishes: v is along
** d r/d theta), and gravity turns with psi:
**   V'(theta, psi) = g (sin psi Gx + cos psi Gy)
**   Gx, Gy = sum_i m_i d r_ci/d theta,  J = sum_i m_i r_ci . d r_ci
**   E = sum_i m_i (r_ci x d r_ci)_z + Izz_i d phi_i
** (tabulated too, linearly interpolated: h = 0.1 deg, ~4e-7 relative).
**
** Tabulation: M, M', V, V', S1, dS1/dtheta on a uniform theta grid once per
** model (a pose solve per evaluation is too slow), interpolated by cubic
** Hermite segments of (M, M'), (V, V') and (S1, dS1): the M', V' and dS1 used
** in the equation are the DERIVATIVES of the interpolants, so the
** interpolated system conserves 1/2 M theta'^2 + V exactly when unforced,
** and the interpolation error is O(h^4) (h = 0.1 deg: ~1e-9 relative).
** Integration: classical RK4 at a caller-chosen step.  SI throughout.
*/
#ifndef KX_FWD_H
#define KX_FWD_H

#include <stddef.h>
#include "kx_model.h"

typedef struct kx_fwd_table {
    double th0, h;               /* first grid knee angle, spacing, rad */
    int n;                       /* grid points */
    double psi;                  /* hip flexion the table is for, rad */
    double g;                    /* gravity, m/s^2 */
    double *M, *dM;              /* kg m^2, kg m^2/rad */
    double *V, *dV;              /* J, N m */
    double *S, *dS;              /* m, m/rad */
    double *Gx, *Gy, *J, *E;     /* kg m/rad, kg m/rad, kg m^2/rad, kg m^2/rad */
} kx_fwd_table;

/* The coefficients at one knee angle (from the interpolants). */
typedef struct kx_fwd_coef {
    double M, dM, V, dV, S1, dS1;
    double Gx, Gy, J, E;         /* the moving thigh's (see above) */
} kx_fwd_coef;

/* The generalized force of gravity and of the frame's motion at psi[3] =
** {psi, psi', psi''} (rad, rad/s, rad/s^2): V'(theta, psi) - psi'^2 J +
** psi'' E, N m (what the equation's left side carries). */
double kx_fwd_frame_load(const kx_fwd_table *t, const kx_fwd_coef *c, const double psi[3]);

/*
** Tabulates over [th_lo, th_hi] (rad) with spacing about `step` (rad) for
** the fixed hip flexion psi.  Returns 0, or -1 with the reason in err (a
** pose out of reach, out of memory, a bad range).  Free with kx_fwd_free.
*/
int kx_fwd_build(const kx_model *m, double psi, double th_lo, double th_hi,
                 double step, kx_fwd_table *t, char *err, size_t errsz);
void kx_fwd_free(kx_fwd_table *t);

/* The coefficients at theta; -1 when theta is outside the table. */
int kx_fwd_eval(const kx_fwd_table *t, double theta, kx_fwd_coef *c);

/* Mechanical energy 1/2 M theta'^2 + V (J); NAN outside the table. */
double kx_fwd_energy(const kx_fwd_table *t, double theta, double theta_d);

/* What drives the knee at (time, theta, theta'): the knee torque (N m,
** flexing positive) and the actuator force (N). */
typedef void (*kx_fwd_drive_fn)(void *ctx, double time, double theta,
                                double theta_d, double *tau, double *force);

/* theta'' (rad/s^2) from the equation for given tau and F; -1 outside. */
int kx_fwd_accel(const kx_fwd_table *t, double theta, double theta_d, double tau,
                 double force, double *theta_dd);

/*
** One RK4 step of length h from time: updates *theta, *theta_d.  drive may
** be NULL (unforced).  Returns 0, or -1 with the reason in err when a
** stage leaves the table.
*/
int kx_fwd_step(const kx_fwd_table *t, double time, double h, double *theta,
                double *theta_d, kx_fwd_drive_fn drive, void *ctx,
                char *err, size_t errsz);

/* The thigh at time: psi[3] = {psi, psi', psi''}. */
typedef void (*kx_fwd_frame_fn)(void *ctx, double time, double psi[3]);

/* kx_fwd_step in a moving thigh frame (frame NULL: kx_fwd_step). */
int kx_fwd_step_frame(const kx_fwd_table *t, double time, double h, double *theta,
                      double *theta_d, kx_fwd_drive_fn drive, kx_fwd_frame_fn frame,
                      void *ctx, char *err, size_t errsz);

/* theta'' in a moving frame (psi NULL: kx_fwd_accel). */
int kx_fwd_accel_frame(const kx_fwd_table *t, double theta, double theta_d, double tau,
                       double force, const double *psi, double *theta_dd);

#endif
