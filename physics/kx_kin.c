/*
** kx_kin — kinematics of the knee linkage: the paper's eq. (8) solved by
** Newton-Raphson, velocities and accelerations from the Jacobian.
*/
#include "kx_kin.h"
#include "kx_base.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define NR_MAX_ITER 50
#define NR_TOL 1e-13          /* m, residual of eq. (8) */


/* The cosines and sines of the angles eq. (8) and its Jacobian use, each
** computed once per pose. */
typedef struct trig {
    double c1, s1;      /* phi1 */
    double c3, s3;      /* phi3 */
    double c3b, s3b;    /* phi3 - beta */
    double c4, s4;      /* phi4 */
    double c5, s5;      /* phi5 */
    double c5a, s5a;    /* phi5 + alpha */
    double c6, s6;      /* phi6 */
    double c7, s7;      /* phi7 */
    double c7d, s7d;    /* phi7 + delta */
} trig;

static void trig_eval(const kx_model *m, const double *q, trig *t)
{
    const kx_geometry *g = &m->geom;
    double p1 = q[KX_Q_PHI1], p3 = q[KX_Q_PHI3], p4 = q[KX_Q_PHI4];
    double p5 = q[KX_Q_PHI5], p6 = q[KX_Q_PHI6], p7 = q[KX_Q_PHI7];
    t->c1 = cos(p1); t->s1 = sin(p1);
    t->c3 = cos(p3); t->s3 = sin(p3);
    t->c3b = cos(p3 - g->beta); t->s3b = sin(p3 - g->beta);
    t->c4 = cos(p4); t->s4 = sin(p4);
    t->c5 = cos(p5); t->s5 = sin(p5);
    t->c5a = cos(p5 + m->alpha); t->s5a = sin(p5 + m->alpha);
    t->c6 = cos(p6); t->s6 = sin(p6);
    t->c7 = cos(p7); t->s7 = sin(p7);
    t->c7d = cos(p7 + g->delta); t->s7d = sin(p7 + g->delta);
}

/* The six loop equations of eq. (8) at q (t: its trig_eval). */
static void loop_residual_t(const kx_model *m, const double *q, const trig *t,
                            double r[6])
{
    const kx_geometry *g = &m->geom;
    double s1 = q[KX_Q_S1];
    r[0] = g->H[0] + g->GH * t->c7d + g->GF * t->c6
         - g->E[0] - g->EF * t->c5;
    r[1] = g->H[1] + g->GH * t->s7d + g->GF * t->s6
         - g->E[1] - g->EF * t->s5;
    r[2] = g->E[0] + g->ED * t->c5a + g->CD * t->c4
         - g->B[0] - g->BC * t->c3;
    r[3] = g->E[1] + g->ED * t->s5a + g->CD * t->s4
         - g->B[1] - g->BC * t->s3;
    r[4] = g->O[0] + (s1 + g->L2) * t->c1 - g->B[0] - g->AB * t->c3b;
    r[5] = g->O[1] + (s1 + g->L2) * t->s1 - g->B[1] - g->AB * t->s3b;
}

static void loop_residual(const kx_model *m, const double *q, double r[6])
{
    trig t;
    trig_eval(m, q, &t);
    loop_residual_t(m, q, &t, r);
}

/* Jacobian of the six loop equations by q (6 x 7), row-major. */
static void loop_jacobian_t(const kx_model *m, const double *q, const trig *t,
                            double J[6][7])
{
    const kx_geometry *g = &m->geom;
    double s1 = q[KX_Q_S1];
    memset(J, 0, sizeof(double) * 42);
    J[0][KX_Q_PHI5] = g->EF * t->s5;
    J[0][KX_Q_PHI6] = -g->GF * t->s6;
    J[0][KX_Q_PHI7] = -g->GH * t->s7d;
    J[1][KX_Q_PHI5] = -g->EF * t->c5;
    J[1][KX_Q_PHI6] = g->GF * t->c6;
    J[1][KX_Q_PHI7] = g->GH * t->c7d;
    J[2][KX_Q_PHI3] = g->BC * t->s3;
    J[2][KX_Q_PHI4] = -g->CD * t->s4;
    J[2][KX_Q_PHI5] = -g->ED * t->s5a;
    J[3][KX_Q_PHI3] = -g->BC * t->c3;
    J[3][KX_Q_PHI4] = g->CD * t->c4;
    J[3][KX_Q_PHI5] = g->ED * t->c5a;
    J[4][KX_Q_PHI1] = -(s1 + g->L2) * t->s1;
    J[4][KX_Q_S1] = t->c1;
    J[4][KX_Q_PHI3] = g->AB * t->s3b;
    J[5][KX_Q_PHI1] = (s1 + g->L2) * t->c1;
    J[5][KX_Q_S1] = t->s1;
    J[5][KX_Q_PHI3] = -g->AB * t->c3b;
}

/* The velocity-product terms of the second time derivative of the loop
** equations: d2E/dt2 = J qdd + h(q, qd). */
static void loop_hterms_t(const kx_model *m, const double *q, const trig *t,
                          const double *qd, double h[6])
{
    const kx_geometry *g = &m->geom;
    double s1 = q[KX_Q_S1];
    double w1 = qd[KX_Q_PHI1], v1 = qd[KX_Q_S1], w3 = qd[KX_Q_PHI3];
    double w4 = qd[KX_Q_PHI4], w5 = qd[KX_Q_PHI5], w6 = qd[KX_Q_PHI6];
    double w7 = qd[KX_Q_PHI7];
    h[0] = -g->GH * t->c7d * w7 * w7 - g->GF * t->c6 * w6 * w6
         + g->EF * t->c5 * w5 * w5;
    h[1] = -g->GH * t->s7d * w7 * w7 - g->GF * t->s6 * w6 * w6
         + g->EF * t->s5 * w5 * w5;
    h[2] = -g->ED * t->c5a * w5 * w5 - g->CD * t->c4 * w4 * w4
         + g->BC * t->c3 * w3 * w3;
    h[3] = -g->ED * t->s5a * w5 * w5 - g->CD * t->s4 * w4 * w4
         + g->BC * t->s3 * w3 * w3;
    h[4] = -2.0 * v1 * w1 * t->s1 - (s1 + g->L2) * t->c1 * w1 * w1
         + g->AB * t->c3b * w3 * w3;
    h[5] = 2.0 * v1 * w1 * t->c1 - (s1 + g->L2) * t->s1 * w1 * w1
         + g->AB * t->s3b * w3 * w3;
}

/* A x = b for the 7 x 7 systems (kx_solve_dense, kx_base.h). */
static int solve7(int n, double A[7][7], double b[7], double x[7])
{
    return kx_solve_dense(n, 7, &A[0][0], b, x, 1e-14);
}

/* The 7 x 7 system matrix: loop Jacobian J plus the driving row (unit row
** on coordinate `drive`). */
static void full_matrix(const double J[6][7], int drive, double A[7][7])
{
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 7; j++) A[i][j] = J[i][j];
    for (int j = 0; j < 7; j++) A[6][j] = (j == drive) ? 1.0 : 0.0;
}

/*
** [J; unit row on phi7] x = (b, x7), the operations of kx_solve_dense's
** elimination of it (tiny 1e-14) without those on its zeros.  With phi7
** given, the matrix is block triangular: the loop O-A-B (rows 4-5) holds the
** only entries of phi1 and S1, the loop E-D-C-B (rows 2-3) the others of
** phi3 and phi4, the loop H-G-F-E (rows 0-1) those of phi5 and phi6.  So the
** elimination meets the same three 2 x 2 pivots in that order (its row
** swaps decide only the order of rows 0 and 1), and every operation left
** out subtracts a zero: the same x to the bit (but for the sign of an
** exact zero), and a singular pose told exactly as kx_solve_dense tells it.
*/
static int solve_knee_exact(const double J[6][7], const double b[6], double x7,
                            double x[7])
{
    const double tiny = 1e-14;
    /* columns phi1, S1: pivot row P of rows 4-5 (the later only if larger) */
    int P = 4, O = 5;
    double best = 0.0;
    if (fabs(J[4][KX_Q_PHI1]) > best) best = fabs(J[4][KX_Q_PHI1]);
    if (fabs(J[5][KX_Q_PHI1]) > best) { best = fabs(J[5][KX_Q_PHI1]); P = 5; O = 4; }
    if (!(best > tiny)) return -1;
    double aP1 = J[P][KX_Q_PHI1], aPs = J[P][KX_Q_S1], aP3 = J[P][KX_Q_PHI3], bP = b[P];
    double aOs = J[O][KX_Q_S1], aO3 = J[O][KX_Q_PHI3], bO = b[O];
    double f = J[O][KX_Q_PHI1] / aP1;
    if (f != 0.0) { aOs -= f * aPs; aO3 -= f * aP3; bO -= f * bP; }
    if (!(fabs(aOs) > tiny)) return -1;
    /* columns phi3, phi4: rows 2-3 */
    int P2 = 2, O2 = 3;
    best = fabs(J[2][KX_Q_PHI3]);
    if (fabs(J[3][KX_Q_PHI3]) > best) { best = fabs(J[3][KX_Q_PHI3]); P2 = 3; O2 = 2; }
    if (!(best > tiny)) return -1;
    double c3 = J[P2][KX_Q_PHI3], c4 = J[P2][KX_Q_PHI4], c5 = J[P2][KX_Q_PHI5], cb = b[P2];
    double d4 = J[O2][KX_Q_PHI4], d5 = J[O2][KX_Q_PHI5], db = b[O2];
    f = J[O2][KX_Q_PHI3] / c3;
    if (f != 0.0) { d4 -= f * c4; d5 -= f * c5; db -= f * cb; }
    if (!(fabs(d4) > tiny)) return -1;
    /* columns phi5, phi6: rows 0-1, row 1 first when row 5 was the pivot */
    int r0 = P == 5 ? 1 : 0, r1 = 1 - r0;
    int P1 = r0, O1 = r1;
    best = fabs(J[r0][KX_Q_PHI5]);
    if (fabs(J[r1][KX_Q_PHI5]) > best) { best = fabs(J[r1][KX_Q_PHI5]); P1 = r1; O1 = r0; }
    if (!(best > tiny)) return -1;
    double e5 = J[P1][KX_Q_PHI5], e6 = J[P1][KX_Q_PHI6], e7 = J[P1][KX_Q_PHI7], eb = b[P1];
    double g6 = J[O1][KX_Q_PHI6], g7 = J[O1][KX_Q_PHI7], gb = b[O1];
    f = J[O1][KX_Q_PHI5] / e5;
    if (f != 0.0) { g6 -= f * e6; g7 -= f * e7; gb -= f * eb; }
    if (!(fabs(g6) > tiny)) return -1;
    /* back substitution, in kx_solve_dense's order */
    double s;
    x[KX_Q_PHI7] = x7 / 1.0;
    s = gb; s -= g7 * x[KX_Q_PHI7];
    x[KX_Q_PHI6] = s / g6;
    s = eb; s -= e6 * x[KX_Q_PHI6]; s -= e7 * x[KX_Q_PHI7];
    x[KX_Q_PHI5] = s / e5;
    s = db; s -= d5 * x[KX_Q_PHI5];
    x[KX_Q_PHI4] = s / d4;
    s = cb; s -= c4 * x[KX_Q_PHI4]; s -= c5 * x[KX_Q_PHI5];
    x[KX_Q_PHI3] = s / c3;
    s = bO; s -= aO3 * x[KX_Q_PHI3];
    x[KX_Q_S1] = s / aOs;
    s = bP; s -= aPs * x[KX_Q_S1]; s -= aP3 * x[KX_Q_PHI3];
    x[KX_Q_PHI1] = s / aP1;
    return 0;
}

/* [J; unit row on `drive`] x = (b, xd). */
static int solve_drive(const double J[6][7], int drive, const double b[6], double xd,
                       double x[7])
{
    if (drive == KX_Q_PHI7) return solve_knee_exact(J, b, xd, x);
    double A[7][7], bb[7];
    full_matrix(J, drive, A);
    for (int i = 0; i < 6; i++) bb[i] = b[i];
    bb[6] = xd;
    return solve7(7, A, bb, x);
}

double kx_kin_residual(const kx_model *m, const double q[KX_NQ])
{
    double r[6], mx = 0;
    loop_residual(m, q, r);
    for (int i = 0; i < 6; i++) if (fabs(r[i]) > mx || isnan(r[i])) mx = fabs(r[i]);
    return mx;
}

static void points_t(const kx_model *m, const double *q, const trig *t,
                     double pt[KX_NPOINT][2])
{
    const kx_geometry *g = &m->geom;
    double s1 = q[KX_Q_S1];
    pt[KX_PT_O][0] = g->O[0]; pt[KX_PT_O][1] = g->O[1];
    pt[KX_PT_B][0] = g->B[0]; pt[KX_PT_B][1] = g->B[1];
    pt[KX_PT_E][0] = g->E[0]; pt[KX_PT_E][1] = g->E[1];
    pt[KX_PT_H][0] = g->H[0]; pt[KX_PT_H][1] = g->H[1];
    pt[KX_PT_A][0] = g->O[0] + (s1 + g->L2) * t->c1;
    pt[KX_PT_A][1] = g->O[1] + (s1 + g->L2) * t->s1;
    pt[KX_PT_C][0] = g->B[0] + g->BC * t->c3;
    pt[KX_PT_C][1] = g->B[1] + g->BC * t->s3;
    pt[KX_PT_D][0] = g->E[0] + g->ED * t->c5a;
    pt[KX_PT_D][1] = g->E[1] + g->ED * t->s5a;
    pt[KX_PT_F][0] = g->E[0] + g->EF * t->c5;
    pt[KX_PT_F][1] = g->E[1] + g->EF * t->s5;
    pt[KX_PT_G][0] = g->H[0] + g->GH * t->c7d;
    pt[KX_PT_G][1] = g->H[1] + g->GH * t->s7d;
    pt[KX_PT_I][0] = g->H[0] + g->HI * t->c7;
    pt[KX_PT_I][1] = g->H[1] + g->HI * t->s7;
}

void kx_kin_points(const kx_model *m, const double q[KX_NQ],
                   double pt[KX_NPOINT][2])
{
    trig t;
    trig_eval(m, q, &t);
    points_t(m, q, &t, pt);
}

/* Acute angle between two lines with directions u and v (the links'
** lengths are far from under- or overflow: one square root, no hypot). */
static double line_angle(const double u[2], const double v[2])
{
    double uu = u[0] * u[0] + u[1] * u[1], vv = v[0] * v[0] + v[1] * v[1];
    if (uu <= 0 || vv <= 0) return 0;
    double c = fabs(u[0] * v[0] + u[1] * v[1]) / sqrt(uu * vv);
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

/* Both meeting points of circles (c1, r1) and (c2, r2): out[0] on the left
** of the line c1 -> c2 (side +1), out[1] on its right (side -1). */
static int circle_meet2(const double c1[2], double r1, const double c2[2],
                        double r2, double out[2][2])
{
    double dx = c2[0] - c1[0], dy = c2[1] - c1[1];
    double d = hypot(dx, dy);
    if (!(d > 0) || d > r1 + r2 || d < fabs(r1 - r2)) return -1;
    double a = (r1 * r1 - r2 * r2 + d * d) / (2 * d);
    double h2 = r1 * r1 - a * a;
    double h = h2 > 0 ? sqrt(h2) : 0;
    double ux = dx / d, uy = dy / d;
    for (int k = 0; k < 2; k++) {
        int side = k ? -1 : +1;
        out[k][0] = c1[0] + a * ux - side * h * uy;
        out[k][1] = c1[1] + a * uy + side * h * ux;
    }
    return 0;
}

/* The rest of a closed-form pose from the loops' angles: A at the rocker's
** arm (c3b, s3b = cos, sin of phi3 - beta), then phi1 and S1; fills q. */
static void close_pose(const kx_model *m, double p3, double p4, double p5, double p6,
                       double p7, double c3b, double s3b, double q[KX_NQ])
{
    const kx_geometry *g = &m->geom;
    double A[2] = { g->B[0] + g->AB * c3b, g->B[1] + g->AB * s3b };
    double len = hypot(A[0] - g->O[0], A[1] - g->O[1]);
    q[KX_Q_PHI1] = atan2(A[1] - g->O[1], A[0] - g->O[0]);
    q[KX_Q_S1] = len - g->L2;
    q[KX_Q_PHI3] = p3;
    q[KX_Q_PHI4] = p4;
    q[KX_Q_PHI5] = p5;
    q[KX_Q_PHI6] = p6;
    q[KX_Q_PHI7] = p7;
}

static int closed_form(const kx_model *m, double p7, const double *guess,
                       double q[KX_NQ], trig *t);

int kx_kin_assemble(const kx_model *m, double theta, double q[KX_NQ],
                    char *err, size_t errsz)
{
    trig t;
    int rc = closed_form(m, -0.5 * KX_PI - theta, NULL, q, &t);
    if (rc != 0)
        return kx_fail(err, errsz, "knee %.3f deg: loop %s cannot close",
                       theta / KX_DEG, rc == 1 ? "E-F-G" : "B-C-D");
    return 0;
}

/* Newton-Raphson on eq. (8) with coordinate `drive` held at `value`.  On
** success *t holds the trig_eval of the q returned; have_t: *t is already
** that of q (with q[drive] == value) on entry. */
static int newton(const kx_model *m, int drive, double value, double *q, trig *t,
                  int have_t, char *err, size_t errsz)
{
    q[drive] = value;
    for (int it = 0; it < NR_MAX_ITER; it++) {
        double r[6];
        if (!have_t) trig_eval(m, q, t);
        have_t = 0;
        loop_residual_t(m, q, t, r);
        double mx = 0;
        for (int i = 0; i < 6; i++) mx = fmax(mx, fabs(r[i]));
        if (!isfinite(mx)) break;
        if (mx < NR_TOL) return 0;
        double J[6][7], b[6], dx[7];
        loop_jacobian_t(m, q, t, J);
        for (int i = 0; i < 6; i++) b[i] = -r[i];
        if (solve_drive(J, drive, b, 0.0, dx) != 0) {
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

/* t: the trig_eval of out->q as Newton left it (before the wrap). */
static int finish_pose(const kx_model *m, kx_pose *out, trig *t, int check_stroke,
                       char *err, size_t errsz)
{
    int moved = 0;
    for (int j = 0; j < KX_NQ; j++)
        if (j != KX_Q_S1) {
            double w = kx_wrap_angle(out->q[j]);
            moved |= w != out->q[j];
            out->q[j] = w;
        }
    if (moved) trig_eval(m, out->q, t);
    memset(out->qd, 0, sizeof out->qd);
    memset(out->qdd, 0, sizeof out->qdd);
    out->knee = kx_wrap_angle(-0.5 * KX_PI - out->q[KX_Q_PHI7]);
    out->knee_vel = out->knee_acc = 0.0;
    points_t(m, out->q, t, out->pt);
    transmission(out->pt, out->transmission);
    double s1 = out->q[KX_Q_S1];
    if (check_stroke &&
        (s1 < m->limits.stroke_min - 1e-12 || s1 > m->limits.stroke_max + 1e-12)) {
        snprintf(err, errsz, "knee %.3f deg needs stroke S1 = %.3f mm, outside "
                 "the device's %.1f-%.1f mm", out->knee / KX_DEG, s1 * 1e3,
                 m->limits.stroke_min * 1e3, m->limits.stroke_max * 1e3);
        return -1;
    }
    static const char *const trname[KX_NTR] = { "A", "C", "D", "F", "G" };
    for (int k = 0; k < KX_NTR; k++)
        if (out->transmission[k] < KX_MIN_TRANSMISSION) {
            snprintf(err, errsz, "knee %.3f deg: transmission angle at %s is "
                     "%.2f deg, under the %.0f deg minimum",
                     out->knee / KX_DEG, trname[k],
                     out->transmission[k] / KX_DEG,
                     KX_MIN_TRANSMISSION / KX_DEG);
            return -1;
        }
    return 0;
}

/* Of the two angles a[0], a[1], the one nearer the guess's angle g: its
** index, or -1 when the choice is not clear (the nearer one far from g, or
** the other not much farther). */
static int nearer(const double a[2], double g)
{
    double d0 = fabs(kx_wrap_angle(a[0] - g)), d1 = fabs(kx_wrap_angle(a[1] - g));
    int k = d1 < d0;
    double dn = k ? d1 : d0, df = k ? d0 : d1;
    if (!(dn < 0.25) || !(df > 3.0 * dn + 1e-3)) return -1;
    return k;
}

/*
** The pose at phi7 = p7 in closed form.  guess NULL: on the assembly branch
** (F on the left of E -> G, C on the right of B -> D; kx_kin_assemble);
** else on the branch of the guess: each loop's meeting point the one whose
** angle (phi5, phi3) is nearer the guess's.  Fills q and the trig_eval of
** q.  Returns 0; 1 or 2 when loop E-F-G or B-C-D does not close; 3 when the
** guess's branch is not clear (then Newton from the guess decides).
*/
static int closed_form(const kx_model *m, double p7, const double *guess,
                       double q[KX_NQ], trig *t)
{
    const kx_geometry *g = &m->geom;
    t->c7d = cos(p7 + g->delta); t->s7d = sin(p7 + g->delta);
    double G[2] = { g->H[0] + g->GH * t->c7d, g->H[1] + g->GH * t->s7d };
    double F[2][2], C[2][2], a[2];
    if (circle_meet2(g->E, g->EF, G, g->GF, F) != 0) return 1;
    for (int k = 0; k < 2; k++) a[k] = atan2(F[k][1] - g->E[1], F[k][0] - g->E[0]);
    int kf = guess ? nearer(a, guess[KX_Q_PHI5]) : 0;
    if (kf < 0) return 3;
    double p5 = a[kf];
    double p6 = atan2(F[kf][1] - G[1], F[kf][0] - G[0]);
    t->c5a = cos(p5 + m->alpha); t->s5a = sin(p5 + m->alpha);
    double D[2] = { g->E[0] + g->ED * t->c5a, g->E[1] + g->ED * t->s5a };
    if (circle_meet2(g->B, g->BC, D, g->CD, C) != 0) return 2;
    for (int k = 0; k < 2; k++) a[k] = atan2(C[k][1] - g->B[1], C[k][0] - g->B[0]);
    int kc = guess ? nearer(a, guess[KX_Q_PHI3]) : 1;
    if (kc < 0) return 3;
    double p3 = a[kc];
    double p4 = atan2(C[kc][1] - D[1], C[kc][0] - D[0]);
    t->c3b = cos(p3 - g->beta); t->s3b = sin(p3 - g->beta);
    close_pose(m, p3, p4, p5, p6, p7, t->c3b, t->s3b, q);
    t->c1 = cos(q[KX_Q_PHI1]); t->s1 = sin(q[KX_Q_PHI1]);
    t->c3 = cos(p3); t->s3 = sin(p3);
    t->c4 = cos(p4); t->s4 = sin(p4);
    t->c5 = cos(p5); t->s5 = sin(p5);
    t->c6 = cos(p6); t->s6 = sin(p6);
    t->c7 = cos(p7); t->s7 = sin(p7);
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
    double p7 = -0.5 * KX_PI - theta;
    out->q[KX_Q_PHI7] = p7;
    char msg[160];
    trig t;
    if (newton(m, KX_Q_PHI7, p7, out->q, &t, 0, msg, sizeof msg) != 0) {
        snprintf(err, errsz, "knee %.3f deg cannot be reached: %s",
                 theta / KX_DEG, msg);
        return -1;
    }
    return finish_pose(m, out, &t, 1, err, errsz);
}

int kx_kin_track_knee(const kx_model *m, double theta, const double guess[KX_NQ],
                      kx_pose *out, char *err, size_t errsz)
{
    double g[KX_NQ];
    memcpy(g, guess, sizeof g);   /* guess may alias out->q */
    if (!isfinite(theta)) return kx_kin_solve_knee(m, theta, g, out, err, errsz);
    memset(out, 0, sizeof *out);
    trig t;
    char msg[160];
    /* the closed form on the guess's branch, checked by Newton's test (it
    ** iterates on if the check fails) */
    if (closed_form(m, kx_wrap_angle(-0.5 * KX_PI - theta), g, out->q, &t) != 0 ||
        newton(m, KX_Q_PHI7, out->q[KX_Q_PHI7], out->q, &t, 1, msg, sizeof msg) != 0)
        return kx_kin_solve_knee(m, theta, g, out, err, errsz);
    return finish_pose(m, out, &t, 1, err, errsz);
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
    trig t;
    if (newton(m, KX_Q_PHI7, -0.5 * KX_PI - theta, w, &t, 0, msg, sizeof msg) != 0) {
        snprintf(err, errsz, "knee %.3f deg: the loops do not close: %s",
                 theta / KX_DEG, msg);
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
    trig t;
    if (newton(m, KX_Q_S1, s1, out->q, &t, 0, msg, sizeof msg) != 0) {
        snprintf(err, errsz, "stroke %.3f mm cannot be reached: %s", s1 * 1e3, msg);
        return -1;
    }
    return finish_pose(m, out, &t, 0, err, errsz);
}

static int rates(const kx_model *m, kx_pose *p, int drive, double vd,
                 double ad, char *err, size_t errsz)
{
    double J[6][7], b[6], x[7], h[6];
    trig t;
    trig_eval(m, p->q, &t);
    loop_jacobian_t(m, p->q, &t, J);
    for (int i = 0; i < 6; i++) b[i] = 0.0;
    if (solve_drive(J, drive, b, vd, x) != 0) {
        snprintf(err, errsz, "singular pose: velocities undefined");
        return -1;
    }
    memcpy(p->qd, x, sizeof p->qd);
    loop_hterms_t(m, p->q, &t, p->qd, h);
    for (int i = 0; i < 6; i++) b[i] = -h[i];
    if (solve_drive(J, drive, b, ad, x) != 0) {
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
