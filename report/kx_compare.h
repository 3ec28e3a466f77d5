/*
** kx_compare — compares a run directory with a golden log (written by
** kx_golden).
**
** A golden log (tests/golden/NAME/) is a run directory cut down:
**   samples.csv  the run's header and every Nth row (plus the last), copied
**                verbatim;
**   events.csv   the run's events, verbatim;
**   run.json     the result part of the run's run.json only: status,
**                safety_stop, simulated_s, steps, mlcp_fallbacks, warnings,
**                summary (no wall time, paths, dates or script text).
**
** Comparison (kx_compare_runs):
**   rows     aligned by t_s: every golden time must be a run time within
**            KX_COMPARE_T_ALIGN s (a missing time is a mismatch; extra run rows
**            are fine, so a run at another log rate still compares);
**   columns  every golden column must be in the run; a sample passes when
**            |run - golden| <= abs + rel * |golden| (NaN equals only NaN);
**            run columns the golden lacks are not compared;
**   events   the same kinds and phases in the same order, the same detail
**            text, times within the "events" tolerance;
**   result   status, safety stop cause (and its time), steps, MLCP
**            fallbacks, the number of warnings, simulated time, and every
**            number of the summary (tolerance by the key's unit suffix; the
**            summary only when the run logged at the golden's source rate,
**            since it is computed from the logged samples).
** Tolerances default by column family (kx_compare_default_tol) and can be
** overridden per name.
*/
#ifndef KX_COMPARE_H
#define KX_COMPARE_H

#include <stddef.h>
#include <stdio.h>
#include "kx_runread.h"

#define KX_COMPARE_T_ALIGN 1e-9      /* s: row alignment by t_s */
#define KX_COMPARE_MAX_TOL 64

typedef struct kx_compare_tol {
    double abs, rel;             /* passes when |a - b| <= abs + rel * |b| */
} kx_compare_tol;

/* Overrides: name is a golden column, "events" (event and stop times, s),
** or "summary.KEY" (every summary number whose key is KEY). */
typedef struct kx_compare_opts {
    int ntol;
    struct { char name[64]; kx_compare_tol tol; } tol[KX_COMPARE_MAX_TOL];
} kx_compare_opts;

typedef struct kx_compare_col {
    char name[64];
    kx_compare_tol tol;
    int missing;                 /* 1: the column is not in the run */
    long n;                      /* samples compared */
    long nbad;                   /* samples out of tolerance */
    double first_t, first_run, first_gold;   /* first sample out of tolerance */
    double max_diff, max_t, max_run, max_gold;   /* largest |run - golden| */
} kx_compare_col;

/* A mismatch outside the sample columns (times, events, result). */
typedef struct kx_compare_item {
    char name[96];               /* "t_s", "events", "status", "summary.total.peak_force_N" */
    char what[480];
} kx_compare_item;

typedef struct kx_compare_report {
    long golden_rows, run_rows;
    long missing_times;          /* golden times absent from the run */
    int ncols;
    kx_compare_col col[KX_RUNREAD_MAX_COLS];
    int extra_cols;              /* run columns not in the golden */
    int golden_events, run_events;
    int summary_values;          /* summary numbers compared */
    double summary_rate_run, summary_rate_golden;   /* log rates, Hz, set when
                                    they differ: the summary is not compared */
    int nitems, cap_items;
    kx_compare_item *items;
    int nmismatch;               /* failing columns + items */
} kx_compare_report;

/* The default tolerance for a column or summary key, by name. */
kx_compare_tol kx_compare_default_tol(const char *name);

/*
** Parses a --tol value "NAME=ABS,REL" (or "NAME=ABS": REL 0) into opts.
** Returns 0, or -1 with the reason (a malformed spec, a negative or
** non-finite number, too many overrides).  Whether NAME exists is checked
** by kx_compare_runs.
*/
int kx_compare_parse_tol(const char *spec, kx_compare_opts *opts, char *err, size_t errsz);

/*
** Compares run with golden.  Returns 0 with the report filled (mismatches
** counted in rep->nmismatch), or -1 on bad input: an override naming
** nothing in the golden, a run.json missing or not valid JSON ("DIR/run.json:
** LINE: ..."), a golden without status.  Free the report with
** kx_compare_report_free.
*/
int kx_compare_runs(const kx_run_data *run, const kx_run_data *golden,
                    const kx_compare_opts *opts, kx_compare_report *rep,
                    char *err, size_t errsz);
void kx_compare_report_free(kx_compare_report *rep);

/*
** Prints the report: a table (one line per column), the events, the result,
** then one line per failing column or item, "MISMATCH NAME ...", and last
** "RESULT: PASS" or "RESULT: FAIL (N mismatches)".
*/
void kx_compare_print(FILE *f, const kx_run_data *run, const kx_run_data *golden,
                      const kx_compare_report *rep);

/* Golden logs are written by kx_golden.h. */

#endif
