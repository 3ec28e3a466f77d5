/*
** fuzz_model_file — the mechanism model file loader: kx_model_file_load on
** a temporary file holding the input (the loader reads only paths), then,
** for a spec it accepts, kx_model_build with the repository's meshes for
** the file's default patient, and the pose at a few knee angles.
** Properties: no crash, no leak, no UB, no hang; every refusal has a
** message; an accepted spec holds finite, positive lengths.
*/
#include "kx_fuzz_util.h"
#include "kx_model_build.h"
#include "kx_kin.h"
#include "kx_model_file.h"

#include <math.h>
#include <string.h>

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc; (void)argv;
    kx_fuzz_meshes();
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[1024];
    kx_model_spec spec;
    const char *path = kx_fuzz_file("kneexo-model.yaml", data, size);
    if (kx_model_file_load(path, &spec, err, sizeof err) != 0) {
        kx_fuzz_expect_message(err, sizeof err, "kx_model_file_load");
        return 0;
    }
    for (int i = 0; i < KX_NBODY; i++)
        if (!memchr(spec.element[i].mesh, '\0', sizeof spec.element[i].mesh))
            kx_fuzz_fail("element %d: mesh name not terminated", i);
    kx_model m;
    if (kx_model_build(&spec, kx_fuzz_meshes(), NULL, &m, err, sizeof err) != 0) {
        kx_fuzz_expect_message(err, sizeof err, "kx_model_build");
        return 0;
    }
    for (int i = 0; i < KX_NBODY; i++)
        if (!(isfinite(m.body[i].mass) && m.body[i].mass > 0))
            kx_fuzz_fail("element %d: mass %g from an accepted model file", i, m.body[i].mass);
    const double knee[] = { 0.0, 0.3, 0.8, -0.05, 1.5 };
    kx_pose pose;
    const double *guess = NULL;
    for (size_t k = 0; k < sizeof knee / sizeof knee[0]; k++)
        if (kx_kin_solve_knee(&m, knee[k], guess, &pose, err, sizeof err) != 0)
            kx_fuzz_expect_message(err, sizeof err, "kx_kin_solve_knee");
    kx_model_free(&m);
    return 0;
}
