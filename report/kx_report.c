#include "kx_report.h"
#include "kx_base.h"
#include "kx_runs.h"
#include "kx_clock.h"
#include "kx_cycles.h"
#include "kx_html.h"
#include "kx_path.h"
#include "kx_runread.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define NPCT 101                 /* per-cycle points: 0, 1, ..., 100 % */
#define RAST_W 400               /* per-cycle overlay raster, pixels */
#define RAST_H 220
#define RAST_PTS 201

static const char *const palette[] = {
    "#1f5fa8", "#d9480f", "#2b8a3e", "#862e9c", "#c2255c", "#5c940d", "#0b7285", "#e67700"
};
static const unsigned char rast_rgb[3] = { 31, 95, 168 };

/* ------------------------------------------------------------------ */
/* one run, loaded                                                     */

typedef struct run {
    kx_run_data d;
    kx_cycles cy;
    cJSON *json;                 /* run.json (never NULL after load) */
    double dt;                   /* sample spacing, s */
} run;

static void run_free(run *r)
{
    kx_cycles_free(&r->cy);
    cJSON_Delete(r->json);
    kx_runread_free(&r->d);
}

/* A kx_status (kx_runread_load's; a run without run.json is bad input). */
static int run_load(const char *dir, run *r, char *err, size_t errsz)
{
    memset(r, 0, sizeof *r);
    int st = kx_runread_load(dir, &r->d, err, errsz);
    if (st != KX_OK) return st;
    if (!r->d.json_text) {
        snprintf(err, errsz, "%s/run.json: missing or unreadable", dir);
        kx_runread_free(&r->d);
        return KX_BAD_INPUT;
    }
    r->json = cJSON_Parse(r->d.json_text);
    if (!cJSON_IsObject(r->json)) {
        snprintf(err, errsz, "%s/run.json: not valid JSON", dir);
        cJSON_Delete(r->json);
        r->json = NULL;
        kx_runread_free(&r->d);
        return KX_BAD_INPUT;
    }
    if (r->d.nrows < 2) {
        snprintf(err, errsz, "%s/samples.csv: fewer than 2 samples", dir);
        run_free(r);
        return KX_BAD_INPUT;
    }
    r->dt = (r->d.col[0][r->d.nrows - 1] - r->d.col[0][0]) / (double)(r->d.nrows - 1);
    if (kx_cycles_find(&r->d, &r->cy, err, errsz) != 0) {
        run_free(r);
        return KX_BAD_INPUT;
    }
    return KX_OK;
}

static const cJSON *jget(const cJSON *o, const char *k)
{
    return cJSON_GetObjectItemCaseSensitive(o, k);
}

static const char *jstr(const cJSON *o, const char *k, const char *dflt)
{
    const cJSON *v = jget(o, k);
    return cJSON_IsString(v) ? v->valuestring : dflt;
}

static const cJSON *summary_of(const run *r, int phase)  /* -1: total */
{
    const cJSON *s = jget(r->json, "summary");
    if (phase < 0) return jget(s, "total");
    return cJSON_GetArrayItem(jget(s, "phases"), phase);
}

static int nphases_of(const run *r)
{
    return cJSON_GetArraySize(jget(jget(r->json, "summary"), "phases"));
}

static const char *phase_name(const run *r, int i)
{
    const cJSON *p = summary_of(r, i);
    const char *n = jstr(p, "name", NULL);
    if (n) return n;
    return i < r->d.nphases ? r->d.phase_name[i] : "";
}

/* ------------------------------------------------------------------ */
/* the header: session, status, patient, device                        */

static void kv_object(kx_sb *b, const char *title, const cJSON *o)
{
    if (!cJSON_IsObject(o)) return;
    kx_sb_puts(b, "<table class=\"kv\"><caption>");
    kx_sb_html(b, title);
    kx_sb_puts(b, "</caption>");
    const cJSON *it;
    cJSON_ArrayForEach(it, o) {
        char label[96];
        const char *unit;
        kx_html_key_label(it->string, label, sizeof label, &unit);
        kx_sb_puts(b, "<tr><th>");
        kx_sb_html(b, label);
        kx_sb_puts(b, "</th><td>");
        if (cJSON_IsNumber(it)) kx_sb_num6(b, it->valuedouble);
        else if (cJSON_IsString(it)) kx_sb_html(b, it->valuestring);
        else if (cJSON_IsBool(it)) kx_sb_puts(b, cJSON_IsTrue(it) ? "yes" : "no");
        else if (cJSON_IsArray(it) && cJSON_GetArraySize(it) <= 4) {
            const cJSON *e;
            int k = 0;
            cJSON_ArrayForEach(e, it) {
                if (k++) kx_sb_puts(b, " – ");
                if (cJSON_IsNumber(e)) kx_sb_num6(b, e->valuedouble);
            }
        } else kx_sb_puts(b, "…");
        if (*unit) { kx_sb_puts(b, " "); kx_sb_puts(b, unit); }
        kx_sb_puts(b, "</td></tr>");
    }
    kx_sb_puts(b, "</table>\n");
}

static void status_banner(kx_sb *b, const run *r)
{
    const char *status = jstr(r->json, "status", "unknown");
    const cJSON *stop = jget(r->json, "safety_stop");
    if (cJSON_IsObject(stop)) {
        kx_sb_puts(b, "<div class=\"stop\" id=\"kx-stop\">SAFETY STOP at <span data-key=\"safety_stop.t_s\">");
        kx_sb_num6(b, cJSON_GetNumberValue(jget(stop, "t_s")));
        kx_sb_puts(b, "</span> s: <span class=\"cause\">");
        kx_sb_html(b, jstr(stop, "cause", ""));
        kx_sb_puts(b, "</span></div>\n");
    } else if (strcmp(status, "complete") != 0) {
        kx_sb_puts(b, "<div class=\"stop\" id=\"kx-stop\">Status: ");
        kx_sb_html(b, status);
        const char *f = jstr(r->json, "failure", NULL);
        if (f) { kx_sb_puts(b, ": "); kx_sb_html(b, f); }
        kx_sb_puts(b, "</div>\n");
    }
}

static void control_table(kx_sb *b, const run *r);

static void run_header(kx_sb *b, const run *r)
{
    const cJSON *j = r->json;
    const cJSON *sc = jget(j, "script");
    kx_sb_puts(b, "<table class=\"kv\"><caption>Session</caption><tr><th>session</th><td id=\"kx-session\">");
    kx_sb_html(b, jstr(j, "session", ""));
    kx_sb_puts(b, "</td></tr><tr><th>status</th><td id=\"kx-status\" data-key=\"status\">");
    kx_sb_html(b, jstr(j, "status", "unknown"));
    kx_sb_puts(b, "</td></tr><tr><th>script</th><td>");
    kx_sb_html(b, jstr(sc, "path", ""));
    kx_sb_puts(b, "</td></tr><tr><th>script SHA-256</th><td class=\"mono\">");
    kx_sb_html(b, jstr(sc, "sha256", ""));
    const char *started = jstr(j, "started_utc", NULL);
    if (started) {
        kx_sb_puts(b, "</td></tr><tr><th>started (UTC)</th><td>");
        kx_sb_html(b, started);
    }
    kx_sb_puts(b, "</td></tr><tr><th>written (UTC)</th><td>");
    kx_sb_html(b, jstr(j, "written_utc", ""));
    const cJSON *ctl = jget(j, "control");
    const cJSON *sd = jget(jget(j, "summary"), "drive");
    kx_sb_puts(b, "</td></tr><tr><th>drive</th><td id=\"kx-drive-name\">");
    kx_sb_html(b, jstr(ctl, "device_drive", jstr(sd, "name", cJSON_IsObject(ctl) ? "" : "ideal (not recorded)")));
    kx_sb_puts(b, "</td></tr><tr><th>control</th><td id=\"kx-control-modes\">");
    const cJSON *cp = jget(ctl, "phases");
    if (cJSON_GetArraySize(cp) == 0) kx_sb_puts(b, "not recorded (position)");
    int one = 1;                                     /* the same mode in every phase */
    for (int i = 1; i < cJSON_GetArraySize(cp); i++)
        one &= !strcmp(jstr(cJSON_GetArrayItem(cp, i), "mode", ""),
                       jstr(cJSON_GetArrayItem(cp, 0), "mode", ""));
    for (int i = 0; i < cJSON_GetArraySize(cp); i++) {
        const cJSON *o = cJSON_GetArrayItem(cp, i);
        const char *m = jstr(o, "mode", "");
        const char *prev = i ? jstr(cJSON_GetArrayItem(cp, i - 1), "mode", "") : NULL;
        if (prev && !strcmp(prev, m)) continue;      /* a mode once per run of phases */
        if (i) kx_sb_puts(b, "; ");
        kx_sb_html(b, m);
        if (!one) {
            kx_sb_puts(b, " from ");
            kx_sb_html(b, jstr(o, "name", ""));
        }
    }
    kx_sb_puts(b, "</td></tr><tr><th>simulated</th><td>");
    kx_sb_num6(b, cJSON_GetNumberValue(jget(j, "simulated_s")));
    kx_sb_puts(b, " s</td></tr><tr><th>log rate</th><td>");
    kx_sb_num6(b, cJSON_GetNumberValue(jget(j, "log_rate_hz")));
    kx_sb_puts(b, " Hz</td></tr><tr><th>cycles</th><td>");
    kx_sb_printf(b, "%d (%d full)", r->cy.n, r->cy.nfull);
    kx_sb_puts(b, "</td></tr><tr><th>MLCP fallbacks</th><td>");
    kx_sb_num6(b, cJSON_GetNumberValue(jget(j, "mlcp_fallbacks")));
    kx_sb_puts(b, "</td></tr><tr><th>software</th><td>");
    kx_sb_html(b, jstr(j, "software", ""));
    kx_sb_puts(b, "</td></tr><tr><th>run directory</th><td class=\"mono\">");
    kx_sb_html(b, r->d.dir);
    kx_sb_puts(b, "</td></tr></table>\n");
    const cJSON *model = jget(j, "model");
    kv_object(b, "Patient", jget(model, "patient"));
    kv_object(b, "Device limits", jget(j, "device_limits"));
    kv_object(b, "Solver", jget(j, "solver"));
    control_table(b, r);
    const cJSON *w = jget(j, "warnings");
    if (cJSON_GetArraySize(w) > 0) {
        kx_sb_puts(b, "<div class=\"warn\"><b>Warnings</b><ul>");
        const cJSON *e;
        cJSON_ArrayForEach(e, w) {
            kx_sb_puts(b, "<li>");
            if (cJSON_IsString(e)) kx_sb_html(b, e->valuestring);
            kx_sb_puts(b, "</li>");
        }
        kx_sb_puts(b, "</ul></div>\n");
    }
}

/* The summary table: one row per phase and the total, a column per number. */
static void summary_table(kx_sb *b, const run *r)
{
    const cJSON *tot = summary_of(r, -1);
    if (!cJSON_IsObject(tot)) return;
    kx_sb_puts(b, "<h2 id=\"summary\">Summary</h2>\n<div class=\"scroll\"><table class=\"grid\" id=\"kx-summary\"><tr><th>phase</th>");
    const cJSON *it;
    cJSON_ArrayForEach(it, tot) {
        if (!cJSON_IsNumber(it)) continue;
        char label[96];
        const char *unit;
        kx_html_key_label(it->string, label, sizeof label, &unit);
        kx_sb_puts(b, "<th>");
        kx_sb_html(b, label);
        if (*unit) { kx_sb_puts(b, "<br><span class=\"unit\">"); kx_sb_puts(b, unit); kx_sb_puts(b, "</span>"); }
        kx_sb_puts(b, "</th>");
    }
    kx_sb_puts(b, "</tr>\n");
    int np = nphases_of(r);
    for (int p = 0; p <= np; p++) {
        int ph = p < np ? p : -1;
        const cJSON *s = summary_of(r, ph);
        kx_sb_puts(b, ph < 0 ? "<tr class=\"total\"><th>total</th>" : "<tr><th>");
        if (ph >= 0) { kx_sb_html(b, phase_name(r, ph)); kx_sb_puts(b, "</th>"); }
        cJSON_ArrayForEach(it, tot) {
            if (!cJSON_IsNumber(it)) continue;
            const cJSON *v = jget(s, it->string);
            if (ph < 0) kx_sb_printf(b, "<td data-key=\"total.%s\">", it->string);
            else kx_sb_printf(b, "<td data-key=\"phases[%d].%s\">", ph, it->string);
            if (cJSON_IsNumber(v)) kx_sb_num6(b, v->valuedouble); else kx_sb_puts(b, "–");
            kx_sb_puts(b, "</td>");
        }
        kx_sb_puts(b, "</tr>\n");
    }
    kx_sb_puts(b, "</table></div>\n");
}

/* A per-phase table of one nested summary object (the Bullet-vs-reference
** errors, the forward reference of the force modes, the peak reference
** force): a column per number, data-key "total.KEY.SUB" / "phases[i].KEY.SUB".
** unit: the unit of every column, or NULL for the units the keys name. */
static void nested_table(kx_sb *b, const run *r, const char *key, const char *id,
                         const char *intro, const char *unit)
{
    const cJSON *tv = jget(summary_of(r, -1), key);
    if (!cJSON_IsObject(tv)) return;
    kx_sb_printf(b, "<p>%s</p>\n<div class=\"scroll\"><table class=\"grid\" id=\"%s\"><tr><th>phase</th>",
                 intro, id);
    const cJSON *it;
    cJSON_ArrayForEach(it, tv) {
        char label[96];
        const char *u = unit;
        if (unit) snprintf(label, sizeof label, "%s", it->string);
        else kx_html_key_label(it->string, label, sizeof label, &u);
        kx_sb_puts(b, "<th>");
        kx_sb_html(b, label);
        if (*u) kx_sb_printf(b, "<br><span class=\"unit\">%s</span>", u);
        kx_sb_puts(b, "</th>");
    }
    kx_sb_puts(b, "</tr>\n");
    int np = nphases_of(r);
    for (int p = 0; p <= np; p++) {
        int ph = p < np ? p : -1;
        const cJSON *v = jget(summary_of(r, ph), key);
        kx_sb_puts(b, ph < 0 ? "<tr class=\"total\"><th>total</th>" : "<tr><th>");
        if (ph >= 0) { kx_sb_html(b, phase_name(r, ph)); kx_sb_puts(b, "</th>"); }
        cJSON_ArrayForEach(it, tv) {
            const cJSON *x = jget(v, it->string);
            if (ph < 0) kx_sb_printf(b, "<td data-key=\"total.%s.%s\">", key, it->string);
            else kx_sb_printf(b, "<td data-key=\"phases[%d].%s.%s\">", ph, key, it->string);
            if (cJSON_IsNumber(x)) kx_sb_num6(b, x->valuedouble); else kx_sb_puts(b, "–");
            kx_sb_puts(b, "</td>");
        }
        kx_sb_puts(b, "</tr>\n");
    }
    kx_sb_puts(b, "</table></div>\n");
}

/* The drive (run.json summary.drive, issue 13): every figure with its unit
** (data-key "drive.KEY"), and the currents, the winding and the energy
** balance against the drive's ratings. */
static void drive_table(kx_sb *b, const run *r)
{
    const cJSON *d = jget(jget(r->json, "summary"), "drive");
    if (!cJSON_IsObject(d)) return;
    kx_sb_puts(b, "<h2 id=\"drive\">Drive</h2>\n");
    double ip = cJSON_GetNumberValue(jget(d, "peak_current_A"));
    double ipr = cJSON_GetNumberValue(jget(d, "peak_current_rating_A"));
    double ir = cJSON_GetNumberValue(jget(d, "rms_current_A"));
    double ic = cJSON_GetNumberValue(jget(d, "continuous_current_A"));
    double tw = cJSON_GetNumberValue(jget(d, "peak_winding_temp_C"));
    double twm = cJSON_GetNumberValue(jget(d, "winding_max_C"));
    kx_sb_puts(b, "<p id=\"kx-drive-rating\">Drive <b>");
    kx_sb_html(b, jstr(d, "name", ""));
    kx_sb_puts(b, "</b>: peak current ");
    kx_sb_num6(b, ip);
    kx_sb_puts(b, " A of its ");
    kx_sb_num6(b, ipr);
    kx_sb_puts(b, " A peak rating (");
    kx_sb_num6(b, ipr > 0 ? 100 * ip / ipr : NAN);
    kx_sb_puts(b, " %), RMS current ");
    kx_sb_num6(b, ir);
    kx_sb_puts(b, " A of ");
    kx_sb_num6(b, ic);
    kx_sb_puts(b, " A continuous (");
    kx_sb_num6(b, ic > 0 ? 100 * ir / ic : NAN);
    kx_sb_puts(b, " %); winding at most ");
    kx_sb_num6(b, tw);
    kx_sb_puts(b, " °C of ");
    kx_sb_num6(b, twm);
    kx_sb_puts(b, " °C (margin ");
    kx_sb_num6(b, cJSON_GetNumberValue(jget(d, "winding_margin_K")));
    kx_sb_puts(b, " K); peak I²t fraction ");
    kx_sb_num6(b, cJSON_GetNumberValue(jget(d, "peak_i2t_fraction")));
    kx_sb_puts(b, "; energy balance residual ");
    kx_sb_num6(b, cJSON_GetNumberValue(jget(d, "balance_residual_J")));
    kx_sb_puts(b, " J (");
    kx_sb_num6(b, cJSON_GetNumberValue(jget(d, "balance_residual_pct")));
    kx_sb_puts(b, " % of the energy through it).</p>\n<div class=\"scroll\"><table class=\"grid\" "
                  "id=\"kx-drive\"><tr><th>figure</th><th>value</th><th>unit</th></tr>\n");
    const cJSON *it;
    cJSON_ArrayForEach(it, d) {
        char label[96];
        const char *unit;
        kx_html_key_label(it->string, label, sizeof label, &unit);
        char *i2 = strstr(label, "i2t");
        kx_sb_puts(b, "<tr><th>");
        if (i2) { kx_sb_put(b, label, (size_t)(i2 - label)); kx_sb_puts(b, "I²t"); kx_sb_html(b, i2 + 3); }
        else kx_sb_html(b, label);
        if (cJSON_IsNumber(it)) {
            kx_sb_printf(b, "</th><td data-key=\"drive.%s\">", it->string);
            kx_sb_num6(b, it->valuedouble);
        } else {
            kx_sb_puts(b, "</th><td>");
            if (cJSON_IsString(it)) kx_sb_html(b, it->valuestring);
        }
        kx_sb_printf(b, "</td><td class=\"unit\">%s</td></tr>\n", unit);
    }
    kx_sb_puts(b, "</table></div>\n");
}

/* The interaction control per phase (run.json control.phases, issue 13). */
static void control_table(kx_sb *b, const run *r)
{
    const cJSON *ph = jget(jget(r->json, "control"), "phases");
    int n = cJSON_GetArraySize(ph), gains = 0;
    for (int i = 0; i < n; i++) gains |= jget(cJSON_GetArrayItem(ph, i), "guidance") != NULL;
    if (!gains) return;
    kx_sb_puts(b, "<table class=\"grid\" id=\"kx-control\"><caption>Control per phase</caption>"
                  "<tr><th>phase</th><th>mode</th><th>guidance</th><th>stiffness<br><span class=\"unit\">"
                  "N·m/rad</span></th><th>damping<br><span class=\"unit\">N·m·s/rad</span></th></tr>\n");
    static const char *const keys[] = { "guidance", "stiffness_Nm_rad", "damping_Nm_s_rad" };
    for (int i = 0; i < n; i++) {
        const cJSON *o = cJSON_GetArrayItem(ph, i);
        kx_sb_puts(b, "<tr><th>");
        kx_sb_html(b, jstr(o, "name", ""));
        kx_sb_printf(b, "</th><td data-key=\"control.phases[%d].mode\">", i);
        kx_sb_html(b, jstr(o, "mode", ""));
        kx_sb_puts(b, "</td>");
        for (int k = 0; k < 3; k++) {
            const cJSON *x = jget(o, keys[k]);
            kx_sb_printf(b, "<td data-key=\"control.phases[%d].%s\">", i, keys[k]);
            if (cJSON_IsNumber(x)) kx_sb_num6(b, x->valuedouble); else kx_sb_puts(b, "–");
            kx_sb_puts(b, "</td>");
        }
        kx_sb_puts(b, "</tr>\n");
    }
    kx_sb_puts(b, "</table>\n");
}

static void events_table(kx_sb *b, const run *r)
{
    kx_sb_puts(b, "<h2 id=\"events\">Events</h2>\n<div class=\"scroll short\"><table class=\"grid\" id=\"kx-events\">"
                  "<tr><th>t<br><span class=\"unit\">s</span></th><th>kind</th><th>phase</th><th>detail</th></tr>\n");
    for (int i = 0; i < r->d.nevents; i++) {
        const kx_run_event *e = &r->d.events[i];
        kx_sb_printf(b, "<tr class=\"ev-%s\"><td>%.4f</td><td>", e->kind, e->t);
        kx_sb_html(b, e->kind);
        kx_sb_puts(b, "</td><td>");
        kx_sb_html(b, e->phase);
        kx_sb_puts(b, "</td><td>");
        kx_sb_html(b, e->detail);
        kx_sb_puts(b, "</td></tr>\n");
    }
    kx_sb_puts(b, "</table></div>\n");
}

/* ------------------------------------------------------------------ */
/* signals                                                             */

typedef struct sig {
    char col[64];                /* column name, or a derived name */
    char label[96];
    const char *unit;
    double *v;                   /* one value per row (owned when derived) */
    int owned;
} sig;

typedef struct sigset {
    int n;
    sig s[KX_RUNREAD_MAX_COLS + 16];
} sigset;

static void sigset_free(sigset *ss)
{
    for (int i = 0; i < ss->n; i++) if (ss->s[i].owned) free(ss->s[i].v);
    ss->n = 0;
}

static int sig_find(const sigset *ss, const char *name)
{
    for (int i = 0; i < ss->n; i++) if (!strcmp(ss->s[i].col, name)) return i;
    return -1;
}

static int sig_add(sigset *ss, const run *r, const char *col, const char *label)
{
    int j = kx_runread_col(&r->d, col);
    if (j < 0) return -1;
    int k = sig_find(ss, col);
    if (k >= 0) return k;
    sig *s = &ss->s[ss->n];
    snprintf(s->col, sizeof s->col, "%s", col);
    char lab[96];
    kx_html_key_label(col, lab, sizeof lab, &s->unit);
    snprintf(s->label, sizeof s->label, "%s", label ? label : lab);
    s->v = r->d.col[j];
    s->owned = 0;
    return ss->n++;
}

/* a derived signal: op 0 hypot(a, b), 1 a - b */
static int sig_derive(sigset *ss, const run *r, const char *name, const char *label,
                      const char *unit, const char *ca, const char *cb, int op)
{
    int ja = kx_runread_col(&r->d, ca), jb = kx_runread_col(&r->d, cb);
    if (ja < 0 || jb < 0) return -1;
    double *v = malloc(sizeof *v * (size_t)r->d.nrows);
    if (!v) return -2;
    for (long i = 0; i < r->d.nrows; i++) {
        double a = r->d.col[ja][i], b = r->d.col[jb][i];
        v[i] = op == 0 ? hypot(a, b) : a - b;
    }
    sig *s = &ss->s[ss->n];
    snprintf(s->col, sizeof s->col, "%s", name);
    snprintf(s->label, sizeof s->label, "%s", label);
    s->unit = unit;
    s->v = v;
    s->owned = 1;
    return ss->n++;
}

static const char *const known_cols[] = {
    "t_s", "phase", "knee_cmd_deg", "knee_cmd_vel_deg_s", "knee_cmd_acc_deg_s2", "knee_deg",
    "knee_vel_deg_s", "s1_cmd_mm", "s1_mm", "actuator_force_N", "actuator_power_W", "b_fx_N",
    "b_fy_N", "i_x_mm", "i_y_mm", "loop_err_mm", "ref_actuator_force_N", "ref_b_fx_N",
    "ref_b_fy_N", "ref_i_x_mm", "ref_i_y_mm", "state", "gait_pct",
};

static int is_known(const char *c)
{
    for (size_t i = 0; i < sizeof known_cols / sizeof known_cols[0]; i++)
        if (!strcmp(known_cols[i], c)) return 1;
    return 0;
}

/* Columns beyond kneexo's own (patient torques, motor figures...): shown by name. */
static int extra_cols(const run *r, int *idx, int max)
{
    int n = 0;
    for (int j = 0; j < r->d.ncols && n < max; j++)
        if (!is_known(r->d.col_name[j])) idx[n++] = j;
    return n;
}

/* ------------------------------------------------------------------ */
/* time series: min/max buckets, 16-bit                                */

static void series_json(kx_sb *b, const run *r, const sig *s, int color)
{
    long N = r->d.nrows;
    long b0 = 1;
    while ((N + b0 - 1) / b0 > KX_REPORT_MAX_BUCKETS) b0 *= 2;
    long nb = (N + b0 - 1) / b0;
    double lo = INFINITY, hi = -INFINITY;
    for (long i = 0; i < N; i++) {
        double v = s->v[i];
        if (isfinite(v)) { if (v < lo) lo = v; if (v > hi) hi = v; }
    }
    if (!(lo <= hi)) { lo = 0; hi = 1; }
    double sc = hi > lo ? (hi - lo) / 65534.0 : 1.0;
    unsigned char *q = malloc((size_t)nb * 4);
    if (!q) { b->failed = 1; return; }
    for (long k = 0; k < nb; k++) {
        double mn = INFINITY, mx = -INFINITY;
        long e = (k + 1) * b0 < N ? (k + 1) * b0 : N;
        for (long i = k * b0; i < e; i++) {
            double v = s->v[i];
            if (isfinite(v)) { if (v < mn) mn = v; if (v > mx) mx = v; }
        }
        int cmn = -32768, cmx = -32768;
        if (mn <= mx) {
            cmn = (int)lround((mn - lo) / sc) - 32767;
            cmx = (int)lround((mx - lo) / sc) - 32767;
            if (cmn < -32767) cmn = -32767;
            if (cmx > 32767) cmx = 32767;
        }
        unsigned short a = (unsigned short)(short)cmn, c = (unsigned short)(short)cmx;
        q[4 * k] = (unsigned char)(a & 255); q[4 * k + 1] = (unsigned char)(a >> 8);
        q[4 * k + 2] = (unsigned char)(c & 255); q[4 * k + 3] = (unsigned char)(c >> 8);
    }
    kx_sb_puts(b, "{\"id\":");
    kx_sb_jstr(b, s->col);
    kx_sb_puts(b, ",\"label\":");
    kx_sb_jstr(b, s->label);
    kx_sb_puts(b, ",\"unit\":");
    kx_sb_jstr(b, s->unit);
    kx_sb_printf(b, ",\"color\":\"%s\",\"b0\":%ld,\"n\":%ld,\"lo\":", palette[color % 8], b0, nb);
    kx_sb_jnum(b, lo, 17);
    kx_sb_puts(b, ",\"sc\":");
    kx_sb_jnum(b, sc, 17);
    kx_sb_puts(b, ",\"d\":\"");
    kx_sb_base64(b, q, (size_t)nb * 4);
    kx_sb_puts(b, "\"}");
    free(q);
}

/* ------------------------------------------------------------------ */
/* per-cycle reduction: mean, SD, overlay raster                       */

typedef struct cycstat {
    int n;                       /* full cycles */
    double mean[NPCT], sd[NPCT];
} cycstat;

static void cyc_stats(const run *r, const double *v, int phase, cycstat *cs)
{
    double s1[NPCT] = { 0 }, s2[NPCT] = { 0 }, y[NPCT];
    cs->n = 0;
    for (int i = 0; i < r->cy.n; i++) {
        const kx_cycle *c = &r->cy.c[i];
        if (!c->full || c->phase != phase) continue;
        kx_cycles_resample(&r->d, v, c, NPCT, y);
        for (int p = 0; p < NPCT; p++) { s1[p] += y[p]; s2[p] += y[p] * y[p]; }
        cs->n++;
    }
    for (int p = 0; p < NPCT; p++) {
        if (cs->n == 0) { cs->mean[p] = cs->sd[p] = NAN; continue; }
        double m = s1[p] / cs->n;
        double var = cs->n > 1 ? (s2[p] - cs->n * m * m) / (cs->n - 1) : 0;
        cs->mean[p] = m;
        cs->sd[p] = var > 0 ? sqrt(var) : 0;
    }
}

static void cyc_range(const run *r, const double *v, double *lo, double *hi)
{
    double y[RAST_PTS];
    for (int i = 0; i < r->cy.n; i++) {
        if (!r->cy.c[i].full) continue;
        kx_cycles_resample(&r->d, v, &r->cy.c[i], RAST_PTS, y);
        for (int p = 0; p < RAST_PTS; p++) {
            if (!isfinite(y[p])) continue;
            if (y[p] < *lo) *lo = y[p];
            if (y[p] > *hi) *hi = y[p];
        }
    }
}

static void pad_range(double *lo, double *hi)
{
    if (!(*lo <= *hi)) { *lo = 0; *hi = 1; return; }
    double span = *hi - *lo;
    if (span <= 1e-12 * (fabs(*hi) + 1)) span = fabs(*hi) > 0 ? fabs(*hi) * 0.1 : 1;
    *lo -= 0.05 * span;
    *hi += 0.05 * span;
}

/* Every full cycle of the phase drawn into a W x H raster (each pixel
** counted once a cycle), coloured with alpha 1 - (1 - a0)^count. */
static int cyc_raster(const run *r, const double *v, int phase, double lo, double hi,
                      kx_sb *b, char *err, size_t errsz)
{
    unsigned short *cnt = calloc((size_t)RAST_W * RAST_H, sizeof *cnt);
    int *stamp = malloc(sizeof *stamp * (size_t)RAST_W * RAST_H);
    unsigned char *px = malloc((size_t)RAST_W * RAST_H * 4);
    if (!cnt || !stamp || !px) {
        free(cnt); free(stamp); free(px);
        snprintf(err, errsz, "out of memory");
        return -1;
    }
    for (long i = 0; i < (long)RAST_W * RAST_H; i++) stamp[i] = -1;
    double y[RAST_PTS];
    int ncyc = 0;
    for (int i = 0; i < r->cy.n; i++) {
        const kx_cycle *c = &r->cy.c[i];
        if (!c->full || c->phase != phase) continue;
        ncyc++;
        kx_cycles_resample(&r->d, v, c, RAST_PTS, y);
        double px0 = 0, py0 = 0;
        for (int p = 0; p < RAST_PTS; p++) {
            double X = (double)p / (RAST_PTS - 1) * (RAST_W - 1);
            double Y = (hi - y[p]) / (hi - lo) * (RAST_H - 1);
            if (!isfinite(Y)) { px0 = NAN; continue; }
            if (p == 0 || !isfinite(px0)) { px0 = X; py0 = Y; }
            int steps = (int)ceil(fmax(fabs(X - px0), fabs(Y - py0))) + 1;
            for (int k = 0; k <= steps; k++) {
                double a = (double)k / steps;
                int xi = (int)lround(px0 + a * (X - px0)), yi = (int)lround(py0 + a * (Y - py0));
                if (xi < 0 || xi >= RAST_W || yi < 0 || yi >= RAST_H) continue;
                long o = (long)yi * RAST_W + xi;
                if (stamp[o] == i) continue;
                stamp[o] = i;
                if (cnt[o] < 65535) cnt[o]++;
            }
            px0 = X;
            py0 = Y;
        }
    }
    double a0 = ncyc > 0 ? 3.0 / ncyc : 0.5;
    if (a0 > 0.45) a0 = 0.45;
    if (a0 < 0.1) a0 = 0.1;        /* a single outlying cycle stays visible */
    double la = log(1 - a0);
    for (long o = 0; o < (long)RAST_W * RAST_H; o++) {
        double al = cnt[o] ? 1 - exp(la * cnt[o]) : 0;
        px[4 * o] = rast_rgb[0];
        px[4 * o + 1] = rast_rgb[1];
        px[4 * o + 2] = rast_rgb[2];
        px[4 * o + 3] = (unsigned char)lround(al * 230);
    }
    unsigned char *png = NULL;
    size_t pl = 0;
    int rc = kx_png_encode(px, RAST_W, RAST_H, &png, &pl, err, errsz);
    if (rc == 0) {
        kx_sb_puts(b, "\"data:image/png;base64,");
        kx_sb_base64(b, png, pl);
        kx_sb_puts(b, "\"");
    }
    free(png);
    free(cnt);
    free(stamp);
    free(px);
    return rc;
}

static void jarr(kx_sb *b, const double *v, int n, int sig)
{
    kx_sb_puts(b, "[");
    for (int i = 0; i < n; i++) {
        if (i) kx_sb_puts(b, ",");
        kx_sb_jnum(b, v[i], sig);
    }
    kx_sb_puts(b, "]");
}

/* ------------------------------------------------------------------ */
/* the run page                                                        */

typedef struct tfig { const char *title; const char *cols[6]; } tfig;

/* The signals of the per-cycle views and their order. */
static int cycle_signals(sigset *ss, const run *r)
{
    int rc = 0;
    sig_add(ss, r, "knee_cmd_deg", "knee commanded");
    sig_add(ss, r, "knee_deg", "knee achieved");
    sig_add(ss, r, "actuator_force_N", "actuator force");
    sig_add(ss, r, "actuator_power_W", "actuator power");
    if (sig_derive(ss, r, "b_mag_N", "|B| joint force", "N", "b_fx_N", "b_fy_N", 0) == -2) rc = -1;
    sig_add(ss, r, "i_x_mm", "point I, x");
    sig_add(ss, r, "i_y_mm", "point I, y");
    sig_add(ss, r, "s1_mm", "stroke S1");
    int ex[KX_RUNREAD_MAX_COLS];
    int ne = extra_cols(r, ex, KX_RUNREAD_MAX_COLS);
    for (int k = 0; k < ne; k++) sig_add(ss, r, r->d.col_name[ex[k]], NULL);
    return rc;
}

static void marks_json(kx_sb *b, const run *r)
{
    kx_sb_puts(b, "[");
    int k = 0;
    for (int i = 0; i < r->d.nevents; i++) {
        const kx_run_event *e = &r->d.events[i];
        if (strcmp(e->kind, "phase_start") && strcmp(e->kind, "safety_stop") &&
            strcmp(e->kind, "control") && strcmp(e->kind, "rest_start"))
            continue;
        if (k++) kx_sb_puts(b, ",");
        kx_sb_puts(b, "{\"t\":");
        kx_sb_jnum(b, e->t, 10);
        kx_sb_puts(b, ",\"kind\":");
        kx_sb_jstr(b, e->kind);
        kx_sb_puts(b, ",\"text\":");
        kx_sb_jstr(b, !strcmp(e->kind, "phase_start") ? e->phase : e->detail);
        kx_sb_puts(b, "}");
    }
    kx_sb_puts(b, "]");
}

static int per_cycle_json(kx_sb *b, kx_sb *h, const run *r, sigset *ss, char *err,
                          size_t errsz)
{
    int np = nphases_of(r);
    if (np < 1) np = 1;
    kx_sb_puts(b, ",\"cyc\":{\"phases\":[");
    for (int p = 0; p < np; p++) {
        int n = 0;
        for (int i = 0; i < r->cy.n; i++) n += r->cy.c[i].full && r->cy.c[i].phase == p;
        if (p) kx_sb_puts(b, ",");
        kx_sb_puts(b, "{\"name\":");
        kx_sb_jstr(b, phase_name(r, p));
        kx_sb_printf(b, ",\"n\":%d}", n);
    }
    kx_sb_puts(b, "],\"figs\":[");
    kx_sb_puts(h, "<h2 id=\"cycles\">Per gait cycle</h2>\n");
    if (r->cy.nfull == 0) {
        kx_sb_puts(h, "<p>No full gait cycle in this run (a cycle runs from one 0 % of "
                      "gait_pct to the next, in one phase, without a stop).</p>\n");
        kx_sb_puts(b, "]}");
        return 0;
    }
    kx_sb_printf(h, "<p>Every full cycle of the phase drawn faintly, their mean (line) "
                    "± 1 SD (band), against %% of the gait cycle (gait_pct, segmented at "
                    "its 0 %% crossings). %d full cycles of %d. Phase: "
                    "<select id=\"kx-cyc-phase\">", r->cy.nfull, r->cy.n);
    int first = -1;
    for (int p = 0; p < np; p++) {
        int n = 0;
        for (int i = 0; i < r->cy.n; i++) n += r->cy.c[i].full && r->cy.c[i].phase == p;
        if (!n) continue;
        if (first < 0) first = p;
        kx_sb_printf(h, "<option value=\"%d\"%s>", p, first == p ? " selected" : "");
        kx_sb_html(h, phase_name(r, p));
        kx_sb_printf(h, " (%d)</option>", n);
    }
    kx_sb_puts(h, "</select></p>\n<div class=\"figs cyc\">\n");
    for (int k = 0; k < ss->n; k++) {
        const sig *s = &ss->s[k];
        double lo = INFINITY, hi = -INFINITY;
        cyc_range(r, s->v, &lo, &hi);
        pad_range(&lo, &hi);
        if (k) kx_sb_puts(b, ",");
        kx_sb_puts(b, "{\"label\":");
        kx_sb_jstr(b, s->label);
        kx_sb_puts(b, ",\"unit\":");
        kx_sb_jstr(b, s->unit);
        kx_sb_puts(b, ",\"lo\":");
        kx_sb_jnum(b, lo, 8);
        kx_sb_puts(b, ",\"hi\":");
        kx_sb_jnum(b, hi, 8);
        kx_sb_puts(b, ",\"ph\":[");
        for (int p = 0; p < np; p++) {
            if (p) kx_sb_puts(b, ",");
            cycstat cs;
            cyc_stats(r, s->v, p, &cs);
            if (cs.n == 0) { kx_sb_puts(b, "null"); continue; }
            kx_sb_printf(b, "{\"n\":%d,\"img\":", cs.n);
            if (cyc_raster(r, s->v, p, lo, hi, b, err, errsz) != 0) return -1;
            kx_sb_puts(b, ",\"mean\":");
            jarr(b, cs.mean, NPCT, 6);
            kx_sb_puts(b, ",\"sd\":");
            jarr(b, cs.sd, NPCT, 4);
            kx_sb_puts(b, "}");
        }
        kx_sb_puts(b, "]}");
        kx_sb_printf(h, "<figure><canvas class=\"kxfig\" data-kind=\"cyc\" data-i=\"%d\"></canvas>"
                        "<figcaption>", k);
        kx_sb_html(h, s->label);
        kx_sb_printf(h, " (%s) — <span class=\"mono\">%s</span></figcaption></figure>\n", s->unit, s->col);
    }
    kx_sb_puts(h, "</div>\n");
    kx_sb_puts(b, "]}");
    return 0;
}

static void trends_json(kx_sb *b, kx_sb *h, const run *r)
{
    kx_sb_puts(b, ",\"trend\":{\"t\":[");
    int k = 0;
    for (int i = 0; i < r->cy.n; i++) {
        if (!r->cy.c[i].full) continue;
        if (k++) kx_sb_puts(b, ",");
        kx_sb_jnum(b, 0.5 * (r->cy.c[i].t0 + r->cy.c[i].t1), 7);
    }
    static const char *const keys[] = { "peak_force", "rms_force", "peak_knee", "work" };
    static const char *const labels[] = { "peak |force| per cycle", "RMS force per cycle",
                                          "peak knee angle per cycle", "work per cycle" };
    static const char *const unit[] = { "N", "N", "deg", "J" };
    kx_sb_puts(b, "],\"f\":[");
    for (int f = 0; f < 4; f++) {
        if (f) kx_sb_puts(b, ",");
        kx_sb_puts(b, "{\"key\":");
        kx_sb_jstr(b, keys[f]);
        kx_sb_puts(b, ",\"label\":");
        kx_sb_jstr(b, labels[f]);
        kx_sb_puts(b, ",\"unit\":");
        kx_sb_jstr(b, unit[f]);
        kx_sb_puts(b, ",\"y\":[");
        k = 0;
        for (int i = 0; i < r->cy.n; i++) {
            const kx_cycle *c = &r->cy.c[i];
            if (!c->full) continue;
            double v = f == 0 ? c->peak_force : f == 1 ? c->rms_force : f == 2 ? c->peak_knee : c->work;
            if (k++) kx_sb_puts(b, ",");
            kx_sb_jnum(b, v, 6);
        }
        kx_sb_puts(b, "]}");
    }
    kx_sb_puts(b, "]}");
    kx_sb_puts(h, "<h2 id=\"trends\">Trends over the session</h2>\n");
    if (r->cy.nfull == 0) { kx_sb_puts(h, "<p>No full gait cycle in this run.</p>\n"); return; }
    kx_sb_puts(h, "<p>One point per full cycle at its middle; phase starts dashed, a safety "
                  "stop red, live control changes orange.</p>\n<div class=\"figs\">\n");
    for (int f = 0; f < 4; f++) {
        kx_sb_printf(h, "<figure><canvas class=\"kxfig\" data-kind=\"trend\" data-i=\"%d\"></canvas>"
                        "<figcaption>%s (%s)</figcaption></figure>\n", f, labels[f], unit[f]);
    }
    kx_sb_puts(h, "</div>\n");
}

static const tfig main_figs[] = {
    { "Knee angle: commanded and achieved", { "knee_cmd_deg", "knee_deg" } },
    { "Actuator force (device limit dashed)", { "actuator_force_N" } },
    { "Actuator power", { "actuator_power_W" } },
    { "B joint force", { "b_fx_N", "b_fy_N" } },
    { "Point I", { "i_x_mm", "i_y_mm" } },
    { "Stroke S1: commanded and achieved", { "s1_cmd_mm", "s1_mm" } },
};
static const tfig val_figs[] = {
    { "Actuator force: Bullet and reference", { "actuator_force_N", "ref_actuator_force_N" } },
    { "B joint force: Bullet and reference", { "b_fx_N", "ref_b_fx_N", "b_fy_N", "ref_b_fy_N" } },
    { "Point I: Bullet and reference", { "i_x_mm", "ref_i_x_mm", "i_y_mm", "ref_i_y_mm" } },
    { "Forces: Bullet − reference", { "d_actuator_force_N", "d_b_fx_N", "d_b_fy_N" } },
    { "Point I: Bullet − reference", { "d_i_x_mm", "d_i_y_mm" } },
};

/* Writes a time-series figure's JSON entry and its HTML. */
static void tfig_out(kx_sb *b, kx_sb *h, int idx, const char *title, const int *si, int ns,
                     const sigset *ss, const double *lim, int nlim)
{
    if (idx) kx_sb_puts(b, ",");
    kx_sb_puts(b, "{\"title\":");
    kx_sb_jstr(b, title);
    kx_sb_puts(b, ",\"unit\":");
    kx_sb_jstr(b, ss->s[si[0]].unit);
    kx_sb_puts(b, ",\"s\":[");
    for (int k = 0; k < ns; k++) kx_sb_printf(b, "%s%d", k ? "," : "", si[k]);
    kx_sb_puts(b, "],\"lim\":[");
    for (int k = 0; k < nlim; k++) { if (k) kx_sb_puts(b, ","); kx_sb_jnum(b, lim[k], 8); }
    kx_sb_puts(b, "]}");
    kx_sb_printf(h, "<figure class=\"wide\"><div class=\"legend\" data-fig=\"%d\"></div>"
                    "<canvas class=\"kxfig\" data-kind=\"ts\" data-i=\"%d\"></canvas><figcaption>", idx, idx);
    kx_sb_html(h, title);
    kx_sb_printf(h, " (%s)</figcaption></figure>\n", ss->s[si[0]].unit);
}

static int video_embed(kx_sb *h, const run *r, kx_report_stats *st, char *err, size_t errsz)
{
    char path[KX_PATH_MAX];
    if (kx_path_fmt(path, sizeof path, err, errsz, "%s/video.mp4", r->d.dir) != 0) return -1;
    struct stat sb;
    if (stat(path, &sb) != 0 || !S_ISREG(sb.st_mode)) return 0;
    size_t n;
    unsigned char *buf = (unsigned char *)kx_read_regular(path, "a video (MP4 file)",
                                                          (size_t)1 << 31, &n, err, errsz);
    if (!buf) return -1;
    kx_sb_puts(h, "<h2 id=\"video\">Video</h2>\n<video id=\"kx-video\" controls preload=\"metadata\" "
                  "src=\"data:video/mp4;base64,");
    kx_sb_base64(h, buf, n);
    kx_sb_puts(h, "\"></video>\n");
    free(buf);
    st->video_bytes = n;
    return 0;
}

/* The stills `kneexo snapshot` left in the run directory (snapshot_T.png,
** T in seconds), in time order, at most KX_REPORT_MAX_STILLS of them, each
** as a PNG data: URL.  A file of that name that is no PNG is named on the
** page, not shown. */
typedef struct still { double t; char name[256]; } still;

static int still_cmp(const void *a, const void *b)
{
    const still *x = a, *y = b;
    return x->t < y->t ? -1 : x->t > y->t ? 1 : strcmp(x->name, y->name);
}

static int stills_embed(kx_sb *h, const run *r, char *err, size_t errsz)
{
    DIR *dd = opendir(r->d.dir);
    if (!dd) return 0;
    still S[KX_REPORT_MAX_STILLS];
    int n = 0, more = 0;
    struct dirent *de;
    while ((de = readdir(dd)) != NULL) {
        const char *nm = de->d_name;
        size_t l = strlen(nm);
        if (l < 14 || l >= 200 || strncmp(nm, "snapshot_", 9) ||
            strcmp(nm + l - 4, ".png"))
            continue;
        char num[256], *end;
        snprintf(num, sizeof num, "%.*s", (int)(l - 13), nm + 9);   /* "3" of snapshot_3.png */
        double t = strtod(num, &end);
        if (end == num || *end || !isfinite(t)) continue;
        if (n == KX_REPORT_MAX_STILLS) {   /* keep the earliest */
            int last = 0;
            for (int i = 1; i < n; i++) if (still_cmp(&S[i], &S[last]) > 0) last = i;
            still c = { t, "" };
            snprintf(c.name, sizeof c.name, "%s", nm);
            if (still_cmp(&c, &S[last]) < 0) S[last] = c;
            more++;
            continue;
        }
        S[n].t = t;
        snprintf(S[n].name, sizeof S[n].name, "%s", nm);
        n++;
    }
    closedir(dd);
    if (!n) return 0;
    qsort(S, (size_t)n, sizeof *S, still_cmp);
    kx_sb_puts(h, "<h2 id=\"stills\">Stills</h2>\n<div class=\"figs\">\n");
    for (int i = 0; i < n; i++) {
        char path[KX_PATH_MAX];
        struct stat sb;
        if (kx_path_fmt(path, sizeof path, err, errsz, "%s/%s", r->d.dir, S[i].name) != 0) return -1;
        if (stat(path, &sb) != 0 || !S_ISREG(sb.st_mode)) continue;
        size_t len;
        unsigned char *buf = (unsigned char *)kx_read_regular(path, "a still (PNG file)",
                                                              (size_t)32 << 20, &len, err, errsz);
        if (!buf) return -1;
        static const unsigned char sig[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
        if (len < 8 || memcmp(buf, sig, 8)) {
            kx_sb_puts(h, "<p class=\"warn\">");
            kx_sb_html(h, S[i].name);
            kx_sb_puts(h, " is not a PNG file: left out.</p>\n");
        } else {
            kx_sb_puts(h, "<figure class=\"still\"><img class=\"kx-still\" alt=\"");
            kx_sb_html(h, S[i].name);
            kx_sb_puts(h, "\" src=\"data:image/png;base64,");
            kx_sb_base64(h, buf, len);
            kx_sb_puts(h, "\"><figcaption>t = ");
            kx_sb_num6(h, S[i].t);
            kx_sb_puts(h, " s (");
            kx_sb_html(h, S[i].name);
            kx_sb_puts(h, ")</figcaption></figure>\n");
        }
        free(buf);
    }
    kx_sb_puts(h, "</div>\n");
    if (more)
        kx_sb_printf(h, "<p class=\"hint\">The first %d stills in time are shown; %d more are "
                        "in the run directory.</p>\n", n, more);
    return 0;
}

static int finish(kx_sb *h, const char *out, kx_report_stats *st, int *why, char *err,
                  size_t errsz)
{
    if (h->failed) { *why = KX_INTERNAL; snprintf(err, errsz, "out of memory"); return -1; }
    double t = kx_clock_s();
    if (kx_html_write_file(out, h->p, h->len, err, errsz) != 0) {
        *why = KX_IO;
        return -1;
    }
    st->write_s = kx_clock_s() - t;
    st->bytes = h->len;
    return 0;
}

int kx_report_run(const char *run_dir, const char *out_path, kx_report_stats *st,
                  char *err, size_t errsz)
{
    int why = KX_BAD_INPUT;
    memset(st, 0, sizeof *st);
    double t0 = kx_clock_s();
    run r;
    int rl = run_load(run_dir, &r, err, errsz);
    if (rl != KX_OK) return rl;
    st->read_s = kx_clock_s() - t0;
    st->samples = r.d.nrows;
    st->runs = 1;
    st->cycles = r.cy.n;
    st->full_cycles = r.cy.nfull;
    t0 = kx_clock_s();

    kx_sb h, b;
    kx_sb_init(&h);
    kx_sb_init(&b);
    sigset cs = { 0 }, ts = { 0 };
    int rc = -1;
    char title[300];
    snprintf(title, sizeof title, "kneexo report: %s", jstr(r.json, "session", "run"));
    kx_html_page_begin(&h, title);
    kx_sb_puts(&h, "<header><h1>");
    kx_sb_html(&h, title);
    kx_sb_puts(&h, "</h1></header>\n");
    status_banner(&h, &r);
    kx_sb_puts(&h, "<nav><a href=\"#summary\">summary</a> <a href=\"#cycles\">per cycle</a> "
                   "<a href=\"#trends\">trends</a> <a href=\"#series\">time series</a> "
                   "<a href=\"#validation\">Bullet vs reference</a> <a href=\"#events\">events</a></nav>\n");
    kx_sb_puts(&h, "<div class=\"info\">\n");
    run_header(&h, &r);
    kx_sb_puts(&h, "</div>\n");
    summary_table(&h, &r);
    drive_table(&h, &r);

    kx_sb_puts(&b, "{\"kind\":\"run\",\"t0\":");
    kx_sb_jnum(&b, r.d.col[0][0], 10);
    kx_sb_puts(&b, ",\"t1\":");
    kx_sb_jnum(&b, r.d.col[0][r.d.nrows - 1], 10);
    kx_sb_puts(&b, ",\"dt\":");
    kx_sb_jnum(&b, r.dt, 12);
    kx_sb_puts(&b, ",\"marks\":");
    marks_json(&b, &r);

    if (cycle_signals(&cs, &r) != 0) { why = KX_INTERNAL; snprintf(err, errsz, "out of memory"); goto out; }
    if (per_cycle_json(&b, &h, &r, &cs, err, errsz) != 0) { why = KX_INTERNAL; goto out; }
    trends_json(&b, &h, &r);

    /* time series: the signals of the figures, each embedded once */
    static const struct { const char *name, *label, *unit, *a, *b; } diffs[] = {
        { "d_actuator_force_N", "actuator force, Bullet − reference", "N", "actuator_force_N", "ref_actuator_force_N" },
        { "d_b_fx_N", "B x, Bullet − reference", "N", "b_fx_N", "ref_b_fx_N" },
        { "d_b_fy_N", "B y, Bullet − reference", "N", "b_fy_N", "ref_b_fy_N" },
        { "d_i_x_mm", "I x, Bullet − reference", "mm", "i_x_mm", "ref_i_x_mm" },
        { "d_i_y_mm", "I y, Bullet − reference", "mm", "i_y_mm", "ref_i_y_mm" },
    };
    for (size_t k = 0; k < sizeof diffs / sizeof diffs[0]; k++)
        if (sig_derive(&ts, &r, diffs[k].name, diffs[k].label, diffs[k].unit, diffs[k].a,
                       diffs[k].b, 1) == -2) {
            why = KX_INTERNAL;
            snprintf(err, errsz, "out of memory");
            goto out;
        }
    int fig_si[2][16][8], fig_ns[2][16], nfig[2] = { 0, 0 };
    const char *fig_title[2][16];
    for (int sec = 0; sec < 2; sec++) {
        const tfig *F = sec ? val_figs : main_figs;
        int nf = sec ? (int)(sizeof val_figs / sizeof val_figs[0])
                     : (int)(sizeof main_figs / sizeof main_figs[0]);
        for (int f = 0; f < nf; f++) {
            int ns = 0;
            for (int c = 0; c < 6 && F[f].cols[c]; c++) {
                int k = sig_find(&ts, F[f].cols[c]);
                if (k < 0) k = sig_add(&ts, &r, F[f].cols[c], NULL);
                if (k >= 0) fig_si[sec][nfig[sec]][ns++] = k;
            }
            if (ns == 0) continue;
            fig_ns[sec][nfig[sec]] = ns;
            fig_title[sec][nfig[sec]++] = F[f].title;
        }
    }
    /* columns beyond kneexo's own, one figure per unit */
    int ex[KX_RUNREAD_MAX_COLS];
    int ne = extra_cols(&r, ex, KX_RUNREAD_MAX_COLS);
    int extra_fig0 = nfig[0];
    for (int k = 0; k < ne && nfig[0] < 16; k++) {
        int s = sig_add(&ts, &r, r.d.col_name[ex[k]], NULL);
        if (s < 0) continue;
        int f;
        for (f = extra_fig0; f < nfig[0]; f++)
            if (!strcmp(ts.s[fig_si[0][f][0]].unit, ts.s[s].unit) && fig_ns[0][f] < 8) break;
        if (f == nfig[0]) {
            fig_ns[0][f] = 0;
            fig_title[0][f] = "Further columns of this run";
            nfig[0]++;
        }
        fig_si[0][f][fig_ns[0][f]++] = s;
    }
    kx_sb_puts(&b, ",\"series\":[");
    for (int k = 0; k < ts.n; k++) {
        if (k) kx_sb_puts(&b, ",");
        series_json(&b, &r, &ts.s[k], k);
    }
    kx_sb_puts(&b, "],\"tfigs\":[");
    st->series = ts.n;
    kx_sb_puts(&h, "<h2 id=\"series\">Time series</h2>\n<p class=\"hint\">Each pixel column "
                   "shows the minimum and maximum of the samples it covers (nothing is "
                   "skipped). Wheel or +/− to zoom, drag to pan, double-click to show all; "
                   "all time figures move together. Click a legend entry to hide a trace.</p>\n"
                   "<div class=\"zoom\"><button id=\"kx-zin\">+</button><button id=\"kx-zout\">−</button>"
                   "<button id=\"kx-zall\">all</button> <span id=\"kx-view\"></span></div>\n");
    int idx = 0;
    for (int f = 0; f < nfig[0]; f++) {
        double lim[2];
        int nlim = 0;
        if (fig_title[0][f] == main_figs[1].title) { lim[0] = r.d.max_force; lim[1] = -r.d.max_force; nlim = 2; }
        if (fig_title[0][f] == main_figs[0].title) { lim[0] = r.d.knee_min; lim[1] = r.d.knee_max; nlim = 2; }
        tfig_out(&b, &h, idx++, fig_title[0][f], fig_si[0][f], fig_ns[0][f], &ts, lim, nlim);
    }
    kx_sb_puts(&h, "<h2 id=\"validation\">Bullet vs reference</h2>\n<p>The Bullet multibody "
                   "model against the analytic reference dynamics of the commanded motion, "
                   "sample by sample.</p>\n");
    nested_table(&h, &r, "bullet_vs_reference_error_pct", "kx-validation",
                 "Largest |Bullet − reference| in % of the reference's range, per "
                 "phase (samples before a stop):", "%");
    nested_table(&h, &r, "bullet_vs_forward_reference", "kx-forward",
                 "In the force modes (free, transparent, impedance): Bullet against the "
                 "forward reference (the analytic dynamics integrated under the same force "
                 "law), per phase: the largest knee and force differences, the force's range "
                 "and the steps compared:", NULL);
    nested_table(&h, &r, "peak_reference_force", "kx-peak-ref",
                 "The reference's peak actuator force, when it came and its parts, per phase:",
                 NULL);
    for (int f = 0; f < nfig[1]; f++)
        tfig_out(&b, &h, idx++, fig_title[1][f], fig_si[1][f], fig_ns[1][f], &ts, NULL, 0);
    kx_sb_puts(&b, "]}");
    events_table(&h, &r);
    if (video_embed(&h, &r, st, err, errsz) != 0) { why = KX_BAD_INPUT; goto out; }
    if (stills_embed(&h, &r, err, errsz) != 0) { why = KX_BAD_INPUT; goto out; }
    kx_html_page_end(&h, &b);
    st->build_s = kx_clock_s() - t0;
    rc = finish(&h, out_path, st, &why, err, errsz);
out:
    sigset_free(&cs);
    sigset_free(&ts);
    kx_sb_free(&h);
    kx_sb_free(&b);
    run_free(&r);
    return rc == 0 ? KX_OK : why;
}

/* ------------------------------------------------------------------ */
/* comparison                                                          */

static void cmp_note(kx_sb *h, int n, run *R, const char *what, const char *key1,
                     const char *key2)
{
    const cJSON *a = key2 ? jget(jget(R[0].json, key1), key2) : jget(R[0].json, key1);
    for (int i = 1; i < n; i++) {
        const cJSON *b = key2 ? jget(jget(R[i].json, key1), key2) : jget(R[i].json, key1);
        if (!a || !b || !cJSON_Compare(a, b, 1)) {
            kx_sb_printf(h, "<li class=\"differs\">The %s differs: run 1 and run %d.</li>\n", what, i + 1);
            return;
        }
    }
    kx_sb_printf(h, "<li>Same %s in every run.</li>\n", what);
}

int kx_report_compare(int n, const char *const *dirs, const char *out_path,
                      kx_report_stats *st, char *err, size_t errsz)
{
    int why = KX_BAD_INPUT;
    memset(st, 0, sizeof *st);
    if (n < 2 || n > KX_REPORT_MAX_RUNS) {
        snprintf(err, errsz, "a comparison takes 2 to %d runs, not %d", KX_REPORT_MAX_RUNS, n);
        return why;
    }
    double t0 = kx_clock_s();
    run R[KX_REPORT_MAX_RUNS];
    int loaded = 0;
    for (; loaded < n; loaded++) {
        int rl = run_load(dirs[loaded], &R[loaded], err, errsz);
        if (rl != KX_OK) {
            for (int i = 0; i < loaded; i++) run_free(&R[i]);
            return rl;
        }
        st->samples += R[loaded].d.nrows;
    }
    st->read_s = kx_clock_s() - t0;
    st->runs = n;
    st->cycles = R[0].cy.n;
    st->full_cycles = R[0].cy.nfull;
    t0 = kx_clock_s();
    kx_sb h, b;
    kx_sb_init(&h);
    kx_sb_init(&b);
    kx_html_page_begin(&h, "kneexo comparison");
    kx_sb_puts(&h, "<header><h1>kneexo comparison of ");
    kx_sb_printf(&h, "%d runs</h1></header>\n", n);
    for (int i = 0; i < n; i++) status_banner(&h, &R[i]);
    kx_sb_puts(&h, "<table class=\"grid\" id=\"kx-runs\"><tr><th>run</th><th>session</th><th>status</th>"
                   "<th>written (UTC)</th><th>software</th><th>run directory</th></tr>\n");
    for (int i = 0; i < n; i++) {
        kx_sb_printf(&h, "<tr><th style=\"color:%s\">run %d</th><td>", palette[i], i + 1);
        kx_sb_html(&h, jstr(R[i].json, "session", ""));
        kx_sb_printf(&h, "</td><td data-key=\"run%d.status\">", i + 1);
        kx_sb_html(&h, jstr(R[i].json, "status", ""));
        kx_sb_puts(&h, "</td><td>");
        kx_sb_html(&h, jstr(R[i].json, "written_utc", ""));
        kx_sb_puts(&h, "</td><td>");
        kx_sb_html(&h, jstr(R[i].json, "software", ""));
        kx_sb_puts(&h, "</td><td class=\"mono\">");
        kx_sb_html(&h, R[i].d.dir);
        kx_sb_puts(&h, "</td></tr>\n");
    }
    kx_sb_puts(&h, "</table>\n<ul class=\"notes\" id=\"kx-notes\">\n");
    cmp_note(&h, n, R, "model (patient, geometry, masses)", "model", NULL);
    cmp_note(&h, n, R, "script (SHA-256)", "script", "sha256");
    cmp_note(&h, n, R, "software version", "software", NULL);
    cmp_note(&h, n, R, "solver settings", "solver", NULL);
    cmp_note(&h, n, R, "log rate", "log_rate_hz", NULL);
    kx_sb_puts(&h, "</ul>\n");

    /* summaries side by side: total and the phases the runs share by index */
    int np = nphases_of(&R[0]);
    for (int i = 1; i < n; i++) if (nphases_of(&R[i]) < np) np = nphases_of(&R[i]);
    kx_sb_puts(&h, "<h2 id=\"summary\">Summaries</h2>\n<p>Differences are run k − run 1, "
                   "with their sign.</p>\n<div class=\"scroll\"><table class=\"grid\" id=\"kx-cmp\"><tr><th>phase</th><th>figure</th>");
    for (int i = 0; i < n; i++) kx_sb_printf(&h, "<th style=\"color:%s\">run %d</th>", palette[i], i + 1);
    for (int i = 1; i < n; i++) kx_sb_printf(&h, "<th>run %d − run 1</th>", i + 1);
    kx_sb_puts(&h, "</tr>\n");
    const cJSON *tot = summary_of(&R[0], -1);
    const cJSON *vtot = jget(tot, "bullet_vs_reference_error_pct");
    for (int p = -1; p < np; p++) {
        const cJSON *it;
        int pass2 = 0;
        for (it = tot ? tot->child : NULL; it || (!pass2 && vtot);
             it = it ? it->next : NULL) {
            const char *sub = NULL;      /* the nested Bullet-vs-reference errors */
            if (!it) { pass2 = 1; it = vtot->child; if (!it) break; }
            if (pass2) sub = "bullet_vs_reference_error_pct";
            if (!pass2 && !cJSON_IsNumber(it)) continue;
            char label[96], key[160];
            const char *unit;
            if (sub) {
                snprintf(label, sizeof label, "Bullet vs reference: %s", it->string);
                unit = "%";
                snprintf(key, sizeof key, "%s.%s", sub, it->string);
            } else {
                kx_html_key_label(it->string, label, sizeof label, &unit);
                snprintf(key, sizeof key, "%s", it->string);
            }
            kx_sb_puts(&h, p < 0 ? "<tr class=\"total\"><th>total</th><th>" : "<tr><th>");
            if (p >= 0) { kx_sb_html(&h, phase_name(&R[0], p)); kx_sb_puts(&h, "</th><th>"); }
            kx_sb_html(&h, label);
            if (*unit) kx_sb_printf(&h, " <span class=\"unit\">(%s)</span>", unit);
            kx_sb_puts(&h, "</th>");
            double v0 = NAN;
            double v[KX_REPORT_MAX_RUNS];
            for (int i = 0; i < n; i++) {
                const cJSON *x = sub ? jget(jget(summary_of(&R[i], p), sub), it->string)
                                     : jget(summary_of(&R[i], p), it->string);
                v[i] = cJSON_IsNumber(x) ? x->valuedouble : NAN;
                if (i == 0) v0 = v[i];
                if (p < 0) kx_sb_printf(&h, "<td data-key=\"run%d.total.%s\">", i + 1, key);
                else kx_sb_printf(&h, "<td data-key=\"run%d.phases[%d].%s\">", i + 1, p, key);
                kx_sb_num6(&h, v[i]);
                kx_sb_puts(&h, "</td>");
            }
            for (int i = 1; i < n; i++) {
                double d = v[i] - v0;
                const char *cls = !isfinite(d) || d == 0 ? "zero" : d > 0 ? "pos" : "neg";
                kx_sb_printf(&h, "<td class=\"%s\">", cls);
                if (isfinite(d) && d > 0) kx_sb_puts(&h, "+");
                if (isfinite(d) && d == 0) kx_sb_puts(&h, "±");
                kx_sb_num6(&h, d);
                kx_sb_puts(&h, "</td>");
            }
            kx_sb_puts(&h, "</tr>\n");
        }
    }
    kx_sb_puts(&h, "</table></div>\n");

    /* per-cycle means overlaid, per phase index */
    int npc = np > 0 ? np : 1;
    kx_sb_puts(&b, "{\"kind\":\"compare\",\"runs\":[");
    for (int i = 0; i < n; i++) kx_sb_printf(&b, "%s{\"label\":\"run %d\",\"color\":\"%s\"}", i ? "," : "", i + 1, palette[i]);
    kx_sb_puts(&b, "],\"cmp\":{\"phases\":[");
    for (int p = 0; p < npc; p++) {
        if (p) kx_sb_puts(&b, ",");
        kx_sb_jstr(&b, phase_name(&R[0], p));
    }
    kx_sb_puts(&b, "],\"figs\":[");
    kx_sb_puts(&h, "<h2 id=\"cycles\">Per-cycle means</h2>\n<p>Mean over each run's full cycles "
                   "against % of the gait cycle; band ± 1 SD. Phase: <select id=\"kx-cmp-phase\">");
    for (int p = 0; p < npc; p++) {
        kx_sb_printf(&h, "<option value=\"%d\">", p);
        kx_sb_html(&h, phase_name(&R[0], p));
        kx_sb_puts(&h, "</option>");
    }
    kx_sb_puts(&h, "</select></p>\n<div class=\"figs cyc\">\n");
    sigset S[KX_REPORT_MAX_RUNS];
    memset(S, 0, sizeof S);
    int rc = -1;
    for (int i = 0; i < n; i++)
        if (cycle_signals(&S[i], &R[i]) != 0) { why = KX_INTERNAL; snprintf(err, errsz, "out of memory"); goto out; }
    int nf = 0;
    for (int k = 0; k < S[0].n; k++) {
        int idx[KX_REPORT_MAX_RUNS];
        int all = 1;
        for (int i = 0; i < n; i++) if ((idx[i] = sig_find(&S[i], S[0].s[k].col)) < 0) all = 0;
        if (!all) continue;
        double lo = INFINITY, hi = -INFINITY;
        cycstat cs[KX_REPORT_MAX_RUNS];
        kx_sb_puts(&b, nf ? ",{\"label\":" : "{\"label\":");
        kx_sb_jstr(&b, S[0].s[k].label);
        kx_sb_puts(&b, ",\"unit\":");
        kx_sb_jstr(&b, S[0].s[k].unit);
        kx_sb_puts(&b, ",\"ph\":[");
        for (int p = 0; p < npc; p++) {
            kx_sb_puts(&b, p ? ",[" : "[");
            for (int i = 0; i < n; i++) {
                cyc_stats(&R[i], S[i].s[idx[i]].v, p, &cs[i]);
                for (int q = 0; q < NPCT && cs[i].n; q++) {
                    lo = fmin(lo, cs[i].mean[q] - cs[i].sd[q]);
                    hi = fmax(hi, cs[i].mean[q] + cs[i].sd[q]);
                }
                if (i) kx_sb_puts(&b, ",");
                if (!cs[i].n) { kx_sb_puts(&b, "null"); continue; }
                kx_sb_printf(&b, "{\"n\":%d,\"mean\":", cs[i].n);
                jarr(&b, cs[i].mean, NPCT, 6);
                kx_sb_puts(&b, ",\"sd\":");
                jarr(&b, cs[i].sd, NPCT, 4);
                kx_sb_puts(&b, "}");
            }
            kx_sb_puts(&b, "]");
        }
        pad_range(&lo, &hi);
        kx_sb_puts(&b, "],\"lo\":");
        kx_sb_jnum(&b, lo, 8);
        kx_sb_puts(&b, ",\"hi\":");
        kx_sb_jnum(&b, hi, 8);
        kx_sb_puts(&b, "}");
        kx_sb_printf(&h, "<figure><canvas class=\"kxfig\" data-kind=\"cmpcyc\" data-i=\"%d\"></canvas><figcaption>", nf);
        kx_sb_html(&h, S[0].s[k].label);
        kx_sb_printf(&h, " (%s)</figcaption></figure>\n", S[0].s[k].unit);
        nf++;
    }
    kx_sb_puts(&b, "]}}");
    kx_sb_puts(&h, "</div>\n");
    kx_html_page_end(&h, &b);
    st->build_s = kx_clock_s() - t0;
    rc = finish(&h, out_path, st, &why, err, errsz);
out:
    for (int i = 0; i < n; i++) { sigset_free(&S[i]); run_free(&R[i]); }
    kx_sb_free(&h);
    kx_sb_free(&b);
    return rc == 0 ? KX_OK : why;
}

/* ------------------------------------------------------------------ */
/* one patient's sessions                                              */

typedef struct prun { char dir[KX_PATH_MAX]; char started[40]; cJSON *json; } prun;

static int prun_cmp(const void *a, const void *b)
{
    const prun *x = a, *y = b;
    int c = strcmp(x->started, y->started);
    return c ? c : strcmp(x->dir, y->dir);
}

int kx_report_patient(const char *id, const char *runs_dir, const char *out_path,
                      kx_report_stats *st, char *err, size_t errsz)
{
    int why = KX_BAD_INPUT;
    memset(st, 0, sizeof *st);
    double t0 = kx_clock_s();
    kx_run_list runs;           /* the latest link skipped: each run once */
    if (kx_runs_list(runs_dir, &runs, err, errsz) != 0) return why;
    prun *P = NULL;
    int n = 0, cap = 0;
    int failed = 0;             /* a run.json that is no regular file */
    for (int r = 0; r < runs.n; r++) {
        char path[KX_PATH_MAX];
        if (kx_path_fmt(path, sizeof path, err, errsz, "%s/run.json", runs.dir[r]) != 0) {
            failed = 1;
            break;
        }
        /* a FIFO or a device named run.json is refused, never read */
        char *text = kx_read_regular(path, "a run.json", (size_t)64 << 20, NULL, err, errsz);
        if (!text) {
            failed = 1;
            break;
        }
        cJSON *j = cJSON_Parse(text);
        free(text);
        const cJSON *pid = jget(jget(jget(j, "model"), "patient"), "id");
        if (!cJSON_IsString(pid) || strcmp(pid->valuestring, id) != 0) { cJSON_Delete(j); continue; }
        if (n == cap) {
            cap = cap ? 2 * cap : 16;
            prun *q = realloc(P, sizeof *P * (size_t)cap);
            if (!q) { cJSON_Delete(j); break; }
            P = q;
        }
        snprintf(P[n].dir, sizeof P[n].dir, "%s", runs.dir[r]);
        snprintf(P[n].started, sizeof P[n].started, "%s",
                 jstr(j, "started_utc", jstr(j, "written_utc", "")));
        P[n].json = j;
        n++;
    }
    kx_runs_free(&runs);
    if (failed) {
        for (int i = 0; i < n; i++) cJSON_Delete(P[i].json);
        free(P);
        return why;
    }
    if (n == 0) {
        free(P);
        snprintf(err, errsz, "%s: no run of patient '%s' (run.json model.patient.id)", runs_dir, id);
        return why;
    }
    qsort(P, (size_t)n, sizeof *P, prun_cmp);
    st->read_s = kx_clock_s() - t0;
    t0 = kx_clock_s();
    kx_sb h, b;
    kx_sb_init(&h);
    kx_sb_init(&b);
    char title[200];
    snprintf(title, sizeof title, "kneexo sessions of patient %s", id);
    kx_html_page_begin(&h, title);
    kx_sb_puts(&h, "<header><h1>");
    kx_sb_html(&h, title);
    kx_sb_printf(&h, "</h1></header>\n<p>%d runs in the order they started.</p>\n", n);
    static const char *const keys[] = { "peak_force_N", "rms_force_N", "work_positive_J",
                                        "peak_b_force_N", "max_knee_tracking_error_deg" };
    kx_sb_puts(&h, "<div class=\"scroll\"><table class=\"grid\" id=\"kx-history\"><tr><th>#</th><th>started (UTC)</th>"
                   "<th>session</th><th>status</th><th>simulated<br><span class=\"unit\">s</span></th>");
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
        char label[96];
        const char *unit;
        kx_html_key_label(keys[k], label, sizeof label, &unit);
        kx_sb_printf(&h, "<th>%s<br><span class=\"unit\">%s</span></th>", label, unit);
    }
    kx_sb_puts(&h, "<th>run directory</th></tr>\n");
    kx_sb_puts(&b, "{\"kind\":\"patient\",\"hist\":{\"x\":[");
    for (int i = 0; i < n; i++) {
        if (i) kx_sb_puts(&b, ",");
        kx_sb_jstr(&b, P[i].started);
    }
    kx_sb_puts(&b, "],\"figs\":[");
    for (int i = 0; i < n; i++) {
        const cJSON *j = P[i].json;
        const cJSON *tot = jget(jget(j, "summary"), "total");
        const char *status = jstr(j, "status", "");
        kx_sb_printf(&h, "<tr%s><td>%d</td><td>", strcmp(status, "complete") ? " class=\"bad\"" : "", i + 1);
        kx_sb_html(&h, P[i].started);
        kx_sb_puts(&h, "</td><td>");
        kx_sb_html(&h, jstr(j, "session", ""));
        kx_sb_puts(&h, "</td><td>");
        kx_sb_html(&h, status);
        const cJSON *stop = jget(j, "safety_stop");
        if (cJSON_IsObject(stop)) { kx_sb_puts(&h, ": "); kx_sb_html(&h, jstr(stop, "cause", "")); }
        kx_sb_puts(&h, "</td><td>");
        kx_sb_num6(&h, cJSON_GetNumberValue(jget(j, "simulated_s")));
        kx_sb_puts(&h, "</td>");
        for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
            kx_sb_printf(&h, "<td data-key=\"run%d.total.%s\">", i + 1, keys[k]);
            kx_sb_num6(&h, cJSON_GetNumberValue(jget(tot, keys[k])));
            kx_sb_puts(&h, "</td>");
        }
        kx_sb_puts(&h, "<td class=\"mono\">");
        kx_sb_html(&h, P[i].dir);
        kx_sb_puts(&h, "</td></tr>\n");
    }
    kx_sb_puts(&h, "</table></div>\n<h2>Across sessions</h2>\n<div class=\"figs\">\n");
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
        char label[96];
        const char *unit;
        kx_html_key_label(keys[k], label, sizeof label, &unit);
        kx_sb_puts(&b, k ? ",{\"label\":" : "{\"label\":");
        kx_sb_jstr(&b, label);
        kx_sb_puts(&b, ",\"unit\":");
        kx_sb_jstr(&b, unit);
        kx_sb_puts(&b, ",\"y\":[");
        for (int i = 0; i < n; i++) {
            if (i) kx_sb_puts(&b, ",");
            kx_sb_jnum(&b, cJSON_GetNumberValue(jget(jget(jget(P[i].json, "summary"), "total"), keys[k])), 8);
        }
        kx_sb_puts(&b, "]}");
        kx_sb_printf(&h, "<figure><canvas class=\"kxfig\" data-kind=\"hist\" data-i=\"%zu\"></canvas>"
                         "<figcaption>%s (%s) per session</figcaption></figure>\n", k, label, unit);
    }
    kx_sb_puts(&b, "]}}");
    kx_sb_puts(&h, "</div>\n");
    kx_html_page_end(&h, &b);
    for (int i = 0; i < n; i++) cJSON_Delete(P[i].json);
    free(P);
    st->build_s = kx_clock_s() - t0;
    st->runs = n;
    int rc = finish(&h, out_path, st, &why, err, errsz);
    kx_sb_free(&h);
    kx_sb_free(&b);
    return rc == 0 ? KX_OK : why;
}

