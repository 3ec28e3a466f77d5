#define _POSIX_C_SOURCE 200809L
#include "kx_runs.h"
#include "kx_latest.h"
#include "kx_path.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static int by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

int kx_runs_list(const char *runs_dir, kx_run_list *out, char *err, size_t errsz)
{
    memset(out, 0, sizeof *out);
    DIR *dd = opendir(runs_dir);
    if (!dd) {
        snprintf(err, errsz, "%s: %s", runs_dir, strerror(errno));
        return -1;
    }
    int cap = 0, rc = 0;
    struct dirent *de;
    while ((de = readdir(dd)) != NULL) {
        if (de->d_name[0] == '.' || kx_latest_is_link(de->d_name)) continue;
        char path[KX_PATH_MAX];
        struct stat sb;
        if (kx_path_fmt(path, sizeof path, err, errsz, "%s/%s/run.json", runs_dir,
                        de->d_name) != 0) {
            rc = -1;
            break;
        }
        if (stat(path, &sb) != 0) continue;       /* not a run directory */
        if (out->n == cap) {
            int nc = cap ? 2 * cap : 16;
            char **q = realloc(out->dir, sizeof *q * (size_t)nc);
            if (!q) {
                snprintf(err, errsz, "%s: out of memory", runs_dir);
                rc = -1;
                break;
            }
            out->dir = q;
            cap = nc;
        }
        size_t len = strlen(path) - strlen("/run.json");
        char *d = malloc(len + 1);
        if (!d) {
            snprintf(err, errsz, "%s: out of memory", runs_dir);
            rc = -1;
            break;
        }
        memcpy(d, path, len);
        d[len] = 0;
        out->dir[out->n++] = d;
    }
    closedir(dd);
    if (rc != 0) {
        kx_runs_free(out);
        return -1;
    }
    if (out->n > 1) qsort(out->dir, (size_t)out->n, sizeof *out->dir, by_name);
    return 0;
}

void kx_runs_free(kx_run_list *list)
{
    for (int i = 0; i < list->n; i++) free(list->dir[i]);
    free(list->dir);
    memset(list, 0, sizeof *list);
}
