/*
** kx_study — study files (see kx_study.h and studies/README.md).
*/
#include "kx_study.h"
#include "kx_path.h"
#include "kx_base.h"
#include "kx_bounds.h"
#include "kx_study_cols.h"
#include "kx_yaml.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- a portable random stream (splitmix64), so a seed means the same
** samples on every machine ---- */

static uint64_t next_u64(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* Uniform in (0, 1). */
static double uniform01(uint64_t *s) { return ((double)(next_u64(s) >> 11) + 0.5) / 9007199254740992.0; }

/* Standard normal (Box-Muller, one of the pair). */
static double normal01(uint64_t *s)
{
    double u1 = uniform01(s), u2 = uniform01(s);
    return sqrt(-2.0 * log(u1)) * cos(2.0 * KX_PI * u2);
}

/* ---- helpers ---- */

static int set_text(kx_study_factor *f, size_t lev, int k, const char *t)
{
    char *c = strdup(t);
    if (!c) return -1;
    f->text[lev * (size_t)f->nkeys + (size_t)k] = c;
    return 0;
}

static int alloc_levels(kx_study_factor *f, size_t n)
{
    f->nlev = n;
    f->text = calloc(n * (size_t)f->nkeys, sizeof *f->text);
    return f->text ? 0 : -1;
}

/* A scalar (any plain or quoted scalar: its text as written) or a flow list
** of scalars, as YAML text. */
static int value_text(const kx_yaml_node *n, char *buf, size_t bufsz, char *err, size_t errsz)
{
    if (n->kind == KX_YAML_SCALAR) {
        if (n->len == 0) return kx_yaml_error(n, err, errsz, "an empty value");
        if (n->len + 3 > bufsz) return kx_yaml_error(n, err, errsz, "value too long");
        if (n->plain) {
            snprintf(buf, bufsz, "%s", n->str);
        } else {                /* keep it a string: single-quoted */
            size_t p = 0;
            buf[p++] = '\'';
            for (size_t i = 0; i < n->len && p + 3 < bufsz; i++) {
                if (n->str[i] == '\'') buf[p++] = '\'';
                buf[p++] = n->str[i];
            }
            buf[p++] = '\'';
            buf[p] = 0;
        }
        return 0;
    }
    if (n->kind == KX_YAML_SEQUENCE) {
        size_t p = 0;
        p += (size_t)snprintf(buf, bufsz, "[");
        for (size_t i = 0; i < n->n; i++) {
            const kx_yaml_node *c = n->child[i];
            if (c->kind != KX_YAML_SCALAR || !c->plain)
                return kx_yaml_error(c, err, errsz, "a list value holds plain values only");
            if (p + c->len + 4 > bufsz) return kx_yaml_error(n, err, errsz, "value too long");
            p += (size_t)snprintf(buf + p, bufsz - p, "%s%s", i ? ", " : "", c->str);
        }
        snprintf(buf + p, bufsz - p, "]");
        return 0;
    }
    return kx_yaml_error(n, err, errsz, "a value is a scalar or a list of scalars");
}

static int parse_key(const kx_yaml_node *map, char *key, char *err, size_t errsz)
{
    char e2[600];
    if (kx_yaml_get_string(map, "key", KX_OVERRIDE_PATH_MAX - 1, NULL, key,
                           KX_OVERRIDE_PATH_MAX, err, errsz) != 0)
        return -1;
    char arg[KX_OVERRIDE_PATH_MAX + 4];
    snprintf(arg, sizeof arg, "%s=0", key);
    kx_override o;
    if (kx_override_parse(arg, &o, e2, sizeof e2) != 0)
        return kx_yaml_error(kx_yaml_map_find(map, "key"), err, errsz,
                             "not a key path (e.g. patient.mass_kg, phases[1].speed_kmh): %s",
                             key);
    return 0;
}

static int parse_factor(const kx_yaml_node *fm, kx_study_factor *f, char *err, size_t errsz)
{
    static const char *const keys[] = { "key", "values", "range", "samples", "population", NULL };
    if (kx_yaml_map_check_keys(fm, keys, NULL, err, errsz) != 0) return -1;
    kx_yaml_where(fm, f->where, sizeof f->where);
    const kx_yaml_node *vals = kx_yaml_map_find(fm, "values");
    const kx_yaml_node *rng = kx_yaml_map_find(fm, "range");
    const kx_yaml_node *smp = kx_yaml_map_find(fm, "samples");
    const kx_yaml_node *pop = kx_yaml_map_find(fm, "population");
    int kinds = !!vals + !!rng + !!smp + !!pop;
    if (kinds != 1)
        return kx_yaml_error(fm, err, errsz, "give exactly one of values, range, samples, "
                             "population (got %d)", kinds);
    char buf[KX_OVERRIDE_VALUE_MAX];
    if (pop) {
        /* Height uniform in [lo, hi]; mass = BMI x height^2, BMI normal
        ** (mean, sd) restricted to mean +- 2.5 sd (drawn again outside). */
        static const char *const pk[] = { "n", "seed", "height_m", "bmi_mean", "bmi_sd", NULL };
        if (kx_yaml_map_find(fm, "key"))
            return kx_yaml_error(kx_yaml_map_find(fm, "key"), err, errsz,
                                 "a population sets patient.height_m and patient.mass_kg: no key");
        if (kx_yaml_expect_mapping(pop, NULL, err, errsz) ||
            kx_yaml_map_check_keys(pop, pk, NULL, err, errsz))
            return -1;
        long n, seed;
        double hlo, hhi, bm, bs;
        if (kx_yaml_get_int(pop, "n", 1, KX_STUDY_MAX_LEVELS, 0, 0, &n, err, errsz) ||
            kx_yaml_get_int(pop, "seed", 0, 2147483647L, 0, 0, &seed, err, errsz) ||
            kx_yaml_get_range(pop, "height_m", kx_bound_get(KX_BOUND_HEIGHT_M)->lo,
                              kx_bound_get(KX_BOUND_HEIGHT_M)->hi, &hlo, &hhi, err, errsz) ||
            kx_yaml_get_number(pop, "bmi_mean", 10, 60, 0, 0, &bm, err, errsz) ||
            kx_yaml_get_number(pop, "bmi_sd", 0, 20, 0, 0, &bs, err, errsz))
            return -1;
        f->nkeys = 2;
        snprintf(f->key[0], sizeof f->key[0], "patient.height_m");
        snprintf(f->key[1], sizeof f->key[1], "patient.mass_kg");
        if (alloc_levels(f, (size_t)n)) goto oom;
        uint64_t s = (uint64_t)seed;
        for (long i = 0; i < n; i++) {
            double h = hlo + (hhi - hlo) * uniform01(&s);
            double z;
            do z = normal01(&s); while (fabs(z) > 2.5);
            double m = (bm + bs * z) * h * h;
            snprintf(buf, sizeof buf, "%.3f", h);
            if (set_text(f, (size_t)i, 0, buf)) goto oom;
            snprintf(buf, sizeof buf, "%.1f", m);
            if (set_text(f, (size_t)i, 1, buf)) goto oom;
        }
        return 0;
    }
    f->nkeys = 1;
    if (parse_key(fm, f->key[0], err, errsz)) return -1;
    if (vals) {
        if (kx_yaml_expect_sequence(vals, NULL, 1, KX_STUDY_MAX_LEVELS, err, errsz)) return -1;
        if (alloc_levels(f, vals->n)) goto oom;
        for (size_t i = 0; i < vals->n; i++) {
            if (value_text(vals->child[i], buf, sizeof buf, err, errsz)) return -1;
            if (set_text(f, i, 0, buf)) goto oom;
        }
        return 0;
    }
    if (rng) {
        static const char *const rk[] = { "from", "to", "steps", NULL };
        double a, b;
        long n;
        if (kx_yaml_expect_mapping(rng, NULL, err, errsz) ||
            kx_yaml_map_check_keys(rng, rk, NULL, err, errsz) ||
            kx_yaml_get_number(rng, "from", -1e9, 1e9, 0, 0, &a, err, errsz) ||
            kx_yaml_get_number(rng, "to", -1e9, 1e9, 0, 0, &b, err, errsz) ||
            kx_yaml_get_int(rng, "steps", 2, KX_STUDY_MAX_LEVELS, 0, 0, &n, err, errsz))
            return -1;
        if (!(b > a))
            return kx_yaml_error(rng, err, errsz, "to (%g) must be above from (%g)", b, a);
        if (alloc_levels(f, (size_t)n)) goto oom;
        for (long i = 0; i < n; i++) {
            double v = i == n - 1 ? b : a + (b - a) * (double)i / (double)(n - 1);
            snprintf(buf, sizeof buf, "%.10g", v);
            if (set_text(f, (size_t)i, 0, buf)) goto oom;
        }
        return 0;
    }
    /* samples: {n, seed, uniform: [lo, hi]} or {n, seed, normal: {mean, sd}} */
    static const char *const sk[] = { "n", "seed", "uniform", "normal", NULL };
    long n, seed;
    if (kx_yaml_expect_mapping(smp, NULL, err, errsz) ||
        kx_yaml_map_check_keys(smp, sk, NULL, err, errsz) ||
        kx_yaml_get_int(smp, "n", 1, KX_STUDY_MAX_LEVELS, 0, 0, &n, err, errsz) ||
        kx_yaml_get_int(smp, "seed", 0, 2147483647L, 0, 0, &seed, err, errsz))
        return -1;
    const kx_yaml_node *un = kx_yaml_map_find(smp, "uniform");
    const kx_yaml_node *no = kx_yaml_map_find(smp, "normal");
    if (!!un + !!no != 1)
        return kx_yaml_error(smp, err, errsz, "give exactly one distribution: uniform: [lo, hi] "
                             "or normal: {mean, sd}");
    double lo = 0, hi = 0, mean = 0, sd = 0;
    if (un && kx_yaml_range(un, NULL, -1e9, 1e9, &lo, &hi, err, errsz)) return -1;
    if (no) {
        static const char *const nk[] = { "mean", "sd", NULL };
        if (kx_yaml_expect_mapping(no, NULL, err, errsz) ||
            kx_yaml_map_check_keys(no, nk, NULL, err, errsz) ||
            kx_yaml_get_number(no, "mean", -1e9, 1e9, 0, 0, &mean, err, errsz) ||
            kx_yaml_get_number(no, "sd", 0, 1e9, 0, 0, &sd, err, errsz))
            return -1;
    }
    if (alloc_levels(f, (size_t)n)) goto oom;
    uint64_t s = (uint64_t)seed;
    for (long i = 0; i < n; i++) {
        double v = un ? lo + (hi - lo) * uniform01(&s) : mean + sd * normal01(&s);
        snprintf(buf, sizeof buf, "%.6g", v);
        if (set_text(f, (size_t)i, 0, buf)) goto oom;
    }
    return 0;
oom:
    snprintf(err, errsz, "%s: out of memory", f->where);
    return -1;
}

static int parse(const kx_yaml_node *root, kx_study *st, char *err, size_t errsz)
{
    static const char *const keys[] = { "study", "base", "combine", "factors", "outputs", NULL };
    if (kx_yaml_map_check_keys(root, keys, NULL, err, errsz)) return -1;
    char base[2048], comb[16];
    if (kx_yaml_get_string(root, "study", 128, NULL, st->name, sizeof st->name, err, errsz) ||
        kx_yaml_get_string(root, "base", sizeof base - 1, NULL, base, sizeof base, err, errsz) ||
        kx_yaml_get_string(root, "combine", 8, "grid", comb, sizeof comb, err, errsz))
        return -1;
    if (!strcmp(comb, "rows")) st->rows = 1;
    else if (strcmp(comb, "grid"))
        return kx_yaml_error(kx_yaml_map_find(root, "combine"), err, errsz,
                             "expected grid or rows, got '%s'", comb);
    /* the base script: relative to the study file's folder */
    const char *slash = strrchr(st->path, '/');
    if (base[0] == '/' || !slash)
        snprintf(st->base, sizeof st->base, "%s", base);
    else
        snprintf(st->base, sizeof st->base, "%.*s/%s", (int)(slash - st->path), st->path, base);
    const kx_yaml_node *fs;
    if (kx_yaml_get_sequence(root, "factors", 1, KX_STUDY_MAX_FACTORS, &fs, err, errsz))
        return -1;
    for (size_t i = 0; i < fs->n; i++) {
        if (kx_yaml_expect_mapping(fs->child[i], NULL, err, errsz)) return -1;
        st->nf++;
        if (parse_factor(fs->child[i], &st->f[i], err, errsz)) return -1;
    }
    /* the same key twice would make one of them void */
    for (int i = 0; i < st->nf; i++)
        for (int k = 0; k < st->f[i].nkeys; k++)
            for (int j = 0; j <= i; j++)
                for (int l = 0; l < st->f[j].nkeys; l++)
                    if ((j < i || l < k) && !strcmp(st->f[i].key[k], st->f[j].key[l]))
                        return kx_yaml_error(fs->child[i], err, errsz,
                                             "%s is set by an earlier factor too",
                                             st->f[i].key[k]);
    if (st->rows) {
        for (int i = 1; i < st->nf; i++)
            if (st->f[i].nlev != st->f[0].nlev)
                return kx_yaml_error(fs->child[i], err, errsz,
                                     "combine: rows needs the same number of levels in every "
                                     "factor: %zu here, %zu in the first", st->f[i].nlev,
                                     st->f[0].nlev);
        st->nvariants = st->f[0].nlev;
    } else {
        double n = 1;
        for (int i = 0; i < st->nf; i++) n *= (double)st->f[i].nlev;
        if (n > KX_STUDY_MAX_VARIANTS)
            return kx_yaml_error(fs, err, errsz, "%.0f variants, more than the %d a study may "
                                 "have", n, KX_STUDY_MAX_VARIANTS);
        st->nvariants = (size_t)n;
    }
    const kx_yaml_node *outs = kx_yaml_map_find(root, "outputs");
    if (outs) {
        if (kx_yaml_expect_sequence(outs, NULL, 1, KX_STUDY_MAX_OUTPUTS, err, errsz)) return -1;
        for (size_t i = 0; i < outs->n; i++) {
            if (kx_yaml_string(outs->child[i], NULL, 63, st->out[i], sizeof st->out[i], err,
                               errsz))
                return -1;
            if (!kx_study_output_known(st->out[i]))
                return kx_yaml_error(outs->child[i], err, errsz,
                                     "unknown output '%s' (a summary column of study.sqlite, "
                                     "see studies/README.md)", st->out[i]);
            st->nout++;
        }
    } else {
        static const char *const def[] = { "peak_force_N", "margin_N", "rms_force_N",
                                           "peak_power_W" };
        for (int i = 0; i < 4; i++) snprintf(st->out[i], sizeof st->out[i], "%s", def[i]);
        st->nout = 4;
    }
    return 0;
}

int kx_study_load_buffer(const char *buf, size_t len, const char *path, kx_study *st,
                         char *err, size_t errsz)
{
    memset(st, 0, sizeof *st);
    snprintf(st->path, sizeof st->path, "%s", path);
    kx_yaml_doc doc;
    const kx_yaml_node *root;
    if (kx_yaml_load_buffer(buf, len, path, &doc, err, errsz)) return -1;
    int rc = kx_yaml_doc_mapping(&doc, &root, err, errsz);
    if (rc == 0) rc = parse(root, st, err, errsz);
    kx_yaml_free(&doc);
    if (rc == 0) {
        st->text = malloc(len + 1);
        if (!st->text) { snprintf(err, errsz, "%s: out of memory", path); return -1; }
        memcpy(st->text, buf, len);
        st->text[len] = 0;
        st->text_len = len;
    }
    return rc;
}

int kx_study_load(const char *path, kx_study *st, char *err, size_t errsz)
{
    char *buf;
    size_t len;
    memset(st, 0, sizeof *st);
    int rs = kx_read_regular_st(path, "a study file", KX_YAML_MAX_BYTES, &buf, &len, err,
                                errsz);
    if (rs != KX_OK) return rs;
    int rc = kx_study_load_buffer(buf, len, path, st, err, errsz);
    free(buf);
    return rc == 0 ? KX_OK : KX_BAD_INPUT;
}

size_t kx_study_level(const kx_study *st, size_t v, int i)
{
    size_t idx = v - 1;
    if (st->rows) return idx;
    /* the last factor varies fastest */
    for (int j = st->nf - 1; j > i; j--) idx /= st->f[j].nlev;
    return idx % st->f[i].nlev;
}

int kx_study_variant(const kx_study *st, size_t v, kx_override *ov)
{
    int n = 0;
    for (int i = 0; i < st->nf; i++) {
        const kx_study_factor *f = &st->f[i];
        size_t l = kx_study_level(st, v, i);
        for (int k = 0; k < f->nkeys; k++, n++) {
            snprintf(ov[n].path, sizeof ov[n].path, "%s", f->key[k]);
            snprintf(ov[n].value, sizeof ov[n].value, "%s", f->text[l * (size_t)f->nkeys + (size_t)k]);
        }
    }
    return n;
}

void kx_study_free(kx_study *st)
{
    for (int i = 0; i < st->nf; i++) {
        if (st->f[i].text)
            for (size_t j = 0; j < st->f[i].nlev * (size_t)st->f[i].nkeys; j++)
                free(st->f[i].text[j]);
        free(st->f[i].text);
    }
    free(st->text);
    memset(st, 0, sizeof *st);
}
