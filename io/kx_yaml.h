/*
** kx_yaml — a strict YAML reader with locations, over libyaml.
**
** A file (or a buffer) becomes a tree of nodes: scalars, sequences and
** mappings, each with its 1-based line and column and the file name, so any
** message can say "FILE:LINE:COL: what".  The tree is read-only once loaded.
** Every function here that can fail returns an enum kx_status (kx_base.h):
** KX_OK, else KX_BAD_INPUT with the message (loading may also say KX_IO or
** KX_INTERNAL, see kx_yaml_load_file).
**
** Refused when loading, with "FILE:LINE:COL: message" (or "FILE: message"
** when there is no position):
**   - syntax errors (libyaml's problem, at libyaml's mark);
**   - anchors (&a) and aliases (*a);
**   - tags of any kind (!!str, !foo, !) and %TAG directives: this reader
**     refuses every explicit tag, standard or not — a value's type comes from
**     the getter that reads it;
**   - duplicate mapping keys (compared as text: "1" and 1 are the same key),
**     non-scalar mapping keys, empty mapping keys;
**   - more than one document in a stream;
**   - nesting deeper than KX_YAML_MAX_DEPTH collections;
**   - input over KX_YAML_MAX_BYTES, more than KX_YAML_MAX_NODES nodes;
**   - a missing file, a directory, an unreadable file;
**   - NUL bytes, invalid UTF-8 (overlong forms, surrogates, truncated
**     sequences), control characters other than tab, LF, CR.
** Accepted: a UTF-8 byte-order mark, CRLF (or CR) line ends, flow style,
** comments, a %YAML directive, "---" / "..." markers around one document.
**
** An empty stream (nothing, or only comments) loads with root == NULL; use
** kx_yaml_doc_mapping() where a mapping is expected, which refuses that.
**
** Scalars keep their text and whether they were plain (unquoted, not a
** block scalar): the getters read numbers, integers and booleans from plain
** scalars only, so a quoted "1.5" is a string, never a number.
**
** Getters check and report in one place: every value comes through one of
** them with its bounds, and a refusal names the key path and its location,
** e.g. "model.yaml:12:7: phases[2].cycle_s: expected a number in [0.5, 20],
** got 0.1".  Paths are built from the tree (mapping keys joined with '.',
** sequence items as [i], 0-based); a "name" argument given as NULL means
** "use the node's path", a non-NULL name is used as given.
*/
#ifndef KX_YAML_H
#define KX_YAML_H

#include <stddef.h>

#define KX_YAML_MAX_DEPTH 64                    /* nested collections */
#define KX_YAML_MAX_BYTES (16u * 1024u * 1024u) /* input size, bytes */
#define KX_YAML_MAX_NODES 2000000               /* nodes in one document */

enum kx_yaml_kind { KX_YAML_SCALAR, KX_YAML_SEQUENCE, KX_YAML_MAPPING };

typedef struct kx_yaml_node kx_yaml_node;
struct kx_yaml_node {
    int kind;                       /* enum kx_yaml_kind */
    int line, col;                  /* 1-based, columns in characters */
    int plain;                      /* scalar: 1 unquoted and not | or > */
    int is_key;                     /* 1 if this node is a mapping key */
    const char *file;               /* name for messages (owned by the doc) */
    const kx_yaml_node *parent;     /* NULL for the root */
    size_t index;                   /* sequence item index, or mapping pair index */
    char *str;                      /* scalar text, NUL-terminated (may hold NULs) */
    size_t len;                     /* scalar text length, bytes */
    size_t n;                       /* sequence: items; mapping: key/value pairs */
    kx_yaml_node **child;           /* sequence: n items; mapping: 2n (key, value, ...) */
};

typedef struct kx_yaml_doc {
    kx_yaml_node *root;             /* NULL for an empty stream */
    char *file;                     /* name for messages */
    int end_line, end_col;          /* where the stream ended (for empty docs) */
} kx_yaml_doc;

/* Bounds flags for the *_b number getters (the plain ones use CLOSED). */
enum {
    KX_YAML_CLOSED = 0,             /* [lo, hi] */
    KX_YAML_LO_OPEN = 1,            /* (lo, hi] */
    KX_YAML_HI_OPEN = 2,            /* [lo, hi) */
    KX_YAML_OPEN = 3                /* (lo, hi) */
};

/*
** Loading.  Both return KX_OK and fill *doc, or an enum kx_status with the
** reason in err and *doc empty (safe to kx_yaml_free): KX_BAD_INPUT (the
** file cannot be opened, is no regular file, too large, or not acceptable
** YAML), KX_IO (reading it failed), KX_INTERNAL (out of memory).  `name` is the file name used in
** messages for a buffer.  Free with kx_yaml_free.
*/
int kx_yaml_load_file(const char *path, kx_yaml_doc *doc, char *err, size_t errsz);
int kx_yaml_load_buffer(const char *buf, size_t len, const char *name,
                        kx_yaml_doc *doc, char *err, size_t errsz);
void kx_yaml_free(kx_yaml_doc *doc);

/* The root as a mapping: refuses an empty stream and a non-mapping root. */
int kx_yaml_doc_mapping(const kx_yaml_doc *doc, const kx_yaml_node **out,
                        char *err, size_t errsz);

/* ---- locations and messages ---- */

/* "FILE:LINE:COL" into buf; returns buf. */
const char *kx_yaml_where(const kx_yaml_node *node, char *buf, size_t bufsz);
/* The node's key path, e.g. "phases[3].knee_deg" ("" for the root); returns buf. */
const char *kx_yaml_path(const kx_yaml_node *node, char *buf, size_t bufsz);
/* Path building for callers that name things themselves: base + "." + key,
** base + "[i]" (base may be "" or NULL, or buf itself to append).  Return buf. */
const char *kx_yaml_path_key(char *buf, size_t bufsz, const char *base, const char *key);
const char *kx_yaml_path_index(char *buf, size_t bufsz, const char *base, size_t i);
/* Writes "FILE:LINE:COL: PATH: message" (PATH = the node's path, left out
** when empty) into err and returns KX_BAD_INPUT: for semantic errors found
** later. */
int kx_yaml_error(const kx_yaml_node *node, char *err, size_t errsz,
                  const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* ---- structure ---- */

/* The value for `key` in a mapping, or NULL (also NULL if map is not a mapping). */
const kx_yaml_node *kx_yaml_map_find(const kx_yaml_node *map, const char *key);
/* Pair i of a mapping: its key (a scalar) and its value. */
const kx_yaml_node *kx_yaml_map_key(const kx_yaml_node *map, size_t i);
const kx_yaml_node *kx_yaml_map_value(const kx_yaml_node *map, size_t i);
/* Item i of a sequence, or NULL. */
const kx_yaml_node *kx_yaml_seq_item(const kx_yaml_node *seq, size_t i);

/* Refuses keys not in `allowed` (NULL-terminated): "unknown key 'cyle_s'
** (expected one of: a, b, c)", at the key.  `path` names the mapping in
** messages (NULL: its tree path).  Also refuses a node that is no mapping. */
int kx_yaml_map_check_keys(const kx_yaml_node *map, const char *const allowed[],
                           const char *path, char *err, size_t errsz);

/* A node that must be a mapping / a sequence with min..max items. */
int kx_yaml_expect_mapping(const kx_yaml_node *node, const char *name,
                           char *err, size_t errsz);
int kx_yaml_expect_sequence(const kx_yaml_node *node, const char *name,
                            size_t min_items, size_t max_items,
                            char *err, size_t errsz);

/* A required child of a mapping that must itself be a mapping / a sequence. */
int kx_yaml_get_mapping(const kx_yaml_node *map, const char *key,
                        const kx_yaml_node **out, char *err, size_t errsz);
int kx_yaml_get_sequence(const kx_yaml_node *map, const char *key,
                         size_t min_items, size_t max_items,
                         const kx_yaml_node **out, char *err, size_t errsz);

/* ---- node-level values (name NULL: the node's path) ---- */

/*
** Numbers: plain scalars only, decimal, [+-]digits[.digits][e[+-]digits]
** (or [+-].digits...), no leading zeros ("007"), no hex/octal/underscores,
** no .nan/.inf; finite and inside the bounds.
*/
int kx_yaml_number(const kx_yaml_node *node, const char *name, double lo, double hi,
                   double *out, char *err, size_t errsz);
int kx_yaml_number_b(const kx_yaml_node *node, const char *name, double lo, double hi,
                     int bounds, double *out, char *err, size_t errsz);
/* Integers: plain [+-]digits, no leading zeros, inside [lo, hi]. */
int kx_yaml_int(const kx_yaml_node *node, const char *name, long lo, long hi,
                long *out, char *err, size_t errsz);
/* Booleans: plain true or false, nothing else (no yes/no/True/on). */
int kx_yaml_bool(const kx_yaml_node *node, const char *name, int *out,
                 char *err, size_t errsz);
/* Strings: any scalar but a plain null (empty, ~, null); at most maxlen
** bytes; no control characters (C0, DEL, C1); copied into buf (bufsz must
** exceed the length). */
int kx_yaml_string(const kx_yaml_node *node, const char *name, size_t maxlen,
                   char *buf, size_t bufsz, char *err, size_t errsz);
/* A 2-item sequence [a, b] of numbers with lo <= a < b <= hi. */
int kx_yaml_range(const kx_yaml_node *node, const char *name, double lo, double hi,
                  double *a, double *b, char *err, size_t errsz);
/* A sequence of exactly n numbers, each in [lo, hi]. */
int kx_yaml_vector(const kx_yaml_node *node, const char *name, size_t n,
                   double lo, double hi, double *out, char *err, size_t errsz);

/* ---- mapping-level values: map[key]; a missing key is an error unless
** have_default (then *out = def).  A key present with an empty value is an
** error, not the default. ---- */

int kx_yaml_get_number(const kx_yaml_node *map, const char *key, double lo, double hi,
                       int have_default, double def, double *out,
                       char *err, size_t errsz);
int kx_yaml_get_number_b(const kx_yaml_node *map, const char *key, double lo, double hi,
                         int bounds, int have_default, double def, double *out,
                         char *err, size_t errsz);
int kx_yaml_get_int(const kx_yaml_node *map, const char *key, long lo, long hi,
                    int have_default, long def, long *out, char *err, size_t errsz);
int kx_yaml_get_bool(const kx_yaml_node *map, const char *key,
                     int have_default, int def, int *out, char *err, size_t errsz);
/* def NULL: the key is required; otherwise def is copied when it is absent. */
int kx_yaml_get_string(const kx_yaml_node *map, const char *key, size_t maxlen,
                       const char *def, char *buf, size_t bufsz,
                       char *err, size_t errsz);
/* Required [a, b] with lo <= a < b <= hi. */
int kx_yaml_get_range(const kx_yaml_node *map, const char *key, double lo, double hi,
                      double *a, double *b, char *err, size_t errsz);
/* Required sequence of exactly n numbers in [lo, hi]. */
int kx_yaml_get_vector(const kx_yaml_node *map, const char *key, size_t n,
                       double lo, double hi, double *out, char *err, size_t errsz);

#endif
