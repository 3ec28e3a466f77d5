#define _GNU_SOURCE     /* memrchr */
#include "kx_log.h"
#include "kx_base.h"
#include "kx_path.h"

#include "kx_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#define BUFCAP (256 * 1024)

typedef struct outbuf {
    int fd;
    char path[KX_PATH_MAX];
    char *buf;
    size_t len;
    off_t disk;         /* bytes of whole rows in the file */
    int made;           /* the file was created by this log */
} outbuf;

struct kx_log {
    char dir[KX_PATH_MAX];
    outbuf samples, events;
    int json_written;   /* run.json exists */
};

/* "WHAT PATH: the system's reason"; returns KX_IO. */
static int fail(const char *what, const char *path, char *err, size_t errsz)
{
    return kx_fail_as(KX_IO, err, errsz, "%s %s: %s", what, path, strerror(errno));
}

/* Writes the buffered rows in one block.  A failure part-way (a full disk)
** cuts the file back to its last whole row: rows reach the file whole or
** not at all. */
static int ob_flush(outbuf *b, char *err, size_t errsz)
{
    if (b->len == 0) return KX_OK;
    size_t done = 0;
    if (kx_file_write_all_done(b->fd, b->buf, b->len, &done) != 0) {
        int e = errno;
        const char *nl = done ? memrchr(b->buf, '\n', done) : NULL;
        off_t keep = b->disk + (nl ? (off_t)(nl - b->buf) + 1 : 0);
        if (ftruncate(b->fd, keep) == 0 && lseek(b->fd, keep, SEEK_SET) == keep)
            b->disk = keep;
        errno = e;
        b->len = 0;
        return fail("writing", b->path, err, errsz);
    }
    b->disk += (off_t)b->len;
    b->len = 0;
    return KX_OK;
}

/* Appends one row (and its newline) to the buffer, whole. */
static int ob_append(outbuf *b, const char *s, size_t n, char *err,
                     size_t errsz)
{
    if (n + 1 > BUFCAP) {
        snprintf(err, errsz, "%s: a row of %zu bytes (at most %d)", b->path, n, BUFCAP - 1);
        return KX_INTERNAL;
    }
    int rc;
    if (b->len + n + 1 > BUFCAP && (rc = ob_flush(b, err, errsz)) != KX_OK) return rc;
    memcpy(b->buf + b->len, s, n);
    b->len += n;
    b->buf[b->len++] = '\n';
    return KX_OK;
}

static int ob_open(kx_log *l, outbuf *b, const char *name, const char *header,
                   char *err, size_t errsz)
{
    int rc = kx_path_fmt(b->path, sizeof b->path, err, errsz, "%s/%s", l->dir, name);
    if (rc != KX_OK) return rc;
    b->fd = open(b->path, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (b->fd < 0) return fail("creating", b->path, err, errsz);
    b->made = 1;
    b->buf = malloc(BUFCAP);
    if (!b->buf) return kx_fail_as(KX_INTERNAL, err, errsz, "out of memory");
    b->len = 0;
    b->disk = 0;
    if ((rc = ob_append(b, header, strlen(header), err, errsz)) != KX_OK) return rc;
    return ob_flush(b, err, errsz);
}

static void slug(const char *s, char *out, size_t outsz)
{
    size_t k = 0;
    for (; *s && k + 1 < outsz && k < 40; s++) {
        unsigned char c = (unsigned char)*s;
        if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
            (c >= '0' && c <= '9') || c == '-' || c == '_')
            out[k++] = (char)c;
        else if (k > 0 && out[k - 1] != '_')
            out[k++] = '_';
    }
    if (k == 0) { snprintf(out, outsz, "session"); return; }
    out[k] = 0;
}

static unsigned random_suffix(void)
{
    unsigned v = 0;
    int fd = open("/dev/urandom", O_RDONLY | O_CLOEXEC);
    if (fd >= 0) {
        if (read(fd, &v, sizeof v) != (ssize_t)sizeof v) v = 0;
        close(fd);
    }
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    v ^= (unsigned)ts.tv_nsec ^ ((unsigned)getpid() << 12);
    return v & 0xffffff;
}

int kx_log_open(const char *out_dir, const char *session, const char *sample_header,
                kx_log **out, char *dir, size_t dirsz, char *err, size_t errsz)
{
    *out = NULL;
    kx_log *l = calloc(1, sizeof *l);
    if (!l) return kx_fail_as(KX_INTERNAL, err, errsz, "out of memory");
    int rc;
    l->samples.fd = l->events.fd = -1;
    struct stat st;
    /* Two runs may create the output folder at the same moment: EEXIST from
    ** mkdir is fine as long as what exists is a directory. */
    if (stat(out_dir, &st) != 0) {
        if (errno != ENOENT || (mkdir(out_dir, 0755) != 0 && errno != EEXIST) ||
            stat(out_dir, &st) != 0) {
            free(l);
            return fail("creating the output folder", out_dir, err, errsz);
        }
    }
    if (!S_ISDIR(st.st_mode)) {
        free(l);
        return kx_fail_as(KX_IO, err, errsz, "output folder %s exists and is not a directory",
                          out_dir);
    }
    char name[64], stamp[32];
    slug(session ? session : "session", name, sizeof name);
    time_t now = time(NULL);
    struct tm tm;
    gmtime_r(&now, &tm);
    strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &tm);
    int made = 0;
    for (int attempt = 0; attempt < 100 && !made; attempt++) {
        if ((rc = kx_path_fmt(l->dir, sizeof l->dir, err, errsz, "%s/%s-%s-%06x", out_dir,
                              stamp, name, random_suffix())) != KX_OK) {
            free(l);
            return rc;
        }
        if (mkdir(l->dir, 0755) == 0) made = 1;
        else if (errno != EEXIST) {
            rc = fail("creating the run directory", l->dir, err, errsz);
            free(l);
            return rc;
        }
    }
    if (!made) {
        free(l);
        return kx_fail_as(KX_IO, err, errsz, "could not find a free run directory name in %s",
                          out_dir);
    }
    if ((rc = ob_open(l, &l->samples, "samples.csv", sample_header, err, errsz)) != KX_OK ||
        (rc = ob_open(l, &l->events, "events.csv", "t_s,kind,phase,detail", err, errsz)) !=
            KX_OK) {
        kx_log_discard(l);      /* a run that cannot open its files leaves no folder */
        return rc;
    }
    if ((rc = kx_path_fmt(dir, dirsz, err, errsz, "%s", l->dir)) != KX_OK) {
        kx_log_discard(l);
        return rc;
    }
    *out = l;
    return KX_OK;
}

int kx_log_check_out(const char *out_dir, char *err, size_t errsz)
{
    /* OUT/<stamp>-<session slug>-<hex>/run.json.tmp: the name is at most 64 */
    char probe[KX_PATH_MAX], e[64];
    if (kx_path_fmt(probe, sizeof probe, e, sizeof e, "%s/%064d/run.json.tmp", out_dir, 0) == 0)
        return KX_OK;
    size_t n = strlen(out_dir);
    snprintf(err, errsz, "output folder: path too long (%zu bytes; a run directory in it "
             "needs at most %d): %.80s...%s", n, KX_PATH_MAX - 1 - 78, out_dir,
             out_dir + (n > 60 ? n - 60 : 0));
    return KX_BAD_INPUT;
}

int kx_log_sample(kx_log *l, const char *row, char *err, size_t errsz)
{
    return ob_append(&l->samples, row, strlen(row), err, errsz);
}

void kx_log_csv_quote(const char *s, char *buf, size_t bufsz)
{
    size_t k = 0;
    if (bufsz < 3) { if (bufsz) buf[0] = 0; return; }
    buf[k++] = '"';
    for (; s && *s && k + 3 < bufsz; s++) {
        if (*s == '"') buf[k++] = '"';
        buf[k++] = (*s == '\n' || *s == '\r') ? ' ' : *s;
    }
    buf[k++] = '"';
    buf[k] = 0;
}

int kx_log_event(kx_log *l, double t, const char *kind, const char *phase,
                 const char *detail, char *err, size_t errsz)
{
    char qp[400], qd[700], row[1200];
    kx_log_csv_quote(phase ? phase : "", qp, sizeof qp);
    kx_log_csv_quote(detail ? detail : "", qd, sizeof qd);
    int n = snprintf(row, sizeof row, "%.4f,%s,%s,%s", t, kind, qp, qd);
    int rc = ob_append(&l->events, row, (size_t)n < sizeof row ? (size_t)n : sizeof row - 1,
                       err, errsz);
    if (rc != KX_OK) return rc;
    /* Events are rare and matter after a crash: write them at once, and the
    ** samples up to them. */
    if ((rc = ob_flush(&l->samples, err, errsz)) != KX_OK) return rc;
    return ob_flush(&l->events, err, errsz);
}

int kx_log_flush(kx_log *l, char *err, size_t errsz)
{
    int rc = ob_flush(&l->samples, err, errsz);
    if (rc != KX_OK) return rc;
    return ob_flush(&l->events, err, errsz);
}

int kx_log_write_json(kx_log *l, const char *text, char *err, size_t errsz)
{
    /* Through kx_file (a mkstemp temporary beside it, renamed).  The first
    ** run.json is renamed into place before its fsync: a process killed at
    ** any moment leaves run.json, never only a temporary.  Later ones
    ** replace a run.json that exists: fsync first, then rename. */
    char fin[KX_PATH_MAX];
    int rc = kx_path_fmt(fin, sizeof fin, err, errsz, "%s/run.json", l->dir);
    if (rc != KX_OK) return rc;
    int first = !l->json_written;
    kx_file_replace r;
    if (kx_file_replace_begin(&r, fin, err, errsz) != 0) {
        return KX_IO;
    }
    if (kx_file_replace_write(&r, text, strlen(text), err, errsz) != 0 ||
        kx_file_replace_write(&r, "\n", 1, err, errsz) != 0) {
        kx_file_replace_abort(&r);
        return KX_IO;
    }
    if (kx_file_replace_commit(&r, !first, err, errsz) != 0) {
        return KX_IO;
    }
    l->json_written = 1;
    if (first) {        /* now the data, and the directory's entries */
        int fd = open(fin, O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
        if (fd < 0 || fsync(fd) != 0) {
            rc = fail("syncing", fin, err, errsz);
            if (fd >= 0) close(fd);
            return rc;
        }
        close(fd);
        int dfd = open(l->dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        if (dfd >= 0) { fsync(dfd); close(dfd); }
    }
    return KX_OK;
}

void kx_log_discard(kx_log *l)
{
    if (!l) return;
    outbuf *bs[2] = { &l->samples, &l->events };
    for (int i = 0; i < 2; i++) {
        if (bs[i]->fd >= 0) close(bs[i]->fd);
        bs[i]->fd = -1;
        if (bs[i]->made) unlink(bs[i]->path);
        free(bs[i]->buf);
        bs[i]->buf = NULL;
    }
    char p[KX_PATH_MAX], e[64];
    if (kx_path_fmt(p, sizeof p, e, sizeof e, "%s/run.json", l->dir) == 0) unlink(p);
    rmdir(l->dir);
    free(l);
}

int kx_log_close(kx_log *l, char *err, size_t errsz)
{
    if (!l) return KX_OK;
    int rc = KX_OK, r1;
    outbuf *bs[2] = { &l->samples, &l->events };
    for (int i = 0; i < 2; i++) {
        outbuf *b = bs[i];
        if (b->fd >= 0) {
            if (b->buf && (r1 = ob_flush(b, err, errsz)) != KX_OK && rc == KX_OK) rc = r1;
            if (fsync(b->fd) != 0 && errno != EINVAL && rc == KX_OK)
                rc = fail("syncing", b->path, err, errsz);
            if (close(b->fd) != 0 && rc == KX_OK)
                rc = fail("closing", b->path, err, errsz);
        }
        free(b->buf);
    }
    free(l);
    return rc;
}

const char *kx_log_dir(const kx_log *l) { return l->dir; }
