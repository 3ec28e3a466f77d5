/*
** kx_mesh — triangle meshes of the elements and their mass properties.
*/
#include "kx_mesh.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define KX_MESH_MIN_AREA 1e-14     /* m^2: below this a triangle is degenerate */

int kx_mesh_copy(kx_mesh *dst, const kx_mesh *src, char *err, size_t errsz)
{
    memset(dst, 0, sizeof *dst);
    if (src->nvert < 0 || src->ntri < 0) {
        snprintf(err, errsz, "mesh copy: negative size (%d vertices, %d triangles)",
                 src->nvert, src->ntri);
        return -1;
    }
    size_t nv = (size_t)src->nvert * 3, nt = (size_t)src->ntri * 3;
    double *v = nv ? malloc(nv * sizeof *v) : NULL;
    int *t = nt ? malloc(nt * sizeof *t) : NULL;
    if ((nv && !v) || (nt && !t)) {
        free(v);
        free(t);
        snprintf(err, errsz, "mesh copy: out of memory (%d vertices, %d triangles)",
                 src->nvert, src->ntri);
        return -1;
    }
    if (nv) memcpy(v, src->vert, nv * sizeof *v);
    if (nt) memcpy(t, src->tri, nt * sizeof *t);
    dst->nvert = src->nvert;
    dst->ntri = src->ntri;
    dst->vert = v;
    dst->tri = t;
    dst->closed = src->closed;
    return 0;
}

void kx_mesh_free(kx_mesh *m)
{
    if (!m) return;
    free(m->vert);
    free(m->tri);
    memset(m, 0, sizeof *m);
}

/* One directed edge of a triangle, keyed by its undirected vertex pair. */
typedef struct {
    int lo, hi;        /* vertex indices, lo < hi */
    int forward;       /* 1 if the triangle runs lo -> hi */
    int tri;           /* the triangle */
} kx_edge;

static int edge_cmp(const void *pa, const void *pb)
{
    const kx_edge *a = pa, *b = pb;
    if (a->lo != b->lo) return a->lo < b->lo ? -1 : 1;
    if (a->hi != b->hi) return a->hi < b->hi ? -1 : 1;
    return (a->tri > b->tri) - (a->tri < b->tri);
}

static void tri_cross(const double *a, const double *b, const double *c, double n[3])
{
    double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
    double w[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
    n[0] = u[1] * w[2] - u[2] * w[1];
    n[1] = u[2] * w[0] - u[0] * w[2];
    n[2] = u[0] * w[1] - u[1] * w[0];
}

/* Signed volume of the mesh, relative to a reference point (for accuracy). */
static double signed_volume(const kx_mesh *m, const double ref[3])
{
    double v6 = 0.0;
    for (int i = 0; i < m->ntri; i++) {
        const int *t = m->tri + 3 * i;
        double a[3], b[3], c[3];
        for (int k = 0; k < 3; k++) {
            a[k] = m->vert[3 * t[0] + k] - ref[k];
            b[k] = m->vert[3 * t[1] + k] - ref[k];
            c[k] = m->vert[3 * t[2] + k] - ref[k];
        }
        v6 += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
            + a[2] * (b[0] * c[1] - b[1] * c[0]);
    }
    return v6 / 6.0;
}

static void bbox_centre(const kx_mesh *m, double ref[3])
{
    for (int k = 0; k < 3; k++) {
        double lo = m->vert[k], hi = m->vert[k];
        for (int i = 1; i < m->nvert; i++) {
            double x = m->vert[3 * i + k];
            if (x < lo) lo = x;
            if (x > hi) hi = x;
        }
        ref[k] = 0.5 * (lo + hi);
    }
}

/* Each undirected edge used exactly twice, once in each direction (closed
** and consistently oriented); 0, or -1 with the message. */
static int edge_test(const kx_mesh *m, char *err, size_t errsz)
{
    size_t ne = (size_t)m->ntri * 3;
    kx_edge *e = malloc(ne * sizeof *e);
    if (!e) {
        snprintf(err, errsz, "mesh check: out of memory (%d triangles)", m->ntri);
        return -1;
    }
    for (int i = 0; i < m->ntri; i++)
        for (int k = 0; k < 3; k++) {
            int p = m->tri[3 * i + k], q = m->tri[3 * i + (k + 1) % 3];
            kx_edge *x = e + 3 * (size_t)i + k;
            x->lo = p < q ? p : q;
            x->hi = p < q ? q : p;
            x->forward = p < q;
            x->tri = i;
        }
    qsort(e, ne, sizeof *e, edge_cmp);
    int rc = 0;
    for (size_t i = 0; i < ne && rc == 0; ) {
        size_t j = i;
        while (j < ne && e[j].lo == e[i].lo && e[j].hi == e[i].hi) j++;
        size_t uses = j - i;
        if (uses == 1) {
            snprintf(err, errsz, "mesh is not closed: edge %d-%d is used by 1 "
                     "triangle (triangle %d)", e[i].lo, e[i].hi, e[i].tri);
            rc = -1;
        } else if (uses > 2) {
            snprintf(err, errsz, "mesh is not a manifold: edge %d-%d is used by %zu "
                     "triangles (%d, %d, %d%s)", e[i].lo, e[i].hi, uses, e[i].tri,
                     e[i + 1].tri, e[i + 2].tri, uses > 3 ? ", ..." : "");
            rc = -1;
        } else if (e[i].forward == e[i + 1].forward) {
            snprintf(err, errsz, "mesh is not consistently oriented: triangles %d "
                     "and %d both run edge %d-%d the same way (a flipped triangle?)",
                     e[i].tri, e[i + 1].tri, e[i].lo, e[i].hi);
            rc = -1;
        }
        i = j;
    }
    free(e);
    return rc;
}

int kx_mesh_check(const kx_mesh *m, char *err, size_t errsz)
{
    if (m->nvert <= 0 || m->ntri <= 0 || !m->vert || !m->tri) {
        snprintf(err, errsz, "mesh is empty (%d vertices, %d triangles)",
                 m->nvert, m->ntri);
        return -1;
    }
    if (m->ntri < 4) {
        snprintf(err, errsz, "mesh has %d triangles; a closed solid needs at least 4",
                 m->ntri);
        return -1;
    }
    if (m->ntri > (int)(0x7fffffff / 3)) {
        snprintf(err, errsz, "mesh has too many triangles (%d)", m->ntri);
        return -1;
    }
    for (int i = 0; i < m->nvert; i++) {
        const double *v = m->vert + 3 * i;
        if (!isfinite(v[0]) || !isfinite(v[1]) || !isfinite(v[2])) {
            snprintf(err, errsz, "vertex %d has a non-finite coordinate (%g, %g, %g)",
                     i, v[0], v[1], v[2]);
            return -1;
        }
        if (fabs(v[0]) > KX_MESH_MAX_COORD || fabs(v[1]) > KX_MESH_MAX_COORD ||
            fabs(v[2]) > KX_MESH_MAX_COORD) {
            snprintf(err, errsz, "vertex %d (%g, %g, %g) m is more than %g m from the "
                     "origin (wrong units?)", i, v[0], v[1], v[2], KX_MESH_MAX_COORD);
            return -1;
        }
    }
    for (int i = 0; i < m->ntri; i++) {
        const int *t = m->tri + 3 * i;
        for (int k = 0; k < 3; k++)
            if (t[k] < 0 || t[k] >= m->nvert) {
                snprintf(err, errsz, "triangle %d refers to vertex %d, but there are "
                         "%d vertices", i, t[k], m->nvert);
                return -1;
            }
        if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) {
            snprintf(err, errsz, "triangle %d is degenerate (repeated vertex: %d %d %d)",
                     i, t[0], t[1], t[2]);
            return -1;
        }
        double n[3];
        tri_cross(m->vert + 3 * t[0], m->vert + 3 * t[1], m->vert + 3 * t[2], n);
        double area = 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (!(area >= KX_MESH_MIN_AREA)) {
            snprintf(err, errsz, "triangle %d is degenerate (area %.3g m^2, below "
                     "%.0e; vertices %d %d %d)", i, area, KX_MESH_MIN_AREA,
                     t[0], t[1], t[2]);
            return -1;
        }
    }

    /* Closed and consistently oriented: each undirected edge exactly twice,
    ** once in each direction.  A property of the triangles alone, so tested
    ** once per mesh (m->closed): the sort is most of the check's cost. */
    int rc = m->closed ? 0 : edge_test(m, err, errsz);
    if (rc != 0) return rc;

    double ref[3];
    bbox_centre(m, ref);
    double vol = signed_volume(m, ref);
    if (!(vol > 0.0)) {
        snprintf(err, errsz, "mesh has signed volume %.6g m^3, not positive "
                 "(inside out: triangles must be counter-clockwise seen from "
                 "outside)", vol);
        return -1;
    }
    if (vol < KX_MESH_MIN_VOLUME) {
        snprintf(err, errsz, "mesh is degenerate: its volume %.6g m^3 is under "
                 "%g m^3 (1 mm^3)", vol, KX_MESH_MIN_VOLUME);
        return -1;
    }
    return 0;
}

int kx_mesh_massprops(const kx_mesh *m, double density, double mass_override,
                      kx_massprops *out, char *err, size_t errsz)
{
    memset(out, 0, sizeof *out);
    if (!(mass_override > 0.0) && !(isfinite(density) && density > 0.0)) {
        snprintf(err, errsz, "density %g kg/m^3 is not positive (and no mass "
                 "override)", density);
        return -1;
    }
    if (mass_override > 0.0 && !isfinite(mass_override)) {
        snprintf(err, errsz, "mass override %g kg is not finite", mass_override);
        return -1;
    }
    if (kx_mesh_check(m, err, errsz) != 0) return -1;

    /*
    ** Each triangle (a, b, c), seen from the reference point r, spans a
    ** signed tetrahedron (r, a, b, c) with d = a.(b x c) = 6 V.  Its first
    ** moment is V (a + b + c)/4 and its second moment
    **   C = d/120 (a a^T + b b^T + c c^T + s s^T),  s = a + b + c
    ** (relative to r).  The closed surface makes the sums the integrals
    ** over the solid.  The reference is the bounding-box centre, so large
    ** offsets of the mesh from its frame's origin cost no precision.
    */
    double ref[3];
    bbox_centre(m, ref);
    double vol6 = 0.0, mom[3] = { 0, 0, 0 }, C[3][3] = { { 0 } };
    for (int i = 0; i < m->ntri; i++) {
        const int *t = m->tri + 3 * i;
        double v[3][3];
        for (int j = 0; j < 3; j++)
            for (int k = 0; k < 3; k++) v[j][k] = m->vert[3 * t[j] + k] - ref[k];
        const double *a = v[0], *b = v[1], *c = v[2];
        double d = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                 + a[2] * (b[0] * c[1] - b[1] * c[0]);
        double s[3] = { a[0] + b[0] + c[0], a[1] + b[1] + c[1], a[2] + b[2] + c[2] };
        vol6 += d;
        for (int k = 0; k < 3; k++) mom[k] += d * s[k];
        for (int p = 0; p < 3; p++)
            for (int q = p; q < 3; q++)
                C[p][q] += d * (a[p] * a[q] + b[p] * b[q] + c[p] * c[q] + s[p] * s[q]);
    }
    double vol = vol6 / 6.0;
    double com[3];                   /* relative to ref */
    for (int k = 0; k < 3; k++) com[k] = mom[k] / (4.0 * vol6);   /* (d s/24)/V */
    for (int p = 0; p < 3; p++)
        for (int q = p; q < 3; q++) {
            C[p][q] /= 120.0;
            C[p][q] -= vol * com[p] * com[q];       /* about the centre of mass */
            C[q][p] = C[p][q];
        }
    double rho = mass_override > 0.0 ? mass_override / vol : density;
    double tr = C[0][0] + C[1][1] + C[2][2];
    out->volume = vol;
    out->mass = rho * vol;
    for (int k = 0; k < 3; k++) out->com[k] = ref[k] + com[k];
    for (int p = 0; p < 3; p++)
        for (int q = 0; q < 3; q++)
            out->inertia[p][q] = rho * ((p == q ? tr : 0.0) - C[p][q]);
    int finite = isfinite(out->mass) && out->mass > 0;
    for (int k = 0; k < 3; k++) finite = finite && isfinite(out->com[k]);
    for (int p = 0; p < 9; p++) finite = finite && isfinite(out->inertia[p / 3][p % 3]);
    if (!finite) {
        snprintf(err, errsz, "mesh mass properties are not finite (mass %g kg)", out->mass);
        return -1;
    }
    return 0;
}

void kx_mesh_stretch(kx_mesh *m, int axis, double split, int side, double shift)
{
    if (axis < 0 || axis > 2) return;
    for (int i = 0; i < m->nvert; i++) {
        double *x = m->vert + 3 * i + axis;
        if (side * (*x - split) > 0.0) *x += shift;
    }
}
