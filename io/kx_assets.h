/*
** kx_assets — loads the mechanism for a patient from the asset directory:
** the model file (assets/kneexo-model.yaml), the element meshes
** (assets/meshes/, millimetres, through assimp) and the patient scaling.
*/
#ifndef KX_ASSETS_H
#define KX_ASSETS_H

#include <stddef.h>
#include "kx_model.h"
#include "kx_design.h"

/*
** The data folder (the assets: kneexo-model.yaml, meshes/, gait/), found
** in this order: $KNEEXO_DATA; $KNEEXO_ASSETS (its older name); the
** folder ../share/kneexo beside the executable (an installed kneexo); the
** same beside the shared libkneexo this code is in (a program built against
** an installed library); else the source tree's assets/ (KX_ASSET_DIR, a
** build that was not installed).
*/
const char *kx_assets_dir(void);

/*
** Loads the model file and meshes under asset_dir (NULL: kx_assets_dir())
** and builds the model for the patient (NULL: the model file's default
** patient).  The spec read from the file is returned in *spec if non-NULL.
** Returns KX_OK, or an enum kx_status with the message in err: KX_BAD_INPUT
** (a file missing or refused, a patient out of range, a design that does
** not assemble), KX_IO (reading a file failed), KX_INTERNAL (out of memory,
** no assimp).
*/
int kx_assets_load_model(const char *asset_dir, const kx_patient *patient,
                   kx_model_spec *spec, kx_model *out, char *err, size_t errsz);

/* Same from a spec already loaded (and possibly adjusted, e.g. a time step
** given on the command line). */
int kx_assets_build_model(const char *asset_dir, const kx_model_spec *spec,
                             const kx_patient *patient, kx_model *out,
                             char *err, size_t errsz);

/* Same with a design (kx_design.h; NULL: the shipped one) judged against
** the limits lim (NULL: spec's); rep (may be NULL) gets what was done. */
int kx_assets_build_design(const char *asset_dir, const kx_model_spec *spec,
                           const kx_design *design, const kx_patient *patient,
                           const kx_limits *lim, kx_model *out, kx_design_report *rep,
                           char *err, size_t errsz);

#endif
