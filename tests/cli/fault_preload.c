/*
** Fault injection for the CLI tests (tests/cli/faults.sh compiles it with
** cc -shared and runs kneexo under LD_PRELOAD).  Environment:
**   KX_FAULT_KILL_FSYNC=1      the first fsync(2) kills the process (SIGKILL)
**   KX_FAULT_FULL=SUFFIX:N     writes to a file whose path ends in SUFFIX get
**                              N bytes in all, then a short write and ENOSPC
**                              (a full disk, cut in the middle of a row)
**   KX_FAULT_OPEN=SUFFIX       creating a file whose path ends in SUFFIX
**                              fails with EACCES
*/
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <unistd.h>

static int ends_with(const char *s, const char *suf)
{
    size_t a = strlen(s), b = strlen(suf);
    return b > 0 && a >= b && strcmp(s + a - b, suf) == 0;
}

int fsync(int fd)
{
    static int (*real)(int);
    if (!real) real = (int (*)(int))dlsym(RTLD_NEXT, "fsync");
    if (getenv("KX_FAULT_KILL_FSYNC")) kill(getpid(), SIGKILL);
    return real(fd);
}

static long long written;

ssize_t write(int fd, const void *buf, size_t n)
{
    static ssize_t (*real)(int, const void *, size_t);
    if (!real) real = (ssize_t (*)(int, const void *, size_t))dlsym(RTLD_NEXT, "write");
    const char *spec = getenv("KX_FAULT_FULL");
    if (spec && fd > 2) {
        char suf[256], link[64], path[4096];
        const char *colon = strrchr(spec, ':');
        if (colon && (size_t)(colon - spec) < sizeof suf) {
            memcpy(suf, spec, (size_t)(colon - spec));
            suf[colon - spec] = 0;
            long long cap = atoll(colon + 1);
            snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
            ssize_t k = readlink(link, path, sizeof path - 1);
            if (k > 0) {
                path[k] = 0;
                if (ends_with(path, suf)) {
                    if (written >= cap) { errno = ENOSPC; return -1; }
                    size_t take = (long long)n > cap - written ? (size_t)(cap - written) : n;
                    ssize_t w = real(fd, buf, take);
                    if (w > 0) written += w;
                    return w;
                }
            }
        }
    }
    return real(fd, buf, n);
}

static int refuse(const char *path, int flags)
{
    const char *suf = getenv("KX_FAULT_OPEN");
    return suf && (flags & O_CREAT) && path && ends_with(path, suf);
}

int open(const char *path, int flags, ...)
{
    static int (*real)(const char *, int, ...);
    if (!real) real = (int (*)(const char *, int, ...))dlsym(RTLD_NEXT, "open");
    mode_t mode = 0;
    if (flags & O_CREAT) { va_list ap; va_start(ap, flags); mode = va_arg(ap, mode_t); va_end(ap); }
    if (refuse(path, flags)) { errno = EACCES; return -1; }
    return real(path, flags, mode);
}

int open64(const char *path, int flags, ...)
{
    static int (*real)(const char *, int, ...);
    if (!real) real = (int (*)(const char *, int, ...))dlsym(RTLD_NEXT, "open64");
    mode_t mode = 0;
    if (flags & O_CREAT) { va_list ap; va_start(ap, flags); mode = va_arg(ap, mode_t); va_end(ap); }
    if (refuse(path, flags)) { errno = EACCES; return -1; }
    return real(path, flags, mode);
}
