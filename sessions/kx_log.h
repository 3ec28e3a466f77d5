/*
** kx_log — a run's directory and its files, written as the run goes.
**
**   OUT/<UTC yyyymmddThhmmssZ>-<session>-<6 hex>/
**       samples.csv   one row per logged sample, header with units
**       events.csv    t_s,kind,phase,detail
**       run.json      status and summary (written by the caller through
**                     kx_log_write_json: first "incomplete", at the end the
**                     final status; each write is atomic, tmp + rename)
**
** The directory is created with mkdir, which fails if it exists: a clash
** (two runs in the same second with the same suffix) retries with a new
** random suffix, so runs never overwrite each other.  Rows are buffered and
** written with write(2) in blocks of whole rows (256 KiB), so a run killed
** at any moment leaves a CSV whose every line is complete; a write that
** fails part-way (a full disk) truncates the file back to its last whole
** row.  A log that cannot create its files removes its directory.  Memory does not grow with the
** run's length.  Every fallible call returns an enum kx_status (kx_base.h)
** with its message in err: KX_IO for what the system refuses (a full disk,
** an unwritable folder: the path and the system's reason), KX_BAD_INPUT for
** an output folder whose path is too long, KX_INTERNAL for memory and a row
** longer than a block.
*/
#ifndef KX_LOG_H
#define KX_LOG_H

#include <stddef.h>

typedef struct kx_log kx_log;

/* Creates the run directory under out_dir (made if missing, one level) and
** opens samples.csv and events.csv with their headers.  The directory's
** path is returned in dir. */
int kx_log_open(const char *out_dir, const char *session, const char *sample_header,
                kx_log **out, char *dir, size_t dirsz, char *err, size_t errsz);

/* KX_OK if a run directory and its files fit under out_dir (KX_PATH_MAX);
** else KX_BAD_INPUT with "path too long ..." naming it. */
int kx_log_check_out(const char *out_dir, char *err, size_t errsz);

/* Appends one row (text without the newline) to samples.csv. */
int kx_log_sample(kx_log *l, const char *row, char *err, size_t errsz);

/* Appends an event; detail is quoted for CSV. */
int kx_log_event(kx_log *l, double t, const char *kind, const char *phase,
                 const char *detail, char *err, size_t errsz);

/* Writes everything buffered (rows and events) to the files. */
int kx_log_flush(kx_log *l, char *err, size_t errsz);

/* Replaces run.json with text, atomically (run.json.tmp, fsync, rename). */
int kx_log_write_json(kx_log *l, const char *text, char *err, size_t errsz);

/* Closes and removes the run directory and everything this log made in it
** (for a run that failed before its first sample).  Frees l. */
void kx_log_discard(kx_log *l);

/* Flushes, closes, frees l; returns the first failure on the way. */
int kx_log_close(kx_log *l, char *err, size_t errsz);

/* The run directory. */
const char *kx_log_dir(const kx_log *l);

/* CSV-quotes s into buf (doubling quotes; always quoted). */
void kx_log_csv_quote(const char *s, char *buf, size_t bufsz);

#endif
