/*
** kx_mesh_cache — element meshes through a cache of imported, checked
** meshes, so that a start does not pay for assimp's OBJ import.
**
** Every load reads the mesh file and hashes it (SHA-256 of the loader's
** version, the scale and the file's bytes: the key).  A cache hit (an
** entry under that key that passes its own checks) gives the mesh without
** assimp or kx_mesh_check; a miss imports the bytes that were hashed
** (kx_mesh_load_buffer) and stores the result.  No stale hit: any change
** of the file's content, its extension (the format), the scale, the loader
** or assimp's version changes the key.
**
** Where: $XDG_CACHE_HOME/kneexo (an absolute XDG_CACHE_HOME only, as the
** XDG spec says), else $HOME/.cache/kneexo; neither: no cache (every load
** imports).  Entries are written to a unique temporary file in the same
** folder and renamed into place, so study workers starting at the same
** moment never see a half-written entry.  An entry that is truncated or
** corrupted (size, magic, key, trailer checksum, index ranges) is ignored
** and rewritten.  The cache is an optimisation only: a folder that cannot
** be created or written costs the import, never a failure.
*/
#ifndef KX_MESH_CACHE_H
#define KX_MESH_CACHE_H

#include <stddef.h>
#include "kx_mesh.h"

/* Bumped whenever the import (kx_mesh_load_buffer) or the entry format
** changes what a load returns. */
#define KX_MESH_CACHE_VERSION "kx_mesh_load 1"

/* What the last kx_mesh_load_cached did (for tests and the benchmark). */
enum { KX_MESH_CACHE_OFF, KX_MESH_CACHE_HIT, KX_MESH_CACHE_MISS };

/*
** Same contract as kx_mesh_load (the same refusals, messages and enum
** kx_status; a cache that cannot be read or written is no failure); *how
** (may be NULL) gets KX_MESH_CACHE_HIT, _MISS (imported, stored if it
** could be) or _OFF (no cache folder).
*/
int kx_mesh_load_cached(const char *path, double scale, kx_mesh *out, int *how,
                        char *err, size_t errsz);

/* The cache folder into buf ("" when there is none).  Returns 0, or -1 if
** buf is too small or there is no folder. */
int kx_mesh_cache_dir(char *buf, size_t bufsz);

/* The entry file of a mesh file (named path, for its extension) with these
** bytes at a scale (for tests).  Returns 0, or -1 if there is no cache. */
int kx_mesh_cache_entry_path(const char *path, const void *data, size_t len,
                             double scale, char *buf, size_t bufsz);

#endif
