/*
** kx_studydb — a study's folder and its database, study.sqlite (schema in
** studies/README.md): one folder per variant (DIR/v000001, ...) holding the
** output of a plain `kneexo run` (child.log, exit_code, the run directory),
** and the tables variants, runs, phases, summary filled from those folders.
**
** One process writes the database at a time: kx_studydb_open takes an
** exclusive lock on DIR/study.lock (refused when another study process
** holds it), the database is in WAL mode and every collected variant is one
** transaction, so an interrupted study leaves a consistent database.  A
** folder holds one study: opening it for a study whose variants differ from
** those recorded is refused.
*/
#ifndef KX_STUDYDB_H
#define KX_STUDYDB_H

#include <stddef.h>
#include <stdio.h>
#include "kx_study.h"
#include "kx_study_cols.h"

#define KX_STUDYDB_SCHEMA_VERSION 3   /* 2: summary.stroke_*_mm; 3: the patient, forward-reference,
                                         ** peak reference force and drive figures */


/* What a variant's folder says. */
enum kx_variant_state {
    KX_VARIANT_PENDING,        /* nothing yet (or an unfinished run) */
    KX_VARIANT_FINAL,          /* a run.json with status complete or stopped */
    KX_VARIANT_FAILED          /* ran and failed, or refused: run again on resume */
};

typedef struct kx_studydb kx_studydb;

/* Opens (creating) DIR/study.sqlite for study st: lock, schema, the study's
** identity checked or recorded, the variants table filled.  KX_OK, or an
** enum kx_status with the message: KX_IO (the folder, the lock file or the
** database cannot be made or written), KX_BAD_INPUT (another study in DIR,
** locked by another process), KX_INTERNAL (out of memory). */
int kx_studydb_open(const char *dir, const kx_study *st, kx_studydb **db,
                    char *err, size_t errsz);

/* Opens an existing study folder's database (collect, summary, status):
** with the lock if `lock` (a writer), read-only otherwise.  The same
** statuses (KX_BAD_INPUT also: no study, an incomplete one, there). */
int kx_studydb_open_dir(const char *dir, int lock, kx_studydb **db,
                        char *err, size_t errsz);

/* Number of variants recorded. */
size_t kx_studydb_nvariants(const kx_studydb *db);

/* The folder of variant v: DIR/v000001. */
void kx_studydb_variant_dir(const char *dir, size_t v, char *buf, size_t bufsz);

/* The state of variant v from its folder (no database access). */
int kx_studydb_state(const char *dir, size_t v);

/* Reads variant v's folder and writes its runs/phases/summary rows (one
** transaction, replacing earlier rows).  *state gets the folder's state,
** status (if not NULL, 32 bytes) the runs.status written.  0, or -1. */
int kx_studydb_collect(kx_studydb *db, size_t v, int *state, char *status,
                       char *err, size_t errsz);

/* Fills the given array (nvariants + 1 entries, index = variant id) with 1
** for the variants whose runs row is final (complete/stopped). */
int kx_studydb_final(kx_studydb *db, unsigned char *final, char *err, size_t errsz);

/* A study table value (name, base, ...) into buf; "" when absent. */
void kx_studydb_meta(kx_studydb *db, const char *key, char *buf, size_t bufsz);

/* Prints the per-factor-level summary (worst peak force, worst margin,
** stops and why) to out. */
int kx_studydb_print_summary(kx_studydb *db, FILE *out, char *err, size_t errsz);

/* Counts of runs rows per status into the given variables (any may be NULL). */
int kx_studydb_counts(kx_studydb *db, size_t *complete, size_t *stopped, size_t *failed,
                      char *err, size_t errsz);

/* ------------------------------------------------------------------ */
/* The whole study, read for its report (report/kx_report_study.c).    */

/* A factor column of the variants table (a population factor sets two). */
typedef struct kx_studydb_key {
    char key[KX_OVERRIDE_PATH_MAX];   /* the --set key path, e.g. patient.height_m */
    int factor;                /* factors.factor, 0-based */
    long levels;               /* factors.levels: the factor's number of levels */
} kx_studydb_key;

/* One variant with its runs and summary rows (what the database holds). */
typedef struct kx_studydb_row {
    long id;                   /* variant_id, 1..n */
    char dir[32];              /* variants.dir, v000001 */
    char status[16];           /* runs.status; "" when not collected (pending) */
    char *reason;              /* runs.reason, NULL when none */
    char *run_dir;             /* runs.run_dir (relative to the study folder), or NULL */
    int exit_code;             /* runs.exit_code, -1 when NULL */
    double wall_time_s;        /* runs.wall_time_s, NaN when NULL */
    char **text;               /* per key: the value as the database renders it */
    double *num;               /* per key: the value, NaN when it is text or NULL */
    int has_summary;           /* a summary row exists */
    double *fig;               /* per kx_studydb_summary_cols entry: NaN when NULL or text */
    char *stop_cause;          /* summary.stop_cause, NULL when none */
    double peak_knee_deg;      /* MAX(phases.knee_hi_deg) of the variant, NaN when none */
} kx_studydb_row;

typedef struct kx_studydb_table {
    char name[200], base[1024], combine[16], created_utc[40], software[64];
    int nkeys;
    kx_studydb_key *key;
    size_t nrows;
    kx_studydb_row *row;       /* in variant_id order */
    int nfigs;                 /* entries of kx_studydb_summary_cols */
} kx_studydb_table;

/* Reads the factors, variants, runs, summary (and the phases' highest
** knee_hi_deg) into t.  A kx_status with the message (t left empty on
** failure): SQLite's cause (the disk: KX_IO), KX_BAD_INPUT for a database
** that is not a study's, KX_INTERNAL out of memory. */
int kx_studydb_read(kx_studydb *db, kx_studydb_table *t, char *err, size_t errsz);
void kx_studydb_table_free(kx_studydb_table *t);
/* The index of a summary column in kx_studydb_summary_cols, or -1. */
int kx_studydb_col_index(const char *name);

void kx_studydb_close(kx_studydb *db);

#endif
