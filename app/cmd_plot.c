/*
** kneexo plot RUN_DIR [--out DIR] [--size WxH] [--format png|svg|both]
**                     [--max-points N] [--quiet]
** The run's figures (kx_plot.h), by default into RUN_DIR/plots/.  Prints
** each file written, one a line; a line of timing on stderr unless --quiet.
*/
#include "kx_args.h"
#include "kx_cmd.h"
#include "kx_path.h"
#include "kx_plot.h"
#include "kx_signal.h"
#include "kx_runread.h"

#include <stdio.h>
#include <string.h>

int kx_cmd_plot(int argc, char **argv)
{
    const char *dir = NULL, *out = NULL;
    kx_plot_opts o = { 1200, 800, KX_PLOT_PNG | KX_PLOT_SVG, 0, NULL, NULL };
    int quiet = 0;
    char err[KX_MSG_MAX];
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--out")) {
            if (!v || !*v) return kx_cmd_fail("plot", KX_EXIT_USAGE, "--out: missing folder");
            out = v;
            i++;
        } else if (!strcmp(a, "--size")) {
            if (kx_arg_size(a, v, 200, 8000, &o.width, &o.height, err, sizeof err) != 0)
                return kx_cmd_fail("plot", KX_EXIT_USAGE, err);
            i++;
        } else if (!strcmp(a, "--format")) {
            if (v && !strcmp(v, "png")) o.formats = KX_PLOT_PNG;
            else if (v && !strcmp(v, "svg")) o.formats = KX_PLOT_SVG;
            else if (v && !strcmp(v, "both")) o.formats = KX_PLOT_PNG | KX_PLOT_SVG;
            else {
                snprintf(err, sizeof err, "--format: '%s' is not png, svg or both",
                         v ? v : "");
                return kx_cmd_fail("plot", KX_EXIT_USAGE, err);
            }
            i++;
        } else if (!strcmp(a, "--max-points")) {
            long n;
            if (kx_arg_int(a, v, 100, 10000000, &n, err, sizeof err) != 0)
                return kx_cmd_fail("plot", KX_EXIT_USAGE, err);
            o.max_points = n;
            i++;
        } else if (!strcmp(a, "--quiet")) {
            quiet = 1;
        } else if (a[0] == '-' && a[1]) {
            return kx_cmd_unknown_option("plot", a);
        } else if (!dir) {
            dir = a;
        } else {
            return kx_cmd_fail("plot", KX_EXIT_USAGE, "more than one run directory given");
        }
    }
    if (!dir)
        return kx_cmd_fail("plot", KX_EXIT_USAGE,
                           "usage: kneexo plot RUN_DIR [--out DIR] [--size WxH] "
                           "[--format png|svg|both]");
    kx_run_data d;
    int rs = kx_runread_load(dir, &d, err, sizeof err);
    if (rs != KX_OK) return kx_cmd_fail("plot", kx_cmd_exit_code(rs), err);
    if (d.note[0]) fprintf(stderr, "kneexo plot: note: %s\n", d.note);
    char outbuf[KX_PATH_MAX];
    if (!out) {
        if (kx_path_fmt(outbuf, sizeof outbuf, err, sizeof err, "%s/plots", dir) != 0) {
            kx_runread_free(&d);
            return kx_cmd_fail("plot", KX_EXIT_USAGE, err);
        }
        out = outbuf;
    }
    kx_plot_result r;
    kx_signal_install();
    o.interrupt = &kx_signal_caught;
    int rc = kx_plot_write(&d, out, &o, &r, err, sizeof err);
    long nrows = d.nrows;
    kx_runread_free(&d);
    if (rc != KX_OK)
        return kx_cmd_fail("plot", kx_signal_caught ? kx_signal_exit_code()
                                                    : kx_cmd_exit_code(rc), err);
    for (int i = 0; i < r.nfiles; i++) printf("%s\n", r.files[i]);
    if (!quiet)
        fprintf(stderr, "kneexo plot: %d files from %ld samples (at most %ld points a trace) "
                "in %.2f s (data %.2f s, gnuplot %.2f s)\n", r.nfiles, nrows,
                r.points_per_trace, r.data_s + r.gnuplot_s, r.data_s, r.gnuplot_s);
    return kx_cmd_finish_stdout("plot");
}
