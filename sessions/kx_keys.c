/*
** kx_keys — the key table of session scripts (see kx_keys.h).
*/
#include "kx_keys.h"
#include "kx_bounds.h"
#include "kx_base.h"

#include <stdio.h>
#include <string.h>

#define REQ KX_KEYF_REQUIRED
#define SHOWB KX_KEYF_SHOW_BOUNDS   /* the Markdown shows the row's own bounds */
#define PHASE KX_KEYF_PER_PHASE       /* a phase's patient: may set it */
#define NB -1, 0.0, 0.0      /* no bounds of its own */
#define BYHAND 0.0, 0, 0, NULL  /* no destination: kx_script.c reads the value by hand */

/* Sections in the order they are documented. */
static const char *const sections[] = { "", "patient", "passive", "spasticity", "device",
                                        "design", "output", "initial", "thigh", "impedance",
                                        "phases" };
static const char *const section_title[] = { "Top level", "`patient`",
                                             "`patient: {passive: ...}` (issue 12; *Patient "
                                             "torques* below)",
                                             "`patient: {spasticity: ...}` (issue 12)",
                                             "`device`",
                                             "`design` (the device's geometry, issue 14)",
                                             "`output`", "`initial` (a released start)",
                                             "`thigh` (issue 12; see *`thigh`* below)",
                                             "`control: {impedance: ...}` (session level or "
                                             "a phase's)",
                                             "`phases` (each item)" };
#define NSECTIONS (sizeof sections / sizeof sections[0])

static const kx_key table[] = {
    /* ---- top level ---- */
    { "", "session", KX_KEY_STRING, "", NB, REQ, 0, "(required)",
      "not empty, at most 128 bytes (an accented letter takes 2); used in the run "
      "directory's name", "kx_script.name", BYHAND },
    { "", "patient", KX_KEY_MAPPING, "", NB, 0, 0, "see below", "the patient's keys",
      "kx_script.patient", BYHAND },
    { "", "device", KX_KEY_MAPPING, "", NB, 0, 0, "the model's limits",
      "the device limits, tightened only", "kx_script.limits", BYHAND },
    { "", "gait", KX_KEY_STRING, "", NB, 0, 0, "`cgm23`",
      "a built-in name or a CSV file (below)", "kx_script.gait", BYHAND },
    { "", "steady", KX_KEY_BOOL, "", NB, 0, 0, "false",
      "`true`: start and end on the periodic cycle (the paper's case), see below",
      "kx_script.steady", BYHAND },
    { "", "design", KX_KEY_MAPPING, "", NB, 0, 0, "the shipped design",
      "the actuator base O and the link lengths at the reference height, see *Design* below",
      "kx_script.design", BYHAND },
    { "", "output", KX_KEY_MAPPING, "", NB, 0, 0, "see below", "video and log settings",
      "kx_script.output", BYHAND },
    { "", "phases", KX_KEY_LIST, "", NB, REQ, 0, "(required)", "1 to 10,000 phases",
      "kx_script.phases", BYHAND },
    { "", "thigh", KX_KEY_MAPPING, "", NB, 0, 0, "fixed, vertical",
      "`{motion: fixed | curve, hip_deg}` (issue 12), see below", "kx_script.ptq.thigh", BYHAND },
    { "", "control", KX_KEY_STRING, "", NB, 0, 0, "`position`",
      "`position` (the servo follows the command), `free` (no actuator force), "
      "`transparent` (only the device's own dynamics compensated), `impedance` or "
      "`{impedance: {...}}` (a guidance force about the command); a stop in the last three "
      "brakes the drive to a position hold; the phases' default; see *Control* below",
      "kx_script.ctl", BYHAND },
    { "", "initial", KX_KEY_MAPPING, "", NB, 0, 0, "the command's start",
      "the released state, only when the first phase is not in `position` control",
      "kx_script.initial_knee, initial_knee_vel", BYHAND },
    /* ---- patient ---- */
    { "patient", "height_m", KX_KEY_NUMBER, "m", KX_BOUND_HEIGHT_M, 0, 0, 0, 1.70,
      "1.70 (the model's `patient_default`)", NULL, "patient.height (m)", BYHAND },
    { "patient", "mass_kg", KX_KEY_NUMBER, "kg", KX_BOUND_MASS_KG, 0, 0, 0, 72.0,
      "72 (the model's `patient_default`)", NULL, "patient.mass (kg)", BYHAND },
    { "patient", "limb_load", KX_KEY_BOOL, "", NB, 0, 0, "false",
      "`true`: the tibia element (7) carries the patient's passive shank and foot "
      "(Winter's anthropometry: 0.061 of body mass, scaled with height)",
      "patient.limb_load", BYHAND },
    { "patient", "id", KX_KEY_STRING, "", NB, 0, 0, "none",
      "an optional **pseudonymous** key for `kneexo report --patient ID` (1–"
      KX_STR(KX_SCRIPT_PATIENT_ID_MAX) " letters, "
      "digits, `-`, `_`): never a name or anything identifying — it is written in the clear "
      "into run.json and the reports", "kx_script.patient_id", BYHAND },
    { "patient", "passive", KX_KEY_MAPPING, "", NB, PHASE, 0, "`{model: none}`",
      "`{model: riener1999 | none, scale, damping_Nm_s_rad, ankle_deg}`, see *Patient "
      "torques* below", "kx_script.ptq.spec", BYHAND },
    { "patient", "spasticity", KX_KEY_MAPPING, "", NB, PHASE, 0, "off",
      "`{gain_Nm_s_rad, threshold_deg_s, delay_s}`, see *Patient torques* below",
      "kx_script.ptq.spec", BYHAND },
    { "patient", "effort", KX_KEY_NUMBER, "", -1, 0.0, 1.0, SHOWB | PHASE, 0.0, "0",
      "the voluntary effort β; ≠ 0 needs `limb_load: true`; per phase",
      "kx_script.ptq.spec.v0[KX_PAT_EFFORT]", BYHAND },
    { "patient", "resistance_Nm", KX_KEY_NUMBER, "N·m", -1, 0.0, 50.0, SHOWB | PHASE, 0.0, "0",
      "per phase", "kx_script.ptq.spec.v0[KX_PAT_RESIST] (N m)", BYHAND },
    /* ---- patient.passive (issue 12; sessions/kx_script_patient.c) ---- */
    { "passive", "model", KX_KEY_STRING, "", NB, 0, 0, "`none`", "`riener1999` or `none`",
      "kx_script.ptq.spec.passive_model", BYHAND },
    { "passive", "scale", KX_KEY_NUMBER, "", -1, 0.0, 5.0, SHOWB | PHASE, 1.0, "1",
      "multiplies the moment (a stiff or a lax knee); per phase",
      "kx_script.ptq.spec.v0[KX_PAT_SCALE]", BYHAND },
    { "passive", "damping_Nm_s_rad", KX_KEY_NUMBER, "N·m·s/rad", -1, 0.0, 10.0, SHOWB, 0.1,
      "0.1", "adds −b·θ̇ (only with a model)", "kx_script.ptq.spec.damping", BYHAND },
    { "passive", "ankle_deg", KX_KEY_NUMBER, "deg", -1, -50.0, 50.0, SHOWB, 0.0, "0",
      "plantarflexion positive", "kx_script.ptq.spec.ankle (rad)", BYHAND },
    /* ---- patient.spasticity ---- */
    { "spasticity", "gain_Nm_s_rad", KX_KEY_NUMBER, "N·m·s/rad", -1, 0.0, 100.0, SHOWB | PHASE,
      0.0,
      "0 (off)", "per phase", "kx_script.ptq.spec.v0[KX_PAT_GAIN]", BYHAND },
    { "spasticity", "threshold_deg_s", KX_KEY_NUMBER, "deg/s", -1, 0.0, 500.0, SHOWB, 0.0, "0",
      NULL, "kx_script.ptq.spec.threshold (rad/s)", BYHAND },
    { "spasticity", "delay_s", KX_KEY_NUMBER, "s", -1, 0.0, 0.2, SHOWB, 0.04, "0.04",
      "a whole number of physics steps", "kx_script.ptq.spec.delay (s)", BYHAND },
    /* ---- device ---- */
    { "device", "max_force_N", KX_KEY_NUMBER, "N", NB, KX_KEYF_MODEL, 0, "2500 (the model's)",
      "(0, model's]", "limits.force_max (N)", BYHAND },
    { "device", "stroke_mm", KX_KEY_RANGE, "mm", NB, KX_KEYF_MODEL, 0, "[10, 100] (the model's)",
      "lo < hi, inside the model's", "limits.stroke_min, stroke_max (m)", BYHAND },
    { "device", "knee_range_deg", KX_KEY_RANGE, "deg", NB, KX_KEYF_MODEL, 0,
      "[−5, 90] (the model's)", "lo < hi, inside the model's",
      "limits.knee_min, knee_max (rad)", BYHAND },
    { "device", "max_knee_velocity_deg_s", KX_KEY_NUMBER, "deg/s", NB, KX_KEYF_MODEL, 0,
      "360 (the model's)", "(0, model's]", "limits.knee_vel_max (rad/s)", BYHAND },
    { "device", "drive", KX_KEY_STRING, "", NB, 0, 0, "`ideal`",
      "a drive of the model file's `drive:` section by name (issue 13): `ideal` (the force "
      "source, the paper's case), `ec22_ball` (the sized ball-screw drive), `ec22_small` "
      "(the undersized one), `ec22_small_fast` (its thermal capacities / 20, for the golden); "
      "see *Drives* below", "kx_script.drive (index in the model's drives)", BYHAND },
    /* ---- design (issue 14; physics/kx_design.h) ---- */
    { "design", "O_x_mm", KX_KEY_NUMBER, "mm", -1, -40.0, 60.0, SHOWB, 6.62, "6.62 (the model's)",
      "the actuator's base O, x (anterior)", "design.v[KX_DES_O_X] (m)", BYHAND },
    { "design", "O_y_mm", KX_KEY_NUMBER, "mm", -1, -320.0, -200.0, SHOWB, -257.91,
      "−257.91 (the model's)", "the actuator's base O, y (superior)", "design.v[KX_DES_O_Y] (m)",
      BYHAND },
    { "design", "AB_mm", KX_KEY_NUMBER, "mm", -1, 20.0, 60.0, SHOWB, 39.18, "39.18 (the model's)",
      "rocker 3, the actuator's arm B-A", "design.v[KX_DES_AB] (m)", BYHAND },
    { "design", "BC_mm", KX_KEY_NUMBER, "mm", -1, 40.0, 90.0, SHOWB, 63.8, "63.8 (the model's)",
      "rocker 3, the coupler's arm B-C", "design.v[KX_DES_BC] (m)", BYHAND },
    { "design", "CD_mm", KX_KEY_NUMBER, "mm", -1, 350.0, 430.0, SHOWB, 392.0, "392 (the model's)",
      "the coupler at the reference height (the patient scaling adds its femur shift)",
      "design.v[KX_DES_CD] (m)", BYHAND },
    { "design", "ED_mm", KX_KEY_NUMBER, "mm", -1, 25.0, 60.0, SHOWB, 39.18, "39.18 (the model's)",
      "rocker 5, arm E-D (DF stays 90 mm: E-D-F must stay a triangle)",
      "design.v[KX_DES_ED] (m)", BYHAND },
    { "design", "EF_mm", KX_KEY_NUMBER, "mm", -1, 55.0, 80.0, SHOWB, 60.0, "60 (the model's)",
      "rocker 5, arm E-F", "design.v[KX_DES_EF] (m)", BYHAND },
    { "design", "GH_mm", KX_KEY_NUMBER, "mm", -1, 15.0, 45.0, SHOWB, 30.0, "30 (the model's)",
      "the tibia's arm H-G", "design.v[KX_DES_GH] (m)", BYHAND },
    /* ---- output ---- */
    { "output", "video", KX_KEY_BOOL, "", NB, 0, 0, "false",
      "`true`: render `video.mp4` into the run directory", "output.video", BYHAND },
    { "output", "fps", KX_KEY_INT, "1/s", KX_BOUND_FPS, 0, 0, 0, 30, "30", NULL, "output.fps",
      BYHAND },
    { "output", "size", KX_KEY_SIZE, "px", KX_BOUND_SIZE_PX, 0, 0, 0, 0,
      "`" KX_STR(KX_OUTPUT_WIDTH_DEFAULT) "x" KX_STR(KX_OUTPUT_HEIGHT_DEFAULT) "`",
      "W and H integers, both even (H.264)", "output.width, height", BYHAND },
    { "output", "camera", KX_KEY_STRING, "", NB, 0, 0, "`" KX_OUTPUT_CAMERA_DEFAULT "`",
      KX_CAM_NAMES_MD, "output.camera", BYHAND },
    { "output", "log_rate_hz", KX_KEY_NUMBER, "Hz", KX_BOUND_LOG_RATE_HZ, 0, 0, 0, 200,
      "200", "rows per second in `samples.csv`; must divide the physics rate "
      "(400 Hz at the default 2.5 ms step: 400, 200, 100, 80, 50, …)", "output.log_rate_hz",
      BYHAND },
    /* ---- initial ---- */
    { "initial", "knee_deg", KX_KEY_NUMBER, "deg", -1, -180.0, 180.0, REQ, 0, "—",
      "inside the device's `knee_range_deg`", "kx_script.initial_knee (rad)", BYHAND },
    { "initial", "knee_vel_deg_s", KX_KEY_NUMBER, "deg/s", -1, -3600.0, 3600.0, 0, 0.0, "0",
      "at most the device's `max_knee_velocity_deg_s`", "kx_script.initial_knee_vel (rad/s)",
      BYHAND },
    /* ---- thigh (issue 12) ---- */
    { "thigh", "motion", KX_KEY_STRING, "", NB, 0, 0, "`fixed`",
      "`fixed` or `curve` (the gait's hip column)", "kx_script.ptq.thigh.curve", BYHAND },
    { "thigh", "hip_deg", KX_KEY_NUMBER, "deg", -1, -30.0, 120.0, SHOWB, 0.0, "0",
      "`fixed` only: the thigh's hip flexion ψ, 0 vertical (the paper), 90 seated",
      "kx_script.ptq.thigh.hip (rad)", BYHAND },
    /* ---- impedance ---- */
    { "impedance", "guidance", KX_KEY_NUMBER, "", KX_BOUND_GUIDANCE, 0, 0, 0, 1.0,
      "1 (the previous impedance's)", "K = guidance × stiffness, D = guidance × damping; "
      "ramped over a phase's ramp; live: `guidance G`", "kx_ctl.guidance", BYHAND },
    { "impedance", "stiffness_Nm_rad", KX_KEY_NUMBER, "N·m/rad", KX_BOUND_STIFFNESS, 0, 0, 0,
      KX_CTL_STIFFNESS_DEFAULT, "300 (the previous impedance's)",
      "the knee stiffness at guidance 1; the maximum is stable at the 2.5 ms step",
      "kx_ctl.stiffness", BYHAND },
    { "impedance", "damping_Nm_s_rad", KX_KEY_NUMBER, "N·m·s/rad", KX_BOUND_DAMPING, 0, 0, 0,
      KX_CTL_DAMPING_DEFAULT, "1.5 (the previous impedance's)", "the knee damping at guidance 1; the maximum is stable at the 2.5 ms step",
      "kx_ctl.damping", BYHAND },
    /* ---- phases ---- */
    { "phases", "name", KX_KEY_STRING, "", NB, 0, 0, "`phase N` (N from 1)",
      "not empty, at most 128 bytes", "phases[i].name", BYHAND },
    { "phases", "cycles", KX_KEY_NUMBER, "", KX_BOUND_CYCLES, 0, 0, REQ, 0, "—",
      "**exactly one** of `cycles`, `duration_s`",
      "phases[i].cycles; duration = cycles × cycle_s", BYHAND },
    { "phases", "duration_s", KX_KEY_NUMBER, "s", KX_BOUND_DURATION_S, 0, 0, REQ, 0, "—",
      NULL, "phases[i].duration (s)", BYHAND },
    { "phases", "cycle_s", KX_KEY_NUMBER, "s", KX_BOUND_CYCLE_S, 0, 0, REQ, 0, "—",
      "the stride time; **exactly one** of `cycle_s`, `speed_kmh` (a phase in control `free` "
      "may give neither: it then keeps the previous phase's speed, the first phase 2.0 s; its "
      "length is then `duration_s`)",
      "phases[i].cycle_s (s)", BYHAND },
    { "phases", "speed_kmh", KX_KEY_NUMBER, "km/h", KX_BOUND_SPEED_KMH, 0, 0, REQ, 0, "—",
      "mapped to a stride time (below)", "phases[i].speed_kmh, cycle_s", BYHAND },
    { "phases", "knee_deg", KX_KEY_KNEE, "deg", NB, 0, 0, "`normative`",
      "lo < hi, both inside the device's `knee_range_deg`", "phases[i].knee_lo, knee_hi (rad)",
      BYHAND },
    { "phases", "ramp_s", KX_KEY_NUMBER, "s", KX_BOUND_RAMP_S, 0, 0, 0, 2.0,
      "2 (shortened to fit the phase)",
      "at most the walking time (half of it when the phase also ramps down); 0 only where "
      "nothing changes; 0.25 s is the safety stop's deceleration", "phases[i].ramp_s (s)", BYHAND },
    { "phases", "rest_s", KX_KEY_NUMBER, "s", KX_BOUND_REST_S, 0, 0, 0, 0.0, "0", NULL,
      "phases[i].rest_s (s)", BYHAND },
    { "phases", "patient", KX_KEY_MAPPING, "", NB, 0, 0, "—",
      "`{passive: {scale}, spasticity: {gain_Nm_s_rad}, effort, resistance_Nm}` from this "
      "phase on, ramped (issue 12)", "kx_script.ptq.steps", BYHAND },
    { "phases", "control", KX_KEY_STRING, "", NB, 0, 0, "the previous phase's",
      "as the top level's, from this phase on; the gains ramp over the phase's ramp; into "
      "`position` the command starts from the measured knee (issue 13)", "phases[i].ctl", BYHAND },
};
#define NKEYS (sizeof table / sizeof table[0])

const kx_key *kx_keys_table(size_t *n)
{
    if (n)
        *n = NKEYS;
    return table;
}

const kx_key *kx_keys_find(const char *section, const char *name)
{
    return kx_keytab_find(table, NKEYS, section, name);
}

/* The keys of a section (per_phase: only the rows flagged PHASE) as a
** NULL-terminated list, built on first use: (NKEYS + 1) slots each. */
static const char *const *allowed(const char *section, int per_phase)
{
    static const char *lists[2][NSECTIONS][NKEYS + 1];
    static int built[2][NSECTIONS];
    static const char *const none[] = { NULL };
    size_t s;
    for (s = 0; s < NSECTIONS && strcmp(sections[s], section); s++)
        ;
    if (s == NSECTIONS)
        return none;
    if (!built[per_phase][s]) {
        kx_keytab_allowed_flagged(table, NKEYS, section, per_phase ? KX_KEYF_PER_PHASE : 0,
                                  lists[per_phase][s], NKEYS + 1);
        built[per_phase][s] = 1;
    }
    return lists[per_phase][s];
}

const char *const *kx_keys_allowed(const char *section) { return allowed(section, 0); }

const char *const *kx_keys_allowed_phase(const char *section) { return allowed(section, 1); }

void kx_keys_bounds(const kx_key *k, double *lo, double *hi, int *yaml_bounds)
{
    kx_keytab_bounds(k, lo, hi, yaml_bounds);
}

/* A row the parser asks for must be in the table (else its bounds would
** silently be (-inf, inf)). */
static const kx_key *row(const char *section, const char *name, int type, char *err,
                         size_t errsz)
{
    const kx_key *k = kx_keys_find(section, name);
    if (!k || k->type != type)
        snprintf(err, errsz, "internal: no %s row %s%s%s in the key table (sessions/kx_keys.c)",
                 type == KX_KEY_NUMBER ? "number" : type == KX_KEY_INT ? "integer" : "bool",
                 section, *section ? "." : "", name);
    return k && k->type == type ? k : NULL;
}

int kx_keys_number(const kx_yaml_node *node, const char *section, const char *name,
                   double *out, char *err, size_t errsz)
{
    const kx_key *k = row(section, name, KX_KEY_NUMBER, err, errsz);
    if (!k) return -1;
    double lo, hi;
    int fl;
    kx_keytab_bounds(k, &lo, &hi, &fl);
    return kx_yaml_number_b(node, NULL, lo, hi, fl, out, err, errsz);
}


int kx_keys_get_int(const kx_yaml_node *map, const char *section, const char *name, long *out,
                    char *err, size_t errsz)
{
    const kx_key *k = row(section, name, KX_KEY_INT, err, errsz);
    if (!k) return -1;
    double lo, hi;
    int fl;
    kx_keytab_bounds(k, &lo, &hi, &fl);
    return kx_yaml_get_int(map, name, (long)lo, (long)hi, !(k->flags & KX_KEYF_REQUIRED),
                           (long)k->def, out, err, errsz);
}

int kx_keys_get_bool(const kx_yaml_node *map, const char *section, const char *name,
                     int have_default, int def, int *out, char *err, size_t errsz)
{
    const kx_key *k = row(section, name, KX_KEY_BOOL, err, errsz);
    if (!k) return -1;
    if (!have_default) def = k->def != 0;
    return kx_yaml_get_bool(map, name, 1, def, out, err, errsz);
}

int kx_keys_get_number(const kx_yaml_node *map, const char *section, const char *name,
                       int have_default, double def, double *out, char *err, size_t errsz)
{
    const kx_key *k = row(section, name, KX_KEY_NUMBER, err, errsz);
    if (!k) return -1;
    double lo, hi;
    int fl;
    kx_keytab_bounds(k, &lo, &hi, &fl);
    if (!have_default && k && !(k->flags & KX_KEYF_REQUIRED)) {
        have_default = 1;
        def = k->def;
    }
    return kx_yaml_get_number_b(map, name, lo, hi, fl, have_default, def, out, err, errsz);
}

char *kx_keys_markdown(void)
{
    return kx_keytab_markdown(table, NKEYS, sections, section_title, NSECTIONS);
}
