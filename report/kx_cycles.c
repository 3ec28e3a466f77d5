#include "kx_cycles.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int need(const kx_run_data *d, const char *name, char *err, size_t errsz)
{
    int j = kx_runread_col(d, name);
    if (j < 0)
        snprintf(err, errsz, "%s/samples.csv: no %s column (a run older than the "
                 "per-cycle report?)", d->dir, name);
    return j;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int kx_cycles_find(const kx_run_data *d, kx_cycles *out, char *err, size_t errsz)
{
    memset(out, 0, sizeof *out);
    int jg, jp, js, jf, jw, jk;
    if ((jg = need(d, "gait_pct", err, errsz)) < 0 || (jp = need(d, "phase", err, errsz)) < 0 ||
        (js = need(d, "state", err, errsz)) < 0 ||
        (jf = need(d, "actuator_force_N", err, errsz)) < 0 ||
        (jw = need(d, "actuator_power_W", err, errsz)) < 0 ||
        (jk = need(d, "knee_deg", err, errsz)) < 0)
        return -1;
    const double *g = d->col[jg], *t = d->col[0];
    long nw = 0;
    int start0 = d->nrows > 0 && g[0] < 0.5;   /* a run starting at 0 % (steady) */
    for (long i = 1; i < d->nrows; i++)
        if (g[i] < g[i - 1] - 50) nw++;
    if (nw + start0 < 2) return 0;
    out->c = calloc((size_t)nw + 1, sizeof *out->c);
    if (!out->c) { snprintf(err, errsz, "out of memory"); return -1; }
    long start = start0 ? 0 : -1;
    for (long i = 1; i < d->nrows; i++) {
        if (!(g[i] < g[i - 1] - 50)) continue;
        if (start >= 0) {
            kx_cycle *c = &out->c[out->n++];
            c->i0 = start;
            c->i1 = i;
            c->t0 = t[start];
            c->t1 = t[i];
            c->phase = (int)d->col[jp][start];
            c->full = 1;
            double pf = 0, s2 = 0, pk = -INFINITY, w = 0;
            for (long k = start; k < i; k++) {
                double f = d->col[jf][k];
                if ((int)d->col[jp][k] != c->phase || d->col[js][k] != 0) c->full = 0;
                if (fabs(f) > pf) pf = fabs(f);
                s2 += f * f;
                if (d->col[jk][k] > pk) pk = d->col[jk][k];
                w += 0.5 * (d->col[jw][k] + d->col[jw][k + 1]) * (t[k + 1] - t[k]);
            }
            c->peak_force = pf;
            c->rms_force = sqrt(s2 / (double)(i - start));
            c->peak_knee = pk;
            c->work = w;
        }
        start = i;
    }
    /* a rest or pause inside a cycle: longer than 1.5 x its phase's median */
    double *dur = malloc(sizeof *dur * (size_t)(out->n ? out->n : 1));
    if (!dur) { kx_cycles_free(out); snprintf(err, errsz, "out of memory"); return -1; }
    int maxph = 0;
    for (int i = 0; i < out->n; i++) if (out->c[i].phase > maxph) maxph = out->c[i].phase;
    for (int ph = 0; ph <= maxph; ph++) {
        int m = 0;
        for (int i = 0; i < out->n; i++)
            if (out->c[i].phase == ph && out->c[i].full) dur[m++] = out->c[i].t1 - out->c[i].t0;
        if (m == 0) continue;
        qsort(dur, (size_t)m, sizeof *dur, cmp_double);
        double med = dur[m / 2];
        for (int i = 0; i < out->n; i++)
            if (out->c[i].phase == ph && out->c[i].t1 - out->c[i].t0 > 1.5 * med)
                out->c[i].full = 0;
    }
    free(dur);
    for (int i = 0; i < out->n; i++) out->nfull += out->c[i].full;
    return 0;
}

void kx_cycles_free(kx_cycles *c)
{
    free(c->c);
    memset(c, 0, sizeof *c);
}

void kx_cycles_resample(const kx_run_data *d, const double *v, const kx_cycle *c,
                        int npts, double *out)
{
    int jg = kx_runread_col(d, "gait_pct");
    const double *g = d->col[jg];
    long k = c->i0;
    for (int p = 0; p < npts; p++) {
        double x = 100.0 * p / (npts - 1);
        /* the cycle's gait_pct rises from ~0 to ~100; its end row (the next
        ** cycle's first) counts as gait_pct + 100 */
        while (k + 1 < c->i1 && g[k + 1] <= x) k++;
        double x0 = g[k], y0 = v[k];
        double x1 = k + 1 < c->i1 ? g[k + 1] : g[c->i1] + 100, y1 = v[k + 1];
        if (x <= x0 || x1 <= x0) { out[p] = y0; continue; }
        double a = (x - x0) / (x1 - x0);
        if (a > 1) a = 1;
        out[p] = y0 + a * (y1 - y0);
    }
}
