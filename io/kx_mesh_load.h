/*
** kx_mesh_load — reads an element mesh file (OBJ, STL, PLY, ... anything
** assimp reads) into a kx_mesh.
*/
#ifndef KX_MESH_LOAD_H
#define KX_MESH_LOAD_H

#include <stddef.h>
#include "kx_mesh.h"

/*
** Loads every mesh of the file, in its node transforms, triangulated, with
** vertices of equal position welded (so seams of normals or texture
** coordinates do not open the surface), coordinates multiplied by `scale`
** (1e-3 for a file in millimetres).  The result must pass kx_mesh_check.
** Refuses a missing file, a directory, a file assimp cannot read ("PATH: not
** a mesh (assimp: ...)"), a file with no faces or with faces that are not
** triangles (points, lines), and a mesh that fails the check ("PATH: <why>").
** Returns KX_OK, or an enum kx_status with the reason in err (out is then
** empty): KX_BAD_INPUT for all of the above, KX_IO when reading fails,
** KX_INTERNAL out of memory or without assimp.  Free the mesh with
** kx_mesh_free.
*/
int kx_mesh_load(const char *path, double scale, kx_mesh *out,
                 char *err, size_t errsz);

/* Largest mesh file accepted, bytes. */
#define KX_MESH_FILE_MAX (256 * 1024 * 1024)

/*
** kx_mesh_load of a file's bytes already in memory (the same import, from
** memory: what kx_mesh_load does after reading the file).  path names the
** file in messages and gives the format by its extension (.obj, .stl).
*/
int kx_mesh_load_buffer(const void *data, size_t len, const char *path,
                        double scale, kx_mesh *out, char *err, size_t errsz);

/* A mesh file's bytes (kx_file_read_all, NUL-terminated; free them) after
** the refusals of kx_mesh_load's order (shared with kx_mesh_cache): a scale
** that is not positive, a missing file, a directory, anything but a regular
** file, an extension other than .obj/.stl, a file over KX_MESH_FILE_MAX
** bytes.  KX_OK, or an enum kx_status with "PATH: why" (*data NULL). */
int kx_mesh_file_read(const char *path, double scale, char **data, size_t *len,
                      char *err, size_t errsz);

#endif
