/*
** kx_meshgen — writes the element meshes of the knee exoskeleton as
** Wavefront OBJ files in millimetres, each in its element frame (see
** physics/kx_model.h).  C11 and libm only: the generation itself is
** physics/kx_meshgen.c (also called at run time for a changed design), the
** checks physics/kx_mesh.c.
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
** The checks are the library's (kx_mesh_massprops, physics/kx_mesh.c).
** The OBJ files hold shared vertices ("v") and triangles ("f") only: no
** normals or texture coordinates, so edge matching by index survives import.
*/#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kx_meshgen.h"

/* The shipped geometry (kx_meshgen_geom_shipped); THESE NUMBERS MUST MATCH
** assets/kneexo-model.yaml (and kx_model_spec_default in physics/kx_model.c). */
static kx_meshgen_geom G;

/* A generated mesh seen as the checks below want it. */
typedef struct { int nv, nt; double *v; int *t; } mesh;

static void *xrealloc(void *p, size_t n)
{
    void *q = realloc(p, n);
    if (!q) {
        fprintf(stderr, "kx_meshgen: out of memory\n");
        exit(1);
    }
    return q;
}

static int cmp_pt(const void *pa, const void *pb)
{
    const double *a = pa, *b = pb;
    if (a[0] != b[0]) return a[0] < b[0] ? -1 : 1;
    if (a[1] != b[1]) return a[1] < b[1] ? -1 : 1;
    return 0;
}

/* ---- checks ---------------------------------------------------------- */

/* Aluminium, kg/m^3 (the table's mass column). */
#define DENSITY 2700.0

/*
** The library's check and mass properties (physics/kx_mesh.c: closed,
** consistently oriented, no degenerate triangle, positive volume) on a copy
** of the millimetre mesh in metres, as the model sees it after import; plus
** distinct vertex positions, which only the generator promises.  0, or -1
** with the reasons on stderr; *mp the mass properties (SI).
*/
static int check(const char *name, const mesh *m, kx_massprops *mp)
{
    int bad = 0;
    kx_mesh km = { m->nv, m->nt, m->v, m->t, 0 }, si;
    char msg[256];
    if (kx_mesh_copy(&si, &km, msg, sizeof msg) != 0) {
        fprintf(stderr, "kx_meshgen: %s\n", msg);
        exit(1);
    }
    for (int i = 0; i < 3 * si.nvert; i++) si.vert[i] *= 1e-3;
    si.closed = 0;                     /* run the edge test */
    if (kx_mesh_massprops(&si, DENSITY, 0.0, mp, msg, sizeof msg) != 0) {
        fprintf(stderr, "%s: %s\n", name, msg);
        bad = 1;
    }
    kx_mesh_free(&si);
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
    } el[] = {
        { "thigh_frame.obj", "thigh frame (element 0)" },
        { "cylinder.obj", "actuator cylinder (element 1)" },
        { "rod.obj", "actuator rod (element 2)" },
        { "rocker3.obj", "rocker about B (element 3)" },
        { "coupler.obj", "coupler (element 4)" },
        { "rocker5.obj", "rocker about E (element 5)" },
        { "link6.obj", "link (element 6)" },
        { "tibia.obj", "tibia (element 7)" },
    };
    kx_meshgen_geom_shipped(&G);
    int fail = 0, total = 0;
    printf("%-16s %6s %6s %12s %9s   %s\n", "mesh", "verts", "tris",
           "volume mm^3", "mass g", "bounding box mm");
    for (size_t i = 0; i < sizeof el / sizeof el[0]; i++) {
        kx_mesh km;
        char msg[256];
        if (kx_meshgen_element(&G, (int)i, 1.0, &km, msg, sizeof msg) != 0) {
            fprintf(stderr, "kx_meshgen: %s\n", msg);
            return 1;
        }
        mesh m = { km.nvert, km.ntri, km.vert, km.tri };
        kx_massprops mp;
        if (check(el[i].file, &m, &mp) != 0) fail = 1;
        double lo[3], hi[3];
        bbox(&m, lo, hi);
        printf("%-16s %6d %6d %12.0f %9.1f   [%.1f %.1f] [%.1f %.1f] [%.1f %.1f]\n",
               el[i].file, m.nv, m.nt, mp.volume * 1e9, mp.mass * 1e3,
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
