/*
** kx_runread — reads a run directory back: samples.csv (columns by name),
** events.csv and run.json.  Used by render, snapshot, plot, compare and
** summary.  Every refusal names the file and line.
*/
#ifndef KX_RUNREAD_H
#define KX_RUNREAD_H

#include <stddef.h>
#include "kx_path.h"
#include "kx_design.h"

#define KX_RUNREAD_MAX_COLS 64

typedef struct kx_run_event {
    double t;
    char kind[32];
    char phase[160];
    char detail[400];
} kx_run_event;

typedef struct kx_run_data {
    char dir[KX_PATH_MAX];
    int ncols;
    char *col_name[KX_RUNREAD_MAX_COLS];
    long nrows;
    double *col[KX_RUNREAD_MAX_COLS];    /* col[j][i], row i; NaN for "nan" */
    int nevents;
    kx_run_event *events;
    char *json_text;                      /* run.json, NUL-terminated (NULL if absent) */
    /* a few fields of run.json, for convenience */
    char status[32];
    char session[160];
    double max_force;                     /* N, the device limit of the run */
    double knee_min, knee_max;            /* deg */
    double height, mass;                  /* patient, m, kg */
    int limb_load;
    unsigned design_given;                /* run.json design: bit i = kx_design_key[i] given */
    double design_mm[KX_NDESIGN];         /* its values, mm */
    int nphases;
    char (*phase_name)[160];              /* nphases names */
    char note[2 * 4096 + 256];            /* what was forgiven (a torn last row), or "" */
} kx_run_data;

/* Loads RUN_DIR/samples.csv, events.csv and run.json.  Returns a kx_status
** (kx_base.h) with the reason ("RUN_DIR/samples.csv:12: ..."): KX_BAD_INPUT
** for a folder that is no run directory or a file that does not parse,
** KX_IO when reading fails (the disk), KX_INTERNAL out of memory.  A file that ends in a
** torn row (a run killed or out of space while writing) loses that row,
** and out->note says so: the caller shows it. */
int kx_runread_load(const char *dir, kx_run_data *out, char *err, size_t errsz);
void kx_runread_free(kx_run_data *d);

/*
** Outputs of commands that read a run (render, snapshot, plot) go beside its
** records, never over them: returns -1 with the reason when path names a
** run.json, samples.csv or events.csv in a folder that holds a run.json (a
** run directory or a golden), else 0.
*/
int kx_runread_output_check(const char *path, char *err, size_t errsz);

/* Column index by name, or -1. */
int kx_runread_col(const kx_run_data *d, const char *name);

/* Row index of the last sample with t_s <= t (clamped to the data). */
long kx_runread_row_at(const kx_run_data *d, double t);

#endif
