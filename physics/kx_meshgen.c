/*
** kx_meshgen — the element meshes from the linkage's dimensions (see
** kx_meshgen.h).  C11 and libm only: assets/meshgen/kx_meshgen.c (the
** program that writes assets/meshes/ (the OBJ files)) is built from this file too.
*/
#include "kx_meshgen.h"
#include "kx_base.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


void kx_meshgen_geom_shipped(kx_meshgen_geom *g)
{
    static const kx_meshgen_geom shipped = {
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
    *g = shipped;
}

void kx_meshgen_geom_from_spec(const kx_model_spec *s, kx_meshgen_geom *g)
{
    const kx_geometry *q = &s->geom;
    for (int k = 0; k < 2; k++) {
        g->O[k] = q->O[k] * 1e3;
        g->B[k] = q->B[k] * 1e3;
        g->E[k] = q->E[k] * 1e3;
        g->H[k] = q->H[k] * 1e3;
    }
    g->L2 = q->L2 * 1e3;
    g->S1_min = s->limits.stroke_min * 1e3;
    g->S1_max = s->limits.stroke_max * 1e3;
    g->AB = q->AB * 1e3;
    g->BC = q->BC * 1e3;
    g->beta = q->beta / KX_DEG;
    g->CD = q->CD * 1e3;
    g->ED = q->ED * 1e3;
    g->EF = q->EF * 1e3;
    g->DF = q->DF * 1e3;
    g->GF = q->GF * 1e3;
    g->GH = q->GH * 1e3;
    g->delta = q->delta / KX_DEG;
    g->HI = q->HI * 1e3;
    g->thigh_split_y = s->thigh_split_y * 1e3;
}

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

/* The first failure of a generation (the generator is not reentrant: its
** outlines are static). */
static int gen_fail;
static char gen_msg[128];

static void fail(const char *what)
{
    if (!gen_fail) snprintf(gen_msg, sizeof gen_msg, "%s", what);
    gen_fail = 1;
}

static int addv(mesh *m, double x, double y, double z)
{
    if (gen_fail) return 0;
    if (m->nv == m->cv) {
        int nc = m->cv ? 2 * m->cv : 256;
        double *nv = realloc(m->v, (size_t)nc * 3 * sizeof *m->v);
        if (!nv) { fail("out of memory"); return 0; }
        m->v = nv;
        m->cv = nc;
    }
    m->v[3 * m->nv] = x;
    m->v[3 * m->nv + 1] = y;
    m->v[3 * m->nv + 2] = z;
    return m->nv++;
}

static void addt(mesh *m, int a, int b, int c)
{
    if (gen_fail) return;
    if (m->nt == m->ct) {
        int nc = m->ct ? 2 * m->ct : 256;
        int *nt = realloc(m->t, (size_t)nc * 3 * sizeof *m->t);
        if (!nt) { fail("out of memory"); return; }
        m->t = nt;
        m->ct = nc;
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
        fail("outline too long");
        return;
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
        poly_add(P, cx + r * cos(2.0 * KX_PI * k / n), cy + r * sin(2.0 * KX_PI * k / n));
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
        if (sg > 0) { while (da < 0) da += 2 * KX_PI; while (da >= 2 * KX_PI) da -= 2 * KX_PI; }
        else        { while (da > 0) da -= 2 * KX_PI; while (da <= -2 * KX_PI) da += 2 * KX_PI; }
        int k = (int)ceil(fabs(da) / (2 * KX_PI / N_OUTLINE) - 1e-9);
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
    double best = KX_PI;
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
            fail("ear clipping failed (the outline is not simple)");
            for (int k = 0; k < n - 2; k++) tri[nt + k][0] = tri[nt + k][1] = tri[nt + k][2] = 0;
            return;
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
        double a = 2.0 * KX_PI * (k + 0.5) / N_BOSS;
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
                double a = 2.0 * KX_PI * k / N_TURN;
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

static void make_thigh(mesh *m, const kx_meshgen_geom *g)
{
    /* A strut from B down to H with a lug out to E; B at the top, the
    ** strut's right edge straight from H to B, a fillet where the lug
    ** leaves the strut's left edge.  O (the actuator's base) sits on the
    ** strut.  The fillet is placed well above the stretch split and E's eye
    ** well below it. */
    const double rf = 25.0, yf = -250.0;
    double c[4][2] = { { g->B[0], g->B[1] }, { g->B[0] - R_PIVOT - rf, yf },
                       { g->E[0], g->E[1] }, { g->H[0], g->H[1] } };
    double r[4] = { R_PIVOT, -rf, R_PIVOT, R_PIVOT };
    static poly P;
    outline_chain(c, r, 4, &P);
    extrude(m, &P, Z_THIGH - 0.5 * PLATE_T, Z_THIGH + 0.5 * PLATE_T);
    joint_bosses(m, g->B[0], g->B[1], R_PIVOT, Z_THIGH);
    joint_bosses(m, g->O[0], g->O[1], 11.0, Z_THIGH);
    joint_bosses(m, g->E[0], g->E[1], R_PIVOT, Z_THIGH);
    joint_bosses(m, g->H[0], g->H[1], R_PIVOT, Z_THIGH);
}

static void make_cylinder(mesh *m, const kx_meshgen_geom *g)
{
    (void)g;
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

static void make_rod(mesh *m, const kx_meshgen_geom *g)
{
    (void)g;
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

static void make_rocker3(mesh *m, const kx_meshgen_geom *g)
{
    double b = g->beta * KX_DEG;
    double c[3][2] = { { g->AB * cos(b), g->AB * sin(b) }, { 0.0, 0.0 }, { g->BC, 0.0 } };
    double r[3] = { R_EYE, R_PIVOT, R_EYE };
    eye_plate(m, c, r, 3, Z_ROCKER3);
}

static void make_coupler(mesh *m, const kx_meshgen_geom *g)
{
    double c[2][2] = { { 0.0, 0.0 }, { g->CD, 0.0 } };
    double r[2] = { R_EYE, R_EYE };
    eye_plate(m, c, r, 2, Z_COUPLER);
}

static void make_rocker5(mesh *m, const kx_meshgen_geom *g)
{
    double ca = (g->ED * g->ED + g->EF * g->EF - g->DF * g->DF) / (2.0 * g->ED * g->EF);
    double alpha = acos(ca);
    double c[3][2] = { { 0.0, 0.0 }, { g->EF, 0.0 },
                       { g->ED * cos(alpha), g->ED * sin(alpha) } };
    double r[3] = { R_PIVOT, R_EYE, R_EYE };
    eye_plate(m, c, r, 3, Z_ROCKER5);
}

static void make_link6(mesh *m, const kx_meshgen_geom *g)
{
    double c[2][2] = { { 0.0, 0.0 }, { g->GF, 0.0 } };
    double r[2] = { 11.0, 11.0 };
    eye_plate(m, c, r, 2, Z_LINK6);
}

static void make_tibia(mesh *m, const kx_meshgen_geom *g)
{
    double d = g->delta * KX_DEG;
    double c[3][2] = { { g->GH * cos(d), g->GH * sin(d) }, { 0.0, 0.0 }, { ANKLE_X, 0.0 } };
    double r[3] = { 10.0, R_PIVOT, 13.0 };
    eye_plate(m, c, r, 3, Z_TIBIA);
    joint_bosses(m, g->HI, 0.0, 12.0, Z_TIBIA);     /* cuff mount at I */
}

int kx_meshgen_element(const kx_meshgen_geom *g, int body, double scale, kx_mesh *out,
                       char *err, size_t errsz)
{
    static const char *const name[KX_NBODY] = {
        "thigh_frame", "cylinder", "rod", "rocker3", "coupler", "rocker5", "link6", "tibia"
    };
    static void (*const make[KX_NBODY])(mesh *, const kx_meshgen_geom *) = {
        make_thigh, make_cylinder, make_rod, make_rocker3, make_coupler, make_rocker5,
        make_link6, make_tibia
    };
    memset(out, 0, sizeof *out);
    if (body < 0 || body >= KX_NBODY) {
        snprintf(err, errsz, "mesh generator: no element %d", body);
        return -1;
    }
    mesh m = { 0, 0, 0, 0, NULL, NULL };
    gen_fail = 0;
    gen_msg[0] = 0;
    make[body](&m, g);
    if (gen_fail || m.nv == 0 || m.nt == 0) {
        snprintf(err, errsz, "mesh generator: %s: %s", name[body],
                 gen_fail ? gen_msg : "empty mesh");
        free(m.v);
        free(m.t);
        return -1;
    }
    if (scale != 1.0)
        for (int i = 0; i < 3 * m.nv; i++) m.v[i] *= scale;
    out->nvert = m.nv;
    out->ntri = m.nt;
    out->vert = m.v;
    out->tri = m.t;
    return 0;
}
