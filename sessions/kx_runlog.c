#include "kx_clock.h"
#include "kx_runlog.h"
#include "kx_sha256.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define DEG (3.14159265358979323846 / 180.0)

const char kx_runlog_header[] =
    "t_s,phase,knee_cmd_deg,knee_cmd_vel_deg_s,knee_cmd_acc_deg_s2,knee_deg,"
    "knee_vel_deg_s,s1_cmd_mm,s1_mm,actuator_force_N,actuator_power_W,b_fx_N,"
    "b_fy_N,i_x_mm,i_y_mm,loop_err_mm,ref_actuator_force_N,ref_b_fx_N,ref_b_fy_N,"
    "ref_i_x_mm,ref_i_y_mm,state";

void kx_runlog_row(const kx_run_sample *s, char *buf, size_t bufsz)
{
    snprintf(buf, bufsz,
             "%.4f,%d,%.6f,%.5f,%.4f,%.6f,%.5f,%.6f,%.6f,%.5f,%.5f,%.5f,%.5f,"
             "%.5f,%.5f,%.3e,%.5f,%.5f,%.5f,%.5f,%.5f,%d",
             s->t, s->phase, s->knee_cmd / DEG, s->knee_cmd_vel / DEG,
             s->knee_cmd_acc / DEG, s->knee / DEG, s->knee_vel / DEG,
             s->s1_cmd * 1e3, s->s1 * 1e3, s->force, s->power, s->b[0], s->b[1],
             s->i[0] * 1e3, s->i[1] * 1e3, s->loop_err * 1e3, s->ref_force,
             s->ref_b[0], s->ref_b[1], s->ref_i[0] * 1e3, s->ref_i[1] * 1e3,
             s->state);
}

static int sink_sample(void *ud, const kx_run_sample *s, char *err, size_t errsz)
{
    kx_runlog_ctx *c = ud;
    char row[1024];
    kx_runlog_row(s, row, sizeof row);
    return kx_log_sample(c->log, row, err, errsz);
}

static int sink_event(void *ud, double t, const char *kind, int phase,
                      const char *detail, char *err, size_t errsz)
{
    kx_runlog_ctx *c = ud;
    const char *pn = (phase >= 0 && phase < c->script->nphases)
                   ? c->script->phases[phase].name : "";
    return kx_log_event(c->log, t, kind, pn, detail, err, errsz);
}

static void sink_progress(void *ud, double t, double t_end, int phase)
{
    kx_runlog_ctx *c = ud;
    if (!c->tty) return;
    double frac = (t_end > 0 && isfinite(t_end)) ? t / t_end : 0;
    if (frac > 1) frac = 1;
    if (frac < 0) frac = 0;
    double el = kx_clock_s() - c->wall0;
    double eta = frac > 1e-6 ? el * (1 - frac) / frac : 0;
    char bar[31];
    int nb = (int)(frac * 30);
    for (int i = 0; i < 30; i++) bar[i] = i < nb ? '#' : '.';
    bar[30] = 0;
    const char *pn = (phase >= 0 && phase < c->script->nphases)
                   ? c->script->phases[phase].name : "";
    fprintf(stderr, "\r[%s] %3.0f%%  %-20.20s  %8.2f / %.2f s  ETA %5.1f s ", bar,
            frac * 100, pn, t, t_end, eta);
    if (frac >= 1) fputc('\n', stderr);
    fflush(stderr);
}

void kx_runlog_sink(kx_runlog_ctx *ctx, kx_run_sink *sink)
{
    sink->sample = sink_sample;
    sink->event = sink_event;
    sink->progress = sink_progress;
    sink->ud = ctx;
    ctx->wall0 = kx_clock_s();
}

static cJSON *summary_json(const kx_run_summary *u)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "t_start_s", isfinite(u->t0) ? u->t0 : 0);
    cJSON_AddNumberToObject(o, "t_end_s", u->t1);
    cJSON_AddNumberToObject(o, "peak_force_N", u->peak_force);
    cJSON_AddNumberToObject(o, "rms_force_N", u->rms_force);
    cJSON_AddNumberToObject(o, "work_positive_J", u->work_pos);
    cJSON_AddNumberToObject(o, "work_negative_J", u->work_neg);
    cJSON_AddNumberToObject(o, "peak_power_W", u->peak_power);
    cJSON_AddNumberToObject(o, "peak_b_force_N", u->peak_b);
    cJSON_AddNumberToObject(o, "max_knee_tracking_error_deg", u->max_track_err / DEG);
    cJSON_AddNumberToObject(o, "max_loop_violation_mm", u->max_loop_err * 1e3);
    cJSON *v = cJSON_AddObjectToObject(o, "bullet_vs_reference_error_pct");
    for (int j = 0; j < KX_NVAL; j++) {
        if (isfinite(u->val_err_pct[j]))
            cJSON_AddNumberToObject(v, kx_val_name[j], u->val_err_pct[j]);
        else
            cJSON_AddNullToObject(v, kx_val_name[j]);
    }
    cJSON_AddNumberToObject(o, "validation_samples", (double)u->val_n);
    return o;
}

static cJSON *pair(double a, double b)
{
    cJSON *arr = cJSON_CreateArray();
    cJSON_AddItemToArray(arr, cJSON_CreateNumber(a));
    cJSON_AddItemToArray(arr, cJSON_CreateNumber(b));
    return arr;
}

char *kx_runlog_json(const kx_session *s, const kx_runner *r, const char *status,
                     const char *run_dir, double wall_s, const char *failure)
{
    const kx_script *sc = &s->script;
    const kx_model *m = &s->model;
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "status", status);
    cJSON_AddStringToObject(root, "session", sc->name);
    cJSON_AddStringToObject(root, "software", "kneexo " KX_VERSION);
    cJSON_AddStringToObject(root, "run_dir", run_dir);
    time_t now = time(NULL);
    char stamp[32];
    struct tm tm;
    gmtime_r(&now, &tm);
    strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", &tm);
    cJSON_AddStringToObject(root, "written_utc", stamp);
    if (failure) cJSON_AddStringToObject(root, "failure", failure);
    if (r) {
        double ts;
        const char *cause = kx_runner_stop_cause(r, &ts);
        if (cause && cause[0]) {
            cJSON *st = cJSON_AddObjectToObject(root, "safety_stop");
            cJSON_AddStringToObject(st, "cause", cause);
            cJSON_AddNumberToObject(st, "t_s", ts);
        }
    }
    cJSON *scr = cJSON_AddObjectToObject(root, "script");
    cJSON_AddStringToObject(scr, "path", sc->path);
    char hex[65];
    kx_sha256_hex(sc->text ? sc->text : "", sc->text ? sc->text_len : 0, hex);
    cJSON_AddStringToObject(scr, "sha256", hex);
    cJSON_AddStringToObject(scr, "text", sc->text ? sc->text : "");
    cJSON *phs = cJSON_AddArrayToObject(scr, "phases");
    for (int i = 0; i < sc->nphases; i++) {
        const kx_phase *p = &sc->phases[i];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "name", p->name);
        cJSON_AddNumberToObject(o, "duration_s", p->duration);
        cJSON_AddNumberToObject(o, "cycle_s", p->cycle_s);
        cJSON_AddItemToObject(o, "knee_deg", pair(p->knee_lo / DEG, p->knee_hi / DEG));
        cJSON_AddNumberToObject(o, "ramp_s", p->ramp_s);
        cJSON_AddNumberToObject(o, "rest_s", p->rest_s);
        cJSON_AddItemToArray(phs, o);
    }
    cJSON_AddNumberToObject(scr, "total_s", sc->total_s);
    /* the gait curve: a built-in name, or the CSV file (absolute), the
    ** folder its path resolved against and its SHA-256: a replay uses the
    ** same file or refuses */
    cJSON *gt = cJSON_AddObjectToObject(root, "gait");
    if (sc->gait_is_file) {
        cJSON_AddStringToObject(gt, "file", s->gait_file);
        cJSON_AddStringToObject(gt, "base_dir", sc->gait_base);
        cJSON_AddStringToObject(gt, "sha256", s->gait_sha256);
    } else {
        cJSON_AddStringToObject(gt, "builtin", sc->gait);
    }
    cJSON_AddBoolToObject(scr, "steady", sc->steady);
    cJSON *mo = cJSON_AddObjectToObject(root, "model");
    cJSON *pat = cJSON_AddObjectToObject(mo, "patient");
    cJSON_AddNumberToObject(pat, "height_m", m->patient.height);
    cJSON_AddNumberToObject(pat, "mass_kg", m->patient.mass);
    cJSON_AddBoolToObject(pat, "limb_load", m->patient.limb_load);
    cJSON_AddNumberToObject(pat, "femur_shift_mm", m->delta_femur * 1e3);
    cJSON *geo = cJSON_AddObjectToObject(mo, "geometry_mm");
    const kx_geometry *g = &m->geom;
    cJSON_AddItemToObject(geo, "O", pair(g->O[0] * 1e3, g->O[1] * 1e3));
    cJSON_AddItemToObject(geo, "B", pair(g->B[0] * 1e3, g->B[1] * 1e3));
    cJSON_AddItemToObject(geo, "E", pair(g->E[0] * 1e3, g->E[1] * 1e3));
    cJSON_AddItemToObject(geo, "H", pair(g->H[0] * 1e3, g->H[1] * 1e3));
    cJSON_AddNumberToObject(geo, "L2", g->L2 * 1e3);
    cJSON_AddNumberToObject(geo, "AB", g->AB * 1e3);
    cJSON_AddNumberToObject(geo, "BC", g->BC * 1e3);
    cJSON_AddNumberToObject(geo, "CD", g->CD * 1e3);
    cJSON_AddNumberToObject(geo, "ED", g->ED * 1e3);
    cJSON_AddNumberToObject(geo, "EF", g->EF * 1e3);
    cJSON_AddNumberToObject(geo, "DF", g->DF * 1e3);
    cJSON_AddNumberToObject(geo, "GF", g->GF * 1e3);
    cJSON_AddNumberToObject(geo, "GH", g->GH * 1e3);
    cJSON_AddNumberToObject(geo, "HI", g->HI * 1e3);
    cJSON_AddNumberToObject(geo, "beta_deg", g->beta / DEG);
    cJSON_AddNumberToObject(geo, "delta_deg", g->delta / DEG);
    cJSON_AddNumberToObject(geo, "alpha_deg", m->alpha / DEG);
    cJSON *mass = cJSON_AddArrayToObject(mo, "element_mass_kg");
    for (int i = 0; i < KX_NBODY; i++)
        cJSON_AddItemToArray(mass, cJSON_CreateNumber(m->body[i].mass));
    cJSON *lim = cJSON_AddObjectToObject(root, "device_limits");
    cJSON_AddNumberToObject(lim, "max_force_N", sc->limits.force_max);
    cJSON_AddItemToObject(lim, "stroke_mm", pair(sc->limits.stroke_min * 1e3,
                                                 sc->limits.stroke_max * 1e3));
    cJSON_AddItemToObject(lim, "knee_range_deg", pair(sc->limits.knee_min / DEG,
                                                      sc->limits.knee_max / DEG));
    cJSON_AddNumberToObject(lim, "max_knee_velocity_deg_s", sc->limits.knee_vel_max / DEG);
    cJSON *sol = cJSON_AddObjectToObject(root, "solver");
    static const char *const sn[] = { "dantzig", "lemke", "pgs" };
    static const char *const ln[] = { "chains", "single" };
    cJSON_AddNumberToObject(sol, "dt_s", m->solver.dt);
    cJSON_AddStringToObject(sol, "solver", sn[m->solver.solver % 3]);
    cJSON_AddStringToObject(sol, "layout", ln[m->solver.layout % 2]);
    cJSON_AddNumberToObject(sol, "iterations", m->solver.iterations);
    cJSON_AddNumberToObject(sol, "cfm", m->solver.cfm);
    cJSON_AddNumberToObject(sol, "erp", m->solver.erp);
    cJSON_AddNumberToObject(sol, "preroll_steps", m->solver.preroll_steps);
    cJSON_AddNumberToObject(root, "log_rate_hz", sc->output.log_rate_hz);
    cJSON_AddNumberToObject(root, "wall_time_s", wall_s);
    if (r) {
        cJSON_AddNumberToObject(root, "simulated_s", kx_runner_total(r)->t1);
        cJSON_AddNumberToObject(root, "steps", (double)kx_runner_steps(r));
        int fb = kx_runner_fallbacks(r);
        cJSON_AddNumberToObject(root, "mlcp_fallbacks", fb);
        cJSON *w = cJSON_AddArrayToObject(root, "warnings");
        if (fb > 0) {
            char msg[160];
            snprintf(msg, sizeof msg, "the MLCP solver fell back to PGS %d times: "
                     "forces in those steps are not trustworthy", fb);
            cJSON_AddItemToArray(w, cJSON_CreateString(msg));
        }
        cJSON *sum = cJSON_AddObjectToObject(root, "summary");
        cJSON_AddItemToObject(sum, "total", summary_json(kx_runner_total(r)));
        cJSON *ps = cJSON_AddArrayToObject(sum, "phases");
        for (int i = 0; i < sc->nphases; i++) {
            const kx_run_summary *u = kx_runner_phase(r, i);
            cJSON *o = summary_json(u);
            cJSON_AddStringToObject(o, "name", sc->phases[i].name);
            cJSON_AddItemToArray(ps, o);
        }
    }
    char *text = cJSON_Print(root);
    cJSON_Delete(root);
    return text;
}

static double num(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static void row(FILE *f, const char *name, const cJSON *u)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(u, "bullet_vs_reference_error_pct");
    double worst = 0;
    int have = 0;
    for (int j = 0; j < KX_NVAL; j++) {
        double e = num(v, kx_val_name[j]);
        if (isfinite(e)) { have = 1; if (e > worst) worst = e; }
    }
    fprintf(f, "%-18.18s %8.2f %9.1f %8.1f %8.2f %8.2f %8.1f %8.1f %8.3f %9.2e ",
            name, num(u, "t_end_s") - num(u, "t_start_s"), num(u, "peak_force_N"),
            num(u, "rms_force_N"), num(u, "work_positive_J"), num(u, "work_negative_J"),
            num(u, "peak_power_W"), num(u, "peak_b_force_N"),
            num(u, "max_knee_tracking_error_deg"), num(u, "max_loop_violation_mm"));
    if (have) fprintf(f, "%9.2e\n", worst); else fprintf(f, "%9s\n", "-");
}

int kx_runlog_print_summary(FILE *f, const char *json_text, char *err, size_t errsz)
{
    cJSON *root = cJSON_Parse(json_text);
    if (!root || !cJSON_IsObject(root)) {
        cJSON_Delete(root);
        snprintf(err, errsz, "run.json is not valid JSON");
        return -1;
    }
    const cJSON *st = cJSON_GetObjectItemCaseSensitive(root, "status");
    const cJSON *se = cJSON_GetObjectItemCaseSensitive(root, "session");
    fprintf(f, "session %s: %s", cJSON_IsString(se) ? se->valuestring : "?",
            cJSON_IsString(st) ? st->valuestring : "?");
    const cJSON *ss = cJSON_GetObjectItemCaseSensitive(root, "safety_stop");
    if (cJSON_IsObject(ss)) {
        const cJSON *c = cJSON_GetObjectItemCaseSensitive(ss, "cause");
        fprintf(f, " at %.3f s (%s)", num(ss, "t_s"), cJSON_IsString(c) ? c->valuestring : "");
    }
    const cJSON *fl = cJSON_GetObjectItemCaseSensitive(root, "failure");
    if (cJSON_IsString(fl)) fprintf(f, " (%s)", fl->valuestring);
    if (isfinite(num(root, "simulated_s")))
        fprintf(f, "; %.2f s simulated in %.2f s wall\n", num(root, "simulated_s"),
                num(root, "wall_time_s"));
    else
        fprintf(f, "; no summary: the run did not finish (killed or still running)\n");
    const cJSON *sum = cJSON_GetObjectItemCaseSensitive(root, "summary");
    if (cJSON_IsObject(sum)) {
        fprintf(f, "%-18s %8s %9s %8s %8s %8s %8s %8s %8s %9s %9s\n", "phase", "dur_s",
                "peakF_N", "rmsF_N", "W+_J", "W-_J", "peakP_W", "peakB_N", "track°",
                "loop_mm", "vs_ref_%");
        const cJSON *ps = cJSON_GetObjectItemCaseSensitive(sum, "phases");
        const cJSON *p;
        cJSON_ArrayForEach(p, ps) {
            const cJSON *n = cJSON_GetObjectItemCaseSensitive(p, "name");
            row(f, cJSON_IsString(n) ? n->valuestring : "?", p);
        }
        row(f, "TOTAL", cJSON_GetObjectItemCaseSensitive(sum, "total"));
        const cJSON *v = cJSON_GetObjectItemCaseSensitive(
            cJSON_GetObjectItemCaseSensitive(sum, "total"), "bullet_vs_reference_error_pct");
        fprintf(f, "Bullet vs reference (max |sim - ref| / ref range):");
        for (int j = 0; j < KX_NVAL; j++) fprintf(f, " %s %.2e %%", kx_val_name[j], num(v, kx_val_name[j]));
        fprintf(f, "\n");
        const cJSON *w = cJSON_GetObjectItemCaseSensitive(root, "warnings");
        const cJSON *x;
        cJSON_ArrayForEach(x, w)
            if (cJSON_IsString(x)) fprintf(f, "warning: %s\n", x->valuestring);
    }
    cJSON_Delete(root);
    return 0;
}
