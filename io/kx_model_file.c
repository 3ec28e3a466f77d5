/*
** kx_model_file — the mechanism model file into a kx_model_spec (see
** kx_model_file.h and assets/kneexo-model.yaml for the layout).
**
** Every number goes through kx_yaml's range-checking getters; the ranges
** below are physical plausibility bounds (a typo such as a length in metres
** instead of millimetres, or a negative length, is refused with its
** location), not design limits: kx_model_build checks that the geometry
** assembles and that the patient fits.
*/
#include "kx_model_file.h"
#include "kx_bounds.h"

#include <stdio.h>
#include <string.h>

#include "kx_yaml.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define MM 1e-3

/* Plausibility bounds, in the file's units. */
#define COORD_MM 2000.0        /* |point coordinate| */
#define LEN_MAX_MM 2000.0      /* lengths in (0, 2000) mm */
#define ANGLE_DEG 360.0        /* angles in (-360, 360] */

static const char *const top_keys[] = {
    "geometry", "anthropometry", "gravity_m_s2", "limits", "solver",
    "patient_default", "elements", "thigh_split_y_mm", "drive", NULL
};
static const char *const drive_keys[] = {
    "torque_constant_mNm_A", "resistance_25C_ohm", "rotor_inertia_gcm2", "supply_V",
    "peak_current_A", "continuous_current_A", "peak_time_s", "gear_ratio",
    "gear_efficiency", "lead_mm", "screw_efficiency", "screw_efficiency_back",
    "viscous_friction_N_s_m", "coulomb_friction_N", "thermal", NULL
};
static const char *const thermal_keys[] = {
    "winding_housing_K_W", "housing_ambient_K_W", "winding_capacity_J_K",
    "housing_capacity_J_K", "ambient_C", "winding_max_C", NULL
};
static const char *const geometry_keys[] = {
    "O_mm", "B_mm", "E_mm", "H_mm", "L2_mm", "AB_mm", "BC_mm", "beta_deg",
    "CD_mm", "ED_mm", "EF_mm", "DF_mm", "GF_mm", "GH_mm", "delta_deg", "HI_mm", NULL
};
static const char *const anthro_keys[] = {
    "ref_height_m", "femur_factor", "shank_factor", "limb_mass_factor",
    "limb_com_factor", "limb_gyration_factor", NULL
};
static const char *const limits_keys[] = {
    "knee_deg", "stroke_mm", "force_max_N", "knee_velocity_max_deg_s", NULL
};
static const char *const solver_keys[] = {
    "dt_s", "solver", "layout", "iterations", "cfm", "erp", "preroll_steps", NULL
};
static const char *const patient_keys[] = { "height_m", "mass_kg", "limb_load", NULL };
static const char *const element_keys[] = {
    "name", "mesh", "density_kg_m3", "mass_override_kg", NULL
};

static int point_mm(const kx_yaml_node *map, const char *key, double out[2],
                    char *err, size_t errsz)
{
    double v[2];
    if (kx_yaml_get_vector(map, key, 2, -COORD_MM, COORD_MM, v, err, errsz))
        return -1;
    out[0] = v[0] * MM;
    out[1] = v[1] * MM;
    return 0;
}

static int length_mm(const kx_yaml_node *map, const char *key, double *out,
                     char *err, size_t errsz)
{
    double v;
    if (kx_yaml_get_number_b(map, key, 0.0, LEN_MAX_MM, KX_YAML_OPEN, 0, 0.0, &v,
                             err, errsz))
        return -1;
    *out = v * MM;
    return 0;
}

static int angle_deg(const kx_yaml_node *map, const char *key, double *out,
                     char *err, size_t errsz)
{
    double v;
    if (kx_yaml_get_number_b(map, key, -ANGLE_DEG, ANGLE_DEG, KX_YAML_LO_OPEN, 0, 0.0, &v,
                             err, errsz))
        return -1;
    *out = v * DEG;
    return 0;
}

/* A factor in (0, 1]. */
static int factor(const kx_yaml_node *map, const char *key, double *out,
                  char *err, size_t errsz)
{
    return kx_yaml_get_number_b(map, key, 0.0, 1.0, KX_YAML_LO_OPEN, 0, 0.0, out,
                                err, errsz);
}

static int read_geometry(const kx_yaml_node *root, kx_geometry *g, char *err, size_t errsz)
{
    const kx_yaml_node *m;
    if (kx_yaml_get_mapping(root, "geometry", &m, err, errsz) ||
        kx_yaml_map_check_keys(m, geometry_keys, NULL, err, errsz))
        return -1;
    if (point_mm(m, "O_mm", g->O, err, errsz) || point_mm(m, "B_mm", g->B, err, errsz) ||
        point_mm(m, "E_mm", g->E, err, errsz) || point_mm(m, "H_mm", g->H, err, errsz) ||
        length_mm(m, "L2_mm", &g->L2, err, errsz) ||
        length_mm(m, "AB_mm", &g->AB, err, errsz) ||
        length_mm(m, "BC_mm", &g->BC, err, errsz) ||
        angle_deg(m, "beta_deg", &g->beta, err, errsz) ||
        length_mm(m, "CD_mm", &g->CD, err, errsz) ||
        length_mm(m, "ED_mm", &g->ED, err, errsz) ||
        length_mm(m, "EF_mm", &g->EF, err, errsz) ||
        length_mm(m, "DF_mm", &g->DF, err, errsz) ||
        length_mm(m, "GF_mm", &g->GF, err, errsz) ||
        length_mm(m, "GH_mm", &g->GH, err, errsz) ||
        angle_deg(m, "delta_deg", &g->delta, err, errsz) ||
        length_mm(m, "HI_mm", &g->HI, err, errsz))
        return -1;
    return 0;
}

static int read_anthropometry(const kx_yaml_node *root, kx_model_spec *s,
                              char *err, size_t errsz)
{
    const kx_yaml_node *m;
    if (kx_yaml_get_mapping(root, "anthropometry", &m, err, errsz) ||
        kx_yaml_map_check_keys(m, anthro_keys, NULL, err, errsz))
        return -1;
    if (kx_yaml_get_number(m, "ref_height_m", 0.5, 2.5, 0, 0.0, &s->ref_height, err, errsz) ||
        factor(m, "femur_factor", &s->femur_factor, err, errsz) ||
        factor(m, "shank_factor", &s->shank_factor, err, errsz) ||
        factor(m, "limb_mass_factor", &s->limb_mass_factor, err, errsz) ||
        factor(m, "limb_com_factor", &s->limb_com_factor, err, errsz) ||
        factor(m, "limb_gyration_factor", &s->limb_gyr_factor, err, errsz))
        return -1;
    return 0;
}

static int read_limits(const kx_yaml_node *root, kx_limits *l, char *err, size_t errsz)
{
    const kx_yaml_node *m;
    double a, b, v;
    if (kx_yaml_get_mapping(root, "limits", &m, err, errsz) ||
        kx_yaml_map_check_keys(m, limits_keys, NULL, err, errsz))
        return -1;
    if (kx_yaml_get_range(m, "knee_deg", -90.0, 180.0, &a, &b, err, errsz))
        return -1;
    l->knee_min = a * DEG;
    l->knee_max = b * DEG;
    if (kx_yaml_get_range(m, "stroke_mm", 0.0, 1000.0, &a, &b, err, errsz))
        return -1;
    l->stroke_min = a * MM;
    l->stroke_max = b * MM;
    if (kx_yaml_get_number_b(m, "force_max_N", 0.0, 1e6, KX_YAML_LO_OPEN, 0, 0.0,
                             &l->force_max, err, errsz))
        return -1;
    if (kx_yaml_get_number_b(m, "knee_velocity_max_deg_s", 0.0, 36000.0, KX_YAML_LO_OPEN,
                             0, 0.0, &v, err, errsz))
        return -1;
    l->knee_vel_max = v * DEG;
    return 0;
}

/* A string value that must be one of names[]; returns its index in *out. */
static int choice(const kx_yaml_node *map, const char *key, const char *const names[],
                  int *out, char *err, size_t errsz)
{
    char buf[32];
    int i;
    if (kx_yaml_get_string(map, key, sizeof buf - 1, NULL, buf, sizeof buf, err, errsz))
        return -1;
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

static int read_solver(const kx_yaml_node *root, kx_solver *s, char *err, size_t errsz)
{
    /* Order = enum kx_solver_kind / enum kx_layout_kind. */
    static const char *const solvers[] = { "dantzig", "lemke", "pgs", NULL };
    static const char *const layouts[] = { "chains", "single", NULL };
    const kx_yaml_node *m;
    long n;
    if (kx_yaml_get_mapping(root, "solver", &m, err, errsz) ||
        kx_yaml_map_check_keys(m, solver_keys, NULL, err, errsz))
        return -1;
    if (kx_yaml_get_number(m, "dt_s", 1e-5, 0.01, 0, 0.0, &s->dt, err, errsz) ||
        choice(m, "solver", solvers, &s->solver, err, errsz) ||
        choice(m, "layout", layouts, &s->layout, err, errsz))
        return -1;
    if (kx_yaml_get_int(m, "iterations", 1, 100000, 0, 0, &n, err, errsz))
        return -1;
    s->iterations = (int)n;
    if (kx_yaml_get_number(m, "cfm", 0.0, 1.0, 0, 0.0, &s->cfm, err, errsz) ||
        kx_yaml_get_number(m, "erp", 0.0, 1.0, 0, 0.0, &s->erp, err, errsz))
        return -1;
    if (kx_yaml_get_int(m, "preroll_steps", 0, 100000, 0, 0, &n, err, errsz))
        return -1;
    s->preroll_steps = (int)n;
    return 0;
}

static int read_patient(const kx_yaml_node *root, kx_patient *p, char *err, size_t errsz)
{
    const kx_yaml_node *m;
    if (kx_yaml_get_mapping(root, "patient_default", &m, err, errsz) ||
        kx_yaml_map_check_keys(m, patient_keys, NULL, err, errsz))
        return -1;
    /* the patient bounds of physics/kx_bounds, the builder's and the scripts' */
    const kx_bound *bh = kx_bound_get(KX_BOUND_HEIGHT_M), *bm = kx_bound_get(KX_BOUND_MASS_KG);
    if (kx_yaml_get_number(m, "height_m", bh->lo, bh->hi, 0, 0.0, &p->height, err, errsz) ||
        kx_yaml_get_number(m, "mass_kg", bm->lo, bm->hi, 0, 0.0, &p->mass, err, errsz) ||
        kx_yaml_get_bool(m, "limb_load", 0, 0, &p->limb_load, err, errsz))
        return -1;
    return 0;
}

/* A bare file name: letters, digits, '_', '-', '.', not starting with '.'. */
static int plain_file_name(const char *s)
{
    size_t i;
    if (!s[0] || s[0] == '.')
        return 0;
    for (i = 0; s[i]; i++) {
        char c = s[i];
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
              c == '_' || c == '-' || c == '.'))
            return 0;
    }
    return 1;
}

static int read_elements(const kx_yaml_node *root, kx_element_spec el[KX_NBODY],
                         char *err, size_t errsz)
{
    const kx_yaml_node *seq;
    size_t i;
    if (kx_yaml_get_sequence(root, "elements", KX_NBODY, KX_NBODY, &seq, err, errsz))
        return -1;
    for (i = 0; i < KX_NBODY; i++) {
        const kx_yaml_node *e = kx_yaml_seq_item(seq, i);
        char name[64];
        if (kx_yaml_map_check_keys(e, element_keys, NULL, err, errsz) ||
            kx_yaml_get_string(e, "name", sizeof name - 1, NULL, name, sizeof name,
                               err, errsz))
            return -1;
        if (strcmp(name, kx_body_name[i]) != 0)
            return kx_yaml_error(kx_yaml_map_find(e, "name"), err, errsz,
                                 "element %zu is '%s', got '%s' (elements are in id order)",
                                 i, kx_body_name[i], name);
        if (kx_yaml_get_string(e, "mesh", sizeof el[i].mesh - 1, NULL, el[i].mesh,
                               sizeof el[i].mesh, err, errsz))
            return -1;
        if (!plain_file_name(el[i].mesh))
            return kx_yaml_error(kx_yaml_map_find(e, "mesh"), err, errsz,
                                 "expected a file name under assets/meshes (letters, "
                                 "digits, '_', '-', '.'), got '%s'", el[i].mesh);
        if (kx_yaml_get_number(e, "density_kg_m3", 100.0, 20000.0, 0, 0.0, &el[i].density,
                               err, errsz) ||
            kx_yaml_get_number_b(e, "mass_override_kg", 0.0, 100.0, KX_YAML_LO_OPEN, 1, 0.0,
                                 &el[i].mass_override, err, errsz))
            return -1;
    }
    return 0;
}

/* A drive name: 1-31 letters, digits, '_', '-' (a script names it). */
static int drive_name_ok(const char *s)
{
    size_t i;
    if (!s[0]) return 0;
    for (i = 0; s[i]; i++) {
        char c = s[i];
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
              c == '_' || c == '-'))
            return 0;
    }
    return 1;
}

/* A number in (lo, hi] (open: (lo, hi)). */
static int num(const kx_yaml_node *m, const char *key, double lo, double hi, int bounds,
               double scale, double *out, char *err, size_t errsz)
{
    double v;
    if (kx_yaml_get_number_b(m, key, lo, hi, bounds, 0, 0.0, &v, err, errsz)) return -1;
    *out = v * scale;
    return 0;
}

/* The optional `drive:` section: NAME: {motor, gearhead, screw, friction,
** thermal}; drive[0] stays the built-in `ideal`. */
static int read_drives(const kx_yaml_node *root, kx_model_spec *s, char *err, size_t errsz)
{
    const kx_yaml_node *m = kx_yaml_map_find(root, "drive");
    size_t i;
    kx_drive_ideal(&s->drive[0]);
    s->ndrive = 1;
    if (!m) return 0;
    if (kx_yaml_expect_mapping(m, "drive", err, errsz)) return -1;
    if (m->n > KX_MAX_DRIVES - 1)
        return kx_yaml_error(m, err, errsz, "at most %d drives, got %zu", KX_MAX_DRIVES - 1,
                             m->n);
    for (i = 0; i < m->n; i++) {
        const kx_yaml_node *k = kx_yaml_map_key(m, i), *d = kx_yaml_map_value(m, i), *th;
        kx_drive_param *p = &s->drive[s->ndrive];
        char name[64];
        int j;
        memset(p, 0, sizeof *p);
        if (kx_yaml_string(k, "drive name", KX_DRIVE_NAME - 1, name, sizeof name, err, errsz))
            return -1;
        if (!drive_name_ok(name) || !strcmp(name, "ideal"))
            return kx_yaml_error(k, err, errsz, "a drive name is 1-31 letters, digits, '_', "
                                 "'-' and not 'ideal' (built in), got '%s'", name);
        for (j = 0; j < s->ndrive; j++)
            if (!strcmp(s->drive[j].name, name))
                return kx_yaml_error(k, err, errsz, "drive '%s' given twice", name);
        memcpy(p->name, name, strlen(name) + 1);   /* < KX_DRIVE_NAME: checked above */
        if (kx_yaml_map_check_keys(d, drive_keys, NULL, err, errsz) ||
            num(d, "torque_constant_mNm_A", 0.0, 10000.0, KX_YAML_OPEN, 1e-3, &p->kt, err, errsz) ||
            num(d, "resistance_25C_ohm", 0.0, 1000.0, KX_YAML_OPEN, 1.0, &p->r25, err, errsz) ||
            num(d, "rotor_inertia_gcm2", 0.0, 1e6, KX_YAML_OPEN, 1e-7, &p->rotor_j, err, errsz) ||
            num(d, "supply_V", 0.0, 1000.0, KX_YAML_OPEN, 1.0, &p->v_supply, err, errsz) ||
            num(d, "peak_current_A", 0.0, 1000.0, KX_YAML_OPEN, 1.0, &p->i_peak, err, errsz) ||
            num(d, "continuous_current_A", 0.0, 1000.0, KX_YAML_OPEN, 1.0, &p->i_cont, err, errsz) ||
            num(d, "peak_time_s", 0.0, 3600.0, KX_YAML_OPEN, 1.0, &p->t_peak, err, errsz) ||
            kx_yaml_get_number(d, "gear_ratio", 1.0, 1000.0, 0, 0.0, &p->ratio, err, errsz) ||
            num(d, "gear_efficiency", 0.0, 1.0, KX_YAML_LO_OPEN, 1.0, &p->eta_gear, err, errsz) ||
            num(d, "lead_mm", 0.0, 100.0, KX_YAML_OPEN, 1e-3, &p->lead, err, errsz) ||
            num(d, "screw_efficiency", 0.0, 1.0, KX_YAML_LO_OPEN, 1.0, &p->eta_screw, err, errsz) ||
            kx_yaml_get_number(d, "screw_efficiency_back", -1.0, 1.0, 0, 0.0,
                               &p->eta_screw_back, err, errsz) ||
            kx_yaml_get_number(d, "viscous_friction_N_s_m", 0.0, 1e6, 0, 0.0, &p->visc,
                               err, errsz) ||
            kx_yaml_get_number(d, "coulomb_friction_N", 0.0, 1e5, 0, 0.0, &p->coulomb,
                               err, errsz) ||
            kx_yaml_get_mapping(d, "thermal", &th, err, errsz) ||
            kx_yaml_map_check_keys(th, thermal_keys, NULL, err, errsz) ||
            num(th, "winding_housing_K_W", 0.0, 1000.0, KX_YAML_OPEN, 1.0, &p->r_wh, err, errsz) ||
            num(th, "housing_ambient_K_W", 0.0, 1000.0, KX_YAML_OPEN, 1.0, &p->r_ha, err, errsz) ||
            num(th, "winding_capacity_J_K", 0.0, 1e6, KX_YAML_OPEN, 1.0, &p->c_w, err, errsz) ||
            num(th, "housing_capacity_J_K", 0.0, 1e7, KX_YAML_OPEN, 1.0, &p->c_h, err, errsz) ||
            kx_yaml_get_number(th, "ambient_C", -40.0, 60.0, 0, 0.0, &p->t_amb, err, errsz) ||
            kx_yaml_get_number(th, "winding_max_C", 0.0, 300.0, 0, 0.0, &p->t_w_max, err, errsz))
            return -1;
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
    double v;
    int rc = -1;
    memset(&s, 0, sizeof s);
    if (kx_yaml_load_file(path, &doc, err, errsz))
        return -1;
    if (kx_yaml_doc_mapping(&doc, &root, err, errsz) ||
        kx_yaml_map_check_keys(root, top_keys, NULL, err, errsz) ||
        read_geometry(root, &s.geom, err, errsz) ||
        read_anthropometry(root, &s, err, errsz) ||
        kx_yaml_get_number(root, "gravity_m_s2", 0.0, 100.0, 0, 0.0, &s.gravity,
                           err, errsz) ||
        read_limits(root, &s.limits, err, errsz) ||
        read_solver(root, &s.solver, err, errsz) ||
        read_patient(root, &s.patient_default, err, errsz) ||
        read_elements(root, s.element, err, errsz) ||
        read_drives(root, &s, err, errsz) ||
        kx_yaml_get_number(root, "thigh_split_y_mm", -COORD_MM, COORD_MM, 0, 0.0, &v,
                           err, errsz))
        goto done;
    s.thigh_split_y = v * MM;
    *out = s;
    rc = 0;
done:
    kx_yaml_free(&doc);
    return rc;
}
