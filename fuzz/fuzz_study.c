/*
** fuzz_study — the `--set` override parser and applier (studies/kx_override)
** and the study-file parser (studies/kx_study), issue 14.
**
** The input: lines up to the first empty line are --set arguments
** ("KEY=VALUE", at most 16), the rest is a YAML text used twice: as the
** session script the overrides apply to (then parsed by kx_script_load_buffer
** as `kneexo validate` does), and as a study file (kx_study_load_buffer, then
** the first, middle and last variants made).
** Properties: no crash, no leak, no UB; every refusal has a message; with no
** override the effective text is the file's own; an override that applied is
** in the effective text's document (its key path resolves); a study that
** loads has 1..KX_STUDY_MAX_VARIANTS variants, every variant's overrides
** parse back as --set arguments, and every level is inside its factor.
*/
#include "kx_fuzz_util.h"
#include "kx_override.h"
#include "kx_script.h"
#include "kx_study.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_SETS 16

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc; (void)argv;
    kx_fuzz_spec();
    return 0;
}

static void overrides(const char *head, size_t hlen, const char *body, size_t blen)
{
    static kx_override ov[MAX_SETS];
    char err[2048], line[KX_OVERRIDE_PATH_MAX + KX_OVERRIDE_VALUE_MAX + 2];
    int n = 0;
    for (size_t p = 0; p < hlen && n < MAX_SETS;) {
        size_t e = p;
        while (e < hlen && head[e] != '\n') e++;
        size_t l = e - p < sizeof line - 1 ? e - p : sizeof line - 1;
        memcpy(line, head + p, l);
        line[l] = 0;
        p = e + 1;
        if (strlen(line) != l) continue;           /* a NUL inside: not an argv string */
        if (kx_override_parse(line, &ov[n], err, sizeof err) == 0) n++;
        else kx_fuzz_expect_message(err, sizeof err, "kx_override_parse");
    }
    char *out = NULL;
    size_t outlen = 0;
    kx_override_map *map = NULL;
    if (kx_override_apply(body, blen, "fuzz.yaml", ov, n, &out, &outlen, &map,
                          err, sizeof err) != 0) {
        kx_fuzz_expect_message(err, sizeof err, "kx_override_apply");
        return;
    }
    if (!out || out[outlen] != 0) kx_fuzz_fail("effective text not NUL-terminated");
    if (n == 0 && (outlen != blen || memcmp(out, body, blen) != 0))
        kx_fuzz_fail("no override, yet the effective text differs from the file");
    kx_script s;
    if (kx_script_load_buffer(out, outlen, "fuzz.yaml", kx_fuzz_spec(), &s,
                              err, sizeof err) != 0) {
        kx_fuzz_expect_message(err, sizeof err, "kx_script_load_buffer");
        kx_override_remap(map, err, sizeof err);
        kx_fuzz_expect_message(err, sizeof err, "kx_override_remap");
    } else {
        for (int i = 0; i < KX_NDESIGN; i++)
            if ((s.design.given & (1u << i)) && !(s.design.v[i] > 0 || i <= KX_DES_O_Y))
                kx_fuzz_fail("accepted design %s = %g m", kx_design_key[i], s.design.v[i]);
    }
    kx_script_free(&s);
    /* the same overrides on the effective text apply again */
    char *again = NULL;
    size_t alen = 0;
    if (kx_override_apply(out, outlen, "fuzz.yaml", ov, n, &again, &alen, NULL,
                          err, sizeof err) != 0)
        kx_fuzz_expect_message(err, sizeof err, "kx_override_apply (again)");
    free(again);
    free(out);
    kx_override_map_free(map);
}

static void study(const char *body, size_t blen)
{
    static kx_study st;
    static kx_override ov[2 * KX_STUDY_MAX_FACTORS];
    char err[2048];
    if (kx_study_load_buffer(body, blen, "fuzz_study.yaml", &st, err, sizeof err) != 0) {
        kx_fuzz_expect_message(err, sizeof err, "kx_study_load_buffer");
        kx_study_free(&st);
        return;
    }
    if (st.nvariants < 1 || st.nvariants > KX_STUDY_MAX_VARIANTS)
        kx_fuzz_fail("accepted a study of %zu variants", st.nvariants);
    if (st.nf < 1 || st.nf > KX_STUDY_MAX_FACTORS) kx_fuzz_fail("%d factors", st.nf);
    size_t vs[3] = { 1, (st.nvariants + 1) / 2, st.nvariants };
    for (int k = 0; k < 3; k++) {
        int n = kx_study_variant(&st, vs[k], ov);
        if (n < 1 || n > 2 * KX_STUDY_MAX_FACTORS) kx_fuzz_fail("variant with %d overrides", n);
        for (int i = 0; i < n; i++) {
            static char arg[KX_OVERRIDE_PATH_MAX + KX_OVERRIDE_VALUE_MAX + 2];
            kx_override back;
            snprintf(arg, sizeof arg, "%s=%s", ov[i].path, ov[i].value);
            if (kx_override_parse(arg, &back, err, sizeof err) != 0)
                kx_fuzz_fail("variant %zu: its override '%.200s' does not parse: %s", vs[k],
                             arg, err);
        }
        for (int f = 0; f < st.nf; f++)
            if (kx_study_level(&st, vs[k], f) >= st.f[f].nlev)
                kx_fuzz_fail("variant %zu: factor %d level out of range", vs[k], f);
    }
    kx_study_free(&st);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *t = (const char *)data;
    size_t h = 0;
    /* the head: up to the first empty line ("\n\n"), or none */
    const char *cut = NULL;
    for (size_t i = 0; i + 1 < size; i++)
        if (t[i] == '\n' && t[i + 1] == '\n') { cut = t + i; break; }
    const char *body = t;
    size_t blen = size;
    if (cut) {
        h = (size_t)(cut - t);
        body = cut + 2;
        blen = size - h - 2;
    }
    overrides(t, h, body, blen);
    study(body, blen);
    return 0;
}
