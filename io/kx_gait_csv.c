/*
** kx_gait_csv — gait curves from CSV files (see kx_gait_csv.h).
*/
#define _POSIX_C_SOURCE 200809L
#include "kx_gait_csv.h"
#include "kx_base.h"
#include "kx_path.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* kx_base.h's one formatter: a refusal of the file's name or content. */
#define fail(...) kx_fail_as(KX_BAD_INPUT, __VA_ARGS__)

typedef struct reader {
    FILE *f;
    const char *path;
    int line;                       /* number of the line last read */
    int st;                         /* read_line's failure: enum kx_status */
} reader;

/*
** Reads one line into buf (KX_GAIT_CSV_MAX_LINE + 1 bytes), without its
** "\n" or "\r\n", and a UTF-8 byte-order mark on line 1.  Returns 1 for a
** line, 0 at end of file, -1 with a message and r->st (too long, binary:
** KX_BAD_INPUT; a read error: KX_IO).
*/
#define BAD_LINE(...) (r->st = KX_BAD_INPUT, kx_fail(__VA_ARGS__))
#define IO_LINE(...) (r->st = KX_IO, kx_fail(__VA_ARGS__))
static int read_line(reader *r, char *buf, char *err, size_t errsz)
{
    size_t n = 0;
    int ch;
    r->line++;
    while ((ch = getc(r->f)) != EOF && ch != '\n') {
        if (ch == '\r') {
            int next = getc(r->f);
            if (next == '\n' || next == EOF)
                break;
            return BAD_LINE(err, errsz, "%s:%d: carriage return inside a line at column %zu "
                        "(not a CSV text file?)", r->path, r->line, n + 1);
        }
        if (ch == 0 || ch == 0x7f || (ch < 0x20 && ch != '\t'))
            return BAD_LINE(err, errsz, "%s:%d: binary data (byte 0x%02x at column %zu), "
                        "not a CSV text file", r->path, r->line, (unsigned)ch, n + 1);
        if (n >= KX_GAIT_CSV_MAX_LINE)
            return BAD_LINE(err, errsz, "%s:%d: line longer than %d bytes", r->path, r->line,
                        KX_GAIT_CSV_MAX_LINE);
        buf[n++] = (char)ch;
    }
    if (ferror(r->f))
        return IO_LINE(err, errsz, "%s:%d: read error: %s", r->path, r->line, strerror(errno));
    if (ch == EOF && n == 0)
        return 0;
    buf[n] = '\0';
    if (r->line == 1 && n >= 3 && memcmp(buf, "\xEF\xBB\xBF", 3) == 0)
        memmove(buf, buf + 3, n - 2);
    return 1;
}

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    size_t n = strlen(s);
    while (n && (s[n - 1] == ' ' || s[n - 1] == '\t'))
        s[--n] = '\0';
    return s;
}

/* Splits s at commas in place; the fields trimmed.  Returns the count, or
   maxf + 1 when there are more than maxf. */
static int split(char *s, char **field, int maxf)
{
    int n = 0;
    for (;;) {
        char *comma = strchr(s, ',');
        if (n == maxf)
            return maxf + 1;
        if (comma)
            *comma = '\0';
        field[n++] = trim(s);
        if (!comma)
            return n;
        s = comma + 1;
    }
}

static int is_blank_or_comment(const char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    return *s == '\0' || *s == '#';
}

static int parse_number(const char *s, double *out)
{
    char *end;
    if (!*s)
        return -1;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

/* A file's text in a message: at most 24 bytes, anything but printable
** ASCII as \xHH, "..." if cut. */
static const char *excerpt(const char *s, char *out, size_t outsz)
{
    size_t k = 0;
    int i = 0;
    for (; s[i] && i < 24 && k + 5 < outsz; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c >= 0x20 && c < 0x7f && c != '\\') out[k++] = (char)c;
        else k += (size_t)snprintf(out + k, outsz - k, "\\x%02x", c);
    }
    if (s[i] && k + 4 < outsz) { memcpy(out + k, "...", 3); k += 3; }
    out[k] = 0;
    return out;
}

/* A header field that looks like a column name (a CSV header of a gait
** file), as opposed to a line of some other file. */
static int name_like(const char *s)
{
    size_t n = strlen(s);
    return n > 0 && n <= 40 && kx_chars_ok(s, "_-. %()");
}

/* The rows, kept with their line numbers for messages. */
typedef struct samples {
    int n;
    double pct[KX_GAIT_MAX_KNOTS], deg[KX_GAIT_MAX_KNOTS];
    int line[KX_GAIT_MAX_KNOTS];
} samples;

static int read_samples(reader *r, const char *column, samples *sm,
                        char *err, size_t errsz)
{
    char buf[KX_GAIT_CSV_MAX_LINE + 1];
    char *field[KX_GAIT_CSV_MAX_COLS];
    int rc, ncol = 0, header_line = 0, ipct = -1, ival = -1;

    /* header: the first line that is neither blank nor a comment */
    while ((rc = read_line(r, buf, err, errsz)) == 1 && is_blank_or_comment(buf))
        ;
    if (rc < 0)
        return r->st;
    if (rc == 0)
        return fail(err, errsz, "%s: empty file (no header row%s)", r->path,
                    r->line > 1 ? ", only comments or blank lines" : "");
    header_line = r->line;
    ncol = split(buf, field, KX_GAIT_CSV_MAX_COLS);
    if (ncol > KX_GAIT_CSV_MAX_COLS)
        return fail(err, errsz, "%s:%d: header has more than %d columns", r->path,
                    header_line, KX_GAIT_CSV_MAX_COLS);
    for (int i = 0; i < ncol; i++) {
        for (int j = 0; j < i; j++)
            if (strcmp(field[i], field[j]) == 0 &&
                (strcmp(field[i], "cycle_pct") == 0 || strcmp(field[i], column) == 0))
                return fail(err, errsz, "%s:%d: column '%s' appears twice in the header "
                            "(columns %d and %d)", r->path, header_line, field[i], j + 1, i + 1);
        if (strcmp(field[i], "cycle_pct") == 0)
            ipct = i;
        if (strcmp(field[i], column) == 0)
            ival = i;
    }
    if (ipct < 0 || ival < 0) {
        /* Never a line of an arbitrary file in a message: its fields are
        ** listed only when they look like a header's column names. */
        int header_like = 1;
        for (int i = 0; i < ncol; i++) if (!name_like(field[i])) header_like = 0;
        if (!header_like)
            return fail(err, errsz, "%s:%d: not a gait CSV: the first line is not a header "
                        "with columns 'cycle_pct' and '%s'", r->path, header_line, column);
        char list[512];
        size_t len = 0;
        list[0] = '\0';
        for (int i = 0; i < ncol && len < sizeof list; i++) {
            int k = snprintf(list + len, sizeof list - len, "%s%s", i ? ", " : "", field[i]);
            if (k < 0)
                break;
            len += (size_t)k;
        }
        return fail(err, errsz, "%s:%d: no column '%s' in the header (columns: %s)",
                    r->path, header_line, ipct < 0 ? "cycle_pct" : column, list);
    }

    sm->n = 0;
    while ((rc = read_line(r, buf, err, errsz)) == 1) {
        if (is_blank_or_comment(buf))
            continue;
        int nf = split(buf, field, KX_GAIT_CSV_MAX_COLS);
        if (nf > KX_GAIT_CSV_MAX_COLS)
            return fail(err, errsz, "%s:%d: too many fields (more than %d), the header "
                        "(line %d) has %d columns", r->path, r->line, KX_GAIT_CSV_MAX_COLS,
                        header_line, ncol);
        if (nf != ncol)
            return fail(err, errsz, "%s:%d: too %s fields (%d), the header (line %d) has "
                        "%d columns", r->path, r->line, nf > ncol ? "many" : "few", nf,
                        header_line, ncol);
        if (sm->n == KX_GAIT_MAX_KNOTS)
            return fail(err, errsz, "%s:%d: more than %d samples", r->path, r->line,
                        KX_GAIT_MAX_KNOTS);
        double p, v;
        char ex[128];
        if (parse_number(field[ipct], &p) < 0)
            return fail(err, errsz, "%s:%d: column 'cycle_pct': '%s' is not a finite number",
                        r->path, r->line, excerpt(field[ipct], ex, sizeof ex));
        if (parse_number(field[ival], &v) < 0)
            return fail(err, errsz, "%s:%d: column '%s': '%s' is not a finite number",
                        r->path, r->line, column, excerpt(field[ival], ex, sizeof ex));
        if (p < 0.0 || p > 100.0)
            return fail(err, errsz, "%s:%d: column 'cycle_pct': %g outside [0, 100]",
                        r->path, r->line, p);
        if (sm->n && !(p > sm->pct[sm->n - 1]))
            return fail(err, errsz, "%s:%d: column 'cycle_pct': %g is not greater than %g "
                        "on line %d (must increase strictly)", r->path, r->line, p,
                        sm->pct[sm->n - 1], sm->line[sm->n - 1]);
        if (v < KX_GAIT_DEG_MIN || v > KX_GAIT_DEG_MAX)
            return fail(err, errsz, "%s:%d: column '%s': %g degrees outside [%g, %g]",
                        r->path, r->line, column, v, KX_GAIT_DEG_MIN, KX_GAIT_DEG_MAX);
        sm->pct[sm->n] = p;
        sm->deg[sm->n] = v;
        sm->line[sm->n] = r->line;
        sm->n++;
    }
    if (rc < 0)
        return r->st;
    if (sm->n == 0)
        return fail(err, errsz, "%s: no data rows after the header (line %d)",
                    r->path, header_line);
    if (sm->n < KX_GAIT_MIN_SAMPLES)
        return fail(err, errsz, "%s: only %d samples (lines %d..%d), at least %d needed",
                    r->path, sm->n, sm->line[0], sm->line[sm->n - 1],
                    KX_GAIT_MIN_SAMPLES);
    if (sm->pct[0] > KX_GAIT_FIRST_PCT_MAX)
        return fail(err, errsz, "%s:%d: the first sample is at %g %%, the cycle must be "
                    "covered from %g %% or earlier", r->path, sm->line[0], sm->pct[0],
                    KX_GAIT_FIRST_PCT_MAX);
    if (sm->pct[sm->n - 1] < KX_GAIT_LAST_PCT_MIN)
        return fail(err, errsz, "%s:%d: the last sample is at %g %%, the cycle must be "
                    "covered to %g %% or later", r->path, sm->line[sm->n - 1],
                    sm->pct[sm->n - 1], KX_GAIT_LAST_PCT_MIN);
    return 0;
}

int kx_gait_csv_load(const char *path, const char *column,
                     kx_gait_curve *out, char *err, size_t errsz)
{
    return kx_gait_csv_load_kind(path, column, KX_GAIT_FOURIER, 0, out, err, errsz);
}

int kx_gait_csv_load_kind(const char *path, const char *column, int kind,
                          int harmonics, kx_gait_curve *out, char *err, size_t errsz)
{
    struct stat st;
    if (kind != KX_GAIT_SPLINE && kind != KX_GAIT_FOURIER)
        return fail(err, errsz, "%s: unknown gait curve kind %d", path ? path : "gait CSV",
                    kind);
    if (!path || !*path)
        return fail(err, errsz, "gait CSV: no file name given");
    if (!column || !*column)
        column = KX_GAIT_CSV_DEFAULT_COLUMN;
    char why[512];
    int fd = kx_open_regular(path, "a gait CSV file", &st, why, sizeof why);
    if (fd < 0)
        return fail(err, errsz, "%s", why);
    reader r = { fdopen(fd, "rb"), path, 0, KX_OK };
    if (!r.f) {
        int e = errno;
        close(fd);
        return kx_fail_as(KX_IO, err, errsz, "%s: cannot open: %s", path, strerror(e));
    }
    samples *sm = malloc(sizeof *sm);
    if (!sm) {
        fclose(r.f);
        return kx_fail_as(KX_INTERNAL, err, errsz, "%s: out of memory", path);
    }
    int rc = read_samples(&r, column, sm, err, errsz);
    fclose(r.f);
    if (rc == 0) {
        char why[512];
        rc = kind == KX_GAIT_SPLINE
           ? kx_gait_build(sm->pct, sm->deg, sm->n, out, why, sizeof why)
           : kx_gait_build_fourier(sm->pct, sm->deg, sm->n, harmonics, out, why, sizeof why);
        if (rc != 0)
            rc = fail(err, errsz, "%s: column '%s': %s", path, column, why);
    }
    free(sm);
    return rc;
}

typedef struct builtin {
    const char *name, *file, *column;
} builtin;

static const builtin builtins[] = {
    { "cgm23", "gait/cgm23_spontaneous_sagittal.csv", "knee_mean_deg" },
    { "schwartz2008_veryslow", "gait/schwartz2008_knee_by_speed.csv", "knee_veryslow_deg" },
    { "schwartz2008_slow", "gait/schwartz2008_knee_by_speed.csv", "knee_slow_deg" },
    { "schwartz2008_free", "gait/schwartz2008_knee_by_speed.csv", "knee_free_deg" },
    { "schwartz2008_fast", "gait/schwartz2008_knee_by_speed.csv", "knee_fast_deg" },
    { "schwartz2008_veryfast", "gait/schwartz2008_knee_by_speed.csv", "knee_veryfast_deg" },
};
#define NBUILTIN ((int)(sizeof builtins / sizeof builtins[0]))

const char *kx_gait_builtin_names(void)
{
    return "cgm23, schwartz2008_veryslow, schwartz2008_slow, schwartz2008_free, "
           "schwartz2008_fast, schwartz2008_veryfast";
}

int kx_gait_builtin(const char *asset_dir, const char *name,
                    kx_gait_curve *out, char *err, size_t errsz)
{
    return kx_gait_builtin_kind(asset_dir, name, KX_GAIT_FOURIER, KX_GAIT_FOURIER_HARMONICS,
                                out, err, errsz);
}

int kx_gait_builtin_kind(const char *asset_dir, const char *name, int kind,
                         int harmonics, kx_gait_curve *out, char *err, size_t errsz)
{
    if (!name || !*name)
        name = KX_GAIT_DEFAULT_BUILTIN;
    for (int i = 0; i < NBUILTIN; i++) {
        if (strcmp(name, builtins[i].name) != 0)
            continue;
        if (!asset_dir || !*asset_dir)
            return fail(err, errsz, "gait curve '%s': no asset directory given", name);
        char path[4096];
        int k = snprintf(path, sizeof path, "%s/%s", asset_dir, builtins[i].file);
        if (k < 0 || (size_t)k >= sizeof path)
            return fail(err, errsz, "gait curve '%s': asset path too long", name);
        return kx_gait_csv_load_kind(path, builtins[i].column, kind, harmonics, out,
                                     err, errsz);
    }
    return fail(err, errsz, "unknown gait curve '%s' (valid: %s)", name,
                kx_gait_builtin_names());
}
