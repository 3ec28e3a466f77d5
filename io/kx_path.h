/*
** kx_path — paths built with a checked length, and files opened for
** reading without ever blocking.
**
** Every path kneexo builds goes through kx_path_fmt: a path that does not
** fit KX_PATH_MAX bytes (Linux's PATH_MAX, the longest path open(2) takes)
** is refused with a message naming it, never cut.  kx_open_regular opens
** with O_NONBLOCK (a FIFO's open would otherwise wait for a writer), checks
** with fstat and refuses anything but a regular file.
*/
#ifndef KX_PATH_H
#define KX_PATH_H

#include <stddef.h>
#include <sys/stat.h>

#define KX_PATH_MAX 4096
/* A message that names up to two paths in full. */
#define KX_MSG_MAX (2 * KX_PATH_MAX + 1024)

/* printf into buf (bufsz bytes).  Returns KX_OK, or KX_BAD_INPUT with "path
** too long (N bytes, at most M): <the start and the end of the path>" in err
** (KX_INTERNAL if printf fails). */
int kx_path_fmt(char *buf, size_t bufsz, char *err, size_t errsz, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));

/* Opens path read-only (O_CLOEXEC, not blocking on a FIFO) and refuses a
** directory or any other non-regular file.  what names the file's role in
** the message ("the session script"; NULL: none).  Returns the descriptor (blocking
** again) with *st filled, or -1 with "PATH: reason" in err. */
int kx_open_regular(const char *path, const char *what, struct stat *st, char *err,
                    size_t errsz);

/* The whole of a regular file (kx_open_regular), NUL-terminated, at most
** max bytes.  Returns the buffer (free it) with its length in *len, or NULL
** with "PATH: reason" in err. */
char *kx_read_regular(const char *path, const char *what, size_t max, size_t *len,
                      char *err, size_t errsz);
/* The same with its enum kx_status: KX_OK with *out (free it); KX_BAD_INPUT
** when the file named cannot be opened (no such file, no permission), is no
** regular file or is too large; KX_IO when the system fails (a read error,
** out of descriptors); KX_INTERNAL out of memory.  *out is NULL on failure. */
int kx_read_regular_st(const char *path, const char *what, size_t max, char **out,
                       size_t *len, char *err, size_t errsz);

#endif
