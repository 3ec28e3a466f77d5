/*
** kx_plot — figures of a run directory, drawn by gnuplot (pngcairo and svg
** terminals) from a generated script: the paper's figs. 5/6 (B joint force),
** 9/10 (point I), the actuator's force and power against the device limit,
** the knee commanded and achieved, the Bullet - reference differences, and
** (when the run has full gait cycles, report/kx_cycles.h) cycles: knee and
** actuator force against % of the gait cycle, each phase's mean +- 1 SD.
**
** One gnuplot process draws every figure.  Its data go to a temporary file
** in the output folder (decimated by default to one bucket of samples a
** pixel column, written as the bucket's minimum and maximum, so a column
** shows the range its samples cover and never aliases) and the script to
** another; both are removed afterwards.  Phase starts are grey dashed
** vertical lines with the phase names above the top panel; a safety stop is
** a red line with its cause, and the samples after it (stopping, held) are
** shaded light red.  Live control changes are dotted orange lines.  Phase
** names that would pass the image's right edge end at their line instead.
*/
#ifndef KX_PLOT_H
#define KX_PLOT_H

#include <stddef.h>
#include "kx_runread.h"
#include "kx_path.h"

enum { KX_PLOT_PNG = 1, KX_PLOT_SVG = 2 };

/* The largest |value| plotted (any column, in its unit); beyond it the run
** is refused as bad data (gnuplot cannot scale axes there). */
#define KX_PLOT_MAX_ABS 1e9


typedef struct kx_plot_opts {
    int width, height;         /* pixels (the SVG's size too); 0: 1200 x 800 */
    int formats;               /* KX_PLOT_PNG | KX_PLOT_SVG; 0: both */
    long max_points;           /* per trace in the data file; 0: one min/max
                                  bucket a pixel column (every sample when
                                  there are at most two a column) */
    const char *gnuplot;       /* program, looked up in PATH; NULL: "gnuplot" */
    const volatile int *interrupt;  /* nonzero (a signal's number): gnuplot is
                               ** killed and reaped, temporaries removed,
                               ** nothing written (KX_INTERNAL; the caller
                               ** knows its flag) */
} kx_plot_opts;

typedef struct kx_plot_result {
    int nfiles;
    char files[16][KX_PATH_MAX];  /* the figures written, in order */
    long points_per_trace;     /* the most points any trace got */
    long bucket;               /* rows per min/max bucket (1: every sample) */
    long plot_px;              /* pixel columns of a panel */
    double data_s, gnuplot_s;  /* wall time writing the data, running gnuplot */
} kx_plot_result;

/* One trace of one figure, with its colour (0xRRGGBB). */
typedef struct kx_plot_trace_info {
    const char *figure;        /* file name without extension: "b_force" */
    const char *label;         /* the key's text */
    unsigned rgb;
    int dashed;                /* 1: dashed (reference, commanded, limit) */
} kx_plot_trace_info;

/* Colours of the markers (not traces). */
#define KX_PLOT_RGB_PHASE 0x7F7F7Fu   /* phase start lines and names */
#define KX_PLOT_RGB_STOP  0xE41A1Cu   /* safety stop line and label */
#define KX_PLOT_RGB_CONTROL 0xE67700u /* live control changes (dotted) */
#define KX_PLOT_RGB_ROUNDING 0x404040u /* the log's rounding level (validation) */

/* Every trace of every figure, in drawing order. */
const kx_plot_trace_info *kx_plot_traces(int *n);
/* The figures' names ("b_force", ...), in order. */
const char *const *kx_plot_figures(int *n);

/* Writes every figure of run into out_dir (created if missing) as
** NAME.png and/or NAME.svg.  Returns KX_OK, or an enum kx_status with the
** message (gnuplot's own stderr when it fails): KX_BAD_INPUT (the run lacks
** a column or samples, a value too large to plot, an output folder name too
** long), KX_IO (the output folder or a temporary file), KX_INTERNAL
** (gnuplot missing, failing or writing nothing; an interrupt). */
int kx_plot_write(const kx_run_data *run, const char *out_dir, const kx_plot_opts *opts,
                  kx_plot_result *res, char *err, size_t errsz);

#endif
