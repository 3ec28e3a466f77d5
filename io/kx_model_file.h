/*
** kx_model_file — reads the mechanism model file (assets/kneexo-model.yaml)
** into a kx_model_spec, in SI.
**
** The file is in mm and degrees with the units in the key names; every
** number is range-checked, unknown keys are refused, every key but
** elements[i].mass_override_kg and drive is required.  The keys are one
** table (kx_model_file_keys) from which the reader works.  The elements sequence holds
** exactly KX_NBODY entries in element-id order, each with its name
** (kx_body_name[i]) as a check.
*/
#ifndef KX_MODEL_FILE_H
#define KX_MODEL_FILE_H

#include <stddef.h>
#include "kx_keytab.h"
#include "kx_model.h"

/*
** Loads `path` into *out.  Returns KX_OK, or KX_BAD_INPUT with
** "FILE:LINE:COL: key.path: what" in err (the file missing, refused), KX_IO
** (reading it failed) or KX_INTERNAL (out of memory); *out is then
** unspecified.
*/
int kx_model_file_load(const char *path, kx_model_spec *out, char *err, size_t errsz);

/* The model file's key table (kx_keytab.h rows; the reader works from it)
** and its length. */
const kx_key *kx_model_file_keys(size_t *n);

/* The key table in Markdown (README.md carries it between
** "<!-- model-keys:begin -->" and "<!-- model-keys:end -->"); malloc'd,
** NULL when out of memory. */
char *kx_model_file_keys_markdown(void);

#endif
