/*
** kx_setup — loads the mechanism for a patient from the asset directory:
** the model file (assets/kneexo-model.yaml), the element meshes
** (assets/meshes/, millimetres, through assimp) and the patient scaling.
*/
#ifndef KX_SETUP_H
#define KX_SETUP_H

#include <stddef.h>
#include "kx_model.h"

/* The asset directory: $KNEEXO_ASSETS if set, else the build's KX_ASSET_DIR. */
const char *kx_asset_dir(void);

/*
** Loads the model file and meshes under asset_dir (NULL: kx_asset_dir())
** and builds the model for the patient (NULL: the model file's default
** patient).  The spec read from the file is returned in *spec if non-NULL.
** Returns 0; -1 with the message in err: 2-class errors (a bad file, a
** patient out of range) are the only kind, all of them bad input.
*/
int kx_setup_model(const char *asset_dir, const kx_patient *patient,
                   kx_model_spec *spec, kx_model *out, char *err, size_t errsz);

/* Same from a spec already loaded (and possibly adjusted, e.g. a time step
** given on the command line). */
int kx_setup_model_from_spec(const char *asset_dir, const kx_model_spec *spec,
                             const kx_patient *patient, kx_model *out,
                             char *err, size_t errsz);

#endif
