#include "kx_report_study.h"
#include "kx_base.h"
#include "kx_clock.h"
#include "kx_html.h"
#include "kx_path.h"
#include "kx_studydb.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* The figures a scatter plot can show: a summary column, or the two the
** page derives (the phases' highest knee_hi_deg, the run's wall time). */
#define FIG_PEAK_KNEE (-2)
#define FIG_WALL (-3)
static const struct { const char *name, *label; } figs[] = {
    { "peak_force_N", "peak actuator force" },
    { "rms_force_N", "RMS actuator force" },
    { "margin_N", "margin to the force limit" },
    { "peak_knee_deg", "peak commanded knee (highest knee_hi_deg of the phases)" },
    { "peak_power_W", "peak actuator power" },
    { "work_positive_J", "positive work" },
    { "peak_b_force_N", "peak |B| force" },
    { "max_knee_tracking_error_deg", "max knee tracking error" },
    { "actuator_force_vs_ref_pct", "actuator force: Bullet vs reference" },
    { "stop_t_s", "time of the stop" },
    { "wall_time_s", "wall time of the run" },
};
#define NFIGS ((int)(sizeof figs / sizeof figs[0]))

static int fig_src(int f)
{
    if (!strcmp(figs[f].name, "peak_knee_deg")) return FIG_PEAK_KNEE;
    if (!strcmp(figs[f].name, "wall_time_s")) return FIG_WALL;
    return kx_studydb_col_index(figs[f].name);
}

static double fig_of(const kx_studydb_row *w, int src)
{
    if (src == FIG_PEAK_KNEE) return w->peak_knee_deg;
    if (src == FIG_WALL) return w->wall_time_s;
    if (src < 0 || !w->has_summary) return NAN;
    return w->fig[src];
}

static double col(const kx_studydb_row *w, const char *name)
{
    int i = kx_studydb_col_index(name);
    return i >= 0 && w->has_summary ? w->fig[i] : NAN;
}

/* ------------------------------------------------------------------ */

typedef struct page {
    const char *dir;                 /* the study folder as given */
    char link_base[PATH_MAX + 16];   /* prefix of links to the runs' reports */
    const kx_studydb_table *t;
} page;

/* How the page reaches the study folder: "" when the page is in it, the
** folder's path relative to the page's folder when below it, else a
** file:// URL of its real path. */
static void link_base(page *pg, const char *out)
{
    char od[KX_PATH_MAX], ro[PATH_MAX], rs[PATH_MAX];
    snprintf(od, sizeof od, "%s", out);
    char *sl = strrchr(od, '/');
    if (sl) *sl = 0; else snprintf(od, sizeof od, ".");
    pg->link_base[0] = 0;
    if (!realpath(od, ro) || !realpath(pg->dir, rs)) {
        snprintf(pg->link_base, sizeof pg->link_base, "%s/", pg->dir);
        return;
    }
    size_t n = strlen(ro);
    if (!strcmp(ro, rs)) return;
    if (!strncmp(rs, ro, n) && rs[n] == '/' && n > 1)
        snprintf(pg->link_base, sizeof pg->link_base, "%s/", rs + n + 1);
    else
        snprintf(pg->link_base, sizeof pg->link_base, "file://%s/", rs);
}

static const char *status_of(const kx_studydb_row *w)
{
    return w->status[0] ? w->status : "not run";
}

/* The run's directory and a link to its report.html when there is one. */
static void run_cell(kx_sb *h, const page *pg, const kx_studydb_row *w)
{
    kx_sb_puts(h, "<td class=\"mono\">");
    if (!w->run_dir) {
        kx_sb_html(h, w->dir);
        kx_sb_puts(h, "/ (no run directory)</td>");
        return;
    }
    char p[KX_PATH_MAX];
    struct stat sb;
    int has = snprintf(p, sizeof p, "%s/%s/report.html", pg->dir, w->run_dir) < (int)sizeof p &&
              stat(p, &sb) == 0 && S_ISREG(sb.st_mode);
    if (has) {
        kx_sb_puts(h, "<a href=\"");
        kx_sb_html(h, pg->link_base);
        kx_sb_html(h, w->run_dir);
        kx_sb_puts(h, "/report.html\">");
    }
    kx_sb_html(h, w->run_dir);
    if (has) kx_sb_puts(h, "</a>");
    kx_sb_puts(h, "</td>");
}

static void values_cells(kx_sb *h, const kx_studydb_table *t, const kx_studydb_row *w)
{
    for (int k = 0; k < t->nkeys; k++) {
        kx_sb_puts(h, "<td>");
        kx_sb_html(h, w->text[k] ? w->text[k] : "");
        kx_sb_puts(h, "</td>");
    }
}

static void keys_heads(kx_sb *h, const kx_studydb_table *t)
{
    for (int k = 0; k < t->nkeys; k++) {
        kx_sb_puts(h, "<th class=\"mono\">");
        kx_sb_html(h, t->key[k].key);
        kx_sb_puts(h, "</th>");
    }
}

static void num_cell(kx_sb *h, const kx_studydb_row *w, const char *name)
{
    double v = !strcmp(name, "peak_knee_deg") ? w->peak_knee_deg
               : !strcmp(name, "wall_time_s") ? w->wall_time_s : col(w, name);
    kx_sb_printf(h, "<td data-key=\"v%ld.%s\">", w->id, name);
    kx_sb_num6(h, v);
    kx_sb_puts(h, "</td>");
}

static void col_head(kx_sb *h, const char *name)
{
    char label[96];
    const char *unit;
    kx_html_key_label(name, label, sizeof label, &unit);
    kx_sb_puts(h, "<th>");
    kx_sb_html(h, label);
    kx_sb_printf(h, "<br><span class=\"unit\">%s</span></th>", unit);
}

/* ------------------------------------------------------------------ */
/* sections                                                            */

/* A line in yellow when some variants did not complete. */
static void warn_line(kx_sb *h, const kx_studydb_table *t)
{
    size_t bad = 0, stopped = 0, notrun = 0;
    for (size_t r = 0; r < t->nrows; r++) {
        const char *s = t->row[r].status;
        if (!*s) notrun++;
        else if (!strcmp(s, "stopped")) stopped++;
        else if (strcmp(s, "complete")) bad++;
    }
    if (stopped || bad || notrun)
        kx_sb_printf(h, "<p class=\"warn\" id=\"kx-incomplete\">Of %zu variants, %zu stopped, "
                        "%zu failed, were refused or interrupted, %zu have not run.</p>\n",
                     t->nrows, stopped, bad, notrun);
}

static void header(kx_sb *h, const page *pg)
{
    const kx_studydb_table *t = pg->t;
    kx_sb_puts(h, "<header><h1>Study ");
    kx_sb_html(h, t->name[0] ? t->name : "(unnamed)");
    kx_sb_puts(h, "</h1></header>\n<nav><a href=\"#status\">status</a><a href=\"#factors\">factors</a>"
                  "<a href=\"#worst\">worst cases</a><a href=\"#scatter\">figures</a>"
                  "<a href=\"#variants\">variants</a></nav>\n");
    warn_line(h, t);
    kx_sb_puts(h, "<div class=\"info\"><div><h2>Study</h2><table class=\"kv\">");
    const char *kv[][2] = {
        { "name", t->name }, { "base script", t->base }, { "combine", t->combine },
        { "created (UTC)", t->created_utc }, { "software", t->software }, { "folder", pg->dir },
    };
    for (size_t i = 0; i < sizeof kv / sizeof kv[0]; i++) {
        kx_sb_printf(h, "<tr><th>%s</th><td>", kv[i][0]);
        kx_sb_html(h, kv[i][1]);
        kx_sb_puts(h, "</td></tr>");
    }
    kx_sb_printf(h, "<tr><th>variants</th><td data-key=\"variants\">%zu</td></tr>"
                    "<tr><th>factor keys</th><td>%d</td></tr></table></div>\n", t->nrows, t->nkeys);
}

/* The kind of a stop cause or failure: its text without the command's
** prefix ("kneexo run: ", "--set K=V: ") up to the first number standing
** alone or parenthesis ("force limit: |F| reached 60.0 N" -> "force limit:
** |F| reached"). */
static void reason_kind(const char *c, char *buf, size_t bufsz)
{
    if (!strncmp(c, "kneexo ", 7)) {
        const char *q = strstr(c, ": ");
        if (q) c = q + 2;
    }
    if (!strncmp(c, "--set ", 6)) {
        const char *q = strstr(c, ": ");
        if (q) c = q + 2;
    }
    size_t n = 0;
    for (; c[n] && c[n] != '(' && c[n] != '\n'; n++)
        if (c[n] >= '0' && c[n] <= '9' && (n == 0 || c[n - 1] == ' ' || c[n - 1] == '-')) break;
    while (n && (c[n - 1] == ' ' || c[n - 1] == ':' || c[n - 1] == '-')) n--;
    if (n > 120) n = 120;
    snprintf(buf, bufsz, "%.*s", (int)n, c);
}

static void status_section(kx_sb *h, const page *pg)
{
    static const char *const sts[] = { "complete", "stopped", "refused", "failed", "interrupted",
                                       "not run" };
    enum { NST = sizeof sts / sizeof sts[0] };
    const kx_studydb_table *t = pg->t;
    size_t cnt[NST] = { 0 }, other = 0;
    for (size_t r = 0; r < t->nrows; r++) {
        const char *s = status_of(&t->row[r]);
        int k;
        for (k = 0; k < NST && strcmp(s, sts[k]); k++) {}
        if (k < NST) cnt[k]++; else other++;
    }
    kx_sb_puts(h, "<div><h2 id=\"status\">Run status</h2>\n");
    kx_sb_puts(h, "<table class=\"grid\" id=\"kx-status\"><tr><th>status</th><th>variants</th>"
                  "<th>reasons (variants)</th></tr>\n");
    char none[160] = "";
    for (int k = 0; k < NST; k++) {
        if (k > 1 && !cnt[k]) {          /* a status no variant has: named below the table */
            size_t l = strlen(none);
            snprintf(none + l, sizeof none - l, "%s%s", l ? ", " : "", sts[k]);
            continue;
        }
        kx_sb_printf(h, "<tr%s><td>%s</td><td data-key=\"count.%s\">%zu</td><td>",
                     k >= 1 && k <= 4 && cnt[k] ? " class=\"bad\"" : "", sts[k], sts[k], cnt[k]);
        /* distinct kinds of reason with their counts (at most 20 kinds) */
        char kinds[20][160];
        size_t kn[20];
        int nk = 0;
        size_t more = 0;
        for (size_t r = 0; r < t->nrows && k < 5; r++) {
            const kx_studydb_row *w = &t->row[r];
            if (strcmp(status_of(w), sts[k])) continue;
            const char *why = w->reason ? w->reason : w->stop_cause;
            if (!why || !*why) continue;
            char kd[160];
            reason_kind(why, kd, sizeof kd);
            int j;
            for (j = 0; j < nk && strcmp(kinds[j], kd); j++) {}
            if (j < nk) kn[j]++;
            else if (nk < 20) { snprintf(kinds[nk], sizeof kinds[nk], "%s", kd); kn[nk++] = 1; }
            else more++;
        }
        for (int j = 0; j < nk; j++) {
            if (j) kx_sb_puts(h, "; ");
            kx_sb_html(h, kinds[j]);
            kx_sb_printf(h, " (%zu)", kn[j]);
        }
        if (more) kx_sb_printf(h, "; %zu of other kinds", more);
        kx_sb_puts(h, "</td></tr>\n");
    }
    if (other) kx_sb_printf(h, "<tr><td>other</td><td>%zu</td><td></td></tr>\n", other);
    kx_sb_puts(h, "</table>\n");
    if (none[0]) {
        char *last = strrchr(none, ',');
        kx_sb_puts(h, "<p class=\"hint\">No variant ");
        if (last) {
            *last = 0;
            kx_sb_printf(h, "%s or%s", none, last + 1);
        } else {
            kx_sb_puts(h, none);
        }
        kx_sb_puts(h, ".</p>\n");
    }
    kx_sb_puts(h, "</div>\n");
}

typedef struct level { const char *text; size_t n; } level;

static int level_cmp(const void *a, const void *b)
{
    const level *x = a, *y = b;
    char *e1, *e2;
    double u = strtod(x->text, &e1), v = strtod(y->text, &e2);
    if (!*e1 && !*e2 && *x->text && *y->text && u != v) return u < v ? -1 : 1;
    return strcmp(x->text, y->text);
}

static int factors_section(kx_sb *h, const page *pg)
{
    const kx_studydb_table *t = pg->t;
    kx_sb_puts(h, "<div><h2 id=\"factors\">Factors</h2>\n<table class=\"grid\" id=\"kx-factors\">"
                  "<tr><th>factor</th><th>key</th><th>levels</th><th>values</th>"
                  "<th>variants per value</th></tr>\n");
    level *lv = malloc(sizeof *lv * (t->nrows + 1));
    if (!lv) return -1;
    for (int k = 0; k < t->nkeys; k++) {
        /* the distinct values and how many variants take each */
        size_t n = 0;
        for (size_t r = 0; r < t->nrows; r++) {
            const char *s = t->row[r].text[k] ? t->row[r].text[k] : "";
            lv[n].text = s;
            lv[n++].n = 1;
        }
        qsort(lv, n, sizeof *lv, level_cmp);
        size_t m = 0;
        for (size_t i = 0; i < n; i++) {
            if (m && !strcmp(lv[m - 1].text, lv[i].text)) lv[m - 1].n++;
            else lv[m++] = lv[i];
        }
        size_t nmin = m ? lv[0].n : 0, nmax = nmin;
        for (size_t i = 0; i < m; i++) {
            if (lv[i].n < nmin) nmin = lv[i].n;
            if (lv[i].n > nmax) nmax = lv[i].n;
        }
        kx_sb_printf(h, "<tr><td>%d</td><td class=\"mono\">", t->key[k].factor);
        kx_sb_html(h, t->key[k].key);
        kx_sb_printf(h, "</td><td data-key=\"factor[%d].levels\">%ld</td><td>", k, t->key[k].levels);
        if (m <= 12) {
            for (size_t i = 0; i < m; i++) {
                if (i) kx_sb_puts(h, ", ");
                kx_sb_html(h, lv[i].text);
            }
        } else {
            kx_sb_printf(h, "%zu distinct, from ", m);
            kx_sb_html(h, lv[0].text);
            kx_sb_puts(h, " to ");
            kx_sb_html(h, lv[m - 1].text);
        }
        if (nmin == nmax) kx_sb_printf(h, "</td><td>%zu each</td></tr>\n", nmin);
        else kx_sb_printf(h, "</td><td>%zu to %zu</td></tr>\n", nmin, nmax);
    }
    free(lv);
    kx_sb_puts(h, "</table></div></div>\n");
    return 0;
}

/* Sorting variants by a figure (NaN last), then by id. */
static const kx_studydb_table *sort_t;
static int sort_col, sort_desc;

static int row_cmp(const void *a, const void *b)
{
    const kx_studydb_row *x = &sort_t->row[*(const size_t *)a];
    const kx_studydb_row *y = &sort_t->row[*(const size_t *)b];
    double u = x->has_summary ? x->fig[sort_col] : NAN;
    double v = y->has_summary ? y->fig[sort_col] : NAN;
    if (isnan(u) != isnan(v)) return isnan(u) ? 1 : -1;
    if (!isnan(u) && u != v) return (u < v) != sort_desc ? -1 : 1;
    return x->id < y->id ? -1 : x->id > y->id;
}

static const char *const worst_cols[] = { "peak_force_N", "margin_N", "rms_force_N",
                                          "peak_power_W" };

static void worst_table(kx_sb *h, const page *pg, size_t *ix, const char *id, const char *title,
                        const char *by, int desc)
{
    const kx_studydb_table *t = pg->t;
    sort_t = t;
    sort_col = kx_studydb_col_index(by);
    sort_desc = desc;
    qsort(ix, t->nrows, sizeof *ix, row_cmp);
    kx_sb_printf(h, "<h3>%s</h3>\n<div class=\"scroll\"><table class=\"grid\" id=\"%s\"><tr>"
                    "<th>#</th><th>variant</th>", title, id);
    keys_heads(h, t);
    kx_sb_puts(h, "<th>status</th>");
    for (size_t c = 0; c < sizeof worst_cols / sizeof worst_cols[0]; c++) col_head(h, worst_cols[c]);
    kx_sb_puts(h, "<th>run directory (its report when it has one)</th></tr>\n");
    int shown = 0;
    for (size_t i = 0; i < t->nrows && shown < KX_REPORT_STUDY_WORST; i++) {
        const kx_studydb_row *w = &t->row[ix[i]];
        if (!w->has_summary || isnan(w->fig[sort_col])) break;
        shown++;
        kx_sb_printf(h, "<tr data-variant=\"%ld\"%s><td>%d</td><td>%ld</td>", w->id,
                     strcmp(w->status, "complete") ? " class=\"bad\"" : "", shown, w->id);
        values_cells(h, t, w);
        kx_sb_puts(h, "<td>");
        kx_sb_html(h, status_of(w));
        kx_sb_puts(h, "</td>");
        for (size_t c = 0; c < sizeof worst_cols / sizeof worst_cols[0]; c++)
            num_cell(h, w, worst_cols[c]);
        run_cell(h, pg, w);
        kx_sb_puts(h, "</tr>\n");
    }
    kx_sb_puts(h, "</table></div>\n");
    if (!shown) kx_sb_puts(h, "<p>No variant has a summary yet.</p>\n");
}

static void stops_table(kx_sb *h, const page *pg)
{
    const kx_studydb_table *t = pg->t;
    size_t n = 0;
    for (size_t r = 0; r < t->nrows; r++)
        if (t->row[r].status[0] && strcmp(t->row[r].status, "complete")) n++;
    kx_sb_printf(h, "<h3>Stops and failures (%zu)</h3>\n", n);
    if (!n) { kx_sb_puts(h, "<p>Every collected variant completed.</p>\n"); return; }
    kx_sb_puts(h, "<div class=\"scroll short\"><table class=\"grid\" id=\"kx-stops\"><tr>"
                  "<th>variant</th>");
    keys_heads(h, t);
    kx_sb_puts(h, "<th>status</th><th>exit code</th>");
    col_head(h, "stop_t_s");
    col_head(h, "peak_force_N");
    kx_sb_puts(h, "<th>cause or reason</th><th>run directory</th></tr>\n");
    size_t shown = 0;
    for (size_t r = 0; r < t->nrows && shown < KX_REPORT_STUDY_MAX_STOPS; r++) {
        const kx_studydb_row *w = &t->row[r];
        if (!w->status[0] || !strcmp(w->status, "complete")) continue;
        shown++;
        kx_sb_printf(h, "<tr data-variant=\"%ld\" class=\"bad\"><td>%ld</td>", w->id, w->id);
        values_cells(h, t, w);
        kx_sb_puts(h, "<td>");
        kx_sb_html(h, w->status);
        if (w->exit_code >= 0) kx_sb_printf(h, "</td><td>%d</td>", w->exit_code);
        else kx_sb_puts(h, "</td><td>–</td>");
        num_cell(h, w, "stop_t_s");
        num_cell(h, w, "peak_force_N");
        kx_sb_puts(h, "<td>");
        kx_sb_html(h, w->stop_cause ? w->stop_cause : w->reason ? w->reason : "");
        kx_sb_puts(h, "</td>");
        run_cell(h, pg, w);
        kx_sb_puts(h, "</tr>\n");
    }
    kx_sb_puts(h, "</table></div>\n");
    if (shown < n)
        kx_sb_printf(h, "<p>The first %zu of %zu are listed; the database has every one "
                        "(runs.status, runs.reason).</p>\n", shown, n);
}

static void variants_table(kx_sb *h, const page *pg)
{
    const kx_studydb_table *t = pg->t;
    kx_sb_puts(h, "<h2 id=\"variants\">Variants</h2>\n");
    if (t->nrows > KX_REPORT_STUDY_MAX_TABLE) {
        kx_sb_printf(h, "<p>%zu variants: more than the %d this page lists; the database holds "
                        "them (variants, runs, summary).</p>\n", t->nrows, KX_REPORT_STUDY_MAX_TABLE);
        return;
    }
    static const char *const cols[] = { "peak_force_N", "rms_force_N", "margin_N", "peak_knee_deg",
                                        "peak_power_W", "work_positive_J", "stop_t_s", "wall_time_s" };
    kx_sb_puts(h, "<details><summary>every variant, its values and figures</summary>\n"
                  "<div class=\"scroll short\"><table class=\"grid\" id=\"kx-variants\"><tr>"
                  "<th>variant</th>");
    keys_heads(h, t);
    kx_sb_puts(h, "<th>status</th>");
    for (size_t c = 0; c < sizeof cols / sizeof cols[0]; c++) col_head(h, cols[c]);
    kx_sb_puts(h, "<th>run directory</th></tr>\n");
    for (size_t r = 0; r < t->nrows; r++) {
        const kx_studydb_row *w = &t->row[r];
        kx_sb_printf(h, "<tr data-variant=\"%ld\"%s><td>%ld</td>", w->id,
                     w->status[0] && strcmp(w->status, "complete") ? " class=\"bad\"" : "", w->id);
        values_cells(h, t, w);
        kx_sb_puts(h, "<td>");
        kx_sb_html(h, status_of(w));
        kx_sb_puts(h, "</td>");
        for (size_t c = 0; c < sizeof cols / sizeof cols[0]; c++) num_cell(h, w, cols[c]);
        run_cell(h, pg, w);
        kx_sb_puts(h, "</tr>\n");
    }
    kx_sb_puts(h, "</table></div></details>\n");
}

/* The scatter plots' data: per key its values (numbers, or indexes into its
** categories when a value is text), per figure the variants' values. */
static void scatter_json(kx_sb *b, kx_sb *h, const page *pg)
{
    const kx_studydb_table *t = pg->t;
    kx_sb_puts(h, "<h2 id=\"scatter\">Figures against each factor</h2>\n<p class=\"hint\">"
                  "<label>figure: <select id=\"kx-fig\">");
    for (int f = 0; f < NFIGS; f++) {
        char label[96];
        const char *unit;
        kx_html_key_label(figs[f].name, label, sizeof label, &unit);
        kx_sb_printf(h, "<option value=\"%d\"%s>", f, f ? "" : " selected");
        kx_sb_html(h, figs[f].label);
        kx_sb_printf(h, " (%s)</option>", unit);
    }
    kx_sb_puts(h, "</select></label> — each point a variant: <span style=\"color:#1f5fa8\">■</span> "
                  "complete, <span style=\"color:#c92a2a\">■</span> stopped (its peak is the limit it "
                  "reached); the grey line joins the mean of the complete runs at each value "
                  "(when values repeat); hover for a variant's values."
                  "</p>\n<div class=\"figs\">\n");
    kx_sb_puts(b, "{\"kind\":\"study\",\"id\":[");
    for (size_t r = 0; r < t->nrows; r++) kx_sb_printf(b, r ? ",%ld" : "%ld", t->row[r].id);
    kx_sb_puts(b, "],\"st\":\"");
    for (size_t r = 0; r < t->nrows; r++) {
        const char *s = t->row[r].status;
        kx_sb_puts(b, !strcmp(s, "complete") ? "c" : !strcmp(s, "stopped") ? "s" : !*s ? "p" : "f");
    }
    kx_sb_puts(b, "\",\"keys\":[");
    for (int k = 0; k < t->nkeys; k++) {
        int numeric = 1;
        for (size_t r = 0; r < t->nrows && numeric; r++)
            if (t->row[r].text[k] && isnan(t->row[r].num[k])) numeric = 0;
        kx_sb_puts(b, k ? ",{\"key\":" : "{\"key\":");
        kx_sb_jstr(b, t->key[k].key);
        kx_sb_puts(b, ",\"x\":[");
        if (numeric) {
            for (size_t r = 0; r < t->nrows; r++) {
                if (r) kx_sb_puts(b, ",");
                kx_sb_jnum(b, t->row[r].num[k], 10);
            }
            kx_sb_puts(b, "]}");
        } else {
            /* categories in order of first appearance */
            const char **cat = malloc(sizeof *cat * (t->nrows + 1));
            size_t nc = 0;
            for (size_t r = 0; r < t->nrows; r++) {
                const char *s = t->row[r].text[k] ? t->row[r].text[k] : "";
                size_t c = 0;
                if (cat) {
                    for (c = 0; c < nc && strcmp(cat[c], s); c++) {}
                    if (c == nc) cat[nc++] = s;
                }
                kx_sb_printf(b, r ? ",%zu" : "%zu", c);
            }
            kx_sb_puts(b, "],\"cats\":[");
            for (size_t c = 0; c < nc; c++) {
                if (c) kx_sb_puts(b, ",");
                kx_sb_jstr(b, cat[c]);
            }
            kx_sb_puts(b, "]}");
            if (!cat) b->failed = 1;
            free(cat);
        }
        kx_sb_printf(h, "<figure><canvas class=\"kxfig\" data-kind=\"scatter\" data-i=\"%d\">"
                        "</canvas><figcaption><span class=\"kx-figname\">peak actuator force</span> "
                        "against <span class=\"mono\">", k);
        kx_sb_html(h, t->key[k].key);
        kx_sb_puts(h, "</span></figcaption></figure>\n");
    }
    kx_sb_puts(b, "],\"figs\":[");
    for (int f = 0; f < NFIGS; f++) {
        char label[96];
        const char *unit;
        kx_html_key_label(figs[f].name, label, sizeof label, &unit);
        int src = fig_src(f);
        kx_sb_puts(b, f ? ",{\"name\":" : "{\"name\":");
        kx_sb_jstr(b, figs[f].name);
        kx_sb_puts(b, ",\"label\":");
        kx_sb_jstr(b, figs[f].label);
        kx_sb_puts(b, ",\"unit\":");
        kx_sb_jstr(b, unit);
        kx_sb_puts(b, ",\"y\":[");
        for (size_t r = 0; r < t->nrows; r++) {
            if (r) kx_sb_puts(b, ",");
            kx_sb_jnum(b, fig_of(&t->row[r], src), 10);
        }
        kx_sb_puts(b, "]}");
    }
    kx_sb_puts(b, "],\"runs\":[");
    for (size_t r = 0; r < t->nrows; r++) {
        if (r) kx_sb_puts(b, ",");
        kx_sb_jstr(b, t->row[r].run_dir ? t->row[r].run_dir : t->row[r].dir);
    }
    kx_sb_puts(b, "]}");
    if (!t->nkeys) kx_sb_puts(h, "<p>The study has no factor.</p>\n");
    kx_sb_puts(h, "</div>\n");
}

int kx_report_study(const char *study_dir, const char *out_path, kx_report_stats *st,
                    char *err, size_t errsz)
{
    int why = KX_BAD_INPUT;
    memset(st, 0, sizeof *st);
    double t0 = kx_clock_s();
    kx_studydb *db;
    int rc = kx_studydb_open_dir(study_dir, 0, &db, err, errsz);
    if (rc != KX_OK) return rc;
    kx_studydb_table t;
    rc = kx_studydb_read(db, &t, err, errsz);
    kx_studydb_close(db);
    if (rc != KX_OK) return rc;
    st->read_s = kx_clock_s() - t0;
    t0 = kx_clock_s();
    page pg = { .dir = study_dir, .t = &t };
    link_base(&pg, out_path);
    kx_sb h, b;
    kx_sb_init(&h);
    kx_sb_init(&b);
    char title[260];
    snprintf(title, sizeof title, "kneexo study %s", t.name);
    kx_html_page_begin(&h, title);
    header(&h, &pg);
    status_section(&h, &pg);
    if (factors_section(&h, &pg) != 0) h.failed = 1;
    scatter_json(&b, &h, &pg);
    kx_sb_puts(&h, "<h2 id=\"worst\">Worst cases</h2>\n");
    size_t *ix = malloc(sizeof *ix * (t.nrows + 1));
    if (ix) {
        for (size_t r = 0; r < t.nrows; r++) ix[r] = r;
        worst_table(&h, &pg, ix, "kx-worst-peak", "Highest peak force", "peak_force_N", 1);
        worst_table(&h, &pg, ix, "kx-worst-margin", "Smallest margin to the force limit",
                    "margin_N", 0);
        free(ix);
    } else {
        h.failed = 1;
    }
    stops_table(&h, &pg);
    variants_table(&h, &pg);
    kx_html_page_end(&h, &b);
    st->build_s = kx_clock_s() - t0;
    st->runs = (int)(t.nrows > INT_MAX ? INT_MAX : t.nrows);
    kx_studydb_table_free(&t);
    rc = 0;
    if (h.failed || b.failed) {
        why = KX_INTERNAL;
        snprintf(err, errsz, "out of memory");
        rc = -1;
    } else {
        double tw = kx_clock_s();
        if (kx_html_write_file(out_path, h.p, h.len, err, errsz) != 0) {
            why = KX_IO;
            rc = -1;
        } else {
            st->write_s = kx_clock_s() - tw;
            st->bytes = h.len;
        }
    }
    kx_sb_free(&h);
    kx_sb_free(&b);
    return rc == 0 ? KX_OK : why;
}

