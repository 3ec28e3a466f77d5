/*
** kx_override — --set KEY=VALUE on the YAML document (see kx_override.h).
**
** The script is loaded twice: once by kx_yaml (the strict reader: it refuses
** anchors, tags, duplicates with the file's locations, exactly as a run
** would), once into libyaml's document tree, which is edited and emitted.
** Each node of the edited tree remembers where it came from (the file's
** line and column, or the --set that made it); the emitted text is parsed
** again and its nodes, visited in the same order, give the effective
** locations of that map.
*/
#include "kx_override.h"
#include "kx_yaml.h"
#include "kx_path.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

typedef struct entry { int eline, ecol, oline, ocol, ov; } entry;

struct kx_override_map {
    char *name;
    entry *e;
    size_t n;
    char **arg;                       /* "--set K=V" per override */
    int nov;
};

/* ---- path syntax ---- */

typedef struct seg { int is_index; size_t index; char key[KX_OVERRIDE_PATH_MAX]; } seg;

#define MAX_SEGS 32

static int split_path(const char *p, seg *s, int *ns, char *why, size_t whysz)
{
    int n = 0;
    const char *c = p;
    if (!*c) { snprintf(why, whysz, "empty key path"); return -1; }
    while (*c) {
        if (n == MAX_SEGS) { snprintf(why, whysz, "key path deeper than %d", MAX_SEGS); return -1; }
        if (*c == '[') {
            if (n == 0) { snprintf(why, whysz, "a key path starts with a key, not [index]"); return -1; }
            c++;
            if (!isdigit((unsigned char)*c)) { snprintf(why, whysz, "expected a number in [...]"); return -1; }
            size_t v = 0;
            while (isdigit((unsigned char)*c)) {
                if (v > 1000000) { snprintf(why, whysz, "index too large"); return -1; }
                v = v * 10 + (size_t)(*c++ - '0');
            }
            if (*c != ']') { snprintf(why, whysz, "expected ']' after the index"); return -1; }
            c++;
            s[n].is_index = 1;
            s[n].index = v;
            s[n].key[0] = 0;
            n++;
            continue;
        }
        if (n > 0) {
            if (*c != '.') { snprintf(why, whysz, "expected '.' or '[' at '%.20s'", c); return -1; }
            c++;
        }
        size_t k = 0;
        while (isalnum((unsigned char)*c) || *c == '_' || *c == '-') {
            if (k + 1 >= sizeof s[n].key) { snprintf(why, whysz, "key too long"); return -1; }
            s[n].key[k++] = *c++;
        }
        if (k == 0) { snprintf(why, whysz, "expected a key name at '%.20s'", c); return -1; }
        s[n].key[k] = 0;
        s[n].is_index = 0;
        n++;
    }
    *ns = n;
    return 0;
}

int kx_override_parse(const char *arg, kx_override *o, char *err, size_t errsz)
{
    const char *eq = strchr(arg, '=');
    char why[160];
    if (!eq) {
        snprintf(err, errsz, "--set %.300s: expected KEY=VALUE (e.g. patient.mass_kg=90)", arg);
        return -1;
    }
    size_t kl = (size_t)(eq - arg);
    if (kl >= sizeof o->path) {
        snprintf(err, errsz, "--set %.60s...: key path too long (at most %zu bytes)", arg,
                 sizeof o->path - 1);
        return -1;
    }
    if (strlen(eq + 1) >= sizeof o->value) {
        snprintf(err, errsz, "--set %.60s...: value too long (at most %zu bytes)", arg,
                 sizeof o->value - 1);
        return -1;
    }
    memcpy(o->path, arg, kl);
    o->path[kl] = 0;
    snprintf(o->value, sizeof o->value, "%s", eq + 1);
    seg s[MAX_SEGS];
    int ns;
    if (split_path(o->path, s, &ns, why, sizeof why) != 0) {
        snprintf(err, errsz, "--set %.300s: %s", arg, why);
        return -1;
    }
    return 0;
}

/* ---- the document ---- */

typedef struct ed {
    yaml_document_t doc;
    int *who;            /* per node id: -1 from the file, else override index */
    size_t nwho;
    char *err;
    size_t errsz;
} ed;

static yaml_node_t *node(ed *d, int id) { return yaml_document_get_node(&d->doc, id); }

static int mark(ed *d, int id, int ov)
{
    if ((size_t)id >= d->nwho) {
        size_t nn = d->nwho ? d->nwho : 64;
        while (nn <= (size_t)id) nn *= 2;
        int *w = realloc(d->who, nn * sizeof *w);
        if (!w) return -1;
        for (size_t i = d->nwho; i < nn; i++) w[i] = -1;
        d->who = w;
        d->nwho = nn;
    }
    d->who[id] = ov;
    return 0;
}

/* Copies node `id` of src (a value's document) into d; returns the new id or 0. */
static int copy_node(ed *d, yaml_document_t *src, int id, int ov, int depth)
{
    yaml_node_t *n = yaml_document_get_node(src, id);
    if (!n || depth > KX_YAML_MAX_DEPTH) return 0;
    int nid = 0;
    if (n->type == YAML_SCALAR_NODE) {
        nid = yaml_document_add_scalar(&d->doc, NULL, n->data.scalar.value,
                                       (int)n->data.scalar.length, n->data.scalar.style);
        if (nid && mark(d, nid, ov)) return 0;
    } else if (n->type == YAML_SEQUENCE_NODE) {
        nid = yaml_document_add_sequence(&d->doc, NULL, n->data.sequence.style);
        if (!nid || mark(d, nid, ov)) return 0;
        n = yaml_document_get_node(src, id);
        size_t cnt = (size_t)(n->data.sequence.items.top - n->data.sequence.items.start);
        for (size_t i = 0; i < cnt; i++) {
            n = yaml_document_get_node(src, id);
            int c = copy_node(d, src, n->data.sequence.items.start[i], ov, depth + 1);
            if (!c || !yaml_document_append_sequence_item(&d->doc, nid, c)) return 0;
        }
    } else if (n->type == YAML_MAPPING_NODE) {
        nid = yaml_document_add_mapping(&d->doc, NULL, n->data.mapping.style);
        if (!nid || mark(d, nid, ov)) return 0;
        size_t cnt = (size_t)(n->data.mapping.pairs.top - n->data.mapping.pairs.start);
        for (size_t i = 0; i < cnt; i++) {
            n = yaml_document_get_node(src, id);
            yaml_node_pair_t pr = n->data.mapping.pairs.start[i];
            int k = copy_node(d, src, pr.key, ov, depth + 1);
            int v = k ? copy_node(d, src, pr.value, ov, depth + 1) : 0;
            if (!v || !yaml_document_append_mapping_pair(&d->doc, nid, k, v)) return 0;
        }
    }
    return nid;
}

static int load_doc(const char *text, size_t len, yaml_document_t *doc)
{
    yaml_parser_t p;
    if (!yaml_parser_initialize(&p)) return -1;
    yaml_parser_set_input_string(&p, (const unsigned char *)text, len);
    int ok = yaml_parser_load(&p, doc);
    yaml_parser_delete(&p);
    return ok ? 0 : -1;
}

/* The value of override o as a new node of d (0 on failure, message set). */
static int value_node(ed *d, const kx_override *o, int ov, const char *arg)
{
    kx_yaml_doc chk;
    char e2[600];
    size_t vl = strlen(o->value);
    if (kx_yaml_load_buffer(o->value, vl, "VALUE", &chk, e2, sizeof e2) != 0) {
        snprintf(d->err, d->errsz, "%s: the value is not accepted as YAML: %s", arg, e2);
        return 0;
    }
    int empty = chk.root == NULL;
    kx_yaml_free(&chk);
    if (empty) {
        int id = yaml_document_add_scalar(&d->doc, NULL, (yaml_char_t *)"", 0,
                                          YAML_PLAIN_SCALAR_STYLE);
        if (id && mark(d, id, ov)) id = 0;
        if (!id) snprintf(d->err, d->errsz, "%s: out of memory", arg);
        return id;
    }
    yaml_document_t vd;
    if (load_doc(o->value, vl, &vd) != 0) {
        snprintf(d->err, d->errsz, "%s: the value is not valid YAML", arg);
        return 0;
    }
    int id = copy_node(d, &vd, 1, ov, 0);
    yaml_document_delete(&vd);
    if (!id) snprintf(d->err, d->errsz, "%s: out of memory", arg);
    return id;
}

static const char *kind_name(const yaml_node_t *n)
{
    return n->type == YAML_SCALAR_NODE ? "a value"
         : n->type == YAML_SEQUENCE_NODE ? "a list" : "a mapping";
}

static int key_is(const yaml_node_t *k, const char *s)
{
    return k && k->type == YAML_SCALAR_NODE && k->data.scalar.length == strlen(s) &&
           !memcmp(k->data.scalar.value, s, k->data.scalar.length);
}

/* Keys of a phase of which the script takes exactly one. */
static const char *partner(const char *k)
{
    static const char *const pairs[][2] = {
        { "speed_kmh", "cycle_s" }, { "cycles", "duration_s" },
    };
    for (size_t i = 0; i < sizeof pairs / sizeof pairs[0]; i++) {
        if (!strcmp(k, pairs[i][0])) return pairs[i][1];
        if (!strcmp(k, pairs[i][1])) return pairs[i][0];
    }
    return NULL;
}

static void remove_pair(yaml_node_t *m, const char *key, yaml_document_t *doc)
{
    yaml_node_pair_t *a = m->data.mapping.pairs.start;
    size_t cnt = (size_t)(m->data.mapping.pairs.top - a);
    for (size_t i = 0; i < cnt; i++) {
        if (key_is(yaml_document_get_node(doc, a[i].key), key)) {
            memmove(a + i, a + i + 1, (cnt - i - 1) * sizeof *a);
            m->data.mapping.pairs.top--;
            return;
        }
    }
}

static int apply_one(ed *d, const kx_override *o, int ov)
{
    char arg[KX_OVERRIDE_PATH_MAX + 64];
    snprintf(arg, sizeof arg, "--set %s=%.40s%s", o->path, o->value,
             strlen(o->value) > 40 ? "..." : "");
    seg s[MAX_SEGS];
    int ns;
    char why[160];
    if (split_path(o->path, s, &ns, why, sizeof why) != 0) {
        snprintf(d->err, d->errsz, "%s: %s", arg, why);
        return -1;
    }
    char where[KX_OVERRIDE_PATH_MAX] = "";
    int cur = 1;                           /* the root */
    for (int i = 0; i < ns; i++) {
        int last = i == ns - 1;
        yaml_node_t *n = node(d, cur);
        if (s[i].is_index) {
            if (n->type != YAML_SEQUENCE_NODE) {
                snprintf(d->err, d->errsz, "%s: %s is %s in the script, not a list", arg,
                         where, kind_name(n));
                return -1;
            }
            size_t cnt = (size_t)(n->data.sequence.items.top - n->data.sequence.items.start);
            if (s[i].index >= cnt) {
                snprintf(d->err, d->errsz, "%s: %s has %zu item%s (%s[0] to %s[%zu]), no [%zu]",
                         arg, where, cnt, cnt == 1 ? "" : "s", where, where,
                         cnt ? cnt - 1 : 0, s[i].index);
                return -1;
            }
            if (last) {
                int v = value_node(d, o, ov, arg);
                if (!v) return -1;
                node(d, cur)->data.sequence.items.start[s[i].index] = v;
                return 0;
            }
            cur = n->data.sequence.items.start[s[i].index];
            kx_yaml_path_index(where, sizeof where, where, s[i].index);
            continue;
        }
        if (n->type != YAML_MAPPING_NODE) {
            snprintf(d->err, d->errsz, "%s: %s is %s in the script, not a mapping", arg,
                     where[0] ? where : "the script", kind_name(n));
            return -1;
        }
        yaml_node_pair_t *pr = NULL;
        size_t cnt = (size_t)(n->data.mapping.pairs.top - n->data.mapping.pairs.start);
        for (size_t j = 0; j < cnt; j++)
            if (key_is(node(d, n->data.mapping.pairs.start[j].key), s[i].key)) {
                pr = &n->data.mapping.pairs.start[j];
                break;
            }
        kx_yaml_path_key(where, sizeof where, where, s[i].key);
        if (last) {
            /* One of an exclusive pair of a phase replaces the other. */
            const char *other = partner(s[i].key);
            if (other && i >= 2 && s[i - 1].is_index && !s[i - 2].is_index &&
                !strcmp(s[i - 2].key, "phases"))
                remove_pair(n, other, &d->doc);
            /* the pair pointer may have moved: find it again after adding */
            int v = value_node(d, o, ov, arg);
            if (!v) return -1;
            n = node(d, cur);
            cnt = (size_t)(n->data.mapping.pairs.top - n->data.mapping.pairs.start);
            for (size_t j = 0; j < cnt; j++)
                if (key_is(node(d, n->data.mapping.pairs.start[j].key), s[i].key)) {
                    n->data.mapping.pairs.start[j].value = v;
                    return 0;
                }
            int k = yaml_document_add_scalar(&d->doc, NULL, (yaml_char_t *)s[i].key,
                                             (int)strlen(s[i].key), YAML_PLAIN_SCALAR_STYLE);
            if (!k || mark(d, k, ov) || !yaml_document_append_mapping_pair(&d->doc, cur, k, v)) {
                snprintf(d->err, d->errsz, "%s: out of memory", arg);
                return -1;
            }
            return 0;
        }
        if (pr) {
            cur = pr->value;
            continue;
        }
        if (s[i + 1].is_index) {
            snprintf(d->err, d->errsz, "%s: the script has no list %s to index", arg, where);
            return -1;
        }
        int k = yaml_document_add_scalar(&d->doc, NULL, (yaml_char_t *)s[i].key,
                                         (int)strlen(s[i].key), YAML_PLAIN_SCALAR_STYLE);
        int m = k ? yaml_document_add_mapping(&d->doc, NULL, YAML_ANY_MAPPING_STYLE) : 0;
        if (!m || mark(d, k, ov) || mark(d, m, ov) ||
            !yaml_document_append_mapping_pair(&d->doc, cur, k, m)) {
            snprintf(d->err, d->errsz, "%s: out of memory", arg);
            return -1;
        }
        cur = m;
    }
    return 0;
}

/* Depth-first visit in emission order: node, then items / key, value. */
typedef struct walk { entry *e; size_t n, cap; int fail; } walk;

static void push(walk *w, entry x)
{
    if (w->n == w->cap) {
        size_t nc = w->cap ? 2 * w->cap : 256;
        entry *ne = realloc(w->e, nc * sizeof *ne);
        if (!ne) { w->fail = 1; return; }
        w->e = ne;
        w->cap = nc;
    }
    w->e[w->n++] = x;
}

static void visit(yaml_document_t *doc, int id, const int *who, size_t nwho, walk *w,
                  int effective, size_t *k, int depth)
{
    yaml_node_t *n = yaml_document_get_node(doc, id);
    if (!n || w->fail || depth > KX_YAML_MAX_DEPTH + 2) return;
    if (!effective) {
        entry x = { 0, 0, (int)n->start_mark.line + 1, (int)n->start_mark.column + 1,
                    (size_t)id < nwho ? who[id] : -1 };
        push(w, x);
    } else if (*k < w->n) {
        w->e[*k].eline = (int)n->start_mark.line + 1;
        w->e[*k].ecol = (int)n->start_mark.column + 1;
        (*k)++;
    } else {
        w->fail = 1;
        return;
    }
    if (n->type == YAML_SEQUENCE_NODE) {
        size_t cnt = (size_t)(n->data.sequence.items.top - n->data.sequence.items.start);
        for (size_t i = 0; i < cnt; i++)
            visit(doc, n->data.sequence.items.start[i], who, nwho, w, effective, k, depth + 1);
    } else if (n->type == YAML_MAPPING_NODE) {
        size_t cnt = (size_t)(n->data.mapping.pairs.top - n->data.mapping.pairs.start);
        for (size_t i = 0; i < cnt; i++) {
            visit(doc, n->data.mapping.pairs.start[i].key, who, nwho, w, effective, k, depth + 1);
            visit(doc, n->data.mapping.pairs.start[i].value, who, nwho, w, effective, k, depth + 1);
        }
    }
}

typedef struct obuf { char *p; size_t n, cap; } obuf;

static int write_cb(void *ud, unsigned char *buf, size_t size)
{
    obuf *o = ud;
    if (o->n + size + 1 > o->cap) {
        size_t nc = o->cap ? o->cap : 4096;
        while (nc < o->n + size + 1) nc *= 2;
        char *np = realloc(o->p, nc);
        if (!np) return 0;
        o->p = np;
        o->cap = nc;
    }
    memcpy(o->p + o->n, buf, size);
    o->n += size;
    o->p[o->n] = 0;
    return 1;
}

int kx_override_apply(const char *text, size_t len, const char *name,
                      const kx_override *ov, int n, char **out, size_t *outlen,
                      kx_override_map **map, char *err, size_t errsz)
{
    *out = NULL;
    *outlen = 0;
    if (map) *map = NULL;
    kx_override_map *m = calloc(1, sizeof *m);
    if (!m || !(m->name = strdup(name))) {
        free(m);
        snprintf(err, errsz, "out of memory");
        return -1;
    }
    m->arg = calloc((size_t)(n > 0 ? n : 1), sizeof *m->arg);
    m->nov = n;
    for (int i = 0; i < n; i++) {
        size_t l = strlen(ov[i].path) + strlen(ov[i].value) + 8;
        if (m->arg && (m->arg[i] = malloc(l)))
            snprintf(m->arg[i], l, "--set %s=%s", ov[i].path, ov[i].value);
    }
    if (n == 0) {                       /* the file's own text */
        *out = malloc(len + 1);
        if (!*out) { kx_override_map_free(m); snprintf(err, errsz, "out of memory"); return -1; }
        memcpy(*out, text, len);
        (*out)[len] = 0;
        *outlen = len;
        if (map) *map = m; else kx_override_map_free(m);
        return 0;
    }
    /* The file as the strict reader sees it (its messages, its locations). */
    kx_yaml_doc chk;
    const kx_yaml_node *root;
    if (kx_yaml_load_buffer(text, len, name, &chk, err, errsz) != 0) {
        kx_override_map_free(m);
        return -1;
    }
    int rc = kx_yaml_doc_mapping(&chk, &root, err, errsz);
    kx_yaml_free(&chk);
    if (rc != 0) { kx_override_map_free(m); return -1; }

    ed d;
    memset(&d, 0, sizeof d);
    d.err = err;
    d.errsz = errsz;
    if (load_doc(text, len, &d.doc) != 0) {
        snprintf(err, errsz, "%s: not valid YAML", name);
        kx_override_map_free(m);
        return -1;
    }
    for (int i = 0; i < n; i++)
        if (apply_one(&d, &ov[i], i) != 0) {
            yaml_document_delete(&d.doc);
            free(d.who);
            kx_override_map_free(m);
            return -1;
        }
    walk w = { 0 };
    size_t k = 0;
    visit(&d.doc, 1, d.who, d.nwho, &w, 0, &k, 0);
    free(d.who);

    obuf o = { 0 };
    yaml_emitter_t em;
    int ok = yaml_emitter_initialize(&em);
    if (ok) {
        yaml_emitter_set_output(&em, write_cb, &o);
        yaml_emitter_set_unicode(&em, 1);
        yaml_emitter_set_width(&em, -1);
        ok = yaml_emitter_open(&em) && yaml_emitter_dump(&em, &d.doc) &&   /* dump frees d.doc */
             yaml_emitter_close(&em) && yaml_emitter_flush(&em);
        yaml_emitter_delete(&em);
    } else {
        yaml_document_delete(&d.doc);
    }
    if (!ok || !o.p || w.fail) {
        free(o.p);
        free(w.e);
        kx_override_map_free(m);
        snprintf(err, errsz, "%s: writing the effective script failed", name);
        return -1;
    }
    /* Locations in the effective text, visited in the same order. */
    yaml_document_t eff;
    if (load_doc(o.p, o.n, &eff) != 0) {
        free(o.p);
        free(w.e);
        kx_override_map_free(m);
        snprintf(err, errsz, "%s: the effective script does not parse again", name);
        return -1;
    }
    k = 0;
    visit(&eff, 1, NULL, 0, &w, 1, &k, 0);
    yaml_document_delete(&eff);
    if (w.fail || k != w.n) {
        free(o.p);
        free(w.e);
        kx_override_map_free(m);
        snprintf(err, errsz, "%s: the effective script's nodes do not match", name);
        return -1;
    }
    m->e = w.e;
    m->n = w.n;
    *out = o.p;
    *outlen = o.n;
    if (map) *map = m; else kx_override_map_free(m);
    return 0;
}

void kx_override_remap(const kx_override_map *m, char *msg, size_t msgsz)
{
    if (!m || !m->n || !msg || !msgsz) return;
    size_t nl = strlen(m->name);
    size_t cap = msgsz + 1024;
    char *res = malloc(cap);
    if (!res) return;
    size_t r = 0;
    const char *c = msg;
    while (*c && r + 1 < cap) {
        int line, col, used = 0;
        if (!strncmp(c, m->name, nl) && c[nl] == ':' &&
            sscanf(c + nl + 1, "%d:%d%n", &line, &col, &used) == 2 && used > 0) {
            const entry *hit = NULL;
            for (size_t i = 0; i < m->n; i++)
                if (m->e[i].eline == line && m->e[i].ecol == col) { hit = &m->e[i]; break; }
            if (!hit) {   /* a position inside a node: the nearest node before it */
                for (size_t i = 0; i < m->n; i++)
                    if (m->e[i].eline == line && m->e[i].ecol <= col &&
                        (!hit || m->e[i].ecol > hit->ecol)) hit = &m->e[i];
            }
            int w;
            if (hit && hit->ov >= 0 && hit->ov < m->nov && m->arg && m->arg[hit->ov])
                w = snprintf(res + r, cap - r, "%s", m->arg[hit->ov]);
            else if (hit)
                w = snprintf(res + r, cap - r, "%s:%d:%d", m->name, hit->oline, hit->ocol);
            else
                w = snprintf(res + r, cap - r, "%s (after --set):%d:%d", m->name, line, col);
            if (w < 0) break;
            r += (size_t)w;
            if (r >= cap) r = cap - 1;
            c += nl + 1 + used;
            continue;
        }
        res[r++] = *c++;
    }
    res[r < cap ? r : cap - 1] = 0;
    snprintf(msg, msgsz, "%s", res);
    free(res);
}

void kx_override_map_free(kx_override_map *m)
{
    if (!m) return;
    if (m->arg)
        for (int i = 0; i < m->nov; i++) free(m->arg[i]);
    free(m->arg);
    free(m->e);
    free(m->name);
    free(m);
}

int kx_override_read_file(const char *path, char **buf, size_t *len,
                          char *err, size_t errsz)
{
    *len = 0;
    return kx_read_regular_st(path, "a session script", KX_YAML_MAX_BYTES, buf,
                              len, err, errsz);
}
