/*
** kx_keytab — a table of the keys of an input file, one row per key (issue
** 11, "declare once"; the model is Redis' standardConfig): its section,
** name, type, unit, bounds, default, what is accepted and where its value
** goes.  Two tables use it: the session script's (sessions/kx_keys.c) and
** the model file's (io/kx_model_file.c).  From a table come the allowed keys
** of each mapping (kx_keytab_allowed), each number's bounds
** (kx_keytab_bounds) and the Markdown the READMEs carry (kx_keytab_markdown;
** tests/cli/keys.sh diffs them).  A table-driven reader (the model file's)
** also takes from each row where the value goes: its offset in the struct
** being filled and the factor to SI.
*/
#ifndef KX_KEYTAB_H
#define KX_KEYTAB_H

#include <stddef.h>

enum kx_key_type {
    KX_KEY_NUMBER,    /* plain decimal number */
    KX_KEY_INT,       /* plain integer */
    KX_KEY_BOOL,      /* true | false */
    KX_KEY_STRING,    /* string */
    KX_KEY_RANGE,     /* [lo, hi], lo < hi */
    KX_KEY_KNEE,      /* [lo, hi] or normative */
    KX_KEY_SIZE,      /* "WxH" */
    KX_KEY_MAPPING,   /* a section */
    KX_KEY_LIST,      /* a list of mappings */
    KX_KEY_POINT,     /* [x, y], each inside the bounds */
    KX_KEY_CHOICE,    /* one of the row's choices */
    KX_KEY_FILE,      /* a bare file name (letters, digits, '_', '-', '.') */
    KX_KEY_NAMED      /* a mapping of named mappings */
};

/* Flags of a row. */
enum {
    KX_KEYF_REQUIRED = 1,    /* no default: the key must be given */
    KX_KEYF_LO_OPEN = 2,     /* (lo, hi] when the row gives its own bounds */
    KX_KEYF_MODEL = 4,       /* bounds from the model file (device limits) */
    KX_KEYF_HI_OPEN = 8,     /* [lo, hi) when the row gives its own bounds */
    KX_KEYF_SHOW_BOUNDS = 16, /* the Markdown shows the row's own bounds */
    KX_KEYF_PER_PHASE = 32   /* a phase may set it too (a script's phases[i].patient) */
};

typedef struct kx_key {
    const char *section;     /* "", "patient", "device", "output", "phases" */
    const char *name;        /* the key */
    int type;                /* enum kx_key_type */
    const char *unit;        /* "m", "km/h", ... ("" none) */
    int bound;               /* enum kx_bound_id (kx_bounds.h), or -1: lo/hi below */
    double lo, hi;           /* if bound < 0 and a number/int/range/point (else unused) */
    int flags;               /* KX_KEYF_* */
    double def;              /* numeric default (numbers, ints, bools) */
    const char *def_text;    /* the default as documented */
    const char *accepted;    /* notes on what is accepted, after the bounds (NULL: none) */
    const char *goes;        /* where the value goes (the field it fills, in SI) */
    /* for a table-driven reader (0 where the parser is written by hand) */
    double scale;            /* the file's unit to SI (the value times scale) */
    size_t off, off2;        /* offsets of the field(s) filled (off2: a range's hi, a
                             ** string's buffer size, 0 for a string only checked) */
    const char *const *choices; /* KX_KEY_CHOICE: the names, NULL-terminated (index stored) */
} kx_key;

/* The row of section.name in t[0..n), or NULL. */
const kx_key *kx_keytab_find(const kx_key *t, size_t n, const char *section,
                             const char *name);

/* The keys of a section into out[0..outn) as a NULL-terminated list for
** kx_yaml_map_check_keys (at most outn - 1 keys); returns out. */
const char **kx_keytab_allowed(const kx_key *t, size_t n, const char *section,
                               const char **out, size_t outn);
/* The same for the rows carrying any of flags (0: every row). */
const char **kx_keytab_allowed_flagged(const kx_key *t, size_t n, const char *section,
                                       int flags, const char **out, size_t outn);

/* The bounds of a number row (from kx_bounds or the row) and their
** KX_YAML_* openness; no row: (-inf, inf). */
void kx_keytab_bounds(const kx_key *k, double *lo, double *hi, int *yaml_bounds);

/*
** The key tables in Markdown, one per section in sections[] order, each
** headed by its title in bold.  Returns a malloc'd NUL-terminated string
** (NULL when out of memory).
*/
char *kx_keytab_markdown(const kx_key *t, size_t n, const char *const sections[],
                         const char *const titles[], size_t nsections);

#endif
