#define _POSIX_C_SOURCE 200809L
#include "kx_path.h"
#include "kx_base.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int kx_path_fmt(char *buf, size_t bufsz, char *err, size_t errsz, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(buf, bufsz, fmt, ap);
    va_end(ap);
    if (n >= 0 && (size_t)n < bufsz) return 0;
    if (n < 0) {
        snprintf(err, errsz, "cannot build a path: %s", strerror(errno));
        if (bufsz) buf[0] = 0;
        return KX_INTERNAL;
    }
    /* The whole path, to name it (buf holds only its start). */
    char *full = malloc((size_t)n + 1);
    if (full) {
        va_start(ap, fmt);
        vsnprintf(full, (size_t)n + 1, fmt, ap);
        va_end(ap);
        snprintf(err, errsz, "path too long (%d bytes, at most %zu): %.80s...%s", n,
                 bufsz - 1, full, full + (n > 60 ? n - 60 : 0));
        free(full);
    } else {
        snprintf(err, errsz, "path too long (%d bytes, at most %zu): %.80s...", n,
                 bufsz - 1, buf);
    }
    if (bufsz) buf[0] = 0;
    return KX_BAD_INPUT;
}

/* What failing to open a file for reading is: the system's trouble (I/O),
** or the name given (no such file, no permission, a loop: bad input). */
static int open_status(int e)
{
    int sys = e == EIO || e == EMFILE || e == ENFILE || e == ENOMEM || e == EINTR;
    return sys ? KX_IO : KX_BAD_INPUT;
}

/* kx_open_regular with its status: *fd the descriptor, or -1. */
static int open_regular(const char *path, const char *what, struct stat *st, int *fdp,
                        char *err, size_t errsz)
{
    *fdp = -1;
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) {
        int e = errno;
        snprintf(err, errsz, "%s: cannot open: %s", path, strerror(e));
        return open_status(e);
    }
    if (fstat(fd, st) != 0) {
        snprintf(err, errsz, "%s: cannot stat: %s", path, strerror(errno));
        close(fd);
        return KX_IO;
    }
    if (!S_ISREG(st->st_mode)) {
        const char *is = S_ISDIR(st->st_mode) ? "is a directory" : S_ISFIFO(st->st_mode)
                         ? "is a FIFO" : "not a regular file";
        if (what)
            snprintf(err, errsz, "%s: %s, expected %s (a regular file)", path, is, what);
        else if (S_ISDIR(st->st_mode) || S_ISFIFO(st->st_mode))
            snprintf(err, errsz, "%s: %s, not a regular file", path, is);
        else
            snprintf(err, errsz, "%s: not a regular file", path);
        close(fd);
        return KX_BAD_INPUT;
    }
    int fl = fcntl(fd, F_GETFL);
    if (fl < 0 || fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) != 0) {
        snprintf(err, errsz, "%s: %s", path, strerror(errno));
        close(fd);
        return KX_IO;
    }
    *fdp = fd;
    return KX_OK;
}

int kx_open_regular(const char *path, const char *what, struct stat *st, char *err,
                    size_t errsz)
{
    int fd;
    (void)open_regular(path, what, st, &fd, err, errsz);
    return fd;
}

int kx_read_regular_st(const char *path, const char *what, size_t max, char **out,
                       size_t *len, char *err, size_t errsz)
{
    struct stat st;
    int fd, rc = open_regular(path, what, &st, &fd, err, errsz);
    *out = NULL;
    if (rc != KX_OK) return rc;
    if ((unsigned long long)st.st_size > max) {
        snprintf(err, errsz, "%s: file too large (%lld bytes, at most %zu)", path,
                 (long long)st.st_size, max);
        close(fd);
        return KX_BAD_INPUT;
    }
    size_t cap = (size_t)st.st_size + 1, n = 0;
    char *buf = malloc(cap);
    if (!buf) {
        snprintf(err, errsz, "%s: out of memory", path);
        close(fd);
        return KX_INTERNAL;
    }
    for (;;) {
        if (n + 1 >= cap) {     /* grew since fstat */
            if (cap > max) {        /* max bytes read: the end, or too large */
                char c;
                ssize_t r1;
                while ((r1 = read(fd, &c, 1)) < 0 && errno == EINTR) {}
                if (r1 == 0) break;
                snprintf(err, errsz, "%s: file too large (over %zu bytes)", path, max);
                free(buf);
                close(fd);
                return KX_BAD_INPUT;
            }
            size_t nc = cap * 2 > max + 1 ? max + 1 : cap * 2;
            char *nb = realloc(buf, nc);
            if (!nb) {
                free(buf);
                close(fd);
                snprintf(err, errsz, "%s: out of memory", path);
                return KX_INTERNAL;
            }
            buf = nb;
            cap = nc;
        }
        ssize_t r = read(fd, buf + n, cap - 1 - n);
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) {
            snprintf(err, errsz, "%s: read error: %s", path, strerror(errno));
            free(buf);
            close(fd);
            return KX_IO;
        }
        if (r == 0) break;
        n += (size_t)r;
    }
    close(fd);
    buf[n] = 0;
    if (len) *len = n;
    *out = buf;
    return KX_OK;
}


char *kx_read_regular(const char *path, const char *what, size_t max, size_t *len,
                      char *err, size_t errsz)
{
    char *buf;
    (void)kx_read_regular_st(path, what, max, &buf, len, err, errsz);
    return buf;
}
