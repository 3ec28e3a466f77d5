/*
** fuzz_script — the session script parser: kx_yaml_load_buffer and every
** getter on every node of the tree, then kx_script_load_buffer and, for a
** script it accepts with a built-in gait, what `kneexo validate` does next
** (the model for the script's patient, kx_script_check, kx_motion_build).
** Properties: no crash, no leak, no UB; every refusal has a message; an
** accepted script has 1..KX_SCRIPT_MAX_PHASES phases with finite times.
*/
#include "kx_fuzz_util.h"
#include "kx_model_build.h"
#include "kx_gait_csv.h"
#include "kx_motion.h"
#include "kx_script.h"
#include "kx_script_check.h"
#include "kx_yaml.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define NCURVE 8
static struct { char name[64]; kx_gait_curve c; int ok; } curves[NCURVE];
static int ncurves;

static void load_curves(void)
{
    char names[512], err[1024];
    snprintf(names, sizeof names, "%s", kx_gait_builtin_names());
    for (char *tok = strtok(names, ", "); tok && ncurves < NCURVE; tok = strtok(NULL, ", ")) {
        snprintf(curves[ncurves].name, sizeof curves[ncurves].name, "%s", tok);
        if (kx_gait_builtin(KX_ASSET_DIR, tok, &curves[ncurves].c, err, sizeof err) != 0)
            kx_fuzz_fail("built-in gait %s: %s", tok, err);
        curves[ncurves].ok = 1;
        ncurves++;
    }
}

static const kx_gait_curve *builtin(const char *name)
{
    for (int i = 0; i < ncurves; i++)
        if (!strcmp(curves[i].name, name)) return &curves[i].c;
    return NULL;
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc; (void)argv;
    kx_fuzz_spec();
    kx_fuzz_meshes();
    load_curves();
    return 0;
}

/* Every getter on every node: the number, integer, boolean and string
** readers see whatever the parser made of the input. */
static void walk(const kx_yaml_node *n, int depth)
{
    char err[512], buf[256], where[KX_SCRIPT_WHERE_MAX], path[512];
    double d, a, b, v3[3];
    long l;
    int bo;
    if (!n || depth > KX_YAML_MAX_DEPTH + 2) return;
    kx_yaml_where(n, where, sizeof where);
    kx_yaml_path(n, path, sizeof path);
    if (kx_yaml_number(n, NULL, -1e300, 1e300, &d, err, sizeof err) == 0 && !isfinite(d))
        kx_fuzz_fail("kx_yaml_number accepted a non-finite value at %s", where);
    if (kx_yaml_number(n, NULL, -1e300, 1e300, &d, err, sizeof err) != 0)
        kx_fuzz_expect_message(err, sizeof err, "kx_yaml_number");
    kx_yaml_number_b(n, "x", 0, 1, KX_YAML_OPEN, &d, err, sizeof err);
    kx_yaml_int(n, NULL, -1000000, 1000000, &l, err, sizeof err);
    kx_yaml_bool(n, NULL, &bo, err, sizeof err);
    if (kx_yaml_string(n, NULL, 128, buf, sizeof buf, err, sizeof err) == 0 &&
        strlen(buf) > 128)
        kx_fuzz_fail("kx_yaml_string gave %zu bytes for at most 128", strlen(buf));
    kx_yaml_range(n, NULL, -1e9, 1e9, &a, &b, err, sizeof err);
    kx_yaml_vector(n, NULL, 3, -1e9, 1e9, v3, err, sizeof err);
    kx_yaml_error(n, err, sizeof err, "fuzz %d", depth);
    if (n->kind == KX_YAML_SEQUENCE) {
        for (size_t i = 0; i < n->n; i++) walk(kx_yaml_seq_item(n, i), depth + 1);
    } else if (n->kind == KX_YAML_MAPPING) {
        static const char *const allowed[] = { "session", "phases", NULL };
        kx_yaml_map_check_keys(n, allowed, NULL, err, sizeof err);
        kx_yaml_get_number(n, "cycle_s", 0.8, 20, 1, 1.0, &d, err, sizeof err);
        kx_yaml_get_string(n, "name", 128, "", buf, sizeof buf, err, sizeof err);
        for (size_t i = 0; i < n->n; i++) {
            walk(kx_yaml_map_key(n, i), depth + 1);
            walk(kx_yaml_map_value(n, i), depth + 1);
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[1024];
    kx_yaml_doc doc;
    if (kx_yaml_load_buffer((const char *)data, size, "fuzz.yaml", &doc, err, sizeof err) == 0) {
        const kx_yaml_node *root;
        walk(doc.root, 0);
        if (kx_yaml_doc_mapping(&doc, &root, err, sizeof err) != 0)
            kx_fuzz_expect_message(err, sizeof err, "kx_yaml_doc_mapping");
    } else {
        kx_fuzz_expect_message(err, sizeof err, "kx_yaml_load_buffer");
    }
    kx_yaml_free(&doc);

    kx_script s;
    if (kx_script_load_buffer((const char *)data, size, "fuzz.yaml", kx_fuzz_spec(), &s,
                              err, sizeof err) != 0) {
        kx_fuzz_expect_message(err, sizeof err, "kx_script_load_buffer");
        kx_script_free(&s);
        return 0;
    }
    if (s.nphases < 1 || s.nphases > KX_SCRIPT_MAX_PHASES || !s.phases)
        kx_fuzz_fail("accepted a script with %d phases", s.nphases);
    if (!(s.total_s > 0 && s.total_s <= KX_SCRIPT_MAX_SESSION_S))
        kx_fuzz_fail("accepted a session of %g s", s.total_s);
    for (int i = 0; i < s.nphases; i++) {
        const kx_phase *p = &s.phases[i];
        if (!(isfinite(p->duration) && p->duration > 0 && isfinite(p->cycle_s) &&
              p->cycle_s > 0 && isfinite(p->ramp_s) && p->ramp_s >= 0 &&
              isfinite(p->rest_s) && p->rest_s >= 0))
            kx_fuzz_fail("phase %d: duration %g, cycle %g, ramp %g, rest %g", i,
                         p->duration, p->cycle_s, p->ramp_s, p->rest_s);
        if (strlen(p->name) > KX_SCRIPT_NAME_MAX) kx_fuzz_fail("phase %d: long name", i);
    }
    const kx_gait_curve *c = s.gait_is_file ? NULL : builtin(s.gait);
    if (c) {
        kx_model m;
        kx_gait_curve curve = *c;
        if (kx_model_build(kx_fuzz_spec(), kx_fuzz_meshes(), &s.patient, &m,
                           err, sizeof err) == 0) {
            if (kx_script_check(&s, &m, &curve, err, sizeof err) == 0) {
                for (int i = 0; i < s.nphases; i++) {
                    double v = kx_script_phase_peak_velocity(&s.phases[i], &curve);
                    if (!(v >= 0) || isinf(v)) kx_fuzz_fail("phase %d: peak velocity %g", i, v);
                }
                kx_motion *mo = NULL;
                if (kx_motion_build(&s, &curve, &mo, err, sizeof err) == 0) kx_motion_free(mo);
                else kx_fuzz_expect_message(err, sizeof err, "kx_motion_build");
            } else {
                kx_fuzz_expect_message(err, sizeof err, "kx_script_check");
            }
            kx_model_free(&m);
        } else {
            kx_fuzz_expect_message(err, sizeof err, "kx_model_build");
        }
    }
    kx_script_free(&s);
    return 0;
}
