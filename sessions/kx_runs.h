/*
** kx_runs — the run directories of a runs folder, listed once: every entry
** DIR/NAME that holds a run.json, except hidden entries (".NAME": a run
** directory being made, temporaries) and the latest link (kx_latest.h),
** which is the newest run a second time.  Every place that lists the runs
** of a folder (report --patient, a study's newest run) goes through here.
*/
#ifndef KX_RUNS_H
#define KX_RUNS_H

#include <stddef.h>

typedef struct kx_run_list {
    int n;
    char **dir;          /* "RUNS_DIR/NAME", in name order (kx_log names by time) */
} kx_run_list;

/* Lists runs_dir.  run.json need only exist here (a caller that reads it
** refuses one that is not a regular file).  Returns 0 (n may be 0), or -1
** with "RUNS_DIR: reason" in err (the folder cannot be read, a path too
** long, out of memory); out is then empty. */
int kx_runs_list(const char *runs_dir, kx_run_list *out, char *err, size_t errsz);
void kx_runs_free(kx_run_list *list);

#endif
