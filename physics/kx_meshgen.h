/*
** kx_meshgen — the element meshes of the knee exoskeleton generated from
** the linkage's dimensions (the generator of assets/meshes/ (the OBJ files), also
** called at run time for a design whose lengths differ from the shipped
** ones, issue 14, so that mass properties follow the new lengths).
**
** Every mesh is a union of closed shells (plates extruded from 2-D outlines,
** round bosses at the joints, turned parts revolved about their axis) that
** touch but never overlap, so the volume integral of the union is the sum of
** the shells.  Shells share no vertex positions with each other; each is
** oriented counter-clockwise seen from outside.  Meshes are in their element
** frames (physics/kx_model.h).  Not reentrant (static outline buffers).
*/
#ifndef KX_MESHGEN_H
#define KX_MESHGEN_H

#include <stddef.h>
#include "kx_mesh.h"
#include "kx_model.h"

/* The dimensions the meshes are made from, mm and degrees (thigh frame:
** origin at the hip pivot B, x anterior, y superior). */
typedef struct kx_meshgen_geom {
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
} kx_meshgen_geom;

/* The shipped geometry (the paper's table; equal to assets/kneexo-model.yaml
** and kx_model_spec_default). */
void kx_meshgen_geom_shipped(kx_meshgen_geom *g);

/* The dimensions of a model spec (SI) in the generator's units. */
void kx_meshgen_geom_from_spec(const kx_model_spec *spec, kx_meshgen_geom *g);

/*
** Generates the mesh of element `body` (0..7) into *out, coordinates times
** `scale` (1: millimetres, as the OBJ files; 1e-3: metres, as kx_model
** wants).  Free with kx_mesh_free.  Returns 0, or -1 with the reason in err
** (out of memory, an outline the generator cannot triangulate).
*/
int kx_meshgen_element(const kx_meshgen_geom *g, int body, double scale, kx_mesh *out,
                       char *err, size_t errsz);

#endif
