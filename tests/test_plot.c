/* kx_plot: runs short_demo and safety_demo, plots them through the API and
** reads the PNGs back: the requested size, each trace's exact colour across
** the plot's width (not just in the key), the phase line, the safety stop
** marker where there was one and nowhere else, the force limit off scale
** (key only) or drawn, the SVGs, no temporary file left, the decimation
** bound, and the failures (gnuplot missing or failing, an unwritable
** folder).
**
** libpng is opened at run time (dlopen) through its simplified API, so the
** test needs no link flag beyond kxapp. */
#define _POSIX_C_SOURCE 200809L
#include "kx_test.h"
#include "kx_base.h"
#include "kx_cmd.h"
#include "kx_plot.h"
#include "kx_runread.h"
#include "kx_session.h"

#include <dirent.h>
#include <dlfcn.h>
#include <png.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static __typeof__(png_image_begin_read_from_file) *p_begin;
static __typeof__(png_image_finish_read) *p_finish;
static __typeof__(png_image_free) *p_free;

static int png_init(void)
{
    void *h = dlopen("libpng16.so.16", RTLD_NOW);
    if (!h) h = dlopen("libpng.so", RTLD_NOW);
    if (!h) return -1;
    p_begin = (__typeof__(p_begin))dlsym(h, "png_image_begin_read_from_file");
    p_finish = (__typeof__(p_finish))dlsym(h, "png_image_finish_read");
    p_free = (__typeof__(p_free))dlsym(h, "png_image_free");
    return p_begin && p_finish && p_free ? 0 : -1;
}

typedef struct img { int w, h; unsigned char *rgb; } img;

static int png_load(const char *path, img *im)
{
    png_image pi;
    memset(&pi, 0, sizeof pi);
    pi.version = PNG_IMAGE_VERSION;
    if (!p_begin(&pi, path)) return -1;
    pi.format = PNG_FORMAT_RGB;
    im->w = (int)pi.width;
    im->h = (int)pi.height;
    im->rgb = malloc(PNG_IMAGE_SIZE(pi));
    if (!im->rgb || !p_finish(&pi, NULL, im->rgb, 0, NULL)) {
        p_free(&pi);
        free(im->rgb);
        return -1;
    }
    return 0;
}

/* Pixels of exactly colour c; the columns and rows they occupy. */
static long count(const img *im, unsigned c, int *ncols, int *nrows)
{
    unsigned char r = (c >> 16) & 255, g = (c >> 8) & 255, b = c & 255;
    char *cols = calloc((size_t)im->w, 1), *rows = calloc((size_t)im->h, 1);
    long n = 0;
    for (int y = 0; y < im->h; y++)
        for (int x = 0; x < im->w; x++) {
            const unsigned char *p = im->rgb + 3 * ((size_t)y * im->w + x);
            if (p[0] == r && p[1] == g && p[2] == b) { n++; cols[x] = 1; rows[y] = 1; }
        }
    *ncols = *nrows = 0;
    for (int x = 0; x < im->w; x++) *ncols += cols[x];
    for (int y = 0; y < im->h; y++) *nrows += rows[y];
    free(cols);
    free(rows);
    return n;
}

static int run_session(const char *yaml, const char *out, char *run_dir, size_t sz)
{
    kx_session s;
    char err[1024];
    if (kx_session_load(yaml, &s, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        kx_session_free(&s);
        return -1;
    }
    int rc = kx_cmd_run_session("test", &s, out, 1, s.script.output.log_rate_hz, run_dir, sz);
    kx_session_free(&s);
    return rc;
}

static int file_has(const char *path, const char *needle)
{
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    char buf[4096];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    return strstr(buf, needle) != NULL;
}

/* Plots run_dir into out and checks every figure; stopped: a safety stop
** expected; limit_drawn: the force limit inside the actuator's range. */
static void check_run(const char *run_dir, const char *out, int stopped, int limit_drawn)
{
    kx_run_data d;
    char err[4096];
    int rc = kx_runread_load(run_dir, &d, err, sizeof err);
    CHECK(rc == 0);
    if (rc != 0) { fprintf(stderr, "%s\n", err); return; }
    kx_plot_opts o = { 1000, 640, 0, 0, NULL, NULL };
    kx_plot_result r;
    rc = kx_plot_write(&d, out, &o, &r, err, sizeof err);
    if (rc != 0) fprintf(stderr, "kx_plot_write: %s\n", err);
    CHECK(rc == KX_OK);
    int nfig;
    const char *const *figs = kx_plot_figures(&nfig);
    CHECK(nfig == 5);
    /* and the per-cycle figure when the run has full cycles (not the
    ** safety demo: stopped inside its first 5 s cycle) */
    CHECK(r.nfiles == 2 * nfig + (stopped ? 0 : 2));
    if (!stopped) {
        char cp[1200];
        snprintf(cp, sizeof cp, "%s/cycles.svg", out);
        CHECK(file_has(cp, "<svg") && file_has(cp, "Per gait cycle: mean"));
    }
    /* one min/max bucket a pixel column; every sample when at most two a column */
    CHECK(r.plot_px > 500 && r.plot_px < 1000);
    if (d.nrows <= 2 * r.plot_px) {
        CHECK(r.bucket == 1);
        CHECK(r.points_per_trace == d.nrows);
    } else {
        CHECK(r.bucket == (d.nrows + r.plot_px - 1) / r.plot_px);
        CHECK(r.points_per_trace <= 2 * r.plot_px + 2 && r.points_per_trace > r.plot_px);
    }
    int ntr;
    const kx_plot_trace_info *tr = kx_plot_traces(&ntr);
    for (int g = 0; g < nfig; g++) {
        char path[1200];
        snprintf(path, sizeof path, "%s/%s.svg", out, figs[g]);
        CHECK(file_has(path, "<svg"));
        snprintf(path, sizeof path, "%s/%s.png", out, figs[g]);
        img im = { 0, 0, NULL };
        CHECK(png_load(path, &im) == 0);
        if (!im.rgb) continue;
        CHECK(im.w == 1000 && im.h == 640);
        for (int t = 0; t < ntr; t++) {
            if (strcmp(tr[t].figure, figs[g])) continue;
            int nc, nr;
            long n = count(&im, tr[t].rgb, &nc, &nr);
            int is_limit = !strcmp(tr[t].label, "device force limit");
            if (is_limit && !limit_drawn) {
                /* off scale: only the key's sample, a few columns */
                CHECK(n > 0 && nc < im.w / 20);
                continue;
            }
            /* across the plot, not only in the key (about 70 % of the width) */
            if (!(nc > im.w / 4))
                fprintf(stderr, "%s: %s #%06X in %d columns (%ld pixels)\n", figs[g],
                        tr[t].label, tr[t].rgb, nc, n);
            CHECK(nc > im.w / 4);
        }
        int nc, nr;
        long red = count(&im, KX_PLOT_RGB_STOP, &nc, &nr);
        if (stopped) CHECK(nr > im.h / 2);      /* the line through both panels */
        else CHECK(red == 0);
        if (!stopped) {
            count(&im, KX_PLOT_RGB_PHASE, &nc, &nr);
            CHECK(nr > im.h / 4);               /* short_demo's second phase (dashed) */
        }
        free(im.rgb);
    }
    /* no temporary file left behind */
    DIR *dir = opendir(out);
    int entries = 0, temps = 0;
    struct dirent *e;
    while (dir && (e = readdir(dir)) != NULL) {
        if (e->d_name[0] == '.' && (!e->d_name[1] || !strcmp(e->d_name, ".."))) continue;
        entries++;
        if (!strncmp(e->d_name, ".kx_plot", 8)) temps++;
    }
    if (dir) closedir(dir);
    CHECK(entries == 2 * nfig + (stopped ? 0 : 2) && temps == 0);
    kx_runread_free(&d);
}

int main(void)
{
    CHECK(png_init() == 0);
    if (!p_begin) return TEST_DONE();
    char tmp[] = "/tmp/kx_test_plot.XXXXXX";
    CHECK(mkdtemp(tmp) != NULL);
    char runs[256], demo[1024], safety[1024], out[1200];
    snprintf(runs, sizeof runs, "%s/runs", tmp);
    CHECK(run_session("sessions/examples/short_demo.yaml", runs, demo, sizeof demo) == 0);
    CHECK(run_session("sessions/examples/safety_demo.yaml", runs, safety, sizeof safety) ==
          KX_EXIT_SAFETY);

    snprintf(out, sizeof out, "%s/demo_plots", tmp);
    check_run(demo, out, 0, 0);
    snprintf(out, sizeof out, "%s/safety_plots/a/b", tmp);   /* created with parents */
    check_run(safety, out, 1, 1);

    kx_run_data d;
    char err[4096];
    CHECK(kx_runread_load(demo, &d, err, sizeof err) == 0);
    kx_plot_result r;
    /* decimation: at most max_points a trace */
    kx_plot_opts o = { 600, 400, KX_PLOT_PNG, 500, NULL, NULL };
    snprintf(out, sizeof out, "%s/small", tmp);
    CHECK(kx_plot_write(&d, out, &o, &r, err, sizeof err) == 0);
    CHECK(r.nfiles == 6);                       /* five figures and cycles */
    CHECK(r.points_per_trace <= 500 && r.points_per_trace > 250);
    img im = { 0, 0, NULL };
    snprintf(out, sizeof out, "%s/small/b_force.png", tmp);
    CHECK(png_load(out, &im) == 0 && im.w == 600 && im.h == 400);
    free(im.rgb);
    snprintf(out, sizeof out, "%s/small/b_force.svg", tmp);
    CHECK(access(out, F_OK) != 0);               /* png only */
    /* failures */
    o.gnuplot = "/nonexistent/gnuplot";
    snprintf(out, sizeof out, "%s/fail", tmp);
    CHECK(kx_plot_write(&d, out, &o, &r, err, sizeof err) == KX_INTERNAL);
    CHECK(strstr(err, "/nonexistent/gnuplot"));
    o.gnuplot = "false";
    CHECK(kx_plot_write(&d, out, &o, &r, err, sizeof err) == KX_INTERNAL);
    CHECK(strstr(err, "exit 1"));
    o.gnuplot = NULL;
    CHECK(kx_plot_write(&d, "/dev/full/plots", &o, &r, err, sizeof err) == KX_IO);
    CHECK(strstr(err, "/dev/full"));
    /* a missing column: refused as bad data, naming it */
    int c = kx_runread_col(&d, "ref_b_fy_N");
    CHECK(c >= 0);
    if (c >= 0) {
        d.col_name[c][0] = 'X';
        CHECK(kx_plot_write(&d, out, &o, &r, err, sizeof err) == KX_BAD_INPUT);
        CHECK(strstr(err, "ref_b_fy_N"));
    }
    kx_runread_free(&d);

    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp);
    CHECK(system(cmd) == 0);
    return TEST_DONE();
}
