/*
** kx_mesh — triangle meshes of the exoskeleton's elements and their mass
** properties.  Pure geometry: no files here (importing is io/kx_mesh_load).
** Coordinates are in metres, in the element's own frame.
*/
#ifndef KX_MESH_H
#define KX_MESH_H

#include <stddef.h>

typedef struct kx_mesh {
    int nvert;          /* number of vertices */
    int ntri;           /* number of triangles */
    double *vert;       /* vertex positions, m (nvert x 3) */
    int *tri;           /* vertex indices, counter-clockwise seen from outside (ntri x 3) */
    int closed;         /* 1: these triangles passed kx_mesh_check's edge test (closed,
                        ** consistently oriented; set by the loaders, kept by copy and
                        ** stretch, which move vertices only; whoever edits tri sets
                        ** it to 0); 0: not yet tested.  Zero-initialise a kx_mesh
                        ** filled by hand */
} kx_mesh;

/* Mass properties of a solid body, in the frame of its mesh. */
typedef struct kx_massprops {
    double volume;           /* m^3 */
    double mass;             /* kg */
    double com[3];           /* centre of mass, m */
    double inertia[3][3];    /* inertia tensor about the centre of mass, kg m^2 */
} kx_massprops;

/* Smallest volume a mesh may bound, m^3 (1 mm^3). */
#define KX_MESH_MIN_VOLUME 1e-9
/* Largest coordinate a vertex may have, m (a mesh in the wrong units). */
#define KX_MESH_MAX_COORD 100.0

/* Deep copy; returns 0 or -1 (out of memory, message in err). */
int kx_mesh_copy(kx_mesh *dst, const kx_mesh *src, char *err, size_t errsz);
void kx_mesh_free(kx_mesh *m);

/*
** Checks that the mesh bounds a solid: every edge shared by exactly two
** triangles with opposite orientation (closed, consistently oriented), no
** degenerate triangle (area below 1e-14 m^2), a volume of at least
** KX_MESH_MIN_VOLUME, finite coordinates.  Self-intersection is not
** detected.  The edge test is skipped when m->closed says it passed for
** these triangles already.  Returns 0, or -1 with the reason in err.
*/
int kx_mesh_check(const kx_mesh *m, char *err, size_t errsz);

/*
** Volume, centre of mass and inertia about the centre of mass of the solid
** bounded by the mesh (divergence theorem, signed tetrahedra), at uniform
** density (kg/m^3).  If mass_override > 0 the density is chosen so the mass
** equals it (the mesh then gives only the shape of the inertia).
** Returns 0, or -1 if the mesh fails kx_mesh_check.
*/
int kx_mesh_massprops(const kx_mesh *m, double density, double mass_override,
                      kx_massprops *out, char *err, size_t errsz);

/*
** Patient scaling of a mesh: every vertex with side*(v[axis] - split) > 0
** (side = +1 or -1) moves by `shift` metres along `axis` (0 x, 1 y, 2 z).
** The coupler (element 4, D at x = 0, C at x = CD) stretches with
** axis 0, split mid-length, side +1, shift +delta; the thigh frame (E and H
** below B) with axis 1, split between B and E, side -1, shift -delta.
*/
void kx_mesh_stretch(kx_mesh *m, int axis, double split, int side, double shift);

#endif
