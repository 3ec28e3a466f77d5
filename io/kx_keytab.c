/*
** kx_keytab — key tables of input files (see kx_keytab.h).
*/
#include "kx_keytab.h"
#include "kx_sb.h"
#include "kx_bounds.h"
#include "kx_yaml.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const kx_key *kx_keytab_find(const kx_key *t, size_t n, const char *section,
                             const char *name)
{
    for (size_t i = 0; i < n; i++)
        if (!strcmp(t[i].section, section) && !strcmp(t[i].name, name))
            return &t[i];
    return NULL;
}

const char **kx_keytab_allowed_flagged(const kx_key *t, size_t n, const char *section,
                                       int flags, const char **out, size_t outn)
{
    size_t k = 0;
    for (size_t i = 0; i < n && k + 1 < outn; i++)
        if (!strcmp(t[i].section, section) && (!flags || (t[i].flags & flags)))
            out[k++] = t[i].name;
    if (outn)
        out[k] = NULL;
    return out;
}

const char **kx_keytab_allowed(const kx_key *t, size_t n, const char *section,
                               const char **out, size_t outn)
{
    return kx_keytab_allowed_flagged(t, n, section, 0, out, outn);
}

void kx_keytab_bounds(const kx_key *k, double *lo, double *hi, int *yaml_bounds)
{
    const kx_bound *b = k ? kx_bound_get(k->bound) : NULL;
    if (b) {
        *lo = b->lo;
        *hi = b->hi;
        *yaml_bounds = ((b->flags & KX_BOUND_LO_OPEN) ? KX_YAML_LO_OPEN : 0) |
                       ((b->flags & KX_BOUND_HI_OPEN) ? KX_YAML_HI_OPEN : 0);
        if (k->bound == KX_BOUND_RAMP_S)
            *lo = 0.0;   /* 0 or >= the stop time: the caller checks the gap */
    } else if (k) {
        *lo = k->lo;
        *hi = k->hi;
        *yaml_bounds = ((k->flags & KX_KEYF_LO_OPEN) ? KX_YAML_LO_OPEN : 0) |
                       ((k->flags & KX_KEYF_HI_OPEN) ? KX_YAML_HI_OPEN : 0);
    } else {
        *lo = -INFINITY;
        *hi = INFINITY;
        *yaml_bounds = 0;
    }
}

/* ---- Markdown ---- */

static const char *type_name(int t)
{
    switch (t) {
    case KX_KEY_NUMBER: return "number";
    case KX_KEY_INT: return "integer";
    case KX_KEY_BOOL: return "bool";
    case KX_KEY_STRING: return "string";
    case KX_KEY_RANGE: return "`[lo, hi]`";
    case KX_KEY_KNEE: return "`[lo, hi]` or `normative`";
    case KX_KEY_SIZE: return "string `\"WxH\"`";
    case KX_KEY_MAPPING: return "mapping";
    case KX_KEY_LIST: return "list of mappings";
    case KX_KEY_POINT: return "`[x, y]`";
    case KX_KEY_CHOICE: return "string";
    case KX_KEY_FILE: return "file name";
    case KX_KEY_NAMED: return "mapping of named mappings";
    }
    return "?";
}

char *kx_keytab_markdown(const kx_key *t, size_t n, const char *const sections[],
                         const char *const titles[], size_t nsections)
{
    kx_sb b;
    kx_sb_init(&b);
    for (size_t s = 0; s < nsections; s++) {
        kx_sb_printf(&b, "%s**%s**\n\n", s ? "\n" : "", titles[s]);
        kx_sb_printf(&b, "| key | unit | type | default | accepted | goes to |\n");
        kx_sb_printf(&b, "|-----|------|------|---------|----------|---------|\n");
        for (size_t i = 0; i < n; i++) {
            const kx_key *k = &t[i];
            const kx_bound *bd = kx_bound_get(k->bound);
            char acc[128] = "";
            if (strcmp(k->section, sections[s]))
                continue;
            /* the bounds from the bounds table or the row, then the row's notes */
            if (bd)
                snprintf(acc, sizeof acc, "%s%s%.15g, %.15g%s%s",
                         k->bound == KX_BOUND_RAMP_S ? "0 or " : "",
                         (bd->flags & KX_BOUND_LO_OPEN) ? "(" : "[", bd->lo, bd->hi,
                         (bd->flags & KX_BOUND_HI_OPEN) ? ")" : "]", k->accepted ? "; " : "");
            else if (k->flags & KX_KEYF_SHOW_BOUNDS)
                snprintf(acc, sizeof acc, "%s%.15g, %.15g%s%s",
                         (k->flags & KX_KEYF_LO_OPEN) ? "(" : "[", k->lo, k->hi,
                         (k->flags & KX_KEYF_HI_OPEN) ? ")" : "]", k->accepted ? "; " : "");
            else if (k->type == KX_KEY_CHOICE && k->choices) {
                /* the names the reader takes, from the row's own list */
                size_t a = 0;
                for (int c = 0; k->choices[c] && a + 1 < sizeof acc; c++) {
                    int w = snprintf(acc + a, sizeof acc - a, "%s`%s`", c ? ", " : "",
                                     k->choices[c]);
                    if (w > 0) a += (size_t)w < sizeof acc - a ? (size_t)w : sizeof acc - a - 1;
                }
                if (k->accepted && a + 1 < sizeof acc) snprintf(acc + a, sizeof acc - a, "; ");
            }
            kx_sb_printf(&b, "| `%s` | %s | %s | %s | %s%s | `%s` |\n", k->name,
                k->unit[0] ? k->unit : "—", type_name(k->type), k->def_text ? k->def_text : "—",
                acc, k->accepted ? k->accepted : (acc[0] ? "" : "—"), k->goes);
        }
    }
    if (b.failed) {
        kx_sb_free(&b);
        return NULL;
    }
    return b.p;
}
