/* test_script — session scripts: parser, refusals with locations, checks
** against the gait curve and the mechanism, the example sessions. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "kx_test.h"
#include "kx_base.h"
#include "kx_script.h"
#include "kx_script_check.h"
#include "kx_gait_csv.h"
#include "kx_kin.h"
#include "kx_ref.h"
#include "kx_assets.h"

#define SCRIPTS "tests/scripts"
#define EXAMPLES "sessions/examples"

static kx_model_spec spec;           /* kx_model_spec_default() */
static kx_gait_curve cgm, curve2;    /* 40 KB each: off the stack */
static char err[4096];

/* ------------------------------------------------------------------ */

static char *read_all(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *b;
    long n;
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    b = malloc((size_t)n + 1);
    if (b && fread(b, 1, (size_t)n, f) != (size_t)n) {
        free(b);
        b = NULL;
    }
    if (b)
        b[n] = '\0';
    fclose(f);
    if (len)
        *len = (size_t)n;
    return b;
}

static int load_str(const char *yaml, kx_script *s)
{
    return kx_script_load_buffer(yaml, strlen(yaml), "t.yaml", &spec, s, err, sizeof err);
}

/* The buffer must be refused with "t.yaml:LOC: ..." containing `what`. */
static void refuse_str(int line, const char *yaml, const char *loc, const char *what)
{
    kx_script s;
    char pre[64];
    int rc = load_str(yaml, &s);
    snprintf(pre, sizeof pre, "t.yaml:%s: ", loc);
    kx_test_checks++;
    if (rc != KX_BAD_INPUT || strncmp(err, pre, strlen(pre)) != 0 || !strstr(err, what) ||
        s.phases != NULL || s.text != NULL) {
        kx_test_failures++;
        fprintf(stderr, "%s:%d: expected refusal '%s...%s', got rc %d: %s\n", __FILE__, line,
                pre, what, rc, rc ? err : "(accepted)");
    }
    kx_script_free(&s);
}
#define REFUSE(yaml, loc, what) refuse_str(__LINE__, yaml, loc, what)

/* Struct values equal (everything but path, text and locations). */
static int same_values(const kx_script *a, const kx_script *b)
{
    int ok = strcmp(a->name, b->name) == 0 &&
             memcmp(&a->patient, &b->patient, sizeof a->patient) == 0 &&
             memcmp(&a->limits, &b->limits, sizeof a->limits) == 0 &&
             strcmp(a->gait, b->gait) == 0 && a->gait_is_file == b->gait_is_file &&
             a->steady == b->steady &&
             memcmp(&a->output, &b->output, sizeof a->output) == 0 &&
             a->nphases == b->nphases && a->total_s == b->total_s;
    for (int i = 0; ok && i < a->nphases; i++) {
        const kx_phase *p = &a->phases[i], *q = &b->phases[i];
        ok = strcmp(p->name, q->name) == 0 && p->length_kind == q->length_kind &&
             p->cycles == q->cycles && p->duration == q->duration &&
             p->speed_kind == q->speed_kind && p->speed_kmh == q->speed_kmh &&
             p->cycle_s == q->cycle_s && p->normative == q->normative &&
             p->knee_lo == q->knee_lo && p->knee_hi == q->knee_hi &&
             p->ramp_s == q->ramp_s && p->rest_s == q->rest_s;
    }
    return ok;
}

/* ------------------------------------------------------------------ */

static void test_full(kx_script *full)
{
    int rc = kx_script_load(SCRIPTS "/good_full.yaml", &spec, full, err, sizeof err);
    CHECK(rc == 0);
    if (rc) {
        fprintf(stderr, "%s\n", err);
        return;
    }
    const kx_script *s = full;
    CHECK(strcmp(s->path, SCRIPTS "/good_full.yaml") == 0);
    CHECK(strcmp(s->name, "full") == 0);
    CHECK(s->patient.height == 1.80);
    CHECK(s->patient.mass == 90.5);
    CHECK(s->patient.limb_load == 1);
    CHECK(s->limits.force_max == 2000.0);
    CHECK_NEAR(s->limits.stroke_min, 0.020, 1e-15);
    CHECK_NEAR(s->limits.stroke_max, 0.090, 1e-15);
    CHECK_NEAR(s->limits.knee_min, -2 * KX_DEG, 1e-15);
    CHECK_NEAR(s->limits.knee_max, 80 * KX_DEG, 1e-15);
    CHECK_NEAR(s->limits.knee_vel_max, 300 * KX_DEG, 1e-14);
    CHECK(strcmp(s->gait, "schwartz2008_free") == 0 && s->gait_is_file == 0);
    CHECK(s->steady == 0);
    CHECK(s->output.video == 1 && s->output.fps == 25);
    CHECK(s->output.width == 640 && s->output.height == 480);
    CHECK(strcmp(s->output.camera, "three-quarter") == 0);
    CHECK(s->output.log_rate_hz == 400.0);
    CHECK(s->nphases == 3);
    if (s->nphases != 3)
        return;
    const kx_phase *p = s->phases;
    CHECK(strcmp(p[0].name, "warm") == 0);
    CHECK(p[0].length_kind == KX_LEN_CYCLES && p[0].cycles == 10);
    CHECK(p[0].speed_kind == KX_SPEED_CYCLE_S && p[0].cycle_s == 3.0);
    CHECK_NEAR(p[0].duration, 30.0, 1e-12);
    CHECK(p[0].normative == 0);
    CHECK(p[0].knee_lo == 0.0);
    CHECK_NEAR(p[0].knee_hi, 40 * KX_DEG, 1e-15);
    CHECK(p[0].ramp_s == 4.0 && p[0].rest_s == 5.0);
    CHECK(strcmp(p[0].where, SCRIPTS "/good_full.yaml:21:5") == 0);
    CHECK(strcmp(p[0].where_knee, SCRIPTS "/good_full.yaml:24:15") == 0);
    /* Unnamed phase 2: duration and speed in km/h. */
    CHECK(strcmp(p[1].name, "phase 2") == 0);
    CHECK(p[1].length_kind == KX_LEN_DURATION && p[1].duration == 60.0);
    CHECK(p[1].speed_kind == KX_SPEED_KMH && p[1].speed_kmh == 2.7);
    CHECK_NEAR(p[1].cycle_s, 0.52 + 0.72 / 0.75, 1e-12);   /* 2.7 km/h = 0.75 m/s */
    CHECK_NEAR(p[1].cycle_s, 1.48, 1e-12);
    CHECK_NEAR(p[1].cycles, 60.0 / 1.48, 1e-9);
    CHECK(p[1].normative == 1);
    CHECK(p[1].ramp_s == 2.0 && p[1].rest_s == 0.0);
    CHECK(strcmp(p[1].where, SCRIPTS "/good_full.yaml:27:5") == 0);
    CHECK(strcmp(p[1].where_knee, SCRIPTS "/good_full.yaml:29:15") == 0);
    /* Phase 3: knee_deg absent -> normative, located at the phase. */
    CHECK(strcmp(p[2].name, "last") == 0);
    CHECK(p[2].cycles == 2.5 && p[2].cycle_s == 1.5);
    CHECK_NEAR(p[2].duration, 3.75, 1e-12);
    CHECK(p[2].normative == 1);
    CHECK(strcmp(p[2].where_knee, p[2].where) == 0);
    CHECK(p[2].ramp_s == 2.0);
    CHECK_NEAR(s->total_s, 30 + 5 + 60 + 3.75, 1e-9);
    /* The file's bytes kept. */
    size_t len;
    char *bytes = read_all(SCRIPTS "/good_full.yaml", &len);
    CHECK(bytes && s->text && s->text_len == len && memcmp(bytes, s->text, len) == 0 &&
          s->text[len] == '\0');
    free(bytes);
}

/* BOM, CRLF, flow style, comments everywhere, keys reordered: same values. */
static void test_variants(const kx_script *full)
{
    static const char *const files[] = { "good_flow.yaml", "good_comments.yaml",
                                         "good_reordered.yaml" };
    kx_script v;
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        char path[256];
        snprintf(path, sizeof path, SCRIPTS "/%s", files[i]);
        int rc = kx_script_load(path, &spec, &v, err, sizeof err);
        CHECK(rc == 0);
        if (rc)
            fprintf(stderr, "%s\n", err);
        else
            CHECK(same_values(full, &v));
        kx_script_free(&v);
    }
    size_t len;
    char *base = read_all(SCRIPTS "/good_full.yaml", &len);
    if (!base)
        return;
    /* UTF-8 byte-order mark. */
    char *bom = malloc(len + 4);
    memcpy(bom, "\xEF\xBB\xBF", 3);
    memcpy(bom + 3, base, len + 1);
    CHECK(kx_script_load_buffer(bom, len + 3, "bom.yaml", &spec, &v, err, sizeof err) == 0);
    CHECK(same_values(full, &v));
    CHECK(v.text_len == len + 3 && memcmp(v.text, bom, len + 3) == 0);  /* bytes as given */
    /* Locations are the same as without the BOM. */
    CHECK(v.nphases == 3 && strcmp(v.phases[0].where, "bom.yaml:21:5") == 0);
    kx_script_free(&v);
    free(bom);
    /* CRLF line ends. */
    char *crlf = malloc(2 * len + 1);
    size_t n = 0;
    for (size_t i = 0; i < len; i++) {
        if (base[i] == '\n')
            crlf[n++] = '\r';
        crlf[n++] = base[i];
    }
    crlf[n] = '\0';
    CHECK(kx_script_load_buffer(crlf, n, "crlf.yaml", &spec, &v, err, sizeof err) == 0);
    CHECK(same_values(full, &v));
    CHECK(v.nphases == 3 && strcmp(v.phases[1].where_knee, "crlf.yaml:29:15") == 0);
    kx_script_free(&v);
    free(crlf);
    free(base);
    /* And the comparison itself can fail. */
    CHECK(load_str("session: full\nphases:\n  - {cycles: 10, cycle_s: 3}\n", &v) == 0);
    CHECK(!same_values(full, &v));
    kx_script_free(&v);
}

static void test_defaults(void)
{
    kx_script s;
    kx_model_spec sp = spec;
    int rc = load_str("session: minimal\nphases:\n  - cycles: 1\n    cycle_s: 1.5\n"
                      "  - duration_s: 10\n    cycle_s: 2\n", &s);
    CHECK(rc == 0);
    if (rc) {
        fprintf(stderr, "%s\n", err);
        return;
    }
    CHECK(s.patient.height == 1.70 && s.patient.mass == 72.0 && s.patient.limb_load == 0);
    CHECK(memcmp(&s.limits, &spec.limits, sizeof s.limits) == 0);
    CHECK(s.limits.force_max == 2500.0);
    CHECK(strcmp(s.gait, "cgm23") == 0 && s.gait_is_file == 0);
    CHECK(s.steady == 0);
    CHECK(s.output.video == 0 && s.output.fps == 30 && s.output.width == 1280 &&
          s.output.height == 720 && strcmp(s.output.camera, "side") == 0 &&
          s.output.log_rate_hz == 200.0);
    CHECK(s.nphases == 2);
    CHECK(strcmp(s.phases[0].name, "phase 1") == 0 && strcmp(s.phases[1].name, "phase 2") == 0);
    CHECK(s.phases[0].normative == 1 && s.phases[1].normative == 1);
    CHECK(s.phases[0].ramp_s == 1.5);     /* default 2 s, at most the phase's 1.5 s */
    CHECK(s.phases[1].ramp_s == 2.0);
    CHECK(s.phases[0].rest_s == 0.0 && s.phases[1].rest_s == 0.0);
    CHECK(strcmp(s.phases[0].where, "t.yaml:3:5") == 0);
    CHECK(strcmp(s.phases[1].where_knee, "t.yaml:5:5") == 0);
    CHECK(s.total_s == 11.5);
    kx_script_free(&s);
    /* The patient default comes from the spec (the model file's patient_default). */
    sp.patient_default.height = 1.55;
    sp.patient_default.limb_load = 1;
    const char *tiny = "session: x\nphases: [{cycles: 1, cycle_s: 2}]\n";
    CHECK(kx_script_load_buffer(tiny, strlen(tiny), "t.yaml", &sp, &s, err, sizeof err) == 0);
    CHECK(s.patient.height == 1.55 && s.patient.limb_load == 1);
    kx_script_free(&s);
    /* A limit given equal to the model's is exactly the model's. */
    CHECK(load_str("session: x\ndevice: {stroke_mm: [10, 100], knee_range_deg: [-5, 90], "
                   "max_force_N: 2500, max_knee_velocity_deg_s: 360}\n"
                   "phases: [{cycles: 1, cycle_s: 2, knee_deg: [-5, 90]}]\n", &s) == 0);
    CHECK(memcmp(&s.limits, &spec.limits, sizeof s.limits) == 0);
    CHECK(s.nphases == 1 && s.phases[0].knee_lo == spec.limits.knee_min &&
          s.phases[0].knee_hi == spec.limits.knee_max);
    kx_script_free(&s);
    /* Bounds accepted at their edges. */
    static char name128[200];
    memset(name128, 'n', 128);
    char buf[1024];
    snprintf(buf, sizeof buf,
             "session: %s\npatient: {height_m: 1.2, mass_kg: 200}\n"
             "output: {fps: 120, size: 4096x16, log_rate_hz: 1, camera: front}\n"
             "phases:\n  - {name: %s, cycles: 100000, cycle_s: 0.8, ramp_s: 80000}\n"
             "  - {duration_s: 6399.99, speed_kmh: 9, knee_deg: [89.999, 90]}\n", name128,
             name128);
    rc = load_str(buf, &s);
    CHECK(rc == 0);
    if (rc)
        fprintf(stderr, "%s\n", err);
    else {
        CHECK(strlen(s.name) == 128 && strlen(s.phases[0].name) == 128);
        CHECK(s.output.width == 4096 && s.output.height == 16);
        CHECK_NEAR(s.total_s, 86399.99, 1e-6);
        CHECK_NEAR(s.phases[1].cycle_s, 0.808, 1e-12);
    }
    kx_script_free(&s);
}

/* T = 0.52 + 0.72 / v, v = speed_kmh / 3.6. */
static void test_speed_mapping(void)
{
    static const double kmh[] = { 0.5, 1.0, 3.6, 4.5, 7.02, 9.0 };
    static const double T[] = { 0.52 + 0.72 * 3.6 / 0.5, 3.112, 1.24, 1.096, 0.52 + 0.72 / 1.95,
                                0.808 };
    for (size_t i = 0; i < sizeof kmh / sizeof kmh[0]; i++) {
        char buf[256];
        kx_script s;
        snprintf(buf, sizeof buf, "session: v\nphases:\n  - {duration_s: 30, speed_kmh: %.15g}\n",
                 kmh[i]);
        CHECK(load_str(buf, &s) == 0);
        if (s.nphases == 1) {
            CHECK(s.phases[0].speed_kind == KX_SPEED_KMH);
            CHECK(s.phases[0].speed_kmh == kmh[i]);
            CHECK_NEAR(s.phases[0].cycle_s, T[i], 1e-12);
            CHECK_NEAR(s.phases[0].cycles, 30.0 / T[i], 1e-9);
        }
        kx_script_free(&s);
    }
    /* cycles with speed_kmh: duration = cycles x T. */
    kx_script s;
    CHECK(load_str("session: v\nphases: [{cycles: 4, speed_kmh: 3.6}]\n", &s) == 0);
    CHECK(s.nphases == 1 && fabs(s.phases[0].duration - 4 * 1.24) < 1e-12);
    kx_script_free(&s);
}

static void test_steady(void)
{
    kx_script s;
    /* The first phase gets no ramp by default; later phases keep theirs. */
    CHECK(load_str("session: st\nsteady: true\nphases:\n  - {cycles: 2, cycle_s: 2}\n"
                   "  - {cycles: 2, cycle_s: 2.5, ramp_s: 3, rest_s: 0}\n"
                   "  - {cycles: 2, cycle_s: 2}\n", &s) == 0);
    CHECK(s.steady == 1 && s.nphases == 3);
    if (s.nphases == 3) {
        CHECK(s.phases[0].ramp_s == 0.0);
        CHECK(s.phases[1].ramp_s == 3.0);
        CHECK(s.phases[2].ramp_s == 2.0);
    }
    kx_script_free(&s);
    /* An explicit zero ramp on the first phase is fine. */
    CHECK(load_str("session: st\nsteady: true\nphases: [{cycles: 1, cycle_s: 2, ramp_s: 0}]\n",
                   &s) == 0);
    kx_script_free(&s);
    /* The same script without steady takes the default ramp and may rest. */
    CHECK(load_str("session: st\nphases: [{cycles: 2, cycle_s: 2, rest_s: 3}]\n", &s) == 0);
    CHECK(s.nphases == 1 && s.phases[0].ramp_s == 2.0 && s.phases[0].rest_s == 3.0);
    kx_script_free(&s);
    REFUSE("session: st\nsteady: true\nphases:\n  - {cycles: 2, cycle_s: 2, rest_s: 0.1}\n",
           "4:37", "phases[0].rest_s: steady: true keeps the motion on the periodic cycle");
    REFUSE("session: st\nsteady: true\nphases:\n  - {cycles: 2, cycle_s: 2, ramp_s: 0.5}\n",
           "4:37", "phases[0].ramp_s: steady: true starts the motion on the periodic cycle");
    /* steady given after the phases still applies (keys are unordered). */
    REFUSE("session: st\nphases:\n  - {cycles: 2, cycle_s: 2, ramp_s: 0.5}\nsteady: true\n",
           "3:37", "steady: true starts");
}

/* Every bad_*.yaml in tests/scripts: its first line says "# expect: L:C: text". */
static void test_corpus(void)
{
    DIR *d = opendir(SCRIPTS);
    struct dirent *e;
    int nfiles = 0;
    CHECK(d != NULL);
    if (!d)
        return;
    while ((e = readdir(d))) {
        char path[512], line[512], pre[1100], *txt;
        size_t len = strlen(e->d_name);
        FILE *f;
        kx_script s;
        if (strncmp(e->d_name, "bad_", 4) != 0 || len < 5 ||
            strcmp(e->d_name + len - 5, ".yaml") != 0)
            continue;
        nfiles++;
        snprintf(path, sizeof path, SCRIPTS "/%s", e->d_name);
        f = fopen(path, "rb");
        if (!f || !fgets(line, sizeof line, f) || strncmp(line, "# expect: ", 10) != 0) {
            CHECK(!"corpus file without '# expect: ' line");
            fprintf(stderr, "  %s\n", path);
            if (f)
                fclose(f);
            continue;
        }
        fclose(f);
        line[strcspn(line, "\r\n")] = '\0';
        txt = strchr(line + 10, ' ');          /* after "L:C:" */
        if (!txt) {
            CHECK(!"corpus expect line malformed");
            continue;
        }
        *txt++ = '\0';
        snprintf(pre, sizeof pre, "%s:%s", path, line + 10);   /* "path:L:C:" */
        int rc = kx_script_load(path, &spec, &s, err, sizeof err);
        kx_test_checks++;
        if (rc != KX_BAD_INPUT || strncmp(err, pre, strlen(pre)) != 0 || !strstr(err, txt) ||
            s.phases || s.text) {
            kx_test_failures++;
            fprintf(stderr, "%s: expected '%s ...%s', got rc %d: %s\n", path, pre, txt, rc,
                    rc ? err : "(accepted)");
        }
        kx_script_free(&s);
    }
    closedir(d);
    printf("bad corpus: %d files\n", nfiles);
    CHECK(nfiles >= 60);
}

/* Refusals that are easier to state inline, or generated. */
static void test_refusals(void)
{
    kx_script s;
    const char *ph = "phases:\n  - {cycles: 1, cycle_s: 2}\n";
    char buf[1024];

    /* Missing file, directory, binary garbage: refused with the file's name. */
    CHECK(kx_script_load(SCRIPTS "/no_such_script.yaml", &spec, &s, err, sizeof err) == KX_BAD_INPUT);
    CHECK(strstr(err, SCRIPTS "/no_such_script.yaml: cannot open") == err);
    CHECK(strstr(err, "No such file") != NULL);
    CHECK(kx_script_load(SCRIPTS, &spec, &s, err, sizeof err) == KX_BAD_INPUT);
    CHECK(strstr(err, SCRIPTS ": is a directory") == err);
    {
        char path[] = "/tmp/kx_test_script_XXXXXX";
        int fd = mkstemp(path);
        unsigned char junk[512];
        unsigned x = 12345;
        for (size_t i = 0; i < sizeof junk; i++) {
            x = x * 1103515245u + 12345u;
            junk[i] = (unsigned char)(x >> 16);
        }
        junk[7] = 0;
        CHECK(fd >= 0 && write(fd, junk, sizeof junk) == (ssize_t)sizeof junk);
        close(fd);
        CHECK(kx_script_load(path, &spec, &s, err, sizeof err) == KX_BAD_INPUT);
        CHECK(strncmp(err, path, strlen(path)) == 0);
        printf("binary garbage: %s\n", err);
        /* A NUL inside otherwise valid text, located. */
        static const char nul[] = "session: x\nphases:\n  - {cycles: 1,\0 cycle_s: 2}\n";
        CHECK(kx_script_load_buffer(nul, sizeof nul - 1, "t.yaml", &spec, &s, err,
                                    sizeof err) == KX_BAD_INPUT);
        CHECK(strncmp(err, "t.yaml:3:", 9) == 0);
        unlink(path);
    }
    /* Invalid UTF-8. */
    REFUSE("session: \xC3\x28\nphases:\n  - {cycles: 1, cycle_s: 2}\n", "1:10", "");

    /* 129-character names (ASCII; 128 is accepted in test_defaults). */
    char n129[130];
    memset(n129, 'q', 129);
    n129[129] = '\0';
    snprintf(buf, sizeof buf, "session: %s\n%s", n129, ph);
    REFUSE(buf, "1:10", "session: string too long (129 bytes, at most 128)");
    snprintf(buf, sizeof buf, "session: x\nphases:\n  - {name: \"%s\", cycles: 1, cycle_s: 2}\n",
             n129);
    REFUSE(buf, "3:12", "phases[0].name: string too long");
    /* Names: not empty, not null, no control characters. */
    REFUSE("session: \nphases: [{cycles: 1, cycle_s: 2}]\n", "1:9", "session: expected a string");
    REFUSE("session: ~\nphases: [{cycles: 1, cycle_s: 2}]\n", "1:10", "expected a string");
    REFUSE("session: \"a\\tb\"\nphases: [{cycles: 1, cycle_s: 2}]\n", "1:10", "control character");
    REFUSE("session: x\nphases: [{name: [a], cycles: 1, cycle_s: 2}]\n", "2:17",
           "phases[0].name: expected a string, got a sequence");

    /* Wrong types, more of them. */
    snprintf(buf, sizeof buf, "session: x\npatient: 3\n%s", ph);
    REFUSE(buf, "2:10", "patient: expected a mapping");
    snprintf(buf, sizeof buf, "session: x\ndevice: [1]\n%s", ph);
    REFUSE(buf, "2:9", "device: expected a mapping");
    snprintf(buf, sizeof buf, "session: x\noutput: on\n%s", ph);
    REFUSE(buf, "2:9", "output: expected a mapping");
    snprintf(buf, sizeof buf, "session: x\ndevice: {stroke_mm: 50}\n%s", ph);
    REFUSE(buf, "2:21", "device.stroke_mm: expected [low, high] in mm with low < high, got 50");
    snprintf(buf, sizeof buf, "session: x\ndevice: {stroke_mm: [50, x]}\n%s", ph);
    REFUSE(buf, "2:26", "device.stroke_mm[1]: expected a number, got x");
    snprintf(buf, sizeof buf, "session: x\ndevice: {stroke_mm: [60, 50]}\n%s", ph);
    REFUSE(buf, "2:21", "low < high");
    snprintf(buf, sizeof buf, "session: x\ndevice: {max_force_N: \"100\"}\n%s", ph);
    REFUSE(buf, "2:23", "device.max_force_N: expected a number");
    snprintf(buf, sizeof buf, "session: x\ndevice: {max_force_N: -5}\n%s", ph);
    REFUSE(buf, "2:23", "expected a force > 0 N, got -5");
    snprintf(buf, sizeof buf, "session: x\ndevice: {max_force_N: .nan}\n%s", ph);
    REFUSE(buf, "2:23", "device.max_force_N: expected a number");
    snprintf(buf, sizeof buf, "session: x\ndevice: {max_force_N: 1e999}\n%s", ph);
    REFUSE(buf, "2:23", "not finite");
    snprintf(buf, sizeof buf, "session: x\ndevice: {knee_range_deg: [-6, 90]}\n%s", ph);
    REFUSE(buf, "2:26", "loosens the model's knee range [-5, 90] deg");
    snprintf(buf, sizeof buf, "session: x\ndevice: {stroke_mm: [10, 100.5]}\n%s", ph);
    REFUSE(buf, "2:21", "loosens the model's stroke range [10, 100] mm");
    snprintf(buf, sizeof buf, "session: x\ngait: 3\n%s", ph);
    REFUSE(buf, "2:7", "unknown gait '3'");
    snprintf(buf, sizeof buf, "session: x\ngait: [cgm23]\n%s", ph);
    REFUSE(buf, "2:7", "gait: expected a string");
    snprintf(buf, sizeof buf, "session: x\noutput: {size: 1280}\n%s", ph);
    REFUSE(buf, "2:16", "output.size: expected \"WxH\"");
    snprintf(buf, sizeof buf, "session: x\noutput: {size: 01280x720}\n%s", ph);
    REFUSE(buf, "2:16", "output.size: expected \"WxH\"");
    snprintf(buf, sizeof buf, "session: x\noutput: {size: 1280x720x2}\n%s", ph);
    REFUSE(buf, "2:16", "output.size: expected \"WxH\"");
    snprintf(buf, sizeof buf, "session: x\noutput: {size: -1280x720}\n%s", ph);
    REFUSE(buf, "2:16", "output.size: expected \"WxH\"");
    snprintf(buf, sizeof buf, "session: x\noutput: {fps: 0}\n%s", ph);
    REFUSE(buf, "2:15", "output.fps: expected an integer in [1, 120], got 0");
    snprintf(buf, sizeof buf, "session: x\noutput: {log_rate_hz: 0.5}\n%s", ph);
    REFUSE(buf, "2:23", "output.log_rate_hz: expected a number in [1, 1000], got 0.5");
    REFUSE("session: x\nphases: [{cycles: 1, cycle_s: 2, knee_deg: [0, .inf]}]\n", "2:48",
           "phases[0].knee_deg[1]: expected a number");
    REFUSE("session: x\nphases: [{cycles: 1, cycle_s: 2, knee_deg: [30, 30]}]\n", "2:44",
           "low < high, got [30, 30]");
    REFUSE("session: x\nphases: [{cycles: 1, cycle_s: 2, knee_deg: {lo: 0}}]\n", "2:44",
           "expected [low, high] in degrees with low < high, got a mapping");
    REFUSE("session: x\nphases: [{cycles: 1, cycle_s: 2, knee_deg: [0, 90.5]}]\n", "2:44",
           "outside the device knee range [-5, 90] deg");
    REFUSE("session: x\nphases: [{cycles: 1, cycle_s: 2, ramp_s: .inf}]\n", "2:42",
           "phases[0].ramp_s: expected a number");
    REFUSE("session: x\nphases: [{cycles: 1, cycle_s: 2, rest_s: 86401}]\n", "2:42",
           "phases[0].rest_s: expected a number in [0, 86400], got 86401");
    REFUSE("session: x\nphases: [{duration_s: 86400.5, cycle_s: 2}]\n", "2:23",
           "phases[0].duration_s: expected a number in [0.01, 86400], got 86400.5");
    REFUSE("session: x\nphases: [{duration_s: 0, cycle_s: 2}]\n", "2:23", "[0.01, 86400], got 0");
    REFUSE("session: x\nphases: [{cycles: -1, cycle_s: 2}]\n", "2:19", "got -1");
    REFUSE("session: x\nphases: [{cycles: 1, cycle_s: -2}]\n", "2:31", "got -2");
    REFUSE("session: x\nphases: [{cycles: 1, cycle_s: 0x10}]\n", "2:31", "got 0x10");
    REFUSE("session: x\nphases: [{cycles: 1, cycle_s: 2}, {cycles: 2, cycle_s: 2, speed_kmh: 3}]\n",
           "2:70", "phases[1].speed_kmh: give exactly one speed");
    /* Anchors, aliases, merge keys. */
    REFUSE("session: &n x\nphases: [{cycles: 1, cycle_s: 2}]\n", "1:10", "anchor");
    REFUSE("base: &b {cycles: 1, cycle_s: 2}\nsession: x\nphases: [*b]\n", "1:7", "anchor");
    REFUSE("session: x\nphases: [{<<: {cycles: 1}, cycle_s: 2}]\n", "2:11", "unknown key '<<'");
    /* Duplicate keys inside flow and nested mappings. */
    REFUSE("session: x\npatient: {mass_kg: 70, mass_kg: 80}\n"
           "phases: [{cycles: 1, cycle_s: 2}]\n", "2:24", "duplicate");
    /* The session is at most 24 h: cycles x cycle_s. */
    REFUSE("session: x\nphases: [{cycles: 5000, cycle_s: 20}]\n", "2:10",
           "phases[0]: the session is 100000 s long");

    /* 10,001 phases refused, 10,000 accepted. */
    size_t cap = 64 + 40 * 10001;
    char *big = malloc(cap), *p = big;
    p += sprintf(p, "session: big\nphases:\n");
    for (int i = 0; i < 10001; i++)
        p += sprintf(p, "  - {cycles: 1, cycle_s: 1}\n");
    REFUSE(big, "3:3", "phases: expected 1 to 10000 items, got 10001");
    big[strlen(big) - strlen("  - {cycles: 1, cycle_s: 1}\n")] = '\0';
    CHECK(load_str(big, &s) == 0);
    CHECK(s.nphases == 10000 && s.total_s == 10000.0);
    CHECK(s.nphases == 10000 && strcmp(s.phases[9999].name, "phase 10000") == 0);
    CHECK(s.nphases == 10000 && strcmp(s.phases[9999].where, "t.yaml:10002:5") == 0);
    kx_script_free(&s);
    free(big);
    /* A failed load leaves the struct safe to free twice. */
    REFUSE("session: x\nphases: [{cycles: 1, cycle_s: 2}, {cycles: 1}]\n", "2:35",
           "phases[1]: missing the speed");
}

/* A CSV gait path resolved against the script's directory. */
static void test_gait_csv(void)
{
    kx_script s;
    int rc = kx_script_load(SCRIPTS "/good_gait_csv.yaml", &spec, &s, err, sizeof err);
    CHECK(rc == 0);
    if (rc) {
        fprintf(stderr, "%s\n", err);
        return;
    }
    CHECK(s.gait_is_file == 1);
    CHECK(strcmp(s.gait, SCRIPTS "/knee_sine.csv") == 0);
    rc = kx_script_load_gait(&s, NULL, &curve2, err, sizeof err);
    CHECK(rc == 0);
    if (rc)
        fprintf(stderr, "%s\n", err);
    CHECK_NEAR(curve2.fmin, 5 * KX_DEG, 0.05 * KX_DEG);
    CHECK_NEAR(curve2.fmax, 55 * KX_DEG, 0.05 * KX_DEG);
    kx_script_free(&s);
    /* From a buffer, relative to the current directory (the repo root). */
    CHECK(load_str("session: x\ngait: tests/scripts/knee_sine.csv\n"
                   "phases: [{cycles: 1, cycle_s: 2}]\n", &s) == 0);
    CHECK(s.gait_is_file == 1 && strcmp(s.gait, "tests/scripts/knee_sine.csv") == 0);
    kx_script_free(&s);
    /* The same name relative to tests/scripts does not exist from the root. */
    REFUSE("session: x\ngait: knee_sine.csv\nphases: [{cycles: 1, cycle_s: 2}]\n", "2:7",
           "gait file 'knee_sine.csv'");
    REFUSE("session: x\ngait: tests/scripts\nphases: [{cycles: 1, cycle_s: 2}]\n", "2:7",
           "is a directory");
    /* Every built-in name is accepted as a built-in. */
    static const char *const names[] = { "cgm23", "schwartz2008_veryslow", "schwartz2008_slow",
                                         "schwartz2008_free", "schwartz2008_fast",
                                         "schwartz2008_veryfast" };
    for (size_t i = 0; i < 6; i++) {
        char buf[256];
        snprintf(buf, sizeof buf, "session: x\ngait: %s\nphases: [{cycles: 1, cycle_s: 2}]\n",
                 names[i]);
        CHECK(load_str(buf, &s) == 0 && s.gait_is_file == 0 && strcmp(s.gait, names[i]) == 0);
        kx_script_free(&s);
    }
}

/* kx_script_paper equals sessions/examples/paper.yaml, byte for byte and in values. */
static void test_paper(void)
{
    kx_script a, b;
    CHECK(kx_script_paper(&spec, &a, err, sizeof err) == 0);
    CHECK(kx_script_load(EXAMPLES "/paper.yaml", &spec, &b, err, sizeof err) == 0);
    CHECK(same_values(&a, &b));
    CHECK(a.text_len == b.text_len && a.text && b.text && memcmp(a.text, b.text, a.text_len) == 0);
    CHECK(strcmp(a.name, "paper") == 0 && a.steady == 1 && a.nphases == 1);
    CHECK(a.patient.height == 1.70 && a.patient.mass == 72.0 && a.patient.limb_load == 0);
    if (a.nphases == 1) {
        CHECK(a.phases[0].cycles == 1.0 && a.phases[0].cycle_s == 2.8);
        CHECK(a.phases[0].duration == 2.8 && a.phases[0].normative == 1);
        CHECK(a.phases[0].ramp_s == 0.0 && a.phases[0].rest_s == 0.0);
    }
    CHECK(a.total_s == 2.8);
    kx_script_free(&a);
    kx_script_free(&b);
}

/* ------------------------------------------------------------------ */
/* kx_script_check                                                     */
/* ------------------------------------------------------------------ */

/* Loads the model for a script's patient. */
static int model_for(const kx_script *s, kx_model *m)
{
    if (kx_assets_load_model(KX_ASSET_DIR, &s->patient, NULL, m, err, sizeof err)) {
        fprintf(stderr, "model: %s\n", err);
        return -1;
    }
    return 0;
}

static void test_examples(void)
{
    static const char *const files[] = { "paper.yaml", "first_session.yaml", "progression.yaml",
                                         "safety_demo.yaml", "short_demo.yaml" };
    kx_model_spec fspec;
    kx_model m0;
    /* The model file's spec (the source of truth at run time). */
    CHECK(kx_assets_load_model(KX_ASSET_DIR, NULL, &fspec, &m0, err, sizeof err) == 0);
    kx_model_free(&m0);
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        char path[256];
        kx_script s;
        kx_model m;
        snprintf(path, sizeof path, EXAMPLES "/%s", files[i]);
        int rc = kx_script_load(path, &fspec, &s, err, sizeof err);
        CHECK(rc == 0);
        if (rc) {
            fprintf(stderr, "%s\n", err);
            continue;
        }
        if (model_for(&s, &m) == 0) {
            rc = kx_script_load_gait(&s, KX_ASSET_DIR, &curve2, err, sizeof err);
            CHECK(rc == 0);
            if (rc == 0)
                rc = kx_script_check(&s, &m, &curve2, err, sizeof err);
            CHECK(rc == 0);
            if (rc)
                fprintf(stderr, "%s: %s\n", path, err);
            double vmax = 0;
            for (int k = 0; k < s.nphases; k++) {
                CHECK(s.phases[k].knee_lo < s.phases[k].knee_hi);
                vmax = fmax(vmax, kx_script_phase_peak_velocity(&s.phases[k], &curve2));
            }
            printf("%-20s %-14s %5d phases %8.1f s  peak knee velocity %.0f deg/s\n", files[i],
                   s.name, s.nphases, s.total_s, vmax / KX_DEG);
            CHECK(vmax < s.limits.knee_vel_max);
            kx_model_free(&m);
        }
        if (strcmp(files[i], "progression.yaml") == 0) {
            CHECK(s.total_s <= 600.0);
            CHECK(s.nphases == 4);
            static const double T[] = { 3.5, 3.0, 2.6, 2.2 }, hi[] = { 40, 50, 58, 65 };
            int rests = 0;
            for (int k = 0; k < s.nphases && k < 4; k++) {
                CHECK(s.phases[k].cycle_s == T[k]);
                CHECK_NEAR(s.phases[k].knee_hi, hi[k] * KX_DEG, 1e-12);
                rests += s.phases[k].rest_s > 0;
            }
            CHECK(rests >= 1);
        }
        if (strcmp(files[i], "short_demo.yaml") == 0)
            CHECK(s.total_s >= 15 && s.total_s <= 25);
        if (strcmp(files[i], "first_session.yaml") == 0) {
            CHECK(s.patient.limb_load == 1 && s.nphases == 3);
            CHECK(s.total_s <= 15 * 60.0);
        }
        if (strcmp(files[i], "safety_demo.yaml") == 0) {
            CHECK(s.patient.limb_load == 1);
            CHECK(s.limits.force_max < fspec.limits.force_max);
        }
        kx_script_free(&s);
    }
}

/* The safety demo's force limit lies between the force at rest and the peak
** of the reference dynamics (the numbers in the file's comment). */
static void test_safety_margin(void)
{
    kx_script s;
    kx_model m;
    if (kx_script_load(EXAMPLES "/safety_demo.yaml", &spec, &s, err, sizeof err) != 0 ||
        model_for(&s, &m) != 0) {
        CHECK(!"safety_demo.yaml loads");
        return;
    }
    const kx_phase *ph = &s.phases[0];
    double q[KX_NQ], peak = 0, rest;
    kx_pose pose;
    kx_ref_out o;
    int ok = 1;
    for (int k = 0; k <= 1000 && ok; k++) {
        double th, thd, thdd;
        kx_gait_scaled_at_time(&cgm, ph->cycle_s * k / 1000.0, ph->cycle_s, ph->knee_lo,
                               ph->knee_hi, &th, &thd, &thdd);
        ok = kx_ref_at_knee(&m, th, thd, thdd, k ? q : NULL, &pose, &o, err, sizeof err) == 0;
        memcpy(q, pose.q, sizeof q);
        peak = fmax(peak, fabs(o.actuator_force));
    }
    CHECK(ok);
    kx_gait_scaled(&cgm, 0.0, ph->knee_lo, ph->knee_hi, &rest, NULL, NULL);
    CHECK(kx_ref_at_knee(&m, rest, 0, 0, NULL, &pose, &o, err, sizeof err) == 0);
    printf("safety demo: limit %.0f N, force at rest %.1f N, peak %.1f N\n", s.limits.force_max,
           o.actuator_force, peak);
    CHECK(s.limits.force_max < 0.7 * peak);
    CHECK(s.limits.force_max > 3 * fabs(o.actuator_force));
    kx_model_free(&m);
    kx_script_free(&s);
}

static void test_check(void)
{
    kx_script s;
    kx_model m;
    kx_patient pd = spec.patient_default;
    if (kx_assets_load_model(KX_ASSET_DIR, &pd, NULL, &m, err, sizeof err)) {
        CHECK(!"model loads");
        fprintf(stderr, "%s\n", err);
        return;
    }
    /* Normative resolved to the curve's extrema; given ranges kept. */
    CHECK(load_str("session: x\nphases:\n  - {cycles: 1, cycle_s: 2}\n"
                   "  - {cycles: 1, cycle_s: 2, knee_deg: [0, 60]}\n", &s) == 0);
    CHECK(kx_script_check(&s, &m, &cgm, err, sizeof err) == 0);
    CHECK(s.phases[0].normative == 1 && s.phases[0].knee_lo == cgm.fmin &&
          s.phases[0].knee_hi == cgm.fmax);
    CHECK(s.phases[1].normative == 0 && s.phases[1].knee_hi == 60 * KX_DEG);
    /* Peak velocity: exact bound against a dense sampling. */
    double vb = kx_script_phase_peak_velocity(&s.phases[1], &cgm), vs = 0;
    for (int k = 0; k < 20000; k++) {
        double th, thd, thdd;
        kx_gait_scaled_at_time(&cgm, 2.0 * k / 20000.0, 2.0, 0, 60 * KX_DEG, &th, &thd, &thdd);
        vs = fmax(vs, fabs(thd));
    }
    CHECK(vb >= vs - 1e-12 && vb <= vs * 1.001);
    /* Scaling the range or halving the cycle time scales the peak velocity. */
    kx_phase ph2 = s.phases[1];
    ph2.cycle_s = 1.0;
    CHECK_NEAR(kx_script_phase_peak_velocity(&ph2, &cgm), 2 * vb, 1e-9);
    ph2.knee_hi = 30 * KX_DEG;
    CHECK_NEAR(kx_script_phase_peak_velocity(&ph2, &cgm), vb, 1e-9);
    kx_script_free(&s);
    /* Unresolved normative: the curve's own range. */
    CHECK(load_str("session: x\nphases: [{cycles: 1, cycle_s: 2}]\n", &s) == 0);
    double vn = kx_script_phase_peak_velocity(&s.phases[0], &cgm), vc, ac;
    kx_gait_rate_bounds(&cgm, 2.0, cgm.fmin, cgm.fmax, &vc, &ac);
    CHECK(vn == vc && vn > 0);
    kx_script_free(&s);

    /* A normative range outside a tightened device knee range: at load it is
    ** unknown, the check refuses it at the phase (knee_deg absent). */
    CHECK(load_str("session: x\ndevice: {knee_range_deg: [5, 90]}\n"
                   "phases:\n  - {name: walk, cycles: 1, cycle_s: 2}\n", &s) == 0);
    CHECK(kx_script_check(&s, &m, &cgm, err, sizeof err) == -1);
    CHECK(strstr(err, "t.yaml:4:5: phase 'walk': the knee range [2.66, 65.17] deg (normative") ==
          err);
    CHECK(strstr(err, "outside the device knee range [5, 90] deg") != NULL);
    kx_script_free(&s);
    /* ... and at knee_deg when it says normative. */
    CHECK(load_str("session: x\ndevice: {knee_range_deg: [-5, 60]}\n"
                   "phases:\n  - {name: walk, cycles: 1, cycle_s: 2, knee_deg: normative}\n",
                   &s) == 0);
    CHECK(kx_script_check(&s, &m, &cgm, err, sizeof err) == -1);
    CHECK(strstr(err, "t.yaml:4:51: phase 'walk'") == err);
    kx_script_free(&s);

    /* The stroke limits: the knee flexes as S1 shortens; a script whose
    ** stroke range starts at 55 mm cannot reach a high flexion. */
    kx_pose pose;
    CHECK(kx_kin_solve_knee(&m, 0.0, NULL, &pose, err, sizeof err) == 0);
    double s1_0 = pose.q[KX_Q_S1];
    CHECK(kx_kin_solve_knee(&m, 60 * KX_DEG, NULL, &pose, err, sizeof err) == 0);
    double s1_60 = pose.q[KX_Q_S1];
    printf("S1 at knee 0: %.2f mm, at 60 deg: %.2f mm\n", s1_0 * 1e3, s1_60 * 1e3);
    CHECK(s1_60 < s1_0);
    CHECK(load_str("session: x\ndevice: {stroke_mm: [55, 100]}\n"
                   "phases:\n  - {name: low, cycles: 1, cycle_s: 2, knee_deg: [0, 20]}\n"
                   "  - {name: high, cycles: 1, cycle_s: 2,\n     knee_deg: [0, 60]}\n",
                   &s) == 0);
    CHECK(kx_script_check(&s, &m, &cgm, err, sizeof err) == -1);
    printf("stroke refusal: %s\n", err);
    CHECK(strstr(err, "t.yaml:6:16: phase 'high': knee ") == err);
    CHECK(strstr(err, "out of the mechanism's reach") != NULL);
    CHECK(strstr(err, "outside the script's stroke limits [55, 100] mm") != NULL);
    /* The angle named is the first one of the 0.5-degree sweep past the limit. */
    double th_bad = atof(strstr(err, "knee ") + 5) * KX_DEG;
    CHECK(kx_kin_solve_knee(&m, th_bad, NULL, &pose, err, sizeof err) == 0);
    CHECK(pose.q[KX_Q_S1] < 0.055);
    CHECK(kx_kin_solve_knee(&m, th_bad - 0.5 * KX_DEG, NULL, &pose, err, sizeof err) == 0);
    CHECK(pose.q[KX_Q_S1] >= 0.055);
    kx_script_free(&s);

    /* The kinematics' own refusal (its reason in the message): a model whose
    ** stroke ends at 52 mm, and a script loaded against the same limits. */
    kx_model m2 = m;                       /* shallow: shares the meshes, never freed */
    kx_model_spec sp2 = spec;
    m2.limits.stroke_min = sp2.limits.stroke_min = 0.052;
    const char *wide = "session: x\nphases:\n  - {name: wide, cycles: 1, cycle_s: 2, "
                       "knee_deg: [0, 70]}\n";
    CHECK(kx_script_load_buffer(wide, strlen(wide), "t.yaml", &sp2, &s, err, sizeof err) == 0);
    CHECK(kx_script_check(&s, &m2, &cgm, err, sizeof err) == -1);
    printf("kinematics refusal: %s\n", err);
    CHECK(strstr(err, "t.yaml:3:51: phase 'wide': knee ") == err);
    CHECK(strstr(err, "cannot be reached") != NULL || strstr(err, "stroke") != NULL);
    /* A script looser than the model it is checked against is refused. */
    kx_script_free(&s);
    CHECK(load_str("session: x\nphases: [{cycles: 1, cycle_s: 2}]\n", &s) == 0);
    CHECK(kx_script_check(&s, &m2, &cgm, err, sizeof err) == -1);
    CHECK(strstr(err, "looser than the model's") != NULL);
    kx_script_free(&s);

    /* The whole device range is reachable with the shipped model. */
    CHECK(load_str("session: x\nphases: [{cycles: 1, cycle_s: 2, knee_deg: [-5, 90]}]\n", &s) == 0);
    CHECK(kx_script_check(&s, &m, &cgm, err, sizeof err) == 0);
    kx_script_free(&s);

    /* 10,000 phases of a few distinct ranges check quickly (memo). */
    char *big = malloc(64 + 60 * 10000), *p = big;
    p += sprintf(p, "session: big\nphases:\n");
    for (int i = 0; i < 10000; i++)
        p += sprintf(p, "  - {cycles: 1, cycle_s: 1, knee_deg: [0, %d]}\n", 40 + i % 5);
    CHECK(load_str(big, &s) == 0);
    CHECK(kx_script_check(&s, &m, &cgm, err, sizeof err) == 0);
    kx_script_free(&s);
    free(big);
    kx_model_free(&m);
}

int main(void)
{
    kx_script full;
    kx_model_spec_default(&spec);
    if (kx_gait_builtin(KX_ASSET_DIR, "cgm23", &cgm, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    test_full(&full);
    test_variants(&full);
    kx_script_free(&full);
    test_defaults();
    test_speed_mapping();
    test_steady();
    test_corpus();
    test_refusals();
    test_gait_csv();
    test_paper();
    test_check();
    test_examples();
    test_safety_margin();
    return TEST_DONE();
}
