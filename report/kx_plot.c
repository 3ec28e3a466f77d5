/*
** kx_plot — a run's figures through gnuplot.  See kx_plot.h.
**
** The generated script holds the data itself, one datablock per trace
** ($T0, $T1, ...), so gnuplot parses every sample once however many figures
** and formats read it; the script is a temporary file in the output folder.
*/
#define _POSIX_C_SOURCE 200809L
#include "kx_clock.h"
#include "kx_cycles.h"
#include "kx_plot.h"
#include "kx_base.h"
#include "kx_file.h"
#include "kx_path.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* Why plot_write failed (kx_plot_write makes it an enum kx_status). */
enum {
    FAIL_DATA = 1,     /* the run lacks a column or samples: bad input */
    FAIL_IO = 2,       /* the output folder or a temporary file */
    FAIL_GNUPLOT = 3,  /* gnuplot missing, failing or writing nothing: internal */
    FAIL_SIGNAL = 4    /* interrupted (opts.interrupt) */
};

extern char **environ;

#define NPANEL 2

enum { OP_COL, OP_DIFF, OP_ABSDIFF_RUNNING, OP_LIMIT };

typedef struct trace_def {
    kx_plot_trace_info info;
    int fig, panel, op;
    const char *a, *b;           /* columns: the value is a, a - b or |a - b| */
} trace_def;

typedef struct fig_def {
    const char *name;
    const char *title;           /* first line of the figure's title */
    const char *note;            /* second line */
    const char *ylabel[NPANEL];
    int logy[NPANEL];
} fig_def;

/* Colours: Okabe-Ito's colour-blind-safe set, one meaning each. */
#define C_BULLET 0x0072B2u   /* blue: Bullet (the simulation) */
#define C_REF    0xE69F00u   /* orange: the reference (Newton-Euler) */
#define C_CMD    0xCC79A7u   /* reddish purple: knee commanded */
#define C_POWER  0x009E73u   /* bluish green: actuator power */
#define C_LIMIT  0x5E3C99u   /* dark purple: the device force limit */
#define C_TRACK  0x56B4E9u   /* sky blue: knee tracking error */
#define C_DFORCE 0x009E73u   /* bluish green: actuator force difference */
#define C_DX     0x56B4E9u   /* sky blue: x components' difference */
#define C_DY     0xCC79A7u   /* reddish purple: y components' difference */

static const fig_def figs[] = {
    { "b_force", "Joint force at B (cf. the paper's figs. 5 and 6)",
      "force on rocker 3 from the thigh at the hip pivot B, thigh frame (x anterior, y superior)",
      { "B_x [N]", "B_y [N]" }, { 0, 0 } },
    { "i_point", "Point I on the tibia (cf. the paper's figs. 9 and 10)",
      "position of I, 250 mm below the tibia pivot H, thigh frame (origin at the hip pivot B)",
      { "I_x [mm]", "I_y [mm]" }, { 0, 0 } },
    { "actuator", "Linear actuator (elements 1-2)",
      "force along O→A (> 0 pushes A away from O) and mechanical power F·dS1/dt",
      { "force F [N]", "power P [W]" }, { 0, 0 } },
    { "knee", "Knee flexion",
      "commanded by the session's motion law and achieved by the Bullet model",
      { "knee flexion θ [deg]", "θ_{cmd} − θ [deg]" }, { 0, 0 } },
    { "validation", "Bullet − reference (the validation)",
      NULL,   /* written from the windows used */
      { "|Bullet − reference| [N]", "|Bullet − reference| [mm]" }, { 1, 1 } },
};
#define NFIG ((int)(sizeof figs / sizeof figs[0]))

static const trace_def traces[] = {
    { { "b_force", "B_x Bullet", C_BULLET, 0 }, 0, 0, OP_COL, "b_fx_N", NULL },
    { { "b_force", "B_x reference", C_REF, 1 }, 0, 0, OP_COL, "ref_b_fx_N", NULL },
    { { "b_force", "B_y Bullet", C_BULLET, 0 }, 0, 1, OP_COL, "b_fy_N", NULL },
    { { "b_force", "B_y reference", C_REF, 1 }, 0, 1, OP_COL, "ref_b_fy_N", NULL },
    { { "i_point", "I_x Bullet", C_BULLET, 0 }, 1, 0, OP_COL, "i_x_mm", NULL },
    { { "i_point", "I_x reference", C_REF, 1 }, 1, 0, OP_COL, "ref_i_x_mm", NULL },
    { { "i_point", "I_y Bullet", C_BULLET, 0 }, 1, 1, OP_COL, "i_y_mm", NULL },
    { { "i_point", "I_y reference", C_REF, 1 }, 1, 1, OP_COL, "ref_i_y_mm", NULL },
    { { "actuator", "F Bullet", C_BULLET, 0 }, 2, 0, OP_COL, "actuator_force_N", NULL },
    { { "actuator", "F reference", C_REF, 1 }, 2, 0, OP_COL, "ref_actuator_force_N", NULL },
    { { "actuator", "device force limit", C_LIMIT, 1 }, 2, 0, OP_LIMIT, "actuator_force_N", NULL },
    { { "actuator", "P Bullet", C_POWER, 0 }, 2, 1, OP_COL, "actuator_power_W", NULL },
    { { "knee", "θ achieved (Bullet)", C_BULLET, 0 }, 3, 0, OP_COL, "knee_deg", NULL },
    { { "knee", "θ commanded", C_CMD, 1 }, 3, 0, OP_COL, "knee_cmd_deg", NULL },
    { { "knee", "tracking error", C_TRACK, 0 }, 3, 1, OP_DIFF, "knee_cmd_deg", "knee_deg" },
    { { "validation", "actuator F", C_DFORCE, 0 }, 4, 0, OP_ABSDIFF_RUNNING,
      "actuator_force_N", "ref_actuator_force_N" },
    { { "validation", "B_x", C_DX, 0 }, 4, 0, OP_ABSDIFF_RUNNING, "b_fx_N", "ref_b_fx_N" },
    { { "validation", "B_y", C_DY, 0 }, 4, 0, OP_ABSDIFF_RUNNING, "b_fy_N", "ref_b_fy_N" },
    { { "validation", "I_x", C_DX, 0 }, 4, 1, OP_ABSDIFF_RUNNING, "i_x_mm", "ref_i_x_mm" },
    { { "validation", "I_y", C_DY, 0 }, 4, 1, OP_ABSDIFF_RUNNING, "i_y_mm", "ref_i_y_mm" },
};
#define NTRACE ((int)(sizeof traces / sizeof traces[0]))

const kx_plot_trace_info *kx_plot_traces(int *n)
{
    static kx_plot_trace_info pub[NTRACE];
    for (int i = 0; i < NTRACE; i++) pub[i] = traces[i].info;
    *n = NTRACE;
    return pub;
}

const char *const *kx_plot_figures(int *n)
{
    static const char *names[NFIG];
    for (int i = 0; i < NFIG; i++) names[i] = figs[i].name;
    *n = NFIG;
    return names;
}

/* mkdir -p */
static int make_dirs(const char *dir, char *err, size_t errsz)
{
    char p[KX_PATH_MAX];
    if (kx_path_fmt(p, sizeof p, err, errsz, "%s", dir) != 0) return -1;
    size_t n = strlen(p);
    for (size_t i = 1; i <= n; i++) {
        if (p[i] != '/' && p[i] != 0) continue;
        char c = p[i];
        p[i] = 0;
        struct stat st;
        if (stat(p, &st) == 0) {
            if (!S_ISDIR(st.st_mode)) {
                snprintf(err, errsz, "%s: cannot create the folder: %s is not a folder", dir, p);
                return -1;
            }
        } else if (mkdir(p, 0777) != 0 && errno != EEXIST) {
            snprintf(err, errsz, "%s: cannot create the folder: %s", p, strerror(errno));
            return -1;
        }
        p[i] = c;
    }
    return 0;
}

/* A gnuplot single-quoted string: ' doubled, control characters dropped. */
static void gp_str(FILE *f, const char *s)
{
    fputc('\'', f);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '\'') fputs("''", f);
        else if (c < 0x20 || c == 0x7f) fputc(' ', f);
        else fputc(c, f);
    }
    fputc('\'', f);
}

/* Text width in UTF-8 characters (continuation bytes not counted). */
static int text_len(const char *s)
{
    int n = 0;
    for (; *s; s++) if (((unsigned char)*s & 0xC0) != 0x80) n++;
    return n;
}

typedef struct trace_data {
    long npts;                   /* points written */
    double peak;                 /* largest |value| (NaN if none) */
} trace_data;

/* The value of trace t at row i (NaN: no point). */
static double trace_value(const kx_run_data *d, const int *ca, const int *cb, int state_col,
                          int t, long i)
{
    const trace_def *td = &traces[t];
    double a = d->col[ca[t]][i];
    switch (td->op) {
    case OP_COL: return a;
    case OP_DIFF: return a - d->col[cb[t]][i];
    case OP_ABSDIFF_RUNNING: {
        if (state_col >= 0 && d->col[state_col][i] != 0) return NAN;
        double v = fabs(a - d->col[cb[t]][i]);
        return v > 0 ? v : NAN;
    }
    default: return NAN;
    }
}

/* Writes trace t as datablock $T<t>, per bucket of rows (one row when the
** run is short): its minimum and maximum in time order, or (max_only) its
** maximum alone. */
static void write_block(FILE *f, const kx_run_data *d, const int *ca, const int *cb,
                        int state_col, int t, long bucket, int max_only, trace_data *out)
{
    long n = d->nrows;
    const double *tc = d->col[0];
    out->npts = 0;
    out->peak = NAN;
    fprintf(f, "$T%d << EOD\n", t);
    int gap = 1;                  /* last line written was a break (or none yet) */
    for (long s = 0; s < n; s += bucket) {
        long e = s + bucket < n ? s + bucket : n;
        long imin = -1, imax = -1;
        double vmin = 0, vmax = 0;
        for (long i = s; i < e; i++) {
            double v = trace_value(d, ca, cb, state_col, t, i);
            if (!isfinite(v)) continue;
            if (imin < 0 || v < vmin) { imin = i; vmin = v; }
            if (imax < 0 || v > vmax) { imax = i; vmax = v; }
            if (!(fabs(v) <= out->peak)) out->peak = fabs(v);
        }
        if (imin < 0) {
            if (!gap) { fputc('\n', f); gap = 1; }
            continue;
        }
        if (max_only) { imin = imax; vmin = vmax; }
        long first = imin < imax ? imin : imax, second = imin < imax ? imax : imin;
        fprintf(f, "%.9g %.7g\n", tc[first], first == imin ? vmin : vmax);
        out->npts++;
        if (second != first) {
            fprintf(f, "%.9g %.7g\n", tc[second], second == imin ? vmin : vmax);
            out->npts++;
        }
        gap = 0;
    }
    fputs("EOD\n", f);
}

/* Layout, in pixels and the font size, shared by every figure. */
typedef struct layout {
    int w, h;
    double fs;                   /* font size (pt) */
    double lw;                   /* trace line width */
    double l, r;                 /* plot area, screen fractions */
    double top[NPANEL], bot[NPANEL];
    double key_x;
    int label_rows;
    long bucket, win;            /* rows per bucket (min/max), per window (max) */
    double dt;                   /* sample interval, s */
} layout;

typedef struct marks {
    int nphase;
    double pt[64];               /* phase start times */
    char pname[64][160];
    int prow[64];                /* label row above the top panel */
    int nstop;
    double st[8];
    int nctl;                    /* live control changes (events "control") */
    double ct[256];
    int pright[64];              /* 1: the phase name would pass the image's right edge */
    char sdetail[8][400];
    double shade_from;           /* first sample not running (NaN: none) */
} marks;

static void collect_marks(const kx_run_data *d, int state_col, double t0, double t1,
                          const layout *L, marks *m)
{
    memset(m, 0, sizeof *m);
    m->shade_from = NAN;
    for (int i = 0; i < d->nevents; i++) {
        const kx_run_event *e = &d->events[i];
        if (!strcmp(e->kind, "phase_start") && m->nphase < 64) {
            m->pt[m->nphase] = e->t;
            snprintf(m->pname[m->nphase], sizeof m->pname[0], "%s", e->phase);
            m->nphase++;
        } else if (!strcmp(e->kind, "control") && m->nctl < 256) {
            m->ct[m->nctl++] = e->t;
        } else if (!strcmp(e->kind, "safety_stop") && m->nstop < 8) {
            m->st[m->nstop] = e->t;
            snprintf(m->sdetail[m->nstop], sizeof m->sdetail[0], "%s", e->detail);
            m->nstop++;
        }
    }
    if (state_col >= 0)
        for (long i = 0; i < d->nrows; i++)
            if (d->col[state_col][i] != 0) { m->shade_from = d->col[0][i]; break; }
    /* Phase names above the top panel, staggered over up to three rows
    ** when they would overlap. */
    double plot_px = (L->r - L->l) * L->w, cw = 0.55 * L->fs * 0.9;
    double row_end[3] = { -INFINITY, -INFINITY, -INFINITY };
    for (int i = 0; i < m->nphase; i++) {
        double x = (m->pt[i] - t0) / (t1 - t0) * plot_px;
        double wpx = (text_len(m->pname[i]) + 1.5) * cw;
        int row = 0;
        for (row = 0; row < 3; row++) if (x >= row_end[row]) break;
        if (row == 3) {       /* all taken: the row that frees first */
            row = 0;
            for (int k = 1; k < 3; k++) if (row_end[k] < row_end[row]) row = k;
        }
        row_end[row] = x + wpx;
        m->prow[i] = row;
        /* text never past the image's edge: right-aligned at its line */
        m->pright[i] = L->l * L->w + x + wpx > L->w - 0.5 * L->fs;
    }
}

/* How many decimals column col was written with (a sample of its rows), or
** -1 when more than 9 or not a fixed number. */
static int col_decimals(const kx_run_data *d, int col)
{
    long step = d->nrows / 2000 + 1;
    for (int k = 0; k <= 9; k++) {
        double sc = pow(10.0, k);
        int ok = 1;
        for (long i = 0; i < d->nrows && ok; i += step) {
            double x = d->col[col][i] * sc;
            if (isfinite(x) && fabs(x - nearbyint(x)) > 1e-3) ok = 0;
        }
        if (ok) return k;
    }
    return -1;
}

static void rgb(FILE *f, unsigned c) { fprintf(f, "rgb '#%06X'", c & 0xFFFFFFu); }

static int write_figure(FILE *f, const kx_run_data *d, int fig, const char *out_path,
                         const layout *L, const marks *m, const trace_data *td,
                         double t0, double t1)
{
    const fig_def *fd = &figs[fig];
    fprintf(f, "\n# ---- %s\nreset\n", fd->name);
    fputs("set output ", f); gp_str(f, out_path); fputc('\n', f);
    char title[600];
    snprintf(title, sizeof title, "%s — session '%s', run %s", fd->title,
             d->session[0] ? d->session : "?", d->status[0] ? d->status : "of unknown status");
    char note[400];
    if (!fd->note && L->win > 1)
        snprintf(note, sizeof note, "max |Bullet − reference| over windows of %.3g s "
                 "(%ld samples), running samples only (state 0)", L->win * L->dt, L->win);
    else if (!fd->note)
        snprintf(note, sizeof note, "|Bullet − reference| per sample, running samples only "
                 "(state 0); exact zeros leave gaps");
    else if (L->bucket > 1)
        snprintf(note, sizeof note, "%s\ndrawn from the min and max of every %ld samples "
                 "(%.3g s)", fd->note, L->bucket, L->bucket * L->dt);
    else
        snprintf(note, sizeof note, "%s", fd->note);
    char *nl = strchr(note, '\n');
    if (nl) *nl = 0;
    fputs("set multiplot title ", f);
    gp_str(f, title);
    fputs(".\"\\n\".", f);
    gp_str(f, note);
    if (nl) {
        fputs(".\"\\n\".", f);
        gp_str(f, nl + 1);
    }
    fputs(" noenhanced\n", f);
    fprintf(f, "set xrange [%.9g:%.9g]\n", t0, t1);
    fputs("set grid xtics ytics lt 1 lc rgb '#DDDDDD' lw 1\nset border lw 1\n"
          "set tics out nomirror\nset mxtics\nset xlabel 'time t [s]'\n"
          "set offsets 0, 0, graph 0.06, graph 0.06\n"
          "set style textbox opaque noborder margins 2,1\n", f);
    int obj = 1;
    if (isfinite(m->shade_from)) {
        fprintf(f, "set object %d rect from %.9g, graph 0 to %.9g, graph 1 behind "
                "fc ", obj++, m->shade_from, t1);
        rgb(f, KX_PLOT_RGB_STOP);
        fputs(" fs transparent solid 0.10 noborder\n", f);
    }
    int arrow = 1;
    for (int i = 0; i < m->nphase; i++) {
        if (m->pt[i] <= t0 + 1e-9 * (t1 - t0) || m->pt[i] > t1) continue;
        fprintf(f, "set arrow %d from %.9g, graph 0 to %.9g, graph 1 nohead back lc ",
                arrow++, m->pt[i], m->pt[i]);
        rgb(f, KX_PLOT_RGB_PHASE);
        fprintf(f, " lw %.2f dt (5,3)\n", 1.5 * L->lw);
    }
    for (int i = 0; i < m->nctl; i++) {
        if (m->ct[i] < t0 || m->ct[i] > t1) continue;
        fprintf(f, "set arrow %d from %.9g, graph 0 to %.9g, graph 1 nohead back lc ",
                arrow++, m->ct[i], m->ct[i]);
        rgb(f, KX_PLOT_RGB_CONTROL);
        fprintf(f, " lw %.2f dt (2,2)\n", 1.25 * L->lw);
    }
    for (int i = 0; i < m->nstop; i++) {
        fprintf(f, "set arrow %d from %.9g, graph 0 to %.9g, graph 1 nohead front lc ",
                arrow++, m->st[i], m->st[i]);
        rgb(f, KX_PLOT_RGB_STOP);
        fprintf(f, " lw %.2f\n", 1.25 * L->lw);
    }
    for (int p = 0; p < NPANEL; p++) {
        fprintf(f, "set lmargin at screen %.4f\nset rmargin at screen %.4f\n"
                "set tmargin at screen %.4f\nset bmargin at screen %.4f\n",
                L->l, L->r, L->top[p], L->bot[p]);
        fputs("set ylabel ", f); gp_str(f, fd->ylabel[p]); fputc('\n', f);
        if (fd->logy[p]) fputs("set logscale y\nset format y '10^{%T}'\n", f);
        else fputs("unset logscale y\nset format y '%g'\n", f);
        fprintf(f, "set key at screen %.4f, screen %.4f left top Left reverse samplen 3 "
                "spacing 1.15 noautotitle\n", L->key_x, L->top[p]);
        fputs("unset label\n", f);
        if (p == 0) {
            for (int i = 0; i < m->nphase; i++) {
                if (m->pt[i] < t0 || m->pt[i] > t1) continue;
                fputs("set label ", f); gp_str(f, m->pname[i]);
                fprintf(f, " at %.9g, graph 1 offset char %s, char %.2f %s noenhanced "
                        "font ',%.1f' tc ", m->pt[i], m->pright[i] ? "-0.3" : "0.3",
                        0.55 + 1.15 * m->prow[i], m->pright[i] ? "right" : "left", 0.9 * L->fs);
                rgb(f, KX_PLOT_RGB_PHASE);
                fputc('\n', f);
            }
            for (int i = 0; i < m->nstop; i++) {
                char s[500];
                snprintf(s, sizeof s, "safety stop at %.2f s: %s", m->st[i], m->sdetail[i]);
                int right = (m->st[i] - t0) > 0.55 * (t1 - t0);
                fputs("set label ", f); gp_str(f, s);
                fprintf(f, " at %.9g, graph 0.06 %s offset char %s, 0 noenhanced boxed front "
                        "font ',%.1f' tc ", m->st[i], right ? "right" : "left",
                        right ? "-0.8" : "0.8", L->fs);
                rgb(f, KX_PLOT_RGB_STOP);
                fputc('\n', f);
            }
        }
        /* The traces of this panel; a trace with no point gets a key entry
        ** only.  The plot command goes to a buffer first, and notes (single
        ** lines) under the key are collected on the way. */
        int any = 0, nkey = 0;
        for (int t = 0; t < NTRACE; t++)
            if (traces[t].fig == fig && traces[t].panel == p && td[t].npts > 0) any = 1;
        if (!any)
            fputs("set yrange [1e-6:1]\nset label 'no samples to show' at graph 0.5, graph 0.5 "
                  "center\n", f);
        else
            fputs("set autoscale y\n", f);
        char *cmd = NULL;
        size_t cmdlen = 0;
        FILE *pc = open_memstream(&cmd, &cmdlen);
        if (!pc) return -1;
        char note[8][160];
        int nnote = 0;
        const char *unit = p == 0 ? "N" : "mm";
        fputs("plot ", pc);
        for (int t = 0; t < NTRACE; t++) {
            const trace_def *tr = &traces[t];
            if (tr->fig != fig || tr->panel != p) continue;
            char key[200];
            snprintf(key, sizeof key, "%s", tr->info.label);
            if (nkey++) fputs(", \\\n     ", pc);
            if (tr->op == OP_LIMIT) {
                /* the limit on the side where the force peaks */
                double lim = d->max_force;
                int col = kx_runread_col(d, tr->a);
                double lo = INFINITY, hi = -INFINITY;
                for (long i = 0; col >= 0 && i < d->nrows; i++) {
                    double v = d->col[col][i];
                    if (v < lo) lo = v;
                    if (v > hi) hi = v;
                }
                double peak = fmax(fabs(lo), fabs(hi));
                double y = (isfinite(lo) && -lo > hi) ? -lim : lim;
                snprintf(key, sizeof key, "limit |F| = %g N", lim);
                if (isfinite(peak) && peak >= 0.25 * lim) {
                    fprintf(pc, "%.9g w l lw %.2f dt (5,2,1,2) lc ", y, 1.5 * L->lw);
                } else {
                    /* far below the limit: keep the force readable and say so */
                    snprintf(note[nnote++], sizeof note[0],
                             "limit off scale: peak |F| %.0f N, %.0f %% of it",
                             isfinite(peak) ? peak : 0.0,
                             isfinite(peak) && lim > 0 ? 100 * peak / lim : 0.0);
                    fprintf(pc, "keyentry w l lw %.2f dt (5,2,1,2) lc ", 1.5 * L->lw);
                }
                rgb(pc, tr->info.rgb);
                fputs(" title ", pc); gp_str(pc, key);
                continue;
            }
            if (fd->logy[p] && td[t].npts > 0 && nnote < 8)
                snprintf(note[nnote++], sizeof note[0], "peak %s: %.3g %s", tr->info.label,
                         td[t].peak, unit);
            if (td[t].npts == 0) {
                snprintf(key + strlen(key), sizeof key - strlen(key), " (%s)",
                         fd->logy[p] ? "identical" : "no data");
                fputs("keyentry w l lw 1 lc ", pc);
                rgb(pc, tr->info.rgb);
                fputs(" title ", pc); gp_str(pc, key);
                continue;
            }
            /* solid traces wide, dashed ones narrower on top of them, so
            ** two curves that coincide still both show */
            /* (when decimated, the dense swings leave dashes no meaning:
            ** the narrow line on top stays solid) */
            fprintf(pc, "$T%d u 1:2 w l lw %.2f %s lc ", t,
                    tr->info.dashed ? 1.1 * L->lw : 2.5 * L->lw,
                    tr->info.dashed && L->bucket == 1 ? "dt (8,4)" : "dt 1");
            rgb(pc, tr->info.rgb);
            fputs(" title ", pc); gp_str(pc, key);
        }
        if (fd->logy[p]) {
            /* the log's rounding: differences at this level are not the models' */
            int dec = -1;
            for (int t = 0; t < NTRACE; t++) {
                if (traces[t].fig != fig || traces[t].panel != p) continue;
                int da = col_decimals(d, kx_runread_col(d, traces[t].a));
                int db = col_decimals(d, kx_runread_col(d, traces[t].b));
                if (da < 0 || db < 0) { dec = -1; break; }
                int k = da < db ? da : db;
                if (dec < 0 || k < dec) dec = k;
            }
            if (dec >= 0) {
                char key[120];
                snprintf(key, sizeof key, "rounding %.0e %s", pow(10.0, -dec), unit);
                fprintf(pc, ", \\\n     %.0e w l lw %.2f dt (2,3) lc ", pow(10.0, -dec), L->lw);
                rgb(pc, KX_PLOT_RGB_ROUNDING);
                fputs(" title ", pc); gp_str(pc, key);
                nkey++;
            }
        }
        if (!any) fputs(", 1/0 notitle", pc);
        fputc('\n', pc);
        fclose(pc);
        double lh = 1.15 * 1.45 * L->fs / L->h;   /* a key line, screen fraction */
        for (int i = 0; i < nnote; i++) {
            fputs("set label ", f); gp_str(f, note[i]);
            fprintf(f, " at screen %.4f, screen %.4f left font ',%.1f'\n",
                    L->key_x, L->top[p] - (nkey + 0.6 + 1.05 * i) * lh, 0.9 * L->fs);
        }
        fputs(cmd, f);
        free(cmd);
    }
    fputs("unset multiplot\nset output\n", f);
    return 0;
}

/* The per-cycle figure: knee (top) and actuator force (bottom) against %
** of the gait cycle, each phase's mean over its full cycles (kx_cycles)
** with a +- 1 SD band.  Its data are datablocks $CYC<k>_<phase> of
** "pct mean lo hi"; writes nothing and returns 0 when the run has no full
** cycle (or no gait_pct column). */
static const char *const cyc_cols[NPANEL] = { "knee_deg", "actuator_force_N" };
static const char *const cyc_ylabel[NPANEL] = { "knee angle [deg]", "actuator force F [N]" };
static const unsigned cyc_rgb[8] = { 0x1F5FA8, 0xD9480F, 0x2B8A3E, 0x862E9C, 0xC2255C,
                                     0x5C940D, 0x0B7285, 0xE67700 };

static int cycles_data(FILE *f, const kx_run_data *d, int *nph, int *ncyc)
{
    kx_cycles cy;
    char e[256];
    *nph = 0;
    if (kx_cycles_find(d, &cy, e, sizeof e) != 0) return 0;
    if (cy.nfull == 0) { kx_cycles_free(&cy); return 0; }
    int maxph = 0;
    for (int i = 0; i < cy.n; i++) if (cy.c[i].phase > maxph) maxph = cy.c[i].phase;
    if (maxph > 7) maxph = 7;            /* eight phases at most in one figure */
    for (int k = 0; k < NPANEL; k++) {
        int j = kx_runread_col(d, cyc_cols[k]);
        if (j < 0) continue;
        for (int p = 0; p <= maxph; p++) {
            double s1[101] = { 0 }, s2[101] = { 0 }, y[101];
            int n = 0;
            for (int i = 0; i < cy.n; i++) {
                if (!cy.c[i].full || cy.c[i].phase != p) continue;
                kx_cycles_resample(d, d->col[j], &cy.c[i], 101, y);
                for (int q = 0; q < 101; q++) { s1[q] += y[q]; s2[q] += y[q] * y[q]; }
                n++;
            }
            ncyc[p] = n;
            fprintf(f, "$CYC%d_%d << EOD\n", k, p);
            for (int q = 0; q < 101 && n > 0; q++) {
                double m = s1[q] / n, v = n > 1 ? (s2[q] - n * m * m) / (n - 1) : 0;
                double sd = v > 0 ? sqrt(v) : 0;
                fprintf(f, "%d %.7g %.7g %.7g\n", q, m, m - sd, m + sd);
            }
            fputs("EOD\n", f);
        }
    }
    *nph = maxph + 1;
    kx_cycles_free(&cy);
    return 1;
}

static void write_cycles_figure(FILE *f, const kx_run_data *d, const char *out_path,
                                const layout *L, int nph, const int *ncyc)
{
    fprintf(f, "\n# ---- cycles\nreset\n");
    fputs("set output ", f); gp_str(f, out_path); fputc('\n', f);
    char title[600];
    snprintf(title, sizeof title, "Per gait cycle: mean ± 1 SD of each phase's full cycles "
             "— session '%s'", d->session[0] ? d->session : "?");
    fputs("set multiplot title ", f);
    gp_str(f, title);
    fputs(".\"\\n\".", f);
    gp_str(f, "against % of the gait cycle (gait_pct, segmented at its 0 % crossings)");
    fputs(" noenhanced\n", f);
    fputs("set xrange [0:100]\nset grid xtics ytics lt 1 lc rgb '#DDDDDD' lw 1\n"
          "set tics out nomirror\nset xlabel 'gait cycle [%]'\n"
          "set offsets 0, 0, graph 0.06, graph 0.06\n", f);
    for (int k = 0; k < NPANEL; k++) {
        fprintf(f, "set lmargin at screen %.4f\nset rmargin at screen %.4f\n"
                "set tmargin at screen %.4f\nset bmargin at screen %.4f\n",
                L->l, L->r, L->top[k], L->bot[k]);
        fputs("set ylabel ", f); gp_str(f, cyc_ylabel[k]); fputc('\n', f);
        fprintf(f, "set key at screen %.4f, screen %.4f left top Left reverse samplen 3 "
                "spacing 1.15 noautotitle\n", L->key_x, L->top[k]);
        fputs("plot ", f);
        int first = 1;
        for (int p = 0; p < nph; p++) {
            if (ncyc[p] == 0) continue;
            char key[240];
            const char *nm = p < d->nphases ? d->phase_name[p] : "";
            snprintf(key, sizeof key, "%.60s (%d cycles)", nm, ncyc[p]);
            fprintf(f, "%s$CYC%d_%d using 1:3:4 with filledcurves fc ", first ? "" : ", ", k, p);
            rgb(f, cyc_rgb[p]);
            fprintf(f, " fs transparent solid 0.18 noborder notitle, $CYC%d_%d using 1:2 "
                    "with lines lw %.2f lc ", k, p, L->lw);
            rgb(f, cyc_rgb[p]);
            fputs(" title ", f);
            gp_str(f, key);
            fputs(" noenhanced", f);
            first = 0;
        }
        fputc('\n', f);
    }
    fputs("unset multiplot\nset output\n", f);
}

static void set_layout(layout *L, int w, int h, int label_rows, int bucket_lines)
{
    L->w = w;
    L->h = h;
    double s = sqrt((double)w * h / (1200.0 * 800.0));
    L->fs = 11.0 * s;
    if (L->fs < 7) L->fs = 7;
    if (L->fs > 28) L->fs = 28;
    L->lw = 2.0 * (L->fs / 11.0 > 1 ? L->fs / 11.0 : 1);   /* thin lines */
    double lh = 1.45 * L->fs;     /* a line of text, px */
    L->label_rows = label_rows;
    L->l = 9.5 * L->fs / w;
    L->r = 1.0 - 20.5 * L->fs / w;
    if (L->r < L->l + 0.3) L->r = L->l + 0.3;
    L->key_x = L->r + 1.2 * L->fs / w;
    double title = (bucket_lines > 2 ? 4.3 : 3.2) * lh, labels = label_rows > 0 ? (0.6 + 1.15 * label_rows) * lh : 0.4 * lh;
    double below = 4.2 * lh, gap = 4.6 * lh;
    double avail = h - title - labels - below - gap;
    double ph = avail / 2;
    if (ph < 20) ph = 20;
    L->top[0] = 1.0 - (title + labels) / h;
    L->bot[0] = L->top[0] - ph / h;
    L->top[1] = L->bot[0] - gap / h;
    L->bot[1] = L->top[1] - ph / h;
    if (L->bot[1] < 0.02) L->bot[1] = 0.02;
}

/* Runs gnuplot on script and reaps it.  Returns 0, -1 with its message, or
** -2 if *interrupt became nonzero (gnuplot killed and reaped). */
static int run_gnuplot(const char *prog, const char *script, const volatile int *interrupt,
                       char *err, size_t errsz)
{
    int pfd[2];
    if (pipe(pfd) != 0) {
        snprintf(err, errsz, "gnuplot: pipe: %s", strerror(errno));
        return -1;
    }
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_adddup2(&fa, pfd[1], 2);
    posix_spawn_file_actions_addclose(&fa, pfd[0]);
    posix_spawn_file_actions_addclose(&fa, pfd[1]);
    char *argv[] = { (char *)prog, (char *)script, NULL };
    pid_t pid;
    int rc = posix_spawnp(&pid, prog, &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    close(pfd[1]);
    if (rc != 0) {
        close(pfd[0]);
        snprintf(err, errsz, "cannot run %s: %s%s", prog, strerror(rc),
                 rc == ENOENT ? " (install Debian's gnuplot-nox; scripts/setup.sh does)" : "");
        return -1;
    }
    char buf[4096];
    size_t len = 0;
    for (;;) {
        char tmp[1024];
        ssize_t k = read(pfd[0], tmp, sizeof tmp);
        if (k < 0 && errno == EINTR) {
            if (interrupt && *interrupt) break;
            continue;
        }
        if (k <= 0) break;
        size_t take = (size_t)k < sizeof buf - 1 - len ? (size_t)k : sizeof buf - 1 - len;
        memcpy(buf + len, tmp, take);
        len += take;
    }
    close(pfd[0]);
    buf[len] = 0;
    if (interrupt && *interrupt) kill(pid, SIGTERM);   /* a signal: no orphan left writing */
    int status;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) {
            snprintf(err, errsz, "%s: waitpid: %s", prog, strerror(errno));
            return -1;
        }
    if (interrupt && *interrupt) {
        snprintf(err, errsz, "interrupted (signal %d): %s stopped, nothing written", *interrupt,
                 prog);
        return -2;
    }
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return 0;
    /* gnuplot's message, on one line */
    for (size_t i = 0; i < len; i++) if (buf[i] == '\n' || buf[i] == '\r') buf[i] = ' ';
    char *msg = buf;
    while (*msg == ' ') msg++;
    for (size_t e = strlen(msg); e > 0 && msg[e - 1] == ' '; e--) msg[e - 1] = 0;
    if (WIFEXITED(status))
        snprintf(err, errsz, "%s failed (exit %d): %s", prog, WEXITSTATUS(status),
                 *msg ? msg : "no message");
    else
        snprintf(err, errsz, "%s killed by signal %d: %s", prog,
                 WIFSIGNALED(status) ? WTERMSIG(status) : 0, *msg ? msg : "no message");
    return -1;
}

/* The next figure's file name (out_dir/NAME.EXT, into res->files) and its
** replacement begun (kx_file.h: a temporary beside it, into rep[*nrep],
** counted), which gnuplot writes by its name.  0; 1 when a path is too
** long; 2 when the temporary cannot be made. */
static int figure_files(kx_plot_result *res, kx_file_replace *rep, int *nrep,
                        const char *out_dir, const char *name, const char *ext,
                        char *err, size_t errsz)
{
    char *path = res->files[res->nfiles++];
    if (kx_path_fmt(path, sizeof res->files[0], err, errsz, "%s/%s.%s", out_dir, name,
                    ext) != 0)
        return 1;
    if (kx_file_replace_begin(&rep[*nrep], path, err, errsz) != KX_OK) return 2;
    (*nrep)++;
    return 0;
}

static int plot_write(const kx_run_data *d, const char *out_dir, const kx_plot_opts *opts,
                      kx_plot_result *res, int *why, char *err, size_t errsz)
{
    kx_plot_opts o = opts ? *opts : (kx_plot_opts){ 0 };
    if (o.width <= 0 || o.height <= 0) { o.width = 1200; o.height = 800; }
    if (!(o.formats & (KX_PLOT_PNG | KX_PLOT_SVG))) o.formats = KX_PLOT_PNG | KX_PLOT_SVG;
    if (o.max_points < 0) o.max_points = 0;
    if (o.max_points > 0 && o.max_points < 4) o.max_points = 4;
    if (!o.gnuplot) o.gnuplot = "gnuplot";
    memset(res, 0, sizeof *res);
    *why = FAIL_DATA;

    int ca[NTRACE], cb[NTRACE];
    for (int t = 0; t < NTRACE; t++) {
        ca[t] = kx_runread_col(d, traces[t].a);
        cb[t] = traces[t].b ? kx_runread_col(d, traces[t].b) : 0;
        if (ca[t] < 0 || cb[t] < 0) {
            snprintf(err, errsz, "%s/samples.csv: no column %s", d->dir,
                     ca[t] < 0 ? traces[t].a : traces[t].b);
            return -1;
        }
    }
    if (d->nrows < 1) {
        snprintf(err, errsz, "%s/samples.csv: no samples to plot", d->dir);
        return -1;
    }
    /* Every value gnuplot will read must be one it can draw: a value of
    ** 1e308 (a hand-edited log) or an infinity makes gnuplot fail with its
    ** own message.  NaN is a gap in a trace. */
    for (int j = 0; j < d->ncols; j++)
        for (long i = 0; i < d->nrows; i++) {
            double v = d->col[j][i];
            if (!isnan(v) && !(fabs(v) <= KX_PLOT_MAX_ABS)) {
                snprintf(err, errsz, "%s/samples.csv:%ld: column %s: %g is outside the "
                         "plottable range [-%g, %g]", d->dir, i + 2, d->col_name[j], v,
                         KX_PLOT_MAX_ABS, KX_PLOT_MAX_ABS);
                return -1;
            }
        }
    /* The output folder's name goes into the gnuplot script as a string:
    ** a control character (a newline) would change the file written. */
    for (const char *c = out_dir; *c; c++)
        if ((unsigned char)*c < 0x20 || *c == 0x7f) {
            snprintf(err, errsz, "--out: the folder name has a control character (byte %d "
                     "at %zu): refused", (unsigned char)*c, (size_t)(c - out_dir));
            return -1;
        }
    int state_col = kx_runread_col(d, "state");
    double t0 = d->col[0][0], t1 = d->col[0][d->nrows - 1];
    if (!(t1 > t0)) { t0 -= 0.5; t1 += 0.5; }

    /* the longest name inside out_dir: "/.validation.png.XXXXXX" */
    char probe[KX_PATH_MAX];
    if (kx_path_fmt(probe, sizeof probe, err, errsz, "%s/.kx_plot-validation.svg.XXXXXX",
                    out_dir) != 0)
        return -1;      /* bad input: the folder's name is too long */
    *why = FAIL_IO;
    if (make_dirs(out_dir, err, errsz) != 0) return -1;
    char script[KX_PATH_MAX];
    /* "./" before a relative folder: a folder named "-p..." is no option */
    if (kx_path_fmt(script, sizeof script, err, errsz, "%s%s/.kx_plot-XXXXXX",
                    out_dir[0] == '/' ? "" : "./", out_dir) != 0) {
        *why = FAIL_DATA;
        return -1;
    }
    int fd = mkstemp(script);
    if (fd < 0) {
        snprintf(err, errsz, "%s: cannot write a temporary file there: %s", out_dir,
                 strerror(errno));
        return -1;
    }
    FILE *f = fdopen(fd, "w");
    if (!f) {
        snprintf(err, errsz, "%s: %s", script, strerror(errno));
        close(fd);
        unlink(script);
        return -1;
    }

    double w0 = kx_clock_s();
    /* Buckets: min and max of `bucket` rows keep a trace under max_points;
    ** the differences are shown as their maximum over windows of `win`
    ** rows (about 400 windows), which keeps every peak and drops the dips
    ** to zero at each change of sign. */
    long n = d->nrows;
    layout L;
    set_layout(&L, o.width, o.height, 1, 3);
    /* By default one bucket a pixel column of the plot: its minimum and
    ** maximum, so a column shows exactly the range its samples cover
    ** (never aliasing, no moire); every sample when there are at most two
    ** a column.  --max-points caps the points a trace instead. */
    long plot_px = (long)((L.r - L.l) * o.width);
    if (plot_px < 1) plot_px = 1;
    long bucket;
    if (o.max_points > 0)
        bucket = n > o.max_points ? (2 * n + o.max_points - 1) / o.max_points : 1;
    else
        bucket = n > 2 * plot_px ? (n + plot_px - 1) / plot_px : 1;
    res->bucket = bucket;
    res->plot_px = plot_px;
    long win = n / 400 > bucket ? n / 400 : bucket;
    if (win < 1) win = 1;
    set_layout(&L, o.width, o.height, 1, bucket > 1 ? 3 : 2);
    marks m;
    collect_marks(d, state_col, t0, t1, &L, &m);
    int rows = 0;
    for (int i = 0; i < m.nphase; i++) if (m.prow[i] + 1 > rows) rows = m.prow[i] + 1;
    set_layout(&L, o.width, o.height, rows, bucket > 1 ? 3 : 2);
    L.bucket = bucket;
    L.win = win;
    L.dt = n > 1 ? (d->col[0][n - 1] - d->col[0][0]) / (double)(n - 1) : 0;

    /* Each figure is written by gnuplot to a temporary of its own (a
    ** kx_file replacement begun here), renamed to its name once gnuplot
    ** succeeded: never a half-written PNG under the real name. */
    kx_file_replace *rep = calloc(16, sizeof *rep);
    int nrep = 0;
    if (!rep) {
        fclose(f);
        unlink(script);
        snprintf(err, errsz, "out of memory");
        return -1;
    }
#define PLOT_CLEANUP() do { for (int q = 0; q < nrep; q++) kx_file_replace_abort(&rep[q]); \
                            free(rep); unlink(script); } while (0)
    fputs("# kneexo plot: generated, removed after use\nset encoding utf8\n", f);
    trace_data td[NTRACE];
    for (int t = 0; t < NTRACE; t++) {
        td[t].npts = 0;
        td[t].peak = NAN;
        if (traces[t].op == OP_LIMIT) continue;
        int max_only = traces[t].op == OP_ABSDIFF_RUNNING;
        write_block(f, d, ca, cb, state_col, t, max_only ? win : bucket, max_only, &td[t]);
        if (td[t].npts > res->points_per_trace) res->points_per_trace = td[t].npts;
    }
    int ncyc[8] = { 0 }, nph = 0;
    int have_cycles = cycles_data(f, d, &nph, ncyc);
    char font[64];
    snprintf(font, sizeof font, "Sans,%.1f", L.fs);
    for (int fmt = 0; fmt < 2; fmt++) {
        int bit = fmt == 0 ? KX_PLOT_PNG : KX_PLOT_SVG;
        if (!(o.formats & bit)) continue;
        if (bit == KX_PLOT_PNG)
            fprintf(f, "\nset term pngcairo size %d,%d enhanced font '%s' background "
                    "rgb '#FFFFFF' linewidth 1\n", o.width, o.height, font);
        else
            fprintf(f, "\nset term svg size %d,%d enhanced font '%s' background "
                    "rgb '#FFFFFF' linewidth 1\n", o.width, o.height, font);
        for (int g = 0; g < NFIG; g++) {
            if (res->nfiles >= (int)(sizeof res->files / sizeof res->files[0])) break;
            int rc = figure_files(res, rep, &nrep, out_dir, figs[g].name,
                                  bit == KX_PLOT_PNG ? "png" : "svg", err, errsz);
            if (rc != 0) {
                fclose(f);
                PLOT_CLEANUP();
                if (rc == 1) *why = FAIL_DATA;
                return -1;
            }
            if (write_figure(f, d, g, rep[nrep - 1].tmp, &L, &m, td, t0, t1) != 0) {
                fclose(f);
                PLOT_CLEANUP();
                *why = FAIL_IO;
                snprintf(err, errsz, "out of memory writing the gnuplot script");
                return -1;
            }
        }
        if (have_cycles && res->nfiles < (int)(sizeof res->files / sizeof res->files[0])) {
            int rc = figure_files(res, rep, &nrep, out_dir, "cycles",
                                  bit == KX_PLOT_PNG ? "png" : "svg", err, errsz);
            if (rc != 0) {
                fclose(f);
                PLOT_CLEANUP();
                if (rc == 1) *why = FAIL_DATA;
                return -1;
            }
            write_cycles_figure(f, d, rep[nrep - 1].tmp, &L, nph, ncyc);
        }
    }
    int werr = ferror(f);
    int cerr = fclose(f);
    res->data_s = kx_clock_s() - w0;
    if (werr || cerr != 0) {
        snprintf(err, errsz, "%s: writing failed: %s", script, strerror(errno));
        PLOT_CLEANUP();
        return -1;
    }

    *why = FAIL_GNUPLOT;
    double g0 = kx_clock_s();
    int rc;
    if (o.interrupt && *o.interrupt) {
        rc = -2;
        snprintf(err, errsz, "interrupted (signal %d): nothing written", *o.interrupt);
    } else {
        rc = run_gnuplot(o.gnuplot, script, o.interrupt, err, errsz);
    }
    res->gnuplot_s = kx_clock_s() - g0;
    if (rc == -2) *why = FAIL_SIGNAL;
    if (rc != 0) { PLOT_CLEANUP(); return -1; }
    for (int i = 0; i < res->nfiles; i++) {
        struct stat st;
        if (stat(rep[i].tmp, &st) != 0 || st.st_size == 0) {
            snprintf(err, errsz, "%s did not write %s", o.gnuplot, res->files[i]);
            PLOT_CLEANUP();
            return -1;
        }
    }
    for (int i = 0; i < res->nfiles; i++)
        if (kx_file_replace_commit(&rep[i], 0, err, errsz) != KX_OK) {
            *why = FAIL_IO;          /* commit released rep[i]; abort skips it */
            PLOT_CLEANUP();
            return -1;
        }
    free(rep);
    unlink(script);
#undef PLOT_CLEANUP
    *why = 0;
    return 0;
}

int kx_plot_write(const kx_run_data *run, const char *out_dir, const kx_plot_opts *opts,
                  kx_plot_result *res, char *err, size_t errsz)
{
    int why = 0;
    if (plot_write(run, out_dir, opts, res, &why, err, errsz) == 0) return KX_OK;
    /* gnuplot failing and an interrupt (the caller sees its flag) are ours */
    return why == FAIL_DATA ? KX_BAD_INPUT : why == FAIL_IO ? KX_IO : KX_INTERNAL;
}
