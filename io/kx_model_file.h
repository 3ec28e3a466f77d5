/*
** kx_model_file — reads the mechanism model file (assets/kneexo-model.yaml)
** into a kx_model_spec, in SI.
**
** The file is in mm and degrees with the units in the key names; every
** number is range-checked, unknown keys are refused, every key but
** elements[i].mass_override_kg is required.  The elements sequence holds
** exactly KX_NBODY entries in element-id order, each with its name
** (kx_body_name[i]) as a check.
*/
#ifndef KX_MODEL_FILE_H
#define KX_MODEL_FILE_H

#include <stddef.h>
#include "kx_model.h"

/*
** Loads `path` into *out.  Returns 0, or -1 with "FILE:LINE:COL: key.path:
** what" in err (*out is then unspecified).
*/
int kx_model_file_load(const char *path, kx_model_spec *out, char *err, size_t errsz);

#endif
