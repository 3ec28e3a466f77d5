/*
** kx_override — `--set KEY=VALUE` on a session script, applied to the YAML
** document before the script parser sees it, so every value is checked
** exactly as if it had been written in the script.
**
** KEY is a path into the document: mapping keys joined with '.', sequence
** items as [i] (0-based), e.g. patient.mass_kg, phases[1].speed_kmh,
** device.max_force_N.  VALUE is YAML (a plain scalar, "quoted", [a, b],
** {k: v}).  A missing key is added (mappings on the way are created); the
** parser then refuses keys it does not know.  A sequence index must exist.
** Setting one of a pair of exclusive keys of a phase removes the other
** (speed_kmh <-> cycle_s, cycles <-> duration_s).
**
** The result is the effective script text (libyaml's emitter; the file's
** own text when there are no overrides) and a map from the effective
** text's locations back to the file's (or to the `--set` that wrote them),
** with which kx_override_remap rewrites a parser message so that it names
** the file's FILE:LINE:COL or "--set KEY=VALUE".
*/
#ifndef KX_OVERRIDE_H
#define KX_OVERRIDE_H

#include <stddef.h>

#define KX_OVERRIDE_MAX 256          /* --set options on one command */
#define KX_OVERRIDE_PATH_MAX 256     /* bytes in a key path */
#define KX_OVERRIDE_VALUE_MAX 4096   /* bytes in a value */

typedef struct kx_override {
    char path[KX_OVERRIDE_PATH_MAX];
    char value[KX_OVERRIDE_VALUE_MAX];
} kx_override;

typedef struct kx_override_map kx_override_map;

/* "KEY=VALUE" into *o: the path's syntax checked.  0, or -1 with
** "--set ARG: message". */
int kx_override_parse(const char *arg, kx_override *o, char *err, size_t errsz);

/* Applies n overrides to text (len bytes; name: the file name its messages
** use).  On success *out (malloc'd, NUL-terminated, *outlen bytes) is the
** effective script and *map (may be NULL if not wanted) the location map.
** Returns 0, or -1 with the message ("--set K=V: ..." or the file's YAML
** error). */
int kx_override_apply(const char *text, size_t len, const char *name,
                      const kx_override *ov, int n, char **out, size_t *outlen,
                      kx_override_map **map, char *err, size_t errsz);

/* Rewrites every "NAME:LINE:COL" of the effective text in msg into the
** file's location or "--set K=V" (in place, truncating to msgsz). */
void kx_override_remap(const kx_override_map *map, char *msg, size_t msgsz);

void kx_override_map_free(kx_override_map *map);

/* A session script's bytes (a regular file of at most KX_YAML_MAX_BYTES),
** malloc'd and NUL-terminated into *buf: kx_read_regular_st (kx_path.h)
** with its status, KX_OK or the failure's with "PATH: reason". */
int kx_override_read_file(const char *path, char **buf, size_t *len,
                          char *err, size_t errsz);

#endif
