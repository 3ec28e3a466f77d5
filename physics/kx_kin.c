/*
** kx_kin — kinematics of the knee linkage: the paper's eq. (8) solved by
** Newton-Raphson, velocities and accelerations from the Jacobian.
*/
#include "kx_kin.h"
#include "kx_base.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846
#define NR_MAX_ITER 50
#define NR_TOL 1e-13          /* m, residual of eq. (8) */


/* The six loop equations of eq. (8) at q. */
static void loop_residual(const kx_model *m, const double *q, double r[6])
{
    const kx_geometry *g = &m->geom;
    double p1 = q[KX_Q_PHI1], s1 = q[KX_Q_S1], p3 = q[KX_Q_PHI3];
    double p4 = q[KX_Q_PHI4], p5 = q[KX_Q_PHI5], p6 = q[KX_Q_PHI6];
    double p7 = q[KX_Q_PHI7];
    r[0] = g->H[0] + g->GH * cos(p7 + g->delta) + g->GF * cos(p6)
         - g->E[0] - g->EF * cos(p5);
    r[1] = g->H[1] + g->GH * sin(p7 + g->delta) + g->GF * sin(p6)
         - g->E[1] - g->EF * sin(p5);
    r[2] = g->E[0] + g->ED * cos(p5 + m->alpha) + g->CD * cos(p4)
         - g->B[0] - g->BC * cos(p3);
    r[3] = g->E[1] + g->ED * sin(p5 + m->alpha) + g->CD * sin(p4)
         - g->B[1] - g->BC * sin(p3);
    r[4] = g->O[0] + (s1 + g->L2) * cos(p1) - g->B[0] - g->AB * cos(p3 - g->beta);
    r[5] = g->O[1] + (s1 + g->L2) * sin(p1) - g->B[1] - g->AB * sin(p3 - g->beta);
}

/* Jacobian of the six loop equations by q (6 x 7), row-major. */
static void loop_jacobian(const kx_model *m, const double *q, double J[6][7])
{
    const kx_geometry *g = &m->geom;
    double p1 = q[KX_Q_PHI1], s1 = q[KX_Q_S1], p3 = q[KX_Q_PHI3];
    double p4 = q[KX_Q_PHI4], p5 = q[KX_Q_PHI5], p6 = q[KX_Q_PHI6];
    double p7 = q[KX_Q_PHI7];
    memset(J, 0, sizeof(double) * 42);
    J[0][KX_Q_PHI5] = g->EF * sin(p5);
    J[0][KX_Q_PHI6] = -g->GF * sin(p6);
    J[0][KX_Q_PHI7] = -g->GH * sin(p7 + g->delta);
    J[1][KX_Q_PHI5] = -g->EF * cos(p5);
    J[1][KX_Q_PHI6] = g->GF * cos(p6);
    J[1][KX_Q_PHI7] = g->GH * cos(p7 + g->delta);
    J[2][KX_Q_PHI3] = g->BC * sin(p3);
    J[2][KX_Q_PHI4] = -g->CD * sin(p4);
    J[2][KX_Q_PHI5] = -g->ED * sin(p5 + m->alpha);
    J[3][KX_Q_PHI3] = -g->BC * cos(p3);
    J[3][KX_Q_PHI4] = g->CD * cos(p4);
    J[3][KX_Q_PHI5] = g->ED * cos(p5 + m->alpha);
    J[4][KX_Q_PHI1] = -(s1 + g->L2) * sin(p1);
    J[4][KX_Q_S1] = cos(p1);
    J[4][KX_Q_PHI3] = g->AB * sin(p3 - g->beta);
    J[5][KX_Q_PHI1] = (s1 + g->L2) * cos(p1);
    J[5][KX_Q_S1] = sin(p1);
    J[5][KX_Q_PHI3] = -g->AB * cos(p3 - g->beta);
}

/* The velocity-product terms of the second time derivative of the loop
** equations: d2E/dt2 = J qdd + h(q, qd). */
static void loop_hterms(const kx_model *m, const double *q, const double *qd,
                        double h[6])
{
    const kx_geometry *g = &m->geom;
    double p1 = q[KX_Q_PHI1], s1 = q[KX_Q_S1], p3 = q[KX_Q_PHI3];
    double p4 = q[KX_Q_PHI4], p5 = q[KX_Q_PHI5], p6 = q[KX_Q_PHI6];
    double p7 = q[KX_Q_PHI7];
    double w1 = qd[KX_Q_PHI1], v1 = qd[KX_Q_S1], w3 = qd[KX_Q_PHI3];
    double w4 = qd[KX_Q_PHI4], w5 = qd[KX_Q_PHI5], w6 = qd[KX_Q_PHI6];
    double w7 = qd[KX_Q_PHI7];
    h[0] = -g->GH * cos(p7 + g->delta) * w7 * w7 - g->GF * cos(p6) * w6 * w6
         + g->EF * cos(p5) * w5 * w5;
    h[1] = -g->GH * sin(p7 + g->delta) * w7 * w7 - g->GF * sin(p6) * w6 * w6
         + g->EF * sin(p5) * w5 * w5;
    h[2] = -g->ED * cos(p5 + m->alpha) * w5 * w5 - g->CD * cos(p4) * w4 * w4
         + g->BC * cos(p3) * w3 * w3;
    h[3] = -g->ED * sin(p5 + m->alpha) * w5 * w5 - g->CD * sin(p4) * w4 * w4
         + g->BC * sin(p3) * w3 * w3;
    h[4] = -2.0 * v1 * w1 * sin(p1) - (s1 + g->L2) * cos(p1) * w1 * w1
         + g->AB * cos(p3 - g->beta) * w3 * w3;
    h[5] = 2.0 * v1 * w1 * cos(p1) - (s1 + g->L2) * sin(p1) * w1 * w1
         + g->AB * sin(p3 - g->beta) * w3 * w3;
}

/* A x = b for the 7 x 7 systems (kx_solve_dense, kx_base.h). */
static int solve7(int n, double A[7][7], double b[7], double x[7])
{
    return kx_solve_dense(n, 7, &A[0][0], b, x, 1e-14);
}

/* The 7 x 7 system matrix: loop Jacobian plus the driving row (unit row on
** coordinate `drive`). */
static void full_jacobian(const kx_model *m, const double *q, int drive,
                          double A[7][7])
{
    double J[6][7];
    loop_jacobian(m, q, J);
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 7; j++) A[i][j] = J[i][j];
    for (int j = 0; j < 7; j++) A[6][j] = (j == drive) ? 1.0 : 0.0;
}

double kx_kin_residual(const kx_model *m, const double q[KX_NQ])
{
    double r[6], mx = 0;
    loop_residual(m, q, r);
    for (int i = 0; i < 6; i++) if (fabs(r[i]) > mx || isnan(r[i])) mx = fabs(r[i]);
    return mx;
}

void kx_kin_points(const kx_model *m, const double q[KX_NQ],
                   double pt[KX_NPOINT][2])
{
    const kx_geometry *g = &m->geom;
    double p1 = q[KX_Q_PHI1], s1 = q[KX_Q_S1], p3 = q[KX_Q_PHI3];
    double p5 = q[KX_Q_PHI5], p7 = q[KX_Q_PHI7];
    pt[KX_PT_O][0] = g->O[0]; pt[KX_PT_O][1] = g->O[1];
    pt[KX_PT_B][0] = g->B[0]; pt[KX_PT_B][1] = g->B[1];
    pt[KX_PT_E][0] = g->E[0]; pt[KX_PT_E][1] = g->E[1];
    pt[KX_PT_H][0] = g->H[0]; pt[KX_PT_H][1] = g->H[1];
    pt[KX_PT_A][0] = g->O[0] + (s1 + g->L2) * cos(p1);
    pt[KX_PT_A][1] = g->O[1] + (s1 + g->L2) * sin(p1);
    pt[KX_PT_C][0] = g->B[0] + g->BC * cos(p3);
    pt[KX_PT_C][1] = g->B[1] + g->BC * sin(p3);
    pt[KX_PT_D][0] = g->E[0] + g->ED * cos(p5 + m->alpha);
    pt[KX_PT_D][1] = g->E[1] + g->ED * sin(p5 + m->alpha);
    pt[KX_PT_F][0] = g->E[0] + g->EF * cos(p5);
    pt[KX_PT_F][1] = g->E[1] + g->EF * sin(p5);
    pt[KX_PT_G][0] = g->H[0] + g->GH * cos(p7 + g->delta);
    pt[KX_PT_G][1] = g->H[1] + g->GH * sin(p7 + g->delta);
    pt[KX_PT_I][0] = g->H[0] + g->HI * cos(p7);
    pt[KX_PT_I][1] = g->H[1] + g->HI * sin(p7);
}

/* Acute angle between two lines with directions u and v. */
static double line_angle(const double u[2], const double v[2])
{
    double nu = hypot(u[0], u[1]), nv = hypot(v[0], v[1]);
    if (nu <= 0 || nv <= 0) return 0;
    double c = fabs(u[0] * v[0] + u[1] * v[1]) / (nu * nv);
    if (c > 1) c = 1;
    return acos(c);
}

static void transmission(double pt[KX_NPOINT][2], double tr[KX_NTR])
{
#define DIR(d, from, to) double d[2] = { pt[to][0] - pt[from][0], pt[to][1] - pt[from][1] }
    DIR(oa, KX_PT_O, KX_PT_A);
    DIR(ba, KX_PT_B, KX_PT_A);
    DIR(bc, KX_PT_B, KX_PT_C);
    DIR(dc, KX_PT_D, KX_PT_C);
    DIR(ed, KX_PT_E, KX_PT_D);
    DIR(ef, KX_PT_E, KX_PT_F);
    DIR(gf, KX_PT_G, KX_PT_F);
    DIR(hg, KX_PT_H, KX_PT_G);
#undef DIR
    tr[KX_TR_A] = line_angle(oa, ba);
    tr[KX_TR_C] = line_angle(bc, dc);
    tr[KX_TR_D] = line_angle(dc, ed);
    tr[KX_TR_F] = line_angle(ef, gf);
    tr[KX_TR_G] = line_angle(gf, hg);
}

/* Intersection of circles (c1, r1) and (c2, r2) on the side `side` of the
** line c1 -> c2 (+1 left, -1 right). */
static int circle_meet(const double c1[2], double r1, const double c2[2],
                       double r2, int side, double out[2])
{
    double dx = c2[0] - c1[0], dy = c2[1] - c1[1];
    double d = hypot(dx, dy);
    if (!(d > 0) || d > r1 + r2 || d < fabs(r1 - r2)) return -1;
    double a = (r1 * r1 - r2 * r2 + d * d) / (2 * d);
    double h2 = r1 * r1 - a * a;
    double h = h2 > 0 ? sqrt(h2) : 0;
    double ux = dx / d, uy = dy / d;
    out[0] = c1[0] + a * ux - side * h * uy;
    out[1] = c1[1] + a * uy + side * h * ux;
    return 0;
}

int kx_kin_assemble(const kx_model *m, double theta, double q[KX_NQ],
                    char *err, size_t errsz)
{
    const kx_geometry *g = &m->geom;
    double p7 = -0.5 * PI - theta;
    double G[2] = { g->H[0] + g->GH * cos(p7 + g->delta),
                    g->H[1] + g->GH * sin(p7 + g->delta) };
    double F[2], C[2];
    if (circle_meet(g->E, g->EF, G, g->GF, +1, F) != 0) {
        snprintf(err, errsz, "knee %.3f deg: loop E-F-G cannot close",
                 theta * 180 / PI);
        return -1;
    }
    double p5 = atan2(F[1] - g->E[1], F[0] - g->E[0]);
    double p6 = atan2(F[1] - G[1], F[0] - G[0]);
    double D[2] = { g->E[0] + g->ED * cos(p5 + m->alpha),
                    g->E[1] + g->ED * sin(p5 + m->alpha) };
    if (circle_meet(g->B, g->BC, D, g->CD, -1, C) != 0) {
        snprintf(err, errsz, "knee %.3f deg: loop B-C-D cannot close",
                 theta * 180 / PI);
        return -1;
    }
    double p3 = atan2(C[1] - g->B[1], C[0] - g->B[0]);
    double p4 = atan2(C[1] - D[1], C[0] - D[0]);
    double A[2] = { g->B[0] + g->AB * cos(p3 - g->beta),
                    g->B[1] + g->AB * sin(p3 - g->beta) };
    double len = hypot(A[0] - g->O[0], A[1] - g->O[1]);
    q[KX_Q_PHI1] = atan2(A[1] - g->O[1], A[0] - g->O[0]);
    q[KX_Q_S1] = len - g->L2;
    q[KX_Q_PHI3] = p3;
    q[KX_Q_PHI4] = p4;
    q[KX_Q_PHI5] = p5;
    q[KX_Q_PHI6] = p6;
    q[KX_Q_PHI7] = p7;
    return 0;
}

/* Newton-Raphson on eq. (8) with coordinate `drive` held at `value`. */
static int newton(const kx_model *m, int drive, double value, double *q,
                  char *err, size_t errsz)
{
    q[drive] = value;
    for (int it = 0; it < NR_MAX_ITER; it++) {
        double r[6];
        loop_residual(m, q, r);
        double mx = 0;
        for (int i = 0; i < 6; i++) mx = fmax(mx, fabs(r[i]));
        if (!isfinite(mx)) break;
        if (mx < NR_TOL) return 0;
        double A[7][7], b[7], dx[7];
        full_jacobian(m, q, drive, A);
        for (int i = 0; i < 6; i++) b[i] = -r[i];
        b[6] = 0.0;
        if (solve7(7, A, b, dx) != 0) {
            snprintf(err, errsz, "singular pose (the linkage is at a dead point)");
            return -1;
        }
        double step = 0;
        for (int j = 0; j < 7; j++) step = fmax(step, fabs(dx[j]));
        /* Damp very large steps so a far guess does not jump branches. */
        double s = step > 0.3 ? 0.3 / step : 1.0;
        for (int j = 0; j < 7; j++) q[j] += s * dx[j];
    }
    snprintf(err, errsz, "Newton-Raphson did not converge");
    return -1;
}

static int finish_pose(const kx_model *m, kx_pose *out, int check_stroke,
                       char *err, size_t errsz)
{
    for (int j = 0; j < KX_NQ; j++)
        if (j != KX_Q_S1) out->q[j] = kx_wrap_angle(out->q[j]);
    memset(out->qd, 0, sizeof out->qd);
    memset(out->qdd, 0, sizeof out->qdd);
    out->knee = kx_wrap_angle(-0.5 * PI - out->q[KX_Q_PHI7]);
    out->knee_vel = out->knee_acc = 0.0;
    kx_kin_points(m, out->q, out->pt);
    transmission(out->pt, out->transmission);
    double s1 = out->q[KX_Q_S1];
    if (check_stroke &&
        (s1 < m->limits.stroke_min - 1e-12 || s1 > m->limits.stroke_max + 1e-12)) {
        snprintf(err, errsz, "knee %.3f deg needs stroke S1 = %.3f mm, outside "
                 "the device's %.1f-%.1f mm", out->knee * 180 / PI, s1 * 1e3,
                 m->limits.stroke_min * 1e3, m->limits.stroke_max * 1e3);
        return -1;
    }
    static const char *const trname[KX_NTR] = { "A", "C", "D", "F", "G" };
    for (int k = 0; k < KX_NTR; k++)
        if (out->transmission[k] < KX_MIN_TRANSMISSION) {
            snprintf(err, errsz, "knee %.3f deg: transmission angle at %s is "
                     "%.2f deg, under the %.0f deg minimum",
                     out->knee * 180 / PI, trname[k],
                     out->transmission[k] * 180 / PI,
                     KX_MIN_TRANSMISSION * 180 / PI);
            return -1;
        }
    return 0;
}

int kx_kin_solve_knee(const kx_model *m, double theta, const double *guess,
                      kx_pose *out, char *err, size_t errsz)
{
    double g[KX_NQ];
    if (guess) memcpy(g, guess, sizeof g);   /* guess may alias out->q */
    memset(out, 0, sizeof *out);
    if (!isfinite(theta)) {
        snprintf(err, errsz, "knee angle is not a finite number");
        return -1;
    }
    if (guess) {
        memcpy(out->q, g, sizeof out->q);
    } else if (kx_kin_assemble(m, theta, out->q, err, errsz) != 0) {
        return -1;
    }
    /* Keep the guess's angles continuous with the target phi7. */
    double p7 = -0.5 * PI - theta;
    out->q[KX_Q_PHI7] = p7;
    char msg[160];
    if (newton(m, KX_Q_PHI7, p7, out->q, msg, sizeof msg) != 0) {
        snprintf(err, errsz, "knee %.3f deg cannot be reached: %s",
                 theta * 180 / PI, msg);
        return -1;
    }
    return finish_pose(m, out, 1, err, errsz);
}

int kx_kin_close_knee(const kx_model *m, double theta, double q[KX_NQ],
                      char *err, size_t errsz)
{
    if (!isfinite(theta)) {
        snprintf(err, errsz, "knee angle is not a finite number");
        return -1;
    }
    double w[KX_NQ];
    memcpy(w, q, sizeof w);
    char msg[160];
    if (newton(m, KX_Q_PHI7, -0.5 * PI - theta, w, msg, sizeof msg) != 0) {
        snprintf(err, errsz, "knee %.3f deg: the loops do not close: %s",
                 theta * 180 / PI, msg);
        return -1;
    }
    memcpy(q, w, sizeof w);
    return 0;
}

int kx_kin_solve_stroke(const kx_model *m, double s1, const double *guess,
                        kx_pose *out, char *err, size_t errsz)
{
    double g[KX_NQ];
    memcpy(g, guess ? guess : m->ref_pose, sizeof g);   /* guess may alias out->q */
    memset(out, 0, sizeof *out);
    if (!isfinite(s1)) {
        snprintf(err, errsz, "stroke is not a finite number");
        return -1;
    }
    if (s1 < m->limits.stroke_min - 1e-12 || s1 > m->limits.stroke_max + 1e-12) {
        snprintf(err, errsz, "stroke S1 = %.3f mm is outside the device's "
                 "%.1f-%.1f mm", s1 * 1e3, m->limits.stroke_min * 1e3,
                 m->limits.stroke_max * 1e3);
        return -1;
    }
    memcpy(out->q, g, sizeof out->q);
    char msg[160];
    if (newton(m, KX_Q_S1, s1, out->q, msg, sizeof msg) != 0) {
        snprintf(err, errsz, "stroke %.3f mm cannot be reached: %s", s1 * 1e3, msg);
        return -1;
    }
    return finish_pose(m, out, 0, err, errsz);
}

static int rates(const kx_model *m, kx_pose *p, int drive, double vd,
                 double ad, char *err, size_t errsz)
{
    double A[7][7], b[7], x[7], h[6];
    full_jacobian(m, p->q, drive, A);
    for (int i = 0; i < 6; i++) b[i] = 0.0;
    b[6] = vd;
    if (solve7(7, A, b, x) != 0) {
        snprintf(err, errsz, "singular pose: velocities undefined");
        return -1;
    }
    memcpy(p->qd, x, sizeof p->qd);
    full_jacobian(m, p->q, drive, A);
    loop_hterms(m, p->q, p->qd, h);
    for (int i = 0; i < 6; i++) b[i] = -h[i];
    b[6] = ad;
    if (solve7(7, A, b, x) != 0) {
        snprintf(err, errsz, "singular pose: accelerations undefined");
        return -1;
    }
    memcpy(p->qdd, x, sizeof p->qdd);
    p->knee_vel = -p->qd[KX_Q_PHI7];
    p->knee_acc = -p->qdd[KX_Q_PHI7];
    return 0;
}

int kx_kin_rates_knee(const kx_model *m, kx_pose *p, double theta_d,
                      double theta_dd, char *err, size_t errsz)
{
    return rates(m, p, KX_Q_PHI7, -theta_d, -theta_dd, err, errsz);
}

int kx_kin_rates_stroke(const kx_model *m, kx_pose *p, double s1_d,
                        double s1_dd, char *err, size_t errsz)
{
    return rates(m, p, KX_Q_S1, s1_d, s1_dd, err, errsz);
}

/* Point P = base + L (cos a, sin a) with a rotating: its velocity and
** acceleration. */
static void rot_point(const double base[2], double L, double a, double w,
                      double dw, kx_frame_state *o)
{
    double c = cos(a), s = sin(a);
    o->p[0] = base[0] + L * c;
    o->p[1] = base[1] + L * s;
    o->v[0] = -L * s * w;
    o->v[1] = L * c * w;
    o->a[0] = -L * s * dw - L * c * w * w;
    o->a[1] = L * c * dw - L * s * w * w;
}

void kx_kin_frame(const kx_model *m, const kx_pose *p, int body,
                  kx_frame_state *o)
{
    const kx_geometry *g = &m->geom;
    const double *q = p->q, *qd = p->qd, *qdd = p->qdd;
    memset(o, 0, sizeof *o);
    switch (body) {
    case 1: case 2: {
        o->ang = q[KX_Q_PHI1]; o->w = qd[KX_Q_PHI1]; o->dw = qdd[KX_Q_PHI1];
        if (body == 1) { o->p[0] = g->O[0]; o->p[1] = g->O[1]; break; }
        double c = cos(o->ang), s = sin(o->ang);
        double L = q[KX_Q_S1] + g->L2, Ld = qd[KX_Q_S1], Ldd = qdd[KX_Q_S1];
        double w = o->w, dw = o->dw;
        o->p[0] = g->O[0] + L * c;
        o->p[1] = g->O[1] + L * s;
        o->v[0] = Ld * c - L * s * w;
        o->v[1] = Ld * s + L * c * w;
        o->a[0] = Ldd * c - 2 * Ld * s * w - L * s * dw - L * c * w * w;
        o->a[1] = Ldd * s + 2 * Ld * c * w + L * c * dw - L * s * w * w;
        break;
    }
    case 3:
        o->p[0] = g->B[0]; o->p[1] = g->B[1];
        o->ang = q[KX_Q_PHI3]; o->w = qd[KX_Q_PHI3]; o->dw = qdd[KX_Q_PHI3];
        break;
    case 4:
        rot_point(g->E, g->ED, q[KX_Q_PHI5] + m->alpha, qd[KX_Q_PHI5],
                  qdd[KX_Q_PHI5], o);
        o->ang = q[KX_Q_PHI4]; o->w = qd[KX_Q_PHI4]; o->dw = qdd[KX_Q_PHI4];
        break;
    case 5:
        o->p[0] = g->E[0]; o->p[1] = g->E[1];
        o->ang = q[KX_Q_PHI5]; o->w = qd[KX_Q_PHI5]; o->dw = qdd[KX_Q_PHI5];
        break;
    case 6:
        rot_point(g->H, g->GH, q[KX_Q_PHI7] + g->delta, qd[KX_Q_PHI7],
                  qdd[KX_Q_PHI7], o);
        o->ang = q[KX_Q_PHI6]; o->w = qd[KX_Q_PHI6]; o->dw = qdd[KX_Q_PHI6];
        break;
    case 7:
        o->p[0] = g->H[0]; o->p[1] = g->H[1];
        o->ang = q[KX_Q_PHI7]; o->w = qd[KX_Q_PHI7]; o->dw = qdd[KX_Q_PHI7];
        break;
    default:
        break;   /* 0: the thigh frame, at rest */
    }
}
