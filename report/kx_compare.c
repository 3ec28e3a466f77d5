#include "kx_compare.h"
#include "kx_golden.h"
#include "kx_args.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#define EVENT_TOL_S 1e-3         /* event and stop times: under one 2.5 ms step */

/* ---------------------------------------------------------------- tolerances */

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), m = strlen(suffix);
    return n >= m && !strcmp(s + n - m, suffix);
}

/*
** Defaults by family.  The logs print forces to 1e-5 N, positions to 1e-6 or
** 1e-5 mm, angles to 1e-6 deg: each floor is about 100 times the printing
** step, and the relative part covers floating-point differences between
** builds (measured: none between -O2 and -O0 with sanitizers).  Exact for
** the integer columns (phase, state) and counts.
*/
kx_compare_tol kx_compare_default_tol(const char *name)
{
    static const char *exact[] = { "phase", "state", "validation_samples", "steps",
                                   "mlcp_fallbacks" };
    for (size_t i = 0; i < sizeof exact / sizeof exact[0]; i++)
        if (!strcmp(name, exact[i])) return (kx_compare_tol){ 0, 0 };
    if (!strcmp(name, "events") || !strcmp(name, "t_s") || !strcmp(name, "simulated_s"))
        return (kx_compare_tol){ EVENT_TOL_S, 0 };
    if (strstr(name, "loop")) return (kx_compare_tol){ 1e-4, 0 };      /* mm, a residual */
    if (ends_with(name, "_deg_s2")) return (kx_compare_tol){ 1e-2, 1e-6 };
    if (ends_with(name, "_deg_s")) return (kx_compare_tol){ 1e-3, 1e-6 };
    if (ends_with(name, "_deg")) return (kx_compare_tol){ 1e-4, 1e-6 };
    if (ends_with(name, "_mm")) return (kx_compare_tol){ 1e-3, 1e-6 };
    if (ends_with(name, "_N")) return (kx_compare_tol){ 1e-3, 1e-5 };
    if (ends_with(name, "_W") || ends_with(name, "_J")) return (kx_compare_tol){ 1e-4, 1e-5 };
    if (ends_with(name, "_pct")) return (kx_compare_tol){ 1e-3, 1e-2 };
    if (ends_with(name, "_s")) return (kx_compare_tol){ 1e-6, 0 };
    return (kx_compare_tol){ 1e-6, 1e-6 };
}

int kx_compare_parse_tol(const char *spec, kx_compare_opts *o, char *err, size_t errsz)
{
    const char *eq = spec ? strchr(spec, '=') : NULL;
    if (!spec || !eq || eq == spec || (size_t)(eq - spec) >= sizeof o->tol[0].name) {
        snprintf(err, errsz, "--tol: expected NAME=ABS,REL, got '%.60s'", spec ? spec : "");
        return -1;
    }
    char name[64], a[64], r[64] = "0";
    snprintf(name, sizeof name, "%.*s", (int)(eq - spec), spec);
    const char *comma = strchr(eq + 1, ',');
    size_t alen = comma ? (size_t)(comma - eq - 1) : strlen(eq + 1);
    if (alen >= sizeof a || (comma && strlen(comma + 1) >= sizeof r)) {
        snprintf(err, errsz, "--tol %s: value too long", name);
        return -1;
    }
    snprintf(a, sizeof a, "%.*s", (int)alen, eq + 1);
    if (comma) snprintf(r, sizeof r, "%s", comma + 1);
    char flag[96];
    kx_compare_tol t;
    snprintf(flag, sizeof flag, "--tol %s ABS", name);
    if (kx_arg_number(flag, a, 0, 1e12, &t.abs, err, errsz) != 0) return -1;
    snprintf(flag, sizeof flag, "--tol %s REL", name);
    if (kx_arg_number(flag, r, 0, 1e6, &t.rel, err, errsz) != 0) return -1;
    for (int i = 0; i < o->ntol; i++)
        if (!strcmp(o->tol[i].name, name)) { o->tol[i].tol = t; return 0; }
    if (o->ntol >= KX_COMPARE_MAX_TOL) {
        snprintf(err, errsz, "--tol: more than %d overrides", KX_COMPARE_MAX_TOL);
        return -1;
    }
    snprintf(o->tol[o->ntol].name, sizeof o->tol[0].name, "%s", name);
    o->tol[o->ntol++].tol = t;
    return 0;
}

static const kx_compare_tol *find_override(const kx_compare_opts *o, const char *name)
{
    if (!o) return NULL;
    for (int i = 0; i < o->ntol; i++)
        if (!strcmp(o->tol[i].name, name)) return &o->tol[i].tol;
    return NULL;
}

static kx_compare_tol column_tol(const kx_compare_opts *o, const char *name)
{
    const kx_compare_tol *t = find_override(o, name);
    return t ? *t : kx_compare_default_tol(name);
}

/* Whether path ("summary.total.bullet_vs_reference_error_pct.b_fx") has the
** component comp. */
static int path_has(const char *path, const char *comp)
{
    size_t n = strlen(comp);
    for (const char *p = path; (p = strstr(p, comp)) != NULL; p++) {
        int start = p == path || p[-1] == '.';
        int end = p[n] == 0 || p[n] == '.' || p[n] == '[';
        if (start && end) return 1;
    }
    return 0;
}

/* The tolerance of a result value (a leaf of run.json) at path, whose key
** is key, under the top-level section top.  Values under a *_pct object are
** percentages. */
static kx_compare_tol result_tol(const kx_compare_opts *o, const char *top, const char *path,
                         const char *key)
{
    if (!strcmp(key, "t_s") || !strcmp(key, "simulated_s")) {
        const kx_compare_tol *t = find_override(o, "events");
        return t ? *t : kx_compare_default_tol("events");
    }
    if (!strcmp(top, "summary") && o) {
        for (int i = 0; i < o->ntol; i++)
            if (!strncmp(o->tol[i].name, "summary.", 8) && path_has(path, o->tol[i].name + 8))
                return o->tol[i].tol;
    }
    if (strstr(path, "_pct")) return kx_compare_default_tol("x_pct");
    return kx_compare_default_tol(key);
}

static int within(double a, double b, kx_compare_tol t, double *diff)
{
    if (isnan(a) || isnan(b)) {
        *diff = (isnan(a) && isnan(b)) ? 0 : INFINITY;
        return isnan(a) && isnan(b);
    }
    *diff = fabs(a - b);
    return *diff <= t.abs + t.rel * fabs(b);
}

/* ------------------------------------------------------------------ report */

static void add_item(kx_compare_report *rep, const char *name, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static void add_item(kx_compare_report *rep, const char *name, const char *fmt, ...)
{
    rep->nmismatch++;
    if (rep->nitems == rep->cap_items) {
        int cap = rep->cap_items ? 2 * rep->cap_items : 16;
        kx_compare_item *n = realloc(rep->items, sizeof *n * (size_t)cap);
        if (!n) return;          /* counted, not described */
        rep->items = n;
        rep->cap_items = cap;
    }
    kx_compare_item *it = &rep->items[rep->nitems++];
    snprintf(it->name, sizeof it->name, "%s", name);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(it->what, sizeof it->what, fmt, ap);
    va_end(ap);
}

void kx_compare_report_free(kx_compare_report *rep)
{
    free(rep->items);
    memset(rep, 0, sizeof *rep);
}

/* ------------------------------------------------------------- run.json */

static int has_key(const cJSON *o, const char *key)
{
    for (const cJSON *c = o ? o->child : NULL; c; c = c->next) {
        if (c->string && !strcmp(c->string, key)) return 1;
        if (has_key(c, key)) return 1;
    }
    return 0;
}

static const char *type_name(const cJSON *v)
{
    if (!v) return "missing";
    if (cJSON_IsNumber(v)) return "a number";
    if (cJSON_IsString(v)) return "a string";
    if (cJSON_IsBool(v)) return "a boolean";
    if (cJSON_IsNull(v)) return "null";
    if (cJSON_IsArray(v)) return "an array";
    return "an object";
}

/* Compares golden value g with run value r at path; key is the leaf's key. */
static void walk(const cJSON *g, const cJSON *r, const char *path, const char *top,
                 const char *key, const kx_compare_opts *o, kx_compare_report *rep)
{
    int same_type = r && ((cJSON_IsNumber(g) && cJSON_IsNumber(r)) ||
                          (cJSON_IsString(g) && cJSON_IsString(r)) ||
                          (cJSON_IsBool(g) && cJSON_IsBool(r)) ||
                          (cJSON_IsNull(g) && cJSON_IsNull(r)) ||
                          (cJSON_IsArray(g) && cJSON_IsArray(r)) ||
                          (cJSON_IsObject(g) && cJSON_IsObject(r)));
    if (!same_type) {
        add_item(rep, path, "%s in the run, %s in the golden", type_name(r), type_name(g));
        return;
    }
    if (cJSON_IsNumber(g)) {
        kx_compare_tol t = result_tol(o, top, path, key);
        double d;
        if (!strcmp(top, "summary")) rep->summary_values++;
        if (!within(r->valuedouble, g->valuedouble, t, &d))
            add_item(rep, path, "run %.10g golden %.10g |diff| %.3g > tol %g + %g*|golden|",
                     r->valuedouble, g->valuedouble, d, t.abs, t.rel);
    } else if (cJSON_IsString(g)) {
        if (strcmp(g->valuestring, r->valuestring) != 0)
            add_item(rep, path, "run '%.200s' golden '%.200s'", r->valuestring, g->valuestring);
    } else if (cJSON_IsBool(g)) {
        if (cJSON_IsTrue(g) != cJSON_IsTrue(r))
            add_item(rep, path, "run %s golden %s", cJSON_IsTrue(r) ? "true" : "false",
                     cJSON_IsTrue(g) ? "true" : "false");
    } else if (cJSON_IsArray(g)) {
        int ng = cJSON_GetArraySize(g), nr = cJSON_GetArraySize(r);
        if (ng != nr) add_item(rep, path, "%d entries in the run, %d in the golden", nr, ng);
        /* side by side through the lists (GetArrayItem(i) would be quadratic) */
        const cJSON *ge = g->child, *re = r->child;
        for (int i = 0; ge && re; i++, ge = ge->next, re = re->next) {
            char p[96];
            snprintf(p, sizeof p, "%.80s[%d]", path, i);
            walk(ge, re, p, top, key, o, rep);
        }
    } else if (cJSON_IsObject(g)) {
        for (const cJSON *c = g->child; c; c = c->next) {
            char p[96];
            snprintf(p, sizeof p, "%.60s.%.34s", path, c->string);
            walk(c, cJSON_GetObjectItemCaseSensitive(r, c->string), p, top, c->string, o, rep);
        }
    }
}


static void compare_result(const cJSON *g, const cJSON *r, const kx_compare_opts *o,
                           kx_compare_report *rep)
{
    for (size_t k = 0; k < KX_GOLDEN_NRESULT; k++) {
        const char *key = kx_golden_result_keys[k];
        const cJSON *gv = cJSON_GetObjectItemCaseSensitive(g, key);
        const cJSON *rv = cJSON_GetObjectItemCaseSensitive(r, key);
        if (!gv) {
            /* A stop the golden does not have is a mismatch too. */
            if (!strcmp(key, "safety_stop") && rv) {
                const cJSON *c = cJSON_GetObjectItemCaseSensitive(rv, "cause");
                add_item(rep, "safety_stop", "the run stopped (%.200s), the golden did not",
                         cJSON_IsString(c) ? c->valuestring : "?");
            }
            continue;
        }
        if (!strcmp(key, "summary") && rep->summary_rate_run != rep->summary_rate_golden)
            continue;            /* computed from the logged samples: another rate */
        if (!strcmp(key, "safety_stop") && !rv) {
            const cJSON *c = cJSON_GetObjectItemCaseSensitive(gv, "cause");
            add_item(rep, "safety_stop", "the golden stopped (%.200s), the run did not",
                     cJSON_IsString(c) ? c->valuestring : "?");
            continue;
        }
        walk(gv, rv, key, key, key, o, rep);
    }
}

/* ------------------------------------------------------------------ events */

static void compare_events(const kx_run_data *run, const kx_run_data *gold,
                           const kx_compare_opts *o, kx_compare_report *rep)
{
    kx_compare_tol t = column_tol(o, "events");
    rep->golden_events = gold->nevents;
    rep->run_events = run->nevents;
    int n = gold->nevents > run->nevents ? gold->nevents : run->nevents;
    int bad = 0, first = -1;
    for (int i = 0; i < n; i++) {
        int ok = 0;
        if (i < gold->nevents && i < run->nevents) {
            const kx_run_event *a = &run->events[i], *b = &gold->events[i];
            double d;
            ok = !strcmp(a->kind, b->kind) && !strcmp(a->phase, b->phase) &&
                 !strcmp(a->detail, b->detail) && within(a->t, b->t, t, &d);
        }
        if (!ok) { bad++; if (first < 0) first = i; }
    }
    if (!bad) return;
    char rs[300] = "none", gs[300] = "none";
    if (first < run->nevents) {
        const kx_run_event *a = &run->events[first];
        snprintf(rs, sizeof rs, "%.4f %s [%.40s] '%.120s'", a->t, a->kind, a->phase, a->detail);
    }
    if (first < gold->nevents) {
        const kx_run_event *b = &gold->events[first];
        snprintf(gs, sizeof gs, "%.4f %s [%.40s] '%.120s'", b->t, b->kind, b->phase, b->detail);
    }
    add_item(rep, "events", "%d of %d events differ (run %d, golden %d; time tol %g s); "
             "first #%d: run %s, golden %s", bad, n, run->nevents, gold->nevents, t.abs,
             first + 1, rs, gs);
}

/* ------------------------------------------------------------------ samples */

static long find_row(const kx_run_data *run, double t)
{
    long r = kx_runread_row_at(run, t);
    if (r < 0) return -1;
    if (fabs(run->col[0][r] - t) <= KX_COMPARE_T_ALIGN) return r;
    if (r + 1 < run->nrows && fabs(run->col[0][r + 1] - t) <= KX_COMPARE_T_ALIGN) return r + 1;
    return -1;
}

static int compare_samples(const kx_run_data *run, const kx_run_data *gold,
                           const kx_compare_opts *o, kx_compare_report *rep, char *err, size_t errsz)
{
    rep->golden_rows = gold->nrows;
    rep->run_rows = run->nrows;
    long *map = malloc(sizeof *map * (size_t)(gold->nrows + 1));
    if (!map) { snprintf(err, errsz, "out of memory"); return -1; }
    double first_missing = 0;
    for (long i = 0; i < gold->nrows; i++) {
        map[i] = find_row(run, gold->col[0][i]);
        if (map[i] < 0 && rep->missing_times++ == 0) first_missing = gold->col[0][i];
    }
    if (rep->missing_times) {
        if (run->nrows)
            add_item(rep, "t_s", "%ld of %ld golden times are not in the run (first %.4f s; "
                     "the run has %.4f..%.4f s)", rep->missing_times, gold->nrows,
                     first_missing, run->col[0][0], run->col[0][run->nrows - 1]);
        else
            add_item(rep, "t_s", "the run has no samples (the golden has %ld)", gold->nrows);
    }
    for (int j = 1; j < gold->ncols; j++) {
        kx_compare_col *c = &rep->col[rep->ncols++];
        memset(c, 0, sizeof *c);
        snprintf(c->name, sizeof c->name, "%s", gold->col_name[j]);
        c->tol = column_tol(o, c->name);
        int rj = kx_runread_col(run, c->name);
        if (rj < 0) { c->missing = 1; rep->nmismatch++; continue; }
        for (long i = 0; i < gold->nrows; i++) {
            if (map[i] < 0) continue;
            double a = run->col[rj][map[i]], b = gold->col[j][i], d;
            int ok = within(a, b, c->tol, &d);
            c->n++;
            if (d > c->max_diff) {
                c->max_diff = d;
                c->max_t = gold->col[0][i];
                c->max_run = a;
                c->max_gold = b;
            }
            if (!ok && c->nbad++ == 0) {
                c->first_t = gold->col[0][i];
                c->first_run = a;
                c->first_gold = b;
            }
        }
        if (c->nbad) rep->nmismatch++;
    }
    for (int j = 0; j < run->ncols; j++)
        if (kx_runread_col(gold, run->col_name[j]) < 0) rep->extra_cols++;
    free(map);
    return 0;
}

/* ------------------------------------------------------------------ compare */

/* A JSON number anywhere under o that is not finite (cJSON reads 1e999 as
** inf): its key path into path, 1; else 0. */
static int json_nonfinite(const cJSON *o, char *path, size_t pathsz, size_t at)
{
    for (const cJSON *c = o ? o->child : NULL; c; c = c->next) {
        int w = c->string ? snprintf(path + at, pathsz - at, "%s%s", at ? "." : "", c->string)
                          : snprintf(path + at, pathsz - at, "[]");
        size_t nat = (w < 0 || (size_t)w >= pathsz - at) ? pathsz - 1 : at + (size_t)w;
        if (cJSON_IsNumber(c) && !isfinite(c->valuedouble)) return 1;
        if (json_nonfinite(c, path, pathsz, nat)) return 1;
        path[at] = '\0';
    }
    return 0;
}

/* A golden holds finite numbers only: an inf there makes its tolerance
** infinite (abs + rel x inf), a NaN matches only NaN. */
static int golden_finite(const kx_run_data *gold, const cJSON *gj, char *err, size_t errsz)
{
    char path[256] = "";
    for (int j = 0; j < gold->ncols; j++)
        for (long i = 0; i < gold->nrows; i++)
            if (!isfinite(gold->col[j][i])) {
                snprintf(err, errsz, "%s/samples.csv: row %ld (data line %ld), column %s: %g is "
                         "not a finite number; a golden log holds finite values only",
                         gold->dir, i + 2, i + 1, gold->col_name[j], gold->col[j][i]);
                return -1;
            }
    for (int k = 0; k < gold->nevents; k++)
        if (!isfinite(gold->events[k].t)) {
            snprintf(err, errsz, "%s/events.csv: event %d (%s): its time is not a finite "
                     "number; a golden log holds finite values only", gold->dir, k + 1,
                     gold->events[k].kind);
            return -1;
        }
    if (json_nonfinite(gj, path, sizeof path, 0)) {
        snprintf(err, errsz, "%s/run.json: %s is not a finite number; a golden log holds "
                 "finite values only", gold->dir, path);
        return -1;
    }
    return 0;
}

int kx_compare_runs(const kx_run_data *run, const kx_run_data *gold, const kx_compare_opts *o,
                    kx_compare_report *rep, char *err, size_t errsz)
{
    memset(rep, 0, sizeof *rep);
    cJSON *gj = kx_run_json_parse(gold, err, errsz);
    if (!gj) return -1;
    cJSON *rj = kx_run_json_parse(run, err, errsz);
    if (!rj) { cJSON_Delete(gj); return -1; }
    int rc = -1;
    if (!cJSON_IsString(cJSON_GetObjectItemCaseSensitive(gj, "status"))) {
        snprintf(err, errsz, "%s/run.json: no \"status\" (not a golden log)", gold->dir);
        goto out;
    }
    if (golden_finite(gold, gj, err, errsz) != 0) goto out;
    for (int i = 0; o && i < o->ntol; i++) {
        const char *nm = o->tol[i].name;
        int known;
        if (!strcmp(nm, "t_s")) {
            snprintf(err, errsz, "--tol t_s: rows are aligned by t_s (within %g s), not "
                     "compared; use --tol events=ABS for event times", KX_COMPARE_T_ALIGN);
            goto out;
        }
        if (!strcmp(nm, "events")) known = 1;
        else if (!strncmp(nm, "summary.", 8))
            known = has_key(cJSON_GetObjectItemCaseSensitive(gj, "summary"), nm + 8);
        else known = kx_runread_col(gold, nm) >= 0;
        if (!known) {
            snprintf(err, errsz, "--tol %s: no such %s in the golden %s", nm,
                     strncmp(nm, "summary.", 8) ? "column" : "summary key", gold->dir);
            goto out;
        }
    }
    /* The summary is computed from the logged samples: it is compared only
    ** when the run logged at the rate of the golden's source run (judged by
    ** the spacing of the first two samples). */
    const cJSON *gdt = cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(gj, "golden"), "run_sample_dt_s");
    if (cJSON_IsNumber(gdt) && run->nrows >= 2) {
        double rdt = run->col[0][1] - run->col[0][0];
        if (fabs(rdt - gdt->valuedouble) > KX_COMPARE_T_ALIGN) {
            rep->summary_rate_run = 1 / rdt;
            rep->summary_rate_golden = 1 / gdt->valuedouble;
        }
    }
    if (compare_samples(run, gold, o, rep, err, errsz) != 0) goto out;
    compare_events(run, gold, o, rep);
    compare_result(gj, rj, o, rep);
    rc = 0;
out:
    cJSON_Delete(gj);
    cJSON_Delete(rj);
    if (rc != 0) kx_compare_report_free(rep);
    return rc;
}

/* -------------------------------------------------------------------- print */

void kx_compare_print(FILE *f, const kx_run_data *run, const kx_run_data *gold,
                      const kx_compare_report *rep)
{
    fprintf(f, "compare %s\n   with %s\n", run->dir, gold->dir);
    fprintf(f, "samples: %ld golden rows, %ld in the run, %ld golden times missing "
            "(rows aligned by t_s within %g s)\n", rep->golden_rows, rep->run_rows,
            rep->missing_times, KX_COMPARE_T_ALIGN);
    fprintf(f, "%-22s %8s %8s %10s %9s %9s  %s\n", "column", "abs_tol", "rel_tol",
            "max|diff|", "at_t_s", "bad/n", "first out of tolerance: t_s run golden");
    for (int j = 0; j < rep->ncols; j++) {
        const kx_compare_col *c = &rep->col[j];
        if (c->missing) {
            fprintf(f, "%-22s %8.3g %8.3g %10s %9s %9s  MISSING from the run\n", c->name,
                    c->tol.abs, c->tol.rel, "-", "-", "-");
            continue;
        }
        char bn[32];
        snprintf(bn, sizeof bn, "%ld/%ld", c->nbad, c->n);
        char at[32] = "-";
        if (c->max_diff > 0) snprintf(at, sizeof at, "%.4f", c->max_t);
        fprintf(f, "%-22s %8.3g %8.3g %10.3e %9s %9s  ", c->name, c->tol.abs, c->tol.rel,
                c->max_diff, at, bn);
        if (c->nbad) fprintf(f, "%.4f %.8g %.8g  FAIL\n", c->first_t, c->first_run, c->first_gold);
        else fprintf(f, "ok\n");
    }
    if (rep->extra_cols)
        fprintf(f, "(%d run column%s not in the golden, not compared)\n", rep->extra_cols,
                rep->extra_cols == 1 ? "" : "s");
    int ev_bad = 0, res_bad = 0;
    for (int i = 0; i < rep->nitems; i++) {
        if (!strcmp(rep->items[i].name, "events")) ev_bad = 1;
        else if (strcmp(rep->items[i].name, "t_s") != 0) res_bad++;
    }
    fprintf(f, "events: %d golden, %d in the run: %s\n", rep->golden_events, rep->run_events,
            ev_bad ? "DIFFER" : "ok");
    fprintf(f, "result: status %s (golden %s); %d summary values compared; %d result "
            "mismatch%s\n", run->status[0] ? run->status : "?", gold->status,
            rep->summary_values, res_bad, res_bad == 1 ? "" : "es");
    if (rep->summary_rate_run != rep->summary_rate_golden)
        fprintf(f, "(summary not compared: the run logged at %g Hz, the golden's run at "
                "%g Hz)\n", rep->summary_rate_run, rep->summary_rate_golden);
    for (int j = 0; j < rep->ncols; j++) {
        const kx_compare_col *c = &rep->col[j];
        if (c->missing)
            fprintf(f, "MISMATCH %s column missing from the run\n", c->name);
        else if (c->nbad)
            fprintf(f, "MISMATCH %s first t_s=%.4f run=%.8g golden=%.8g; max|diff|=%.4g at "
                    "t_s=%.4f (run=%.8g golden=%.8g); %ld of %ld samples out of "
                    "%g + %g*|golden|\n", c->name, c->first_t, c->first_run, c->first_gold,
                    c->max_diff, c->max_t, c->max_run, c->max_gold, c->nbad, c->n,
                    c->tol.abs, c->tol.rel);
    }
    for (int i = 0; i < rep->nitems; i++)
        fprintf(f, "MISMATCH %s %s\n", rep->items[i].name, rep->items[i].what);
    if (rep->nmismatch) fprintf(f, "RESULT: FAIL (%d mismatch%s)\n", rep->nmismatch,
                                rep->nmismatch == 1 ? "" : "es");
    else fprintf(f, "RESULT: PASS\n");
}
