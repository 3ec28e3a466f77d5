#define _POSIX_C_SOURCE 200809L
#include "kx_latest.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include <sys/stat.h>

int kx_latest_is_link(const char *entry_name)
{
    return !strcmp(entry_name, KX_LATEST_NAME);
}

int kx_latest_update(const char *out_dir, const char *run_dir, char *err, size_t errsz)
{
    const char *base = strrchr(run_dir, '/');
    base = base ? base + 1 : run_dir;
    if (!*base) {
        snprintf(err, errsz, "%s: no run directory name", run_dir);
        return -1;
    }
    char link[4096], tmp[4096];
    int n = snprintf(link, sizeof link, "%s/%s", out_dir, KX_LATEST_NAME);
    if (n < 0 || (size_t)n >= sizeof link) {
        snprintf(err, errsz, "%.200s/%s: path too long", out_dir, KX_LATEST_NAME);
        return -1;
    }
    struct stat st;
    if (lstat(link, &st) == 0 && !S_ISLNK(st.st_mode)) {
        snprintf(err, errsz, "%.3000s exists and is not a symlink; left alone", link);
        return -1;
    }
    /* a unique temporary name: symlink() never replaces an existing file,
    ** so a name taken (or planted) is skipped, not followed */
    static unsigned counter;
    unsigned seed = (unsigned)getpid() * 2654435761u ^ (unsigned)time(NULL);
    for (int tries = 0; tries < 100; tries++) {
        unsigned r = seed ^ (++counter * 40503u) ^ (unsigned)tries * 7919u;
        n = snprintf(tmp, sizeof tmp, "%s/.%s.%ld.%08x", out_dir, KX_LATEST_NAME,
                     (long)getpid(), r);
        if (n < 0 || (size_t)n >= sizeof tmp) {
            snprintf(err, errsz, "%.200s: path too long for the latest link", out_dir);
            return -1;
        }
        if (symlink(base, tmp) == 0) {
            if (rename(tmp, link) != 0) {
                int e = errno;
                unlink(tmp);
                snprintf(err, errsz, "%.3000s: %s", link, strerror(e));
                return -1;
            }
            return 0;
        }
        if (errno != EEXIST) {
            snprintf(err, errsz, "%.3000s: %s", tmp, strerror(errno));
            return -1;
        }
    }
    snprintf(err, errsz, "%.200s: no free temporary name for the latest link", out_dir);
    return -1;
}
