#include "kx_session_set.h"
#include "kx_base.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The phases' remembered locations name the file or the --set too. */
static void remap_script(kx_script *sc, const kx_override_map *m)
{
    kx_override_remap(m, sc->where_gait, sizeof sc->where_gait);
    for (int i = 0; i < sc->nphases; i++) {
        kx_override_remap(m, sc->phases[i].where, sizeof sc->phases[i].where);
        kx_override_remap(m, sc->phases[i].where_knee, sizeof sc->phases[i].where_knee);
    }
}

static int load_set(const char *path, const kx_override *ov, int n, int full, kx_session *s,
                    char *err, size_t errsz)
{
    if (n == 0 && full) return kx_session_load(path, s, err, errsz);
    if (n == 0) return kx_session_begin(path, NULL, 0, NULL, s, err, errsz);
    memset(s, 0, sizeof *s);
    char *file = NULL, *eff = NULL;
    size_t flen = 0, elen = 0;
    kx_override_map *map = NULL;
    int st = kx_override_read_file(path, &file, &flen, err, errsz);
    if (st != KX_OK) return st;
    if (kx_override_apply(file, flen, path, ov, n, &eff, &elen, &map, err, errsz) != 0) {
        free(file);
        return KX_BAD_INPUT;
    }
    int rc = kx_session_begin_text(path, eff, elen, s, err, errsz);
    free(eff);
    if (rc == 0) {
        remap_script(&s->script, map);
        if (full) rc = kx_session_prepare(s, err, errsz);
    }
    if (rc != 0) kx_override_remap(map, err, errsz);
    kx_override_map_free(map);
    s->file_text = file;
    s->file_len = flen;
    s->sets = calloc((size_t)n, sizeof *s->sets);
    if (!s->sets) {
        snprintf(err, errsz, "out of memory");
        return KX_INTERNAL;
    }
    s->nsets = n;
    for (int i = 0; i < n; i++) {
        size_t l = strlen(ov[i].path) + strlen(ov[i].value) + 2;
        s->sets[i] = malloc(l);
        if (!s->sets[i]) { snprintf(err, errsz, "out of memory"); return KX_INTERNAL; }
        snprintf(s->sets[i], l, "%s=%s", ov[i].path, ov[i].value);
    }
    return rc;
}

int kx_session_load_set(const char *path, const kx_override *ov, int n, kx_session *s,
                        char *err, size_t errsz)
{
    return load_set(path, ov, n, 1, s, err, errsz);
}

int kx_session_check_set(const char *path, const kx_override *ov, int n, kx_session *s,
                         char *err, size_t errsz)
{
    return load_set(path, ov, n, 0, s, err, errsz);
}
