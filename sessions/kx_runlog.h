/*
** kx_runlog — a run's log: the sample rows of samples.csv, the events, and
** run.json (status, the script and its SHA-256, the model, the settings, the
** summaries).  Also the summary table printed after a run and by
** `kneexo summary`.
*/
#ifndef KX_RUNLOG_H
#define KX_RUNLOG_H

#include <stdio.h>
#include "kx_log.h"
#include "kx_runner.h"
#include "kx_session.h"

/* The header of samples.csv (units in the names). */
extern const char kx_runlog_header[];
/* The header for the model's drive: kx_runlog_header, plus the drive's
** columns with a non-ideal drive (issue 13). */
const char *kx_runlog_header_for(const kx_model *m);

/* The gait phase in percent [0, 100) of u (cycles): 100 (u - floor(u)). */
double kx_runlog_gait_pct(double u);

/* Formats one sample as a samples.csv row. */
void kx_runlog_row(const kx_run_sample *s, char *buf, size_t bufsz);

/* A sink writing to a kx_log (ud = kx_runlog_ctx). */
typedef struct kx_runlog_ctx {
    kx_log *log;
    const kx_script *script;
    int tty;                 /* progress bar on stderr */
    double wall0;
    const char *label;
} kx_runlog_ctx;
void kx_runlog_sink(kx_runlog_ctx *ctx, kx_run_sink *sink);

/* run.json text (caller frees) for a run, finished or not (r may be NULL
** for the "incomplete" record written at the start). */
char *kx_runlog_json(const kx_session *s, const kx_runner *r, const char *status,
                     const char *run_dir, double wall_s, const char *failure);

/* Prints the summary table of a run.json document (text) to f; returns -1
** if it cannot be parsed. */
int kx_runlog_print_summary(FILE *f, const char *json_text, char *err, size_t errsz);

#endif
