/* test_study — study files: levels of each kind, grid and rows order,
** populations, refusals with locations, the variant count limit. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kx_test.h"
#include "kx_study.h"

static char err[2048];
static kx_study st;

static int load(const char *y)
{
    kx_study_free(&st);
    return kx_study_load_buffer(y, strlen(y), "dir/s.yaml", &st, err, sizeof err);
}

int main(void)
{
    kx_override ov[2 * KX_STUDY_MAX_FACTORS];
    /* grid: the last factor varies fastest; range levels evenly spaced, ends exact */
    CHECK(load("study: g\nbase: b.yaml\nfactors:\n"
               "  - {key: patient.limb_load, values: [true, false]}\n"
               "  - {key: 'phases[1].speed_kmh', range: {from: 1, to: 3, steps: 5}}\n") == 0);
    CHECK(st.nvariants == 10 && st.nf == 2 && !st.rows);
    CHECK(!strcmp(st.base, "dir/b.yaml"));                /* relative to the study file */
    CHECK(kx_study_variant(&st, 1, ov) == 2);
    CHECK(!strcmp(ov[0].path, "patient.limb_load") && !strcmp(ov[0].value, "true"));
    CHECK(!strcmp(ov[1].path, "phases[1].speed_kmh") && !strcmp(ov[1].value, "1"));
    kx_study_variant(&st, 2, ov);
    CHECK(!strcmp(ov[0].value, "true") && !strcmp(ov[1].value, "1.5"));
    kx_study_variant(&st, 10, ov);
    CHECK(!strcmp(ov[0].value, "false") && !strcmp(ov[1].value, "3"));
    CHECK(kx_study_level(&st, 7, 0) == 1 && kx_study_level(&st, 7, 1) == 1);
    CHECK(st.nout == 4 && !strcmp(st.out[0], "peak_force_N"));

    /* rows: zipped; values keep their text (quoted ones stay strings), lists as flow */
    CHECK(load("study: r\nbase: /abs/b.yaml\ncombine: rows\nfactors:\n"
               "  - {key: patient.mass_kg, values: [60, 80.5]}\n"
               "  - {key: 'phases[0].knee_deg', values: [[0, 40], [5, 50]]}\n"
               "  - {key: session, values: ['a b', \"it's\"]}\n"
               "outputs: [margin_N, rms_force_N]\n") == 0);
    CHECK(st.nvariants == 2 && st.rows && !strcmp(st.base, "/abs/b.yaml"));
    kx_study_variant(&st, 2, ov);
    CHECK(!strcmp(ov[0].value, "80.5") && !strcmp(ov[1].value, "[5, 50]"));
    CHECK(!strcmp(ov[2].value, "'it''s'"));
    CHECK(st.nout == 2 && !strcmp(st.out[1], "rms_force_N"));

    /* samples: reproducible from the seed, inside a uniform range */
    const char *sy = "study: s\nbase: b.yaml\nfactors:\n"
                     "  - {key: patient.height_m, samples: {n: 200, seed: 7, uniform: [1.5, 2.0]}}\n";
    CHECK(load(sy) == 0 && st.nvariants == 200);
    char first[KX_OVERRIDE_VALUE_MAX];
    kx_study_variant(&st, 1, ov);
    snprintf(first, sizeof first, "%s", ov[0].value);
    double lo = 9, hi = 0;
    for (size_t v = 1; v <= 200; v++) {
        kx_study_variant(&st, v, ov);
        double h = atof(ov[0].value);
        if (h < lo) lo = h;
        if (h > hi) hi = h;
    }
    CHECK(lo >= 1.5 && hi <= 2.0 && lo < 1.53 && hi > 1.97);
    CHECK(load(sy) == 0);
    kx_study_variant(&st, 1, ov);
    CHECK(!strcmp(first, ov[0].value));
    /* normal samples: mean and spread near the given ones */
    CHECK(load("study: n\nbase: b.yaml\nfactors:\n"
               "  - {key: patient.mass_kg, samples: {n: 4000, seed: 3, normal: {mean: 75, sd: 10}}}\n") == 0);
    double s1 = 0, s2 = 0;
    for (size_t v = 1; v <= 4000; v++) {
        kx_study_variant(&st, v, ov);
        double m = atof(ov[0].value);
        s1 += m;
        s2 += m * m;
    }
    double mean = s1 / 4000, sd = sqrt(s2 / 4000 - mean * mean);
    CHECK_NEAR(mean, 75, 0.6);
    CHECK_NEAR(sd, 10, 0.6);

    /* population: two keys per level, mass = BMI h^2 with BMI within mean +- 2.5 sd */
    CHECK(load("study: p\nbase: b.yaml\nfactors:\n"
               "  - population: {n: 300, seed: 1, height_m: [1.5, 2.0], bmi_mean: 26, bmi_sd: 4}\n"
               "  - {key: patient.limb_load, values: [true, false]}\n") == 0);
    CHECK(st.nvariants == 600 && st.f[0].nkeys == 2);
    double corr_n = 0, sh = 0, sm = 0, shh = 0, smm = 0, shm = 0;
    for (size_t v = 1; v <= 600; v += 2) {
        CHECK(kx_study_variant(&st, v, ov) == 3);
        CHECK(!strcmp(ov[0].path, "patient.height_m") && !strcmp(ov[1].path, "patient.mass_kg"));
        double h = atof(ov[0].value), m = atof(ov[1].value), bmi = m / (h * h);
        CHECK(bmi > 26 - 10 - 0.1 && bmi < 26 + 10 + 0.1);
        sh += h; sm += m; shh += h * h; smm += m * m; shm += h * m; corr_n++;
    }
    double cov = shm / corr_n - sh / corr_n * sm / corr_n;
    double r = cov / sqrt((shh / corr_n - sh * sh / corr_n / corr_n) *
                          (smm / corr_n - sm * sm / corr_n / corr_n));
    CHECK(r > 0.2);                    /* taller patients are heavier */

    /* refusals, with the location */
    CHECK(load("study: x\nbase: b.yaml\nfactors:\n  - {key: a, values: [1], range: {from: 1, to: 2, steps: 2}}\n") != 0
          && strstr(err, "dir/s.yaml:4:5") && strstr(err, "exactly one of"));
    CHECK(load("study: x\nbase: b.yaml\nfactors:\n  - {key: 'a..b', values: [1]}\n") != 0 &&
          strstr(err, "not a key path"));
    CHECK(load("study: x\nbase: b.yaml\nfactors:\n  - {key: a, range: {from: 2, to: 1, steps: 3}}\n") != 0 &&
          strstr(err, "must be above"));
    CHECK(load("study: x\nbase: b.yaml\nfactors:\n  - {key: a, range: {from: 1, to: 2, steps: 1}}\n") != 0);
    CHECK(load("study: x\nbase: b.yaml\ncombine: rows\nfactors:\n  - {key: a, values: [1, 2]}\n"
               "  - {key: b, values: [1]}\n") != 0 && strstr(err, "same number of levels"));
    CHECK(load("study: x\nbase: b.yaml\nfactors:\n  - {key: a, values: [1]}\n  - {key: a, values: [2]}\n") != 0 &&
          strstr(err, "earlier factor"));
    CHECK(load("study: x\nbase: b.yaml\nfactors:\n  - {key: patient.mass_kg, values: [1]}\n"
               "  - population: {n: 2, seed: 1, height_m: [1.5, 2], bmi_mean: 25, bmi_sd: 3}\n") != 0 &&
          strstr(err, "earlier factor"));
    CHECK(load("study: x\nbase: b.yaml\nfactors:\n  - {key: a, values: [1]}\noutputs: [peak_forse_N]\n") != 0 &&
          strstr(err, "unknown output 'peak_forse_N'"));
    CHECK(load("study: x\nbase: b.yaml\nfactors:\n  - {key: a, values: [1]}\nfactor: []\n") != 0 &&
          strstr(err, "unknown key 'factor'"));
    CHECK(load("study: x\nbase: b.yaml\nfactors:\n"
               "  - {key: a, range: {from: 0, to: 1, steps: 1000}}\n"
               "  - {key: b, range: {from: 0, to: 1, steps: 1000}}\n"
               "  - {key: c, values: [1, 2]}\n") != 0 && strstr(err, "2000000 variants"));
    CHECK(load("study: x\nbase: b.yaml\nfactors:\n"
               "  - {key: a, range: {from: 0, to: 1, steps: 1000}}\n"
               "  - {key: b, range: {from: 0, to: 1, steps: 1000}}\n") == 0 &&
          st.nvariants == 1000000);
    kx_study_variant(&st, 1000000, ov);
    CHECK(!strcmp(ov[0].value, "1") && !strcmp(ov[1].value, "1"));
    kx_study_free(&st);
    return TEST_DONE();
}
