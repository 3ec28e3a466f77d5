/*
** kx_model_file — the mechanism model file into a kx_model_spec (see
** kx_model_file.h and assets/kneexo-model.yaml for the layout).
**
** One table of the keys (below) says for each its type, unit, bounds,
** default and where it goes; the reader walks it, section by section, with
** kx_yaml's range-checking getters.
*/
#include "kx_model_file.h"
#include "kx_model_build.h"
#include "kx_base.h"
#include "kx_bounds.h"
#include "kx_keytab.h"

#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "kx_yaml.h"

#define MM 1e-3

/* Plausibility bounds, in the file's units. */
#define COORD_MM 2000.0        /* |point coordinate| */
#define LEN_MAX_MM 2000.0      /* lengths in (0, 2000) mm */
#define ANGLE_DEG 360.0        /* angles in (-360, 360] */


#define REQ KX_KEYF_REQUIRED
#define SHOWB KX_KEYF_SHOW_BOUNDS
#define LO KX_KEYF_LO_OPEN                          /* (lo, hi] */
#define OPEN (KX_KEYF_LO_OPEN | KX_KEYF_HI_OPEN)    /* (lo, hi) */
#define SP(f) offsetof(kx_model_spec, f)
#define EL(f) offsetof(kx_element_spec, f)
#define DR(f) offsetof(kx_drive_param, f)
/* A required number (point, range, integer) with its own bounds; fl: LO, OPEN or 0. */
#define NUM(sec, key, type, unit, lo, hi, fl, scale, off, off2, goes) \
    { sec, key, type, unit, -1, lo, hi, REQ | SHOWB | (fl), 0.0, NULL, NULL, goes, scale, \
      off, off2, NULL }
#define LEN(key, f) \
    NUM("geometry", key, KX_KEY_NUMBER, "mm", 0.0, LEN_MAX_MM, OPEN, MM, SP(geom.f), 0, \
        "geom." #f " (m)")
#define PT(key, f) \
    NUM("geometry", key, KX_KEY_POINT, "mm", -COORD_MM, COORD_MM, 0, MM, SP(geom.f), 0, \
        "geom." #f " (m)")
#define ANG(key, f) \
    NUM("geometry", key, KX_KEY_NUMBER, "deg", -ANGLE_DEG, ANGLE_DEG, LO, KX_DEG, SP(geom.f), 0, \
        "geom." #f " (rad)")
#define FAC(key, f) \
    NUM("anthropometry", key, KX_KEY_NUMBER, "", 0.0, 1.0, LO, 1.0, SP(f), 0, #f)
#define DRV(key, unit, lo, hi, fl, scale, f, goes) \
    NUM("drive", key, KX_KEY_NUMBER, unit, lo, hi, fl, scale, DR(f), 0, goes)
#define THR(key, unit, lo, hi, fl, f, goes) \
    NUM("thermal", key, KX_KEY_NUMBER, unit, lo, hi, fl, 1.0, DR(f), 0, goes)
#define SEC(sec, key, type, flags, def_text, accepted, goes) \
    { sec, key, type, "", -1, 0.0, 0.0, flags, 0.0, def_text, accepted, goes, 0.0, 0, 0, NULL }

/*
** Every key of the model file, declared once: the reader below works from
** these rows (allowed keys, bounds, the factor to SI, where the value goes)
** and `kneexo keys --model --markdown` prints them (README.md carries it).
** A section's rows are read in their order here.  Bounds are physical
** plausibility (a length in metres instead of millimetres, a negative
** length is refused with its location), not design limits: kx_model_build
** checks that the geometry assembles and that the patient fits.
*/
static const kx_key table[] = {
    /* ---- top level ---- */
    SEC("", "geometry", KX_KEY_MAPPING, REQ, NULL, "the linkage at the reference height",
        "kx_model_spec.geom"),
    SEC("", "anthropometry", KX_KEY_MAPPING, REQ, NULL, "the patient scaling",
        "kx_model_spec (factors)"),
    NUM("", "gravity_m_s2", KX_KEY_NUMBER, "m/s²", 0.0, 100.0, 0, 1.0, SP(gravity), 0,
        "gravity (m/s^2, along -y)"),
    SEC("", "limits", KX_KEY_MAPPING, REQ, NULL, "the device limits (a script tightens them)",
        "kx_model_spec.limits"),
    SEC("", "solver", KX_KEY_MAPPING, REQ, NULL, "the Bullet settings", "kx_model_spec.solver"),
    SEC("", "patient_default", KX_KEY_MAPPING, REQ, NULL, "the patient of a script that names none",
        "kx_model_spec.patient_default"),
    SEC("", "elements", KX_KEY_LIST, REQ, NULL,
        "exactly 8, in element-id order (0 thigh frame, 1..7 as in the paper's Fig. 4)",
        "kx_model_spec.element[i]"),
    NUM("", "thigh_split_y_mm", KX_KEY_NUMBER, "mm", -COORD_MM, COORD_MM, 0, MM,
        SP(thigh_split_y), 0, "thigh_split_y (m): thigh mesh vertices below it stretch"),
    SEC("", "drive", KX_KEY_NAMED, 0, "only `ideal`",
        "`NAME: {...}` per drive (issue 13): 1-31 letters, digits, `_`, `-`, not `ideal` "
        "(built in), at most 7", "kx_model_spec.drive[1..]"),
    /* ---- geometry ---- */
    PT("O_mm", O), PT("B_mm", B), PT("E_mm", E), PT("H_mm", H),
    LEN("L2_mm", L2), LEN("AB_mm", AB), LEN("BC_mm", BC),
    ANG("beta_deg", beta),
    LEN("CD_mm", CD), LEN("ED_mm", ED), LEN("EF_mm", EF),
    LEN("DF_mm", DF), LEN("GF_mm", GF), LEN("GH_mm", GH),
    ANG("delta_deg", delta),
    LEN("HI_mm", HI),
    /* ---- anthropometry ---- */
    NUM("anthropometry", "ref_height_m", KX_KEY_NUMBER, "m", 0.5, 2.5, 0, 1.0, SP(ref_height), 0,
        "ref_height (m)"),
    FAC("femur_factor", femur_factor), FAC("shank_factor", shank_factor),
    FAC("limb_mass_factor", limb_mass_factor), FAC("limb_com_factor", limb_com_factor),
    FAC("limb_gyration_factor", limb_gyr_factor),
    /* ---- limits ---- */
    NUM("limits", "knee_deg", KX_KEY_RANGE, "deg", -90.0, 180.0, 0, KX_DEG, SP(limits.knee_min),
        SP(limits.knee_max), "limits.knee_min, knee_max (rad)"),
    NUM("limits", "stroke_mm", KX_KEY_RANGE, "mm", 0.0, 1000.0, 0, MM, SP(limits.stroke_min),
        SP(limits.stroke_max), "limits.stroke_min, stroke_max (m)"),
    NUM("limits", "force_max_N", KX_KEY_NUMBER, "N", 0.0, 1e6, LO, 1.0, SP(limits.force_max), 0,
        "limits.force_max (N)"),
    NUM("limits", "knee_velocity_max_deg_s", KX_KEY_NUMBER, "deg/s", 0.0, 36000.0, LO, KX_DEG,
        SP(limits.knee_vel_max), 0, "limits.knee_vel_max (rad/s)"),
    /* ---- solver ---- */
    NUM("solver", "dt_s", KX_KEY_NUMBER, "s", 1e-5, 0.01, 0, 1.0, SP(solver.dt), 0,
        "solver.dt (s)"),
    { "solver", "solver", KX_KEY_CHOICE, "", -1, 0.0, 0.0, REQ, 0.0, NULL,
      NULL, "solver.solver", 0.0, SP(solver.solver), 0, kx_solver_name },
    { "solver", "layout", KX_KEY_CHOICE, "", -1, 0.0, 0.0, REQ, 0.0, NULL,
      "`chains`: one multibody per open chain", "solver.layout", 0.0,
      SP(solver.layout), 0, kx_layout_name },
    NUM("solver", "iterations", KX_KEY_INT, "", 1, 100000, 0, 1.0, SP(solver.iterations), 0,
        "solver.iterations"),
    NUM("solver", "cfm", KX_KEY_NUMBER, "", 0.0, 1.0, 0, 1.0, SP(solver.cfm), 0, "solver.cfm"),
    NUM("solver", "erp", KX_KEY_NUMBER, "", 0.0, 1.0, 0, 1.0, SP(solver.erp), 0, "solver.erp"),
    NUM("solver", "preroll_steps", KX_KEY_INT, "", 0, 100000, 0, 1.0,
        SP(solver.preroll_steps), 0, "solver.preroll_steps"),
    /* ---- patient_default (the patient bounds of physics/kx_bounds, the
    ** builder's and the scripts') ---- */
    { "patient_default", "height_m", KX_KEY_NUMBER, "m", KX_BOUND_HEIGHT_M, 0.0, 0.0, REQ, 0.0,
      NULL, NULL, "patient_default.height (m)", 1.0, SP(patient_default.height), 0, NULL },
    { "patient_default", "mass_kg", KX_KEY_NUMBER, "kg", KX_BOUND_MASS_KG, 0.0, 0.0, REQ, 0.0,
      NULL, NULL, "patient_default.mass (kg)", 1.0, SP(patient_default.mass), 0, NULL },
    { "patient_default", "limb_load", KX_KEY_BOOL, "", -1, 0.0, 0.0, REQ, 0.0, NULL,
      "`true`: element 7 carries the shank and foot", "patient_default.limb_load", 0.0,
      SP(patient_default.limb_load), 0, NULL },
    /* ---- elements (each item) ---- */
    { "elements", "name", KX_KEY_STRING, "", -1, 0.0, 0.0, REQ, 0.0, NULL,
      "the element's name, a check (`thigh_frame`, `cylinder`, `rod`, `rocker3`, `coupler`, "
      "`rocker5`, `link6`, `tibia`)", "(checked, not stored)", 0.0, 0, 0, NULL },
    { "elements", "mesh", KX_KEY_FILE, "", -1, 0.0, 0.0, REQ, 0.0, NULL,
      "a file under assets/meshes: letters, digits, `_`, `-`, `.`, not starting with `.`",
      "element[i].mesh", 0.0, EL(mesh), sizeof ((kx_element_spec *)0)->mesh, NULL },
    NUM("elements", "density_kg_m3", KX_KEY_NUMBER, "kg/m³", 100.0, 20000.0, 0, 1.0,
        EL(density), 0, "element[i].density (kg/m^3)"),
    { "elements", "mass_override_kg", KX_KEY_NUMBER, "kg", -1, 0.0, 100.0, SHOWB | LO, 0.0,
      "none (density × mesh volume)", "replaces density × mesh volume",
      "element[i].mass_override (kg)", 1.0, EL(mass_override), 0, NULL },
    /* ---- drive (each NAME: {...}; issue 13, physics/kx_drive.h) ---- */
    DRV("torque_constant_mNm_A", "mN·m/A", 0.0, 10000.0, OPEN, 1e-3, kt, "kt (N m/A)"),
    DRV("resistance_25C_ohm", "Ω", 0.0, 1000.0, OPEN, 1.0, r25, "r25 (ohm)"),
    DRV("rotor_inertia_gcm2", "g·cm²", 0.0, 1e6, OPEN, 1e-7, rotor_j, "rotor_j (kg m^2)"),
    DRV("supply_V", "V", 0.0, 1000.0, OPEN, 1.0, v_supply, "v_supply (V)"),
    DRV("peak_current_A", "A", 0.0, 1000.0, OPEN, 1.0, i_peak, "i_peak (A)"),
    DRV("continuous_current_A", "A", 0.0, 1000.0, OPEN, 1.0, i_cont,
        "i_cont (A), at most the peak"),
    DRV("peak_time_s", "s", 0.0, 3600.0, OPEN, 1.0, t_peak, "t_peak (s), I²t at the peak"),
    DRV("gear_ratio", "", 1.0, 1000.0, 0, 1.0, ratio, "ratio"),
    DRV("gear_efficiency", "", 0.0, 1.0, LO, 1.0, eta_gear, "eta_gear"),
    DRV("lead_mm", "mm", 0.0, 100.0, OPEN, 1e-3, lead, "lead (m/rev)"),
    DRV("screw_efficiency", "", 0.0, 1.0, LO, 1.0, eta_screw, "eta_screw"),
    DRV("screw_efficiency_back", "", -1.0, 1.0, 0, 1.0, eta_screw_back,
        "eta_screw_back, at most the driving (<= 0: self-locking)"),
    DRV("viscous_friction_N_s_m", "N·s/m", 0.0, 1e6, 0, 1.0, visc, "visc (N s/m)"),
    DRV("coulomb_friction_N", "N", 0.0, 1e5, 0, 1.0, coulomb, "coulomb (N)"),
    SEC("drive", "thermal", KX_KEY_MAPPING, REQ, NULL, "the two-node thermal model",
        "kx_drive_param"),
    /* ---- thermal (of a drive) ---- */
    THR("winding_housing_K_W", "K/W", 0.0, 1000.0, OPEN, r_wh, "r_wh (K/W)"),
    THR("housing_ambient_K_W", "K/W", 0.0, 1000.0, OPEN, r_ha, "r_ha (K/W)"),
    THR("winding_capacity_J_K", "J/K", 0.0, 1e6, OPEN, c_w, "c_w (J/K)"),
    THR("housing_capacity_J_K", "J/K", 0.0, 1e7, OPEN, c_h, "c_h (J/K)"),
    THR("ambient_C", "°C", -40.0, 60.0, 0, t_amb, "t_amb (C)"),
    THR("winding_max_C", "°C", 0.0, 300.0, 0, t_w_max, "t_w_max (C), above the ambient"),
};
#define NKEYS (sizeof table / sizeof table[0])

/* Sections in the order they are documented. */
static const char *const sections[] = { "", "geometry", "anthropometry", "limits", "solver",
                                        "patient_default", "elements", "drive", "thermal" };
static const char *const section_title[] = {
    "Top level (assets/kneexo-model.yaml)",
    "`geometry` (at the reference height; points [x, y] in the thigh frame)",
    "`anthropometry` (patient scaling, Winter's table)",
    "`limits`",
    "`solver` (Bullet)",
    "`patient_default`",
    "`elements` (each item)",
    "`drive` (each `NAME: {...}`; optional)",
    "`thermal` (of each drive)",
};
#define NSECTIONS (sizeof sections / sizeof sections[0])

const kx_key *kx_model_file_keys(size_t *n)
{
    if (n)
        *n = NKEYS;
    return table;
}

char *kx_model_file_keys_markdown(void)
{
    return kx_keytab_markdown(table, NKEYS, sections, section_title, NSECTIONS);
}

/* A string value that must be one of names[]; returns its index in *out. */
static int choice(const kx_yaml_node *map, const char *key, const char *const names[],
                  int *out, char *err, size_t errsz)
{
    char buf[32];
    int i;
    if (kx_yaml_get_string(map, key, sizeof buf - 1, NULL, buf, sizeof buf, err, errsz))
        return KX_BAD_INPUT;
    for (i = 0; names[i]; i++)
        if (strcmp(buf, names[i]) == 0) {
            *out = i;
            return 0;
        }
    {
        char list[128] = "";
        size_t pos = 0;
        for (i = 0; names[i] && pos < sizeof list; i++) {
            int n = snprintf(list + pos, sizeof list - pos, "%s%s", i ? ", " : "", names[i]);
            if (n < 0)
                break;
            pos += (size_t)n;
        }
        return kx_yaml_error(kx_yaml_map_find(map, key), err, errsz,
                             "expected one of %s, got '%s'", list, buf);
    }
}

/* A bare file name: letters, digits, '_', '-', '.', not starting with '.'. */
static int plain_file_name(const char *s)
{
    return s[0] && s[0] != '.' && kx_chars_ok(s, "_-.");
}

/* A drive name: 1-31 letters, digits, '_', '-' (a script names it). */
static int drive_name_ok(const char *s)
{
    return s[0] && kx_chars_ok(s, "_-");
}

/* Where a section is read: the struct its rows fill, the spec (for the
** list and the drives), and the element being read (its expected name). */
typedef struct {
    kx_model_spec *spec;
    size_t index;
    const char *name;          /* elements[index]'s expected name, or NULL */
} reader;

static int read_section(const kx_yaml_node *map, const char *section, void *base,
                        reader *rd, char *err, size_t errsz);
static int read_elements(const kx_yaml_node *root, reader *rd, char *err, size_t errsz);
static int read_drives(const kx_yaml_node *root, reader *rd, char *err, size_t errsz);

/* map[k->name] by the row: checked against its bounds, in SI, into base. */
static int read_key(const kx_yaml_node *map, const kx_key *k, void *base, reader *rd,
                    char *err, size_t errsz)
{
    char *at = (char *)base + k->off;
    double lo, hi, v[2];
    int fl;
    long n;
    kx_keytab_bounds(k, &lo, &hi, &fl);
    switch (k->type) {
    case KX_KEY_NUMBER:
        if (kx_yaml_get_number_b(map, k->name, lo, hi, fl, !(k->flags & KX_KEYF_REQUIRED),
                                 k->def, v, err, errsz))
            return KX_BAD_INPUT;
        *(double *)at = v[0] * k->scale;
        return 0;
    case KX_KEY_INT:
        if (kx_yaml_get_int(map, k->name, (long)lo, (long)hi, 0, 0, &n, err, errsz))
            return KX_BAD_INPUT;
        *(int *)at = (int)n;
        return 0;
    case KX_KEY_BOOL:
        return kx_yaml_get_bool(map, k->name, 0, 0, (int *)at, err, errsz);
    case KX_KEY_POINT:
        if (kx_yaml_get_vector(map, k->name, 2, lo, hi, v, err, errsz))
            return KX_BAD_INPUT;
        ((double *)at)[0] = v[0] * k->scale;
        ((double *)at)[1] = v[1] * k->scale;
        return 0;
    case KX_KEY_RANGE:
        if (kx_yaml_get_range(map, k->name, lo, hi, &v[0], &v[1], err, errsz))
            return KX_BAD_INPUT;
        *(double *)at = v[0] * k->scale;
        *(double *)((char *)base + k->off2) = v[1] * k->scale;
        return 0;
    case KX_KEY_CHOICE:
        return choice(map, k->name, k->choices, (int *)at, err, errsz);
    case KX_KEY_FILE:
        if (kx_yaml_get_string(map, k->name, k->off2 - 1, NULL, at, k->off2, err, errsz))
            return KX_BAD_INPUT;
        if (!plain_file_name(at))
            return kx_yaml_error(kx_yaml_map_find(map, k->name), err, errsz,
                                 "expected a file name under assets/meshes (letters, "
                                 "digits, '_', '-', '.'), got '%s'", at);
        return 0;
    case KX_KEY_STRING: {      /* a check: the element's name */
        char name[64];
        if (kx_yaml_get_string(map, k->name, sizeof name - 1, NULL, name, sizeof name,
                               err, errsz))
            return KX_BAD_INPUT;
        if (rd->name && strcmp(name, rd->name) != 0)
            return kx_yaml_error(kx_yaml_map_find(map, k->name), err, errsz,
                                 "element %zu is '%s', got '%s' (elements are in id order)",
                                 rd->index, rd->name, name);
        return 0;
    }
    case KX_KEY_MAPPING: {
        const kx_yaml_node *m;
        if (kx_yaml_get_mapping(map, k->name, &m, err, errsz))
            return KX_BAD_INPUT;
        return read_section(m, k->name, base, rd, err, errsz);
    }
    case KX_KEY_LIST:
        return read_elements(map, rd, err, errsz);
    case KX_KEY_NAMED:
        return read_drives(map, rd, err, errsz);
    }
    return kx_fail_as(KX_INTERNAL, err, errsz, "%s: no reader for key type %d", k->name,
                      k->type);
}

/* The keys of a mapping: unknown ones refused, then each row in order. */
static int read_section(const kx_yaml_node *map, const char *section, void *base,
                        reader *rd, char *err, size_t errsz)
{
    const char *allowed[NKEYS + 1];
    if (kx_yaml_map_check_keys(map, kx_keytab_allowed(table, NKEYS, section, allowed,
                                                      NKEYS + 1), NULL, err, errsz))
        return KX_BAD_INPUT;
    for (size_t i = 0; i < NKEYS; i++) {
        int rc = strcmp(table[i].section, section) ? KX_OK
                 : read_key(map, &table[i], base, rd, err, errsz);
        if (rc != KX_OK) return rc;   /* bad input, or KX_INTERNAL from read_key */
    }
    return 0;
}

static int read_elements(const kx_yaml_node *root, reader *rd, char *err, size_t errsz)
{
    const kx_yaml_node *seq;
    if (kx_yaml_get_sequence(root, "elements", KX_NBODY, KX_NBODY, &seq, err, errsz))
        return KX_BAD_INPUT;
    for (size_t i = 0; i < KX_NBODY; i++) {
        reader er = { rd->spec, i, kx_body_name[i] };
        int rc = read_section(kx_yaml_seq_item(seq, i), "elements", &rd->spec->element[i],
                              &er, err, errsz);
        if (rc != KX_OK) return rc;
    }
    return 0;
}

/* The optional `drive:` section: NAME: {motor, gearhead, screw, friction,
** thermal}; drive[0] stays the built-in `ideal`. */
static int read_drives(const kx_yaml_node *root, reader *rd, char *err, size_t errsz)
{
    kx_model_spec *s = rd->spec;
    const kx_yaml_node *m = kx_yaml_map_find(root, "drive");
    size_t i;
    kx_drive_ideal(&s->drive[0]);
    s->ndrive = 1;
    if (!m) return 0;
    if (kx_yaml_expect_mapping(m, "drive", err, errsz)) return KX_BAD_INPUT;
    if (m->n > KX_MAX_DRIVES - 1)
        return kx_yaml_error(m, err, errsz, "at most %d drives, got %zu", KX_MAX_DRIVES - 1,
                             m->n);
    for (i = 0; i < m->n; i++) {
        const kx_yaml_node *k = kx_yaml_map_key(m, i), *d = kx_yaml_map_value(m, i);
        kx_drive_param *p = &s->drive[s->ndrive];
        char name[64];
        int j;
        memset(p, 0, sizeof *p);
        if (kx_yaml_string(k, "drive name", KX_DRIVE_NAME - 1, name, sizeof name, err, errsz))
            return KX_BAD_INPUT;
        if (!drive_name_ok(name) || !strcmp(name, "ideal"))
            return kx_yaml_error(k, err, errsz, "a drive name is 1-31 letters, digits, '_', "
                                 "'-' and not 'ideal' (built in), got '%s'", name);
        for (j = 0; j < s->ndrive; j++)
            if (!strcmp(s->drive[j].name, name))
                return kx_yaml_error(k, err, errsz, "drive '%s' given twice", name);
        memcpy(p->name, name, strlen(name) + 1);   /* < KX_DRIVE_NAME: checked above */
        int rc = read_section(d, "drive", p, rd, err, errsz);
        if (rc != KX_OK) return rc;
        /* what one key cannot say alone */
        const kx_yaml_node *th = kx_yaml_map_find(d, "thermal");
        if (p->i_cont > p->i_peak)
            return kx_yaml_error(kx_yaml_map_find(d, "continuous_current_A"), err, errsz,
                                 "the continuous current %g A exceeds the peak %g A",
                                 p->i_cont, p->i_peak);
        if (p->t_w_max <= p->t_amb)
            return kx_yaml_error(kx_yaml_map_find(th, "winding_max_C"), err, errsz,
                                 "the winding limit %g C is not above the ambient %g C",
                                 p->t_w_max, p->t_amb);
        if (p->eta_screw_back > p->eta_screw)
            return kx_yaml_error(kx_yaml_map_find(d, "screw_efficiency_back"), err, errsz,
                                 "the back-driven efficiency %g exceeds the driving %g",
                                 p->eta_screw_back, p->eta_screw);
        s->ndrive++;
    }
    return 0;
}

int kx_model_file_load(const char *path, kx_model_spec *out, char *err, size_t errsz)
{
    kx_yaml_doc doc;
    const kx_yaml_node *root;
    kx_model_spec s;
    memset(&s, 0, sizeof s);
    int rc = kx_yaml_load_file(path, &doc, err, errsz);
    if (rc != KX_OK)
        return rc;                  /* KX_IO when reading failed */
    reader rd = { &s, 0, NULL };
    rc = kx_yaml_doc_mapping(&doc, &root, err, errsz) ? KX_BAD_INPUT
         : read_section(root, "", &s, &rd, err, errsz);
    if (rc != KX_OK)
        goto done;
    *out = s;
    rc = KX_OK;
done:
    kx_yaml_free(&doc);
    return rc;
}
