#include "kx_setup.h"
#include "kx_path.h"
#include "kx_mesh_load.h"
#include "kx_model_file.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *kx_asset_dir(void)
{
    const char *env = getenv("KNEEXO_ASSETS");
    return (env && *env) ? env : KX_ASSET_DIR;
}

int kx_setup_model_from_spec(const char *asset_dir, const kx_model_spec *sp,
                             const kx_patient *patient, kx_model *out,
                             char *err, size_t errsz)
{
    char path[4096];
    if (!asset_dir) asset_dir = kx_asset_dir();
    const kx_model_spec spec = *sp;
    kx_mesh meshes[KX_NBODY];
    memset(meshes, 0, sizeof meshes);
    int rc = 0;
    for (int i = 0; i < KX_NBODY && rc == 0; i++) {
        rc = kx_path_fmt(path, sizeof path, err, errsz, "%s/meshes/%s", asset_dir,
                         spec.element[i].mesh);
        if (rc == 0) rc = kx_mesh_load(path, 1e-3, &meshes[i], err, errsz);
    }
    if (rc == 0) rc = kx_model_build(&spec, meshes, patient, out, err, errsz);
    for (int i = 0; i < KX_NBODY; i++) kx_mesh_free(&meshes[i]);
    return rc;
}

int kx_setup_model(const char *asset_dir, const kx_patient *patient,
                   kx_model_spec *spec_out, kx_model *out, char *err, size_t errsz)
{
    char path[4096];
    kx_model_spec spec;
    if (!asset_dir) asset_dir = kx_asset_dir();
    if (kx_path_fmt(path, sizeof path, err, errsz, "%s/kneexo-model.yaml", asset_dir) != 0)
        return -1;
    if (kx_model_file_load(path, &spec, err, errsz) != 0) return -1;
    if (kx_setup_model_from_spec(asset_dir, &spec, patient, out, err, errsz) != 0)
        return -1;
    if (spec_out) *spec_out = spec;
    return 0;
}
