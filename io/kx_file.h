/*
** kx_file: replacing a file atomically, and reading a whole file.
**
** The temporary-file rule (issue 10, item 2): every file kneexo writes in
** place of another goes through kx_file_replace_begin/commit/abort.  The
** temporary is created by mkstemp(3) (O_CREAT|O_EXCL, so never through a
** symlink or onto an existing file) in the target's own folder, with a name
** no other process can predict (".NAME.XXXXXX"), then renamed over the
** target; the target itself is replaced only when it is absent or a regular
** file (a device such as /dev/null or a folder is refused).  The new file
** gets mode 0666 less the umask, as fopen(3) would have given it.
**
** Every function that can fail returns an enum kx_status (kx_base.h) with
** its message in err: a write that cannot be done (the folder is missing or
** full, the target is a folder or a device) is KX_IO, out of memory
** KX_INTERNAL; reading: kx_read_regular_st's (kx_path.h).
*/
#ifndef KX_FILE_H
#define KX_FILE_H

#include <stddef.h>
#include <stdio.h>
#include <sys/types.h>

/* One replacement in progress: fill with kx_file_replace_begin, end with
** exactly one of commit or abort. */
typedef struct kx_file_replace {
    char *path;      /* the target (malloc'd copy) */
    char *tmp;       /* the temporary beside it (malloc'd) */
    int fd;          /* open for writing, or -1 once handed to the stream */
    FILE *f;         /* set by kx_file_replace_stream */
} kx_file_replace;

/* The mode fopen(3) would give a new file: 0666 less the process's umask
** (for a temporary made by mkstemp, 0600, that becomes a user's file). */
mode_t kx_file_new_mode(void);

/* Creates the temporary for path.  Returns KX_OK, or KX_IO (KX_INTERNAL: out
** of memory) with the reason in err (errno kept: EEXIST when path is not a
** regular file, else the system's). */
int kx_file_replace_begin(kx_file_replace *r, const char *path, char *err, size_t errsz);

/* The temporary as a stdio stream ("wb"); NULL with err filled on failure.
** After this call write through the stream only. */
FILE *kx_file_replace_stream(kx_file_replace *r, char *err, size_t errsz);

/* Writes n bytes to the temporary; KX_OK, or KX_IO with err. */
int kx_file_replace_write(kx_file_replace *r, const void *p, size_t n, char *err, size_t errsz);

/* Flushes (fsync when sync != 0), closes and renames the temporary over the
** target.  On failure the temporary is removed and the target is untouched.
** Either way r is released.  KX_OK, or KX_IO with err. */
int kx_file_replace_commit(kx_file_replace *r, int sync, char *err, size_t errsz);

/* Closes and removes the temporary; the target is untouched; r is released.
** Safe on a zeroed or already released r. */
void kx_file_replace_abort(kx_file_replace *r);

/* begin + write + commit in one call (their status). */
int kx_file_write_atomic(const char *path, const void *data, size_t len, int sync,
                         char *err, size_t errsz);

/*
** kx_read_regular (kx_path.h) in the status-and-out-parameter form: reads a
** whole regular file (opened with O_NONBLOCK, so a FIFO never blocks:
** anything but a regular file is refused) of at most max bytes into
** a new NUL-terminated buffer *out (caller frees), its length in *len (may be
** NULL).  Returns kx_read_regular_st's status (KX_OK; KX_BAD_INPUT, KX_IO or
** KX_INTERNAL with "PATH: reason" in err).
*/
int kx_file_read_all(const char *path, size_t max, char **out, size_t *len,
                     char *err, size_t errsz);

/* write(2) until all n bytes are out (EINTR retried); 0 or -1 with errno
** (a system call's convention: no message; callers make it KX_IO). */
int kx_file_write_all(int fd, const void *p, size_t n);
/* The same telling how many bytes reached the file (*done, also on failure:
** a full disk part-way). */
int kx_file_write_all_done(int fd, const void *p, size_t n, size_t *done);

#endif
