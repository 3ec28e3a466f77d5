/*
** fuzz_mesh_load — the element mesh loader: kx_mesh_load (assimp, then the
** welding and kx_mesh_check) on a temporary file holding the input after
** its first byte, which picks the file name's extension: .obj or .stl
** (assimp chooses the importer by it and by the content).  Not .off nor
** .ply: assimp 5.2's importers for them fail within seconds of fuzzing
** inside libassimp (OFF: a SEGV reading out of bounds, and an internal
** assertion that aborts; PLY: a header that makes it allocate without end,
** and leaks), which would end every run before kneexo's code is reached.
** The inputs are in tests/badinput/assimp_*; kneexo's meshes are OBJ.  An accepted mesh goes through
** kx_mesh_massprops.  Properties: no crash, no leak, no UB in kneexo's
** code (assimp itself is not instrumented); every refusal has a message;
** an accepted mesh passes kx_mesh_check and has a positive, finite volume.
*/
#include "kx_fuzz_util.h"
#include "kx_mesh_load.h"

#include <math.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char *const names[] = { "m.obj", "m.stl" };
    if (size < 1) return 0;
    const char *path = kx_fuzz_file(names[data[0] % 2], data + 1, size - 1);
    char err[1024];
    kx_mesh m;
    if (kx_mesh_load(path, 1e-3, &m, err, sizeof err) != 0) {
        kx_fuzz_expect_message(err, sizeof err, "kx_mesh_load");
        if (m.nvert != 0 || m.ntri != 0 || m.vert || m.tri)
            kx_fuzz_fail("kx_mesh_load failed but left a mesh (%d vertices)", m.nvert);
        return 0;
    }
    if (kx_mesh_check(&m, err, sizeof err) != 0)
        kx_fuzz_fail("kx_mesh_load accepted a mesh that fails the check: %s", err);
    kx_massprops mp;
    if (kx_mesh_massprops(&m, 2700, 0, &mp, err, sizeof err) != 0)
        kx_fuzz_fail("massprops refused an accepted mesh: %s", err);
    if (!(mp.volume > 0 && isfinite(mp.volume) && isfinite(mp.mass)))
        kx_fuzz_fail("accepted mesh with volume %g, mass %g", mp.volume, mp.mass);
    kx_mesh_free(&m);
    return 0;
}
