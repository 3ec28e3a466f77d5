/*
** kx_sim — the Bullet 3.24 multibody simulation of the linkage (C API
** over the project's only C++ file, kx_sim.cpp).
**
** World = thigh frame (fixed), z out of the plane, gravity -y with
** magnitude model->gravity.  Layouts (model->solver.layout):
**   KX_LAYOUT_CHAINS  four fixed-base multibodies, one per open chain:
**                     {cylinder 1 -> rod 2} (revolute z at O, prismatic
**                     along the cylinder's x), {rocker 3 -> coupler 4}
**                     (revolute B, revolute C), {rocker 5 -> link 6}
**                     (revolute E, revolute F), {tibia 7} (revolute H);
**                     loops closed between the multibodies at A (2-3),
**                     D (4-5), G (6-7) by planar point-to-point
**                     constraints (btMultiBodyPoint2Point's x and y rows;
**                     its z row is identically redundant in a planar
**                     mechanism, see kx_sim.cpp).
**   KX_LAYOUT_SINGLE  one fixed-base multibody with the same seven links
**                     and the three closures inside it (kept to show why the
**                     chains layout is needed: PGS does not converge on it,
**                     MLCP gets it wrong).
** Solver (model->solver.solver): btMultiBodyMLCPConstraintSolver with
** btDantzigSolver or btLemkeSolver, or the plain btMultiBodyConstraintSolver
** (PGS); solverInfo m_globalCfm = cfm, m_erp = m_erp2 = erp,
** m_numIterations = iterations.  Link damping 0, no sleeping, every link has
** a collider with collision mask 0.  Link mass properties come from
** model->body[1..7] (element 7 includes the limb load when it is on); a
** full inertia tensor is handled by giving each Bullet link its principal
** axes.
**
** Actuator: btMultiBodyJointMotor on the prismatic joint, maximum impulse =
** force limit x dt (model->limits.force_max until kx_sim_set_force_limit).
** Each kx_sim_step takes the position target S1(t_n) and the velocity
** target (S1(t_{n+1}) - S1(t_n))/dt, so the joint lands on S1(t_{n+1}).
**
** Time discretization.  The state before step n holds positions at t_n and
** joint velocities at t_n - dt/2 (Bullet integrates v then q).  The
** impulses solved in step n belong to t_n, so kx_sim_step reports the
** sample at t_n (the START of the step it has just taken): forces from the
** step's impulses / dt, positions at t_n, velocities as the mean of the
** half-step velocities before and after, link accelerations as the central
** second difference of the links' centre-of-mass positions at t_{n-1},
** t_n, t_{n+1}.
**
** Pre-roll: NOT inside.  model->solver.preroll_steps is for the caller: to
** compare from t0, create the sim at t0 - preroll*dt and discard the first
** preroll samples (kx_sim_step's out may be NULL).
**
** Reactions (N, thigh frame) are computed from the closure impulses
** (getAppliedImpulse(i)/dt is the world-frame force on the constraint's
** body B, -lambda on body A; body A is the lower-numbered element) and the
** Newton-Euler force balance of each link, not from btMultiBodyJointFeedback
** (wrong in 3.24).  Sign convention: the force at a joint acting on the
** higher-numbered element from the lower-numbered one (thigh frame = 0):
** O on 1 from thigh, A on 3 from 2, B on 3 from thigh, C on 4 from 3,
** D on 5 from 4, E on 5 from thigh, F on 6 from 5, G on 7 from 6,
** H on 7 from thigh.
**
** Every entry point catches all C++ exceptions and reports them in err.
*/
#ifndef KX_SIM_H
#define KX_SIM_H

#include <stddef.h>
#include "kx_model.h"
#include "kx_kin.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Joints of the reaction readout: enum kx_joint (kx_model.h). */

/* Loop closures, in the order of kx_sim_out.loop_err. */
enum kx_sim_loop { KX_SIM_LOOP_A, KX_SIM_LOOP_D, KX_SIM_LOOP_G, KX_SIM_NLOOP };

/* One sample, all at t = t_n (see the time discretization above). */
typedef struct kx_sim_out {
    double t;                       /* s */
    double actuator_force;          /* N, motor impulse / dt; > 0 pushes A away from O */
    int saturated;                  /* 1 if |force| reached the force limit */
    double s1, s1_vel;              /* m, m/s */
    double knee, knee_vel;          /* theta = -pi/2 - phi7 from the tibia, rad, rad/s */
    double q[KX_NQ];                /* simulated coordinates, kx_pose layout, angles wrapped */
    double qd[KX_NQ];               /* their rates */
    double pt[KX_NPOINT][2];        /* O..I in the thigh frame, m: O,A from the rod chain
                                       (A on the rod), B,C on 3, D on the coupler 4,
                                       E,F on 5, G,H,I on the tibia 7 */
    double loop_err[KX_SIM_NLOOP];  /* closure gaps |A2-A3|, |D4-D5|, |G6-G7|, m */
    double loop_err_max;            /* m */
    double reaction[KX_NJOINT][2]; /* N, thigh frame, convention above */
    int fallbacks;                  /* MLCP failures that fell back to PGS so far */
    /* issue 13, a drive with a rotor (model->rotor_mass > 0; else 0): */
    double motor_force;             /* N, the motor's row (the thrust) */
    double rotor_force;             /* N, the rotor's inertial force m_r dv/dt on the slide */
    double slide_force;             /* N, the external slide force of the step (-friction) */
    double s1_vel_half;             /* m/s, the slide speed at t_n + dt/2 */
} kx_sim_out;

typedef struct kx_sim kx_sim;

/*
** Builds the Bullet world for the model.  start: the pose at t0 (joint
** positions from start->q); start_half_back: the pose at t0 - dt/2 (joint
** velocities from its qd).  dt and the solver settings come from
** model->solver; the model must outlive the sim.  Returns 0, or -1 with the
** reason in err (bad mass properties or settings, out of memory, a Bullet
** exception).
*/
int kx_sim_create(const kx_model *m, double t0, const kx_pose *start,
                  const kx_pose *start_half_back, kx_sim **out,
                  char *err, size_t errsz);

/*
** One step from t_n to t_n + dt with the motor's position target
** s1_target = S1(t_n) and velocity target s1_vel_target =
** (S1(t_{n+1}) - S1(t_n))/dt.  Fills *out (may be NULL) with the sample at
** t_n.  Returns 0, or -1 with the reason in err (a Bullet exception or a
** non-finite state; the sim should then be destroyed).
*/
int kx_sim_step(kx_sim *s, double s1_target, double s1_vel_target,
                kx_sim_out *out, char *err, size_t errsz);

/*
** Patient and thigh (issue 12).  kx_sim_set_knee_torque: a torque tau
** (N m, flexing positive, i.e. a -z moment on element 7 from the thigh, its
** reaction on the thigh) applied during the next step only.
** kx_sim_set_hip: the thigh's hip flexion psi (rad) for the next steps:
** gravity in the thigh frame becomes g (-sin psi, -cos psi) (0: the
** paper's -y).  kx_sim_knee_now: the knee angle at t_n and its rate at
** t_n - dt/2 (the state the next step starts from), rad and rad/s.
*/
void kx_sim_set_knee_torque(kx_sim *s, double tau);
void kx_sim_set_hip(kx_sim *s, double psi);
/*
** A moving thigh: psi and its rates at t_n for the next step.  Besides the
** rotated gravity, every element gets the frame's fictitious force at its
** CoM, -m (psi'' z x r + psi' z x (psi' z x r) + 2 psi' z x v) (r, v its CoM
** position and velocity in the thigh frame at t_n; v by the second-order
** backward difference of the CoM positions), and the moment -Izz psi'',
** as external forces on the fixed-base multibodies (a fixed base cannot be
** moved consistently).  The reactions are corrected for them.
*/
void kx_sim_set_frame(kx_sim *s, double psi, double psi_d, double psi_dd);
void kx_sim_knee_now(const kx_sim *s, double *theta, double *theta_vel_half);

/*
** Control `free` (issue 13): with free_joint = 1 the prismatic joint is
** unactuated from the next step on (the motor's impulse bound is 0, so its
** force is 0 and the step's targets are ignored); Bullet integrates the
** mechanism forward under gravity, the knee torque and the frame's forces.
** 0 restores the position servo (give it targets from the measured state).
*/
void kx_sim_set_free(kx_sim *s, int free_joint);

/*
** A force-controlled drive (control impedance / transparent, issue 13):
** with the joint free (kx_sim_set_free(s, 1)), the force F (N, > 0 pushes A
** away from O, i.e. along + S1) acts on the prismatic joint during the next
** step only (between the cylinder and the rod, as the motor's).  The
** sample's actuator_force is F; saturated when |F| reaches the force limit
** (the caller limits F).  Ignored while the servo is on.
*/
void kx_sim_set_actuator_force(kx_sim *s, double force);

/*
** The drive (issue 13).  With model->rotor_mass > 0 the sim holds the
** drive's rotor: a fixed-base body spinning about z with inertia J, geared
** to the prismatic joint by a btMultiBodyGearConstraint (w = G dS1/dt), so
** the slide sees J G^2 along its own axis only (no gravity, no transverse
** inertia).  actuator_force is then the net force of the drive on the
** linkage: motor row + gear row + the slide force; motor_force is the motor
** row (the thrust), rotor_force the rotor's inertial force.
** kx_sim_set_slide_force: a force along the slide (N, + as the actuator's)
** for the next step only (the friction, -F_fric(v)).
*/
void kx_sim_set_slide_force(kx_sim *s, double f);
/* The slide speed the next step starts from (t_n - dt/2), m/s. */
double kx_sim_slide_vel(const kx_sim *s);

/* Sets the actuator force limit (N, > 0) from the next step on. */
void kx_sim_set_force_limit(kx_sim *s, double f_max);

/* Time of the next step's start t_n, s. */
double kx_sim_time(const kx_sim *s);

/* Steps taken so far. */
long kx_sim_steps(const kx_sim *s);

/* MLCP fallbacks to PGS so far (0 for the PGS solver). */
int kx_sim_fallbacks(const kx_sim *s);

void kx_sim_destroy(kx_sim *s);

#ifdef __cplusplus
}
#endif

#endif
