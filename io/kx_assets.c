#define _GNU_SOURCE                /* dladdr */
#include "kx_assets.h"
#include "kx_base.h"
#include "kx_design.h"
#include "kx_path.h"
#include "kx_mesh_cache.h"
#include "kx_mesh_load.h"
#include "kx_model_file.h"

#include <dlfcn.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef KX_DATA_REL
#define KX_DATA_REL "../share/kneexo"  /* the data folder from bin/ or lib/ */
#endif

static int is_dir(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

/* DIR_OF(file)/KX_DATA_REL into out when that folder exists; 1 if it does. */
static int beside(const char *file, char *out, size_t outsz)
{
    const char *slash = strrchr(file, '/');
    char p[PATH_MAX + 32], real[PATH_MAX];
    if (!slash) return 0;
    int n = snprintf(p, sizeof p, "%.*s/%s", (int)(slash - file), file, KX_DATA_REL);
    if (n <= 0 || (size_t)n >= sizeof p || !is_dir(p) || !realpath(p, real)) return 0;
    return (size_t)snprintf(out, outsz, "%s", real) < outsz;
}

const char *kx_assets_dir(void)
{
    static char found[PATH_MAX + 32];
    const char *env = getenv("KNEEXO_DATA");
    if (env && *env) return env;
    env = getenv("KNEEXO_ASSETS");
    if (env && *env) return env;
    if (found[0]) return found;
    char self[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n > 0) {
        self[n] = 0;
        if (beside(self, found, sizeof found)) return found;
    }
    Dl_info info;
    if (dladdr((void *)kx_assets_dir, &info) && info.dli_fname && strchr(info.dli_fname, '/')) {
        char lib[PATH_MAX];
        if (realpath(info.dli_fname, lib) && beside(lib, found, sizeof found)) return found;
    }
    found[0] = 0;
    return KX_ASSET_DIR;
}

int kx_assets_build_design(const char *asset_dir, const kx_model_spec *sp,
                           const kx_design *design, const kx_patient *patient,
                           const kx_limits *lim, kx_model *out, kx_design_report *rep,
                           char *err, size_t errsz)
{
    char path[4096];
    if (!asset_dir) asset_dir = kx_assets_dir();
    const kx_model_spec spec = *sp;
    kx_mesh meshes[KX_NBODY];
    memset(meshes, 0, sizeof meshes);
    int rc = 0;
    for (int i = 0; i < KX_NBODY && rc == 0; i++) {
        rc = kx_path_fmt(path, sizeof path, err, errsz, "%s/meshes/%s", asset_dir,
                         spec.element[i].mesh);
        if (rc == 0) rc = kx_mesh_load_cached(path, 1e-3, &meshes[i], NULL, err, errsz);
    }
    /* the physics' refusals (a design that does not assemble, a patient out
    ** of range) are the input's */
    if (rc == KX_OK && kx_design_build(&spec, design, meshes, patient, lim, out, rep, err,
                                       errsz) != 0)
        rc = KX_BAD_INPUT;
    for (int i = 0; i < KX_NBODY; i++) kx_mesh_free(&meshes[i]);
    return rc;
}

int kx_assets_build_model(const char *asset_dir, const kx_model_spec *sp,
                             const kx_patient *patient, kx_model *out,
                             char *err, size_t errsz)
{
    return kx_assets_build_design(asset_dir, sp, NULL, patient, NULL, out, NULL, err, errsz);
}

int kx_assets_load_model(const char *asset_dir, const kx_patient *patient,
                   kx_model_spec *spec_out, kx_model *out, char *err, size_t errsz)
{
    char path[4096];
    kx_model_spec spec;
    if (!asset_dir) asset_dir = kx_assets_dir();
    int rc = kx_path_fmt(path, sizeof path, err, errsz, "%s/kneexo-model.yaml", asset_dir);
    if (rc == KX_OK) rc = kx_model_file_load(path, &spec, err, errsz);
    if (rc == KX_OK) rc = kx_assets_build_model(asset_dir, &spec, patient, out, err, errsz);
    if (rc == KX_OK && spec_out) *spec_out = spec;
    return rc;
}
