/*
** kx_report_study — the page of a study folder (issue 15): a folder made
** by `kneexo study` holding study.sqlite (studies/kx_studydb.h reads it).
**
** One self-contained HTML page like the run pages (report/kx_report.h):
**   the study      name, base script, combine, created, software;
**   run status     counts per status (complete, stopped, refused, failed,
**                  interrupted, not run) with the kinds of reason;
**   factors        each factor key, its number of levels, its values (or
**                  their range), how many variants take each level;
**   worst cases    the highest peak force, the smallest margin (10 each),
**                  every stop and failure with its time and cause, each
**                  naming its run directory and linking to its report.html
**                  when the run has one;
**   scatter plots  a summary figure (chosen on the page: peak force, RMS
**                  force, margin, peak commanded knee, ...) against each
**                  factor, drawn by the page's own script;
**   all variants   (up to KX_REPORT_STUDY_MAX_TABLE) their values and
**                  figures.
** Numbers are printed with 6 significant digits in elements carrying
** data-key="vID.COLUMN" (a summary column of variant ID),
** "count.STATUS" and "factor[K].levels", so a test can compare them with
** the database.
*/
#ifndef KX_REPORT_STUDY_H
#define KX_REPORT_STUDY_H

#include <stddef.h>
#include "kx_report.h"

#define KX_REPORT_STUDY_WORST 10            /* rows of each worst-case table */
#define KX_REPORT_STUDY_MAX_STOPS 200       /* stops and failures listed */
#define KX_REPORT_STUDY_MAX_TABLE 5000      /* variants in the full table */

/* The page of the study in study_dir into out_path.  KX_OK, or an enum
** kx_status with err (as kx_report_run's). */
int kx_report_study(const char *study_dir, const char *out_path, kx_report_stats *st,
                    char *err, size_t errsz);

#endif
