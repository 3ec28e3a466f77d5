#include "kx_session.h"
#include "kx_model_file.h"
#include "kx_script_check.h"
#include "kx_assets.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int kx_session_prepare(kx_session *s, char *err, size_t errsz)
{
    char msg[1024];
    if (kx_script_load_gait(&s->script, kx_assets_dir(), &s->curve, msg, sizeof msg) != 0) {
        if (s->script.where_gait[0])
            snprintf(err, errsz, "%s: gait: %s", s->script.where_gait, msg);
        else
            snprintf(err, errsz, "%s: gait: %s", s->script.path, msg);
        return -1;
    }
    if (kx_script_load_thigh(&s->script, kx_assets_dir(), err, errsz) != 0) return -1;
    if (kx_assets_build_model(NULL, &s->spec, &s->script.patient, &s->model,
                                 msg, sizeof msg) != 0) {
        /* the script's patient (e.g. a size whose linkage interferes with
        ** itself): said at the script's patient: mapping */
        if (s->script.ptq.where[0])
            snprintf(err, errsz, "%s: patient: %s", s->script.ptq.where, msg);
        else
            snprintf(err, errsz, "%s", msg);
        return -1;
    }
    s->have_model = 1;
    if (kx_script_check(&s->script, &s->model, &s->curve, err, errsz) != 0) return -1;
    if (kx_motion_build(&s->script, &s->curve, &s->motion, msg, sizeof msg) != 0) {
        size_t n = strlen(s->script.path);
        if (n && !strncmp(msg, s->script.path, n))   /* already "FILE:LINE:COL: ..." */
            snprintf(err, errsz, "%s", msg);
        else
            snprintf(err, errsz, "%s: %s", s->script.path, msg);
        return -1;
    }
    return 0;
}

int kx_session_begin(const char *path, const char *text, size_t len, const char *name,
                     kx_session *s, char *err, size_t errsz)
{
    memset(s, 0, sizeof *s);
    char p[4096];
    snprintf(p, sizeof p, "%s/kneexo-model.yaml", kx_assets_dir());
    if (kx_model_file_load(p, &s->spec, err, errsz) != 0) return -1;
    int rc = path ? kx_script_load(path, &s->spec, &s->script, err, errsz)
           : text ? kx_script_load_buffer(text, len, name, &s->spec, &s->script, err, errsz)
                  : kx_script_paper(&s->spec, &s->script, err, errsz);
    if (rc != 0) return -1;
    s->have_script = 1;
    return 0;
}

int kx_session_validate(const char *path, int max_errors, kx_session *s, int *nerrors,
                        char *err, size_t errsz)
{
    memset(s, 0, sizeof *s);
    *nerrors = 1;
    char p[4096];
    snprintf(p, sizeof p, "%s/kneexo-model.yaml", kx_assets_dir());
    if (kx_model_file_load(p, &s->spec, err, errsz) != 0) return -1;
    if (kx_script_load_all(path, &s->spec, max_errors, nerrors, &s->script, err, errsz) != 0)
        return -1;
    s->have_script = 1;
    *nerrors = 1;
    if (kx_session_prepare(s, err, errsz) != 0) return -1;
    *nerrors = 0;
    return 0;
}

int kx_session_load(const char *path, kx_session *s, char *err, size_t errsz)
{
    if (kx_session_begin(path, NULL, 0, NULL, s, err, errsz) != 0) return -1;
    return kx_session_prepare(s, err, errsz);
}

void kx_session_free(kx_session *s)
{
    if (s->motion) kx_motion_free(s->motion);
    if (s->have_model) kx_model_free(&s->model);
    if (s->have_script) kx_script_free(&s->script);
    memset(s, 0, sizeof *s);
}
