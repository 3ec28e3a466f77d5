/*
** kx_mesh_cache — imported, checked element meshes cached by content hash.
**
** Entry file: <dir>/mesh-<key>.bin, key = SHA-256 (hex) of
** "<KX_MESH_CACHE_VERSION>; assimp <version built against>; format .<ext>;
** scale <%.17g>\n" (the version pkg-config gave at build time: asking the
** library would map it on every start, which the cache exists to avoid)
** followed by the file's bytes.
** Layout (native byte order; the cache is per machine):
**     "KXMESHC1"           8 bytes magic
**     key                  64 hex characters
**     nvert, ntri          int32 each
**     vert                 nvert x 3 doubles (m)
**     tri                  ntri x 3 int32
**     checksum             8 bytes: check64 of everything before
** The checksum only detects damage (a torn or truncated write, a flipped
** bit), so it is a cheap 64-bit hash; the key is the SHA-256.
*/
#include "kx_mesh_cache.h"
#include "kx_file.h"
#include "kx_mesh_load.h"
#include "kx_base.h"
#include "kx_sha256.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define MAGIC "KXMESHC1"
#define HEAD (8 + 64 + 8)
#define ENTRY_MAX_ITEMS (64 * 1024 * 1024)
#define SUM 8

/* A 64-bit hash, a word at a time.  Each step is a bijection of the state
** for a fixed word and of the word for a fixed state, so changing any one
** word (or the length) always changes the result. */
static uint64_t check64(const char *p, size_t n)
{
    uint64_t h = 0x6a09e667f3bcc908ull ^ (uint64_t)n;
    size_t i = 0;
    for (; i + 8 <= n; i += 8) {
        uint64_t w;
        memcpy(&w, p + i, 8);
        h = (h ^ w) * 0x9e3779b97f4a7c15ull;
        h ^= h >> 29;
    }
    if (i < n) {
        uint64_t w = 0;
        memcpy(&w, p + i, n - i);
        h = (h ^ w) * 0x9e3779b97f4a7c15ull;
        h ^= h >> 29;
    }
    h ^= h >> 32;
    return h * 0xbf58476d1ce4e5b9ull;
}

int kx_mesh_cache_dir(char *buf, size_t bufsz)
{
    const char *x = getenv("XDG_CACHE_HOME");
    int n;
    if (x && x[0] == '/') n = snprintf(buf, bufsz, "%s/kneexo", x);
    else {
        const char *h = getenv("HOME");
        if (!h || h[0] != '/') { if (bufsz) buf[0] = 0; return -1; }
        n = snprintf(buf, bufsz, "%s/.cache/kneexo", h);
    }
    if (n < 0 || (size_t)n >= bufsz) { if (bufsz) buf[0] = 0; return -1; }
    return 0;
}

/* The key of a file's bytes at a scale, read as the format its name's
** extension gives: 64 hex characters. */
static int mesh_key(const char *path, const void *data, size_t len, double scale,
                    char key[65])
{
    char pre[200];
    const char *dot = strrchr(path, '.'), *sl = strrchr(path, '/');
    if (!dot || (sl && dot < sl) || strlen(dot) > 16) dot = "";
    int np = snprintf(pre, sizeof pre, "%s; assimp %s; format %s; scale %.17g\n",
                      KX_MESH_CACHE_VERSION, KX_ASSIMP_VERSION, dot, scale);
    size_t n = (size_t)np + len;
    char *b = malloc(n ? n : 1);
    if (!b) return -1;
    memcpy(b, pre, (size_t)np);
    memcpy(b + np, data, len);
    kx_sha256_hex(b, n, key);
    free(b);
    return 0;
}

int kx_mesh_cache_entry_path(const char *path, const void *data, size_t len,
                             double scale, char *buf, size_t bufsz)
{
    char dir[3900], key[65];
    if (kx_mesh_cache_dir(dir, sizeof dir) != 0 ||
        mesh_key(path, data, len, scale, key) != 0)
        return -1;
    int n = snprintf(buf, bufsz, "%s/mesh-%s.bin", dir, key);
    return (n < 0 || (size_t)n >= bufsz) ? -1 : 0;
}

/* Parses an entry; 0 and the mesh if it is whole and belongs to key. */
static int entry_parse(const char *b, size_t n, const char key[65], kx_mesh *out)
{
    if (n < HEAD + SUM || memcmp(b, MAGIC, 8) != 0 || memcmp(b + 8, key, 64) != 0)
        return -1;
    int32_t nv, nt;
    memcpy(&nv, b + 72, 4);
    memcpy(&nt, b + 76, 4);
    if (nv < 3 || nt < 1 || nv > ENTRY_MAX_ITEMS || nt > ENTRY_MAX_ITEMS) return -1;
    size_t vbytes = (size_t)nv * 3 * sizeof(double), tbytes = (size_t)nt * 3 * 4;
    if (n != HEAD + vbytes + tbytes + SUM) return -1;
    uint64_t sum = check64(b, n - SUM), got;
    memcpy(&got, b + n - SUM, SUM);
    if (sum != got) return -1;
    kx_mesh m = { 0 };
    m.nvert = nv;
    m.ntri = nt;
    m.vert = malloc(vbytes);
    m.tri = malloc(tbytes);
    if (!m.vert || !m.tri) { kx_mesh_free(&m); return -1; }
    memcpy(m.vert, b + HEAD, vbytes);
    memcpy(m.tri, b + HEAD + vbytes, tbytes);
    for (int i = 0; i < 3 * nt; i++)
        if (m.tri[i] < 0 || m.tri[i] >= nv) { kx_mesh_free(&m); return -1; }
    for (int i = 0; i < 3 * nv; i++)
        if (!isfinite(m.vert[i])) { kx_mesh_free(&m); return -1; }
    m.closed = 1;            /* stored only after kx_mesh_check passed */
    *out = m;
    return 0;
}

/* Stores an entry (kx_file_write_atomic: a unique temporary file beside
** it, then rename).
** Failures are ignored (the next start imports again). */
static void entry_store(const char *dir, const char *file, const char key[65],
                        const kx_mesh *m)
{
    size_t vbytes = (size_t)m->nvert * 3 * sizeof(double);
    size_t tbytes = (size_t)m->ntri * 3 * 4;
    size_t n = HEAD + vbytes + tbytes + SUM;
    char *b = malloc(n);
    if (!b) return;
    int32_t nv = m->nvert, nt = m->ntri;
    memcpy(b, MAGIC, 8);
    memcpy(b + 8, key, 64);
    memcpy(b + 72, &nv, 4);
    memcpy(b + 76, &nt, 4);
    memcpy(b + HEAD, m->vert, vbytes);
    for (int i = 0; i < 3 * m->ntri; i++) {
        int32_t v = m->tri[i];
        memcpy(b + HEAD + vbytes + 4 * (size_t)i, &v, 4);
    }
    uint64_t sum = check64(b, n - SUM);
    memcpy(b + n - SUM, &sum, SUM);

    /* mkdir -p of the folder (EEXIST from a worker starting alongside is
    ** fine; anything else shows up as mkstemp failing). */
    char part[4096];
    snprintf(part, sizeof part, "%s", dir);
    for (char *sl = strchr(part + 1, '/');; sl = strchr(sl + 1, '/')) {
        if (sl) *sl = 0;
        (void)mkdir(part, 0700);
        if (!sl) break;
        *sl = '/';
    }

    /* No fsync: a torn entry after a crash is detected and rewritten. */
    char err[64];
    (void)kx_file_write_atomic(file, b, n, 0, err, sizeof err);
    free(b);
}

int kx_mesh_load_cached(const char *path, double scale, kx_mesh *out, int *how,
                        char *err, size_t errsz)
{
    int dummy;
    if (!how) how = &dummy;
    *how = KX_MESH_CACHE_OFF;
    memset(out, 0, sizeof *out);
    char *data;
    size_t len = 0;
    int rc = kx_mesh_file_read(path, scale, &data, &len, err, errsz);
    if (rc != KX_OK) return rc;

    char dir[3900], key[65], file[4096];
    int cache = kx_mesh_cache_dir(dir, sizeof dir) == 0 &&
                mesh_key(path, data, len, scale, key) == 0 &&
                (size_t)snprintf(file, sizeof file, "%s/mesh-%s.bin", dir, key) < sizeof file;
    if (cache) {
        char *e = NULL;
        size_t en = 0;
        char e_err[64];
        if (kx_file_read_all(file, KX_MESH_FILE_MAX, &e, &en, e_err, sizeof e_err) == 0) {
            int hit = entry_parse(e, en, key, out) == 0;
            free(e);
            if (hit) {
                free(data);
                *how = KX_MESH_CACHE_HIT;
                return KX_OK;
            }
        }
    }
    rc = kx_mesh_load_buffer(data, len, path, scale, out, err, errsz);
    free(data);
    if (rc != KX_OK) return rc;
    if (cache) {
        *how = KX_MESH_CACHE_MISS;
        entry_store(dir, file, key, out);
    }
    return KX_OK;
}
