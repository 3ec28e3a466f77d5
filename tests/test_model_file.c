/* test_model_file — the shipped model file loads with the paper's values in
** SI; broken variants are refused with their location. */
#define _POSIX_C_SOURCE 200809L

#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "kx_test.h"
#include "kx_base.h"
#include "kx_model_file.h"

#define ASSET KX_ASSET_DIR "/kneexo-model.yaml"

static char err[2048];
static char *asset;          /* the shipped file's text */
static int tmpcount;

static char *read_all(const char *path)
{
    FILE *f = fopen(path, "rb");
    char *buf;
    long n;
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    buf = malloc((size_t)n + 1);
    if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
        free(buf);
        buf = NULL;
    }
    if (buf)
        buf[n] = '\0';
    fclose(f);
    return buf;
}

static int write_file(const char *path, const char *text)
{
    int fd = open(path, O_WRONLY | O_CREAT | O_EXCL, 0600);
    size_t len = strlen(text);
    if (fd < 0)
        return -1;
    while (len > 0) {
        ssize_t w = write(fd, text, len);
        if (w <= 0)
            break;
        text += w;
        len -= (size_t)w;
    }
    close(fd);
    return len == 0 ? 0 : -1;
}

/* Replaces the first `from` in the asset with `to`, loads the result and
** expects exactly "FILE:LINE:COL: needle" where LINE:COL is the position of
** the character col_shift bytes into `to` (the offending token). */
static void refuse_variant(const char *from, const char *to, int col_shift,
                           const char *needle, int srcline)
{
    char path[256], want[512];
    const char *at = strstr(asset, from), *p;
    size_t pre;
    char *text;
    int line = 1, col = 1, rc;
    kx_model_spec spec;
    kx_test_checks++;
    if (!at) {
        kx_test_failures++;
        fprintf(stderr, "%s:%d: '%s' not in the asset\n", __FILE__, srcline, from);
        return;
    }
    pre = (size_t)(at - asset);
    text = malloc(strlen(asset) - strlen(from) + strlen(to) + 1);
    memcpy(text, asset, pre);
    strcpy(text + pre, to);
    strcat(text, at + strlen(from));
    for (p = text; p < text + pre + col_shift; p++) {
        if (*p == '\n') {
            line++;
            col = 1;
        } else {
            col++;
        }
    }
    snprintf(path, sizeof path, "/tmp/kx_test_model_%ld_%d.yaml", (long)getpid(), tmpcount++);
    if (write_file(path, text) != 0) {
        kx_test_failures++;
        fprintf(stderr, "%s:%d: cannot write %s\n", __FILE__, srcline, path);
        free(text);
        return;
    }
    rc = kx_model_file_load(path, &spec, err, sizeof err);
    snprintf(want, sizeof want, "%s:%d:%d: %s", path, line, col, needle);
    if (rc != KX_BAD_INPUT || strcmp(err, want) != 0) {
        kx_test_failures++;
        fprintf(stderr, "%s:%d: variant '%s' -> '%s':\n  got  '%s' (rc %d)\n  want '%s'\n",
                __FILE__, srcline, from, to, err, rc, want);
    }
    unlink(path);
    free(text);
}
#define REFUSE(from, to, shift, needle) refuse_variant(from, to, shift, needle, __LINE__)

/* A variant that must load; returns the spec. */
static int load_variant(const char *from, const char *to, kx_model_spec *spec)
{
    char path[256];
    const char *at = strstr(asset, from);
    char *text;
    int rc;
    if (!at)
        return -1;
    text = malloc(strlen(asset) - strlen(from) + strlen(to) + 1);
    memcpy(text, asset, (size_t)(at - asset));
    strcpy(text + (at - asset), to);
    strcat(text, at + strlen(from));
    snprintf(path, sizeof path, "/tmp/kx_test_model_%ld_%d.yaml", (long)getpid(), tmpcount++);
    rc = write_file(path, text);
    if (rc == 0) {
        rc = kx_model_file_load(path, spec, err, sizeof err);
        if (rc)
            fprintf(stderr, "  variant '%s' -> '%s' refused: %s\n", from, to, err);
    }
    unlink(path);
    free(text);
    return rc;
}

#define NEAR(a, b) CHECK_NEAR(a, b, 1e-12 * (fabs((double)(b)) > 1 ? fabs((double)(b)) : 1))

static void test_shipped(void)
{
    kx_model_spec s, d;
    const kx_geometry *g = &s.geom;
    int i, rc;
    memset(&s, 0x55, sizeof s);
    rc = kx_model_file_load(ASSET, &s, err, sizeof err);
    CHECK(rc == 0);
    if (rc) {
        fprintf(stderr, "  %s\n", err);
        return;
    }
    /* the paper's table, in SI */
    NEAR(g->O[0], 0.00662);
    NEAR(g->O[1], -0.25791);
    NEAR(g->B[0], 0.0);
    NEAR(g->B[1], 0.0);
    NEAR(g->E[0], -0.07399);
    NEAR(g->E[1], -0.38574);
    NEAR(g->H[0], 0.0);
    NEAR(g->H[1], -0.41987);
    NEAR(g->L2, 0.200);
    NEAR(g->AB, 0.03918);
    NEAR(g->BC, 0.0638);
    NEAR(g->beta, KX_PI);
    NEAR(g->CD, 0.392);
    NEAR(g->ED, 0.03918);
    NEAR(g->EF, 0.060);
    NEAR(g->DF, 0.090);
    NEAR(g->GF, 0.07576);
    NEAR(g->GH, 0.030);
    NEAR(g->delta, 166.2 * KX_PI / 180.0);
    NEAR(g->delta, 2.9007372168145755);
    NEAR(g->HI, 0.250);
    NEAR(s.ref_height, 1.70);
    NEAR(s.femur_factor, 0.245);
    NEAR(s.shank_factor, 0.246);
    NEAR(s.limb_mass_factor, 0.061);
    NEAR(s.limb_com_factor, 0.606);
    NEAR(s.limb_gyr_factor, 0.416);
    NEAR(s.gravity, 9.81);
    NEAR(s.limits.knee_min, -5 * KX_DEG);
    NEAR(s.limits.knee_max, 90 * KX_DEG);
    NEAR(s.limits.knee_max, KX_PI / 2);
    NEAR(s.limits.stroke_min, 0.010);
    NEAR(s.limits.stroke_max, 0.100);
    NEAR(s.limits.force_max, 2500);
    NEAR(s.limits.knee_vel_max, 2 * KX_PI);
    NEAR(s.solver.dt, 0.0025);
    CHECK(s.solver.solver == KX_SOLVER_DANTZIG);
    CHECK(s.solver.layout == KX_LAYOUT_CHAINS);
    CHECK(s.solver.iterations == 50);
    NEAR(s.solver.cfm, 1e-12);
    CHECK(s.solver.cfm > 0 && fabs(s.solver.cfm - 1e-12) < 1e-24);
    NEAR(s.solver.erp, 1.0);
    CHECK(s.solver.preroll_steps == 20);
    NEAR(s.patient_default.height, 1.70);
    NEAR(s.patient_default.mass, 72);
    CHECK(s.patient_default.limb_load == 0);
    {
        static const char *const mesh[KX_NBODY] = {
            "thigh_frame.obj", "cylinder.obj", "rod.obj", "rocker3.obj", "coupler.obj",
            "rocker5.obj", "link6.obj", "tibia.obj"
        };
        for (i = 0; i < KX_NBODY; i++) {
            CHECK(strcmp(s.element[i].mesh, mesh[i]) == 0);
            NEAR(s.element[i].density, 2700);
            if (i == 1)
                NEAR(s.element[i].mass_override, 0.9);
            else if (i == 2)
                NEAR(s.element[i].mass_override, 0.25);
            else
                CHECK(s.element[i].mass_override == 0.0);
        }
    }
    NEAR(s.thigh_split_y, -0.322);
    /* drives: the built-in ideal first, then the file's */
    CHECK(s.ndrive == 5);
    CHECK(!strcmp(s.drive[0].name, "ideal") && s.drive[0].ideal);
    CHECK(!strcmp(s.drive[1].name, "ec22_ball") && !s.drive[1].ideal);
    NEAR(s.drive[1].kt, 0.0271);
    NEAR(s.drive[1].rotor_j, 8.91e-7);
    NEAR(s.drive[1].lead, 0.002);
    NEAR(s.drive[1].ratio, 5.4);
    NEAR(s.drive[1].c_w, 16.3);
    CHECK(!strcmp(s.drive[4].name, "ec22_acme") && s.drive[4].eta_screw_back < 0);

    /* and the same as the documented defaults, field by field */
    kx_model_spec_default(&d);
    NEAR(s.geom.O[0], d.geom.O[0]); NEAR(s.geom.O[1], d.geom.O[1]);
    NEAR(s.geom.E[0], d.geom.E[0]); NEAR(s.geom.E[1], d.geom.E[1]);
    NEAR(s.geom.H[0], d.geom.H[0]); NEAR(s.geom.H[1], d.geom.H[1]);
    NEAR(s.geom.B[0], d.geom.B[0]); NEAR(s.geom.B[1], d.geom.B[1]);
    NEAR(s.geom.L2, d.geom.L2); NEAR(s.geom.AB, d.geom.AB); NEAR(s.geom.BC, d.geom.BC);
    NEAR(s.geom.beta, d.geom.beta); NEAR(s.geom.CD, d.geom.CD); NEAR(s.geom.ED, d.geom.ED);
    NEAR(s.geom.EF, d.geom.EF); NEAR(s.geom.DF, d.geom.DF); NEAR(s.geom.GF, d.geom.GF);
    NEAR(s.geom.GH, d.geom.GH); NEAR(s.geom.delta, d.geom.delta); NEAR(s.geom.HI, d.geom.HI);
    NEAR(s.ref_height, d.ref_height); NEAR(s.femur_factor, d.femur_factor);
    NEAR(s.shank_factor, d.shank_factor); NEAR(s.limb_mass_factor, d.limb_mass_factor);
    NEAR(s.limb_com_factor, d.limb_com_factor); NEAR(s.limb_gyr_factor, d.limb_gyr_factor);
    NEAR(s.gravity, d.gravity);
    NEAR(s.limits.knee_min, d.limits.knee_min); NEAR(s.limits.knee_max, d.limits.knee_max);
    NEAR(s.limits.stroke_min, d.limits.stroke_min);
    NEAR(s.limits.stroke_max, d.limits.stroke_max);
    NEAR(s.limits.force_max, d.limits.force_max);
    NEAR(s.limits.knee_vel_max, d.limits.knee_vel_max);
    NEAR(s.solver.dt, d.solver.dt); CHECK(s.solver.solver == d.solver.solver);
    CHECK(s.solver.layout == d.solver.layout);
    CHECK(s.solver.iterations == d.solver.iterations);
    CHECK(fabs(s.solver.cfm - d.solver.cfm) <= 1e-24); NEAR(s.solver.erp, d.solver.erp);
    CHECK(s.solver.preroll_steps == d.solver.preroll_steps);
    NEAR(s.patient_default.height, d.patient_default.height);
    NEAR(s.patient_default.mass, d.patient_default.mass);
    CHECK(s.patient_default.limb_load == d.patient_default.limb_load);
    for (i = 0; i < KX_NBODY; i++) {
        CHECK(strcmp(s.element[i].mesh, d.element[i].mesh) == 0);
        NEAR(s.element[i].density, d.element[i].density);
        NEAR(s.element[i].mass_override, d.element[i].mass_override);
    }
    NEAR(s.thigh_split_y, d.thigh_split_y);
}

static void test_variants(void)
{
    kx_model_spec s;
    char want[512];

    /* accepted variants map to the right values */
    CHECK(load_variant("solver: dantzig", "solver: lemke", &s) == 0 &&
          s.solver.solver == KX_SOLVER_LEMKE);
    CHECK(load_variant("solver: dantzig", "solver: pgs", &s) == 0 &&
          s.solver.solver == KX_SOLVER_PGS);
    CHECK(load_variant("layout: chains", "layout: single", &s) == 0 &&
          s.solver.layout == KX_LAYOUT_SINGLE);
    CHECK(load_variant("limb_load: false", "limb_load: true", &s) == 0 &&
          s.patient_default.limb_load == 1);
    CHECK(load_variant("  delta_deg: 166.2", "  delta_deg: -90", &s) == 0 &&
          fabs(s.geom.delta + KX_PI / 2) < 1e-15);
    CHECK(load_variant("  CD_mm: 392", "  CD_mm: 400.5", &s) == 0 &&
          fabs(s.geom.CD - 0.4005) < 1e-15);
    CHECK(load_variant("mass_override_kg: 0.9}", "mass_override_kg: 1.5e0}", &s) == 0 &&
          s.element[1].mass_override == 1.5);

    /* refusals: unknown key, negative length, NaN, missing key, ... */
    REFUSE("  CD_mm: 392", "  CD_mmm: 392", 2,
           "geometry: unknown key 'CD_mmm': did you mean 'CD_mm'? (expected one of: O_mm, B_mm, E_mm, H_mm, L2_mm, "
           "AB_mm, BC_mm, beta_deg, CD_mm, ED_mm, EF_mm, DF_mm, GF_mm, GH_mm, delta_deg, "
           "HI_mm)");
    REFUSE("  CD_mm: 392", "  CD_mm: -392", 9,
           "geometry.CD_mm: expected a number in (0, 2000), got -392");
    REFUSE("  CD_mm: 392", "  CD_mm: 0", 9, "geometry.CD_mm: expected a number in (0, 2000), got 0");
    REFUSE("  CD_mm: 392", "  CD_mm: 2000", 9, "geometry.CD_mm: expected a number in (0, 2000), got 2000");
    REFUSE("  erp: 1.0", "  erp: .nan", 7, "solver.erp: expected a number in [0, 1], got .nan");
    REFUSE("  GF_mm: 75.76", "  GF_mm: NaN", 9, "geometry.GF_mm: expected a number in (0, 2000), got NaN");
    REFUSE("  dt_s: 0.0025", "  dt_s: \"0.001\"", 8,
           "solver.dt_s: expected a number in [1e-05, 0.01], got the quoted string \"0.001\"");
    REFUSE("  dt_s: 0.0025", "  dt_s: 0.1", 8,
           "solver.dt_s: expected a number in [1e-05, 0.01], got 0.1");
    REFUSE("  beta_deg: 180", "  beta_deg: -360", 12,
           "geometry.beta_deg: expected a number in (-360, 360], got -360");
    REFUSE("  O_mm: [6.62, -257.91]", "  O_mm: [6.62]", 8,
           "geometry.O_mm: expected a sequence of 2 numbers, got a sequence of 1 items");
    REFUSE("  O_mm: [6.62, -257.91]", "  O_mm: [6.62, -2570.91]", 15,
           "geometry.O_mm[1]: expected a number in [-2000, 2000], got -2570.91");
    REFUSE("  stroke_mm: [10, 100]", "  stroke_mm: [100, 10]", 13,
           "limits.stroke_mm: expected [low, high] with low < high, got [100, 10]");
    REFUSE("  iterations: 50", "  iterations: 50.5", 14,
           "solver.iterations: expected an integer in [1, 100000], got 50.5");
    REFUSE("  solver: dantzig", "  solver: simplex", 10,
           "solver.solver: expected one of dantzig, lemke, pgs, got 'simplex'");
    REFUSE("  limb_load: false", "  limb_load: no", 13,
           "patient_default.limb_load: expected true or false, got no");
    REFUSE("{name: rod, ", "{name: rodd, ", 7,
           "elements[2].name: element 2 is 'rod', got 'rodd' (elements are in id order)");
    REFUSE("mesh: rod.obj", "mesh: ../rod.obj", 6,
           "elements[2].mesh: expected a file name under assets/meshes (letters, digits, '_', "
           "'-', '.'), got '../rod.obj'");
    REFUSE("density_kg_m3: 2700, mass_override_kg: 0.25}",
           "density_kg_m3: 2700, mass_override_kg: 0.25, colour: red}", 45,
           "elements[2]: unknown key 'colour' (expected one of: name, mesh, density_kg_m3, "
           "mass_override_kg)");
    REFUSE("mass_override_kg: 0.9}", "mass_override_kg: 0}", 18,
           "elements[1].mass_override_kg: expected a number in (0, 100], got 0");
    {
        int gline = 1;
        const char *p, *g = strstr(asset, "\ngravity_m_s2: 9.81") + 1;
        for (p = asset; p < g; p++)
            gline += *p == '\n';
        snprintf(want, sizeof want, "duplicate key 'gravity_m_s2' (first at %d:1)", gline);
        REFUSE("\ngravity_m_s2: 9.81", "\ngravity_m_s2: 9.81\ngravity_m_s2: 9.8", 20, want);
    }
    REFUSE("\ngravity_m_s2: 9.81", "\ngravity_m_s2: 9.81\nunits: mm", 20,
           "unknown key 'units' (expected one of: geometry, anthropometry, gravity_m_s2, "
           "limits, solver, patient_default, elements, thigh_split_y_mm, drive)");
    /* the drive section (issue 13) */
    {
        const char *pre = "  ec22_ball:\n    torque_constant_mNm_A: ";
        REFUSE("  ec22_ball:\n    torque_constant_mNm_A: 27.1",
               "  ec22_ball:\n    torque_constant_mNm_A: -27.1", (int)strlen(pre),
               "drive.ec22_ball.torque_constant_mNm_A: expected a number in (0, 10000), got -27.1");
        REFUSE("    continuous_current_A: 4\n", "    continuous_current_A: 40\n", 26,
               "drive.ec22_ball.continuous_current_A: the continuous current 40 A exceeds the "
               "peak 10 A");
        REFUSE("  ec22_ball:\n", "  ideal:\n", 2,
               "drive.ideal: a drive name is 1-31 letters, digits, '_', '-' and not 'ideal' (built in), "
               "got 'ideal'");
        REFUSE("    lead_mm: 2\n", "    lead_mm: 2\n    lead_m: 0.002\n", 19,
               "drive.ec22_ball: unknown key 'lead_m': did you mean 'lead_mm'? (expected one "
               "of: torque_constant_mNm_A, resistance_25C_ohm, rotor_inertia_gcm2, supply_V, "
               "peak_current_A, continuous_current_A, peak_time_s, gear_ratio, gear_efficiency, "
               "lead_mm, screw_efficiency, screw_efficiency_back, viscous_friction_N_s_m, "
               "coulomb_friction_N, thermal)");
        REFUSE("winding_max_C: 115}", "winding_max_C: 20}", 15,
               "drive.ec22_ball.thermal.winding_max_C: the winding limit 20 C is not above "
               "the ambient 25 C");
    }
}

/* Missing keys and whole sections: the location is the enclosing mapping. */
static void test_missing(void)
{
    char path[256], want[512];
    const char *at;
    char *text;
    kx_model_spec s;
    size_t n;
    int line = 1;
    const char *p;

    /* drop the GF_mm line: geometry (which starts at O_mm) lacks it */
    at = strstr(asset, "  GF_mm:");
    CHECK(at != NULL);
    if (!at)
        return;
    n = strcspn(at, "\n") + 1;
    text = malloc(strlen(asset) + 1);
    memcpy(text, asset, (size_t)(at - asset));
    strcpy(text + (at - asset), at + n);
    for (p = asset; p < strstr(asset, "  O_mm:"); p++)
        if (*p == '\n')
            line++;
    snprintf(path, sizeof path, "/tmp/kx_test_model_%ld_%d.yaml", (long)getpid(), tmpcount++);
    CHECK(write_file(path, text) == 0);
    CHECK(kx_model_file_load(path, &s, err, sizeof err) == KX_BAD_INPUT);
    snprintf(want, sizeof want, "%s:%d:3: geometry: missing key 'GF_mm'", path, line);
    CHECK(strcmp(err, want) == 0);
    if (strcmp(err, want) != 0)
        fprintf(stderr, "  got  '%s'\n  want '%s'\n", err, want);
    unlink(path);
    free(text);

    /* drop the tibia element: 7 of 8 */
    at = strstr(asset, "  - {name: tibia,");
    CHECK(at != NULL);
    if (!at)
        return;
    n = strcspn(at, "\n") + 1;
    text = malloc(strlen(asset) + 1);
    memcpy(text, asset, (size_t)(at - asset));
    strcpy(text + (at - asset), at + n);
    line = 1;
    for (p = asset; p < strstr(asset, "  - {name: thigh_frame"); p++)
        if (*p == '\n')
            line++;
    snprintf(path, sizeof path, "/tmp/kx_test_model_%ld_%d.yaml", (long)getpid(), tmpcount++);
    CHECK(write_file(path, text) == 0);
    CHECK(kx_model_file_load(path, &s, err, sizeof err) == KX_BAD_INPUT);
    snprintf(want, sizeof want, "%s:%d:3: elements: expected 8 items, got 7", path, line);
    CHECK(strcmp(err, want) == 0);
    if (strcmp(err, want) != 0)
        fprintf(stderr, "  got  '%s'\n  want '%s'\n", err, want);
    unlink(path);
    free(text);

    /* a missing file, an empty file */
    snprintf(path, sizeof path, "/tmp/kx_test_model_%ld_missing.yaml", (long)getpid());
    CHECK(kx_model_file_load(path, &s, err, sizeof err) == KX_BAD_INPUT);
    snprintf(want, sizeof want, "%s: cannot open: No such file or directory", path);
    CHECK(strcmp(err, want) == 0);
    snprintf(path, sizeof path, "/tmp/kx_test_model_%ld_%d.yaml", (long)getpid(), tmpcount++);
    CHECK(write_file(path, "# nothing\n") == 0);
    CHECK(kx_model_file_load(path, &s, err, sizeof err) == KX_BAD_INPUT);
    snprintf(want, sizeof want, "%s:2:1: empty document (expected a mapping)", path);
    CHECK(strcmp(err, want) == 0);
    unlink(path);
}

/* Loads the asset with the value of the first "key: " (at a line's start
** after spaces, or after "{" / ", ") replaced by `val`; returns the rc. */
static int load_with(const char *key, const char *val, kx_model_spec *spec)
{
    char pat[96], path[256];
    const char *at = NULL, *p;
    snprintf(pat, sizeof pat, "%s: ", key);
    for (p = strstr(asset, pat); p && !at; p = strstr(p + 1, pat))
        if (p == asset || p[-1] == '\n') {
            at = p;
        } else if (p[-1] == ' ' || p[-1] == '{') {
            const char *q = p - 1;
            while (q > asset && *q == ' ') q--;
            if (*q == '\n' || *q == '{' || *q == ',') at = p;
        }
    if (!at)
        return 99;
    const char *v = at + strlen(pat), *e = v;
    while (*e && *e != '\n' && *e != ',' && *e != '}' && *e != ' ') e++;
    size_t pre = (size_t)(v - asset);
    char *text = malloc(strlen(asset) + strlen(val) + 1);
    memcpy(text, asset, pre);
    strcpy(text + pre, val);
    strcat(text, e);
    snprintf(path, sizeof path, "/tmp/kx_test_model_%ld_%d.yaml", (long)getpid(), tmpcount++);
    int rc = write_file(path, text) == 0 ? kx_model_file_load(path, spec, err, sizeof err) : 98;
    unlink(path);
    free(text);
    return rc;
}

/* The reader works from the key table: for every number row with its own
** bounds, a value past the bound is refused with the key and the table's
** interval, the bound itself is refused exactly when the row says open, and
** an accepted value lands, times the row's factor, where the row says (an
** element's: in some element). */
static void test_table(void)
{
    size_t n;
    const kx_key *t = kx_model_file_keys(&n);
    int rows = 0;
    CHECK(n > 60);
    for (size_t i = 0; i < n; i++) {
        const kx_key *k = &t[i];
        char val[64], want[160];
        kx_model_spec spec;
        if (k->type != KX_KEY_NUMBER || k->bound >= 0)
            continue;
        rows++;
        snprintf(want, sizeof want, "%s: expected a number in %s%.15g, %.15g%s", k->name,
                 (k->flags & KX_KEYF_LO_OPEN) ? "(" : "[", k->lo, k->hi,
                 (k->flags & KX_KEYF_HI_OPEN) ? ")" : "]");
        snprintf(val, sizeof val, "%.15g", k->hi + 1.0 + fabs(k->hi));
        int rc = load_with(k->name, val, &spec);
        CHECK(rc != 0 && strstr(err, want));
        if (rc == 0 || !strstr(err, want))
            fprintf(stderr, "  %s past its bound: rc %d, '%s' (want '%s')\n", k->name, rc,
                    err, want);
        snprintf(val, sizeof val, "%.15g", k->hi);
        rc = load_with(k->name, val, &spec);
        int refused = rc != 0 && strstr(err, want) != NULL;
        CHECK(refused == !!(k->flags & KX_KEYF_HI_OPEN));
        if (refused != !!(k->flags & KX_KEYF_HI_OPEN))
            fprintf(stderr, "  %s at its bound %g: rc %d, '%s'\n", k->name, k->hi, rc, err);
        /* a value inside: where it goes (the first occurrence: element 0, drive 1) */
        double x = (k->flags & KX_KEYF_HI_OPEN) ? 0.5 * (k->lo + k->hi) : k->hi;
        snprintf(val, sizeof val, "%.17g", x);
        if (load_with(k->name, val, &spec) != 0)
            continue;        /* a relation to another key (drive currents, temperatures) */
        /* the first occurrence: drive 1, the first element that gives the key */
        const char *base = (!strcmp(k->section, "drive") || !strcmp(k->section, "thermal"))
                           ? (const char *)&spec.drive[1] : (const char *)&spec;
        double got;
        memcpy(&got, base + k->off, sizeof got);
        for (int j = 0; !strcmp(k->section, "elements") && j < KX_NBODY; j++) {
            memcpy(&got, (const char *)&spec.element[j] + k->off, sizeof got);
            if (got == x * k->scale)
                break;
        }
        CHECK(got == x * k->scale);
        if (got != x * k->scale)
            fprintf(stderr, "  %s = %g went to %g, want %g\n", k->name, x, got, x * k->scale);
    }
    CHECK(rows > 40);
}

int main(void)
{
    asset = read_all(ASSET);
    CHECK(asset != NULL);
    if (!asset)
        return TEST_DONE();
    test_shipped();
    test_variants();
    test_missing();
    test_table();
    free(asset);
    return TEST_DONE();
}
