/*
** kx_sim — the Bullet multibody simulation of the linkage; the project's
** only C++ translation unit.  The contract is in kx_sim.h.
**
** Bullet link frames: Bullet wants each link's frame at its centre of mass
** with a diagonal inertia, so link e's frame is the element frame e
** translated to the CoM c_e and rotated by R_p[e], the principal axes of the
** element-frame inertia (identity when the tensor is already diagonal):
**   x_world = p_e + Rz(phi_e) (c_e + R_p[e] x_link).
** Joint coordinates: base-attached revolutes (1 at O, 3 at B, 5 at E,
** 7 at H) carry the absolute angle phi_e; the child revolutes carry the
** relative angle (4: phi4 - phi3 at C, 6: phi6 - phi5 at F); the prismatic
** joint carries S1 (A = O + (S1 + L2) x1).
*/
#include "kx_sim.h"
#include "kx_base.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <stdexcept>

/* Bullet's headers are not -Wextra clean (unused parameters). */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyGearConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <BulletDynamics/Featherstone/btMultiBodyMLCPConstraintSolver.h>
#include <BulletDynamics/MLCPSolvers/btDantzigSolver.h>
#include <BulletDynamics/MLCPSolvers/btLemkeSolver.h>
#pragma GCC diagnostic pop

#ifndef BT_USE_DOUBLE_PRECISION
#error "kx_sim needs Bullet in double precision (pkg-config bullet-float64)"
#endif

namespace {

/* Bound on the closures' impulse (N s): large enough never to be active. */
const double kClosureImpulseMax = 1e12;

/*
** The bound the bilateral rows (closures, gear) get: with Dantzig an
** infinite one, which btSolveDantzigLCP recognises (lo = -inf, hi = +inf)
** and moves into its initial block, solved by one LDLT factorization
** instead of index-by-index pivoting -- the same solution of the same MLCP
** (a finite bound is never active), about 40 % of the solve's instructions.
** Lemke turns the bounds into an LCP of twice the size (hi + B b), which
** needs them finite; PGS clamps to them either way.  The single layout
** (kept to show that the MLCP cannot handle closures inside one
** multibody) keeps the finite bound: there the pivoting Dantzig blows up
** and reports it (a fallback to PGS each step), where the factorization
** gives a silently wrong answer.
*/
double bilateral_bound(const kx_solver *so)
{
    return so->solver == KX_SOLVER_DANTZIG && so->layout == KX_LAYOUT_CHAINS
               ? double(BT_INFINITY) : kClosureImpulseMax;
}

enum { MB_MAX = 4 };

/* The element each point of kx_sim_out.pt is read from. */
const int kPointElem[KX_NPOINT] = {1, 2, 3, 3, 4, 5, 5, 7, 7, 7};

struct Element {
    int mb;            /* multibody index */
    int link;          /* link index in it */
    int parent;        /* parent element (0 = base/thigh) */
    btMatrix3x3 rp;    /* principal axes in the element frame (columns) */
    btVector3 com;     /* CoM in the element frame, m */
    double mass;       /* kg */
};

/*
** The world without collision detection.  Every collider is added with
** collision mask 0 (they exist only so the island manager hands the
** multibody constraints to the solver), so the broadphase never pairs
** anything and the narrowphase never runs: the results are the same with
** and without it, bit for bit.  What it still cost per step was the AABB
** update of every collider and the broadphase's tree maintenance, about 2 %
** of a session (callgrind).  A collider that should collide would need the
** base class's performDiscreteCollisionDetection back.
*/
class NoContactWorld : public btMultiBodyDynamicsWorld {
public:
    using btMultiBodyDynamicsWorld::btMultiBodyDynamicsWorld;
    void performDiscreteCollisionDetection() override {}

protected:
    /*
    ** btMultiBodyDynamicsWorld's version adds predictMultiBodyTransforms:
    ** each multibody's positions one step ahead, written into its
    ** colliders' interpolation transforms, which only collision detection
    ** (continuous, predictive contacts) reads.  Nothing reads them here (no
    ** collision detection, the sample is read from the colliders' world
    ** transforms), so it is left out: bit-identical results, about 4 % of a
    ** session's instructions.  There are no rigid bodies, but the base
    ** class's part stays.
    */
    void predictUnconstraintMotion(btScalar timeStep) override
    {
        btDiscreteDynamicsWorld::predictUnconstraintMotion(timeStep);
    }
};

enum { kMaxDofs = 8 };

/*
** v[dof] = the velocity of world point p (rigid with `link`) per unit rate
** of each dof on the path from the link to the base, w[dof] the link's
** angular velocity per unit rate (w may be NULL); 0 for the other dofs.
** For joint dof d of link l, with a, b its motion axes (Bullet's axisTop,
** axisBottom) rotated to the world by l's m_cachedWorldTransform and c_l
** that link's CoM: a x (p - c_l) + b and a (revolute), b and 0
** (prismatic) -- what fillConstraintJacobianMultiDof computes in the link
** frames.  Revolute and prismatic joints only (all kx_sim builds).
*/
void point_rates(const btMultiBody *mb, int link, const btVector3 &p, btVector3 *v, btVector3 *w)
{
    for (int d = 0; d < mb->getNumDofs(); d++) {
        v[d].setValue(0, 0, 0);
        if (w) w[d].setValue(0, 0, 0);
    }
    for (int l = link; l != -1; l = mb->getParent(l)) {
        const btMultibodyLink &k = mb->getLink(l);
        const btMatrix3x3 &R = k.m_cachedWorldTransform.getBasis();
        btVector3 b = R * k.getAxisBottom(0);
        if (k.m_jointType == btMultibodyLink::eRevolute) {
            btVector3 a = R * k.getAxisTop(0);
            v[k.m_dofOffset] = a.cross(p - k.m_cachedWorldTransform.getOrigin()) + b;
            if (w) w[k.m_dofOffset] = a;
        } else {
            v[k.m_dofOffset] = b;
        }
    }
}

/*
** The joint-space response of one multibody to unit joint impulses,
** computed once per step and shared by the closures on it:
** col[j] = calcAccelerationDeltasMultiDof(e_{6+j}), i.e. column j of M^-1
** in Bullet's velocity-vector layout (6 base entries, which are 0 for a
** fixed base, then the dofs).  calcAccelerationDeltasMultiDof is linear in
** its force and ignores the base part for a fixed base, so the response to
** a row's Jacobian J is sum_j J[6+j] col[j]: each multibody costs ndof
** calls a step instead of one call per row and body (the closures' rows
** were 12 calls a step, the columns are 7).  The ABA data it uses
** (articulated inertias of the step) are fixed from solveExternalForces on.
** For up to 2 dofs (every multibody of the chains layout) the columns come
** from the mass matrix instead (columns_direct; checked against
** calcAccelerationDeltasMultiDof on the 60 s session and a drive +
** impedance session: at most 1.1e-14 of the column's diagonal apart).
*/
class Response {
public:
    void init(btMultiBody *mb, const long *stamp)
    {
        m_mb = mb;
        m_stamp = stamp;
        m_have = -1;
        int n = mb->getNumDofs() + 6;
        m_col.resize(mb->getNumDofs() * n);
        m_unit.resize(n);
    }
    btMultiBody *body() const { return m_mb; }
    /* out = M^-1 jac (length ndof + 6) for the current step */
    void apply(const btScalar *jac, btScalar *out, btMultiBodyJacobianData &data)
    {
        int nd = m_mb->getNumDofs(), n = nd + 6;
        if (m_have != *m_stamp) {
            if (nd <= 2) {
                columns_direct();
            } else {
                for (int i = 0; i < n; i++) m_unit[i] = 0;
                for (int j = 0; j < nd; j++) {
                    m_unit[6 + j] = 1;
                    m_mb->calcAccelerationDeltasMultiDof(&m_unit[0], &m_col[j * n],
                                                         data.scratch_r, data.scratch_v);
                    m_unit[6 + j] = 0;
                }
            }
            m_have = *m_stamp;
        }
        /* the base entries of every column are 0 (a fixed base) */
        for (int i = 0; i < n; i++) out[i] = 0;
        for (int j = 0; j < nd; j++) {
            btScalar f = jac[6 + j];
            if (f == 0) continue;
            const btScalar *c = &m_col[j * n];
            for (int i = 6; i < n; i++) out[i] += f * c[i];
        }
    }

private:
    /*
    ** The columns from the joint-space mass matrix, for up to 2 dofs:
    ** M_jk = sum over links i of m_i v_ij . v_ik + w_ij . I_i w_ik (v, w the
    ** CoM's velocity and the angular velocity per unit rate, point_rates;
    ** I_i = R_i diag(d_i) R_i^T the link's inertia in the world), inverted
    ** in closed form.  The same matrix calcAccelerationDeltasMultiDof
    ** applies (M^-1 from the articulated-body factorization), to rounding,
    ** at an eighth of its cost.
    */
    void columns_direct()
    {
        const int nd = m_mb->getNumDofs(), n = nd + 6;
        double M[2][2] = {{0, 0}, {0, 0}};
        for (int i = 0; i < m_mb->getNumLinks(); i++) {
            const btTransform &T = m_mb->getLink(i).m_cachedWorldTransform;
            btVector3 v[kMaxDofs], w[kMaxDofs], wl[kMaxDofs];
            point_rates(m_mb, i, T.getOrigin(), v, w);
            const btVector3 &d = m_mb->getLinkInertia(i);
            double m = m_mb->getLinkMass(i);
            for (int j = 0; j < nd; j++) wl[j] = T.getBasis().transpose() * w[j];
            for (int j = 0; j < nd; j++)
                for (int k = 0; k < nd; k++)
                    M[j][k] += m * v[j].dot(v[k]) + wl[j].dot(d * wl[k]);
        }
        double inv[2][2];
        if (nd == 1) {
            inv[0][0] = 1.0 / M[0][0];
        } else {
            double det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
            inv[0][0] = M[1][1] / det;
            inv[0][1] = -M[0][1] / det;
            inv[1][0] = -M[1][0] / det;
            inv[1][1] = M[0][0] / det;
        }
        for (int j = 0; j < nd; j++) {
            btScalar *c = &m_col[j * n];
            for (int i = 0; i < 6; i++) c[i] = 0;
            for (int k = 0; k < nd; k++) c[6 + k] = inv[k][j];
        }
    }

    btMultiBody *m_mb = nullptr;
    const long *m_stamp = nullptr;
    long m_have = -1;
    btAlignedObjectArray<btScalar> m_col, m_unit;
};

/*
** A point-to-point closure with the two in-plane rows only.
**
** The mechanism is planar in every configuration kx_sim builds: every
** revolute joint (1 at O, 3 at B, 4 at C, 5 at E, 6 at F, 7 at H, the
** drive's rotor) turns about the world z axis and the prismatic joint
** (rod 2 in cylinder 1) slides along the cylinder's x axis, which lies in
** the plane; the bases are fixed at the identity.  Every link therefore
** moves in the plane (angular velocity along z, linear velocity in x-y),
** whatever the loads: gravity (-g sin psi, -g cos psi, 0), the moving
** thigh's fictitious forces (fx, fy, 0) and moments (0, 0, Mz), the knee
** torque, the actuator/slide forces and the motor/gear rows act on the
** joint coordinates only, and a joint coordinate can only move the links
** in the plane.  So a closure's z row has an identically zero Jacobian
** (no joint velocity changes the z gap): Bullet's btMultiBodyPoint2Point
** solves it to lambda_z = 0 (with m_globalCfm as its only diagonal) and
** pays for it a third of the closure's rows (Jacobian, response, MLCP
** size).
**
** The rows are those of Bullet 3.24's btMultiBodyPoint2Point::
** createConstraintRows + btMultiBodyConstraint::fillMultiBodyConstraint
** (the multibody-multibody case: links >= 0, no angular part, relaxation
** 1, not friction; every field of the solver row set as there), rows x
** and y only, with three shortcuts that change rounding only:
**  - the pivots' world positions from the links' m_cachedWorldTransform
**    (set by forwardKinematics at the start of the step's
**    solveExternalForces), once for both rows;
**  - the Jacobian in the world frame from the same transforms: for each
**    joint on the path from the link to the base, with a, b the joint's
**    motion axes (Bullet's axisTop, axisBottom) rotated to the world and r
**    the point minus the joint's link CoM, the point's velocity per unit
**    joint rate is a x r + b (revolute), b (prismatic) -- what
**    fillConstraintJacobianMultiDof computes in the link frames; the row's
**    entry is its component along the row's normal;
**  - the response M^-1 J from the per-step columns (class Response).
** The rows' impulses are getAppliedImpulse(0) (x) and (1) (y), world
** frame, the force on body B (as btMultiBodyPoint2Point's first two rows).
*/
class PlanarPoint2Point : public btMultiBodyConstraint {
    /* What the two rows assume, checked when a closure is made (the link
    ** transforms are those of the built pose): a fixed base, and every joint
    ** a 1-dof revolute about world z or a prismatic along the x-y plane,
    ** so every point moves in the plane and the z row is identically 0. */
    static bool planar(const btMultiBody *mb)
    {
        if (!mb->hasFixedBase()) return false;
        for (int l = 0; l < mb->getNumLinks(); l++) {
            const btMultibodyLink &k = mb->getLink(l);
            const btMatrix3x3 &R = k.m_cachedWorldTransform.getBasis();
            if (k.m_jointType == btMultibodyLink::eRevolute) {
                btVector3 a = R * k.getAxisTop(0);
                if (fabs(a.x()) > 1e-12 || fabs(a.y()) > 1e-12) return false;
            } else if (k.m_jointType == btMultibodyLink::ePrismatic) {
                btVector3 b = R * k.getAxisBottom(0);
                if (fabs(b.z()) > 1e-12) return false;
            } else {
                return false;   /* point_rates knows these two joint types only */
            }
        }
        return true;
    }

public:
    PlanarPoint2Point(Response *ra, int linkA, Response *rb, int linkB,
                      const btVector3 &pivotInA, const btVector3 &pivotInB)
        : btMultiBodyConstraint(ra->body(), rb->body(), linkA, linkB, 2, false,
                                MULTIBODY_CONSTRAINT_POINT_TO_POINT),
          m_respA(ra), m_respB(rb), m_pivotInA(pivotInA), m_pivotInB(pivotInB)
    {
        if (ra->body()->getNumDofs() > kMaxDofs || rb->body()->getNumDofs() > kMaxDofs ||
            linkA < 0 || linkB < 0)
            throw std::length_error("PlanarPoint2Point: a closure on a base or a multibody "
                                    "of more than 8 dofs");
        if (!planar(ra->body()) || !planar(rb->body()))
            throw std::invalid_argument("PlanarPoint2Point: a multibody that is not planar "
                                        "(a floating base, a joint neither revolute about "
                                        "world z nor prismatic in the x-y plane)");
        m_data.resize(2); /* the applied impulses */
    }
    void finalizeMultiDof() override {}
    int getIslandIdA() const override { return island(m_bodyA, m_linkA); }
    int getIslandIdB() const override { return island(m_bodyB, m_linkB); }
    void debugDraw(btIDebugDraw *) override {}
    void createConstraintRows(btMultiBodyConstraintArray &rows, btMultiBodyJacobianData &data,
                              const btContactSolverInfo &info) override
    {
        const btTransform &ta = m_bodyA->getLink(m_linkA).m_cachedWorldTransform;
        const btTransform &tb = m_bodyB->getLink(m_linkB).m_cachedWorldTransform;
        btVector3 pa = ta * m_pivotInA, pb = tb * m_pivotInB;
        /* point velocities per unit joint rate, world frame */
        btVector3 va[kMaxDofs], vb[kMaxDofs];
        point_rates(m_bodyA, m_linkA, pa, va, nullptr);
        point_rates(m_bodyB, m_linkB, pb, vb, nullptr);
        for (int i = 0; i < 2; i++) {
            btMultiBodySolverConstraint &row = rows.expandNonInitializing();
            row.m_orgConstraint = this;
            row.m_orgDofIndex = i;
            row.m_angularComponentA.setValue(0, 0, 0);
            row.m_angularComponentB.setValue(0, 0, 0);
            row.m_solverBodyIdA = data.m_fixedBodyId;
            row.m_solverBodyIdB = data.m_fixedBodyId;
            btVector3 n(0, 0, 0);
            n[i] = -1;
            fill(row, data, i, n, pa, pb, ta.getOrigin(), tb.getOrigin(), va, vb, info);
        }
    }

private:
    static int island(btMultiBody *mb, int link)
    {
        const btMultiBodyLinkCollider *c = link < 0 ? mb->getBaseCollider()
                                                    : mb->getLink(link).m_collider;
        return c ? c->getIslandTag() : -1;
    }

    /* one body's side of a row: the Jacobian (normal nrm), its response,
       the solver indices */
    static void side(btMultiBody *mb, Response *resp, const btVector3 &p, const btVector3 &nrm,
                     int comp, double sign, const btVector3 *v, btMultiBodyJacobianData &data,
                     int &dvIndex, int &jacIndex)
    {
        const int ndof = mb->getNumDofs() + 6;
        dvIndex = mb->getCompanionId();
        if (dvIndex < 0) {
            dvIndex = data.m_deltaVelocities.size();
            mb->setCompanionId(dvIndex);
            data.m_deltaVelocities.resize(data.m_deltaVelocities.size() + ndof);
        }
        jacIndex = data.m_jacobians.size();
        data.m_jacobians.resize(data.m_jacobians.size() + ndof);
        data.m_deltaVelocitiesUnitImpulse.resize(data.m_deltaVelocitiesUnitImpulse.size() + ndof);
        btScalar *jac = &data.m_jacobians[jacIndex];
        btVector3 omega = (p - mb->getBasePos()).cross(nrm);
        jac[0] = omega[0];
        jac[1] = omega[1];
        jac[2] = omega[2];
        jac[3] = nrm[0];
        jac[4] = nrm[1];
        jac[5] = nrm[2];
        for (int d = 0; d < ndof - 6; d++) jac[6 + d] = sign * v[d][comp];
        resp->apply(jac, &data.m_deltaVelocitiesUnitImpulse[jacIndex], data);
    }

    void fill(btMultiBodySolverConstraint &row, btMultiBodyJacobianData &data, int comp,
              const btVector3 &n, const btVector3 &pa, const btVector3 &pb,
              const btVector3 &comA, const btVector3 &comB, const btVector3 *va,
              const btVector3 *vb, const btContactSolverInfo &info)
    {
        row.m_multiBodyA = m_bodyA;
        row.m_multiBodyB = m_bodyB;
        row.m_linkA = m_linkA;
        row.m_linkB = m_linkB;
        /* n = -e_comp: body A's entries are n . v = -v[comp], body B's
           (normal -n) +v[comp] */
        side(m_bodyA, m_respA, pa, n, comp, -1.0, va, data, row.m_deltaVelAindex, row.m_jacAindex);
        row.m_relpos1CrossNormal = (pa - comA).cross(n);
        row.m_contactNormal1 = n;
        side(m_bodyB, m_respB, pb, -n, comp, 1.0, vb, data, row.m_deltaVelBindex, row.m_jacBindex);
        row.m_relpos2CrossNormal = -(pb - comB).cross(n);
        row.m_contactNormal2 = -n;

        const int ndofA = m_bodyA->getNumDofs() + 6, ndofB = m_bodyB->getNumDofs() + 6;
        const btScalar *jacA = &data.m_jacobians[row.m_jacAindex];
        const btScalar *jacB = &data.m_jacobians[row.m_jacBindex];
        const btScalar *dA = &data.m_deltaVelocitiesUnitImpulse[row.m_jacAindex];
        const btScalar *dB = &data.m_deltaVelocitiesUnitImpulse[row.m_jacBindex];
        btScalar denom = 0, rel_vel = 0;
        {
            /* the responses' base entries are 0 (fixed bases) */
            btScalar d0 = 0, d1 = 0;
            for (int i = 6; i < ndofA; i++) d0 += jacA[i] * dA[i];
            for (int i = 6; i < ndofB; i++) d1 += jacB[i] * dB[i];
            denom = d0 + d1;
        }
        row.m_jacDiagABInv = denom > SIMD_EPSILON ? btScalar(1) / denom : btScalar(0);
        const btScalar *velA = m_bodyA->getVelocityVector();
        const btScalar *velB = m_bodyB->getVelocityVector();
        for (int i = 0; i < ndofA; i++) rel_vel += velA[i] * jacA[i];
        for (int i = 0; i < ndofB; i++) rel_vel += velB[i] * jacB[i];
        row.m_friction = 0;
        row.m_appliedImpulse = 0;
        row.m_appliedPushImpulse = 0;
        btScalar posError = (pa - pb).dot(n);
        btScalar positional = -posError * info.m_erp / info.m_timeStep;
        row.m_rhs = positional * row.m_jacDiagABInv + (0 - rel_vel) * row.m_jacDiagABInv;
        row.m_rhsPenetration = 0;
        row.m_cfm = 0;
        row.m_lowerLimit = -m_maxAppliedImpulse;
        row.m_upperLimit = m_maxAppliedImpulse;
    }

    Response *m_respA, *m_respB;
    btVector3 m_pivotInA, m_pivotInB;
};

/*
** The actuator: Bullet 3.24's btMultiBodyJointMotor (its targets, gains,
** erp, rhs clamp and impulse bound, setters and getAppliedImpulse as
** they are), with createConstraintRows filling its one row from the
** per-step responses (class Response) instead of fillMultiBodyConstraint,
** which calls calcAccelerationDeltasMultiDof twice for it (for its unit
** Jacobian on the joint's dof, and for the all-zero one of its second
** body, the same multibody).  The row is otherwise the one
** btMultiBodyJointMotor::createConstraintRows + fillMultiBodyConstraint
** build: rhs = (target - J v) / (J M^-1 J^T) with the motor's target
** velocity kp erp (x* - x)/dt + v + kd (v* - v) clamped to the rhs clamp,
** bounds -+ the maximum impulse, no row at all when that is 0 (free).
** For one dof of a revolute or prismatic joint, one multibody.
*/
class ColumnMotor : public btMultiBodyJointMotor {
public:
    ColumnMotor(Response *resp, int link, btScalar maxImpulse)
        : btMultiBodyJointMotor(resp->body(), link, 0, 0.0, maxImpulse), m_resp(resp)
    {
    }
    void createConstraintRows(btMultiBodyConstraintArray &rows, btMultiBodyJacobianData &data,
                              const btContactSolverInfo &info) override
    {
        if (m_numDofsFinalized != m_jacSizeBoth) finalizeMultiDof();
        if (m_numDofsFinalized != m_jacSizeBoth) return;
        if (m_maxAppliedImpulse == 0.f) return;
        btMultiBody *mb = m_bodyA;
        const btMultibodyLink &link = mb->getLink(m_linkA);
        btScalar x = mb->getJointPosMultiDof(m_linkA)[0];
        btScalar v = mb->getJointVelMultiDof(m_linkA)[0];
        btScalar target = m_kp * (m_erp * (m_desiredPosition - x) / info.m_timeStep) + v +
                          m_kd * (m_desiredVelocity - v);
        if (target > m_rhsClamp) target = m_rhsClamp;
        if (target < -m_rhsClamp) target = -m_rhsClamp;

        btMultiBodySolverConstraint &row = rows.expandNonInitializing();
        row.m_orgConstraint = this;
        row.m_orgDofIndex = 0;
        row.m_multiBodyA = mb;
        row.m_multiBodyB = m_bodyB;
        row.m_linkA = m_linkA;
        row.m_linkB = m_linkB;
        row.m_solverBodyIdA = data.m_fixedBodyId;
        row.m_solverBodyIdB = data.m_fixedBodyId;
        row.m_angularComponentA.setValue(0, 0, 0);
        row.m_angularComponentB.setValue(0, 0, 0);
        const int ndof = mb->getNumDofs() + 6;
        row.m_deltaVelAindex = mb->getCompanionId();
        if (row.m_deltaVelAindex < 0) {
            row.m_deltaVelAindex = data.m_deltaVelocities.size();
            mb->setCompanionId(row.m_deltaVelAindex);
            data.m_deltaVelocities.resize(data.m_deltaVelocities.size() + ndof);
        }
        row.m_deltaVelBindex = row.m_deltaVelAindex; /* body B is the same multibody */
        /* A: the unit Jacobian copied from the motor's; B: zeros (resize
           zero-fills) */
        row.m_jacAindex = data.m_jacobians.size();
        row.m_jacBindex = row.m_jacAindex + ndof;
        data.m_jacobians.resize(data.m_jacobians.size() + 2 * ndof);
        data.m_deltaVelocitiesUnitImpulse.resize(data.m_deltaVelocitiesUnitImpulse.size() + 2 * ndof);
        btScalar *jac = &data.m_jacobians[row.m_jacAindex];
        const btScalar *jacOrg = jacobianA(0);
        for (int i = 0; i < ndof; i++) jac[i] = jacOrg[i];
        btScalar *dA = &data.m_deltaVelocitiesUnitImpulse[row.m_jacAindex];
        m_resp->apply(jac, dA, data);
        btScalar denom = 0, rel_vel = 0;
        const btScalar *vel = mb->getVelocityVector();
        for (int i = 0; i < ndof; i++) {
            denom += jac[i] * dA[i];
            rel_vel += vel[i] * jac[i];
        }
        row.m_jacDiagABInv = denom > SIMD_EPSILON ? btScalar(1) / denom : btScalar(0);
        row.m_friction = 0;
        row.m_appliedImpulse = 0;
        row.m_appliedPushImpulse = 0;
        row.m_rhs = btScalar(0) * row.m_jacDiagABInv + (target - rel_vel) * row.m_jacDiagABInv;
        row.m_rhsPenetration = 0;
        row.m_cfm = 0;
        row.m_lowerLimit = -m_maxAppliedImpulse;
        row.m_upperLimit = m_maxAppliedImpulse;
        const btMatrix3x3 &R = link.m_cachedWorldTransform.getBasis();
        if (link.m_jointType == btMultibodyLink::eRevolute) {
            btVector3 axis = R * link.m_axes[0].m_topVec;
            row.m_contactNormal1.setZero();
            row.m_contactNormal2.setZero();
            row.m_relpos1CrossNormal = axis;
            row.m_relpos2CrossNormal = -axis;
        } else {
            btVector3 axis = R * link.m_axes[0].m_bottomVec;
            row.m_contactNormal1 = axis;
            row.m_contactNormal2 = -axis;
            row.m_relpos1CrossNormal.setZero();
            row.m_relpos2CrossNormal.setZero();
        }
    }

private:
    Response *m_resp;
};

} /* namespace */

struct kx_sim {
    const kx_model *m;
    double dt;
    double t0;          /* time at creation */
    double t;           /* t_n = t0 + steps dt */
    long steps;
    double fmax;
    double knee_torque;  /* N m, flexing, for the next step */
    int free_joint;      /* 1: the prismatic joint unactuated (control free) */
    double force_cmd;    /* N, a commanded actuator force for the next step (free_joint) */
    double gvec[2];      /* gravity in the thigh frame, m/s^2 */
    double psi_d, psi_dd; /* the thigh's rates for the next step (0: an inertial frame) */
    double fext[KX_NBODY][2]; /* fictitious forces of the step, N */
    double slide_force;  /* N along the slide for the next step (drive friction) */

    /* issue 13: the drive's rotor (NULL for the ideal drive) */
    btMultiBody *rotor;
    btMultiBodyLinkCollider *rotor_col;
    btMultiBodyGearConstraint *gear;

    btDefaultCollisionConfiguration *cconf;
    btCollisionDispatcher *disp;
    btDbvtBroadphase *bp;
    btMLCPSolverInterface *mlcp;
    btMultiBodyMLCPConstraintSolver *mlcp_solver; /* alias of solver, or NULL */
    btMultiBodyConstraintSolver *solver;
    btMultiBodyDynamicsWorld *world;
    btSphereShape *shape;

    int nmb;
    btMultiBody *mb[MB_MAX];
    btMultiBodyLinkCollider *col[KX_NBODY];
    PlanarPoint2Point *p2p[KX_SIM_NLOOP];
    Response resp[MB_MAX]; /* the closures' per-step responses, one per multibody */
    ColumnMotor *motor;
    Element el[KX_NBODY];
    /* the sample's points in their links' frames (fixed at build) */
    btVector3 pt_link[KX_NPOINT];
    btVector3 loop_link[KX_SIM_NLOOP][2];

    double pc_prev[KX_NBODY][2]; /* CoM positions at t_{n-1} */
    double pc_cur[KX_NBODY][2];  /* CoM positions at t_n */
    double pc_prev2[KX_NBODY][2]; /* CoM positions at t_{n-2} */
};

namespace {


/* Points of the linkage in the element frames (z = 0). */
btVector3 elem_point(const kx_geometry *g, double alpha, int e, int pt)
{
    switch (e) {
    case 1: if (pt == KX_PT_O) return btVector3(0, 0, 0); break;
    case 2: if (pt == KX_PT_A) return btVector3(0, 0, 0); break;
    case 3:
        if (pt == KX_PT_B) return btVector3(0, 0, 0);
        if (pt == KX_PT_C) return btVector3(g->BC, 0, 0);
        if (pt == KX_PT_A)
            return btVector3(g->AB * std::cos(g->beta), -g->AB * std::sin(g->beta), 0);
        break;
    case 4:
        if (pt == KX_PT_D) return btVector3(0, 0, 0);
        if (pt == KX_PT_C) return btVector3(g->CD, 0, 0);
        break;
    case 5:
        if (pt == KX_PT_E) return btVector3(0, 0, 0);
        if (pt == KX_PT_F) return btVector3(g->EF, 0, 0);
        if (pt == KX_PT_D)
            return btVector3(g->ED * std::cos(alpha), g->ED * std::sin(alpha), 0);
        break;
    case 6:
        if (pt == KX_PT_G) return btVector3(0, 0, 0);
        if (pt == KX_PT_F) return btVector3(g->GF, 0, 0);
        break;
    case 7:
        if (pt == KX_PT_H) return btVector3(0, 0, 0);
        if (pt == KX_PT_G)
            return btVector3(g->GH * std::cos(g->delta), g->GH * std::sin(g->delta), 0);
        if (pt == KX_PT_I) return btVector3(g->HI, 0, 0);
        break;
    }
    return btVector3(0, 0, 0);
}

/* Element-frame vector -> link frame of element e. */
btVector3 to_link_dir(const Element &el, const btVector3 &v)
{
    return el.rp.transpose() * v;
}

btVector3 to_link_pos(const Element &el, const btVector3 &p)
{
    return el.rp.transpose() * (p - el.com);
}

/*
** A link-frame point of element e in the world, from the link's collider
** transform (the link frame at the state's positions: Bullet sets it at the
** end of every step, refresh_transforms after a change of joint positions).
** The same as localPosToWorld up to rounding, without walking the chain.
*/
btVector3 world_of(const kx_sim *s, int e, const btVector3 &p_link)
{
    return s->col[e]->getWorldTransform() * p_link;
}

/* Principal axes of a symmetric tensor: I = R diag(d) R^T, det R = +1. */
void principal(const double in[3][3], btMatrix3x3 &r, btVector3 &d)
{
    bool diag = in[0][1] == 0.0 && in[0][2] == 0.0 && in[1][2] == 0.0 &&
                in[1][0] == 0.0 && in[2][0] == 0.0 && in[2][1] == 0.0;
    if (diag) {
        r.setIdentity();
        d.setValue(in[0][0], in[1][1], in[2][2]);
        return;
    }
    btMatrix3x3 a(in[0][0], 0.5 * (in[0][1] + in[1][0]), 0.5 * (in[0][2] + in[2][0]),
                  0.5 * (in[0][1] + in[1][0]), in[1][1], 0.5 * (in[1][2] + in[2][1]),
                  0.5 * (in[0][2] + in[2][0]), 0.5 * (in[1][2] + in[2][1]), in[2][2]);
    r.setIdentity();
    a.diagonalize(r, 1e-15, 100);
    d.setValue(a[0][0], a[1][1], a[2][2]);
    if (r.determinant() < 0.0) {
        for (int i = 0; i < 3; i++)
            r[i][2] = -r[i][2];
    }
}

/* Absolute element angle phi_e and its rate from the joints. */
void elem_angle(const kx_sim *s, int e, double *phi, double *w)
{
    const Element &el = s->el[e];
    const btMultiBody *mb = s->mb[el.mb];
    if (e == 2) {
        elem_angle(s, 1, phi, w);
        return;
    }
    double p = mb->getJointPos(el.link), v = mb->getJointVel(el.link);
    if (el.parent != 0) {
        double pp, pv;
        elem_angle(s, el.parent, &pp, &pv);
        p += pp;
        v += pv;
    }
    *phi = p;
    *w = v;
}

/* The links' CoM positions (their frames' origins; see world_of). */
void com_positions(const kx_sim *s, double pc[KX_NBODY][2])
{
    pc[0][0] = pc[0][1] = 0.0;
    for (int e = 1; e < KX_NBODY; e++) {
        const btVector3 &p = s->col[e]->getWorldTransform().getOrigin();
        pc[e][0] = p.x();
        pc[e][1] = p.y();
    }
}

void refresh_transforms(kx_sim *s)
{
    btAlignedObjectArray<btQuaternion> w2l;
    btAlignedObjectArray<btVector3> lo;
    for (int i = 0; i < s->nmb; i++) {
        s->mb[i]->forwardKinematics(w2l, lo);
        s->mb[i]->updateCollisionObjectWorldTransforms(w2l, lo);
    }
}

/* Joint coordinate of element e from the pose's coordinates (pos) or rates. */
double joint_value(int e, const double q[KX_NQ], bool rate)
{
    static const int qi[KX_NBODY] = {-1, KX_Q_PHI1, KX_Q_S1, KX_Q_PHI3, KX_Q_PHI4,
                                     KX_Q_PHI5, KX_Q_PHI6, KX_Q_PHI7};
    double v = q[qi[e]];
    if (e == 4) v -= q[KX_Q_PHI3];
    if (e == 6) v -= q[KX_Q_PHI5];
    if (!rate && e != 2) v = kx_wrap_angle(v);
    return v;
}

void destroy(kx_sim *s)
{
    if (!s) return;
    if (s->world) {
        for (int i = 0; i < KX_SIM_NLOOP; i++)
            if (s->p2p[i]) s->world->removeMultiBodyConstraint(s->p2p[i]);
        if (s->motor) s->world->removeMultiBodyConstraint(s->motor);
        if (s->gear) s->world->removeMultiBodyConstraint(s->gear);
        if (s->rotor_col) s->world->removeCollisionObject(s->rotor_col);
        if (s->rotor) s->world->removeMultiBody(s->rotor);
        for (int e = 1; e < KX_NBODY; e++)
            if (s->col[e]) s->world->removeCollisionObject(s->col[e]);
        for (int i = 0; i < s->nmb; i++)
            if (s->mb[i]) s->world->removeMultiBody(s->mb[i]);
    }
    for (int i = 0; i < KX_SIM_NLOOP; i++) delete s->p2p[i];
    delete s->motor;
    delete s->gear;
    delete s->rotor_col;
    delete s->rotor;
    for (int e = 1; e < KX_NBODY; e++) delete s->col[e];
    for (int i = 0; i < s->nmb; i++) delete s->mb[i];
    delete s->world;
    delete s->solver;
    delete s->mlcp;
    delete s->shape;
    delete s->bp;
    delete s->disp;
    delete s->cconf;
    delete s;
}

bool finite_pose(const kx_pose *p)
{
    for (int i = 0; i < KX_NQ; i++)
        if (!std::isfinite(p->q[i]) || !std::isfinite(p->qd[i])) return false;
    return true;
}

int build(kx_sim *s, const kx_model *m, double t0, const kx_pose *start,
          const kx_pose *half, char *err, size_t errsz);

/* Checks the settings, then builds; frees everything on any failure. */
int create(const kx_model *m, double t0, const kx_pose *start, const kx_pose *half,
           kx_sim **out, char *err, size_t errsz)
{
    const kx_solver *so = &m->solver;
    if (!(so->dt > 0.0 && so->dt < 1.0)) {
        kx_fail(err, errsz, "kx_sim_create: time step %g s out of (0, 1)", so->dt);
        return -1;
    }
    if (so->layout != KX_LAYOUT_CHAINS && so->layout != KX_LAYOUT_SINGLE) {
        kx_fail(err, errsz, "kx_sim_create: unknown layout %d", so->layout);
        return -1;
    }
    if (so->solver != KX_SOLVER_DANTZIG && so->solver != KX_SOLVER_LEMKE &&
        so->solver != KX_SOLVER_PGS) {
        kx_fail(err, errsz, "kx_sim_create: unknown solver %d", so->solver);
        return -1;
    }
    if (so->iterations < 1 || !(so->cfm >= 0.0) || !(so->erp >= 0.0 && so->erp <= 1.0)) {
        kx_fail(err, errsz, "kx_sim_create: bad solver settings (iterations %d >= 1, cfm %g >= 0, erp %g in [0, 1])",
                so->iterations, so->cfm, so->erp);
        return -1;
    }
    if (!(m->gravity >= 0.0) || !(m->limits.force_max > 0.0)) {
        kx_fail(err, errsz, "kx_sim_create: gravity (%g m/s^2) must be >= 0 and the force limit (%g N) > 0", m->gravity, m->limits.force_max);
        return -1;
    }
    if (!finite_pose(start) || !finite_pose(half)) {
        kx_fail(err, errsz, "kx_sim_create: the start pose is not finite");
        return -1;
    }
    kx_sim *s = new kx_sim();
    int rc;
    try {
        rc = build(s, m, t0, start, half, err, errsz);
    } catch (...) {
        destroy(s);
        throw;
    }
    if (rc != 0) {
        destroy(s);
        return -1;
    }
    *out = s;
    return 0;
}

int build(kx_sim *s, const kx_model *m, double t0, const kx_pose *start,
          const kx_pose *half, char *err, size_t errsz)
{
    const kx_solver *so = &m->solver;
    s->m = m;
    s->dt = so->dt;
    s->t0 = t0;
    s->t = t0;
    s->steps = 0;
    s->fmax = m->limits.force_max;
    s->knee_torque = 0.0;
    s->free_joint = 0;
    s->gvec[0] = 0.0;
    s->gvec[1] = -m->gravity;

    /* mass properties */
    for (int e = 1; e < KX_NBODY; e++) {
        const kx_body *b = &m->body[e];
        Element &el = s->el[e];
        btVector3 d;
        if (!(b->mass > 0.0) || !std::isfinite(b->mass)) {
            kx_fail(err, errsz, "kx_sim_create: element %d has mass %g kg (must be > 0)",
                    e, b->mass);
            return -1;
        }
        principal(b->inertia, el.rp, d);
        if (!(d.x() > 0.0 && d.y() > 0.0 && d.z() > 0.0)) {
            kx_fail(err, errsz, "kx_sim_create: element %d has a non-positive principal inertia (%g, %g, %g kg m^2)",
                    e, d.x(), d.y(), d.z());
            return -1;
        }
        el.com.setValue(b->com[0], b->com[1], b->com[2]);
        el.mass = b->mass;
        el.parent = (e == 2) ? 1 : (e == 4) ? 3 : (e == 6) ? 5 : 0;
    }
    /* layout: element -> (multibody, link) */
    if (so->layout == KX_LAYOUT_CHAINS) {
        static const int mbi[KX_NBODY] = {-1, 0, 0, 1, 1, 2, 2, 3};
        static const int lki[KX_NBODY] = {-1, 0, 1, 0, 1, 0, 1, 0};
        for (int e = 1; e < KX_NBODY; e++) {
            s->el[e].mb = mbi[e];
            s->el[e].link = lki[e];
        }
        s->nmb = 4;
    } else {
        for (int e = 1; e < KX_NBODY; e++) {
            s->el[e].mb = 0;
            s->el[e].link = e - 1;
        }
        s->nmb = 1;
    }

    s->cconf = new btDefaultCollisionConfiguration();
    s->disp = new btCollisionDispatcher(s->cconf);
    s->bp = new btDbvtBroadphase();
    if (so->solver == KX_SOLVER_PGS) {
        s->solver = new btMultiBodyConstraintSolver();
    } else {
        if (so->solver == KX_SOLVER_DANTZIG)
            s->mlcp = new btDantzigSolver();
        else
            s->mlcp = new btLemkeSolver();
        s->mlcp_solver = new btMultiBodyMLCPConstraintSolver(s->mlcp);
        s->solver = s->mlcp_solver;
    }
    s->world = new NoContactWorld(s->disp, s->bp, s->solver, s->cconf);
    s->world->setGravity(btVector3(0, -m->gravity, 0));
    btContactSolverInfo &si = s->world->getSolverInfo();
    si.m_globalCfm = so->cfm;
    si.m_erp = so->erp;
    si.m_erp2 = so->erp;
    si.m_numIterations = so->iterations;
    si.m_splitImpulse = false;
    si.m_linearSlop = 0.0;
    si.m_timeStep = s->dt;
    s->shape = new btSphereShape(0.001);

    /* multibodies */
    int nlinks[MB_MAX] = {0, 0, 0, 0};
    for (int e = 1; e < KX_NBODY; e++) nlinks[s->el[e].mb]++;
    for (int i = 0; i < s->nmb; i++) {
        s->mb[i] = new btMultiBody(nlinks[i], 0.0, btVector3(0, 0, 0), true, false);
        s->mb[i]->setBaseWorldTransform(btTransform::getIdentity());
    }
    const kx_geometry *g = &m->geom;
    static const int pivot_pt[KX_NBODY] = {-1, KX_PT_O, KX_PT_A, KX_PT_B, KX_PT_C,
                                           KX_PT_E, KX_PT_F, KX_PT_H};
    for (int e = 1; e < KX_NBODY; e++) {
        Element &el = s->el[e];
        const kx_body *b = &m->body[e];
        btVector3 d;
        btMatrix3x3 rdummy;
        principal(b->inertia, rdummy, d);
        btMultiBody *mb = s->mb[el.mb];
        int parent_link = el.parent ? s->el[el.parent].link : -1;
        btMatrix3x3 rpar = el.parent ? s->el[el.parent].rp : btMatrix3x3::getIdentity();
        btQuaternion rot;
        (el.rp.transpose() * rpar).getRotation(rot);
        btVector3 pivot_this, pivot_parent_off;
        if (e == 2) {
            pivot_this = btVector3(0, 0, 0); /* A, at S1 = 0 */
            pivot_parent_off = to_link_pos(s->el[1], btVector3(g->L2, 0, 0));
            mb->setupPrismatic(el.link, b->mass, d, parent_link, rot,
                               to_link_dir(el, btVector3(1, 0, 0)), pivot_parent_off,
                               to_link_dir(el, el.com - pivot_this), true);
        } else {
            int pt = pivot_pt[e];
            pivot_this = elem_point(g, m->alpha, e, pt);
            if (el.parent == 0) {
                static const int base_pt[KX_NBODY] = {-1, 0, -1, 1, -1, 2, -1, 3};
                const double *P = base_pt[e] == 0 ? g->O : base_pt[e] == 1 ? g->B
                                : base_pt[e] == 2 ? g->E : g->H;
                pivot_parent_off = btVector3(P[0], P[1], 0);
            } else {
                pivot_parent_off = to_link_pos(s->el[el.parent],
                                               elem_point(g, m->alpha, el.parent, pt));
            }
            mb->setupRevolute(el.link, b->mass, d, parent_link, rot,
                              to_link_dir(el, btVector3(0, 0, 1)), pivot_parent_off,
                              to_link_dir(el, el.com - pivot_this), true);
        }
    }
    for (int i = 0; i < s->nmb; i++) {
        btMultiBody *mb = s->mb[i];
        mb->finalizeMultiDof();
        mb->setLinearDamping(0.0);
        mb->setAngularDamping(0.0);
        mb->setCanSleep(false);
        mb->setHasSelfCollision(false);
        mb->setMaxCoordinateVelocity(1e6);
        mb->setMaxAppliedImpulse(1e12);
        mb->setUseGyroTerm(true);
        s->world->addMultiBody(mb, btBroadphaseProxy::DefaultFilter, 0);
    }
    /* initial joint positions and (half-step-back) velocities */
    for (int e = 1; e < KX_NBODY; e++) {
        const Element &el = s->el[e];
        s->mb[el.mb]->setJointPos(el.link, joint_value(e, start->q, false));
        s->mb[el.mb]->setJointVel(el.link, joint_value(e, half->qd, true));
    }
    /* colliders: mask 0, but needed so the island manager passes the
       multibody constraints to the solver */
    for (int e = 1; e < KX_NBODY; e++) {
        const Element &el = s->el[e];
        btMultiBodyLinkCollider *c = new btMultiBodyLinkCollider(s->mb[el.mb], el.link);
        s->col[e] = c;
        c->setCollisionShape(s->shape);
        c->setActivationState(DISABLE_DEACTIVATION);
        s->world->addCollisionObject(c, btBroadphaseProxy::DefaultFilter, 0);
        s->mb[el.mb]->getLink(el.link).m_collider = c;
    }
    refresh_transforms(s);
    /* loop closures: body A = lower-numbered element */
    for (int i = 0; i < s->nmb; i++)
        s->resp[i].init(s->mb[i], &s->steps);  /* a new step, new columns */
    static const int cl[KX_SIM_NLOOP][3] = {{2, 3, KX_PT_A}, {4, 5, KX_PT_D}, {6, 7, KX_PT_G}};
    for (int k = 0; k < KX_SIM_NLOOP; k++) {
        const Element &ea = s->el[cl[k][0]], &eb = s->el[cl[k][1]];
        btVector3 pa = to_link_pos(ea, elem_point(g, m->alpha, cl[k][0], cl[k][2]));
        btVector3 pb = to_link_pos(eb, elem_point(g, m->alpha, cl[k][1], cl[k][2]));
        s->loop_link[k][0] = pa;
        s->loop_link[k][1] = pb;
        s->p2p[k] = new PlanarPoint2Point(&s->resp[ea.mb], ea.link, &s->resp[eb.mb], eb.link, pa, pb);
        s->p2p[k]->setMaxAppliedImpulse(bilateral_bound(so));
        s->world->addMultiBodyConstraint(s->p2p[k]);
        s->p2p[k]->finalizeMultiDof();
    }
    /* actuator */
    {
        const Element &er = s->el[2];
        s->motor = new ColumnMotor(&s->resp[er.mb], er.link, s->fmax * s->dt);
        s->motor->setErp(1.0);
        s->motor->setPositionTarget(start->q[KX_Q_S1], 1.0);
        s->motor->setVelocityTarget(half->qd[KX_Q_S1], 1.0);
        s->world->addMultiBodyConstraint(s->motor);
        s->motor->finalizeMultiDof();
    }
    /* the drive's rotor (issue 13): a fixed-base body spinning about z
       (CoM on its axis, so gravity does nothing to it) with the rotor's
       inertia J, geared to the prismatic joint: v_S1 + ratio w = 0 with
       ratio = -1/G, G = 2 pi i / p, so w = G v and the slide sees the mass
       J G^2 along its axis only */
    if (m->rotor_mass > 0.0) {
        double J = m->drive.rotor_j, G = kx_drive_gain(&m->drive);
        const Element &er = s->el[2];
        s->rotor = new btMultiBody(1, 0.0, btVector3(0, 0, 0), true, false);
        s->rotor->setBaseWorldTransform(btTransform::getIdentity());
        s->rotor->setupRevolute(0, 1e-3, btVector3(J, J, J), -1, btQuaternion::getIdentity(),
                                btVector3(0, 0, 1), btVector3(0, 0, 0), btVector3(0, 0, 0), true);
        s->rotor->finalizeMultiDof();
        s->rotor->setLinearDamping(0.0);
        s->rotor->setAngularDamping(0.0);
        s->rotor->setCanSleep(false);
        s->rotor->setHasSelfCollision(false);
        s->rotor->setMaxCoordinateVelocity(1e9);
        s->rotor->setMaxAppliedImpulse(1e12);
        s->rotor->setUseGyroTerm(false);
        s->world->addMultiBody(s->rotor, btBroadphaseProxy::DefaultFilter, 0);
        s->rotor->setJointVel(0, G * half->qd[KX_Q_S1]);
        s->rotor_col = new btMultiBodyLinkCollider(s->rotor, 0);
        s->rotor_col->setCollisionShape(s->shape);
        s->rotor_col->setActivationState(DISABLE_DEACTIVATION);
        s->world->addCollisionObject(s->rotor_col, btBroadphaseProxy::DefaultFilter, 0);
        s->rotor->getLink(0).m_collider = s->rotor_col;
        s->gear = new btMultiBodyGearConstraint(s->mb[er.mb], er.link, s->rotor, 0,
                                                btVector3(0, 0, 0), btVector3(0, 0, 0),
                                                btMatrix3x3::getIdentity(),
                                                btMatrix3x3::getIdentity());
        s->gear->setGearRatio(-1.0 / G);
        s->gear->setMaxAppliedImpulse(bilateral_bound(so));
        s->world->addMultiBodyConstraint(s->gear);
        s->gear->finalizeMultiDof();
        refresh_transforms(s);
    }
    for (int p = 0; p < KX_NPOINT; p++)
        s->pt_link[p] = to_link_pos(s->el[kPointElem[p]], elem_point(g, m->alpha, kPointElem[p], p));
    /* CoM positions at t0 and t0 - dt (joints moved back by dt v(t0 - dt/2)) */
    com_positions(s, s->pc_cur);
    for (int e = 1; e < KX_NBODY; e++) {
        const Element &el = s->el[e];
        btMultiBody *mb = s->mb[el.mb];
        mb->setJointPos(el.link, joint_value(e, start->q, false) - s->dt * mb->getJointVel(el.link));
    }
    refresh_transforms(s);
    com_positions(s, s->pc_prev);
    for (int e = 1; e < KX_NBODY; e++)
        for (int i = 0; i < 2; i++)
            s->pc_prev2[e][i] = 2.0 * s->pc_prev[e][i] - s->pc_cur[e][i];
    for (int e = 1; e < KX_NBODY; e++) {
        const Element &el = s->el[e];
        s->mb[el.mb]->setJointPos(el.link, joint_value(e, start->q, false));
    }
    refresh_transforms(s);
    return 0;
}

/* Everything of the sample that depends on the positions at t_n. */
void read_positions(const kx_sim *s, kx_sim_out *o)
{
    for (int p = 0; p < KX_NPOINT; p++) {
        btVector3 w = world_of(s, kPointElem[p], s->pt_link[p]);
        o->pt[p][0] = w.x();
        o->pt[p][1] = w.y();
    }
    static const int cl[KX_SIM_NLOOP][2] = {{2, 3}, {4, 5}, {6, 7}};
    o->loop_err_max = 0.0;
    for (int k = 0; k < KX_SIM_NLOOP; k++) {
        btVector3 pa = world_of(s, cl[k][0], s->loop_link[k][0]);
        btVector3 pb = world_of(s, cl[k][1], s->loop_link[k][1]);
        o->loop_err[k] = (pa - pb).length();
        if (o->loop_err[k] > o->loop_err_max) o->loop_err_max = o->loop_err[k];
    }
    static const int qe[KX_NQ] = {1, 2, 3, 4, 5, 6, 7};
    for (int i = 0; i < KX_NQ; i++) {
        double phi, w;
        if (i == KX_Q_S1) {
            const Element &el = s->el[2];
            o->q[i] = s->mb[el.mb]->getJointPos(el.link);
            continue;
        }
        elem_angle(s, qe[i], &phi, &w);
        o->q[i] = kx_wrap_angle(phi);
    }
    o->s1 = o->q[KX_Q_S1];
    o->knee = kx_wrap_angle(-0.5 * KX_PI - o->q[KX_Q_PHI7]);
}

void read_rates(const kx_sim *s, double qd[KX_NQ])
{
    static const int qe[KX_NQ] = {1, 2, 3, 4, 5, 6, 7};
    for (int i = 0; i < KX_NQ; i++) {
        double phi, w;
        if (i == KX_Q_S1) {
            const Element &el = s->el[2];
            qd[i] = s->mb[el.mb]->getJointVel(el.link);
            continue;
        }
        elem_angle(s, qe[i], &phi, &w);
        qd[i] = w;
    }
}

int step(kx_sim *s, double s1_target, double s1_vel_target, kx_sim_out *out,
         char *err, size_t errsz)
{
    if (!std::isfinite(s1_target) || !std::isfinite(s1_vel_target)) {
        kx_fail(err, errsz, "kx_sim_step: non-finite motor target at t = %g s", s->t);
        return -1;
    }
    kx_sim_out o;
    std::memset(&o, 0, sizeof o);
    o.t = s->t;
    o.slide_force = s->slide_force;
    double qd_before[KX_NQ];
    if (out) {
        read_positions(s, &o);
        read_rates(s, qd_before);
    }
    s->motor->setPositionTarget(s1_target, 1.0);
    s->motor->setVelocityTarget(s1_vel_target, 1.0);
    /* free: a zero impulse bound leaves the motor row without effect */
    s->motor->setMaxAppliedImpulse(s->free_joint ? 0.0 : s->fmax * s->dt);
    if (s->free_joint && s->force_cmd != 0.0) {
        /* a force-controlled drive: the force on the prismatic joint (+ S1) */
        const Element &e2 = s->el[2];
        s->mb[e2.mb]->addJointTorque(e2.link, s->force_cmd);
    }
    if (s->slide_force != 0.0) {
        const Element &er = s->el[2];
        s->mb[er.mb]->addJointTorque(er.link, s->slide_force);
    }
    if (s->knee_torque != 0.0) {
        /* theta = -pi/2 - phi7: a flexing torque is -tau on phi7's joint */
        const Element &e7 = s->el[7];
        s->mb[e7.mb]->addJointTorque(e7.link, -s->knee_torque);
    }
    int moving = s->psi_d != 0.0 || s->psi_dd != 0.0;
    if (moving) {
        double w = s->psi_d, dw = s->psi_dd, h2 = 0.5 / s->dt;
        for (int e = 1; e < KX_NBODY; e++) {
            const Element &el = s->el[e];
            const double *r = s->pc_cur[e];
            double v[2];
            for (int i = 0; i < 2; i++)
                v[i] = (3.0 * s->pc_cur[e][i] - 4.0 * s->pc_prev[e][i] + s->pc_prev2[e][i]) * h2;
            double m = el.mass;
            double fx = -m * (-dw * r[1] - w * w * r[0] - 2.0 * w * v[1]);
            double fy = -m * (dw * r[0] - w * w * r[1] + 2.0 * w * v[0]);
            s->fext[e][0] = fx;
            s->fext[e][1] = fy;
            s->mb[el.mb]->addLinkForce(el.link, btVector3(fx, fy, 0));
            s->mb[el.mb]->addLinkTorque(el.link,
                                        btVector3(0, 0, -s->m->body[e].inertia[2][2] * dw));
        }
    } else {
        std::memset(s->fext, 0, sizeof s->fext);
    }
    s->world->stepSimulation(s->dt, 0, s->dt);
    s->knee_torque = 0.0;
    double force_applied = s->force_cmd;
    s->force_cmd = 0.0;
    s->slide_force = 0.0;
    s->steps++;
    s->t = s->t0 + (double)s->steps * s->dt;

    double pc_next[KX_NBODY][2];
    com_positions(s, pc_next);
    for (int e = 1; e < KX_NBODY; e++)
        if (!std::isfinite(pc_next[e][0]) || !std::isfinite(pc_next[e][1])) {
            kx_fail(err, errsz, "kx_sim_step: the simulation became non-finite at t = %g s", o.t);
            return -1;
        }
    if (out) {
        double dt = s->dt, inv_dt = 1.0 / dt;
        double qd_after[KX_NQ];
        read_rates(s, qd_after);
        for (int i = 0; i < KX_NQ; i++)
            o.qd[i] = 0.5 * (qd_before[i] + qd_after[i]);
        o.s1_vel = o.qd[KX_Q_S1];
        o.knee_vel = -o.qd[KX_Q_PHI7];
        o.actuator_force = s->free_joint ? force_applied : s->motor->getAppliedImpulse(0) * inv_dt;
        o.saturated = std::fabs(o.actuator_force) >= s->fmax * (1.0 - 1e-9) &&
                      (!s->free_joint || o.actuator_force != 0.0);
        o.s1_vel_half = qd_after[KX_Q_S1];
        if (s->gear) {
            /* the motor's row is the thrust; the net force on the linkage
               adds the rotor's reaction (the gear row) and the friction */
            o.motor_force = o.actuator_force;
            o.rotor_force = -s->gear->getAppliedImpulse(0) * inv_dt;
            o.actuator_force = o.motor_force - o.rotor_force + o.slide_force;
        }
        double fc[KX_SIM_NLOOP][2];
        for (int k = 0; k < KX_SIM_NLOOP; k++) {
            fc[k][0] = s->p2p[k]->getAppliedImpulse(0) * inv_dt;
            fc[k][1] = s->p2p[k]->getAppliedImpulse(1) * inv_dt;
        }
        /* w_e = m_e (a_e - g): the net force of the joints on element e */
        double w[KX_NBODY][2];
        double gx = s->gvec[0], gy = s->gvec[1];
        for (int e = 1; e < KX_NBODY; e++) {
            double ax = (pc_next[e][0] - 2.0 * s->pc_cur[e][0] + s->pc_prev[e][0]) * inv_dt * inv_dt;
            double ay = (pc_next[e][1] - 2.0 * s->pc_cur[e][1] + s->pc_prev[e][1]) * inv_dt * inv_dt;
            w[e][0] = s->el[e].mass * (ax - gx) - s->fext[e][0];
            w[e][1] = s->el[e].mass * (ay - gy) - s->fext[e][1];
        }
        double (*r)[2] = o.reaction;
        for (int i = 0; i < 2; i++) {
            double FA = fc[KX_SIM_LOOP_A][i], FD = fc[KX_SIM_LOOP_D][i], FG = fc[KX_SIM_LOOP_G][i];
            r[KX_J_A][i] = FA;
            r[KX_J_D][i] = FD;
            r[KX_J_G][i] = FG;
            r[KX_J_H][i] = w[7][i] - FG;
            r[KX_J_F][i] = w[6][i] + FG;
            r[KX_J_E][i] = w[5][i] - FD + r[KX_J_F][i];
            r[KX_J_C][i] = w[4][i] + FD;
            r[KX_J_B][i] = w[3][i] - FA + r[KX_J_C][i];
            r[KX_J_O][i] = w[1][i] + w[2][i] + FA;
        }
        o.fallbacks = s->mlcp_solver ? s->mlcp_solver->getNumFallbacks() : 0;
        *out = o;
    }
    std::memcpy(s->pc_prev2, s->pc_prev, sizeof s->pc_prev);
    std::memcpy(s->pc_prev, s->pc_cur, sizeof s->pc_cur);
    std::memcpy(s->pc_cur, pc_next, sizeof pc_next);
    return 0;
}

} /* namespace */

extern "C" {

int kx_sim_create(const kx_model *m, double t0, const kx_pose *start,
                  const kx_pose *start_half_back, kx_sim **out,
                  char *err, size_t errsz)
{
    if (!m || !start || !start_half_back || !out) {
        kx_fail(err, errsz, "kx_sim_create: NULL argument");
        return -1;
    }
    *out = NULL;
    try {
        return create(m, t0, start, start_half_back, out, err, errsz);
    } catch (const std::bad_alloc &) {
        kx_fail(err, errsz, "kx_sim_create: out of memory");
    } catch (const std::exception &ex) {
        kx_fail(err, errsz, "kx_sim_create: exception: %s", ex.what());
    } catch (...) {
        kx_fail(err, errsz, "kx_sim_create: unknown exception");
    }
    return -1;
}

int kx_sim_step(kx_sim *s, double s1_target, double s1_vel_target,
                kx_sim_out *out, char *err, size_t errsz)
{
    if (!s) {
        kx_fail(err, errsz, "kx_sim_step: NULL sim");
        return -1;
    }
    try {
        return step(s, s1_target, s1_vel_target, out, err, errsz);
    } catch (const std::exception &ex) {
        kx_fail(err, errsz, "kx_sim_step: exception: %s", ex.what());
    } catch (...) {
        kx_fail(err, errsz, "kx_sim_step: unknown exception");
    }
    return -1;
}

void kx_sim_set_knee_torque(kx_sim *s, double tau)
{
    if (s && std::isfinite(tau)) s->knee_torque = tau;
}

void kx_sim_set_hip(kx_sim *s, double psi)
{
    if (!s || !std::isfinite(psi)) return;
    double g = s->m->gravity;
    s->gvec[0] = psi != 0.0 ? -g * std::sin(psi) : 0.0;
    s->gvec[1] = psi != 0.0 ? -g * std::cos(psi) : -g;
    s->world->setGravity(btVector3(s->gvec[0], s->gvec[1], 0));
}

void kx_sim_set_frame(kx_sim *s, double psi, double psi_d, double psi_dd)
{
    if (!s || !std::isfinite(psi_d) || !std::isfinite(psi_dd)) return;
    kx_sim_set_hip(s, psi);
    s->psi_d = psi_d;
    s->psi_dd = psi_dd;
}

void kx_sim_knee_now(const kx_sim *s, double *theta, double *theta_vel_half)
{
    const Element &e7 = s->el[7];
    const btMultiBody *mb = s->mb[e7.mb];
    *theta = kx_wrap_angle(-0.5 * KX_PI - mb->getJointPos(e7.link));
    *theta_vel_half = -mb->getJointVel(e7.link);
}

void kx_sim_set_free(kx_sim *s, int free_joint)
{
    if (s) s->free_joint = free_joint ? 1 : 0;
}

void kx_sim_set_actuator_force(kx_sim *s, double force)
{
    if (s && std::isfinite(force)) s->force_cmd = force;
}

void kx_sim_set_slide_force(kx_sim *s, double f)
{
    if (s && std::isfinite(f)) s->slide_force = f;
}

double kx_sim_slide_vel(const kx_sim *s)
{
    const Element &er = s->el[2];
    return s->mb[er.mb]->getJointVel(er.link);
}

void kx_sim_set_force_limit(kx_sim *s, double f_max)
{
    if (s && f_max > 0.0 && std::isfinite(f_max))
        s->fmax = f_max;
}

double kx_sim_time(const kx_sim *s) { return s ? s->t : 0.0; }

long kx_sim_steps(const kx_sim *s) { return s ? s->steps : 0; }

int kx_sim_fallbacks(const kx_sim *s)
{
    return (s && s->mlcp_solver) ? s->mlcp_solver->getNumFallbacks() : 0;
}

void kx_sim_destroy(kx_sim *s)
{
    try {
        destroy(s);
    } catch (...) {
    }
}

} /* extern "C" */
