/*
** kx_model_build — builds a kx_model for a patient: geometry
** (kx_model_geometry), meshes and mass properties, the reference assembly
** at knee 0 (kx_kin) and the clearance check over the knee limits
** (kx_clear).  Apart from kx_model.h so that the dependencies run one way:
** kx_kin and kx_clear use kx_model's types, this file uses all three.
*/
#ifndef KX_MODEL_BUILD_H
#define KX_MODEL_BUILD_H

#include <stddef.h>
#include "kx_model.h"

/* Knee-angle step of the clearance check at build time, rad (0.5 deg). */
#define KX_MODEL_CLEAR_STEP (0.5 * KX_DEG)

/*
** Builds the model for a patient from the spec and the element meshes
** (element frames, canonical geometry, metres).  Copies the meshes.
** Returns 0, or -1 with the reason in err (bad mesh, patient out of range,
** geometry that does not assemble, a linkage that interferes with itself at
** the patient's size: kx_clear_check over the knee limits).  Free with
** kx_model_free.
*/
int kx_model_build(const kx_model_spec *spec, const kx_mesh meshes[KX_NBODY],
                   const kx_patient *patient, kx_model *out,
                   char *err, size_t errsz);
/*
** kx_model_build with the reference assembly at knee 0 solved from `seed`
** (q, kx_kin.h: a pose that followed the assembly branch, kx_design) instead
** of the closed-form assembly, and WITHOUT the clearance check (the caller
** checks, with its own words).  Same refusals otherwise.
*/
int kx_model_build_seeded(const kx_model_spec *spec, const kx_mesh meshes[KX_NBODY],
                          const kx_patient *patient, const double seed[7], kx_model *out,
                          char *err, size_t errsz);

#endif
