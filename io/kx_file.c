#define _GNU_SOURCE                /* mkostemp */
#include "kx_file.h"
#include "kx_path.h"
#include "kx_base.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int kx_file_write_all_done(int fd, const void *p, size_t n, size_t *done)
{
    const char *c = p;
    size_t k = 0;
    int rc = 0;
    while (k < n) {
        ssize_t w = write(fd, c + k, n - k);
        if (w < 0) {
            if (errno == EINTR) continue;
            rc = -1;
            break;
        }
        if (w == 0) { errno = EIO; rc = -1; break; }
        k += (size_t)w;
    }
    if (done) *done = k;
    return rc;
}

int kx_file_write_all(int fd, const void *p, size_t n)
{
    return kx_file_write_all_done(fd, p, n, NULL);
}

static void release(kx_file_replace *r)
{
    free(r->path);
    free(r->tmp);
    r->path = r->tmp = NULL;
    r->fd = -1;
    r->f = NULL;
}

mode_t kx_file_new_mode(void)
{
    mode_t m = umask(022);
    umask(m);
    return 0666 & ~m;
}

int kx_file_replace_begin(kx_file_replace *r, const char *path, char *err, size_t errsz)
{
    r->path = r->tmp = NULL;
    r->fd = -1;
    r->f = NULL;
    if (!path || !*path) {
        snprintf(err, errsz, "no file name");
        errno = EINVAL;
        return KX_IO;
    }
    struct stat st;
    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
        snprintf(err, errsz, "%s: exists and is not a regular file", path);
        errno = EEXIST;
        return KX_IO;
    }
    const char *slash = strrchr(path, '/');
    size_t dirlen = slash ? (size_t)(slash - path) + 1 : 0;   /* with the '/' */
    const char *base = slash ? slash + 1 : path;
    if (!*base) {
        snprintf(err, errsz, "%s: names a folder, not a file", path);
        errno = EISDIR;
        return KX_IO;
    }
    size_t n = dirlen + 1 + strlen(base) + 8;                  /* "." + ".XXXXXX" + NUL */
    r->path = strdup(path);
    r->tmp = malloc(n);
    if (!r->path || !r->tmp) {
        release(r);
        snprintf(err, errsz, "%s: out of memory", path);
        errno = ENOMEM;
        return KX_INTERNAL;
    }
    memcpy(r->tmp, path, dirlen);
    snprintf(r->tmp + dirlen, n - dirlen, ".%s.XXXXXX", base);
    int fd = mkostemp(r->tmp, O_CLOEXEC);
    if (fd < 0) {
        int e = errno;
        snprintf(err, errsz, "%s: cannot create a temporary beside it: %s", path, strerror(e));
        release(r);
        errno = e;
        return KX_IO;
    }
    if (fchmod(fd, kx_file_new_mode()) != 0) {
        int e = errno;
        close(fd);
        unlink(r->tmp);
        snprintf(err, errsz, "%s: cannot set the mode of its temporary: %s", path, strerror(e));
        release(r);
        errno = e;
        return KX_IO;
    }
    r->fd = fd;
    return 0;
}

FILE *kx_file_replace_stream(kx_file_replace *r, char *err, size_t errsz)
{
    if (r->f) return r->f;
    r->f = fdopen(r->fd, "wb");
    if (!r->f) {
        snprintf(err, errsz, "%s: %s", r->path, strerror(errno));
        return NULL;
    }
    r->fd = -1;
    return r->f;
}

int kx_file_replace_write(kx_file_replace *r, const void *p, size_t n, char *err, size_t errsz)
{
    int bad = r->f ? fwrite(p, 1, n, r->f) != n : kx_file_write_all(r->fd, p, n) != 0;
    if (bad) {
        snprintf(err, errsz, "writing %s: %s", r->path, strerror(errno));
        return KX_IO;
    }
    return 0;
}

void kx_file_replace_abort(kx_file_replace *r)
{
    if (!r->tmp) { release(r); return; }
    int e = errno;
    if (r->f) fclose(r->f);
    else if (r->fd >= 0) close(r->fd);
    unlink(r->tmp);
    release(r);
    errno = e;
}

int kx_file_replace_commit(kx_file_replace *r, int sync, char *err, size_t errsz)
{
    const char *what = "writing";
    int bad = 0;
    if (r->f) {
        bad = fflush(r->f) != 0 || ferror(r->f);
        if (!bad && sync && fsync(fileno(r->f)) != 0) bad = 1;
        int e = errno;
        if (fclose(r->f) != 0 && !bad) { bad = 1; e = errno; }
        errno = e;
        r->f = NULL;
    } else {
        if (sync && fsync(r->fd) != 0) bad = 1;
        int e = errno;
        if (close(r->fd) != 0 && !bad) { bad = 1; e = errno; }
        errno = e;
    }
    r->fd = -1;
    if (!bad && rename(r->tmp, r->path) != 0) { bad = 1; what = "renaming into place"; }
    if (bad) {
        int e = errno;
        snprintf(err, errsz, "%s %s: %s", what, r->path, strerror(e));
        unlink(r->tmp);
        release(r);
        errno = e;
        return KX_IO;
    }
    release(r);
    return KX_OK;
}

int kx_file_write_atomic(const char *path, const void *data, size_t len, int sync,
                         char *err, size_t errsz)
{
    kx_file_replace r;
    int rc = kx_file_replace_begin(&r, path, err, errsz);
    if (rc != KX_OK) return rc;
    if ((rc = kx_file_replace_write(&r, data, len, err, errsz)) != KX_OK) {
        kx_file_replace_abort(&r);
        return rc;
    }
    return kx_file_replace_commit(&r, sync, err, errsz);
}

int kx_file_read_all(const char *path, size_t max, char **out, size_t *len,
                     char *err, size_t errsz)
{
    return kx_read_regular_st(path, NULL, max, out, len, err, errsz);
}
