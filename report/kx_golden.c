/*
** kx_golden — golden logs (tests/golden/NAME/): written from a run directory
** (kx_golden_write), recognised before anything is written there
** (kx_golden_target_check).  What a golden holds is described in
** kx_compare.h, which compares a run with one.
*/
#include "kx_golden.h"
#include "kx_file.h"
#include "kx_path.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define READ_MAX ((size_t)1 << 31)   /* a run directory's file, bytes */

const char *const kx_golden_result_keys[KX_GOLDEN_NRESULT] = {
    "status", "safety_stop", "simulated_s", "steps", "mlcp_fallbacks", "warnings", "summary"
};

cJSON *kx_run_json_parse(const kx_run_data *d, char *err, size_t errsz)
{
    if (!d->json_text) {
        snprintf(err, errsz, "%s/run.json: missing or unreadable", d->dir);
        return NULL;
    }
    const char *end = NULL;
    cJSON *root = cJSON_ParseWithOpts(d->json_text, &end, 1);
    if (!root || !cJSON_IsObject(root)) {
        long line = 1;
        const char *stop = end ? end : d->json_text;
        if (!root) {
            for (const char *p = d->json_text; p < stop && *p; p++)
                if (*p == '\n') line++;
        }
        snprintf(err, errsz, "%s/run.json:%ld: not valid JSON%s", d->dir, line,
                 root ? " (not an object)" : "");
        cJSON_Delete(root);
        return NULL;
    }
    return root;
}


/* Writes text to dir/name through a temporary file and a rename: a
** kx_status (KX_IO when the disk or the folder refuses). */
static int put_file(const char *dir, const char *name, const char *text, size_t len,
                    char *err, size_t errsz)
{
    char fin[KX_PATH_MAX];
    if (kx_path_fmt(fin, sizeof fin, err, errsz, "%s/%s", dir, name) != 0) return KX_BAD_INPUT;
    return kx_file_write_atomic(fin, text, len, 0, err, errsz);
}

static int write_samples(const char *run_dir, const char *gdir, int every,
                         char *err, size_t errsz)
{
    char path[KX_PATH_MAX], *buf;
    size_t len;
    if (kx_path_fmt(path, sizeof path, err, errsz, "%s/samples.csv", run_dir) != 0)
        return KX_BAD_INPUT;
    int st = kx_file_read_all(path, READ_MAX, &buf, &len, err, errsz);
    if (st != KX_OK) return st;
    char *out = malloc(len + 2);
    if (!out) { free(buf); snprintf(err, errsz, "out of memory"); return KX_INTERNAL; }
    size_t o = 0;
    long row = -1;                        /* -1: the header */
    const char *last = NULL;
    size_t last_len = 0;
    int last_kept = 0;
    for (char *p = buf; *p;) {
        char *nl = strchr(p, '\n');
        size_t n = nl ? (size_t)(nl - p) : strlen(p);
        int blank = n == 0 || (n == 1 && p[0] == '\r');
        if (!blank) {
            int keep = row < 0 || row % every == 0;
            if (keep) { memcpy(out + o, p, n); o += n; out[o++] = '\n'; }
            if (row >= 0) { last = p; last_len = n; last_kept = keep; }
            row++;
        }
        p += n + (nl ? 1 : 0);
    }
    if (last && !last_kept) { memcpy(out + o, last, last_len); o += last_len; out[o++] = '\n'; }
    int rc = put_file(gdir, "samples.csv", out, o, err, errsz);
    free(out);
    free(buf);
    return rc;
}

/* The names a golden folder holds: its three files, and the temporaries of
** an interrupted write of one of them (kx_file.h: ".NAME.XXXXXX"). */
static int golden_entry(const char *name)
{
    static const char *const files[] = { "samples.csv", "events.csv", "run.json" };
    for (size_t k = 0; k < 3; k++) {
        size_t n = strlen(files[k]);
        if (!strcmp(name, files[k])) return 1;
        if (name[0] == '.' && !strncmp(name + 1, files[k], n) && name[1 + n] == '.' &&
            strlen(name + 2 + n) == 6)
            return 1;
    }
    return 0;
}

/* The status of a failed look at or creation of a golden path: a path that
** leads nowhere (no parent, a file on the way, a name too long, a loop) is
** the caller's; a folder or disk that refuses (EACCES, EIO, ENOSPC…) is I/O. */
static int path_status(int e)
{
    return (e == EEXIST || e == ENOENT || e == ENOTDIR || e == ELOOP || e == ENAMETOOLONG)
               ? KX_BAD_INPUT : KX_IO;
}

int kx_golden_target_check(const char *gdir, char *err, size_t errsz)
{
    struct stat sb;
    if (stat(gdir, &sb) != 0) {
        if (errno == ENOENT) return KX_OK;                  /* a new golden folder */
        int e = errno;
        snprintf(err, errsz, "%s: %s", gdir, strerror(e));
        return path_status(e);
    }
    if (!S_ISDIR(sb.st_mode)) {
        snprintf(err, errsz, "%s: exists and is not a directory", gdir);
        return KX_BAD_INPUT;
    }
    DIR *dp = opendir(gdir);
    if (!dp) {
        int e = errno;
        snprintf(err, errsz, "reading %s: %s", gdir, strerror(e));
        return path_status(e);
    }
    int has_json = 0, other = 0;
    char stranger[256] = "";
    struct dirent *de;
    while ((de = readdir(dp))) {
        if (!strcmp(de->d_name, ".") || !strcmp(de->d_name, "..")) continue;
        if (!strcmp(de->d_name, "run.json")) has_json = 1;
        else if (!golden_entry(de->d_name) && !other++)
            snprintf(stranger, sizeof stranger, "%.200s", de->d_name);
    }
    closedir(dp);
    if (other) {
        snprintf(err, errsz, "%s is not a golden folder (it holds %s); refusing to write a "
                 "golden there: give a new folder or an existing golden", gdir, stranger);
        return KX_BAD_INPUT;
    }
    if (!has_json) return KX_OK;      /* empty, or only a golden's data files */
    char path[KX_PATH_MAX], *text;
    size_t len;
    if (kx_path_fmt(path, sizeof path, err, errsz, "%s/run.json", gdir) != 0)
        return KX_BAD_INPUT;
    int st = kx_file_read_all(path, READ_MAX, &text, &len, err, errsz);
    if (st != KX_OK) return st;
    cJSON *root = cJSON_ParseWithLength(text, len);
    free(text);
    const cJSON *g = root ? cJSON_GetObjectItemCaseSensitive(root, "golden") : NULL;
    int is_golden = cJSON_IsObject(g) &&
                    cJSON_IsNumber(cJSON_GetObjectItemCaseSensitive(g, "every"));
    cJSON_Delete(root);
    if (!is_golden) {
        snprintf(err, errsz, "%s is a run directory, not a golden folder (its run.json has "
                 "no \"golden\" record); refusing to overwrite it: give a new folder or "
                 "an existing golden", gdir);
        return KX_BAD_INPUT;
    }
    return KX_OK;
}

int kx_golden_write(const char *run_dir, const char *gdir, int every, char *err, size_t errsz)
{
    /* Never into a run directory or any folder that is not a golden
    ** (issue 10, item 1): checked before anything is read or written. */
    int tc = kx_golden_target_check(gdir, err, errsz);
    if (tc != KX_OK) return tc;
    if (every < 1) {
        snprintf(err, errsz, "every: expected >= 1, got %d", every);
        return KX_BAD_INPUT;
    }
    kx_run_data d;
    int rc = kx_runread_load(run_dir, &d, err, errsz);
    if (rc != KX_OK) return rc;
    cJSON *root = kx_run_json_parse(&d, err, errsz);
    if (!root) { kx_runread_free(&d); return KX_BAD_INPUT; }
    rc = KX_INTERNAL;                       /* out of memory unless said otherwise */
    char *text = NULL, *ev = NULL;
    cJSON *g = cJSON_CreateObject();
    if (!g) { snprintf(err, errsz, "out of memory"); goto out; }
    const cJSON *st = cJSON_GetObjectItemCaseSensitive(root, "status");
    if (!cJSON_IsString(st)) {
        snprintf(err, errsz, "%s/run.json: no \"status\"", run_dir);
        rc = KX_BAD_INPUT;
        goto out;
    }
    const cJSON *se = cJSON_GetObjectItemCaseSensitive(root, "session");
    if (cJSON_IsString(se)) cJSON_AddStringToObject(g, "session", se->valuestring);
    for (size_t k = 0; k < KX_GOLDEN_NRESULT; k++) {
        const cJSON *v = cJSON_GetObjectItemCaseSensitive(root, kx_golden_result_keys[k]);
        if (v) cJSON_AddItemToObject(g, kx_golden_result_keys[k], cJSON_Duplicate(v, 1));
    }
    cJSON *info = cJSON_AddObjectToObject(g, "golden");
    cJSON_AddNumberToObject(info, "every", every);
    cJSON_AddNumberToObject(info, "run_rows", (double)d.nrows);
    if (d.nrows >= 2)
        cJSON_AddNumberToObject(info, "run_sample_dt_s", d.col[0][1] - d.col[0][0]);
    text = cJSON_Print(g);
    if (!text) { snprintf(err, errsz, "out of memory"); goto out; }

    struct stat sb;
    if (mkdir(gdir, 0777) != 0 && !(errno == EEXIST && stat(gdir, &sb) == 0 && S_ISDIR(sb.st_mode))) {
        rc = path_status(errno);
        snprintf(err, errsz, "creating %s: %s", gdir,
                 errno == EEXIST ? "exists and is not a directory" : strerror(errno));
        goto out;
    }
    if ((rc = write_samples(run_dir, gdir, every, err, errsz)) != KX_OK) goto out;
    char path[KX_PATH_MAX];
    size_t len;
    if (kx_path_fmt(path, sizeof path, err, errsz, "%s/events.csv", run_dir) != 0) {
        rc = KX_BAD_INPUT;
        goto out;
    }
    if ((rc = kx_file_read_all(path, READ_MAX, &ev, &len, err, errsz)) != KX_OK) goto out;
    if ((rc = put_file(gdir, "events.csv", ev, len, err, errsz)) != KX_OK) goto out;
    rc = KX_INTERNAL;
    size_t tl = strlen(text);
    char *t2 = realloc(text, tl + 2);
    if (!t2) { snprintf(err, errsz, "out of memory"); goto out; }
    text = t2;
    text[tl] = '\n';
    text[tl + 1] = 0;
    if ((rc = put_file(gdir, "run.json", text, tl + 1, err, errsz)) != KX_OK) goto out;
    rc = KX_OK;
out:
    free(ev);
    free(text);
    cJSON_Delete(g);
    cJSON_Delete(root);
    kx_runread_free(&d);
    return rc;
}
