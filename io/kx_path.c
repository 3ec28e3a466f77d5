#define _POSIX_C_SOURCE 200809L
#include "kx_path.h"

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
        return -1;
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
    return -1;
}

int kx_open_regular(const char *path, const char *what, struct stat *st, char *err,
                    size_t errsz)
{
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) {
        (void)what;
        snprintf(err, errsz, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    if (fstat(fd, st) != 0) {
        snprintf(err, errsz, "%s: cannot stat: %s", path, strerror(errno));
        close(fd);
        return -1;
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
        return -1;
    }
    int fl = fcntl(fd, F_GETFL);
    if (fl < 0 || fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) != 0) {
        snprintf(err, errsz, "%s: %s", path, strerror(errno));
        close(fd);
        return -1;
    }
    return fd;
}

char *kx_read_regular(const char *path, const char *what, size_t max, size_t *len,
                      char *err, size_t errsz)
{
    struct stat st;
    int fd = kx_open_regular(path, what, &st, err, errsz);
    if (fd < 0) return NULL;
    if ((unsigned long long)st.st_size > max) {
        snprintf(err, errsz, "%s: file too large (%lld bytes, at most %zu)", path,
                 (long long)st.st_size, max);
        close(fd);
        return NULL;
    }
    size_t cap = (size_t)st.st_size + 1, n = 0;
    char *buf = malloc(cap);
    if (!buf) {
        snprintf(err, errsz, "%s: out of memory", path);
        close(fd);
        return NULL;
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
                return NULL;
            }
            size_t nc = cap * 2 > max + 1 ? max + 1 : cap * 2;
            char *nb = realloc(buf, nc);
            if (!nb) { free(buf); close(fd); snprintf(err, errsz, "%s: out of memory", path); return NULL; }
            buf = nb;
            cap = nc;
        }
        ssize_t r = read(fd, buf + n, cap - 1 - n);
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) {
            snprintf(err, errsz, "%s: read error: %s", path, strerror(errno));
            free(buf);
            close(fd);
            return NULL;
        }
        if (r == 0) break;
        n += (size_t)r;
    }
    close(fd);
    buf[n] = 0;
    if (len) *len = n;
    return buf;
}
