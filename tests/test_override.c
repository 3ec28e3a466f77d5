/* test_override — --set KEY=VALUE on a script's document: the effective
** text, exclusive pairs, refusals, and messages mapped back to the file or
** the --set. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kx_test.h"
#include "kx_override.h"
#include "kx_session_set.h"
#include "kx_yaml.h"

static const char base[] =
    "# a comment\n"
    "session: t\n"
    "patient:\n"
    "  height_m: 1.70\n"
    "  mass_kg: 70\n"
    "phases:\n"
    "  - {name: a, duration_s: 8, cycle_s: 2.5, knee_deg: [0, 45]}\n"
    "  - name: b\n"
    "    cycles: 3\n"
    "    speed_kmh: 1.5\n"
    "    knee_deg: [0, 55]\n";

static char err[2048];

/* Applies overrides given as "K=V" strings; the effective text or NULL. */
static char *apply(const char *const *args, int n, kx_override_map **map)
{
    static kx_override ov[16];
    for (int i = 0; i < n; i++)
        if (kx_override_parse(args[i], &ov[i], err, sizeof err) != 0) return NULL;
    char *out;
    size_t len;
    if (kx_override_apply(base, strlen(base), "s.yaml", ov, n, &out, &len, map, err,
                          sizeof err) != 0)
        return NULL;
    CHECK(strlen(out) == len);
    return out;
}

/* The value at a path of an effective text, through the strict reader. */
static int value_at(const char *text, const char *p1, int idx, const char *key, char *buf)
{
    kx_yaml_doc d;
    if (kx_yaml_load_buffer(text, strlen(text), "eff", &d, err, sizeof err) != 0) return -1;
    const kx_yaml_node *n = kx_yaml_map_find(d.root, p1);
    if (n && idx >= 0) n = kx_yaml_seq_item(n, (size_t)idx);
    if (n && key) n = kx_yaml_map_find(n, key);
    int rc = -1;
    if (n && n->kind == KX_YAML_SCALAR) { snprintf(buf, 256, "%s", n->str); rc = 0; }
    kx_yaml_free(&d);
    return rc;
}

int main(void)
{
    char v[256];
    kx_override o;
    /* path syntax */
    CHECK(kx_override_parse("patient.mass_kg=90", &o, err, sizeof err) == 0);
    CHECK(!strcmp(o.path, "patient.mass_kg") && !strcmp(o.value, "90"));
    CHECK(kx_override_parse("phases[1].speed_kmh=2.5", &o, err, sizeof err) == 0);
    CHECK(kx_override_parse("a.b=x=y", &o, err, sizeof err) == 0 && !strcmp(o.value, "x=y"));
    CHECK(kx_override_parse("patient.mass_kg", &o, err, sizeof err) != 0 &&
          strstr(err, "--set patient.mass_kg: expected KEY=VALUE"));
    CHECK(kx_override_parse("phases[x].a=1", &o, err, sizeof err) != 0);
    CHECK(kx_override_parse("[0].a=1", &o, err, sizeof err) != 0);
    CHECK(kx_override_parse("a..b=1", &o, err, sizeof err) != 0);
    CHECK(kx_override_parse("=1", &o, err, sizeof err) != 0);

    /* no overrides: the file's own bytes */
    char *t = apply(NULL, 0, NULL);
    CHECK(t && !strcmp(t, base));
    free(t);

    /* a value replaced, a key added, a mapping created */
    const char *a1[] = { "patient.mass_kg=90", "patient.limb_load=true", "device.max_force_N=1800" };
    t = apply(a1, 3, NULL);
    CHECK(t != NULL);
    if (t) {
        CHECK(value_at(t, "patient", -1, "mass_kg", v) == 0 && !strcmp(v, "90"));
        CHECK(value_at(t, "patient", -1, "height_m", v) == 0 && !strcmp(v, "1.70"));
        CHECK(value_at(t, "patient", -1, "limb_load", v) == 0 && !strcmp(v, "true"));
        CHECK(value_at(t, "device", -1, "max_force_N", v) == 0 && !strcmp(v, "1800"));
    }
    free(t);

    /* exclusive pairs: speed_kmh replaces cycle_s, duration_s replaces cycles */
    const char *a2[] = { "phases[0].speed_kmh=2", "phases[1].duration_s=30",
                         "phases[1].knee_deg=[5, 50]" };
    t = apply(a2, 3, NULL);
    CHECK(t != NULL);
    if (t) {
        CHECK(value_at(t, "phases", 0, "speed_kmh", v) == 0 && !strcmp(v, "2"));
        CHECK(value_at(t, "phases", 0, "cycle_s", v) != 0);
        CHECK(value_at(t, "phases", 1, "duration_s", v) == 0 && !strcmp(v, "30"));
        CHECK(value_at(t, "phases", 1, "cycles", v) != 0);
        CHECK(value_at(t, "phases", 1, "speed_kmh", v) == 0 && !strcmp(v, "1.5"));
    }
    free(t);

    /* refusals */
    const char *b1[] = { "phases[2].speed_kmh=2" };
    CHECK(apply(b1, 1, NULL) == NULL && strstr(err, "phases has 2 items"));
    const char *b2[] = { "session.x=2" };
    CHECK(apply(b2, 1, NULL) == NULL && strstr(err, "not a mapping"));
    const char *b3[] = { "patient.mass_kg=&a 3" };
    CHECK(apply(b3, 1, NULL) == NULL && strstr(err, "--set patient.mass_kg="));
    const char *b4[] = { "patient.mass_kg=!!str 3" };
    CHECK(apply(b4, 1, NULL) == NULL && strstr(err, "tag"));
    const char *b5[] = { "gait[0]=x" };
    CHECK(apply(b5, 1, NULL) == NULL && strstr(err, "no list gait"));

    /* locations of the effective text map back to the file or the --set */
    kx_override_map *map = NULL;
    const char *a3[] = { "patient.mass_kg=90", "phases[1].speed_kmh=12" };
    t = apply(a3, 2, &map);
    CHECK(t && map);
    if (t && map) {
        /* find the effective locations of phases[1].speed_kmh and phases[1].knee_deg */
        kx_yaml_doc d;
        CHECK(kx_yaml_load_buffer(t, strlen(t), "s.yaml", &d, err, sizeof err) == 0);
        const kx_yaml_node *ph = kx_yaml_seq_item(kx_yaml_map_find(d.root, "phases"), 1);
        const kx_yaml_node *sp = kx_yaml_map_find(ph, "speed_kmh");
        const kx_yaml_node *kn = kx_yaml_map_find(ph, "knee_deg");
        char m[512];
        snprintf(m, sizeof m, "s.yaml:%d:%d: phases[1].speed_kmh: too fast", sp->line, sp->col);
        kx_override_remap(map, m, sizeof m);
        CHECK(!strcmp(m, "--set phases[1].speed_kmh=12: phases[1].speed_kmh: too fast"));
        snprintf(m, sizeof m, "s.yaml:%d:%d: knee", kn->line, kn->col);
        kx_override_remap(map, m, sizeof m);
        CHECK(!strcmp(m, "s.yaml:11:15: knee"));     /* the file's line 11, column 15 */
        kx_yaml_free(&d);
    }
    free(t);
    kx_override_map_free(map);

    /* a whole session: checked as if written, the message names the --set */
    kx_session s;
    kx_override so[2];
    CHECK(kx_override_parse("phases[1].speed_kmh=9.5", &so[0], err, sizeof err) == 0);
    CHECK(kx_session_load_set("sessions/examples/first_session.yaml", so, 1, &s, err,
                              sizeof err) != 0);
    CHECK(!strncmp(err, "--set phases[1].speed_kmh=9.5: phases[1].speed_kmh: expected a number",
                   60));
    kx_session_free(&s);
    CHECK(kx_override_parse("patient.mass_kg=95", &so[0], err, sizeof err) == 0);
    CHECK(kx_override_parse("phases[0].cycle_s=2.9", &so[1], err, sizeof err) == 0);
    CHECK(kx_session_load_set("sessions/examples/first_session.yaml", so, 2, &s, err,
                              sizeof err) == 0);
    CHECK(s.script.patient.mass == 95.0);
    CHECK(s.script.phases[0].cycle_s == 2.9);
    CHECK(s.nsets == 2 && !strcmp(s.sets[1], "phases[0].cycle_s=2.9"));
    CHECK(s.file_text && strstr(s.file_text, "mass_kg: 78"));
    kx_session_free(&s);
    return TEST_DONE();
}
