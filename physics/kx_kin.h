/*
** kx_kin — position, velocity and acceleration analysis of the linkage,
** the paper's constraint equations (8).
**
** Generalized coordinates q (the paper's eq. 1, SI):
**   q = [phi1, S1, phi3, phi4, phi5, phi6, phi7]
** angles absolute in the thigh frame: phi1 O->A, phi3 B->C, phi4 D->C,
** phi5 E->F, phi6 G->F, phi7 H->ankle; phi7 = -pi/2 - theta where theta is
** knee flexion (theta > 0 flexed).
*/
#ifndef KX_KIN_H
#define KX_KIN_H

#include <stddef.h>
#include "kx_base.h"
#include "kx_model.h"

enum { KX_Q_PHI1, KX_Q_S1, KX_Q_PHI3, KX_Q_PHI4, KX_Q_PHI5, KX_Q_PHI6,
       KX_Q_PHI7, KX_NQ };

enum { KX_TR_A, KX_TR_C, KX_TR_D, KX_TR_F, KX_TR_G, KX_NTR };

typedef struct kx_pose {
    double q[KX_NQ];              /* rad / m */
    double qd[KX_NQ];             /* rad/s / m/s */
    double qdd[KX_NQ];            /* rad/s^2 / m/s^2 */
    double knee, knee_vel, knee_acc;   /* theta, rad, rad/s, rad/s^2 */
    double pt[KX_NPOINT][2];      /* O..I in the thigh frame, m */
    double transmission[KX_NTR];  /* acute angle between the links at A, C, D, F, G, rad */
} kx_pose;

/* Kinematic state of one element frame (origin and x axis) in the thigh frame. */
typedef struct kx_frame_state {
    double p[2], v[2], a[2];      /* origin position m, velocity m/s, acceleration m/s^2 */
    double ang, w, dw;            /* x-axis angle rad, rad/s, rad/s^2 */
} kx_frame_state;

/* Minimum transmission angle accepted by the solvers, rad (20 degrees). */
#define KX_MIN_TRANSMISSION (20.0 * KX_DEG)

/*
** Position analysis for a knee angle theta (rad): Newton-Raphson on eq. (8)
** from `guess` (a previous pose's q, for branch continuity along a motion)
** or, when guess is NULL, from the model's reference assembly.  Fills q,
** points and transmission angles; velocities and accelerations are zeroed.
** Returns 0; -1 with the reason in err when the pose cannot be reached (no
** convergence, stroke outside the device limits, a transmission angle under
** 20 degrees).
*/
int kx_kin_solve_knee(const kx_model *m, double theta, const double *guess,
                      kx_pose *out, char *err, size_t errsz);

/*
** kx_kin_solve_knee along a motion, faster: the pose in closed form (circle
** intersections) on the guess's branch (each loop's meeting point nearer
** the guess's), held to the same convergence test as Newton-Raphson (which
** iterates on when it fails).  The same pose to the last few bits; when the
** branch is not clear (the guess far from both), kx_kin_solve_knee from the
** guess.  For the runner's command; the reference keeps kx_kin_solve_knee,
** whose results are fixed to the bit by the goldens' tie-breaks.
*/
int kx_kin_track_knee(const kx_model *m, double theta, const double guess[KX_NQ],
                      kx_pose *out, char *err, size_t errsz);

/*
** Closed-form assembly for a knee angle (circle intersections), on the
** branch of the paper's assembly: F left of E->G, C right of B->D (seen with
** y up).  Gives q without checking the device limits; used to seed
** Newton-Raphson.  Returns -1 when the linkage cannot close.
*/
int kx_kin_assemble(const kx_model *m, double theta, double q[KX_NQ],
                    char *err, size_t errsz);

/*
** Newton-Raphson on eq. (8) at knee theta from q (in: the guess, out: the
** closed loops), with no device-limit check: the continuation of a design
** (kx_design) steps the lengths with it.  Returns 0, or -1 with the reason
** (q unchanged).
*/
int kx_kin_close_knee(const kx_model *m, double theta, double q[KX_NQ],
                      char *err, size_t errsz);

/* kx_kin_solve_knee for a given actuator stroke S1 (m). */
int kx_kin_solve_stroke(const kx_model *m, double s1, const double *guess,
                        kx_pose *out, char *err, size_t errsz);

/*
** Velocities and accelerations of all coordinates from the Jacobian and its
** time derivative (exact), for the pose in *p and the knee's velocity and
** acceleration (rad/s, rad/s^2).  Returns 0, or -1 at a singular pose.
*/
int kx_kin_rates_knee(const kx_model *m, kx_pose *p, double theta_d,
                      double theta_dd, char *err, size_t errsz);

/* Same, driven by the stroke's velocity and acceleration (m/s, m/s^2). */
int kx_kin_rates_stroke(const kx_model *m, kx_pose *p, double s1_d,
                        double s1_dd, char *err, size_t errsz);

/* Points O..I for coordinates q. */
void kx_kin_points(const kx_model *m, const double q[KX_NQ],
                   double pt[KX_NPOINT][2]);

/* The element frame of body id (0..7) for a pose with rates filled. */
void kx_kin_frame(const kx_model *m, const kx_pose *p, int body,
                  kx_frame_state *out);

/* Residual of eq. (8) (its first six rows, m) at q: max |E_i|. */
double kx_kin_residual(const kx_model *m, const double q[KX_NQ]);

/* Wraps an angle to (-pi, pi]. */
/* kx_wrap_angle: kx_base.h */

#endif
