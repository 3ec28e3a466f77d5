#define _XOPEN_SOURCE 700     /* realpath */
#include "kx_session.h"
#include "kx_sha256.h"

#include <cjson/cJSON.h>
#include "kx_model_file.h"
#include "kx_script_check.h"
#include "kx_assets.h"
#include "kx_path.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The assets' model file into s->spec; KX_OK or its loader's status. */
static int load_model_file(kx_session *s, char *err, size_t errsz)
{
    char p[KX_PATH_MAX];
    int rc = kx_path_fmt(p, sizeof p, err, errsz, "%s/kneexo-model.yaml", kx_assets_dir());
    return rc != KX_OK ? rc : kx_model_file_load(p, &s->spec, err, errsz);
}

int kx_session_prepare(kx_session *s, char *err, size_t errsz)
{
    char msg[1024];
    int gst = kx_script_load_gait(&s->script, kx_assets_dir(), &s->curve, msg, sizeof msg);
    if (gst != KX_OK) {
        if (s->script.where_gait[0])
            snprintf(err, errsz, "%s: gait: %s", s->script.where_gait, msg);
        else
            snprintf(err, errsz, "%s: gait: %s", s->script.path, msg);
        return gst;
    }
    s->gait_file[0] = s->gait_sha256[0] = 0;
    if (s->script.gait_is_file) {
        /* the curve's identity for run.json: absolute path and SHA-256 */
        size_t n;
        char *bytes;
        int st = kx_read_regular_st(s->script.gait, "a gait CSV file", 1u << 26, &bytes, &n,
                                    msg, sizeof msg);
        if (st != KX_OK) {
            snprintf(err, errsz, "%s: gait: %s", s->script.where_gait, msg);
            return st;
        }
        kx_sha256_hex(bytes, n, s->gait_sha256);
        free(bytes);
        if (!realpath(s->script.gait, s->gait_file))
            snprintf(s->gait_file, sizeof s->gait_file, "%s", s->script.gait);
    }
    if (kx_script_load_thigh(&s->script.ptq, s->script.gait, s->script.gait_is_file,
                             kx_assets_dir(), err, errsz) != 0) return KX_BAD_INPUT;
    if (kx_assets_build_design(NULL, &s->spec, &s->script.design, &s->script.patient,
                               &s->script.limits, &s->model, &s->design_rep,
                               msg, sizeof msg) != 0) {
        /* the script's design (kx_design: said at its design: mapping) or
        ** patient (e.g. a size whose linkage interferes with itself: said at
        ** the script's patient: mapping) */
        if (s->script.where_design[0] && !strncmp(msg, "design", 6))
            snprintf(err, errsz, "%s: %s", s->script.where_design, msg);
        else if (s->script.ptq.where[0])
            snprintf(err, errsz, "%s: patient: %s", s->script.ptq.where, msg);
        else
            snprintf(err, errsz, "%s", msg);
        return KX_BAD_INPUT;
    }
    s->have_model = 1;
    kx_model_set_drive(&s->model, &s->spec.drive[s->script.drive]);
    if (kx_script_check(&s->script, &s->model, &s->curve, err, errsz) != 0) return KX_BAD_INPUT;
    if (kx_motion_build(&s->script, &s->curve, &s->motion, msg, sizeof msg) != 0) {
        size_t n = strlen(s->script.path);
        if (n && !strncmp(msg, s->script.path, n))   /* already "FILE:LINE:COL: ..." */
            snprintf(err, errsz, "%s", msg);
        else
            snprintf(err, errsz, "%s: %s", s->script.path, msg);
        return KX_BAD_INPUT;
    }
    return KX_OK;
}

int kx_session_begin(const char *path, const char *text, size_t len, const char *name,
                     kx_session *s, char *err, size_t errsz)
{
    memset(s, 0, sizeof *s);
    int rc = load_model_file(s, err, errsz);
    if (rc != KX_OK) return rc;
    rc = path ? kx_script_load(path, &s->spec, &s->script, err, errsz)
       : text ? kx_script_load_buffer(text, len, name, &s->spec, &s->script, err, errsz)
              : kx_script_paper(&s->spec, &s->script, err, errsz);
    if (rc != KX_OK) return rc;
    s->have_script = 1;
    return KX_OK;
}

int kx_session_begin_text(const char *path, const char *text, size_t len,
                          kx_session *s, char *err, size_t errsz)
{
    /* the text (never the paper's script: NULL text is an empty one) */
    return kx_session_begin(NULL, text ? text : "", text ? len : 0, path, s, err, errsz);
}

int kx_session_validate(const char *path, int max_errors, kx_session *s, int *nerrors,
                        char *err, size_t errsz)
{
    memset(s, 0, sizeof *s);
    *nerrors = 1;
    int rc = load_model_file(s, err, errsz);
    if (rc != KX_OK) return rc;
    if ((rc = kx_script_load_all(path, &s->spec, max_errors, nerrors, &s->script, err, errsz)) !=
        KX_OK)
        return rc;
    s->have_script = 1;
    *nerrors = 1;
    if ((rc = kx_session_prepare(s, err, errsz)) != KX_OK) return rc;
    *nerrors = 0;
    return KX_OK;
}

int kx_session_load(const char *path, kx_session *s, char *err, size_t errsz)
{
    int rc = kx_session_begin(path, NULL, 0, NULL, s, err, errsz);
    return rc != KX_OK ? rc : kx_session_prepare(s, err, errsz);
}

/* run.json's gait object, or NULL */
static const cJSON *json_gait(const cJSON *root)
{
    const cJSON *g = cJSON_GetObjectItemCaseSensitive(root, "gait");
    return cJSON_IsObject(g) ? g : NULL;
}

static const char *jstr(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    return cJSON_IsString(v) ? v->valuestring : NULL;
}

int kx_session_begin_replay(const char *json_text, const char *text, const char *name,
                            kx_session *s, char *err, size_t errsz)
{
    memset(s, 0, sizeof *s);
    char base[KX_PATH_MAX] = "";
    cJSON *root = cJSON_Parse(json_text);
    const cJSON *g = json_gait(root);
    const char *b = g ? jstr(g, "base_dir") : NULL;
    if (b) {
        if (kx_path_fmt(base, sizeof base, err, errsz, "%s", b) != 0) {
            cJSON_Delete(root);
            return KX_BAD_INPUT;
        }
    } else {
        /* a run.json from before the gait record: the script's folder */
        const char *sp = jstr(cJSON_GetObjectItemCaseSensitive(root, "script"), "path");
        const char *slash = sp ? strrchr(sp, '/') : NULL;
        if (slash && (size_t)(slash - sp) < sizeof base)
            snprintf(base, sizeof base, "%.*s", (int)(slash - sp), sp);
    }
    cJSON_Delete(root);
    int rc = load_model_file(s, err, errsz);
    if (rc != KX_OK) return rc;
    if ((rc = kx_script_load_text(text, strlen(text), name, base, &s->spec, &s->script, err,
                                  errsz)) != KX_OK)
        return rc;
    s->have_script = 1;
    return KX_OK;
}

int kx_session_check_gait(const kx_session *s, const char *json_text, const char *where,
                          char *err, size_t errsz)
{
    if (!s->script.gait_is_file) return 0;
    cJSON *root = cJSON_Parse(json_text);
    const cJSON *g = json_gait(root);
    const char *file = g ? jstr(g, "file") : NULL, *sha = g ? jstr(g, "sha256") : NULL;
    int rc = 0;
    if (!file || !sha) {
        snprintf(err, errsz, "%s: the run recorded no gait curve file and SHA-256: cannot "
                 "tell whether %s is the run's curve", where, s->gait_file);
        rc = -1;
    } else if (strcmp(file, s->gait_file) != 0) {
        snprintf(err, errsz, "%s: the gait curve resolves to %s, the run used %s", where,
                 s->gait_file, file);
        rc = -1;
    } else if (strcmp(sha, s->gait_sha256) != 0) {
        snprintf(err, errsz, "%s: the gait curve %s changed since the run (SHA-256 %.12s..., "
                 "the run's %.12s...)", where, file, s->gait_sha256, sha);
        rc = -1;
    }
    cJSON_Delete(root);
    return rc;
}

void kx_session_free(kx_session *s)
{
    if (s->motion) kx_motion_free(s->motion);
    if (s->have_model) kx_model_free(&s->model);
    if (s->have_script) kx_script_free(&s->script);
    free(s->file_text);
    for (int i = 0; i < s->nsets; i++) free(s->sets[i]);
    free(s->sets);
    memset(s, 0, sizeof *s);
}
