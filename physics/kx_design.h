/*
** kx_design — a device design (issue 14): the actuator's base O and the
** lengths of the rocker arms AB, BC (element 3), ED, EF (element 5), GH
** (element 7) and the coupler CD (element 4, which the patient scaling
** already lengthens by its femur shift), given at the reference height in
** a script's `design:` section.
**
** Applying a design to the shipped model:
**   1. the assembly at knee 0 is followed from the shipped design by
**      continuation: the parameters step from the shipped values to the new
**      ones (at most 0.25 mm a step), the loops re-solved at each step, so
**      the new linkage is on the shipped assembly branch;
**   2. the meshes of the elements whose lengths changed are regenerated
**      (kx_meshgen) so that masses and inertias follow the new lengths;
**   3. the design is refused, with the reason, when the linkage does not
**      assemble, when the actuator leaves its stroke or a transmission angle
**      drops under 20 degrees anywhere in the device's knee range (0.5 degree
**      steps along the branch), or when it interferes with itself
**      (kx_clear_check).
** The shipped design (no key given, or every value equal to the model's)
** builds exactly as kx_model_build: bit-identical results.
*/
#ifndef KX_DESIGN_H
#define KX_DESIGN_H

#include <stddef.h>
#include "kx_mesh.h"
#include "kx_model.h"

enum kx_design_param {
    KX_DES_O_X, KX_DES_O_Y, KX_DES_AB, KX_DES_BC, KX_DES_CD, KX_DES_ED, KX_DES_EF,
    KX_DES_GH, KX_NDESIGN
};

/* The script's keys, "O_x_mm", "O_y_mm", "AB_mm", ... (mm). */
extern const char *const kx_design_key[KX_NDESIGN];

typedef struct kx_design {
    unsigned given;              /* bit i: parameter i was set */
    double v[KX_NDESIGN];        /* m, at the reference height (the shipped value
                                    where not given) */
} kx_design;

/* The design of a geometry (given = 0). */
void kx_design_of(const kx_geometry *g, kx_design *d);

/* The geometry with the design's values. */
void kx_design_apply(const kx_design *d, const kx_geometry *shipped, kx_geometry *out);

/* 1 if any value differs from the shipped geometry's. */
int kx_design_differs(const kx_design *d, const kx_geometry *shipped);

/* The elements (bit = element id) whose meshes a design changes. */
unsigned kx_design_elements(const kx_design *d, const kx_geometry *shipped);

/* The result of a design build (for run.json and tests). */
typedef struct kx_design_report {
    int applied;                 /* 0: the shipped design (kx_model_build) */
    int steps;                   /* continuation steps */
    unsigned regenerated;        /* elements whose meshes were regenerated */
    double stroke_min, stroke_max;   /* S1 over the knee range, m */
    double min_transmission;     /* least transmission angle over the range, rad */
    double min_clearance;        /* least clearance over the range, m */
} kx_design_report;

/*
** Builds the model of spec with design d (NULL: the shipped one) for the
** patient from the shipped meshes (element frames, metres): see the top of
** this header.  lim: the limits the stroke and the knee range are judged
** against (NULL: spec's).  rep may be NULL.  Returns 0, or -1 with the
** reason in err ("the linkage does not assemble ...", "... leaves the
** actuator's stroke ...", "... transmission angle ...", "... interferes
** with itself ...").  Free with kx_model_free.
*/
int kx_design_build(const kx_model_spec *spec, const kx_design *d,
                    const kx_mesh meshes[KX_NBODY], const kx_patient *patient,
                    const kx_limits *lim, kx_model *out, kx_design_report *rep,
                    char *err, size_t errsz);

#endif
