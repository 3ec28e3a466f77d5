#include "kx_base.h"
#include "kx_clock.h"
#include "kx_fmt.h"
#include "kx_runlog.h"
#include "kx_sha256.h"
#include "kx_rundrive.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>


#define BASE_COLS \
    "t_s,phase,knee_cmd_deg,knee_cmd_vel_deg_s,knee_cmd_acc_deg_s2,knee_deg," \
    "knee_vel_deg_s,s1_cmd_mm,s1_mm,actuator_force_N,actuator_power_W,b_fx_N," \
    "b_fy_N,i_x_mm,i_y_mm,loop_err_mm,ref_actuator_force_N,ref_b_fx_N,ref_b_fy_N," \
    "ref_i_x_mm,ref_i_y_mm,state,hip_deg,hip_vel_deg_s,hip_acc_deg_s2,patient_torque_Nm," \
    "passive_torque_Nm,spastic_torque_Nm,voluntary_torque_Nm,resistance_torque_Nm," \
    "ref_patient_torque_Nm,gait_pct"
/* issue 13: the drive's columns, after gait_pct, only with a non-ideal drive */
#define DRIVE_COLS ",motor_current_A,motor_voltage_V,electrical_power_W,winding_temp_C," \
    "housing_temp_C,friction_force_N,motor_thrust_N"

const char kx_runlog_header[] = BASE_COLS;
static const char header_drive[] = BASE_COLS DRIVE_COLS;   /* joined at compile time */

const char *kx_runlog_header_for(const kx_model *m)
{
    return m->drive.ideal ? kx_runlog_header : header_drive;
}

double kx_runlog_gait_pct(double u)
{
    if (!isfinite(u)) return NAN;
    double f = u - floor(u);
    double pct = 100.0 * f;
    /* printed with 3 decimals: 99.9996 would read 100.000, which is the
    ** next cycle's 0 % */
    if (pct >= 99.9995) pct = 0.0;
    return pct;
}

/* The row's text: the same as
**   snprintf(buf, bufsz, "%.4f,%d,%.6f,%.5f,%.4f,%.6f,%.5f,%.6f,%.6f,%.5f,%.5f,"
**            "%.5f,%.5f,%.5f,%.5f,%.3e,%.5f,%.5f,%.5f,%.5f,%.5f,%d,"
**            "%.6f,%.5f,%.4f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f", ...)
** with the numbers written by kx_fmt_fixed and kx_fmt_exp (printf's digits,
** several times faster; bench/bench_startup measures it; tests/test_runlog_row
** compares). */
/* ",%d" of v, as sprintf writes it. */
static char *put_int(char *p, int v)
{
    char t[12];
    int k = 0;
    unsigned u = v < 0 ? 0u - (unsigned)v : (unsigned)v;
    do { t[k++] = (char)('0' + u % 10); u /= 10; } while (u);
    *p++ = ',';
    if (v < 0) *p++ = '-';
    while (k) *p++ = t[--k];
    *p = 0;
    return p;
}

void kx_runlog_row(const kx_run_sample *s, char *buf, size_t bufsz)
{
    const double v[18] = {
        s->knee_cmd / KX_DEG, s->knee_cmd_vel / KX_DEG, s->knee_cmd_acc / KX_DEG,
        s->knee / KX_DEG, s->knee_vel / KX_DEG, s->s1_cmd * 1e3, s->s1 * 1e3, s->force,
        s->power, s->b[0], s->b[1], s->i[0] * 1e3, s->i[1] * 1e3,
        /* loop_err (%.3e) goes between */
        s->ref_force, s->ref_b[0], s->ref_b[1], s->ref_i[0] * 1e3, s->ref_i[1] * 1e3
    };
    static const signed char dec[18] = { 6, 5, 4, 6, 5, 6, 6, 5, 5, 5, 5, 5, 5,
                                         5, 5, 5, 5, 5 };
    char tmp[48 * KX_FMT_FIXED_MAX];
    char *p = kx_fmt_fixed(tmp, s->t, 4);
    p = put_int(p, s->phase);
    for (int i = 0; i < 18; i++) {
        *p++ = ',';
        p = kx_fmt_fixed(p, v[i], dec[i]);
        if (i == 12) { *p++ = ','; p = kx_fmt_exp(p, s->loop_err * 1e3, 3); }
    }
    p = put_int(p, s->state);
    /* issue 12: thigh and patient */
    const double w[9] = { s->hip / KX_DEG, s->hip_vel / KX_DEG, s->hip_acc / KX_DEG,
                          s->patient_torque, s->passive_torque, s->spastic_torque,
                          s->voluntary_torque, s->resistance_torque, s->ref_patient_torque };
    static const signed char dw[9] = { 6, 5, 4, 5, 5, 5, 5, 5, 5 };
    for (int i = 0; i < 9; i++) {
        *p++ = ',';
        p = kx_fmt_fixed(p, w[i], dw[i]);
    }
    *p++ = ',';
    p = kx_fmt_fixed(p, kx_runlog_gait_pct(s->gait_u), 3);
    if (s->drive_on) {
        const double x[7] = { s->motor_current, s->motor_voltage, s->electrical_power,
                              s->winding_temp, s->housing_temp, s->friction_force,
                              s->motor_thrust };
        static const signed char dx[7] = { 5, 4, 4, 4, 4, 4, 4 };
        for (int i = 0; i < 7; i++) {
            *p++ = ',';
            p = kx_fmt_fixed(p, x[i], dx[i]);
        }
    }
    size_t n = (size_t)(p - tmp);
    if (bufsz == 0) return;
    if (n >= bufsz) n = bufsz - 1;
    memcpy(buf, tmp, n);
    buf[n] = 0;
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

/* s as valid UTF-8 for JSON: each byte that is not part of a well-formed
** UTF-8 sequence becomes the text "\\xHH" (so a path with Latin-1 bytes is
** readable and run.json stays valid UTF-8).  Returns a malloc'd string. */
static char *utf8_escape(const char *s)
{
    size_t n = strlen(s);
    char *o = malloc(4 * n + 1), *q = o;
    if (!o) return NULL;
    for (size_t i = 0; i < n;) {
        const unsigned char *u = (const unsigned char *)s + i;
        size_t len = u[0] < 0x80 ? 1 : (u[0] & 0xE0) == 0xC0 ? 2 : (u[0] & 0xF0) == 0xE0 ? 3
                   : (u[0] & 0xF8) == 0xF0 ? 4 : 0;
        int okseq = len > 0 && i + len <= n;
        for (size_t k = 1; okseq && k < len; k++)
            if ((u[k] & 0xC0) != 0x80) okseq = 0;
        if (okseq && len > 1) {   /* no overlong forms, surrogates, > U+10FFFF */
            unsigned cp = len == 2 ? (u[0] & 0x1Fu) << 6 | (u[1] & 0x3Fu)
                        : len == 3 ? (u[0] & 0x0Fu) << 12 | (u[1] & 0x3Fu) << 6 | (u[2] & 0x3Fu)
                        : (u[0] & 0x07u) << 18 | (u[1] & 0x3Fu) << 12 | (u[2] & 0x3Fu) << 6 |
                          (u[3] & 0x3Fu);
            if ((len == 2 && cp < 0x80) || (len == 3 && cp < 0x800) || (len == 4 && cp < 0x10000) ||
                cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
                okseq = 0;
        }
        if (okseq) {
            memcpy(q, u, len);
            q += len;
            i += len;
        } else {
            q += sprintf(q, "\\x%02X", u[0]);
            i++;
        }
    }
    *q = 0;
    return o;
}

/* cJSON_AddStringToObject with the text made valid UTF-8. */
static void add_str(cJSON *o, const char *key, const char *text)
{
    char *t = utf8_escape(text ? text : "");
    cJSON_AddStringToObject(o, key, t ? t : "");
    free(t);
}

/*
** The numbers of run.json's summary blocks, declared as tables: the key,
** where the value is (an index into the caller's list of structs and the
** field's offset: every field a double, SI) and the unit the key names.
*/
enum { U_SI, U_MM, U_DEG };              /* as is, m -> mm, rad -> degrees */
typedef struct {
    const char *key;
    unsigned char src;                   /* index into the bases passed to add_nums */
    unsigned char unit;
    size_t off;                          /* offsetof the double in that struct */
} json_num;

static void add_nums(cJSON *o, const void *const base[], const json_num *t, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        double x;
        memcpy(&x, (const char *)base[t[i].src] + t[i].off, sizeof x);
        if (t[i].unit == U_MM) x *= 1e3;
        else if (t[i].unit == U_DEG) x /= KX_DEG;
        cJSON_AddNumberToObject(o, t[i].key, x);
    }
}
#define NNUM(t) (sizeof (t) / sizeof (t)[0])

/* The drive's summary (issue 13; kx_rundrive.h for the balance): from the
** running summary (0), the drive's parameters (1) and what follows from
** them (2). */
typedef struct {
    double rotor_mass, wh_per_h, residual_pct, rms_over_cont, margin;
} drive_derived;
#define DU(k, f, u) { k, 0, u, offsetof(kx_rundrive_summary, f) }
#define DP(k, f) { k, 1, U_SI, offsetof(kx_drive_param, f) }
#define DD(k, f) { k, 2, U_SI, offsetof(drive_derived, f) }
static const json_num drive_nums[] = {
    DD("rotor_mass_at_slide_kg", rotor_mass),
    DU("integrated_s", t, U_SI),
    DU("electrical_energy_J", e_el, U_SI),
    DD("electrical_energy_Wh_per_h", wh_per_h),
    DU("regenerated_energy_J", e_regen, U_SI),
    DU("abs_electrical_energy_J", e_abs, U_SI),
    DU("copper_loss_J", e_cu, U_SI),
    DU("gear_screw_loss_J", e_gs, U_SI),
    DU("friction_loss_J", e_fric, U_SI),
    DU("linkage_work_J", w_link, U_SI),
    DU("rotor_kinetic_change_J", dke, U_SI),
    DU("balance_residual_J", residual, U_SI),
    DD("balance_residual_pct", residual_pct),
    DU("peak_current_A", peak_current, U_SI),
    DU("rms_current_A", rms_current, U_SI),
    DP("continuous_current_A", i_cont),
    DP("peak_current_rating_A", i_peak),
    DD("rms_over_continuous", rms_over_cont),
    DU("peak_i2t_fraction", peak_i2t_frac, U_SI),
    DU("peak_thrust_N", peak_thrust, U_SI),
    DU("rms_thrust_N", rms_thrust, U_SI),
    DU("peak_slide_speed_mm_s", peak_speed, U_MM),
    DU("peak_voltage_V", peak_voltage, U_SI),
    DP("supply_V", v_supply),
    DU("peak_winding_temp_C", peak_t_w, U_SI),
    DP("winding_max_C", t_w_max),
    DD("winding_margin_K", margin),
    DU("peak_housing_temp_C", peak_t_h, U_SI),
};

static cJSON *drive_json(const kx_rundrive *d)
{
    const kx_rundrive_summary *u = &d->sum;
    const kx_drive_param *p = &d->p;
    drive_derived dd = {
        .rotor_mass = d->m->rotor_mass,
        .wh_per_h = u->t > 0 ? u->e_el / u->t : 0.0,
        .residual_pct = u->e_abs > 0 ? 100.0 * fabs(u->residual) / u->e_abs : 0.0,
        .rms_over_cont = u->rms_current / p->i_cont,
        .margin = p->t_w_max - u->peak_t_w,
    };
    const void *const base[] = { u, p, &dd };
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "name", p->name);
    add_nums(o, base, drive_nums, NNUM(drive_nums));
    return o;
}

/* A phase's or the run's summary (kx_run_summary; t_start_s: 0 before a
** sample). */
#define SU(k, f, u) { k, 0, u, offsetof(kx_run_summary, f) }
static const json_num summary_nums[] = {
    SU("t_end_s", t1, U_SI),
    SU("peak_force_N", peak_force, U_SI),
    SU("rms_force_N", rms_force, U_SI),
    SU("work_positive_J", work_pos, U_SI),
    SU("work_negative_J", work_neg, U_SI),
    SU("peak_power_W", peak_power, U_SI),
    SU("peak_b_force_N", peak_b, U_SI),
    SU("max_knee_tracking_error_deg", max_track_err, U_DEG),
    SU("max_loop_violation_mm", max_loop_err, U_MM),
};
/* issue 12: the patient's share (zero without patient torques) */
static const json_num patient_nums[] = {
    SU("peak_patient_torque_Nm", peak_patient_torque, U_SI),
    SU("patient_work_positive_J", patient_work_pos, U_SI),
    SU("patient_work_negative_J", patient_work_neg, U_SI),
};
/* issue 13: Bullet against the forward reference in a force mode */
static const json_num fwd_nums[] = {
    SU("max_knee_diff_deg", fwd_knee_maxdiff, U_DEG),
    SU("max_force_diff_N", fwd_force_maxdiff, U_SI),
    SU("force_min_N", fwd_force_min, U_SI),
    SU("force_max_N", fwd_force_max, U_SI),
};
static const json_num peak_ref_nums[] = {
    SU("force_N", peak_ref_force, U_SI),
    SU("t_s", peak_ref_t, U_SI),
};

static cJSON *summary_json(const kx_run_summary *u)
{
    const void *const base[] = { u };
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "t_start_s", isfinite(u->t0) ? u->t0 : 0);
    add_nums(o, base, summary_nums, NNUM(summary_nums));
    cJSON *v = cJSON_AddObjectToObject(o, "bullet_vs_reference_error_pct");
    for (int j = 0; j < KX_NVAL; j++) {
        if (isfinite(u->val_err_pct[j]))
            cJSON_AddNumberToObject(v, kx_val_name[j], u->val_err_pct[j]);
        else
            cJSON_AddNullToObject(v, kx_val_name[j]);
    }
    cJSON_AddNumberToObject(o, "validation_samples", (double)u->val_n);
    add_nums(o, base, patient_nums, NNUM(patient_nums));
    if (u->fwd_n > 0) {
        cJSON *f = cJSON_AddObjectToObject(o, "bullet_vs_forward_reference");
        add_nums(f, base, fwd_nums, NNUM(fwd_nums));
        cJSON_AddNumberToObject(f, "steps", (double)u->fwd_n);
    }
    cJSON *pk = cJSON_AddObjectToObject(o, "peak_reference_force");
    add_nums(pk, base, peak_ref_nums, NNUM(peak_ref_nums));
    for (int j = 0; j < KX_NPART; j++)
        cJSON_AddNumberToObject(pk, kx_part_name[j], u->peak_ref_part[j]);
    return o;
}

/* The linkage's lengths and angles (kx_geometry; the pivots are pairs). */
#define GU(k, f, u) { k, 0, u, offsetof(kx_geometry, f) }
static const json_num geom_nums[] = {
    GU("L2", L2, U_MM), GU("AB", AB, U_MM), GU("BC", BC, U_MM), GU("CD", CD, U_MM),
    GU("ED", ED, U_MM), GU("EF", EF, U_MM), GU("DF", DF, U_MM), GU("GF", GF, U_MM),
    GU("GH", GH, U_MM), GU("HI", HI, U_MM), GU("beta_deg", beta, U_DEG),
    GU("delta_deg", delta, U_DEG),
};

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
    add_str(root, "session", sc->name);
    cJSON_AddStringToObject(root, "software", "kneexo " KX_VERSION);
    add_str(root, "run_dir", run_dir);
    time_t now = time(NULL);
    char stamp[32];
    struct tm tm;
    gmtime_r(&now, &tm);
    strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", &tm);
    cJSON_AddStringToObject(root, "written_utc", stamp);
    /* the start: the run directory's name begins with it (kx_log) */
    const char *base = strrchr(run_dir, '/');
    base = base ? base + 1 : run_dir;
    int Y, Mo, D, h, mi, se;
    char z;
    if (sscanf(base, "%4d%2d%2dT%2d%2d%2d%c", &Y, &Mo, &D, &h, &mi, &se, &z) == 7 && z == 'Z') {
        char st[40];
        snprintf(st, sizeof st, "%04d-%02d-%02dT%02d:%02d:%02dZ", Y, Mo, D, h, mi, se);
        add_str(root, "started_utc", st);
    }
    if (failure) add_str(root, "failure", failure);
    if (r) {
        double ts;
        const char *cause = kx_runner_stop_cause(r, &ts);
        if (cause && cause[0]) {
            cJSON *st = cJSON_AddObjectToObject(root, "safety_stop");
            add_str(st, "cause", cause);
            cJSON_AddNumberToObject(st, "t_s", ts);
        }
        const char *command;
        if (kx_runner_operator_stop(r, &ts, &command)) {
            cJSON *st = cJSON_AddObjectToObject(root, "stop");
            cJSON_AddStringToObject(st, "cause", "operator");
            cJSON_AddNumberToObject(st, "t_s", ts);
            cJSON_AddStringToObject(st, "command", command);
        }
    }
    cJSON *scr = cJSON_AddObjectToObject(root, "script");
    add_str(scr, "path", sc->path);
    char hex[65];
    if (s->nsets > 0 && s->file_text) {
        /* The file as it is, the overrides, and the script that ran. */
        kx_sha256_hex(s->file_text, s->file_len, hex);
        cJSON_AddStringToObject(scr, "sha256", hex);
        cJSON_AddStringToObject(scr, "text", s->file_text);
        cJSON *ov = cJSON_AddArrayToObject(scr, "overrides");
        for (int i = 0; i < s->nsets; i++)
            cJSON_AddItemToArray(ov, cJSON_CreateString(s->sets[i]));
        kx_sha256_hex(sc->text ? sc->text : "", sc->text ? sc->text_len : 0, hex);
        cJSON_AddStringToObject(scr, "effective_sha256", hex);
        cJSON_AddStringToObject(scr, "effective_text", sc->text ? sc->text : "");
    } else {
        kx_sha256_hex(sc->text ? sc->text : "", sc->text ? sc->text_len : 0, hex);
        cJSON_AddStringToObject(scr, "sha256", hex);
        cJSON_AddStringToObject(scr, "text", sc->text ? sc->text : "");
    }
    cJSON *phs = cJSON_AddArrayToObject(scr, "phases");
    for (int i = 0; i < sc->nphases; i++) {
        const kx_phase *p = &sc->phases[i];
        cJSON *o = cJSON_CreateObject();
        add_str(o, "name", p->name);
        cJSON_AddNumberToObject(o, "duration_s", p->duration);
        cJSON_AddNumberToObject(o, "cycle_s", p->cycle_s);
        /* the speed as given (null when the phase gave cycle_s) */
        if (p->speed_kind == KX_SPEED_KMH) cJSON_AddNumberToObject(o, "speed_kmh", p->speed_kmh);
        else cJSON_AddNullToObject(o, "speed_kmh");
        cJSON_AddItemToObject(o, "knee_deg", pair(p->knee_lo / KX_DEG, p->knee_hi / KX_DEG));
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
    if (sc->patient_id[0]) cJSON_AddStringToObject(pat, "id", sc->patient_id);
    cJSON_AddNumberToObject(pat, "femur_shift_mm", m->delta_femur * 1e3);
    cJSON *geo = cJSON_AddObjectToObject(mo, "geometry_mm");
    const kx_geometry *g = &m->geom;
    cJSON_AddItemToObject(geo, "O", pair(g->O[0] * 1e3, g->O[1] * 1e3));
    cJSON_AddItemToObject(geo, "B", pair(g->B[0] * 1e3, g->B[1] * 1e3));
    cJSON_AddItemToObject(geo, "E", pair(g->E[0] * 1e3, g->E[1] * 1e3));
    cJSON_AddItemToObject(geo, "H", pair(g->H[0] * 1e3, g->H[1] * 1e3));
    add_nums(geo, (const void *const[]){ g }, geom_nums, NNUM(geom_nums));
    cJSON_AddNumberToObject(geo, "alpha_deg", m->alpha / KX_DEG);
    if (sc->design.given) {
        /* the design as given (mm) and what applying it did */
        cJSON *de = cJSON_AddObjectToObject(root, "design");
        for (int i = 0; i < KX_NDESIGN; i++)
            if (sc->design.given & (1u << i))
                cJSON_AddNumberToObject(de, kx_design_key[i], sc->design.v[i] * 1e3);
        const kx_design_report *dr = &s->design_rep;
        cJSON_AddBoolToObject(de, "applied", dr->applied);
        if (dr->applied) {
            cJSON_AddNumberToObject(de, "continuation_steps", dr->steps);
            cJSON *rg = cJSON_AddArrayToObject(de, "regenerated_meshes");
            for (int i = 0; i < KX_NBODY; i++)
                if (dr->regenerated & (1u << i))
                    cJSON_AddItemToArray(rg, cJSON_CreateString(kx_body_name[i]));
            cJSON_AddItemToObject(de, "stroke_over_knee_range_mm",
                                  pair(dr->stroke_min * 1e3, dr->stroke_max * 1e3));
            cJSON_AddNumberToObject(de, "min_transmission_deg", dr->min_transmission / KX_DEG);
            cJSON_AddNumberToObject(de, "min_clearance_mm", dr->min_clearance * 1e3);
        }
    }
    cJSON *mass = cJSON_AddArrayToObject(mo, "element_mass_kg");
    for (int i = 0; i < KX_NBODY; i++)
        cJSON_AddItemToArray(mass, cJSON_CreateNumber(m->body[i].mass));
    /* the drive and the interaction control per phase (issue 13; outside
    ** `summary`, so the golden logs keep their keys) */
    cJSON *ctl = cJSON_AddObjectToObject(root, "control");
    int di = sc->drive >= 0 && sc->drive < s->spec.ndrive ? sc->drive : 0;
    add_str(ctl, "device_drive", s->spec.drive[di].name);
    cJSON *cph = cJSON_AddArrayToObject(ctl, "phases");
    for (int i = 0; i < sc->nphases; i++) {
        const kx_ctl *c = &sc->phases[i].ctl;
        cJSON *o = cJSON_CreateObject();
        add_str(o, "name", sc->phases[i].name);
        cJSON_AddStringToObject(o, "mode", kx_ctl_mode_name(c->mode));
        if (c->mode == KX_MODE_TRANSPARENT) cJSON_AddNumberToObject(o, "guidance", 0);
        if (c->mode == KX_MODE_IMPEDANCE) {
            cJSON_AddNumberToObject(o, "guidance", c->guidance);
            cJSON_AddNumberToObject(o, "stiffness_Nm_rad", c->stiffness);
            cJSON_AddNumberToObject(o, "damping_Nm_s_rad", c->damping);
        }
        cJSON_AddItemToArray(cph, o);
    }
    cJSON *lim = cJSON_AddObjectToObject(root, "device_limits");
    cJSON_AddNumberToObject(lim, "max_force_N", sc->limits.force_max);
    cJSON_AddItemToObject(lim, "stroke_mm", pair(sc->limits.stroke_min * 1e3,
                                                 sc->limits.stroke_max * 1e3));
    cJSON_AddItemToObject(lim, "knee_range_deg", pair(sc->limits.knee_min / KX_DEG,
                                                      sc->limits.knee_max / KX_DEG));
    cJSON_AddNumberToObject(lim, "max_knee_velocity_deg_s", sc->limits.knee_vel_max / KX_DEG);
    cJSON *sol = cJSON_AddObjectToObject(root, "solver");
    int sk = m->solver.solver, lk = m->solver.layout;
    cJSON_AddNumberToObject(sol, "dt_s", m->solver.dt);
    cJSON_AddStringToObject(sol, "solver", sk >= 0 && sk < KX_NSOLVER ? kx_solver_name[sk] : "?");
    cJSON_AddStringToObject(sol, "layout", lk >= 0 && lk < KX_NLAYOUT ? kx_layout_name[lk] : "?");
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
        /* the actuator's measured stroke over the run (not in `summary`, so
        ** that the golden logs, cut from it, keep their keys) */
        const kx_run_summary *tot = kx_runner_total(r);
        if (tot->stroke_min <= tot->stroke_max)
            cJSON_AddItemToObject(root, "stroke_used_mm",
                                  pair(tot->stroke_min * 1e3, tot->stroke_max * 1e3));
        const kx_warning *rw = kx_runner_warning(r, KX_WARN_REF_SOLVE);
        if (rw->count > 0) {
            char msg[400];
            snprintf(msg, sizeof msg, "the reference solve failed at %ld logged samples "
                     "(first at t = %.4f s: %s): their ref_* columns are NaN", rw->count,
                     rw->first_t, rw->first);
            cJSON_AddItemToArray(w, cJSON_CreateString(msg));
        }
        cJSON *sum = cJSON_AddObjectToObject(root, "summary");
        cJSON_AddItemToObject(sum, "total", summary_json(kx_runner_total(r)));
        const kx_rundrive *dr = kx_runner_drive(r);
        if (dr) cJSON_AddItemToObject(sum, "drive", drive_json(dr));
        cJSON *ps = cJSON_AddArrayToObject(sum, "phases");
        for (int i = 0; i < sc->nphases; i++) {
            const kx_run_summary *u = kx_runner_phase(r, i);
            cJSON *o = summary_json(u);
            add_str(o, "name", sc->phases[i].name);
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

/* name in a column of w characters: cut at a character boundary (UTF-8),
** padded with spaces to w characters. */
static void put_name(FILE *f, const char *name, int w)
{
    int chars = 0;
    const char *p = name;
    while (*p && chars < w) {
        const char *q = p + 1;
        while (((unsigned char)*q & 0xC0) == 0x80) q++;
        fwrite(p, 1, (size_t)(q - p), f);
        p = q;
        chars++;
    }
    for (; chars < w; chars++) fputc(' ', f);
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
    put_name(f, name, 18);
    fprintf(f, " %8.2f %9.1f %8.1f %8.2f %8.2f %8.1f %8.1f %8.3f %9.2e ",
            num(u, "t_end_s") - num(u, "t_start_s"), num(u, "peak_force_N"),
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
    const cJSON *os = cJSON_GetObjectItemCaseSensitive(root, "stop");
    if (cJSON_IsObject(os)) {
        const cJSON *c = cJSON_GetObjectItemCaseSensitive(os, "cause");
        fprintf(f, " at %.3f s (%s)", num(os, "t_s"), cJSON_IsString(c) ? c->valuestring : "");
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
        fprintf(f, "(each phase's row includes its ramp at its start, the transition from the "
                "previous phase's speed and range or from rest: a peak there may be the "
                "previous phase's)\n");
        const cJSON *v = cJSON_GetObjectItemCaseSensitive(
            cJSON_GetObjectItemCaseSensitive(sum, "total"), "bullet_vs_reference_error_pct");
        fprintf(f, "Bullet vs reference (max |sim - ref| / ref range):");
        for (int j = 0; j < KX_NVAL; j++) fprintf(f, " %s %.2e %%", kx_val_name[j], num(v, kx_val_name[j]));
        fprintf(f, "\n");
        const cJSON *dr = cJSON_GetObjectItemCaseSensitive(sum, "drive");
        if (cJSON_IsObject(dr)) {
            const cJSON *dn = cJSON_GetObjectItemCaseSensitive(dr, "name");
            fprintf(f, "drive %s: electrical %.1f J (%.2f Wh per hour), copper %.1f J, "
                    "gearhead+screw %.1f J, friction %.1f J; current peak %.2f A / RMS %.2f A "
                    "(continuous %.2f A); winding peak %.1f C (margin %.1f K); energy balance "
                    "residual %.2e %% of sum |P_el| dt\n",
                    cJSON_IsString(dn) ? dn->valuestring : "?", num(dr, "electrical_energy_J"),
                    num(dr, "electrical_energy_Wh_per_h"), num(dr, "copper_loss_J"),
                    num(dr, "gear_screw_loss_J"), num(dr, "friction_loss_J"),
                    num(dr, "peak_current_A"), num(dr, "rms_current_A"),
                    num(dr, "continuous_current_A"), num(dr, "peak_winding_temp_C"),
                    num(dr, "winding_margin_K"), num(dr, "balance_residual_pct"));
        }
        const cJSON *w = cJSON_GetObjectItemCaseSensitive(root, "warnings");
        const cJSON *x;
        cJSON_ArrayForEach(x, w)
            if (cJSON_IsString(x)) fprintf(f, "warning: %s\n", x->valuestring);
    }
    cJSON_Delete(root);
    return 0;
}
