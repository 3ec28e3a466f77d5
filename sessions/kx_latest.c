#define _POSIX_C_SOURCE 200809L
#include "kx_latest.h"
#include "kx_path.h"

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
    char link[KX_PATH_MAX], tmp[KX_PATH_MAX];
    if (kx_path_fmt(link, sizeof link, err, errsz, "%s/%s", out_dir, KX_LATEST_NAME) != 0)
        return -1;
    struct stat st;
    if (lstat(link, &st) == 0 && !S_ISLNK(st.st_mode)) {
        snprintf(err, errsz, "%s exists and is not a symlink; left alone", link);
        return -1;
    }
    /* a unique temporary name: symlink() never replaces an existing file,
    ** so a name taken (or planted) is skipped, not followed */
    static unsigned counter;
    unsigned seed = (unsigned)getpid() * 2654435761u ^ (unsigned)time(NULL);
    for (int tries = 0; tries < 100; tries++) {
        unsigned r = seed ^ (++counter * 40503u) ^ (unsigned)tries * 7919u;
        if (kx_path_fmt(tmp, sizeof tmp, err, errsz, "%s/.%s.%ld.%08x", out_dir,
                        KX_LATEST_NAME, (long)getpid(), r) != 0)
            return -1;
        if (symlink(base, tmp) == 0) {
            if (rename(tmp, link) != 0) {
                int e = errno;
                unlink(tmp);
                snprintf(err, errsz, "%s: %s", link, strerror(e));
                return -1;
            }
            return 0;
        }
        if (errno != EEXIST) {
            snprintf(err, errsz, "%s: %s", tmp, strerror(errno));
            return -1;
        }
    }
    snprintf(err, errsz, "%s: no free temporary name for the latest link", out_dir);
    return -1;
}
