#define _GNU_SOURCE     /* memrchr */
#include "kx_runread.h"
#include "kx_base.h"        /* enum kx_status */
#include "kx_keys.h"
#include "kx_design.h"
#include "kx_script.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* A file of the run directory, whole (io/kx_path.h: a regular file; 4 GB at most). */
/* The file, or NULL with *st (kx_read_regular_st's status: a missing file
** is bad input, a failing disk I/O) and the reason in err. */
static char *slurp(const char *path, size_t *len, int *st, char *err, size_t errsz)
{
    char *buf = NULL;
    *st = kx_read_regular_st(path, "a file of a run directory", (size_t)1 << 32, &buf, len,
                             err, errsz);
    return buf;
}

/* Every number read back from a run directory is range-checked here: a
** hand-edited log must not reach a cast or a loop count unbounded. */
#define T_MIN (-60.0)
#define T_MAX (KX_SCRIPT_MAX_SESSION_S + 3600.0)
#define VAL_MAX 1e12

/* 0 if column `name` may hold v; else the bounds into why. */
static int check_value(const char *name, double v, char *why, size_t whysz)
{
    if (!strcmp(name, "t_s")) {
        if (isfinite(v) && v >= T_MIN && v <= T_MAX) return 0;
        snprintf(why, whysz, "expected a time in [%g, %g] s", T_MIN, T_MAX);
        return -1;
    }
    if (!strcmp(name, "phase")) {
        if (isfinite(v) && v == floor(v) && v >= 0 && v < KX_SCRIPT_MAX_PHASES) return 0;
        snprintf(why, whysz, "expected a phase index in [0, %d]", KX_SCRIPT_MAX_PHASES - 1);
        return -1;
    }
    if (!strcmp(name, "state")) {
        if (v == 0 || v == 1 || v == 2) return 0;
        snprintf(why, whysz, "expected 0 (running), 1 (stopping) or 2 (held)");
        return -1;
    }
    if (isnan(v) || fabs(v) <= VAL_MAX) return 0;   /* "nan": a value not computed */
    snprintf(why, whysz, "expected nan or a number of magnitude at most %g", VAL_MAX);
    return -1;
}

/* Splits a CSV line in place on commas outside quotes; returns the count. */
static int split(char *line, char **f, int max)
{
    int n = 0;
    char *p = line;
    while (n < max) {
        if (*p == '"') {
            p++;
            f[n++] = p;
            char *w = p;
            while (*p) {
                if (*p == '"' && p[1] == '"') { *w++ = '"'; p += 2; }
                else if (*p == '"') { p++; break; }
                else *w++ = *p++;
            }
            char *end = w;
            while (*p && *p != ',') p++;
            *end = 0;
            if (*p == ',') { p++; continue; }
            break;
        }
        f[n++] = p;
        while (*p && *p != ',') p++;
        if (*p == ',') { *p++ = 0; continue; }
        break;
    }
    return n;
}

/* A run killed or out of disk space may end in a torn row (no line end):
** the row is dropped, with a note for the reader's caller.  nl is the
** number of line ends in buf. */
static void drop_torn(kx_run_data *d, const char *path, char *buf, size_t *len, long nl)
{
    if (*len == 0 || buf[*len - 1] == '\n') return;
    char *last = memrchr(buf, '\n', *len);
    size_t keep = last ? (size_t)(last - buf) + 1 : 0;
    if (keep == 0) return;      /* no whole line at all: the header's problem */
    size_t n = strlen(d->note);
    snprintf(d->note + n, sizeof d->note - n, "%s%s:%ld: the last row is torn "
             "(%zu bytes, no line end): dropped", n ? "; " : "", path, nl + 1, *len - keep);
    buf[keep] = 0;
    *len = keep;
}

/* A field as a number, like strtod and with the same result: plain
** decimals of at most 15 significant digits and 22 decimals ("-12.34567",
** what kneexo writes) are an exact integer divided by an exact power of
** ten, which IEEE division rounds correctly (Clinger's fast path); anything
** else (exponents, "nan", long digit strings) goes to strtod.  A 45-minute
** log has 12 million fields. */
static double field_num(const char *s, char **end)
{
    static const double p10[23] = {
        1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12,
        1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22 };
    const char *p = s;
    int neg = 0;
    if (*p == '-' || *p == '+') neg = *p++ == '-';
    unsigned long long m = 0;
    int digits = 0, frac = 0, any = 0;
    while (*p == '0') { p++; any = 1; }          /* leading zeros are not significant */
    while (*p >= '0' && *p <= '9') { m = m * 10 + (unsigned)(*p++ - '0'); digits++; any = 1; }
    if (*p == '.') {
        p++;
        if (digits == 0)
            while (*p == '0') { p++; frac++; any = 1; }
        while (*p >= '0' && *p <= '9') {
            m = m * 10 + (unsigned)(*p++ - '0');
            digits++;
            frac++;
            any = 1;
        }
    }
    if (!any || digits > 15 || frac > 22 || *p == 'e' || *p == 'E')
        return strtod(s, end);
    *end = (char *)p;
    double v = (double)m / p10[frac];
    return neg ? -v : v;
}

static int load_samples(kx_run_data *d, char *err, size_t errsz)
{
    char path[KX_PATH_MAX];
    if (kx_path_fmt(path, sizeof path, err, errsz, "%s/samples.csv", d->dir) != 0) return KX_BAD_INPUT;
    size_t len;
    int st;
    char *buf = slurp(path, &len, &st, err, errsz);
    if (!buf) return st;
    if (memchr(buf, 0, len)) {
        snprintf(err, errsz, "%s: binary data (a NUL byte)", path);
        free(buf);
        return KX_BAD_INPUT;
    }
    long lines = 0;
    for (size_t i = 0; i < len; i++) if (buf[i] == '\n') lines++;
    drop_torn(d, path, buf, &len, lines);
    char *save = NULL, *line = strtok_r(buf, "\n", &save);
    if (!line) {
        snprintf(err, errsz, "%s: empty", path);
        free(buf);
        return KX_BAD_INPUT;
    }
    char *f[KX_RUNREAD_MAX_COLS + 1];
    size_t ll = strlen(line);
    if (ll && line[ll - 1] == '\r') line[ll - 1] = 0;
    int nc = split(line, f, KX_RUNREAD_MAX_COLS + 1);
    if (nc > KX_RUNREAD_MAX_COLS || nc < 2 || strcmp(f[0], "t_s") != 0) {
        snprintf(err, errsz, "%s:1: not a kneexo samples header", path);
        free(buf);
        return KX_BAD_INPUT;
    }
    d->ncols = nc;
    for (int j = 0; j < nc; j++) {
        d->col_name[j] = strdup(f[j]);
        d->col[j] = malloc(sizeof(double) * (size_t)(lines + 1));
        if (!d->col_name[j] || !d->col[j]) {
            snprintf(err, errsz, "%s: out of memory", path);
            free(buf);
            return KX_INTERNAL;
        }
    }
    long row = 0, lineno = 1;
    while ((line = strtok_r(NULL, "\n", &save)) != NULL) {
        lineno++;
        ll = strlen(line);
        if (ll && line[ll - 1] == '\r') line[ll - 1] = 0;
        if (!*line) continue;
        int n = split(line, f, KX_RUNREAD_MAX_COLS + 1);
        if (n != nc) {
            snprintf(err, errsz, "%s:%ld: %d fields, the header has %d", path, lineno, n, nc);
            free(buf);
            return KX_BAD_INPUT;
        }
        for (int j = 0; j < nc; j++) {
            char *end;
            double v = field_num(f[j], &end);
            if (end == f[j] || *end) {
                snprintf(err, errsz, "%s:%ld: column %s: '%.30s' is not a number", path,
                         lineno, d->col_name[j], f[j]);
                free(buf);
                return KX_BAD_INPUT;
            }
            char why[128];
            if (check_value(d->col_name[j], v, why, sizeof why) != 0) {
                snprintf(err, errsz, "%s:%ld: column %s: %.30s: %s", path, lineno,
                         d->col_name[j], f[j], why);
                free(buf);
                return KX_BAD_INPUT;
            }
            d->col[j][row] = v;
        }
        if (row > 0 && !(d->col[0][row] > d->col[0][row - 1])) {
            snprintf(err, errsz, "%s:%ld: t_s does not increase", path, lineno);
            free(buf);
            return KX_BAD_INPUT;
        }
        row++;
    }
    d->nrows = row;
    free(buf);
    return KX_OK;
}

static int load_events(kx_run_data *d, char *err, size_t errsz)
{
    char path[KX_PATH_MAX];
    if (kx_path_fmt(path, sizeof path, err, errsz, "%s/events.csv", d->dir) != 0) return KX_BAD_INPUT;
    size_t len;
    int st;
    char *buf = slurp(path, &len, &st, err, errsz);
    if (!buf) return st;
    long lines = 1;
    for (size_t i = 0; i < len; i++) if (buf[i] == '\n') lines++;
    drop_torn(d, path, buf, &len, lines - 1);
    d->events = calloc((size_t)lines, sizeof *d->events);
    if (!d->events) { free(buf); snprintf(err, errsz, "out of memory"); return KX_INTERNAL; }
    char *save = NULL, *line = strtok_r(buf, "\n", &save);
    long lineno = 1;
    if (!line || strncmp(line, "t_s,kind,phase,detail", 21) != 0) {
        snprintf(err, errsz, "%s:1: not a kneexo events header", path);
        free(buf);
        return KX_BAD_INPUT;
    }
    while ((line = strtok_r(NULL, "\n", &save)) != NULL) {
        lineno++;
        char *f[5];
        int n = split(line, f, 5);
        if (n != 4) {
            snprintf(err, errsz, "%s:%ld: %d fields, expected 4", path, lineno, n);
            free(buf);
            return KX_BAD_INPUT;
        }
        kx_run_event *e = &d->events[d->nevents++];
        char *end, why[128];
        e->t = strtod(f[0], &end);
        if (end == f[0] || *end || check_value("t_s", e->t, why, sizeof why) != 0) {
            snprintf(err, errsz, "%s:%ld: t_s: '%.30s': %s", path, lineno, f[0],
                     end == f[0] || *end ? "not a number" : why);
            free(buf);
            return KX_BAD_INPUT;
        }
        snprintf(e->kind, sizeof e->kind, "%s", f[1]);
        snprintf(e->phase, sizeof e->phase, "%s", f[2]);
        snprintf(e->detail, sizeof e->detail, "%s", f[3]);
    }
    free(buf);
    return KX_OK;
}

/* A number of run.json in [lo, hi] (or absent: dflt); -1 with the key. */
static int jnum(const char *path, const cJSON *o, const char *where, const char *k,
                double lo, double hi, double *out, char *err, size_t errsz)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    if (!v) return 0;
    if (cJSON_IsNumber(v) && isfinite(v->valuedouble) && v->valuedouble >= lo &&
        v->valuedouble <= hi) {
        *out = v->valuedouble;
        return 0;
    }
    if (cJSON_IsNumber(v))
        snprintf(err, errsz, "%s: %s%s: %g is out of [%g, %g]", path, where, k,
                 v->valuedouble, lo, hi);
    else
        snprintf(err, errsz, "%s: %s%s: not a number", path, where, k);
    return -1;
}

static int load_json(kx_run_data *d, char *err, size_t errsz)
{
    char path[KX_PATH_MAX], e[256];
    if (kx_path_fmt(path, sizeof path, err, errsz, "%s/run.json", d->dir) != 0) return KX_BAD_INPUT;
    d->max_force = 2500;
    d->knee_min = -5;
    d->knee_max = 90;
    d->height = 1.70;
    d->mass = 72;
    int st;
    d->json_text = slurp(path, NULL, &st, e, sizeof e);
    if (!d->json_text) {
        /* optional (a run killed before writing it, an older run); a disk
        ** that fails reading it is not */
        if (st == KX_BAD_INPUT) return KX_OK;
        snprintf(err, errsz, "%s", e);
        return KX_IO;
    }
    cJSON *root = cJSON_Parse(d->json_text);
    if (!root) return KX_OK;
    int rc = KX_BAD_INPUT;
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(root, "status");
    if (cJSON_IsString(v)) snprintf(d->status, sizeof d->status, "%s", v->valuestring);
    v = cJSON_GetObjectItemCaseSensitive(root, "session");
    if (cJSON_IsString(v)) snprintf(d->session, sizeof d->session, "%s", v->valuestring);
    const cJSON *lim = cJSON_GetObjectItemCaseSensitive(root, "device_limits");
    if (jnum(path, lim, "device_limits.", "max_force_N", 1e-3, 1e6, &d->max_force,
             err, errsz) != 0)
        goto out;
    const cJSON *kr = cJSON_GetObjectItemCaseSensitive(lim, "knee_range_deg");
    if (kr) {
        const cJSON *a = cJSON_GetArrayItem(kr, 0), *b = cJSON_GetArrayItem(kr, 1);
        if (!cJSON_IsArray(kr) || cJSON_GetArraySize(kr) != 2 || !cJSON_IsNumber(a) ||
            !cJSON_IsNumber(b) || !(a->valuedouble >= -180 && a->valuedouble < b->valuedouble &&
                                    b->valuedouble <= 180)) {
            snprintf(err, errsz, "%s: device_limits.knee_range_deg: expected [LO, HI] with "
                     "-180 <= LO < HI <= 180", path);
            goto out;
        }
        d->knee_min = a->valuedouble;
        d->knee_max = b->valuedouble;
    }
    const cJSON *pat = cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(root, "model"), "patient");
    if (jnum(path, pat, "model.patient.", "height_m", 0.1, 5, &d->height, err, errsz) != 0 ||
        jnum(path, pat, "model.patient.", "mass_kg", 1, 1000, &d->mass, err, errsz) != 0)
        goto out;
    d->limb_load = cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(pat, "limb_load"));
    /* the design (kx_design), inside its keys' bounds */
    const cJSON *de = cJSON_GetObjectItemCaseSensitive(root, "design");
    for (int i = 0; de && i < KX_NDESIGN; i++) {
        double lo, hi;
        int fl;
        if (!cJSON_GetObjectItemCaseSensitive(de, kx_design_key[i])) continue;
        kx_keys_bounds(kx_keys_find("design", kx_design_key[i]), &lo, &hi, &fl);
        if (jnum(path, de, "design.", kx_design_key[i], lo, hi, &d->design_mm[i],
                 err, errsz) != 0)
            goto out;
        d->design_given |= 1u << i;
    }
    const cJSON *ph = cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(root, "script"), "phases");
    int n = cJSON_GetArraySize(ph);
    if (n > KX_SCRIPT_MAX_PHASES) {
        snprintf(err, errsz, "%s: script.phases: %d phases, at most %d", path, n,
                 KX_SCRIPT_MAX_PHASES);
        goto out;
    }
    if (n > 0) {
        d->phase_name = calloc((size_t)n, sizeof *d->phase_name);
        if (!d->phase_name) {
            snprintf(err, errsz, "%s: out of memory", path);
            rc = KX_INTERNAL;
            goto out;
        }
        d->nphases = n;
        int i = 0;
        const cJSON *p;
        cJSON_ArrayForEach(p, ph) {     /* in order: GetArrayItem(i) would be quadratic */
            if (i >= n) break;
            const cJSON *nm = cJSON_GetObjectItemCaseSensitive(p, "name");
            snprintf(d->phase_name[i++], 160, "%s", cJSON_IsString(nm) ? nm->valuestring : "");
        }
    }
    rc = KX_OK;
out:
    cJSON_Delete(root);
    return rc;
}

int kx_runread_load(const char *dir, kx_run_data *d, char *err, size_t errsz)
{
    memset(d, 0, sizeof *d);
    if (kx_path_fmt(d->dir, sizeof d->dir, err, errsz, "%s", dir) != 0) return KX_BAD_INPUT;
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        snprintf(err, errsz, "%s: not a run directory (%s)", dir,
                 errno ? strerror(errno) : "not a directory");
        return KX_BAD_INPUT;
    }
    int rc = load_samples(d, err, errsz);
    if (rc == KX_OK) rc = load_events(d, err, errsz);
    if (rc == KX_OK) rc = load_json(d, err, errsz);
    if (rc != KX_OK) kx_runread_free(d);
    return rc;
}

void kx_runread_free(kx_run_data *d)
{
    for (int j = 0; j < KX_RUNREAD_MAX_COLS; j++) {
        free(d->col_name[j]);
        free(d->col[j]);
    }
    free(d->events);
    free(d->json_text);
    free(d->phase_name);
    memset(d, 0, sizeof *d);
}

int kx_runread_col(const kx_run_data *d, const char *name)
{
    for (int j = 0; j < d->ncols; j++)
        if (!strcmp(d->col_name[j], name)) return j;
    return -1;
}

long kx_runread_row_at(const kx_run_data *d, double t)
{
    if (d->nrows == 0) return -1;
    long lo = 0, hi = d->nrows - 1;
    if (t <= d->col[0][0]) return 0;
    if (t >= d->col[0][hi]) return hi;
    while (hi - lo > 1) {
        long mid = (lo + hi) / 2;
        if (d->col[0][mid] <= t) lo = mid; else hi = mid;
    }
    return lo;
}

int kx_runread_output_check(const char *path, char *err, size_t errsz)
{
    static const char *const records[] = { "run.json", "samples.csv", "events.csv" };
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    int record = 0;
    for (size_t k = 0; k < sizeof records / sizeof records[0]; k++)
        if (!strcmp(base, records[k])) record = 1;
    if (!record) return 0;
    size_t dl = slash ? (size_t)(slash - path) : 0;
    char *json = malloc(dl + 16);
    if (!json) { snprintf(err, errsz, "out of memory"); return -1; }
    if (slash) memcpy(json, path, dl);
    snprintf(json + dl, 16, "%srun.json", slash ? "/" : "");
    struct stat st;
    int run = stat(json, &st) == 0;
    free(json);
    if (!run) return 0;
    snprintf(err, errsz, "%s: is one of a run's own records; refusing to overwrite it "
             "(write the output elsewhere)", path);
    return -1;
}
