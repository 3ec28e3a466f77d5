/*
** kx_clear — the linkage's clearance with itself (see kx_clear.h).
*/
#include "kx_clear.h"
#include "kx_base.h"

#include <math.h>
#include <stdio.h>


static double dot2(const double a[2], const double b[2]) { return a[0] * b[0] + a[1] * b[1]; }

/* Distance from point p to segment a-b. */
static double point_seg(const double p[2], const double a[2], const double b[2])
{
    double ab[2] = { b[0] - a[0], b[1] - a[1] }, ap[2] = { p[0] - a[0], p[1] - a[1] };
    double l2 = dot2(ab, ab), t = l2 > 0 ? dot2(ap, ab) / l2 : 0.0;
    if (t < 0) t = 0;
    if (t > 1) t = 1;
    return hypot(ap[0] - t * ab[0], ap[1] - t * ab[1]);
}

static double cross3(const double o[2], const double a[2], const double b[2])
{
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

double kx_clear_segments(const double a0[2], const double a1[2], const double b0[2],
                         const double b1[2])
{
    double d1 = cross3(a0, a1, b0), d2 = cross3(a0, a1, b1);
    double d3 = cross3(b0, b1, a0), d4 = cross3(b0, b1, a1);
    if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) &&
        ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
        return 0.0;                                   /* proper crossing */
    double d = point_seg(a0, b0, b1), e;
    if ((e = point_seg(a1, b0, b1)) < d) d = e;
    if ((e = point_seg(b0, a0, a1)) < d) d = e;
    if ((e = point_seg(b1, a0, a1)) < d) d = e;
    return d;
}

double kx_clear_capsules(const kx_capsule *p, const kx_capsule *q)
{
    return kx_clear_segments(p->a, p->b, q->a, q->b) - p->r - q->r;
}

/* x and y extents of a mesh in its element frame. */
static void extents(const kx_mesh *m, double lo[2], double hi[2])
{
    lo[0] = lo[1] = INFINITY;
    hi[0] = hi[1] = -INFINITY;
    for (int i = 0; i < m->nvert; i++)
        for (int k = 0; k < 2; k++) {
            double v = m->vert[3 * i + k];
            if (v < lo[k]) lo[k] = v;
            if (v > hi[k]) hi[k] = v;
        }
}

static void to_thigh(const kx_frame_state *f, double x, double y, double out[2])
{
    double c = cos(f->ang), s = sin(f->ang);
    out[0] = f->p[0] + c * x - s * y;
    out[1] = f->p[1] + s * x + c * y;
}

/* The extents of every element's mesh (pose-independent: computed once
** per check, not once per pose). */
typedef struct ext { double lo[KX_NBODY][2], hi[KX_NBODY][2]; } ext;

static void all_extents(const kx_model *m, ext *x)
{
    for (int b = 1; b < KX_NBODY; b++)
        if (m->mesh[b].nvert > 0) extents(&m->mesh[b], x->lo[b], x->hi[b]);
}

static int outline(const kx_model *m, const kx_pose *p, int body, const double lo[2],
                   const double hi[2], kx_capsule out[2])
{
    if (body == 5) {
        /* the triangle E, D, F as its two arms from E; the plate's
        ** half-width is the extent on the side away from F */
        double r = -lo[1];
        if (!(r > 0)) r = 0.5 * (hi[1] - lo[1]);
        for (int k = 0; k < 2; k++) {
            out[k].a[0] = p->pt[KX_PT_E][0];
            out[k].a[1] = p->pt[KX_PT_E][1];
            out[k].r = r;
        }
        out[0].b[0] = p->pt[KX_PT_D][0]; out[0].b[1] = p->pt[KX_PT_D][1];
        out[1].b[0] = p->pt[KX_PT_F][0]; out[1].b[1] = p->pt[KX_PT_F][1];
        return 2;
    }
    kx_frame_state f;
    kx_kin_frame(m, p, body, &f);
    double r = 0.5 * (hi[1] - lo[1]), yc = 0.5 * (hi[1] + lo[1]);
    double x0 = lo[0] + r, x1 = hi[0] - r;
    if (x1 < x0) x0 = x1 = 0.5 * (lo[0] + hi[0]);
    to_thigh(&f, x0, yc, out[0].a);
    to_thigh(&f, x1, yc, out[0].b);
    out[0].r = r;
    return 1;
}

int kx_clear_outline(const kx_model *m, const kx_pose *p, int body, kx_capsule out[2])
{
    if (body < 1 || body >= KX_NBODY || m->mesh[body].nvert <= 0) return 0;
    double lo[2], hi[2];
    extents(&m->mesh[body], lo, hi);
    return outline(m, p, body, lo, hi, out);
}

int kx_clear_pair(int a, int b)
{
    if (a == b || a <= 0 || b <= 0 || a >= KX_NBODY || b >= KX_NBODY) return 0;
    if ((a == 1 && b == 2) || (a == 2 && b == 1)) return 0;   /* the actuator telescopes */
    for (int j = 0; j < KX_NJOINT; j++)
        if ((kx_joint_body[j][0] == a && kx_joint_body[j][1] == b) ||
            (kx_joint_body[j][0] == b && kx_joint_body[j][1] == a))
            return 0;
    return 1;
}

static double pose_clear(const kx_model *m, const kx_pose *p, const ext *x, int *ba, int *bb)
{
    kx_capsule c[KX_NBODY][2];
    int n[KX_NBODY] = { 0 };
    for (int b = 1; b < KX_NBODY; b++)
        if (m->mesh[b].nvert > 0) n[b] = outline(m, p, b, x->lo[b], x->hi[b], c[b]);
    double best = INFINITY;
    for (int a = 1; a < KX_NBODY; a++)
        for (int b = a + 1; b < KX_NBODY; b++) {
            if (!kx_clear_pair(a, b)) continue;
            for (int i = 0; i < n[a]; i++)
                for (int k = 0; k < n[b]; k++) {
                    double d = kx_clear_capsules(&c[a][i], &c[b][k]);
                    if (d < best) {
                        best = d;
                        if (ba) *ba = a;
                        if (bb) *bb = b;
                    }
                }
        }
    return best;
}

double kx_clear_pose(const kx_model *m, const kx_pose *p, int *ba, int *bb)
{
    ext x;
    all_extents(m, &x);
    return pose_clear(m, p, &x, ba, bb);
}

int kx_clear_check(const kx_model *m, double knee_lo, double knee_hi, double step,
                   kx_clear_result *res, char *err, size_t errsz)
{
    kx_clear_result r = { INFINITY, 0, 0, knee_lo, 0 };
    if (!(step > 0) || !(knee_hi >= knee_lo)) {
        snprintf(err, errsz, "clearance check: bad knee range or step");
        return -1;
    }
    int nstep = (int)ceil((knee_hi - knee_lo) / step - 1e-9);
    if (nstep < 1) nstep = 1;
    double q[KX_NQ];
    const double *guess = NULL;
    ext x;
    all_extents(m, &x);
    for (int i = 0; i <= nstep; i++) {
        double th = knee_lo + (knee_hi - knee_lo) * i / nstep;
        kx_pose p;
        char msg[256];
        if (kx_kin_solve_knee(m, th, guess, &p, msg, sizeof msg) != 0) continue;
        for (int k = 0; k < KX_NQ; k++) q[k] = p.q[k];
        guess = q;
        int a = 0, b = 0;
        double d = pose_clear(m, &p, &x, &a, &b);
        r.poses++;
        if (d < r.clearance) {
            r.clearance = d;
            r.body_a = a;
            r.body_b = b;
            r.knee = th;
        }
        if (d < 0) {
            if (res) *res = r;
            snprintf(err, errsz, "the linkage interferes with itself: the outlines of %s and %s "
                     "overlap by %.2f mm at knee %.1f deg (2-D clearance check over the knee "
                     "range %.0f..%.0f deg)", kx_body_name[a], kx_body_name[b], -d * 1e3,
                     th / KX_DEG, knee_lo / KX_DEG, knee_hi / KX_DEG);
            return -1;
        }
    }
    if (res) *res = r;
    return 0;
}
