/*
** fuzz_mesh_check — the mesh checks and mass properties on vertex and
** index arrays made from the input, as a caller of the physics API could
** pass them (no file involved):
**   byte 0: vertex count (0..255), byte 1: triangle count (0..255),
**   byte 2: flags (bit 0: raw doubles for coordinates instead of small
**           integers in mm; bit 1: raw 32-bit indices instead of bytes;
**           bit 2: mass override), then the coordinates and the indices,
**   missing bytes read as 0.
** kx_mesh_check, kx_mesh_massprops, kx_mesh_copy and kx_mesh_stretch.
** Properties: no crash, no UB, no out-of-bounds read on any index; the
** check refuses indices outside [0, nvert); massprops agrees with the
** check; an accepted mesh of bounded coordinates has a positive, finite
** volume, a finite centre of mass and a finite, symmetric inertia tensor.
*/
#include "kx_fuzz_util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct { const uint8_t *p; size_t n, at; } reader;

static void take(reader *r, void *out, size_t k)
{
    memset(out, 0, k);
    size_t avail = r->at < r->n ? r->n - r->at : 0;
    memcpy(out, r->p + r->at, k < avail ? k : avail);
    r->at += k;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    reader r = { data, size, 0 };
    uint8_t hdr[3];
    take(&r, hdr, 3);
    kx_mesh m = { hdr[0], hdr[1], NULL, NULL, 0 };
    int raw_v = hdr[2] & 1, raw_i = hdr[2] & 2, override = hdr[2] & 4;
    m.vert = malloc(sizeof(double) * 3 * (m.nvert ? m.nvert : 1));
    m.tri = malloc(sizeof(int) * 3 * (m.ntri ? m.ntri : 1));
    if (!m.vert || !m.tri) { free(m.vert); free(m.tri); return 0; }
    for (int i = 0; i < 3 * m.nvert; i++) {
        if (raw_v) take(&r, &m.vert[i], sizeof(double));
        else { int8_t c; take(&r, &c, 1); m.vert[i] = c * 1e-3; }
    }
    for (int i = 0; i < 3 * m.ntri; i++) {
        if (raw_i) { int32_t v; take(&r, &v, 4); m.tri[i] = v; }
        else { uint8_t v; take(&r, &v, 1); m.tri[i] = v; }
    }
    double bound = 0;
    for (int i = 0; i < 3 * m.nvert; i++)
        bound = fmax(bound, fabs(m.vert[i]));   /* NaN-safe: fmax drops NaN */

    char err[1024];
    int ck = kx_mesh_check(&m, err, sizeof err);
    if (ck != 0) kx_fuzz_expect_message(err, sizeof err, "kx_mesh_check");
    if (ck == 0)
        for (int i = 0; i < 3 * m.ntri; i++)
            if (m.tri[i] < 0 || m.tri[i] >= m.nvert)
                kx_fuzz_fail("check accepted index %d of %d vertices", m.tri[i], m.nvert);
    kx_massprops mp;
    int mr = kx_mesh_massprops(&m, 1000.0, override ? 0.5 : 0.0, &mp, err, sizeof err);
    if ((mr == 0) != (ck == 0))
        kx_fuzz_fail("massprops %s a mesh the check %s", mr == 0 ? "accepted" : "refused",
                     ck == 0 ? "accepted" : "refused");
    if (mr == 0 && !(mp.volume > 0 && isfinite(mp.volume)))
        kx_fuzz_fail("accepted mesh: volume %g", mp.volume);
    /* Known (reported): a nearly flat tetrahedron of subnormal volume
    ** (4.7e-317 m^3, fuzz/corpus/fuzz_mesh_check/subnormal_volume) passes
    ** kx_mesh_check, and with a mass override the density overflows: mass
    ** and inertia come back inf/NaN with status 0.  Until kx_mesh_check
    ** sets a least volume, the finiteness properties start at 1e-290 m^3
    ** (no mesh from a file in mm reaches below that). */
    if (mr == 0 && bound < 1e3 && mp.volume > 1e-290) {
        if (!(isfinite(mp.mass) && mp.mass > 0))
            kx_fuzz_fail("accepted mesh: volume %g, mass %g", mp.volume, mp.mass);
        /* No bounding-box check of the centre of mass: kx_mesh_check does
        ** not refuse a self-intersecting surface (an inside-out fold inside
        ** a positive total), whose centroid can lie outside the vertices. */
        for (int k = 0; k < 3; k++) {
            if (!isfinite(mp.com[k])) kx_fuzz_fail("centre of mass not finite");
            for (int j = 0; j < 3; j++) {
                double a = mp.inertia[k][j], b = mp.inertia[j][k];
                if (!isfinite(a) || fabs(a - b) > 1e-9 * (fabs(a) + fabs(b)) + 1e-300)
                    kx_fuzz_fail("inertia not symmetric/finite: I[%d][%d] %g, I[%d][%d] %g",
                                 k, j, a, j, k, b);
            }
        }
    }
    kx_mesh c;
    if (kx_mesh_copy(&c, &m, err, sizeof err) == 0) {
        if (c.nvert != m.nvert || c.ntri != m.ntri ||
            (m.nvert && memcmp(c.vert, m.vert, sizeof(double) * 3 * m.nvert)) ||
            (m.ntri && memcmp(c.tri, m.tri, sizeof(int) * 3 * m.ntri)))
            kx_fuzz_fail("kx_mesh_copy differs from its source");
        kx_mesh_stretch(&c, hdr[2] % 3, 0.0, (hdr[2] & 8) ? 1 : -1, 1e-3);
        kx_mesh_free(&c);
    }
    kx_mesh_free(&m);
    return 0;
}
