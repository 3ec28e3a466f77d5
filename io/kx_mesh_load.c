/*
** kx_mesh_load — element meshes from files, through assimp's C API.
**
** assimp is loaded at run time (dlopen of KX_ASSIMP_SONAME) by the first
** import, not linked: a start whose meshes all come from the mesh cache
** (kx_mesh_cache) never maps libassimp and its dependencies, whose
** relocation alone cost about a quarter of `kneexo validate`'s
** instructions (issue 11, item 5).
*/
#define _GNU_SOURCE
#include "kx_mesh_load.h"
#include "kx_base.h"
#include "kx_file.h"

#include <dlfcn.h>
#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct {
    double p[3];
    int index;       /* position in the imported vertex list */
} kx_wvert;

static int wvert_cmp(const void *pa, const void *pb)
{
    const kx_wvert *a = pa, *b = pb;
    for (int k = 0; k < 3; k++)
        if (a->p[k] != b->p[k]) return a->p[k] < b->p[k] ? -1 : 1;
    return (a->index > b->index) - (a->index < b->index);
}

/*
** Gathers the scene's meshes into one vertex list and one triangle list
** (indices into it), scaled.  Returns 0 or -1 with the reason.
*/
static int gather(const struct aiScene *sc, const char *path, double scale,
                  double **vout, int *nvout, int **tout, int *ntout,
                  char *err, size_t errsz)
{
    size_t nv = 0, nt = 0;
    for (unsigned i = 0; i < sc->mNumMeshes; i++) {
        const struct aiMesh *me = sc->mMeshes[i];
        for (unsigned f = 0; f < me->mNumFaces; f++)
            if (me->mFaces[f].mNumIndices != 3) {
                snprintf(err, errsz, "%s: mesh %u, face %u has %u vertices (only "
                         "triangles are supported)", path, i, f,
                         me->mFaces[f].mNumIndices);
                return KX_BAD_INPUT;
            }
        nv += me->mNumVertices;
        nt += me->mNumFaces;
    }
    if (nt == 0) {
        snprintf(err, errsz, "%s: the file has no faces", path);
        return KX_BAD_INPUT;
    }
    if (nv > 0x7fffffff / 3 || nt > 0x7fffffff / 3) {
        snprintf(err, errsz, "%s: too large (%zu vertices, %zu triangles)", path,
                 nv, nt);
        return KX_BAD_INPUT;
    }
    double *v = malloc(nv * 3 * sizeof *v);
    int *t = malloc(nt * 3 * sizeof *t);
    if (!v || !t) {
        free(v);
        free(t);
        snprintf(err, errsz, "%s: out of memory (%zu vertices)", path, nv);
        return KX_INTERNAL;
    }
    size_t iv = 0, it = 0;
    for (unsigned i = 0; i < sc->mNumMeshes; i++) {
        const struct aiMesh *me = sc->mMeshes[i];
        size_t base = iv;
        for (unsigned k = 0; k < me->mNumVertices; k++, iv++) {
            v[3 * iv] = (double)me->mVertices[k].x * scale;
            v[3 * iv + 1] = (double)me->mVertices[k].y * scale;
            v[3 * iv + 2] = (double)me->mVertices[k].z * scale;
        }
        for (unsigned f = 0; f < me->mNumFaces; f++, it++)
            for (int k = 0; k < 3; k++) {
                unsigned q = me->mFaces[f].mIndices[k];
                if (q >= me->mNumVertices) {
                    free(v);
                    free(t);
                    snprintf(err, errsz, "%s: mesh %u, face %u refers to vertex %u "
                             "of %u", path, i, f, q, me->mNumVertices);
                    return KX_BAD_INPUT;
                }
                t[3 * it + k] = (int)(base + q);
            }
    }
    *vout = v;
    *nvout = (int)nv;
    *tout = t;
    *ntout = (int)nt;
    return KX_OK;
}

/*
** Welds vertices with exactly equal positions (after scaling) and renumbers
** the triangles.  Returns 0 or -1 (out of memory).
*/
static int weld(kx_mesh *m, const char *path, char *err, size_t errsz)
{
    size_t n = (size_t)m->nvert;
    kx_wvert *w = malloc(n * sizeof *w);
    int *map = malloc(n * sizeof *map);
    double *v = malloc(n * 3 * sizeof *v);
    if (!w || !map || !v) {
        free(w);
        free(map);
        free(v);
        snprintf(err, errsz, "%s: out of memory (%d vertices)", path, m->nvert);
        return KX_INTERNAL;
    }
    for (size_t i = 0; i < n; i++) {
        memcpy(w[i].p, m->vert + 3 * i, sizeof w[i].p);
        w[i].index = (int)i;
    }
    qsort(w, n, sizeof *w, wvert_cmp);
    int nu = 0;
    for (size_t i = 0; i < n; i++) {
        if (i == 0 || memcmp(w[i].p, w[i - 1].p, sizeof w[i].p) != 0) {
            memcpy(v + 3 * nu, w[i].p, sizeof w[i].p);
            nu++;
        }
        map[w[i].index] = nu - 1;
    }
    for (int i = 0; i < 3 * m->ntri; i++) m->tri[i] = map[m->tri[i]];
    free(w);
    free(map);
    free(m->vert);
    m->vert = v;
    m->nvert = nu;
    return KX_OK;
}

/* The extension check shared by both entry points: the hint for assimp
** (after the dot), or NULL with the message. */
static const char *mesh_ext(const char *path, char *err, size_t errsz)
{
    /* Only the formats the project's meshes use.  assimp 5.2's other
    ** importers were found (by fuzzing) to abort, crash or hang on malformed
    ** files (OFF, PLY); OBJ and STL survived the same fuzzing. */
    const char *dot = strrchr(path, '.');
    const char *slash = strrchr(path, '/');
    if (!dot || (slash && dot < slash) ||
        (strcasecmp(dot, ".obj") != 0 && strcasecmp(dot, ".stl") != 0)) {
        snprintf(err, errsz, "%s: not a supported mesh file (expected .obj or .stl)", path);
        return NULL;
    }
    return dot;
}

/* The three entry points of assimp's C API that the import uses. */
static struct {
    int tried, ok;
    const struct aiScene *(*import)(const char *, unsigned int, unsigned int, const char *);
    const char *(*error)(void);
    void (*release)(const struct aiScene *);
    char why[256];
} ai;

static int assimp_open(char *err, size_t errsz)
{
    if (!ai.tried) {
        ai.tried = 1;
        void *h = dlopen(KX_ASSIMP_SONAME, RTLD_NOW | RTLD_LOCAL);
        if (!h) {
            const char *e = dlerror();
            snprintf(ai.why, sizeof ai.why, "cannot load assimp (%s; Debian package "
                     "libassimp5): %s", KX_ASSIMP_SONAME, e ? e : "unknown error");
        } else {
            *(void **)&ai.import = dlsym(h, "aiImportFileFromMemory");
            *(void **)&ai.error = dlsym(h, "aiGetErrorString");
            *(void **)&ai.release = dlsym(h, "aiReleaseImport");
            ai.ok = ai.import && ai.error && ai.release;
            if (!ai.ok)
                snprintf(ai.why, sizeof ai.why, "%s lacks assimp's C import API",
                         KX_ASSIMP_SONAME);
        }
    }
    if (!ai.ok) snprintf(err, errsz, "%s", ai.why);
    return ai.ok ? KX_OK : KX_INTERNAL;
}

int kx_mesh_load_buffer(const void *data, size_t len, const char *path,
                        double scale, kx_mesh *out, char *err, size_t errsz)
{
    memset(out, 0, sizeof *out);
    if (!(isfinite(scale) && scale > 0.0)) {
        snprintf(err, errsz, "%s: scale %g is not a positive number", path, scale);
        return KX_BAD_INPUT;
    }
    const char *dot = mesh_ext(path, err, errsz);
    if (!dot) return KX_BAD_INPUT;
    if (len == 0) {
        snprintf(err, errsz, "%s: not a mesh (the file is empty)", path);
        return KX_BAD_INPUT;
    }
    if (len > KX_MESH_FILE_MAX) {
        snprintf(err, errsz, "%s: too large (%zu bytes, at most %d)", path, len,
                 KX_MESH_FILE_MAX);
        return KX_BAD_INPUT;
    }
    char why0[300];
    if (assimp_open(why0, sizeof why0) != 0) {
        snprintf(err, errsz, "%s: %s", path, why0);
        return KX_INTERNAL;            /* the installation, not the file */
    }
    const struct aiScene *sc = ai.import(data, (unsigned)len,
                                                      aiProcess_Triangulate
                                                      | aiProcess_JoinIdenticalVertices
                                                      | aiProcess_PreTransformVertices,
                                                      dot + 1);
    if (!sc) {
        const char *why = ai.error();
        snprintf(err, errsz, "%s: not a mesh (assimp: %s)", path,
                 why && *why ? why : "unknown error");
        return KX_BAD_INPUT;
    }
    if ((sc->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || sc->mNumMeshes == 0) {
        snprintf(err, errsz, "%s: not a mesh (assimp: %s)", path,
                 sc->mNumMeshes == 0 ? "the file holds no meshes"
                                     : "the scene is incomplete");
        ai.release(sc);
        return KX_BAD_INPUT;
    }
    kx_mesh m = { 0 };
    int rc = gather(sc, path, scale, &m.vert, &m.nvert, &m.tri, &m.ntri,
                    err, errsz);
    ai.release(sc);
    if (rc == 0) rc = weld(&m, path, err, errsz);
    if (rc == 0) {
        char why[384];
        if (kx_mesh_check(&m, why, sizeof why) != 0) {
            snprintf(err, errsz, "%s: %s", path, why);
            rc = KX_BAD_INPUT;
        } else {
            m.closed = 1;
        }
    }
    if (rc != 0) {
        kx_mesh_free(&m);
        return rc;
    }
    *out = m;
    return KX_OK;
}

static int file_check(const char *path, double scale, char *err, size_t errsz)
{
    if (!(isfinite(scale) && scale > 0.0)) {
        snprintf(err, errsz, "%s: scale %g is not a positive number", path, scale);
        return KX_BAD_INPUT;
    }
    struct stat st;
    if (stat(path, &st) != 0) {
        int e = errno;
        snprintf(err, errsz, "%s: cannot open (%s)", path, strerror(e));
        return e == EIO || e == ENOMEM ? KX_IO : KX_BAD_INPUT;
    }
    if (S_ISDIR(st.st_mode)) {
        snprintf(err, errsz, "%s: is a directory, not a mesh file", path);
        return KX_BAD_INPUT;
    }
    if (!S_ISREG(st.st_mode)) {
        snprintf(err, errsz, "%s: not a regular file", path);
        return KX_BAD_INPUT;
    }
    if (!mesh_ext(path, err, errsz)) return KX_BAD_INPUT;
    if (st.st_size > KX_MESH_FILE_MAX) {
        snprintf(err, errsz, "%s: too large (%lld bytes, at most %d)", path,
                 (long long)st.st_size, KX_MESH_FILE_MAX);
        return KX_BAD_INPUT;
    }
    return KX_OK;
}

int kx_mesh_file_read(const char *path, double scale, char **data, size_t *len,
                      char *err, size_t errsz)
{
    *data = NULL;
    int rc = file_check(path, scale, err, errsz);
    return rc != KX_OK ? rc : kx_file_read_all(path, KX_MESH_FILE_MAX, data, len, err, errsz);
}

int kx_mesh_load(const char *path, double scale, kx_mesh *out,
                 char *err, size_t errsz)
{
    memset(out, 0, sizeof *out);
    char *data;
    size_t len = 0;
    int rc = kx_mesh_file_read(path, scale, &data, &len, err, errsz);
    if (rc != KX_OK) return rc;
    rc = kx_mesh_load_buffer(data, len, path, scale, out, err, errsz);
    free(data);
    return rc;
}
