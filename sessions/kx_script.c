/*
** kx_script — therapist session scripts (see kx_script.h and
** sessions/README.md, the format reference).
**
** One pass over the strict YAML tree (kx_yaml): every mapping's keys are
** checked against the allowed set first, then every value comes through a
** kx_yaml getter with its bounds, so each refusal says FILE:LINE:COL, the
** key path and what was expected.  Device limits are read before the
** phases, whose knee ranges must lie inside them.
*/
#define _POSIX_C_SOURCE 200809L
#define _XOPEN_SOURCE 700     /* realpath */

#include "kx_script.h"
#include "kx_args.h"
#include "kx_base.h"
#include "kx_path.h"
#include "kx_yaml.h"
#include "kx_gait_csv.h"
#include "kx_keys.h"
#include "kx_bounds.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define LIMIT_RTOL 1e-9        /* relative slack when comparing with the model's limits */

/* The paper's case; byte for byte the same as sessions/examples/paper.yaml
** (tests/test_script.c compares them). */
static const char paper_yaml[] =
    "# The paper's case (Dumitru, Copilusi et al., \"A Knee Exoskeleton Mechanism\n"
    "# Dynamic Analysis\"): one steady gait cycle of 2.8 s over the normative knee\n"
    "# curve, for the paper's subject (1.70 m, 72 kg), without the limb load.\n"
    "# `kneexo run` with no script runs exactly this (built into the program).\n"
    "session: paper\n"
    "patient:\n"
    "  height_m: 1.70\n"
    "  mass_kg: 72\n"
    "  limb_load: false\n"
    "gait: cgm23\n"
    "steady: true          # start and end on the periodic cycle: no ramp, no rest\n"
    "phases:\n"
    "  - name: paper cycle\n"
    "    cycles: 1\n"
    "    cycle_s: 2.8\n"
    "    knee_deg: normative\n";

/* ------------------------------------------------------------------ */
/* helpers                                                             */
/* ------------------------------------------------------------------ */

/* A short description of a node for messages made here. */
static void what_of(const kx_yaml_node *n, char *buf, size_t bufsz)
{
    if (n->kind == KX_YAML_MAPPING)
        snprintf(buf, bufsz, "a mapping");
    else if (n->kind == KX_YAML_SEQUENCE)
        snprintf(buf, bufsz, "a sequence of %zu items", n->n);
    else if (n->len == 0)
        snprintf(buf, bufsz, "an empty value");
    else
        snprintf(buf, bufsz, "%s%.48s%s%s", n->plain ? "" : "\"", n->str,
                 n->len > 48 ? "..." : "", n->plain ? "" : "\"");
}

/* Records a warning at node n (kept up to KX_SCRIPT_MAX_WARNINGS, counted). */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static void warn(kx_script *s, const kx_yaml_node *n, const char *fmt, ...)
{
    char where[KX_SCRIPT_WHERE_MAX], path[256];
    va_list ap;
    if (s->nwarnings < KX_SCRIPT_MAX_WARNINGS) {
        char *w = s->warnings[s->nwarnings];
        int k = snprintf(w, KX_SCRIPT_WARNING_MAX, "%s: %s: warning: ",
                         kx_yaml_where(n, where, sizeof where), kx_yaml_path(n, path, sizeof path));
        if (k > 0 && k < KX_SCRIPT_WARNING_MAX) {
            va_start(ap, fmt);
            vsnprintf(w + k, KX_SCRIPT_WARNING_MAX - (size_t)k, fmt, ap);
            va_end(ap);
        }
    }
    s->nwarnings++;
}

/* Later of two nodes in the file (for "both given" messages). */
static const kx_yaml_node *later(const kx_yaml_node *a, const kx_yaml_node *b)
{
    if (a->line != b->line)
        return a->line > b->line ? a : b;
    return a->col > b->col ? a : b;
}

/* Any finite number (the caller checks its bounds with its own message). */
static int num_any(const kx_yaml_node *n, double *v, char *err, size_t errsz)
{
    return kx_yaml_number(n, NULL, -INFINITY, INFINITY, v, err, errsz);
}

/* [lo, hi] of finite numbers with lo < hi; unit names the unit in messages. */
static int range_any(const kx_yaml_node *n, const char *unit, double *lo, double *hi,
                     char *err, size_t errsz)
{
    char what[96];
    if (n->kind != KX_YAML_SEQUENCE || n->n != 2) {
        what_of(n, what, sizeof what);
        return kx_yaml_error(n, err, errsz, "expected [low, high] in %s with low < high, got %s",
                             unit, what);
    }
    return kx_yaml_range(n, NULL, -INFINITY, INFINITY, lo, hi, err, errsz);
}

/* v (user units) against a model maximum (user units), with slack. */
static int above(double v, double max) { return v > max + LIMIT_RTOL * fmax(1.0, fabs(max)); }
static int below(double v, double min) { return v < min - LIMIT_RTOL * fmax(1.0, fabs(min)); }

/* v (user units) to SI; a value within the slack of the model's limit
** (lim, user units) becomes that limit's SI value exactly. */
static double snap(double v, double lim, double lim_si, double to_si)
{
    return fabs(v - lim) <= LIMIT_RTOL * fmax(1.0, fabs(lim)) ? lim_si : v * to_si;
}

/* ------------------------------------------------------------------ */
/* sections                                                            */
/* ------------------------------------------------------------------ */

/* patient.id: an optional pseudonymous key (not a name), 1 to
** KX_SCRIPT_PATIENT_ID_MAX letters, digits, '-' or '_'. */
static int parse_patient_id(const kx_yaml_node *n, char *id, size_t idsz, char *err,
                            size_t errsz)
{
    id[0] = 0;
    const kx_yaml_node *v = kx_yaml_map_find(n, "id");
    if (!v) return 0;
    if (kx_yaml_string(v, "patient.id", KX_SCRIPT_PATIENT_ID_MAX, id, idsz, err, errsz) != 0)
        return -1;
    if (!id[0])
        return kx_yaml_error(v, err, errsz, "an empty id (leave the key out instead)");
    if (!kx_script_patient_id_chars_ok(id))
        return kx_yaml_error(v, err, errsz, "'%s': only letters, digits, '-' and '_' "
                             "(a pseudonymous key, not a name)", id);
    return 0;
}

int kx_script_patient_id_chars_ok(const char *id)
{
    return kx_chars_ok(id, "-_");
}

static int parse_patient(const kx_yaml_node *root, const kx_model_spec *spec,
                         kx_patient *p, char *id, size_t idsz, char *err, size_t errsz)
{
    const char *const *keys = kx_keys_allowed("patient");
    const kx_yaml_node *n = kx_yaml_map_find(root, "patient");
    *p = spec->patient_default;
    id[0] = 0;
    if (!n)
        return 0;
    if (kx_yaml_map_check_keys(n, keys, NULL, err, errsz) ||
        kx_keys_get_number(n, "patient", "height_m", 1, p->height, &p->height, err, errsz) ||
        kx_keys_get_number(n, "patient", "mass_kg", 1, p->mass, &p->mass, err, errsz) ||
        kx_keys_get_bool(n, "patient", "limb_load", 1, p->limb_load, &p->limb_load, err,
                         errsz) ||
        parse_patient_id(n, id, idsz, err, errsz))
        return -1;
    return 0;
}

static int parse_device(const kx_yaml_node *root, const kx_model_spec *spec,
                        kx_limits *L, char *err, size_t errsz)
{
    const char *const *keys = kx_keys_allowed("device");
    const kx_limits *M = &spec->limits;
    const kx_yaml_node *n = kx_yaml_map_find(root, "device"), *v;
    double a, b;
    *L = *M;
    if (!n)
        return 0;
    if (kx_yaml_map_check_keys(n, keys, NULL, err, errsz))
        return -1;

    if ((v = kx_yaml_map_find(n, "max_force_N"))) {
        if (num_any(v, &a, err, errsz))
            return -1;
        if (!(a > 0))
            return kx_yaml_error(v, err, errsz, "expected a force > 0 N, got %.15g", a);
        if (above(a, M->force_max))
            return kx_yaml_error(v, err, errsz,
                                 "%.15g N loosens the model's force limit of %.15g N "
                                 "(a script may only tighten device limits)", a, M->force_max);
        L->force_max = snap(a, M->force_max, M->force_max, 1.0);
    }
    if ((v = kx_yaml_map_find(n, "stroke_mm"))) {
        double mlo = M->stroke_min * 1e3, mhi = M->stroke_max * 1e3;
        if (range_any(v, "mm", &a, &b, err, errsz))
            return -1;
        if (below(a, mlo) || above(b, mhi))
            return kx_yaml_error(v, err, errsz,
                                 "[%.15g, %.15g] mm loosens the model's stroke range "
                                 "[%.15g, %.15g] mm (a script may only tighten device limits)",
                                 a, b, mlo, mhi);
        L->stroke_min = snap(a, mlo, M->stroke_min, 1e-3);
        L->stroke_max = snap(b, mhi, M->stroke_max, 1e-3);
    }
    if ((v = kx_yaml_map_find(n, "knee_range_deg"))) {
        double mlo = M->knee_min / KX_DEG, mhi = M->knee_max / KX_DEG;
        if (range_any(v, "degrees", &a, &b, err, errsz))
            return -1;
        if (below(a, mlo) || above(b, mhi))
            return kx_yaml_error(v, err, errsz,
                                 "[%.15g, %.15g] deg loosens the model's knee range "
                                 "[%.15g, %.15g] deg (a script may only tighten device limits)",
                                 a, b, mlo, mhi);
        L->knee_min = snap(a, mlo, M->knee_min, KX_DEG);
        L->knee_max = snap(b, mhi, M->knee_max, KX_DEG);
    }
    if ((v = kx_yaml_map_find(n, "max_knee_velocity_deg_s"))) {
        double mmax = M->knee_vel_max / KX_DEG;
        if (num_any(v, &a, err, errsz))
            return -1;
        if (!(a > 0))
            return kx_yaml_error(v, err, errsz, "expected a velocity > 0 deg/s, got %.15g", a);
        if (above(a, mmax))
            return kx_yaml_error(v, err, errsz,
                                 "%.15g deg/s loosens the model's knee velocity limit of "
                                 "%.15g deg/s (a script may only tighten device limits)",
                                 a, mmax);
        L->knee_vel_max = snap(a, mmax, M->knee_vel_max, KX_DEG);
    }
    return 0;
}

/* device.drive: a drive of the model file by name (issue 13). */
static int parse_drive(const kx_yaml_node *root, const kx_model_spec *spec, int *drive,
                       char *err, size_t errsz)
{
    const kx_yaml_node *n = kx_yaml_map_find(root, "device"), *v;
    char name[64], list[KX_MAX_DRIVES * (KX_DRIVE_NAME + 2)];
    size_t pos = 0;
    *drive = 0;
    if (!n || n->kind != KX_YAML_MAPPING || !(v = kx_yaml_map_find(n, "drive"))) return 0;
    if (kx_yaml_string(v, "device.drive", KX_DRIVE_NAME - 1, name, sizeof name, err, errsz))
        return -1;
    list[0] = 0;
    for (int i = 0; i < spec->ndrive; i++) {
        if (!strcmp(spec->drive[i].name, name)) {
            *drive = i;
            return 0;
        }
        int k = snprintf(list + pos, sizeof list - pos, "%s%s", i ? ", " : "",
                         spec->drive[i].name);
        if (k > 0 && (size_t)k < sizeof list - pos) pos += (size_t)k;
    }
    return kx_yaml_error(v, err, errsz, "unknown drive '%s' (the model file's: %s)", name, list);
}

/* design: each key a number inside its row's bounds (kx_keys), in mm. */
static int parse_design(const kx_yaml_node *root, const kx_model_spec *spec, kx_script *s,
                        char *err, size_t errsz)
{
    const kx_yaml_node *n = kx_yaml_map_find(root, "design");
    kx_design_of(&spec->geom, &s->design);
    s->where_design[0] = 0;
    if (!n)
        return 0;
    kx_yaml_where(n, s->where_design, sizeof s->where_design);
    if (kx_yaml_expect_mapping(n, "design", err, errsz) ||
        kx_yaml_map_check_keys(n, kx_keys_allowed("design"), "design", err, errsz))
        return -1;
    for (int i = 0; i < KX_NDESIGN; i++) {
        if (!kx_yaml_map_find(n, kx_design_key[i]))
            continue;
        double mm;
        if (kx_keys_get_number(n, "design", kx_design_key[i], 1, 0.0, &mm, err, errsz))
            return -1;
        s->design.v[i] = mm * 1e-3;
        s->design.given |= 1u << i;
    }
    return 0;
}

/* 1 if name is one of kx_gait_builtin_names() (a ", "-separated list). */
static int is_builtin(const char *name)
{
    const char *p = kx_gait_builtin_names();
    size_t n = strlen(name);
    while (*p) {
        const char *e = strchr(p, ',');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        if (len == n && memcmp(p, name, n) == 0)
            return 1;
        if (!e)
            break;
        p = e + 1;
        while (*p == ' ')
            p++;
    }
    return 0;
}

static int ends_with(const char *s, const char *suffix)
{
    size_t a = strlen(s), b = strlen(suffix);
    return a >= b && strcmp(s + a - b, suffix) == 0;
}

/* gait: built-in name or CSV path (relative to dir, "" = the current one). */
static int parse_gait(const kx_yaml_node *root, const char *dir, kx_script *s,
                      char *err, size_t errsz)
{
    const kx_yaml_node *v = kx_yaml_map_find(root, "gait");
    char given[sizeof s->gait];
    struct stat st;
    if (!v) {
        snprintf(s->gait, sizeof s->gait, "%s", KX_GAIT_DEFAULT_BUILTIN);
        s->gait_is_file = 0;
        return 0;
    }
    if (kx_yaml_string(v, NULL, sizeof given - 1, given, sizeof given, err, errsz))
        return -1;
    kx_yaml_where(v, s->where_gait, sizeof s->where_gait);
    if (is_builtin(given)) {
        memcpy(s->gait, given, sizeof given);
        s->gait_is_file = 0;
        return 0;
    }
    if (!strchr(given, '/') && !ends_with(given, ".csv"))
        return kx_yaml_error(v, err, errsz,
                             "unknown gait '%s': expected a built-in name (%s) or a CSV "
                             "path (containing '/' or ending in .csv)",
                             given, kx_gait_builtin_names());
    if (given[0] == '/' || !dir[0]) {
        memcpy(s->gait, given, sizeof given);
    } else {
        int w = snprintf(s->gait, sizeof s->gait, "%s%s%s", dir,
                         dir[strlen(dir) - 1] == '/' ? "" : "/", given);
        if (w < 0 || (size_t)w >= sizeof s->gait)
            return kx_yaml_error(v, err, errsz, "gait path too long once resolved against '%s'",
                                 dir);
    }
    s->gait_is_file = 1;
    /* the folder it resolved against, absolute: run.json records it, so a
    ** replay from anywhere resolves the same path */
    if (!realpath(dir[0] ? dir : ".", s->gait_base))
        s->gait_base[0] = '\0';
    if (stat(s->gait, &st) != 0)
        return kx_yaml_error(v, err, errsz, "gait file '%s' (resolved to '%s'): %s",
                             given, s->gait, strerror(errno));
    if (S_ISDIR(st.st_mode))
        return kx_yaml_error(v, err, errsz,
                             "gait file '%s' (resolved to '%s') is a directory, expected a "
                             "CSV file", given, s->gait);
    if (!S_ISREG(st.st_mode))
        return kx_yaml_error(v, err, errsz,
                             "gait file '%s' (resolved to '%s') is not a regular file",
                             given, s->gait);
    return 0;
}

static int parse_output(const kx_yaml_node *root, const kx_model_spec *spec,
                        kx_script_output *o, char *err, size_t errsz)
{
    const char *const *keys = kx_keys_allowed("output");
    const kx_yaml_node *n = kx_yaml_map_find(root, "output"), *v;
    char buf[64];
    long fps = (long)kx_keys_find("output", "fps")->def;
    o->video = kx_keys_find("output", "video")->def != 0;
    o->fps = (int)fps;
    o->width = KX_OUTPUT_WIDTH_DEFAULT;
    o->height = KX_OUTPUT_HEIGHT_DEFAULT;
    snprintf(o->camera, sizeof o->camera, "%s", KX_OUTPUT_CAMERA_DEFAULT);
    o->log_rate_hz = kx_keys_find("output", "log_rate_hz")->def;
    if (!n)
        return 0;
    if (kx_yaml_map_check_keys(n, keys, NULL, err, errsz) ||
        kx_keys_get_bool(n, "output", "video", 0, 0, &o->video, err, errsz) ||
        kx_keys_get_int(n, "output", "fps", &fps, err, errsz) ||
        kx_keys_get_number(n, "output", "log_rate_hz", 0, 0, &o->log_rate_hz, err, errsz))
        return -1;
    /* A logged sample is a physics step: the rate must divide the physics
    ** rate (1/dt of the model). */
    if ((v = kx_yaml_map_find(n, "log_rate_hz")) && spec && spec->solver.dt > 0) {
        double k = 1.0 / (o->log_rate_hz * spec->solver.dt);
        if (fabs(k - floor(k + 0.5)) > 1e-6 || floor(k + 0.5) < 1)
            return kx_yaml_error(v, err, errsz, "expected a rate that divides the physics "
                                 "rate of %g Hz (time step %g s), e.g. 200, 100, 50; got %g",
                                 1.0 / spec->solver.dt, spec->solver.dt, o->log_rate_hz);
    }
    o->fps = (int)fps;
    if ((v = kx_yaml_map_find(n, "size"))) {
        char what[96], why[128];
        const char *t = v->kind == KX_YAML_SCALAR && v->len < sizeof buf ? v->str : NULL;
        if (kx_video_size(t, &o->width, &o->height, why, sizeof why) != KX_OK) {
            what_of(v, what, sizeof what);
            return kx_yaml_error(v, err, errsz, "%s, got %s", why, what);
        }
    }
    if ((v = kx_yaml_map_find(n, "camera"))) {
        if (kx_yaml_string(v, NULL, sizeof buf - 1, buf, sizeof buf, err, errsz))
            return -1;
        int k = kx_camera_parse(buf);
        if (k < 0) {
            char names[64];
            kx_camera_list(names, sizeof names);
            return kx_yaml_error(v, err, errsz, "expected one of %s, got '%s'", names, buf);
        }
        snprintf(o->camera, sizeof o->camera, "%s", kx_camera_name[k]);
    }
    return 0;
}

/* One phase (item i of the list). *total is the session length so far. */
static int parse_phase(const kx_yaml_node *item, int i, kx_script *s, double *total,
                       char *err, size_t errsz)
{
    const char *const *keys = kx_keys_allowed("phases");
    kx_phase *ph = &s->phases[i];
    const kx_yaml_node *nc, *nd, *nt, *nv, *nk, *v;
    char defname[32];

    if (kx_yaml_expect_mapping(item, NULL, err, errsz) ||
        kx_yaml_map_check_keys(item, keys, NULL, err, errsz))
        return -1;
    kx_yaml_where(item, ph->where, sizeof ph->where);
    snprintf(defname, sizeof defname, "phase %d", i + 1);
    if (kx_yaml_get_string(item, "name", KX_SCRIPT_NAME_MAX, defname, ph->name,
                           sizeof ph->name, err, errsz))
        return -1;

    /* interaction control from this phase on (issue 13); first, since a
    ** free phase needs no speed */
    ph->ctl = i > 0 ? s->phases[i - 1].ctl : s->ctl;
    if ((v = kx_yaml_map_find(item, "control")) &&
        kx_ctl_parse(v, &ph->ctl, &ph->ctl, err, errsz))
        return -1;

    /* Speed first: a length in cycles needs it. */
    nt = kx_yaml_map_find(item, "cycle_s");
    nv = kx_yaml_map_find(item, "speed_kmh");
    if (nt && nv)
        return kx_yaml_error(later(nt, nv), err, errsz,
                             "give exactly one speed: cycle_s or speed_kmh, not both");
    if (!nt && !nv && ph->ctl.mode == KX_MODE_FREE) {
        /* control free: no actuator force, the command is not followed; it
        ** (the knee_cmd columns' motion law, gait_pct, a patient's voluntary
        ** torque) keeps the previous phase's speed, or walks the first
        ** phase at the default stride time */
        if (kx_yaml_map_find(item, "cycles"))
            return kx_yaml_error(kx_yaml_map_find(item, "cycles"), err, errsz,
                                 "a length in cycles needs a speed: give duration_s (s, > 0) "
                                 "for a free phase without cycle_s or speed_kmh");
        if (i > 0) {
            ph->speed_kind = s->phases[i - 1].speed_kind;
            ph->speed_kmh = s->phases[i - 1].speed_kmh;
            ph->cycle_s = s->phases[i - 1].cycle_s;
        } else {
            ph->speed_kind = KX_SPEED_CYCLE_S;
            ph->speed_kmh = 0.0;
            ph->cycle_s = KX_SCRIPT_FREE_CYCLE_S;
        }
    } else if (!nt && !nv) {
        char tb[64], vb[64];
        return kx_yaml_error(item, err, errsz,
                             "missing the speed: give cycle_s (%s) or speed_kmh "
                             "(%s) (only a phase in control free may omit it)",
                             kx_bound_text(KX_BOUND_CYCLE_S, tb, sizeof tb),
                             kx_bound_text(KX_BOUND_SPEED_KMH, vb, sizeof vb));
    } else if (nt) {
        ph->speed_kind = KX_SPEED_CYCLE_S;
        ph->speed_kmh = 0.0;
        if (kx_keys_number(nt, "phases", "cycle_s", &ph->cycle_s, err, errsz))
            return -1;
    } else {
        ph->speed_kind = KX_SPEED_KMH;
        if (kx_keys_number(nv, "phases", "speed_kmh", &ph->speed_kmh, err, errsz))
            return -1;
        ph->cycle_s = 0.52 + 0.72 / (ph->speed_kmh / 3.6);
    }

    nc = kx_yaml_map_find(item, "cycles");
    nd = kx_yaml_map_find(item, "duration_s");
    if (nc && nd)
        return kx_yaml_error(later(nc, nd), err, errsz,
                             "give exactly one length: cycles or duration_s, not both");
    if (!nc && !nd)
        return kx_yaml_error(item, err, errsz,
                             "missing the length: give cycles (> 0) or duration_s (s, > 0)");
    if (nc) {
        ph->length_kind = KX_LEN_CYCLES;
        if (kx_keys_number(nc, "phases", "cycles", &ph->cycles, err, errsz))
            return -1;
        ph->duration = ph->cycles * ph->cycle_s;
        if (ph->duration < kx_bound_get(KX_BOUND_DURATION_S)->lo) {
            char range[64];
            return kx_yaml_error(nc, err, errsz, "%.15g cycles of %.15g s walk for %.15g s, "
                                 "expected a walking time in %s (the run needs at least a "
                                 "few physics steps)", ph->cycles, ph->cycle_s, ph->duration,
                                 kx_bound_text(KX_BOUND_DURATION_S, range, sizeof range));
        }
    } else {
        ph->length_kind = KX_LEN_DURATION;
        if (kx_keys_number(nd, "phases", "duration_s", &ph->duration, err, errsz))
            return -1;
        ph->cycles = ph->duration / ph->cycle_s;
    }

    /* Knee range: [lo, hi] in degrees inside the device range, or normative. */
    nk = kx_yaml_map_find(item, "knee_deg");
    kx_yaml_where(nk ? nk : item, ph->where_knee, sizeof ph->where_knee);
    ph->normative = 1;
    ph->knee_lo = ph->knee_hi = 0.0;
    if (nk && nk->kind == KX_YAML_SCALAR) {
        if (strcmp(nk->str, "normative") != 0 || nk->len != 9) {
            char what[96];
            what_of(nk, what, sizeof what);
            return kx_yaml_error(nk, err, errsz,
                                 "expected [low, high] in degrees or normative, got %s", what);
        }
    } else if (nk) {
        double a, b, lo = s->limits.knee_min / KX_DEG, hi = s->limits.knee_max / KX_DEG;
        if (range_any(nk, "degrees", &a, &b, err, errsz))
            return -1;
        if (below(a, lo) || above(b, hi))
            return kx_yaml_error(nk, err, errsz,
                                 "[%.15g, %.15g] deg is outside the device knee range "
                                 "[%.15g, %.15g] deg", a, b, lo, hi);
        ph->normative = 0;
        if (fabs(a) <= 3.2 && fabs(b) <= 3.2 && b - a < 3.2)
            warn(s, nk, "[%.15g, %.15g] deg is a range of %.3g degrees: knee_deg is in "
                 "degrees, were these radians ([%.1f, %.1f] deg)?", a, b, b - a, a / KX_DEG, b / KX_DEG);
        ph->knee_lo = fmax(snap(a, lo, s->limits.knee_min, KX_DEG), s->limits.knee_min);
        ph->knee_hi = fmin(snap(b, hi, s->limits.knee_max, KX_DEG), s->limits.knee_max);
    }

    /* Ramp and rest. */
    if ((v = kx_yaml_map_find(item, "ramp_s"))) {
        char range[64];
        if (num_any(v, &ph->ramp_s, err, errsz))
            return -1;
        ph->ramp_given = 1;
        if (ph->ramp_s < 0)
            return kx_yaml_error(v, err, errsz, "expected a time >= 0 s, got %.15g", ph->ramp_s);
        if (!kx_bound_ok(KX_BOUND_RAMP_S, ph->ramp_s))
            return kx_yaml_error(v, err, errsz,
                                 "expected a ramp time in %s, got %.15g: a ramp faster than "
                                 "the safety stop's own deceleration (%g s) is a step for the "
                                 "device (0 only where nothing changes)",
                                 kx_bound_text(KX_BOUND_RAMP_S, range, sizeof range), ph->ramp_s,
                                 kx_bound_get(KX_BOUND_RAMP_S)->lo);
        if (ph->ramp_s > ph->duration)
            return kx_yaml_error(v, err, errsz,
                                 "the ramp (%.15g s) is longer than the phase's walking time "
                                 "(%.15g s); it is counted inside the phase", ph->ramp_s,
                                 ph->duration);
        if (s->steady && i == 0 && ph->ramp_s > 0)
            return kx_yaml_error(v, err, errsz,
                                 "steady: true starts the motion on the periodic cycle, so the "
                                 "first phase has no ramp (remove ramp_s or set it to 0)");
    } else {
        ph->ramp_s = (s->steady && i == 0) ? 0.0
                     : fmin(kx_keys_find("phases", "ramp_s")->def, ph->duration);
    }
    if ((v = kx_yaml_map_find(item, "rest_s"))) {
        if (kx_keys_number(v, "phases", "rest_s", &ph->rest_s, err, errsz))
            return -1;
        if (s->steady && ph->rest_s > 0)
            return kx_yaml_error(v, err, errsz,
                                 "steady: true keeps the motion on the periodic cycle, so no "
                                 "phase may rest (remove rest_s or set it to 0)");
    } else {
        ph->rest_s = 0.0;
    }

    *total += ph->duration + ph->rest_s;
    if (*total > KX_SCRIPT_MAX_SESSION_S)
        return kx_yaml_error(item, err, errsz,
                             "the session is %.15g s long up to this phase, over the 24 h "
                             "limit (86400 s)", *total);
    return 0;
}

/* Refusals collected while parsing: up to max (1: stop at the first). */
typedef struct errs {
    char *buf;
    size_t sz, len;
    int n, max;
} errs;

/* Records msg; returns 1 when parsing must stop (the bound is reached). */
static int note(errs *e, const char *msg)
{
    if (e->n == 0) {
        snprintf(e->buf, e->sz, "%s", msg);
        e->len = strlen(e->buf);
    } else if (e->n < e->max && e->len + 1 < e->sz) {
        snprintf(e->buf + e->len, e->sz - e->len, "\n%s", msg);
        e->len += strlen(e->buf + e->len);
    }
    e->n++;
    return e->max == 1;   /* collecting: go on counting, keep the first max */
}

/* control: (kx_script_control.h) and initial: {knee_deg, knee_vel_deg_s}
** (issue 13); initial: needs a first phase that is not position-controlled,
** checked after the phases (check_control). */
static int parse_control(const kx_yaml_node *root, kx_script *s, char *err, size_t errsz)
{
    const kx_yaml_node *v = kx_yaml_map_find(root, "control");
    kx_ctl def;
    kx_ctl_default(&def);
    s->ctl = def;
    if (v && kx_ctl_parse(v, &def, &s->ctl, err, errsz)) return -1;
    s->control = s->ctl.mode;
    const kx_yaml_node *n = kx_yaml_map_find(root, "initial");
    if (!n)
        return 0;
    double k, w;
    if (kx_yaml_expect_mapping(n, "initial", err, errsz) ||
        kx_yaml_map_check_keys(n, kx_keys_allowed("initial"), "initial", err, errsz) ||
        kx_keys_get_number(n, "initial", "knee_deg", 0, 0, &k, err, errsz) ||
        kx_keys_get_number(n, "initial", "knee_vel_deg_s", 0, 0, &w, err, errsz))
        return -1;
    if (k * KX_DEG < s->limits.knee_min || k * KX_DEG > s->limits.knee_max)
        return kx_yaml_error(kx_yaml_map_find(n, "knee_deg"), err, errsz,
                             "%.15g deg is outside the device's knee range "
                             "[%.15g, %.15g] deg", k, s->limits.knee_min / KX_DEG,
                             s->limits.knee_max / KX_DEG);
    if (fabs(w * KX_DEG) > s->limits.knee_vel_max)
        return kx_yaml_error(kx_yaml_map_find(n, "knee_vel_deg_s"), err, errsz,
                             "%.15g deg/s exceeds the device's knee velocity "
                             "limit of %.15g deg/s", w, s->limits.knee_vel_max / KX_DEG);
    s->initial_given = 1;
    s->initial_knee = k * KX_DEG;
    s->initial_knee_vel = w * KX_DEG;
    return 0;
}

/* After the phases and the patient: initial: only with a released start. */
static int check_control(const kx_yaml_node *root, kx_script *s, char *err, size_t errsz)
{
    const kx_yaml_node *n = kx_yaml_map_find(root, "initial");
    if (n && s->nphases > 0 && s->phases[0].ctl.mode == KX_MODE_POSITION)
        return kx_yaml_error(n, err, errsz, "needs a first phase that is not position-"
                             "controlled (control: free, transparent or impedance; in "
                             "position control the command sets the start)");
    return 0;
}

static int parse_root(const kx_yaml_node *root, const char *dir, const kx_model_spec *spec,
                      kx_script *s, errs *E)
{
    const char *const *keys = kx_keys_allowed("");
    const kx_yaml_node *seq;
    double total = 0.0;
    char m[1024];
#define STEP(call) do { if ((call) && note(E, m)) return -1; } while (0)

    STEP(kx_yaml_map_check_keys(root, keys, "", m, sizeof m));
    STEP(kx_yaml_get_string(root, "session", KX_SCRIPT_NAME_MAX, NULL, s->name, sizeof s->name,
                            m, sizeof m));
    STEP(parse_patient(root, spec, &s->patient, s->patient_id, sizeof s->patient_id, m, sizeof m));
    STEP(parse_device(root, spec, &s->limits, m, sizeof m));
    STEP(parse_drive(root, spec, &s->drive, m, sizeof m));
    STEP(parse_design(root, spec, s, m, sizeof m));
    STEP(parse_gait(root, dir, s, m, sizeof m));
    STEP(kx_keys_get_bool(root, "", "steady", 0, 0, &s->steady, m, sizeof m));
    STEP(parse_control(root, s, m, sizeof m));
    STEP(parse_output(root, spec, &s->output, m, sizeof m));
    if (kx_yaml_get_sequence(root, "phases", 1, KX_SCRIPT_MAX_PHASES, &seq, m, sizeof m)) {
        note(E, m);
        return -1;
    }

    s->phases = calloc(seq->n, sizeof *s->phases);
    if (!s->phases) {
        kx_yaml_error(seq, m, sizeof m, "out of memory for %zu phases", seq->n);
        note(E, m);
        return -1;
    }
    s->nphases = (int)seq->n;
    for (size_t i = 0; i < seq->n; i++)
        STEP(parse_phase(kx_yaml_seq_item(seq, i), (int)i, s, &total, m, sizeof m));
#undef STEP
    s->total_s = total;
    if (E->n) return -1;
    /* issue 12: patient torques, thigh and the phases' patient overrides */
    if (kx_script_patient_parse(root, spec, s->phases, s->nphases, s->steady,
                                s->patient.limb_load, &s->ptq, m, sizeof m)) {
        note(E, m);
        return -1;
    }
    if (check_control(root, s, m, sizeof m)) {
        note(E, m);
        return -1;
    }
    return 0;
}

/* ------------------------------------------------------------------ */
/* public                                                              */
/* ------------------------------------------------------------------ */

int kx_script_check_cycle(double cycle_s, const char *name, char *err, size_t errsz)
{
    return kx_bound_check(KX_BOUND_CYCLE_S, cycle_s, name, err, errsz);
}

void kx_script_free(kx_script *s)
{
    if (!s)
        return;
    free(s->phases);
    free(s->text);
    kx_script_patient_free(&s->ptq);
    memset(s, 0, sizeof *s);
}

/* Loads from bytes; path is the name in messages and s->path, dir the gait base. */
static int load(const char *buf, size_t len, const char *path, const char *dir,
                const kx_model_spec *spec, int max_errors, int *nerrors, kx_script *out,
                char *err, size_t errsz)
{
    errs E = { err, errsz, 0, 0, max_errors < 1 ? 1 : max_errors };
    kx_yaml_doc doc;
    const kx_yaml_node *root;
    int rc;

    if (nerrors)
        *nerrors = 1;

    memset(out, 0, sizeof *out);
    if (strlen(path) >= sizeof out->path) {
        snprintf(err, errsz, "%.64s...: script path too long (at most %zu bytes)", path,
                 sizeof out->path - 1);
        return KX_BAD_INPUT;
    }
    snprintf(out->path, sizeof out->path, "%s", path);
    rc = kx_yaml_load_buffer(buf, len, path, &doc, err, errsz);
    if (rc != KX_OK)
        return rc;
    if (kx_yaml_doc_mapping(&doc, &root, err, errsz) == 0) {
        rc = parse_root(root, dir, spec, out, &E) ? KX_BAD_INPUT : KX_OK;
    } else {
        rc = KX_BAD_INPUT;
        E.n = 1;
    }
    if (nerrors)
        *nerrors = E.n;
    kx_yaml_free(&doc);
    if (rc == 0) {
        out->text = malloc(len + 1);
        if (!out->text) {
            snprintf(err, errsz, "%s: out of memory", path);
            rc = KX_INTERNAL;
        } else {
            memcpy(out->text, buf, len);
            out->text[len] = '\0';
            out->text_len = len;
        }
    }
    if (rc) {
        char keep[sizeof out->path];
        memcpy(keep, out->path, sizeof keep);
        kx_script_free(out);
        memcpy(out->path, keep, sizeof keep);
    }
    return rc;
}

/* The folder of path ("" for a bare name, "/" at the root), or -1 if it
** does not fit. */
static int folder_of(const char *path, char *dir, size_t dirsz)
{
    const char *slash = strrchr(path, '/');
    int n;
    if (!slash)
        n = snprintf(dir, dirsz, "%s", "");
    else if (slash == path)
        n = snprintf(dir, dirsz, "/");
    else
        n = snprintf(dir, dirsz, "%.*s", (int)(slash - path), path);
    return n < 0 || (size_t)n >= dirsz ? -1 : 0;
}

int kx_script_load_text(const char *buf, size_t len, const char *name, const char *base_dir,
                        const kx_model_spec *spec, kx_script *out, char *err, size_t errsz)
{
    return load(buf, len, name ? name : "<buffer>", base_dir ? base_dir : "", spec, 1, NULL,
                out, err, errsz);
}

int kx_script_load_buffer(const char *buf, size_t len, const char *name,
                          const kx_model_spec *spec, kx_script *out,
                          char *err, size_t errsz)
{
    char dir[KX_PATH_MAX];
    if (!name) name = "<buffer>";
    if (folder_of(name, dir, sizeof dir) != 0) {
        memset(out, 0, sizeof *out);
        snprintf(err, errsz, "%.64s...: script path too long (at most %d bytes)", name,
                 KX_PATH_MAX - 1);
        return KX_BAD_INPUT;
    }
    return load(buf, len, name, dir, spec, 1, NULL, out, err, errsz);
}

static int load_path(const char *path, const kx_model_spec *spec, int max_errors,
                     int *nerrors, kx_script *out, char *err, size_t errsz)
{
    char dir[KX_PATH_MAX], *buf;
    size_t len = 0;
    int rc;

    memset(out, 0, sizeof *out);
    rc = kx_read_regular_st(path, "a session script (YAML file)", KX_YAML_MAX_BYTES, &buf,
                            &len, err, errsz);
    if (rc != KX_OK)
        return rc;

    if (folder_of(path, dir, sizeof dir) != 0) {
        free(buf);
        snprintf(err, errsz, "%.64s...: script path too long (at most %d bytes)", path,
                 KX_PATH_MAX - 1);
        return KX_BAD_INPUT;
    }
    rc = load(buf, len, path, dir, spec, max_errors, nerrors, out, err, errsz);
    free(buf);
    return rc;
}

int kx_script_load(const char *path, const kx_model_spec *spec,
                   kx_script *out, char *err, size_t errsz)
{
    return load_path(path, spec, 1, NULL, out, err, errsz);
}

int kx_script_load_all(const char *path, const kx_model_spec *spec, int max_errors,
                       int *nerrors, kx_script *out, char *err, size_t errsz)
{
    if (nerrors)
        *nerrors = 1;
    return load_path(path, spec, max_errors, nerrors, out, err, errsz);
}

int kx_script_paper(const kx_model_spec *spec, kx_script *out, char *err, size_t errsz)
{
    return load(paper_yaml, sizeof paper_yaml - 1, "sessions/examples/paper.yaml (built in)",
                "", spec, 1, NULL, out, err, errsz);
}
