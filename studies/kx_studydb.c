/*
** kx_studydb — the study folder and study.sqlite (see kx_studydb.h).
*/
#include "kx_studydb.h"
#include "kx_base.h"
#include "kx_runs.h"
#include "kx_path.h"
#include "kx_latest.h"
#include "kx_sha256.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>



/* Summary figures per phase (phases table), from run.json summary.phases[i]. */
static const char *const phase_fig[] = {
    "t_start_s", "t_end_s", "peak_force_N", "rms_force_N", "work_positive_J",
    "work_negative_J", "peak_power_W", "peak_b_force_N", "max_knee_tracking_error_deg",
    "max_loop_violation_mm", "validation_samples", NULL
};
static const char *const val_names[] = { "actuator_force", "b_fx", "b_fy", "i_x", "i_y", NULL };

struct kx_studydb {
    sqlite3 *db;
    int lockfd;
    char dir[2048];
    size_t nvariants;
};

/*
** A failed SQLite call as a kx_status, from its result code (not from the
** message): the disk, the file system or permissions are I/O; a file that
** is no study database (not SQLite, damaged, or another program's tables)
** is bad input; memory and misuse are internal.
*/
static int sql_status(int rc)
{
    switch (rc & 0xff) {
    case SQLITE_IOERR: case SQLITE_FULL: case SQLITE_CANTOPEN: case SQLITE_READONLY:
    case SQLITE_PERM: case SQLITE_BUSY: case SQLITE_LOCKED: case SQLITE_NOLFS:
    case SQLITE_PROTOCOL:
        return KX_IO;
    case SQLITE_NOMEM: case SQLITE_MISUSE: case SQLITE_INTERNAL: case SQLITE_ABORT:
        return KX_INTERNAL;
    default:            /* ERROR, CORRUPT, NOTADB, CONSTRAINT, MISMATCH, SCHEMA, ... */
        return KX_BAD_INPUT;
    }
}

/* Returns the failure's kx_status (never KX_OK), the message in err. */
static int sqlfail(const kx_studydb *d, const char *what, char *err, size_t errsz)
{
    snprintf(err, errsz, "%.2000s/study.sqlite: %s: %s", d->dir, what,
             d->db ? sqlite3_errmsg(d->db) : "?");
    return d->db ? sql_status(sqlite3_extended_errcode(d->db)) : KX_INTERNAL;
}

/* KX_OK, or the failure's kx_status with the message in err. */
static int exec(kx_studydb *d, const char *sql, char *err, size_t errsz)
{
    char *m = NULL;
    int rc = sqlite3_exec(d->db, sql, NULL, NULL, &m);
    if (rc != SQLITE_OK) {
        snprintf(err, errsz, "%.2000s/study.sqlite: %s", d->dir, m ? m : sqlite3_errstr(rc));
        sqlite3_free(m);
        return sql_status(rc);
    }
    return KX_OK;
}

void kx_studydb_variant_dir(const char *dir, size_t v, char *buf, size_t bufsz)
{
    snprintf(buf, bufsz, "%s/v%06zu", dir, v);
}

/* "a.b[1]" as a quoted SQL identifier. */
static void ident(const char *s, char *buf, size_t bufsz)
{
    size_t p = 0;
    if (bufsz < 3) { if (bufsz) buf[0] = 0; return; }
    buf[p++] = '"';
    for (; *s && p + 3 < bufsz; s++) {
        if (*s == '"') buf[p++] = '"';
        buf[p++] = *s;
    }
    buf[p++] = '"';
    buf[p] = 0;
}

static void utc_now(char *buf, size_t n)
{
    time_t t = time(NULL);
    struct tm tm;
    gmtime_r(&t, &tm);
    strftime(buf, n, "%Y-%m-%dT%H:%M:%SZ", &tm);
}

/* KX_OK, KX_IO (the lock file), KX_BAD_INPUT (another process holds it). */
static int take_lock(kx_studydb *d, char *err, size_t errsz)
{
    char p[2200];
    snprintf(p, sizeof p, "%s/study.lock", d->dir);
    d->lockfd = open(p, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (d->lockfd < 0) {
        snprintf(err, errsz, "%s: %s", p, strerror(errno));
        return KX_IO;
    }
    if (flock(d->lockfd, LOCK_EX | LOCK_NB) != 0) {
        char pid[32] = "";
        ssize_t n = pread(d->lockfd, pid, sizeof pid - 1, 0);
        if (n > 0) pid[n] = 0;
        snprintf(err, errsz, "%s: another study process (pid %s) is using this folder",
                 d->dir, pid[0] ? pid : "?");
        return KX_BAD_INPUT;
    }
    char pid[32];
    int n = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
    if (ftruncate(d->lockfd, 0) != 0 || pwrite(d->lockfd, pid, (size_t)n, 0) != n) {
        /* the pid is only a hint for the message */
    }
    return 0;
}

/* Which of kx_studydb_summary_cols the summary table has (one PRAGMA for
** all of them): present[i] set for each; no table, none.  KX_OK, or the
** failure's kx_status with the message in err. */
static int summary_cols_present(kx_studydb *d, unsigned char *present, char *err,
                                size_t errsz)
{
    int ncols = 0;
    while (kx_studydb_summary_cols[ncols].name) ncols++;
    memset(present, 0, (size_t)ncols);
    sqlite3_stmt *q;
    if (sqlite3_prepare_v2(d->db, "PRAGMA table_info(summary)", -1, &q, NULL) != SQLITE_OK)
        return sqlfail(d, "reading the summary's columns", err, errsz);
    int rc;
    while ((rc = sqlite3_step(q)) == SQLITE_ROW) {
        const char *n = (const char *)sqlite3_column_text(q, 1);
        for (int i = 0; n && i < ncols; i++)
            if (!strcmp(n, kx_studydb_summary_cols[i].name)) present[i] = 1;
    }
    sqlite3_finalize(q);
    if (rc != SQLITE_DONE) return sqlfail(d, "reading the summary's columns", err, errsz);
    return KX_OK;
}

static const char schema[] =
    "PRAGMA journal_mode=WAL;"
    "PRAGMA synchronous=NORMAL;"
    "CREATE TABLE IF NOT EXISTS schema_version(version INTEGER NOT NULL);"
    "CREATE TABLE IF NOT EXISTS study(key TEXT PRIMARY KEY, value TEXT);"
    "CREATE TABLE IF NOT EXISTS factors(factor INTEGER NOT NULL, key TEXT NOT NULL,"
    " levels INTEGER NOT NULL, PRIMARY KEY(factor, key));"
    "CREATE TABLE IF NOT EXISTS runs(variant_id INTEGER PRIMARY KEY REFERENCES variants,"
    " status TEXT NOT NULL, reason TEXT, exit_code INTEGER, run_dir TEXT, wall_time_s REAL,"
    " software TEXT, script_sha256 TEXT, effective_sha256 TEXT, collected_utc TEXT);"
    "CREATE INDEX IF NOT EXISTS runs_status ON runs(status);";

static int create_tables(kx_studydb *d, const kx_study *st, char *err, size_t errsz)
{
    int rc;
    if ((rc = exec(d, schema, err, errsz)) != KX_OK) return rc;
    /* summary and phases: one column per figure */
    char sql[8192];
    size_t p = (size_t)snprintf(sql, sizeof sql,
        "CREATE TABLE IF NOT EXISTS summary(variant_id INTEGER PRIMARY KEY REFERENCES variants");
    for (int i = 0; kx_studydb_summary_cols[i].name; i++)
        p += (size_t)snprintf(sql + p, sizeof sql - p, ", %s %s", kx_studydb_summary_cols[i].name,
                              kx_studydb_summary_cols[i].numeric ? "REAL" : "TEXT");
    p += (size_t)snprintf(sql + p, sizeof sql - p, ");"
        "CREATE INDEX IF NOT EXISTS summary_peak ON summary(peak_force_N);"
        "CREATE INDEX IF NOT EXISTS summary_margin ON summary(margin_N);"
        "CREATE TABLE IF NOT EXISTS phases(variant_id INTEGER NOT NULL REFERENCES variants,"
        " phase INTEGER NOT NULL, name TEXT, duration_s REAL, cycle_s REAL, knee_lo_deg REAL,"
        " knee_hi_deg REAL, ramp_s REAL, rest_s REAL");
    for (int i = 0; phase_fig[i]; i++)
        p += (size_t)snprintf(sql + p, sizeof sql - p, ", %s REAL", phase_fig[i]);
    snprintf(sql + p, sizeof sql - p, ", PRIMARY KEY(variant_id, phase));"
             "CREATE INDEX IF NOT EXISTS phases_peak ON phases(peak_force_N);");
    if ((rc = exec(d, sql, err, errsz)) != KX_OK) return rc;
    /* older databases (schema_version 1: no stroke columns, 2: no patient,
    ** forward-reference, peak reference force or drive columns): every
    ** summary column the table lacks is added (NULL for the runs collected
    ** before) and the version recorded */
    int added = 0;
    unsigned char present[KX_STUDYDB_MAX_COLS];
    if ((rc = summary_cols_present(d, present, err, errsz)) != KX_OK) return rc;
    for (int i = 0; kx_studydb_summary_cols[i].name; i++) {
        if (present[i]) continue;
        char alt[160];
        snprintf(alt, sizeof alt, "ALTER TABLE summary ADD COLUMN %s %s",
                 kx_studydb_summary_cols[i].name,
                 kx_studydb_summary_cols[i].numeric ? "REAL" : "TEXT");
        if ((rc = exec(d, alt, err, errsz)) != KX_OK) return rc;
        added = 1;
    }
    if (added && ((rc = exec(d, "DELETE FROM schema_version", err, errsz)) != KX_OK ||
                  (rc = exec(d, "INSERT INTO schema_version VALUES("
                                KX_STR(KX_STUDYDB_SCHEMA_VERSION) ")", err, errsz)) != KX_OK))
        return rc;
    if (!st) return KX_OK;
    /* variants: one column per factor key */
    p = (size_t)snprintf(sql, sizeof sql,
        "CREATE TABLE IF NOT EXISTS variants(variant_id INTEGER PRIMARY KEY, dir TEXT NOT NULL");
    char id[600];
    for (int i = 0; i < st->nf; i++)
        for (int k = 0; k < st->f[i].nkeys; k++) {
            ident(st->f[i].key[k], id, sizeof id);
            p += (size_t)snprintf(sql + p, sizeof sql - p, ", %s", id);
        }
    p += (size_t)snprintf(sql + p, sizeof sql - p, ");");
    for (int i = 0; i < st->nf; i++)
        for (int k = 0; k < st->f[i].nkeys; k++) {
            ident(st->f[i].key[k], id, sizeof id);
            char iname[700];
            char raw[320];
            snprintf(raw, sizeof raw, "variants_f%d_%d", i, k);
            ident(raw, iname, sizeof iname);
            p += (size_t)snprintf(sql + p, sizeof sql - p,
                                  "CREATE INDEX IF NOT EXISTS %s ON variants(%s);", iname, id);
        }
    return exec(d, sql, err, errsz);
}

/* The variants' identity: base, combine, every key and level. */
static void definition_sha(const kx_study *st, char hex[65])
{
    size_t cap = 4096, n = 0;
    char *b = malloc(cap);
    if (!b) { hex[0] = 0; return; }
#define ADD(s) do { size_t l_ = strlen(s) + 1; while (n + l_ > cap) { char *nb_ = realloc(b, cap *= 2); \
    if (!nb_) { free(b); hex[0] = 0; return; } b = nb_; } memcpy(b + n, s, l_); n += l_; } while (0)
    ADD(st->base);
    ADD(st->rows ? "rows" : "grid");
    for (int i = 0; i < st->nf; i++) {
        for (int k = 0; k < st->f[i].nkeys; k++) ADD(st->f[i].key[k]);
        for (size_t j = 0; j < st->f[i].nlev * (size_t)st->f[i].nkeys; j++) ADD(st->f[i].text[j]);
    }
#undef ADD
    kx_sha256_hex(b, n, hex);
    free(b);
}

static int meta_set(kx_studydb *d, const char *k, const char *v, char *err, size_t errsz)
{
    sqlite3_stmt *s;
    if (sqlite3_prepare_v2(d->db, "INSERT OR REPLACE INTO study(key, value) VALUES(?, ?)", -1,
                           &s, NULL) != SQLITE_OK)
        return sqlfail(d, "study", err, errsz);
    sqlite3_bind_text(s, 1, k, -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(s, 2, v, -1, SQLITE_TRANSIENT);
    int rc = sqlite3_step(s) == SQLITE_DONE ? 0 : sqlfail(d, "study", err, errsz);
    sqlite3_finalize(s);
    return rc;
}

void kx_studydb_meta(kx_studydb *d, const char *key, char *buf, size_t bufsz)
{
    sqlite3_stmt *s;
    buf[0] = 0;
    if (sqlite3_prepare_v2(d->db, "SELECT value FROM study WHERE key = ?", -1, &s, NULL) !=
        SQLITE_OK)
        return;
    sqlite3_bind_text(s, 1, key, -1, SQLITE_TRANSIENT);
    if (sqlite3_step(s) == SQLITE_ROW && sqlite3_column_text(s, 0))
        snprintf(buf, bufsz, "%s", (const char *)sqlite3_column_text(s, 0));
    sqlite3_finalize(s);
}

/* A number if the text is one (plain YAML number), else text. */
static void bind_value(sqlite3_stmt *s, int i, const char *t)
{
    char *end;
    double v = strtod(t, &end);
    if (*t && !*end && isfinite(v) && strcspn(t, "xXnN") == strlen(t))
        sqlite3_bind_double(s, i, v);
    else
        sqlite3_bind_text(s, i, t, -1, SQLITE_TRANSIENT);
}

static int fill_variants(kx_studydb *d, const kx_study *st, char *err, size_t errsz)
{
    char sql[8192], id[600];
    size_t p = (size_t)snprintf(sql, sizeof sql, "INSERT OR REPLACE INTO variants(variant_id, dir");
    int ncol = 0;
    for (int i = 0; i < st->nf; i++)
        for (int k = 0; k < st->f[i].nkeys; k++, ncol++) {
            ident(st->f[i].key[k], id, sizeof id);
            p += (size_t)snprintf(sql + p, sizeof sql - p, ", %s", id);
        }
    p += (size_t)snprintf(sql + p, sizeof sql - p, ") VALUES(?, ?");
    for (int i = 0; i < ncol; i++) p += (size_t)snprintf(sql + p, sizeof sql - p, ", ?");
    snprintf(sql + p, sizeof sql - p, ")");
    int rc;
    if ((rc = exec(d, "BEGIN", err, errsz)) != KX_OK) return rc;
    sqlite3_stmt *s;
    if (sqlite3_prepare_v2(d->db, sql, -1, &s, NULL) != SQLITE_OK) {
        rc = sqlfail(d, "variants", err, errsz);
        exec(d, "ROLLBACK", err + errsz / 2, errsz / 2);
        return rc;
    }
    static kx_override ov[2 * KX_STUDY_MAX_FACTORS];
    for (size_t v = 1; v <= st->nvariants; v++) {
        int n = kx_study_variant(st, v, ov);
        char vd[64];
        snprintf(vd, sizeof vd, "v%06zu", v);
        sqlite3_bind_int64(s, 1, (sqlite3_int64)v);
        sqlite3_bind_text(s, 2, vd, -1, SQLITE_TRANSIENT);
        for (int i = 0; i < n; i++) bind_value(s, 3 + i, ov[i].value);
        if (sqlite3_step(s) != SQLITE_DONE) {
            rc = sqlfail(d, "variants", err, errsz);
            sqlite3_finalize(s);
            exec(d, "ROLLBACK", err + errsz / 2, errsz / 2);
            return rc;
        }
        sqlite3_reset(s);
    }
    sqlite3_finalize(s);
    sqlite3_stmt *f;
    if (sqlite3_prepare_v2(d->db, "INSERT OR REPLACE INTO factors(factor, key, levels) VALUES(?, ?, ?)",
                           -1, &f, NULL) != SQLITE_OK)
        return sqlfail(d, "factors", err, errsz);
    for (int i = 0; i < st->nf; i++)
        for (int k = 0; k < st->f[i].nkeys; k++) {
            sqlite3_bind_int(f, 1, i);
            sqlite3_bind_text(f, 2, st->f[i].key[k], -1, SQLITE_TRANSIENT);
            sqlite3_bind_int64(f, 3, (sqlite3_int64)st->f[i].nlev);
            sqlite3_step(f);
            sqlite3_reset(f);
        }
    sqlite3_finalize(f);
    return exec(d, "COMMIT", err, errsz);
}

/* KX_OK, or KX_IO: the database cannot be opened. */
static int open_db(kx_studydb *d, int readonly, char *err, size_t errsz)
{
    char p[2200];
    snprintf(p, sizeof p, "%s/study.sqlite", d->dir);
    int fl = readonly ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    if (sqlite3_open_v2(p, &d->db, fl, NULL) != SQLITE_OK) {
        snprintf(err, errsz, "%s: %s", p, d->db ? sqlite3_errmsg(d->db) : "cannot open");
        return KX_IO;
    }
    sqlite3_busy_timeout(d->db, 10000);
    return 0;
}

static size_t count_variants(kx_studydb *d)
{
    sqlite3_stmt *s;
    size_t n = 0;
    if (sqlite3_prepare_v2(d->db, "SELECT COUNT(*) FROM variants", -1, &s, NULL) == SQLITE_OK) {
        if (sqlite3_step(s) == SQLITE_ROW) n = (size_t)sqlite3_column_int64(s, 0);
        sqlite3_finalize(s);
    }
    return n;
}

int kx_studydb_open(const char *dir, const kx_study *st, kx_studydb **out,
                    char *err, size_t errsz)
{
    *out = NULL;
    kx_studydb *d = calloc(1, sizeof *d);
    if (!d) return kx_fail_as(KX_INTERNAL, err, errsz, "out of memory");
    d->lockfd = -1;
    snprintf(d->dir, sizeof d->dir, "%s", dir);
    /* the folder and its parents */
    char part[2048];
    for (size_t i = 1; dir[i] && i < sizeof part - 1; i++)
        if (dir[i] == '/') {
            memcpy(part, dir, i);
            part[i] = 0;
            if (mkdir(part, 0777) != 0 && errno != EEXIST) break;
        }
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        snprintf(err, errsz, "%s: cannot create the study folder: %s", dir, strerror(errno));
        free(d);
        return KX_IO;
    }
    int rc = take_lock(d, err, errsz);
    if (rc == KX_OK) rc = open_db(d, 0, err, errsz);
    if (rc == KX_OK) rc = create_tables(d, st, err, errsz);
    if (rc != KX_OK) {
        kx_studydb_close(d);
        return rc;
    }
    char hex[65], have[128], name[200];
    definition_sha(st, hex);
    kx_studydb_meta(d, "definition_sha256", have, sizeof have);
    if (have[0] && strcmp(have, hex)) {
        kx_studydb_meta(d, "name", name, sizeof name);
        snprintf(err, errsz, "%s holds study '%s' with other variants: give this study "
                 "its own --out folder", dir, name);
        kx_studydb_close(d);
        return KX_BAD_INPUT;
    }
    if (!have[0]) {
        char now[32], sha[65], nv[32], outs[KX_STUDY_MAX_OUTPUTS * 64 + 1] = "";
        utc_now(now, sizeof now);
        kx_sha256_hex(st->text ? st->text : "", st->text_len, sha);
        snprintf(nv, sizeof nv, "%zu", st->nvariants);
        for (int i = 0; i < st->nout; i++) {
            if (i) strcat(outs, " ");
            strcat(outs, st->out[i]);
        }
        if ((rc = exec(d, "BEGIN", err, errsz)) ||
            (rc = meta_set(d, "name", st->name, err, errsz)) ||
            (rc = meta_set(d, "study_file", st->path, err, errsz)) ||
            (rc = meta_set(d, "study_sha256", sha, err, errsz)) ||
            (rc = meta_set(d, "study_text", st->text ? st->text : "", err, errsz)) ||
            (rc = meta_set(d, "base", st->base, err, errsz)) ||
            (rc = meta_set(d, "combine", st->rows ? "rows" : "grid", err, errsz)) ||
            (rc = meta_set(d, "variants", nv, err, errsz)) ||
            (rc = meta_set(d, "outputs", outs, err, errsz)) ||
            (rc = meta_set(d, "created_utc", now, err, errsz)) ||
            (rc = exec(d, "DELETE FROM schema_version", err, errsz)) ||
            (rc = exec(d, "INSERT INTO schema_version VALUES("
                          KX_STR(KX_STUDYDB_SCHEMA_VERSION) ")", err, errsz)) ||
            (rc = exec(d, "COMMIT", err, errsz)) || (rc = fill_variants(d, st, err, errsz)) ||
            (rc = meta_set(d, "definition_sha256", hex, err, errsz))) {
            kx_studydb_close(d);
            return rc;           /* SQLite's cause: the disk (I/O), memory, ... */
        }
    }
    d->nvariants = count_variants(d);
    *out = d;
    return 0;
}

int kx_studydb_open_dir(const char *dir, int lock, kx_studydb **out,
                        char *err, size_t errsz)
{
    *out = NULL;
    char p[2200];
    struct stat sb;
    snprintf(p, sizeof p, "%s/study.sqlite", dir);
    if (stat(p, &sb) != 0) {
        snprintf(err, errsz, "%s: no study here (%s: %s)", dir, p, strerror(errno));
        return KX_BAD_INPUT;
    }
    kx_studydb *d = calloc(1, sizeof *d);
    if (!d) return kx_fail_as(KX_INTERNAL, err, errsz, "out of memory");
    d->lockfd = -1;
    snprintf(d->dir, sizeof d->dir, "%s", dir);
    int rc = lock ? take_lock(d, err, errsz) : KX_OK;
    if (rc == KX_OK) rc = open_db(d, 0, err, errsz);
    if (rc == KX_OK && lock) rc = create_tables(d, NULL, err, errsz);
    /* read-only use: a file that is no SQLite database says so here, not
    ** as a study without its definition */
    if (rc == KX_OK && !lock) rc = exec(d, "SELECT count(*) FROM sqlite_master", err, errsz);
    if (rc != KX_OK) {
        kx_studydb_close(d);
        return rc;
    }
    char have[128];
    kx_studydb_meta(d, "definition_sha256", have, sizeof have);
    if (!have[0]) {
        snprintf(err, errsz, "%s: study.sqlite holds no complete study definition", dir);
        kx_studydb_close(d);
        return KX_BAD_INPUT;
    }
    d->nvariants = count_variants(d);
    *out = d;
    return 0;
}

size_t kx_studydb_nvariants(const kx_studydb *d) { return d->nvariants; }

void kx_studydb_close(kx_studydb *d)
{
    if (!d) return;
    if (d->db) sqlite3_close(d->db);
    if (d->lockfd >= 0) close(d->lockfd);   /* releases the lock */
    free(d);
}

/* ---- a variant's folder ---- */

/* A small file of a variant's folder (kx_read_regular_st), or NULL when it
** is missing, unreadable or over max bytes: the caller takes that as "no
** such record" (a variant not yet run, or a run that left nothing). */
static char *read_small(const char *path, size_t max)
{
    char *t, e[8];
    return kx_read_regular_st(path, NULL, max, &t, NULL, e, sizeof e) == KX_OK ? t : NULL;
}

/* The newest run directory (name order: kx_log names them by time) holding
** a run.json, into buf; 0 if found.  The latest link is skipped: the run
** directory itself is recorded. */
static int newest_run(const char *vdir, char *buf, size_t bufsz)
{
    char err[256];
    kx_run_list runs;
    if (kx_runs_list(vdir, &runs, err, sizeof err) != 0) return -1;
    int rc = -1;
    for (int i = runs.n - 1; i >= 0 && rc != 0; i--) {
        char p[KX_PATH_MAX];
        struct stat sb;
        if (kx_path_fmt(p, sizeof p, err, sizeof err, "%s/run.json", runs.dir[i]) == 0 &&
            stat(p, &sb) == 0 && S_ISREG(sb.st_mode))
            rc = snprintf(buf, bufsz, "%s", runs.dir[i]) < (int)bufsz ? 0 : -1;
    }
    kx_runs_free(&runs);
    return rc;
}

static const char *jstr(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    return cJSON_IsString(v) ? v->valuestring : NULL;
}

static double jnum(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static cJSON *load_runjson(const char *rundir)
{
    char p[4200];
    if (snprintf(p, sizeof p, "%s/run.json", rundir) >= (int)sizeof p) return NULL;
    char *t = read_small(p, 64u << 20);
    if (!t) return NULL;
    cJSON *j = cJSON_Parse(t);
    free(t);
    return j;
}

static int exit_code_of(const char *vdir)
{
    char p[4200];
    if (snprintf(p, sizeof p, "%s/exit_code", vdir) >= (int)sizeof p) return -1;
    char *t = read_small(p, 64);
    if (!t) return -1;
    int c = -1;
    if (sscanf(t, "%d", &c) != 1) c = -1;
    free(t);
    return c;
}

int kx_studydb_state(const char *dir, size_t v)
{
    char vdir[2200], rd[4200];
    kx_studydb_variant_dir(dir, v, vdir, sizeof vdir);
    int code = exit_code_of(vdir);
    if (code < 0) return KX_VARIANT_PENDING;   /* not finished (or never started) */
    if (newest_run(vdir, rd, sizeof rd) == 0) {
        cJSON *j = load_runjson(rd);
        const char *st = j ? jstr(j, "status") : NULL;
        int fin = st && (!strcmp(st, "complete") || !strcmp(st, "stopped"));
        cJSON_Delete(j);
        if (fin) return KX_VARIANT_FINAL;
    }
    return code == 130 || code == 143 ? KX_VARIANT_PENDING : KX_VARIANT_FAILED;
}

/* The last non-empty line of child.log (the reason of a refusal or failure). */
static void last_line(const char *vdir, char *buf, size_t bufsz)
{
    char p[4200];
    buf[0] = 0;
    if (snprintf(p, sizeof p, "%s/child.log", vdir) >= (int)sizeof p) return;
    /* its last 64 KiB: a long log's end is what says why */
    enum { TAIL = 64 * 1024 };
    struct stat sb;
    char e[8];
    int fd = kx_open_regular(p, NULL, &sb, e, sizeof e);
    if (fd < 0) return;
    char *t = malloc(TAIL + 1);
    off_t off = sb.st_size > TAIL ? sb.st_size - TAIL : 0;
    ssize_t r = t ? pread(fd, t, TAIL, off) : -1;
    close(fd);
    if (r <= 0) { free(t); return; }
    t[r] = 0;
    size_t n = strlen(t);          /* up to a NUL byte, if the log holds one */
    while (n && (t[n - 1] == '\n' || t[n - 1] == '\r' || t[n - 1] == ' ')) t[--n] = 0;
    char *l = strrchr(t, '\n');
    l = l ? l + 1 : t;
    char *cr = strrchr(l, '\r');   /* a progress line: the text after the last \r */
    if (cr) l = cr + 1;
    snprintf(buf, bufsz, "%s", l);
    free(t);
}

static void bind_num(sqlite3_stmt *s, int i, double v)
{
    if (isfinite(v)) sqlite3_bind_double(s, i, v);
    else sqlite3_bind_null(s, i);
}

/* The item at a dotted path ("summary.drive.name") under o, or NULL. */
static const cJSON *jpath(const cJSON *o, const char *path)
{
    char key[128];
    while (o && *path) {
        size_t n = strcspn(path, ".");
        if (n >= sizeof key) return NULL;
        memcpy(key, path, n);
        key[n] = 0;
        o = cJSON_GetObjectItemCaseSensitive(o, key);
        path += n + (path[n] == '.');
    }
    return o;
}

/* A summary object's value for one of the summary columns. */
static double fig(const cJSON *u, const char *col)
{
    for (int k = 0; val_names[k]; k++) {
        char nm[64];
        snprintf(nm, sizeof nm, "%s_vs_ref_pct", val_names[k]);
        if (!strcmp(col, nm))
            return jnum(cJSON_GetObjectItemCaseSensitive(u, "bullet_vs_reference_error_pct"),
                        val_names[k]);
    }
    return jnum(u, col);
}

static int write_rows(kx_studydb *d, size_t v, const char *status, const char *reason,
                      int code, const char *rundir, const cJSON *j, char *err, size_t errsz)
{
    sqlite3_stmt *s = NULL;
    char now[32];
    utc_now(now, sizeof now);
    if (exec(d, "BEGIN IMMEDIATE", err, errsz)) return -1;
    char del[160];
    snprintf(del, sizeof del, "DELETE FROM phases WHERE variant_id = %zu;"
             "DELETE FROM summary WHERE variant_id = %zu;", v, v);
    if (exec(d, del, err, errsz)) goto fail;
    if (sqlite3_prepare_v2(d->db, "INSERT OR REPLACE INTO runs(variant_id, status, reason, "
                           "exit_code, run_dir, wall_time_s, software, script_sha256, "
                           "effective_sha256, collected_utc) VALUES(?,?,?,?,?,?,?,?,?,?)",
                           -1, &s, NULL) != SQLITE_OK)
        goto sqlerr;
    const cJSON *scr = j ? cJSON_GetObjectItemCaseSensitive(j, "script") : NULL;
    sqlite3_bind_int64(s, 1, (sqlite3_int64)v);
    sqlite3_bind_text(s, 2, status, -1, SQLITE_TRANSIENT);
    if (reason && reason[0]) sqlite3_bind_text(s, 3, reason, -1, SQLITE_TRANSIENT);
    if (code >= 0) sqlite3_bind_int(s, 4, code);
    if (rundir) sqlite3_bind_text(s, 5, rundir, -1, SQLITE_TRANSIENT);
    if (j) {
        bind_num(s, 6, jnum(j, "wall_time_s"));
        if (jstr(j, "software")) sqlite3_bind_text(s, 7, jstr(j, "software"), -1, SQLITE_TRANSIENT);
        const char *fsha = jstr(scr, "sha256"), *esha = jstr(scr, "effective_sha256");
        if (fsha) sqlite3_bind_text(s, 8, fsha, -1, SQLITE_TRANSIENT);
        if (esha || fsha) sqlite3_bind_text(s, 9, esha ? esha : fsha, -1, SQLITE_TRANSIENT);
    }
    sqlite3_bind_text(s, 10, now, -1, SQLITE_TRANSIENT);
    if (sqlite3_step(s) != SQLITE_DONE) goto sqlerr;
    sqlite3_finalize(s);
    s = NULL;
    const cJSON *sum = j ? cJSON_GetObjectItemCaseSensitive(j, "summary") : NULL;
    if (cJSON_IsObject(sum)) {
        const cJSON *tot = cJSON_GetObjectItemCaseSensitive(sum, "total");
        const cJSON *lim = cJSON_GetObjectItemCaseSensitive(j, "device_limits");
        const cJSON *stop = cJSON_GetObjectItemCaseSensitive(j, "safety_stop");
        char sql[4096];
        size_t p = (size_t)snprintf(sql, sizeof sql, "INSERT INTO summary(variant_id");
        int nc = 0;
        for (int i = 0; kx_studydb_summary_cols[i].name; i++, nc++)
            p += (size_t)snprintf(sql + p, sizeof sql - p, ", %s", kx_studydb_summary_cols[i].name);
        p += (size_t)snprintf(sql + p, sizeof sql - p, ") VALUES(?");
        for (int i = 0; i < nc; i++) p += (size_t)snprintf(sql + p, sizeof sql - p, ", ?");
        snprintf(sql + p, sizeof sql - p, ")");
        if (sqlite3_prepare_v2(d->db, sql, -1, &s, NULL) != SQLITE_OK) goto sqlerr;
        sqlite3_bind_int64(s, 1, (sqlite3_int64)v);
        for (int i = 0; kx_studydb_summary_cols[i].name; i++) {
            const char *c = kx_studydb_summary_cols[i].name;
            double x;
            if (kx_studydb_summary_cols[i].src) {   /* run.json's figure at its path */
                const cJSON *at = jpath(j, kx_studydb_summary_cols[i].src);
                if (cJSON_IsString(at) && !kx_studydb_summary_cols[i].numeric)
                    sqlite3_bind_text(s, 2 + i, at->valuestring, -1, SQLITE_TRANSIENT);
                else if (cJSON_IsNumber(at) && kx_studydb_summary_cols[i].numeric)
                    bind_num(s, 2 + i, at->valuedouble);
                continue;
            }
            if (!strcmp(c, "simulated_s") || !strcmp(c, "steps") || !strcmp(c, "mlcp_fallbacks"))
                x = jnum(j, c);
            else if (!strcmp(c, "max_force_N")) x = jnum(lim, "max_force_N");
            else if (!strcmp(c, "margin_N")) x = jnum(lim, "max_force_N") - jnum(tot, "peak_force_N");
            else if (!strcmp(c, "stop_t_s")) x = jnum(stop, "t_s");
            else if (!strncmp(c, "stroke_", 7)) {   /* run.json's stroke_used_mm */
                const cJSON *su = cJSON_GetObjectItemCaseSensitive(j, "stroke_used_mm");
                double lo = cJSON_IsNumber(cJSON_GetArrayItem(su, 0))
                            ? cJSON_GetArrayItem(su, 0)->valuedouble : NAN;
                double hi = cJSON_IsNumber(cJSON_GetArrayItem(su, 1))
                            ? cJSON_GetArrayItem(su, 1)->valuedouble : NAN;
                x = !strcmp(c, "stroke_min_mm") ? lo : !strcmp(c, "stroke_max_mm") ? hi : hi - lo;
            }
            else if (!strcmp(c, "stop_cause")) {
                if (jstr(stop, "cause")) sqlite3_bind_text(s, 2 + i, jstr(stop, "cause"), -1,
                                                           SQLITE_TRANSIENT);
                continue;
            } else x = fig(tot, c);
            bind_num(s, 2 + i, x);
        }
        if (sqlite3_step(s) != SQLITE_DONE) goto sqlerr;
        sqlite3_finalize(s);
        s = NULL;
        /* phases: the script's phase and its summary */
        p = (size_t)snprintf(sql, sizeof sql, "INSERT INTO phases(variant_id, phase, name, "
                             "duration_s, cycle_s, knee_lo_deg, knee_hi_deg, ramp_s, rest_s");
        nc = 0;
        for (int i = 0; phase_fig[i]; i++, nc++)
            p += (size_t)snprintf(sql + p, sizeof sql - p, ", %s", phase_fig[i]);
        p += (size_t)snprintf(sql + p, sizeof sql - p, ") VALUES(?,?,?,?,?,?,?,?,?");
        for (int i = 0; i < nc; i++) p += (size_t)snprintf(sql + p, sizeof sql - p, ", ?");
        snprintf(sql + p, sizeof sql - p, ")");
        if (sqlite3_prepare_v2(d->db, sql, -1, &s, NULL) != SQLITE_OK) goto sqlerr;
        const cJSON *sp = cJSON_GetObjectItemCaseSensitive(scr, "phases");
        const cJSON *up = cJSON_GetObjectItemCaseSensitive(sum, "phases");
        int np = cJSON_GetArraySize(up);
        for (int k = 0; k < np; k++) {
            const cJSON *a = cJSON_GetArrayItem(sp, k), *u = cJSON_GetArrayItem(up, k);
            sqlite3_bind_int64(s, 1, (sqlite3_int64)v);
            sqlite3_bind_int(s, 2, k);
            const char *nm = jstr(u, "name");
            if (nm) sqlite3_bind_text(s, 3, nm, -1, SQLITE_TRANSIENT);
            bind_num(s, 4, jnum(a, "duration_s"));
            bind_num(s, 5, jnum(a, "cycle_s"));
            const cJSON *kd = cJSON_GetObjectItemCaseSensitive(a, "knee_deg");
            bind_num(s, 6, cJSON_IsArray(kd) && cJSON_IsNumber(cJSON_GetArrayItem(kd, 0))
                               ? cJSON_GetArrayItem(kd, 0)->valuedouble : NAN);
            bind_num(s, 7, cJSON_IsArray(kd) && cJSON_IsNumber(cJSON_GetArrayItem(kd, 1))
                               ? cJSON_GetArrayItem(kd, 1)->valuedouble : NAN);
            bind_num(s, 8, jnum(a, "ramp_s"));
            bind_num(s, 9, jnum(a, "rest_s"));
            for (int i = 0; phase_fig[i]; i++) bind_num(s, 10 + i, jnum(u, phase_fig[i]));
            if (sqlite3_step(s) != SQLITE_DONE) goto sqlerr;
            sqlite3_reset(s);
            sqlite3_clear_bindings(s);
        }
        sqlite3_finalize(s);
        s = NULL;
    }
    if (exec(d, "COMMIT", err, errsz)) goto fail;
    return 0;
sqlerr:
    sqlfail(d, "writing a run", err, errsz);
fail:
    if (s) sqlite3_finalize(s);
    sqlite3_exec(d->db, "ROLLBACK", NULL, NULL, NULL);
    return -1;
}

/* "killed by signal 9 (SIGKILL)" */
static void signal_reason(int sig, char *buf, size_t bufsz)
{
    static const struct { int sig; const char *name; } names[] = {
        { SIGKILL, "SIGKILL" }, { SIGSEGV, "SIGSEGV" }, { SIGABRT, "SIGABRT" },
        { SIGBUS, "SIGBUS" }, { SIGFPE, "SIGFPE" }, { SIGILL, "SIGILL" }, { SIGHUP, "SIGHUP" },
        { SIGPIPE, "SIGPIPE" }, { SIGQUIT, "SIGQUIT" }, { SIGXCPU, "SIGXCPU" },
        { SIGXFSZ, "SIGXFSZ" }, { SIGUSR1, "SIGUSR1" }, { SIGUSR2, "SIGUSR2" },
        { SIGALRM, "SIGALRM" }, { SIGTERM, "SIGTERM" }, { SIGINT, "SIGINT" },
    };
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (names[i].sig == sig) {
            snprintf(buf, bufsz, "killed by signal %d (%s)", sig, names[i].name);
            return;
        }
    snprintf(buf, bufsz, "killed by signal %d", sig);
}

int kx_studydb_collect(kx_studydb *d, size_t v, int *state, char *status, char *err,
                       size_t errsz)
{
    char vdir[2200], rd[4200], reason[1024] = "";
    kx_studydb_variant_dir(d->dir, v, vdir, sizeof vdir);
    int code = exit_code_of(vdir);
    *state = kx_studydb_state(d->dir, v);
    cJSON *j = NULL;
    const char *st;
    int have_run = newest_run(vdir, rd, sizeof rd) == 0;
    if (have_run) j = load_runjson(rd);
    if (j && jstr(j, "status")) {
        st = jstr(j, "status");
        if (!strcmp(st, "incomplete") && code >= 0) st = code == 130 || code == 143
                                                         ? "interrupted" : "failed";
        if (jstr(j, "failure")) snprintf(reason, sizeof reason, "%s", jstr(j, "failure"));
        const cJSON *ss = cJSON_GetObjectItemCaseSensitive(j, "safety_stop");
        if (jstr(ss, "cause")) snprintf(reason, sizeof reason, "%s", jstr(ss, "cause"));
    } else if (code >= 0) {
        st = code == 2 ? "refused" : code == 130 || code == 143 ? "interrupted" : "failed";
        if (code > 128 && code != 130 && code != 143) signal_reason(code - 128, reason, sizeof reason);
        else last_line(vdir, reason, sizeof reason);
    } else {
        cJSON_Delete(j);
        if (status) snprintf(status, 32, "pending");
        return 0;                       /* nothing to record yet */
    }
    /* a run that died without saying why (killed: its run.json still says
    ** incomplete): the signal, else the run's own last message */
    if (!reason[0] && code > 128 && code != 130 && code != 143)
        signal_reason(code - 128, reason, sizeof reason);
    else if (!reason[0] && code != 0 && code != 3 && code >= 0)
        last_line(vdir, reason, sizeof reason);
    if (status) snprintf(status, 32, "%s", st);
    /* run_dir relative to the study folder */
    const char *rel = have_run ? rd + strlen(d->dir) + 1 : NULL;
    int rc = write_rows(d, v, st, reason, code, rel, j, err, errsz);
    cJSON_Delete(j);
    return rc;
}

int kx_studydb_final(kx_studydb *d, unsigned char *final, char *err, size_t errsz)
{
    sqlite3_stmt *s;
    if (sqlite3_prepare_v2(d->db, "SELECT variant_id FROM runs WHERE status IN "
                           "('complete', 'stopped')", -1, &s, NULL) != SQLITE_OK)
        return sqlfail(d, "runs", err, errsz);
    while (sqlite3_step(s) == SQLITE_ROW) {
        sqlite3_int64 v = sqlite3_column_int64(s, 0);
        if (v >= 1 && (size_t)v <= d->nvariants) final[v] = 1;
    }
    sqlite3_finalize(s);
    return 0;
}

int kx_studydb_counts(kx_studydb *d, size_t *complete, size_t *stopped, size_t *failed,
                      char *err, size_t errsz)
{
    sqlite3_stmt *s;
    if (sqlite3_prepare_v2(d->db, "SELECT SUM(status = 'complete'), SUM(status = 'stopped'), "
                           "SUM(status NOT IN ('complete', 'stopped')) FROM runs", -1, &s,
                           NULL) != SQLITE_OK)
        return sqlfail(d, "runs", err, errsz);
    if (sqlite3_step(s) == SQLITE_ROW) {
        if (complete) *complete = (size_t)sqlite3_column_int64(s, 0);
        if (stopped) *stopped = (size_t)sqlite3_column_int64(s, 1);
        if (failed) *failed = (size_t)sqlite3_column_int64(s, 2);
    }
    sqlite3_finalize(s);
    return 0;
}

/* The stop cause without its numbers: "actuator force over the limit". */
static void cause_kind(const char *c, char *buf, size_t bufsz)
{
    size_t n = strcspn(c, ":(0123456789");
    while (n && c[n - 1] == ' ') n--;
    snprintf(buf, bufsz, "%.*s", (int)n, c);
}

int kx_studydb_print_summary(kx_studydb *d, FILE *out, char *err, size_t errsz)
{
    char name[200], outs[KX_STUDY_MAX_OUTPUTS * 64 + 1];
    kx_studydb_meta(d, "name", name, sizeof name);
    kx_studydb_meta(d, "outputs", outs, sizeof outs);
    size_t c = 0, st = 0, f = 0;
    if (kx_studydb_counts(d, &c, &st, &f, err, errsz)) return -1;
    fprintf(out, "study '%s': %zu variants, %zu complete, %zu stopped, %zu failed or refused, "
           "%zu not run\n", name, d->nvariants, c, st, f, d->nvariants - c - st - f);
    sqlite3_stmt *fs;
    if (sqlite3_prepare_v2(d->db, "SELECT key FROM factors ORDER BY factor, rowid", -1, &fs,
                           NULL) != SQLITE_OK)
        return sqlfail(d, "factors", err, errsz);
    while (sqlite3_step(fs) == SQLITE_ROW) {
        char key[KX_OVERRIDE_PATH_MAX], id[600], sql[4096];
        snprintf(key, sizeof key, "%s", (const char *)sqlite3_column_text(fs, 0));
        ident(key, id, sizeof id);
        /* the study's other outputs: their mean per level (e.g. the stroke
        ** span of a design study beside its worst peak force) */
        char extra[KX_STUDY_MAX_OUTPUTS * 80 + 1] = "", head[KX_STUDY_MAX_OUTPUTS * 80 + 1] = "";
        int nextra = 0, wid[KX_STUDY_MAX_OUTPUTS];
        {
            char *sv = NULL, *dp = strdup(outs);
            size_t pe = 0, ph = 0;
            for (char *o = dp ? strtok_r(dp, " ", &sv) : NULL; o; o = strtok_r(NULL, " ", &sv)) {
                if (!kx_study_output_known(o) || !strcmp(o, "peak_force_N") ||
                    !strcmp(o, "margin_N") || strlen(o) > 60)
                    continue;
                pe += (size_t)snprintf(extra + pe, sizeof extra - pe, ", AVG(s.%s)", o);
                if (nextra >= KX_STUDY_MAX_OUTPUTS) break;
                wid[nextra] = strlen(o) > 14 ? (int)strlen(o) : 14;   /* a column as wide as its name */
                ph += (size_t)snprintf(head + ph, sizeof head - ph, " %*s", wid[nextra], o);
                nextra++;
            }
            free(dp);
        }
        int sl = snprintf(sql, sizeof sql,
                 "SELECT v.%s, COUNT(r.variant_id), MAX(s.peak_force_N), MIN(s.margin_N), "
                 "SUM(r.status = 'stopped'), SUM(r.status NOT IN ('complete', 'stopped')), "
                 "GROUP_CONCAT(DISTINCT s.stop_cause)%s "
                 "FROM variants v LEFT JOIN runs r ON r.variant_id = v.variant_id "
                 "LEFT JOIN summary s ON s.variant_id = v.variant_id "
                 "GROUP BY v.%s ORDER BY v.%s", id, extra, id, id);
        if (sl < 0 || sl >= (int)sizeof sql) continue;
        sqlite3_stmt *q;
        if (sqlite3_prepare_v2(d->db, sql, -1, &q, NULL) != SQLITE_OK) {
            sqlite3_finalize(fs);
            return sqlfail(d, "summary", err, errsz);
        }
        fprintf(out, "\n%-16s %5s %14s %12s %8s %7s%s%s  %s\n", key, "runs", "worst_peak_N",
               "worst_margin_N", "stopped", "failed", nextra ? " mean:" : "", head,
               "stop causes");
        while (sqlite3_step(q) == SQLITE_ROW) {
            const char *lv = (const char *)sqlite3_column_text(q, 0);
            char pk[32] = "-", mg[32] = "-", causes[512] = "";
            if (sqlite3_column_type(q, 2) != SQLITE_NULL)
                snprintf(pk, sizeof pk, "%.1f", sqlite3_column_double(q, 2));
            if (sqlite3_column_type(q, 3) != SQLITE_NULL)
                snprintf(mg, sizeof mg, "%.1f", sqlite3_column_double(q, 3));
            const char *cs = (const char *)sqlite3_column_text(q, 6);
            if (cs) {   /* distinct kinds of cause */
                char *dup = strdup(cs), *save = NULL, *tok;
                size_t p = 0;
                for (tok = dup ? strtok_r(dup, ",", &save) : NULL; tok;
                     tok = strtok_r(NULL, ",", &save)) {
                    char k[200];
                    cause_kind(tok, k, sizeof k);
                    if (!strstr(causes, k) && p + strlen(k) + 3 < sizeof causes)
                        p += (size_t)snprintf(causes + p, sizeof causes - p, "%s%s",
                                              p ? "; " : "", k);
                }
                free(dup);
            }
            fprintf(out, "%-16s %5lld %14s %12s %8lld %7lld", lv ? lv : "(none)",
                   (long long)sqlite3_column_int64(q, 1), pk, mg,
                   (long long)sqlite3_column_int64(q, 4), (long long)sqlite3_column_int64(q, 5));
            if (nextra) fprintf(out, "      ");
            for (int e = 0; e < nextra; e++) {
                if (sqlite3_column_type(q, 7 + e) == SQLITE_NULL) fprintf(out, " %*s", wid[e], "-");
                else fprintf(out, " %*.3f", wid[e], sqlite3_column_double(q, 7 + e));
            }
            fprintf(out, "  %s\n", causes);
        }
        sqlite3_finalize(q);
    }
    sqlite3_finalize(fs);
    /* the outputs: worst of each over the study */
    if (outs[0]) {
        fprintf(out, "\n%-30s %14s %14s %14s\n", "output", "min", "mean", "max");
        char *save = NULL, *dup = strdup(outs);
        for (char *o = dup ? strtok_r(dup, " ", &save) : NULL; o; o = strtok_r(NULL, " ", &save)) {
            if (!kx_study_output_known(o)) continue;
            char sql[512];
            snprintf(sql, sizeof sql, "SELECT MIN(%s), AVG(%s), MAX(%s) FROM summary", o, o, o);
            sqlite3_stmt *q;
            if (sqlite3_prepare_v2(d->db, sql, -1, &q, NULL) == SQLITE_OK) {
                if (sqlite3_step(q) == SQLITE_ROW && sqlite3_column_type(q, 0) != SQLITE_NULL)
                    fprintf(out, "%-30s %14.3f %14.3f %14.3f\n", o, sqlite3_column_double(q, 0),
                           sqlite3_column_double(q, 1), sqlite3_column_double(q, 2));
                sqlite3_finalize(q);
            }
        }
        free(dup);
    }
    return 0;
}

/* ------------------------------------------------------------------ */
/* the whole study, read                                               */

int kx_studydb_col_index(const char *name)
{
    for (int i = 0; kx_studydb_summary_cols[i].name; i++)
        if (!strcmp(kx_studydb_summary_cols[i].name, name)) return i;
    return -1;
}

void kx_studydb_table_free(kx_studydb_table *t)
{
    for (size_t r = 0; r < t->nrows; r++) {
        kx_studydb_row *w = &t->row[r];
        if (w->text)
            for (int k = 0; k < t->nkeys; k++) free(w->text[k]);
        free(w->text);
        free(w->num);
        free(w->fig);
        free(w->reason);
        free(w->run_dir);
        free(w->stop_cause);
    }
    free(t->row);
    free(t->key);
    memset(t, 0, sizeof *t);
}

static char *col_dup(sqlite3_stmt *s, int i)
{
    const unsigned char *v = sqlite3_column_text(s, i);
    return v && sqlite3_column_type(s, i) != SQLITE_NULL ? strdup((const char *)v) : NULL;
}

static double col_num(sqlite3_stmt *s, int i)
{
    int ty = sqlite3_column_type(s, i);
    return ty == SQLITE_FLOAT || ty == SQLITE_INTEGER ? sqlite3_column_double(s, i) : NAN;
}

/* The row of variant id (rows are in id order, ids 1..n mostly dense). */
static kx_studydb_row *row_of(kx_studydb_table *t, sqlite3_int64 id)
{
    size_t lo = 0, hi = t->nrows;
    while (lo < hi) {
        size_t m = lo + (hi - lo) / 2;
        if (t->row[m].id < id) lo = m + 1; else hi = m;
    }
    return lo < t->nrows && t->row[lo].id == id ? &t->row[lo] : NULL;
}

int kx_studydb_read(kx_studydb *d, kx_studydb_table *t, char *err, size_t errsz)
{
    memset(t, 0, sizeof *t);
    kx_studydb_meta(d, "name", t->name, sizeof t->name);
    kx_studydb_meta(d, "base", t->base, sizeof t->base);
    kx_studydb_meta(d, "combine", t->combine, sizeof t->combine);
    kx_studydb_meta(d, "created_utc", t->created_utc, sizeof t->created_utc);
    while (kx_studydb_summary_cols[t->nfigs].name) t->nfigs++;
    sqlite3_stmt *s = NULL;
    /* the longest query: every factor key quoted (each at most twice its
    ** KX_OVERRIDE_PATH_MAX bytes), 2 keys a factor */
    enum { SQL_MAX = 2 * KX_STUDY_MAX_FACTORS * (2 * KX_OVERRIDE_PATH_MAX + 8) + 4096 };
    char *sql = malloc(SQL_MAX);
    int rc = KX_BAD_INPUT;
    if (!sql) { snprintf(err, errsz, "out of memory reading the study"); return KX_INTERNAL; }
    /* factors */
    if (sqlite3_prepare_v2(d->db, "SELECT factor, key, levels FROM factors ORDER BY factor, rowid",
                           -1, &s, NULL) != SQLITE_OK)
        goto sqlerr;
    int cap = 0;
    while (sqlite3_step(s) == SQLITE_ROW) {
        if (t->nkeys == cap) {
            cap = cap ? 2 * cap : 8;
            kx_studydb_key *k = realloc(t->key, sizeof *k * (size_t)cap);
            if (!k) goto oom;
            t->key = k;
        }
        kx_studydb_key *k = &t->key[t->nkeys++];
        k->factor = sqlite3_column_int(s, 0);
        snprintf(k->key, sizeof k->key, "%s", sqlite3_column_text(s, 1)
                                                  ? (const char *)sqlite3_column_text(s, 1) : "");
        k->levels = (long)sqlite3_column_int64(s, 2);
    }
    sqlite3_finalize(s);
    s = NULL;
    /* variants with their runs row */
    size_t p = (size_t)snprintf(sql, SQL_MAX, "SELECT v.variant_id, v.dir, r.status, r.reason, "
                                "r.exit_code, r.run_dir, r.wall_time_s");
    for (int k = 0; k < t->nkeys; k++) {
        char id[600];
        ident(t->key[k].key, id, sizeof id);
        if (p < SQL_MAX) p += (size_t)snprintf(sql + p, SQL_MAX - p, ", v.%s", id);
    }
    if (p < SQL_MAX)
        p += (size_t)snprintf(sql + p, SQL_MAX - p,
                              " FROM variants v LEFT JOIN runs r ON r.variant_id = v.variant_id "
                              "ORDER BY v.variant_id");
    if (p >= SQL_MAX) { snprintf(err, errsz, "study.sqlite: too many factor keys"); goto fail; }
    if (sqlite3_prepare_v2(d->db, sql, -1, &s, NULL) != SQLITE_OK) goto sqlerr;
    size_t rcap = 0;
    while (sqlite3_step(s) == SQLITE_ROW) {
        if (t->nrows == rcap) {
            rcap = rcap ? 2 * rcap : 64;
            kx_studydb_row *r = realloc(t->row, sizeof *r * rcap);
            if (!r) goto oom;
            t->row = r;
        }
        kx_studydb_row *w = &t->row[t->nrows++];
        memset(w, 0, sizeof *w);
        w->id = (long)sqlite3_column_int64(s, 0);
        snprintf(w->dir, sizeof w->dir, "%s",
                 sqlite3_column_text(s, 1) ? (const char *)sqlite3_column_text(s, 1) : "");
        if (sqlite3_column_text(s, 2))
            snprintf(w->status, sizeof w->status, "%s", (const char *)sqlite3_column_text(s, 2));
        w->reason = col_dup(s, 3);
        w->exit_code = sqlite3_column_type(s, 4) == SQLITE_NULL ? -1 : sqlite3_column_int(s, 4);
        w->run_dir = col_dup(s, 5);
        w->wall_time_s = col_num(s, 6);
        w->peak_knee_deg = NAN;
        w->text = calloc((size_t)t->nkeys + 1, sizeof *w->text);
        w->num = calloc((size_t)t->nkeys + 1, sizeof *w->num);
        w->fig = malloc(sizeof *w->fig * (size_t)t->nfigs);
        if (!w->text || !w->num || !w->fig) goto oom;
        for (int i = 0; i < t->nfigs; i++) w->fig[i] = NAN;
        for (int k = 0; k < t->nkeys; k++) {
            w->text[k] = col_dup(s, 7 + k);
            if (!w->text[k] && sqlite3_column_type(s, 7 + k) != SQLITE_NULL) goto oom;
            w->num[k] = col_num(s, 7 + k);
        }
    }
    sqlite3_finalize(s);
    s = NULL;
    /* summary rows */
    unsigned char present[KX_STUDYDB_MAX_COLS];
    if ((rc = summary_cols_present(d, present, err, errsz)) != KX_OK) goto fail;
    p = (size_t)snprintf(sql, SQL_MAX, "SELECT variant_id");
    for (int i = 0; i < t->nfigs; i++)   /* NULL for a column an older database lacks */
        p += (size_t)snprintf(sql + p, SQL_MAX - p, present[i] ? ", %s" : ", NULL AS %s",
                              kx_studydb_summary_cols[i].name);
    snprintf(sql + p, SQL_MAX - p, " FROM summary");
    if (sqlite3_prepare_v2(d->db, sql, -1, &s, NULL) != SQLITE_OK) goto sqlerr;
    while (sqlite3_step(s) == SQLITE_ROW) {
        kx_studydb_row *w = row_of(t, sqlite3_column_int64(s, 0));
        if (!w) continue;
        w->has_summary = 1;
        for (int i = 0; i < t->nfigs; i++) {
            if (kx_studydb_summary_cols[i].numeric) {
                w->fig[i] = col_num(s, 1 + i);
            } else if (!strcmp(kx_studydb_summary_cols[i].name, "stop_cause")) {
                w->stop_cause = col_dup(s, 1 + i);
            }
        }
    }
    sqlite3_finalize(s);
    s = NULL;
    /* the highest commanded knee angle of each variant's phases */
    if (sqlite3_prepare_v2(d->db, "SELECT variant_id, MAX(knee_hi_deg) FROM phases "
                           "GROUP BY variant_id", -1, &s, NULL) != SQLITE_OK)
        goto sqlerr;
    while (sqlite3_step(s) == SQLITE_ROW) {
        kx_studydb_row *w = row_of(t, sqlite3_column_int64(s, 0));
        if (w) w->peak_knee_deg = col_num(s, 1);
    }
    sqlite3_finalize(s);
    s = NULL;
    if (sqlite3_prepare_v2(d->db, "SELECT software FROM runs WHERE software IS NOT NULL "
                           "GROUP BY software ORDER BY COUNT(*) DESC LIMIT 1", -1, &s, NULL) ==
        SQLITE_OK) {
        if (sqlite3_step(s) == SQLITE_ROW && sqlite3_column_text(s, 0))
            snprintf(t->software, sizeof t->software, "%s", (const char *)sqlite3_column_text(s, 0));
        sqlite3_finalize(s);
        s = NULL;
    }
    free(sql);
    return KX_OK;
oom:
    snprintf(err, errsz, "out of memory reading the study");
    rc = KX_INTERNAL;
    goto fail;
sqlerr:
    rc = sqlfail(d, "reading the study", err, errsz);
fail:
    if (s) sqlite3_finalize(s);
    free(sql);
    kx_studydb_table_free(t);
    return rc;
}
