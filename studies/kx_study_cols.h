/*
** kx_study_cols — the figures a study records of each run: the columns of
** study.sqlite's summary table (kx_studydb), which a study file's outputs
** and objectives name (kx_study).  Apart from both so that kx_study and
** kx_studydb depend on it and kx_studydb on kx_study, never the other way.
*/
#ifndef KX_STUDY_COLS_H
#define KX_STUDY_COLS_H

/* A summary column: its name (unit in the name), whether it is a number and,
** for the figures copied as they are, their path in run.json ("summary.drive.
** peak_winding_temp_C"; NULL for the others).  NULL in the table when the run
** lacks the figure (no drive, no forward reference). */
typedef struct kx_studydb_col { const char *name; int numeric; const char *src; } kx_studydb_col;
extern const kx_studydb_col kx_studydb_summary_cols[];   /* NULL-terminated */
/* At most this many (the terminator included; checked where the table is). */
#define KX_STUDYDB_MAX_COLS 128

/* Whether name is a numeric summary column (an output or objective a study
** file may name). */
int kx_study_output_known(const char *name);

#endif
