/*
** kx_ref — reference inverse dynamics by Newton-Euler with multipliers.
**
** Unknowns x (21): joint forces O..H (x, y each, 18), the actuator force,
** the prismatic transverse force and couple.  Rows: for each element
** 1..7, sum of forces = m a_c - m g and sum of moments about the CoM =
** Izz dphi.  The matrix is the transpose of the constraint Jacobian in body
** coordinates, so the solution is the vector of Lagrange multipliers.
*/
#include "kx_ref.h"
#include "kx_base.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define NX 21
#define X_ACT 18
#define X_NRM 19
#define X_MOM 20

static const int joint_point[KX_NJOINT] = {
    KX_PT_O, KX_PT_A, KX_PT_B, KX_PT_C, KX_PT_D, KX_PT_E, KX_PT_F, KX_PT_G,
    KX_PT_H
};

typedef struct body_kin {
    double c[2];       /* CoM, m */
    double vc[2];      /* CoM velocity */
    double ac[2];      /* CoM acceleration */
    double w, dw;      /* angular velocity, acceleration */
} body_kin;

static void body_state(const kx_model *m, const kx_pose *p, int i, body_kin *b)
{
    kx_frame_state f;
    kx_kin_frame(m, p, i, &f);
    double c = cos(f.ang), s = sin(f.ang);
    const double *lc = m->body[i].com;
    double r[2] = { c * lc[0] - s * lc[1], s * lc[0] + c * lc[1] };
    b->c[0] = f.p[0] + r[0];
    b->c[1] = f.p[1] + r[1];
    b->vc[0] = f.v[0] - f.w * r[1];
    b->vc[1] = f.v[1] + f.w * r[0];
    b->ac[0] = f.a[0] - f.dw * r[1] - f.w * f.w * r[0];
    b->ac[1] = f.a[1] + f.dw * r[0] - f.w * f.w * r[1];
    b->w = f.w;
    b->dw = f.dw;
}

/* Force column `col` (unit force along d at point P) into the rows of body
** i (sign s). */
static void add_force(double A[NX][NX], int i, int col, double s,
                      const double d[2], const double P[2], const double c[2])
{
    int r = 3 * (i - 1);
    double dx = P[0] - c[0], dy = P[1] - c[1];
    A[r][col] += s * d[0];
    A[r + 1][col] += s * d[1];
    A[r + 2][col] += s * (dx * d[1] - dy * d[0]);
}

static void add_joint(double A[NX][NX], int i, int j, double s,
                      const kx_pose *p, const body_kin *bk)
{
    static const double ex[2] = { 1, 0 }, ey[2] = { 0, 1 };
    const double *P = p->pt[joint_point[j]];
    add_force(A, i, 2 * j, s, ex, P, bk[i].c);
    add_force(A, i, 2 * j + 1, s, ey, P, bk[i].c);
}

static void build(const kx_model *m, const kx_pose *p, body_kin bk[KX_NBODY],
                  double A[NX][NX])
{
    memset(A, 0, sizeof(double) * NX * NX);
    for (int i = 1; i < KX_NBODY; i++) body_state(m, p, i, &bk[i]);
    for (int j = 0; j < KX_NJOINT; j++) {
        add_joint(A, kx_joint_body[j][1], j, +1.0, p, bk);
        if (kx_joint_body[j][0] > 0) add_joint(A, kx_joint_body[j][0], j, -1.0, p, bk);
    }
    double p1 = p->q[KX_Q_PHI1];
    double u[2] = { cos(p1), sin(p1) }, n[2] = { -sin(p1), cos(p1) };
    const double *PA = p->pt[KX_PT_A];
    for (int k = 0; k < 2; k++) {
        int i = k ? 1 : 2;               /* rod 2 gets +, cylinder 1 gets - */
        double s = k ? -1.0 : 1.0;
        add_force(A, i, X_ACT, s, u, PA, bk[i].c);
        add_force(A, i, X_NRM, s, n, PA, bk[i].c);
        A[3 * (i - 1) + 2][X_MOM] += s;
    }
}

int kx_ref_solve(const kx_model *m, const kx_pose *p, kx_ref_out *out,
                 char *err, size_t errsz)
{
    return kx_ref_solve_load(m, p, NULL, out, err, errsz);
}

int kx_ref_solve_load(const kx_model *m, const kx_pose *p, const kx_ref_load *ld,
                      kx_ref_out *out, char *err, size_t errsz)
{
    static const kx_ref_load none = { 0, 0, 0, 0 };
    double A[NX][NX], b[NX], x[NX];
    body_kin bk[KX_NBODY];
    if (!ld) ld = &none;
    build(m, p, bk, A);
    double g = m->gravity;
    int moving = ld->hip_d != 0.0 || ld->hip_dd != 0.0;
    double gx = ld->hip != 0.0 ? -g * sin(ld->hip) : 0.0;
    double gy = ld->hip != 0.0 ? -g * cos(ld->hip) : -g;
    double w = ld->hip_d, dw = ld->hip_dd;
    double T = 0, V = 0, dTV = 0;
    for (int i = 1; i < KX_NBODY; i++) {
        double mass = m->body[i].mass, Izz = m->body[i].inertia[2][2];
        int r = 3 * (i - 1);
        /* external force on the CoM: gravity, and the frame's fictitious forces */
        double fx = mass * gx, fy = mass * gy, mz = 0.0;
        if (moving) {
            const double *c = bk[i].c, *v = bk[i].vc;
            fx -= mass * (-dw * c[1] - w * w * c[0] - 2.0 * w * v[1]);
            fy -= mass * (dw * c[0] - w * w * c[1] + 2.0 * w * v[0]);
            mz -= Izz * dw;
        }
        b[r] = mass * bk[i].ac[0] - fx;
        b[r + 1] = mass * bk[i].ac[1] - fy;
        b[r + 2] = Izz * bk[i].dw - mz;
        T += 0.5 * mass * (bk[i].vc[0] * bk[i].vc[0] + bk[i].vc[1] * bk[i].vc[1])
           + 0.5 * Izz * bk[i].w * bk[i].w;
        V -= mass * (gx * bk[i].c[0] + gy * bk[i].c[1]);
        dTV += mass * (bk[i].ac[0] * bk[i].vc[0] + bk[i].ac[1] * bk[i].vc[1])
             + Izz * bk[i].w * bk[i].dw - mass * (gx * bk[i].vc[0] + gy * bk[i].vc[1]);
    }
    /* the knee torque: a -z moment tau on element 7 (row of its moments) */
    b[3 * 6 + 2] += ld->knee_torque;
    if (kx_solve_dense(NX, NX, &A[0][0], b, x, 1e-12) != 0) {
        snprintf(err, errsz, "reference dynamics: singular configuration "
                 "(knee %.3f deg)", p->knee / KX_DEG);
        return -1;
    }
    for (int j = 0; j < KX_NJOINT; j++) {
        out->joint[j][0] = x[2 * j];
        out->joint[j][1] = x[2 * j + 1];
    }
    out->actuator_force = x[X_ACT];
    out->prismatic_normal = x[X_NRM];
    out->prismatic_moment = x[X_MOM];
    out->energy_kinetic = T;
    out->energy_potential = V;
    out->power_dTV = dTV;
    out->actuator_power = x[X_ACT] * p->qd[KX_Q_S1];
    out->knee_torque_power = -ld->knee_torque * p->qd[KX_Q_PHI7];
    out->hip_power = 0.0;
    if (ld->hip_d != 0.0) {
        static const int ground[4] = { KX_J_O, KX_J_B, KX_J_E, KX_J_H };
        double mz = 0.0;
        for (int k = 0; k < 4; k++) {
            const double *P = p->pt[joint_point[ground[k]]];
            mz += P[0] * x[2 * ground[k] + 1] - P[1] * x[2 * ground[k]];
        }
        /* and the knee torque's couple on 7 (-tau about z) turns with the thigh */
        out->hip_power = ld->hip_d * (mz - ld->knee_torque);
    }
    return 0;
}

int kx_ref_at_knee(const kx_model *m, double theta, double theta_d,
                   double theta_dd, const double *guess, kx_pose *pose,
                   kx_ref_out *out, char *err, size_t errsz)
{
    if (kx_kin_solve_knee(m, theta, guess, pose, err, errsz) != 0 ||
        kx_kin_rates_knee(m, pose, theta_d, theta_dd, err, errsz) != 0)
        return -1;
    return kx_ref_solve(m, pose, out, err, errsz);
}

int kx_ref_at_knee_load(const kx_model *m, double theta, double theta_d,
                        double theta_dd, const double *guess, const kx_ref_load *ld,
                        kx_pose *pose, kx_ref_out *out, char *err, size_t errsz)
{
    if (kx_kin_solve_knee(m, theta, guess, pose, err, errsz) != 0 ||
        kx_kin_rates_knee(m, pose, theta_d, theta_dd, err, errsz) != 0)
        return -1;
    return kx_ref_solve_load(m, pose, ld, out, err, errsz);
}

int kx_ref_constraint_rank(const kx_model *m, const kx_pose *p, int with_driver,
                           double tol)
{
    double A[NX][NX];
    body_kin bk[KX_NBODY];
    build(m, p, bk, A);
    /* Columns are the constraints; drop the driver's column if asked. */
    int ncol = 0;
    double M[NX][NX];
    for (int j = 0; j < NX; j++) {
        if (!with_driver && j == X_ACT) continue;
        for (int i = 0; i < NX; i++) M[i][ncol] = A[i][j];
        ncol++;
    }
    /* Full-pivoting elimination. */
    int rank = 0;
    double maxpiv = 0;
    int used_r[NX] = {0}, used_c[NX] = {0};
    for (int step = 0; step < ncol; step++) {
        int br = -1, bc = -1;
        double best = 0;
        for (int i = 0; i < NX; i++) if (!used_r[i])
            for (int j = 0; j < ncol; j++) if (!used_c[j])
                if (fabs(M[i][j]) > best) { best = fabs(M[i][j]); br = i; bc = j; }
        if (step == 0) maxpiv = best;
        if (br < 0 || best <= tol * maxpiv) break;
        used_r[br] = used_c[bc] = 1;
        rank++;
        for (int i = 0; i < NX; i++) if (!used_r[i]) {
            double f = M[i][bc] / M[br][bc];
            for (int j = 0; j < ncol; j++) M[i][j] -= f * M[br][j];
        }
    }
    return rank;
}
