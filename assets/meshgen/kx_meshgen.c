/*
** kx_meshgen — writes the element meshes of the knee exoskeleton as
** Wavefront OBJ files in millimetres, each in its element frame (see
** physics/kx_model.h).  Standalone: C11 and libm only.
**
**   kx_meshgen OUTDIR        (normally: kx_meshgen assets/meshes)
**
** Every mesh is a union of closed shells (plates extruded from 2-D outlines,
** round bosses at the joints, turned parts revolved about their axis) that
** touch but never overlap, so the volume integral of the union is the sum of
** the shells.  Shells share no vertex positions with each other.  Each shell
** is oriented counter-clockwise seen from outside.  The program checks every
** mesh (closed, consistently oriented, positive volume) and that the patient
** stretches of the coupler and the thigh frame flip no triangle over the
** stretch range it reports, and exits non-zero if anything fails.
**
** The OBJ files hold shared vertices ("v") and triangles ("f") only: no
** normals or texture coordinates, so edge matching by index survives import.
*/
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

/*
** Canonical geometry, mm and degrees (the paper's table; thigh frame origin
** at the hip pivot B, x anterior, y superior).  THESE NUMBERS MUST MATCH
** assets/kneexo-model.yaml (and kx_model_spec_default in physics/kx_model.c).
*/
static const struct {
    double O[2], B[2], E[2], H[2];   /* fixed pivots in the thigh frame */
    double L2;                       /* actuator length O->A = S1 + L2 */
    double S1_min, S1_max;           /* actuator stroke */
    double AB, BC, beta;             /* element 3 (beta = angle C-B-A) */
    double CD;                       /* element 4 */
    double ED, EF, DF;               /* element 5 (alpha = angle F-E-D follows) */
    double GF;                       /* element 6 */
    double GH, delta;                /* element 7 */
    double HI;                       /* point I on the tibia axis below H */
    double thigh_split_y;            /* thigh frame stretch split (y) */
} G = {
    { 6.62, -257.91 }, { 0.0, 0.0 }, { -73.99, -385.74 }, { 0.0, -419.87 },
    200.0, 10.0, 100.0,
    39.18, 63.8, 180.0,
    392.0,
    39.18, 60.0, 90.0,
    75.76,
    30.0, 166.2,
    250.0,
    -322.0,
};

/*
** Design of the parts (mm), not in the model file.  Lateral layers: each
** planar part is a PLATE_T thick plate centred on its z, with BOSS_H high
** round bosses on both faces at its joints; layers are LAYER apart so
** neighbouring parts never touch.  Rocker 3 and rocker 5 share a layer
** (they are about 386 mm apart); the actuator axis is outermost.
*/
#define PLATE_T   8.0        /* plate thickness */
#define BOSS_H    1.5        /* boss height above a plate face */
#define Z_THIGH   (-6.0)
#define Z_ROCKER3 6.0
#define Z_ROCKER5 6.0
#define Z_COUPLER 18.0
#define Z_LINK6   30.0
#define Z_TIBIA   42.0
#define Z_ACT     62.0       /* actuator axis */
#define R_PIVOT   16.0       /* eye radius at the main pivots B, E, H */
#define R_EYE     12.0       /* eye radius at the other joints */
#define BOSS_FRAC 0.7        /* boss radius / eye radius */
#define N_OUTLINE 40         /* segments per full circle in outlines */
#define N_BOSS    24         /* segments of a boss */
#define N_TURN    32         /* segments of a turned part */
#define ANKLE_X   420.0      /* tibia bar end (ankle), along the tibia axis */
#define BARREL_R  14.0       /* cylinder barrel outer radius */
#define BARREL_X0 20.0       /* barrel from x = BARREL_X0 ... */
#define BARREL_X1 190.0      /* ... to BARREL_X1 (< S1_min + L2 - eye) */
#define ROD_R     6.0        /* piston rod radius */
#define ROD_LEN   184.0      /* rod tail at x = -ROD_LEN (at S1_min it sits
                                at the bottom of the bore, x = 26 from O) */

/* ---- growable mesh ---------------------------------------------------- */

typedef struct {
    int nv, cv, nt, ct;
    double *v;               /* nv x 3 */
    int *t;                  /* nt x 3 */
} mesh;

static void *xrealloc(void *p, size_t n)
{
    void *q = realloc(p, n);
    if (!q) {
        fprintf(stderr, "kx_meshgen: out of memory\n");
        exit(1);
    }
    return q;
}

static int addv(mesh *m, double x, double y, double z)
{
    if (m->nv == m->cv) {
        m->cv = m->cv ? 2 * m->cv : 256;
        m->v = xrealloc(m->v, (size_t)m->cv * 3 * sizeof *m->v);
    }
    m->v[3 * m->nv] = x;
    m->v[3 * m->nv + 1] = y;
    m->v[3 * m->nv + 2] = z;
    return m->nv++;
}

static void addt(mesh *m, int a, int b, int c)
{
    if (m->nt == m->ct) {
        m->ct = m->ct ? 2 * m->ct : 256;
        m->t = xrealloc(m->t, (size_t)m->ct * 3 * sizeof *m->t);
    }
    m->t[3 * m->nt] = a;
    m->t[3 * m->nt + 1] = b;
    m->t[3 * m->nt + 2] = c;
    m->nt++;
}

static double tri_volume6(const mesh *m, int i)
{
    const double *a = m->v + 3 * m->t[3 * i], *b = m->v + 3 * m->t[3 * i + 1],
                 *c = m->v + 3 * m->t[3 * i + 2];
    return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
         + a[2] * (b[0] * c[1] - b[1] * c[0]);
}

static double mesh_volume(const mesh *m, int t0, int t1)
{
    double v = 0.0;
    for (int i = t0; i < t1; i++) v += tri_volume6(m, i);
    return v / 6.0;
}

/* Flips the triangles of a shell (t0..nt) if it came out inside-out. */
static void shell_end(mesh *m, int t0)
{
    if (mesh_volume(m, t0, m->nt) < 0.0)
        for (int i = t0; i < m->nt; i++) {
            int k = m->t[3 * i + 1];
            m->t[3 * i + 1] = m->t[3 * i + 2];
            m->t[3 * i + 2] = k;
        }
}

/* ---- 2-D outlines ---------------------------------------------------- */

#define MAXP 1024
typedef struct { int n; double p[MAXP][2]; } poly;

static void poly_add(poly *P, double x, double y)
{
    if (P->n == MAXP) {
        fprintf(stderr, "kx_meshgen: outline too long\n");
        exit(1);
    }
    P->p[P->n][0] = x;
    P->p[P->n][1] = y;
    P->n++;
}

static double cross3(const double *o, const double *a, const double *b)
{
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

static int cmp_pt(const void *pa, const void *pb)
{
    const double *a = pa, *b = pb;
    if (a[0] != b[0]) return a[0] < b[0] ? -1 : 1;
    if (a[1] != b[1]) return a[1] < b[1] ? -1 : 1;
    return 0;
}

/* Convex hull (counter-clockwise, no collinear points) of a point set. */
static void hull(poly *pts, poly *out)
{
    qsort(pts->p, (size_t)pts->n, sizeof pts->p[0], cmp_pt);
    static double h[2 * MAXP][2];
    int k = 0;
    for (int i = 0; i < pts->n; i++) {
        while (k >= 2 && cross3(h[k - 2], h[k - 1], pts->p[i]) <= 1e-9) k--;
        h[k][0] = pts->p[i][0]; h[k][1] = pts->p[i][1]; k++;
    }
    for (int i = pts->n - 2, lo = k + 1; i >= 0; i--) {
        while (k >= lo && cross3(h[k - 2], h[k - 1], pts->p[i]) <= 1e-9) k--;
        h[k][0] = pts->p[i][0]; h[k][1] = pts->p[i][1]; k++;
    }
    out->n = 0;
    for (int i = 0; i < k - 1; i++) poly_add(out, h[i][0], h[i][1]);
}

static void add_circle(poly *P, double cx, double cy, double r, int n)
{
    for (int k = 0; k < n; k++)
        poly_add(P, cx + r * cos(2.0 * PI * k / n), cy + r * sin(2.0 * PI * k / n));
}

/* The hull of circles (centres c, radii r), sampled N_OUTLINE per turn. */
static void hull_of_circles(const double (*c)[2], const double *r, int nc,
                            poly *out)
{
    static poly pts;
    pts.n = 0;
    for (int i = 0; i < nc; i++) add_circle(&pts, c[i][0], c[i][1], r[i], N_OUTLINE);
    hull(&pts, out);
}

/*
** An outline going counter-clockwise around a chain of circles joined by
** tangent lines.  r > 0: a convex arc (material inside the circle);
** r < 0: a concave fillet of radius -r (material outside).
*/
static void outline_chain(const double (*c)[2], const double *r, int nc, poly *out)
{
    double m[64][2];                 /* outward normal of tangent i -> i+1 */
    for (int i = 0; i < nc; i++) {
        int j = (i + 1) % nc;
        double dx = c[j][0] - c[i][0], dy = c[j][1] - c[i][1];
        double L = hypot(dx, dy), ux = dx / L, uy = dy / L;
        double s = (r[i] - r[j]) / L, q = sqrt(1.0 - s * s);
        m[i][0] = s * ux + q * uy;       /* right normal is (uy, -ux) */
        m[i][1] = s * uy - q * ux;
    }
    out->n = 0;
    for (int i = 0; i < nc; i++) {
        const double *min = m[(i + nc - 1) % nc], *mout = m[i];
        double sg = r[i] > 0 ? 1.0 : -1.0, R = fabs(r[i]);
        double a0 = atan2(sg * min[1], sg * min[0]);
        double a1 = atan2(sg * mout[1], sg * mout[0]);
        double da = a1 - a0;
        if (sg > 0) { while (da < 0) da += 2 * PI; while (da >= 2 * PI) da -= 2 * PI; }
        else        { while (da > 0) da -= 2 * PI; while (da <= -2 * PI) da += 2 * PI; }
        int k = (int)ceil(fabs(da) / (2 * PI / N_OUTLINE) - 1e-9);
        if (k < 1) k = 1;
        for (int j = 0; j <= k; j++) {
            double a = a0 + da * j / k;
            poly_add(out, c[i][0] + R * cos(a), c[i][1] + R * sin(a));
        }
    }
}

static int inside_tri(const double *a, const double *b, const double *c,
                      const double *p)
{
    return cross3(a, b, p) >= -1e-12 && cross3(b, c, p) >= -1e-12
        && cross3(c, a, p) >= -1e-12;
}

static double min_angle(const double *a, const double *b, const double *c)
{
    const double *v[3] = { a, b, c };
    double best = PI;
    for (int i = 0; i < 3; i++) {
        const double *p = v[i], *q = v[(i + 1) % 3], *s = v[(i + 2) % 3];
        double ux = q[0] - p[0], uy = q[1] - p[1], wx = s[0] - p[0], wy = s[1] - p[1];
        double ang = atan2(fabs(ux * wy - uy * wx), ux * wx + uy * wy);
        if (ang < best) best = ang;
    }
    return best;
}

/*
** Ear clipping of a simple counter-clockwise polygon; takes the ear with the
** largest smallest angle each time.  Writes n-2 index triples (CCW).
*/
static void earclip(const poly *P, int (*tri)[3])
{
    int idx[MAXP], n = P->n, nt = 0;
    for (int i = 0; i < n; i++) idx[i] = i;
    while (n > 3) {
        int best = -1;
        double bestq = -1.0;
        for (int i = 0; i < n; i++) {
            int a = idx[(i + n - 1) % n], b = idx[i], c = idx[(i + 1) % n];
            if (cross3(P->p[a], P->p[b], P->p[c]) <= 1e-12) continue;
            int ok = 1;
            for (int j = 0; j < n && ok; j++) {
                int q = idx[j];
                if (q == a || q == b || q == c) continue;
                if (inside_tri(P->p[a], P->p[b], P->p[c], P->p[q])) ok = 0;
            }
            if (!ok) continue;
            double qa = min_angle(P->p[a], P->p[b], P->p[c]);
            if (qa > bestq) { bestq = qa; best = i; }
        }
        if (best < 0) {
            fprintf(stderr, "kx_meshgen: ear clipping failed (polygon not simple?)\n");
            exit(1);
        }
        tri[nt][0] = idx[(best + n - 1) % n];
        tri[nt][1] = idx[best];
        tri[nt][2] = idx[(best + 1) % n];
        nt++;
        memmove(idx + best, idx + best + 1, (size_t)(n - best - 1) * sizeof idx[0]);
        n--;
    }
    tri[nt][0] = idx[0]; tri[nt][1] = idx[1]; tri[nt][2] = idx[2];
}

/* ---- solids ---------------------------------------------------------- */

/* A prism: outline P (CCW in x-y) extruded from z0 to z1. */
static void extrude(mesh *m, const poly *P, double z0, double z1)
{
    static int tri[MAXP][3];
    int t0 = m->nt, n = P->n;
    int b = m->nv;
    for (int i = 0; i < n; i++) addv(m, P->p[i][0], P->p[i][1], z0);
    int t = m->nv;
    for (int i = 0; i < n; i++) addv(m, P->p[i][0], P->p[i][1], z1);
    earclip(P, tri);
    for (int i = 0; i < n - 2; i++) {
        addt(m, t + tri[i][0], t + tri[i][1], t + tri[i][2]);
        addt(m, b + tri[i][0], b + tri[i][2], b + tri[i][1]);
    }
    for (int i = 0; i < n; i++) {
        int j = (i + 1) % n;
        addt(m, b + i, b + j, t + j);
        addt(m, b + i, t + j, t + i);
    }
    shell_end(m, t0);
}

/* A round boss of radius r at (cx, cy) from z0 to z1. */
static void boss(mesh *m, double cx, double cy, double r, double z0, double z1)
{
    static poly P;
    P.n = 0;
    /* half a step off the outline samples, so no vertex meets a plate's */
    for (int k = 0; k < N_BOSS; k++) {
        double a = 2.0 * PI * (k + 0.5) / N_BOSS;
        poly_add(&P, cx + r * cos(a), cy + r * sin(a));
    }
    extrude(m, &P, z0, z1);
}

/* Bosses on both faces of a plate centred on zc at the joint (cx, cy). */
static void joint_bosses(mesh *m, double cx, double cy, double r_eye, double zc)
{
    double r = BOSS_FRAC * r_eye, h = 0.5 * PLATE_T;
    boss(m, cx, cy, r, zc + h, zc + h + BOSS_H);
    boss(m, cx, cy, r, zc - h - BOSS_H, zc - h);
}

/*
** A turned part about the axis parallel to x through (y 0, z zc): profile
** points (x, r) from a point on the axis to a point on the axis.
*/
static void revolve(mesh *m, const double (*pr)[2], int np, double zc)
{
    int t0 = m->nt, ring[64];
    for (int i = 0; i < np; i++) {
        if (pr[i][1] == 0.0) {
            ring[i] = addv(m, pr[i][0], 0.0, zc);
        } else {
            ring[i] = m->nv;
            for (int k = 0; k < N_TURN; k++) {
                double a = 2.0 * PI * k / N_TURN;
                addv(m, pr[i][0], pr[i][1] * cos(a), zc + pr[i][1] * sin(a));
            }
        }
    }
    for (int i = 0; i + 1 < np; i++) {
        int pa = pr[i][1] == 0.0, pb = pr[i + 1][1] == 0.0;
        for (int k = 0; k < N_TURN; k++) {
            int k1 = (k + 1) % N_TURN;
            if (pa && pb) continue;
            if (pa) addt(m, ring[i], ring[i + 1] + k, ring[i + 1] + k1);
            else if (pb) addt(m, ring[i] + k, ring[i + 1], ring[i] + k1);
            else {
                addt(m, ring[i] + k, ring[i + 1] + k, ring[i + 1] + k1);
                addt(m, ring[i] + k, ring[i + 1] + k1, ring[i] + k1);
            }
        }
    }
    shell_end(m, t0);
}

/* A plate: the hull of eyes (centres, radii) centred on zc, with bosses. */
static void eye_plate(mesh *m, const double (*c)[2], const double *r, int nc,
                      double zc)
{
    static poly P;
    hull_of_circles(c, r, nc, &P);
    extrude(m, &P, zc - 0.5 * PLATE_T, zc + 0.5 * PLATE_T);
    for (int i = 0; i < nc; i++) joint_bosses(m, c[i][0], c[i][1], r[i], zc);
}

/* ---- the elements ---------------------------------------------------- */

static void make_thigh(mesh *m)
{
    /* A strut from B down to H with a lug out to E; B at the top, the
    ** strut's right edge straight from H to B, a fillet where the lug
    ** leaves the strut's left edge.  O (the actuator's base) sits on the
    ** strut.  The fillet is placed well above the stretch split and E's eye
    ** well below it. */
    const double rf = 25.0, yf = -250.0;
    double c[4][2] = { { G.B[0], G.B[1] }, { G.B[0] - R_PIVOT - rf, yf },
                       { G.E[0], G.E[1] }, { G.H[0], G.H[1] } };
    double r[4] = { R_PIVOT, -rf, R_PIVOT, R_PIVOT };
    static poly P;
    outline_chain(c, r, 4, &P);
    extrude(m, &P, Z_THIGH - 0.5 * PLATE_T, Z_THIGH + 0.5 * PLATE_T);
    joint_bosses(m, G.B[0], G.B[1], R_PIVOT, Z_THIGH);
    joint_bosses(m, G.O[0], G.O[1], 11.0, Z_THIGH);
    joint_bosses(m, G.E[0], G.E[1], R_PIVOT, Z_THIGH);
    joint_bosses(m, G.H[0], G.H[1], R_PIVOT, Z_THIGH);
}

static void make_cylinder(mesh *m)
{
    /* Clevis eye at O (axis z) with a neck up to the barrel's bottom face. */
    const double half = 7.0;
    static poly pts, P;
    pts.n = 0;
    add_circle(&pts, 0.0, 0.0, R_EYE, N_OUTLINE);
    poly_add(&pts, BARREL_X0, -10.0);
    poly_add(&pts, BARREL_X0, 10.0);
    hull(&pts, &P);
    extrude(m, &P, Z_ACT - half, Z_ACT + half);
    boss(m, 0.0, 0.0, BOSS_FRAC * R_EYE, Z_ACT + half, Z_ACT + half + BOSS_H);
    boss(m, 0.0, 0.0, BOSS_FRAC * R_EYE, Z_ACT - half - BOSS_H, Z_ACT - half);
    /* Barrel: a cup with a 12 mm bore and a gland the rod passes through. */
    const double pr[][2] = {
        { BARREL_X0, 0.0 }, { BARREL_X0, BARREL_R }, { BARREL_X1, BARREL_R },
        { BARREL_X1, ROD_R + 0.5 }, { BARREL_X1 - 6.0, ROD_R + 0.5 },
        { BARREL_X1 - 6.0, BARREL_R - 2.0 }, { BARREL_X0 + 6.0, BARREL_R - 2.0 },
        { BARREL_X0 + 6.0, 0.0 },
    };
    revolve(m, pr, (int)(sizeof pr / sizeof pr[0]), Z_ACT);
}

static void make_rod(mesh *m)
{
    /* Rod eye at A (axis z) with a neck back to the rod's end face. */
    const double half = 7.0, neck = -16.0;
    static poly pts, P;
    pts.n = 0;
    add_circle(&pts, 0.0, 0.0, 10.0, N_OUTLINE);
    poly_add(&pts, neck, -7.0);
    poly_add(&pts, neck, 7.0);
    hull(&pts, &P);
    extrude(m, &P, Z_ACT - half, Z_ACT + half);
    boss(m, 0.0, 0.0, 7.0, Z_ACT + half, Z_ACT + half + BOSS_H);
    boss(m, 0.0, 0.0, 7.0, Z_ACT - half - BOSS_H, Z_ACT - half);
    /* Piston rod with a piston head at its tail (inside the barrel). */
    const double pr[][2] = {
        { neck, 0.0 }, { neck, ROD_R }, { -ROD_LEN + 10.0, ROD_R },
        { -ROD_LEN + 10.0, 11.0 }, { -ROD_LEN, 11.0 }, { -ROD_LEN, 0.0 },
    };
    revolve(m, pr, (int)(sizeof pr / sizeof pr[0]), Z_ACT);
}

static void make_rocker3(mesh *m)
{
    double b = G.beta * DEG;
    double c[3][2] = { { G.AB * cos(b), G.AB * sin(b) }, { 0.0, 0.0 }, { G.BC, 0.0 } };
    double r[3] = { R_EYE, R_PIVOT, R_EYE };
    eye_plate(m, c, r, 3, Z_ROCKER3);
}

static void make_coupler(mesh *m)
{
    double c[2][2] = { { 0.0, 0.0 }, { G.CD, 0.0 } };
    double r[2] = { R_EYE, R_EYE };
    eye_plate(m, c, r, 2, Z_COUPLER);
}

static void make_rocker5(mesh *m)
{
    double ca = (G.ED * G.ED + G.EF * G.EF - G.DF * G.DF) / (2.0 * G.ED * G.EF);
    double alpha = acos(ca);
    double c[3][2] = { { 0.0, 0.0 }, { G.EF, 0.0 },
                       { G.ED * cos(alpha), G.ED * sin(alpha) } };
    double r[3] = { R_PIVOT, R_EYE, R_EYE };
    eye_plate(m, c, r, 3, Z_ROCKER5);
}

static void make_link6(mesh *m)
{
    double c[2][2] = { { 0.0, 0.0 }, { G.GF, 0.0 } };
    double r[2] = { 11.0, 11.0 };
    eye_plate(m, c, r, 2, Z_LINK6);
}

static void make_tibia(mesh *m)
{
    double d = G.delta * DEG;
    double c[3][2] = { { G.GH * cos(d), G.GH * sin(d) }, { 0.0, 0.0 }, { ANKLE_X, 0.0 } };
    double r[3] = { 10.0, R_PIVOT, 13.0 };
    eye_plate(m, c, r, 3, Z_TIBIA);
    joint_bosses(m, G.HI, 0.0, 12.0, Z_TIBIA);     /* cuff mount at I */
}

/* ---- checks ---------------------------------------------------------- */

typedef struct { int a, b, dir; } edge;

static int cmp_edge(const void *pa, const void *pb)
{
    const edge *x = pa, *y = pb;
    if (x->a != y->a) return x->a < y->a ? -1 : 1;
    if (x->b != y->b) return x->b < y->b ? -1 : 1;
    return 0;
}

/* Closed, consistently oriented, no duplicate positions, positive volume. */
static int check(const char *name, const mesh *m)
{
    int ne = 3 * m->nt, bad = 0;
    edge *e = xrealloc(NULL, (size_t)ne * sizeof *e);
    for (int i = 0; i < m->nt; i++)
        for (int k = 0; k < 3; k++) {
            int p = m->t[3 * i + k], q = m->t[3 * i + (k + 1) % 3];
            e[3 * i + k].a = p < q ? p : q;
            e[3 * i + k].b = p < q ? q : p;
            e[3 * i + k].dir = p < q;
        }
    qsort(e, (size_t)ne, sizeof *e, cmp_edge);
    for (int i = 0; i < ne && !bad; ) {
        int j = i;
        while (j < ne && e[j].a == e[i].a && e[j].b == e[i].b) j++;
        if (j - i != 2 || e[i].dir == e[i + 1].dir) {
            fprintf(stderr, "%s: edge %d-%d used %d times\n", name, e[i].a, e[i].b, j - i);
            bad = 1;
        }
        i = j;
    }
    free(e);
    /* distinct vertex positions (so an importer's welding changes nothing) */
    double (*v)[3] = xrealloc(NULL, (size_t)m->nv * sizeof *v);
    memcpy(v, m->v, (size_t)m->nv * sizeof *v);
    qsort(v, (size_t)m->nv, sizeof *v, cmp_pt);    /* x, then y */
    for (int i = 0; i < m->nv && !bad; i++)
        for (int j = i + 1; j < m->nv && v[j][0] - v[i][0] < 1e-3; j++)
            if (fabs(v[j][1] - v[i][1]) < 1e-3 && fabs(v[j][2] - v[i][2]) < 1e-3) {
                fprintf(stderr, "%s: two vertices at (%g, %g, %g)\n", name,
                        v[i][0], v[i][1], v[i][2]);
                bad = 1;
                break;
            }
    free(v);
    if (mesh_volume(m, 0, m->nt) <= 0.0) {
        fprintf(stderr, "%s: volume not positive\n", name);
        bad = 1;
    }
    return bad ? -1 : 0;
}

/* Does moving the vertices with side*(v[axis]-split) > 0 by shift flip or
** squash a triangle? */
static int stretch_ok(const mesh *m, int axis, double split, int side, double shift)
{
    for (int i = 0; i < m->nt; i++) {
        double p[3][3], q[3][3];
        for (int k = 0; k < 3; k++) {
            const double *v = m->v + 3 * m->t[3 * i + k];
            memcpy(p[k], v, sizeof p[k]);
            memcpy(q[k], v, sizeof q[k]);
            if (side * (v[axis] - split) > 0) q[k][axis] += shift;
        }
        double n0[3], n1[3];
        for (int s = 0; s < 2; s++) {
            double (*w)[3] = s ? q : p, *n = s ? n1 : n0;
            double u[3], t[3];
            for (int k = 0; k < 3; k++) { u[k] = w[1][k] - w[0][k]; t[k] = w[2][k] - w[0][k]; }
            n[0] = u[1] * t[2] - u[2] * t[1];
            n[1] = u[2] * t[0] - u[0] * t[2];
            n[2] = u[0] * t[1] - u[1] * t[0];
        }
        double d = n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2];
        double a1 = sqrt(n1[0] * n1[0] + n1[1] * n1[1] + n1[2] * n1[2]);
        if (d <= 0.0 || 0.5 * a1 < 0.01) return 0;   /* flipped or < 0.01 mm^2 */
    }
    return 1;
}

/* The contiguous range of shifts (1 mm steps, within +-limit) around 0. */
static void stretch_range(const mesh *m, int axis, double split, int side,
                          double limit, double *lo, double *hi)
{
    double s;
    for (s = 1.0; s <= limit && stretch_ok(m, axis, split, side, s); s += 1.0) {}
    *hi = s - 1.0;
    for (s = -1.0; s >= -limit && stretch_ok(m, axis, split, side, s); s -= 1.0) {}
    *lo = s + 1.0;
}

static void bbox(const mesh *m, double lo[3], double hi[3])
{
    for (int k = 0; k < 3; k++) { lo[k] = INFINITY; hi[k] = -INFINITY; }
    for (int i = 0; i < m->nv; i++)
        for (int k = 0; k < 3; k++) {
            double x = m->v[3 * i + k];
            if (x < lo[k]) lo[k] = x;
            if (x > hi[k]) hi[k] = x;
        }
}

/* ---- output ---------------------------------------------------------- */

static int write_obj(const char *dir, const char *file, const char *what,
                     const mesh *m)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, file);
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "kx_meshgen: %s: %s\n", path, strerror(errno));
        return -1;
    }
    fprintf(f, "# kneexo %s, element frame, millimetres.\n", what);
    fprintf(f, "# Generated by assets/meshgen/kx_meshgen.c: do not edit, "
               "regenerate.\n");
    fprintf(f, "# %d vertices, %d triangles (counter-clockwise from outside).\n",
            m->nv, m->nt);
    fprintf(f, "o %s\n", file);
    for (int i = 0; i < m->nv; i++)
        fprintf(f, "v %.6f %.6f %.6f\n", m->v[3 * i], m->v[3 * i + 1], m->v[3 * i + 2]);
    for (int i = 0; i < m->nt; i++)
        fprintf(f, "f %d %d %d\n", m->t[3 * i] + 1, m->t[3 * i + 1] + 1,
                m->t[3 * i + 2] + 1);
    if (fclose(f) != 0) {
        fprintf(stderr, "kx_meshgen: %s: write failed\n", path);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: kx_meshgen OUTDIR\n");
        return 2;
    }
    static const struct {
        const char *file, *what;
        void (*make)(mesh *);
    } el[] = {
        { "thigh_frame.obj", "thigh frame (element 0)", make_thigh },
        { "cylinder.obj", "actuator cylinder (element 1)", make_cylinder },
        { "rod.obj", "actuator rod (element 2)", make_rod },
        { "rocker3.obj", "rocker about B (element 3)", make_rocker3 },
        { "coupler.obj", "coupler (element 4)", make_coupler },
        { "rocker5.obj", "rocker about E (element 5)", make_rocker5 },
        { "link6.obj", "link (element 6)", make_link6 },
        { "tibia.obj", "tibia (element 7)", make_tibia },
    };
    int fail = 0, total = 0;
    printf("%-16s %6s %6s %12s %9s   %s\n", "mesh", "verts", "tris",
           "volume mm^3", "mass g", "bounding box mm");
    for (size_t i = 0; i < sizeof el / sizeof el[0]; i++) {
        mesh m = { 0 };
        el[i].make(&m);
        if (check(el[i].file, &m) != 0) fail = 1;
        double lo[3], hi[3], vol = mesh_volume(&m, 0, m.nt);
        bbox(&m, lo, hi);
        printf("%-16s %6d %6d %12.0f %9.1f   [%.1f %.1f] [%.1f %.1f] [%.1f %.1f]\n",
               el[i].file, m.nv, m.nt, vol, vol * 2.7e-3,
               lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]);
        total += m.nt;
        if (i == 0 || i == 4) {
            /* patient stretch: thigh along y below the split, coupler along x */
            double s_lo, s_hi;
            if (i == 0) stretch_range(&m, 1, G.thigh_split_y, -1, 200.0, &s_lo, &s_hi);
            else stretch_range(&m, 0, 0.5 * G.CD, +1, 400.0, &s_lo, &s_hi);
            printf("  stretch without a flipped triangle: shift %+.0f ... %+.0f mm\n",
                   s_lo, s_hi);
            if (s_hi < 60.0 || s_lo > -60.0) {
                fprintf(stderr, "%s: stretch range too small\n", el[i].file);
                fail = 1;
            }
        }
        if (!fail && write_obj(argv[1], el[i].file, el[i].what, &m) != 0) fail = 1;
        free(m.v);
        free(m.t);
    }
    printf("total triangles: %d\n", total);
    return fail;
}
