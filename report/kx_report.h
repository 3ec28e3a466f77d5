/*
** kx_report — one self-contained HTML page per run, per comparison of runs
** and per patient's course of sessions (issue 15); a study's page is
** report/kx_report_study.h.
**
** The page holds everything it shows: the text and tables as HTML, the
** figures' data as one JSON element, dense overlays as PNG data: URLs, the
** run's video (video.mp4, when present) as a data: URL, and the page's own
** JavaScript and CSS (report/kx_report.js, .css, compiled in).  Nothing is
** fetched: it opens from a USB stick.
**
**   run page      session, patient, device, status (a safety stop's cause
**                 and time in red at the top), the summary per phase with
**                 units, per-cycle views (kx_cycles: every full cycle of a
**                 phase rasterised faintly, mean +- SD), per-cycle trends
**                 over the session, time series (min/max per bucket of
**                 b0 = 2^k samples, at most KX_REPORT_MAX_BUCKETS buckets a
**                 series, quantised to 16 bits; the page builds a min/max
**                 pyramid from them and draws min/max per pixel column),
**                 Bullet-vs-reference figures, events, video, the stills
**                 `kneexo snapshot` left in the run directory.
**   comparison    the runs' summaries side by side with signed differences
**                 to the first run, their per-cycle means overlaid, notes
**                 where model, script or software differ.
**   patient page  the runs under a folder whose run.json has patient.id =
**                 ID, in time order, with summaries and key figures across
**                 sessions.
**
** The summary numbers are printed with 6 significant digits in elements
** carrying data-key="total.peak_force_N" (or "phases[i].KEY"), so a test
** can find them.
*/
#ifndef KX_REPORT_H
#define KX_REPORT_H

#include <stddef.h>

#define KX_REPORT_MAX_BUCKETS 65536
#define KX_REPORT_MAX_RUNS 8
#define KX_REPORT_MAX_STILLS 8     /* snapshot_T.png stills embedded, the earliest */

typedef struct kx_report_stats {
    size_t bytes;              /* the page's size */
    long samples;              /* rows read (all runs) */
    int cycles, full_cycles;   /* of the (first) run */
    int series;                /* time series embedded */
    int runs;                  /* runs on the page */
    size_t video_bytes;        /* the embedded video, 0 if none */
    double read_s, build_s, write_s;   /* wall time of each stage */
} kx_report_stats;

/* The report of one run into out_path.  Returns KX_OK, or an enum kx_status
** with err: KX_BAD_INPUT (a run directory missing or unreadable), KX_IO (the
** output file), KX_INTERNAL (out of memory).  So do the others. */
int kx_report_run(const char *run_dir, const char *out_path, kx_report_stats *st,
                  char *err, size_t errsz);

/* The comparison of n (2..KX_REPORT_MAX_RUNS) runs. */
int kx_report_compare(int n, const char *const *run_dirs, const char *out_path,
                      kx_report_stats *st, char *err, size_t errsz);

/* The runs directly under runs_dir whose run.json's patient.id is id, in
** the order of their start time.  No run of that patient is
** KX_BAD_INPUT. */
int kx_report_patient(const char *id, const char *runs_dir, const char *out_path,
                      kx_report_stats *st, char *err, size_t errsz);

#endif
