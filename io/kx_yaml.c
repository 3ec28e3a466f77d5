/*
** kx_yaml — a strict YAML reader with locations (see kx_yaml.h).
**
** Loading: the input is read whole (at most KX_YAML_MAX_BYTES), a UTF-8 BOM
** is stripped, NUL bytes and invalid UTF-8 are refused by a pre-scan (which
** knows exact positions; libyaml's reader errors only carry a byte offset),
** then libyaml's event stream is folded into a tree with an explicit stack
** of open collections.  Everything libyaml would accept but this reader
** refuses (anchors, aliases, tags, duplicate or non-scalar keys, a second
** document, deep nesting) is refused at the event that brings it.
*/
#define _POSIX_C_SOURCE 200809L

#include "kx_yaml.h"
#include "kx_path.h"
#include "kx_base.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <locale.h>
#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml.h>

#define TEXT_MAX 48          /* characters of user text echoed in messages */
#define NUMBER_MAX 256       /* longest number text accepted, bytes */

/* ------------------------------------------------------------------ */
/* messages                                                            */
/* ------------------------------------------------------------------ */

/* Appends to buf at *pos (always NUL-terminated, truncates silently). */
static void app(char *buf, size_t bufsz, size_t *pos, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
static void app(char *buf, size_t bufsz, size_t *pos, const char *fmt, ...)
{
    va_list ap;
    int n;
    if (!buf || bufsz == 0 || *pos >= bufsz - 1)
        return;
    va_start(ap, fmt);
    n = vsnprintf(buf + *pos, bufsz - *pos, fmt, ap);
    va_end(ap);
    if (n < 0)
        return;
    *pos += (size_t)n;
    if (*pos > bufsz - 1)
        *pos = bufsz - 1;
}

/* Appends user text with non-printable bytes as \xNN, at most maxch
** characters, then "..." if cut. */
static void app_text(char *buf, size_t bufsz, size_t *pos, const char *s,
                     size_t len, size_t maxch)
{
    size_t i, nch = 0;
    for (i = 0; i < len; i++) {
        unsigned char c = (unsigned char)s[i];
        if ((c & 0xC0) != 0x80) {
            if (nch == maxch) {
                app(buf, bufsz, pos, "...");
                return;
            }
            nch++;
        }
        if (c < 0x20 || c == 0x7F)
            app(buf, bufsz, pos, "\\x%02X", c);
        else if (c == 0xC2 && i + 1 < len && (unsigned char)s[i + 1] >= 0x80 &&
                 (unsigned char)s[i + 1] <= 0x9F) {
            app(buf, bufsz, pos, "\\u%04X", (unsigned char)s[i + 1]);
            i++;
        } else
            app(buf, bufsz, pos, "%c", (char)c);
    }
}

/* "FILE:LINE:COL: PATH: message"; the path part is left out when empty. */
static int vfail(char *err, size_t errsz, const char *file, int line, int col,
                 const char *path, const char *fmt, va_list ap)
{
    size_t pos = 0;
    if (!err || errsz == 0)
        return KX_BAD_INPUT;
    err[0] = '\0';
    if (line > 0)
        app(err, errsz, &pos, "%s:%d:%d: ", file ? file : "<input>", line, col);
    else
        app(err, errsz, &pos, "%s: ", file ? file : "<input>");
    if (path && path[0])
        app(err, errsz, &pos, "%s: ", path);
    if (pos < errsz - 1) {
        int n = vsnprintf(err + pos, errsz - pos, fmt, ap);
        (void)n;
    }
    return KX_BAD_INPUT;
}

static int fail(char *err, size_t errsz, const char *file, int line, int col,
                const char *path, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 7, 8)))
#endif
    ;
static int fail(char *err, size_t errsz, const char *file, int line, int col,
                const char *path, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfail(err, errsz, file, line, col, path, fmt, ap);
    va_end(ap);
    return KX_BAD_INPUT;
}

/* A node's location with an explicit path (name) for messages. */
static int node_fail(const kx_yaml_node *nd, const char *path, char *err, size_t errsz,
                     const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;
static int node_fail(const kx_yaml_node *nd, const char *path, char *err, size_t errsz,
                     const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfail(err, errsz, nd ? nd->file : NULL, nd ? nd->line : 0, nd ? nd->col : 0,
          path, fmt, ap);
    va_end(ap);
    return KX_BAD_INPUT;
}

const char *kx_yaml_where(const kx_yaml_node *node, char *buf, size_t bufsz)
{
    if (!buf || bufsz == 0)
        return buf;
    if (!node)
        snprintf(buf, bufsz, "<no node>");
    else
        snprintf(buf, bufsz, "%s:%d:%d", node->file ? node->file : "<input>",
                 node->line, node->col);
    return buf;
}

const char *kx_yaml_path(const kx_yaml_node *node, char *buf, size_t bufsz)
{
    const kx_yaml_node *chain[KX_YAML_MAX_DEPTH + 2];
    size_t depth = 0, pos = 0;
    const kx_yaml_node *nd;
    if (!buf || bufsz == 0)
        return buf;
    buf[0] = '\0';
    for (nd = node; nd && nd->parent && depth < KX_YAML_MAX_DEPTH + 2; nd = nd->parent)
        chain[depth++] = nd;
    while (depth > 0) {
        const kx_yaml_node *c = chain[--depth];
        const kx_yaml_node *p = c->parent;
        if (p->kind == KX_YAML_SEQUENCE) {
            app(buf, bufsz, &pos, "[%zu]", c->index);
        } else {
            const kx_yaml_node *key = p->child[2 * c->index];
            if (pos > 0)
                app(buf, bufsz, &pos, ".");
            if (key)
                app_text(buf, bufsz, &pos, key->str, key->len, TEXT_MAX);
        }
    }
    return buf;
}

const char *kx_yaml_path_key(char *buf, size_t bufsz, const char *base, const char *key)
{
    size_t n;
    if (!buf || bufsz == 0)
        return buf;
    if (base == buf) {              /* appending in place */
        n = strlen(buf);
        if (n < bufsz - 1)
            snprintf(buf + n, bufsz - n, "%s%s", n ? "." : "", key ? key : "");
    } else if (base && base[0])
        snprintf(buf, bufsz, "%s.%s", base, key ? key : "");
    else
        snprintf(buf, bufsz, "%s", key ? key : "");
    return buf;
}

const char *kx_yaml_path_index(char *buf, size_t bufsz, const char *base, size_t i)
{
    size_t n;
    if (!buf || bufsz == 0)
        return buf;
    if (base == buf) {              /* appending in place */
        n = strlen(buf);
        if (n < bufsz - 1)
            snprintf(buf + n, bufsz - n, "[%zu]", i);
    } else
        snprintf(buf, bufsz, "%s[%zu]", base ? base : "", i);
    return buf;
}

int kx_yaml_error(const kx_yaml_node *node, char *err, size_t errsz, const char *fmt, ...)
{
    char path[512];
    va_list ap;
    kx_yaml_path(node, path, sizeof path);
    va_start(ap, fmt);
    vfail(err, errsz, node ? node->file : NULL, node ? node->line : 0,
          node ? node->col : 0, path, fmt, ap);
    va_end(ap);
    return KX_BAD_INPUT;
}

/* ------------------------------------------------------------------ */
/* loading                                                             */
/* ------------------------------------------------------------------ */

static void node_free(kx_yaml_node *nd)
{
    size_t i, nchild;
    if (!nd)
        return;
    nchild = nd->kind == KX_YAML_MAPPING ? 2 * nd->n : nd->n;
    if (nd->child)
        for (i = 0; i < nchild; i++)
            node_free(nd->child[i]);
    free(nd->child);
    free(nd->str);
    free(nd);
}

void kx_yaml_free(kx_yaml_doc *doc)
{
    if (!doc)
        return;
    node_free(doc->root);
    free(doc->file);
    memset(doc, 0, sizeof *doc);
}

/* Line and column (1-based, columns in characters) of a byte offset. */
static void offset_pos(const unsigned char *s, size_t len, size_t off, int *line, int *col)
{
    size_t i;
    int l = 1, c = 1;
    if (off > len)
        off = len;
    for (i = 0; i < off; i++) {
        if (s[i] == '\n') {
            l++;
            c = 1;
        } else if (s[i] == '\r') {
            if (!(i + 1 < len && s[i + 1] == '\n')) {
                l++;
                c = 1;
            }
        } else if ((s[i] & 0xC0) != 0x80) {
            c++;
        }
    }
    *line = l;
    *col = c;
}

/* NUL bytes and invalid UTF-8, with exact positions. */
static int prescan(const unsigned char *s, size_t len, const char *file,
                   char *err, size_t errsz)
{
    size_t i = 0;
    while (i < len) {
        unsigned c = s[i], cp, min;
        size_t n, k;
        int line, col;
        if (c == 0) {
            offset_pos(s, len, i, &line, &col);
            return fail(err, errsz, file, line, col, NULL, "NUL byte in input");
        }
        if (c < 0x80) {
            i++;
            continue;
        }
        if ((c & 0xE0) == 0xC0) {
            n = 1; cp = c & 0x1F; min = 0x80;
        } else if ((c & 0xF0) == 0xE0) {
            n = 2; cp = c & 0x0F; min = 0x800;
        } else if ((c & 0xF8) == 0xF0) {
            n = 3; cp = c & 0x07; min = 0x10000;
        } else {
            goto bad;
        }
        if (i + n >= len)
            goto bad;
        for (k = 1; k <= n; k++) {
            if ((s[i + k] & 0xC0) != 0x80)
                goto bad;
            cp = (cp << 6) | (s[i + k] & 0x3F);
        }
        if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
            goto bad;
        i += n + 1;
        continue;
    bad:
        offset_pos(s, len, i, &line, &col);
        return fail(err, errsz, file, line, col, NULL,
                    "invalid UTF-8 (byte 0x%02X)", c);
    }
    return 0;
}

struct frame {
    kx_yaml_node *node;
    size_t nchild, cap;
};

typedef struct builder {
    kx_yaml_doc *doc;
    struct frame stack[KX_YAML_MAX_DEPTH];
    int depth;
    size_t nnodes;
    int ndocs;
    char *err;
    size_t errsz;
} builder;

static int mark_fail(builder *b, yaml_mark_t m, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static int mark_fail(builder *b, yaml_mark_t m, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfail(b->err, b->errsz, b->doc->file, (int)m.line + 1, (int)m.column + 1, NULL, fmt, ap);
    va_end(ap);
    return KX_BAD_INPUT;
}

/* "!!str" for the standard tags, the tag itself otherwise. */
static void tag_text(const yaml_char_t *tag, char *buf, size_t bufsz)
{
    static const char std[] = "tag:yaml.org,2002:";
    size_t pos = 0;
    const char *t = (const char *)tag;
    buf[0] = '\0';
    if (strncmp(t, std, sizeof std - 1) == 0) {
        app(buf, bufsz, &pos, "!!");
        t += sizeof std - 1;
    }
    app_text(buf, bufsz, &pos, t, strlen(t), TEXT_MAX);
}

static int check_props(builder *b, yaml_mark_t m, const yaml_char_t *anchor,
                       const yaml_char_t *tag)
{
    char text[TEXT_MAX * 4 + 8];
    if (anchor) {
        size_t pos = 0;
        text[0] = '\0';
        app_text(text, sizeof text, &pos, (const char *)anchor,
                 strlen((const char *)anchor), TEXT_MAX);
        return mark_fail(b, m, "anchors are not allowed (&%s)", text);
    }
    if (tag) {
        tag_text(tag, text, sizeof text);
        return mark_fail(b, m, "tags are not allowed (%s)", text);
    }
    return 0;
}

/* Creates a node at mark m and hangs it on the open collection (or makes it
** the root).  Keys must be non-empty scalars. */
static int add_node(builder *b, int kind, yaml_mark_t m, kx_yaml_node **out)
{
    kx_yaml_node *nd;
    *out = NULL;
    if (b->nnodes >= KX_YAML_MAX_NODES)
        return mark_fail(b, m, "more than %d nodes in the document", KX_YAML_MAX_NODES);
    if (b->depth > 0) {
        struct frame *f = &b->stack[b->depth - 1];
        if (f->node->kind == KX_YAML_MAPPING && f->nchild % 2 == 0 &&
            kind != KX_YAML_SCALAR)
            return mark_fail(b, m, "mapping keys must be scalars (found a %s)",
                             kind == KX_YAML_MAPPING ? "mapping" : "sequence");
    }
    nd = calloc(1, sizeof *nd);
    if (!nd)
        return mark_fail(b, m, "out of memory");
    nd->kind = kind;
    nd->line = (int)m.line + 1;
    nd->col = (int)m.column + 1;
    nd->file = b->doc->file;
    b->nnodes++;
    if (b->depth == 0) {
        b->doc->root = nd;
    } else {
        struct frame *f = &b->stack[b->depth - 1];
        kx_yaml_node *p = f->node;
        if (f->nchild == f->cap) {
            size_t ncap = f->cap ? 2 * f->cap : 4, i;
            kx_yaml_node **nc;
            if (ncap > SIZE_MAX / sizeof *nc ||
                !(nc = realloc(p->child, ncap * sizeof *nc))) {
                free(nd);
                return mark_fail(b, m, "out of memory");
            }
            for (i = f->cap; i < ncap; i++)
                nc[i] = NULL;
            p->child = nc;
            f->cap = ncap;
        }
        nd->parent = p;
        if (p->kind == KX_YAML_MAPPING) {
            nd->index = f->nchild / 2;
            nd->is_key = f->nchild % 2 == 0;
        } else {
            nd->index = f->nchild;
        }
        p->child[f->nchild++] = nd;
        p->n = p->kind == KX_YAML_MAPPING ? (f->nchild + 1) / 2 : f->nchild;
    }
    *out = nd;
    return 0;
}

static int key_cmp(const void *pa, const void *pb)
{
    const kx_yaml_node *a = *(const kx_yaml_node *const *)pa;
    const kx_yaml_node *b = *(const kx_yaml_node *const *)pb;
    size_t n = a->len < b->len ? a->len : b->len;
    int c = memcmp(a->str, b->str, n);
    if (c)
        return c;
    if (a->len != b->len)
        return a->len < b->len ? -1 : 1;
    return a->index < b->index ? -1 : a->index > b->index;
}

/* Duplicate keys of a closed mapping: sorted, the first repeat in file order. */
static int check_duplicates(builder *b, const kx_yaml_node *map)
{
    const kx_yaml_node **keys, *dup = NULL, *first = NULL;
    size_t i, n = map->n;
    if (n < 2)
        return 0;
    keys = malloc(n * sizeof *keys);
    if (!keys)
        return fail(b->err, b->errsz, map->file, map->line, map->col, NULL, "out of memory");
    for (i = 0; i < n; i++)
        keys[i] = map->child[2 * i];
    qsort(keys, n, sizeof *keys, key_cmp);
    for (i = 1; i < n; i++) {
        const kx_yaml_node *a = keys[i - 1], *c = keys[i];
        if (a->len == c->len && memcmp(a->str, c->str, a->len) == 0 &&
            (!dup || c->index < dup->index)) {
            size_t j = i - 1;
            while (j > 0 && keys[j - 1]->len == c->len &&
                   memcmp(keys[j - 1]->str, c->str, c->len) == 0)
                j--;
            dup = c;
            first = keys[j];
        }
    }
    free(keys);
    if (dup) {
        char path[512], text[TEXT_MAX * 4 + 8];
        size_t pos = 0;
        text[0] = '\0';
        app_text(text, sizeof text, &pos, dup->str, dup->len, TEXT_MAX);
        kx_yaml_path(map, path, sizeof path);
        return fail(b->err, b->errsz, dup->file, dup->line, dup->col, path,
                    "duplicate key '%s' (first at %d:%d)", text, first->line, first->col);
    }
    return 0;
}

static int on_event(builder *b, const yaml_event_t *e, int *done)
{
    kx_yaml_node *nd;
    switch (e->type) {
    case YAML_STREAM_START_EVENT:
    case YAML_NO_EVENT:
        return 0;
    case YAML_STREAM_END_EVENT:
        b->doc->end_line = (int)e->start_mark.line + 1;
        b->doc->end_col = (int)e->start_mark.column + 1;
        *done = 1;
        return 0;
    case YAML_DOCUMENT_START_EVENT:
        if (b->ndocs > 0)
            return mark_fail(b, e->start_mark,
                             "more than one document (a file holds exactly one)");
        b->ndocs++;
        if (e->data.document_start.tag_directives.start !=
            e->data.document_start.tag_directives.end)
            return mark_fail(b, e->start_mark, "%%TAG directives are not allowed");
        return 0;
    case YAML_DOCUMENT_END_EVENT:
        return 0;
    case YAML_ALIAS_EVENT: {
        char text[TEXT_MAX * 4 + 8];
        size_t pos = 0;
        const char *a = (const char *)e->data.alias.anchor;
        text[0] = '\0';
        app_text(text, sizeof text, &pos, a, strlen(a), TEXT_MAX);
        return mark_fail(b, e->start_mark, "aliases are not allowed (*%s)", text);
    }
    case YAML_SCALAR_EVENT:
        if (check_props(b, e->start_mark, e->data.scalar.anchor, e->data.scalar.tag))
            return KX_BAD_INPUT;
        if (add_node(b, KX_YAML_SCALAR, e->start_mark, &nd))
            return KX_BAD_INPUT;
        nd->plain = e->data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
        nd->len = e->data.scalar.length;
        nd->str = malloc(nd->len + 1);
        if (!nd->str)
            return mark_fail(b, e->start_mark, "out of memory");
        memcpy(nd->str, e->data.scalar.value, nd->len);
        nd->str[nd->len] = '\0';
        if (nd->is_key && nd->len == 0)
            return mark_fail(b, e->start_mark, "empty mapping key");
        return 0;
    case YAML_SEQUENCE_START_EVENT:
    case YAML_MAPPING_START_EVENT: {
        int seq = e->type == YAML_SEQUENCE_START_EVENT;
        if (check_props(b, e->start_mark,
                        seq ? e->data.sequence_start.anchor : e->data.mapping_start.anchor,
                        seq ? e->data.sequence_start.tag : e->data.mapping_start.tag))
            return KX_BAD_INPUT;
        if (b->depth >= KX_YAML_MAX_DEPTH)
            return mark_fail(b, e->start_mark, "nesting deeper than %d levels",
                             KX_YAML_MAX_DEPTH);
        if (add_node(b, seq ? KX_YAML_SEQUENCE : KX_YAML_MAPPING, e->start_mark, &nd))
            return KX_BAD_INPUT;
        b->stack[b->depth].node = nd;
        b->stack[b->depth].nchild = 0;
        b->stack[b->depth].cap = 0;
        b->depth++;
        return 0;
    }
    case YAML_SEQUENCE_END_EVENT:
    case YAML_MAPPING_END_EVENT: {
        struct frame *f;
        if (b->depth == 0)
            return mark_fail(b, e->start_mark, "internal error: unbalanced collection end");
        f = &b->stack[--b->depth];
        if (f->node->kind == KX_YAML_MAPPING) {
            f->node->n = f->nchild / 2;
            return check_duplicates(b, f->node);
        }
        return 0;
    }
    }
    return 0;
}

static int parse(builder *b, const unsigned char *s, size_t len)
{
    yaml_parser_t p;
    yaml_event_t e;
    int done = 0, rc = 0;
    if (!yaml_parser_initialize(&p))
        return fail(b->err, b->errsz, b->doc->file, 0, 0, NULL, "out of memory");
    yaml_parser_set_encoding(&p, YAML_UTF8_ENCODING);
    yaml_parser_set_input_string(&p, s, len);
    while (!done) {
        if (!yaml_parser_parse(&p, &e)) {
            const char *prob = p.problem ? p.problem : "unknown error";
            if (p.error == YAML_MEMORY_ERROR) {
                fail(b->err, b->errsz, b->doc->file, 0, 0, NULL, "out of memory");
            } else if (p.error == YAML_READER_ERROR) {
                int line, col;
                offset_pos(s, len, p.problem_offset, &line, &col);
                if (p.problem_value >= 0)
                    fail(b->err, b->errsz, b->doc->file, line, col, NULL,
                         "%s (character 0x%02X)", prob, (unsigned)p.problem_value);
                else
                    fail(b->err, b->errsz, b->doc->file, line, col, NULL, "%s", prob);
            } else if (p.context) {
                fail(b->err, b->errsz, b->doc->file, (int)p.problem_mark.line + 1,
                     (int)p.problem_mark.column + 1, NULL,
                     "syntax error: %s (%s at %d:%d)", prob, p.context,
                     (int)p.context_mark.line + 1, (int)p.context_mark.column + 1);
            } else {
                fail(b->err, b->errsz, b->doc->file, (int)p.problem_mark.line + 1,
                     (int)p.problem_mark.column + 1, NULL, "syntax error: %s", prob);
            }
            rc = KX_BAD_INPUT;
            break;
        }
        rc = on_event(b, &e, &done);
        yaml_event_delete(&e);
        if (rc)
            break;
    }
    yaml_parser_delete(&p);
    return rc;
}

int kx_yaml_load_buffer(const char *buf, size_t len, const char *name,
                        kx_yaml_doc *doc, char *err, size_t errsz)
{
    builder b;
    const unsigned char *s = (const unsigned char *)buf;
    if (err && errsz)
        err[0] = '\0';
    if (!doc)
        return fail(err, errsz, name, 0, 0, NULL, "internal error: no document");
    memset(doc, 0, sizeof *doc);
    doc->file = strdup(name ? name : "<buffer>");
    if (!doc->file)
        return fail(err, errsz, name, 0, 0, NULL, "out of memory");
    if (!buf && len) {
        fail(err, errsz, doc->file, 0, 0, NULL, "internal error: no buffer");
        kx_yaml_free(doc);
        return KX_BAD_INPUT;
    }
    if (len > KX_YAML_MAX_BYTES) {
        fail(err, errsz, doc->file, 0, 0, NULL, "input too large (%zu bytes, limit %u)",
             len, (unsigned)KX_YAML_MAX_BYTES);
        kx_yaml_free(doc);
        return KX_BAD_INPUT;
    }
    if (len >= 3 && s[0] == 0xEF && s[1] == 0xBB && s[2] == 0xBF) {
        s += 3;
        len -= 3;
    }
    memset(&b, 0, sizeof b);
    b.doc = doc;
    b.err = err;
    b.errsz = errsz;
    if (prescan(s, len, doc->file, err, errsz) || parse(&b, s, len)) {
        kx_yaml_free(doc);
        return KX_BAD_INPUT;
    }
    return 0;
}

int kx_yaml_load_file(const char *path, kx_yaml_doc *doc, char *err, size_t errsz)
{
    char *buf;
    size_t len = 0;
    int rc;
    if (doc)
        memset(doc, 0, sizeof *doc);
    if (!path || !path[0])
        return fail(err, errsz, "<input>", 0, 0, NULL, "no file name given");
    rc = kx_read_regular_st(path, "a YAML file", KX_YAML_MAX_BYTES, &buf, &len, err, errsz);
    if (rc != KX_OK)
        return rc;
    rc = kx_yaml_load_buffer(buf, len, path, doc, err, errsz);
    free(buf);
    return rc;
}

/* ------------------------------------------------------------------ */
/* structure                                                           */
/* ------------------------------------------------------------------ */

/* What a node is, for "got ..." in messages. */
static void describe(const kx_yaml_node *nd, char *buf, size_t bufsz)
{
    size_t pos = 0;
    buf[0] = '\0';
    if (nd->kind == KX_YAML_SEQUENCE)
        app(buf, bufsz, &pos, "a sequence");
    else if (nd->kind == KX_YAML_MAPPING)
        app(buf, bufsz, &pos, "a mapping");
    else if (nd->plain && nd->len == 0)
        app(buf, bufsz, &pos, "an empty value");
    else if (!nd->plain) {
        app(buf, bufsz, &pos, "the quoted string \"");
        app_text(buf, bufsz, &pos, nd->str, nd->len, TEXT_MAX);
        app(buf, bufsz, &pos, "\"");
    } else
        app_text(buf, bufsz, &pos, nd->str, nd->len, TEXT_MAX);
}

/* The name used in messages: given, or the node's path. */
static const char *name_of(const kx_yaml_node *nd, const char *name, char *buf, size_t bufsz)
{
    if (name)
        return name;
    return kx_yaml_path(nd, buf, bufsz);
}

int kx_yaml_doc_mapping(const kx_yaml_doc *doc, const kx_yaml_node **out,
                        char *err, size_t errsz)
{
    char what[TEXT_MAX * 4 + 32];
    if (out)
        *out = NULL;
    if (!doc || !doc->root)
        return fail(err, errsz, doc ? doc->file : NULL, doc ? (doc->end_line ? doc->end_line : 1) : 0,
                    doc ? (doc->end_col ? doc->end_col : 1) : 0, NULL,
                    "empty document (expected a mapping)");
    if (doc->root->kind != KX_YAML_MAPPING) {
        /* A file that is not a mapping may be any file at all (a
        ** password file given by mistake): its text is never quoted. */
        if (doc->root->kind == KX_YAML_SCALAR && !(doc->root->plain && doc->root->len == 0))
            snprintf(what, sizeof what, "plain text (%zu bytes), not a YAML mapping",
                     doc->root->len);
        else
            describe(doc->root, what, sizeof what);
        return node_fail(doc->root, NULL, err, errsz,
                         "expected a mapping at the top level, got %s", what);
    }
    if (out)
        *out = doc->root;
    return 0;
}

const kx_yaml_node *kx_yaml_map_find(const kx_yaml_node *map, const char *key)
{
    size_t i, klen;
    if (!map || map->kind != KX_YAML_MAPPING || !key)
        return NULL;
    klen = strlen(key);
    for (i = 0; i < map->n; i++) {
        const kx_yaml_node *k = map->child[2 * i];
        if (k && k->len == klen && memcmp(k->str, key, klen) == 0)
            return map->child[2 * i + 1];
    }
    return NULL;
}

const kx_yaml_node *kx_yaml_map_key(const kx_yaml_node *map, size_t i)
{
    if (!map || map->kind != KX_YAML_MAPPING || i >= map->n)
        return NULL;
    return map->child[2 * i];
}

const kx_yaml_node *kx_yaml_map_value(const kx_yaml_node *map, size_t i)
{
    if (!map || map->kind != KX_YAML_MAPPING || i >= map->n)
        return NULL;
    return map->child[2 * i + 1];
}

const kx_yaml_node *kx_yaml_seq_item(const kx_yaml_node *seq, size_t i)
{
    if (!seq || seq->kind != KX_YAML_SEQUENCE || i >= seq->n)
        return NULL;
    return seq->child[i];
}

int kx_yaml_expect_mapping(const kx_yaml_node *node, const char *name,
                           char *err, size_t errsz)
{
    char pbuf[512], what[TEXT_MAX * 4 + 32];
    if (!node)
        return fail(err, errsz, NULL, 0, 0, name, "expected a mapping, got nothing");
    if (node->kind == KX_YAML_MAPPING)
        return 0;
    describe(node, what, sizeof what);
    return node_fail(node, name_of(node, name, pbuf, sizeof pbuf), err, errsz,
                     "expected a mapping, got %s", what);
}

int kx_yaml_expect_sequence(const kx_yaml_node *node, const char *name,
                            size_t min_items, size_t max_items,
                            char *err, size_t errsz)
{
    char pbuf[512], what[TEXT_MAX * 4 + 32];
    const char *nm;
    if (!node)
        return fail(err, errsz, NULL, 0, 0, name, "expected a sequence, got nothing");
    nm = name_of(node, name, pbuf, sizeof pbuf);
    if (node->kind != KX_YAML_SEQUENCE) {
        describe(node, what, sizeof what);
        return node_fail(node, nm, err, errsz, "expected a sequence, got %s", what);
    }
    if (node->n < min_items || node->n > max_items) {
        if (min_items == max_items)
            return node_fail(node, nm, err, errsz, "expected %zu items, got %zu",
                             min_items, node->n);
        if (max_items == (size_t)-1)
            return node_fail(node, nm, err, errsz, "expected at least %zu items, got %zu",
                             min_items, node->n);
        return node_fail(node, nm, err, errsz, "expected %zu to %zu items, got %zu",
                         min_items, max_items, node->n);
    }
    return 0;
}

/* Edit distance (optimal string alignment: insertions, deletions,
** substitutions, adjacent swaps; case differences cost nothing) between
** a[0..na) and b, capped: returns cap + 1 when it is larger. */
static size_t key_distance(const char *a, size_t na, const char *b, size_t cap)
{
    size_t nb = strlen(b), d[3][65];
    if (na > 64 || nb > 64)
        return cap + 1;
    for (size_t j = 0; j <= nb; j++)
        d[0][j] = j;
    for (size_t i = 1; i <= na; i++) {
        size_t *r = d[i % 3], *p = d[(i + 2) % 3], *pp = d[(i + 1) % 3];
        r[0] = i;
        for (size_t j = 1; j <= nb; j++) {
            int ca = tolower((unsigned char)a[i - 1]), cb = tolower((unsigned char)b[j - 1]);
            size_t v = p[j - 1] + (ca != cb);
            if (p[j] + 1 < v) v = p[j] + 1;
            if (r[j - 1] + 1 < v) v = r[j - 1] + 1;
            if (i > 1 && j > 1 && ca == tolower((unsigned char)b[j - 2]) &&
                tolower((unsigned char)a[i - 2]) == cb && pp[j - 2] + 1 < v)
                v = pp[j - 2] + 1;
            r[j] = v;
        }
    }
    return d[na % 3][nb] > cap ? cap + 1 : d[na % 3][nb];
}

/* The allowed key nearest to the unknown one (at most 2 edits, and fewer
** than half its length), or NULL; a tie is no suggestion. */
static const char *nearest_key(const char *k, size_t len, const char *const allowed[])
{
    const char *best = NULL;
    size_t bd = 3;
    int tie = 0;
    for (size_t j = 0; allowed && allowed[j]; j++) {
        size_t dd = key_distance(k, len, allowed[j], 2);
        if (dd > 2 || 2 * dd >= strlen(allowed[j]))
            continue;
        if (dd < bd) {
            bd = dd;
            best = allowed[j];
            tie = 0;
        } else if (dd == bd) {
            tie = 1;
        }
    }
    return tie ? NULL : best;
}

int kx_yaml_map_check_keys(const kx_yaml_node *map, const char *const allowed[],
                           const char *path, char *err, size_t errsz)
{
    char pbuf[512];
    size_t i, j;
    if (kx_yaml_expect_mapping(map, path, err, errsz))
        return KX_BAD_INPUT;
    path = name_of(map, path, pbuf, sizeof pbuf);
    for (i = 0; i < map->n; i++) {
        const kx_yaml_node *k = map->child[2 * i];
        int ok = 0;
        for (j = 0; allowed && allowed[j]; j++)
            if (strlen(allowed[j]) == k->len && memcmp(allowed[j], k->str, k->len) == 0) {
                ok = 1;
                break;
            }
        if (!ok) {
            char msg[1024];
            size_t pos = 0;
            msg[0] = '\0';
            const char *near = nearest_key(k->str, k->len, allowed);
            app(msg, sizeof msg, &pos, "unknown key '");
            app_text(msg, sizeof msg, &pos, k->str, k->len, TEXT_MAX);
            if (!allowed || !allowed[0]) {
                app(msg, sizeof msg, &pos, "' (no keys allowed here)");
            } else {
                if (near)
                    app(msg, sizeof msg, &pos, "': did you mean '%s'? (expected one of:", near);
                else
                    app(msg, sizeof msg, &pos, "' (expected one of:");
                for (j = 0; allowed[j]; j++)
                    app(msg, sizeof msg, &pos, "%s %s", j ? "," : "", allowed[j]);
                app(msg, sizeof msg, &pos, ")");
            }
            return node_fail(k, path, err, errsz, "%s", msg);
        }
    }
    return 0;
}

/* A required child: the value, or an error at the map naming the key. */
static const kx_yaml_node *need(const kx_yaml_node *map, const char *key,
                                char *err, size_t errsz)
{
    char pbuf[512];
    const kx_yaml_node *v;
    if (kx_yaml_expect_mapping(map, NULL, err, errsz))
        return NULL;
    v = kx_yaml_map_find(map, key);
    if (!v)
        node_fail(map, kx_yaml_path(map, pbuf, sizeof pbuf), err, errsz,
                  "missing key '%s'", key);
    return v;
}

int kx_yaml_get_mapping(const kx_yaml_node *map, const char *key,
                        const kx_yaml_node **out, char *err, size_t errsz)
{
    const kx_yaml_node *v = need(map, key, err, errsz);
    *out = NULL;
    if (!v || kx_yaml_expect_mapping(v, NULL, err, errsz))
        return KX_BAD_INPUT;
    *out = v;
    return 0;
}

int kx_yaml_get_sequence(const kx_yaml_node *map, const char *key,
                         size_t min_items, size_t max_items,
                         const kx_yaml_node **out, char *err, size_t errsz)
{
    const kx_yaml_node *v = need(map, key, err, errsz);
    *out = NULL;
    if (!v || kx_yaml_expect_sequence(v, NULL, min_items, max_items, err, errsz))
        return KX_BAD_INPUT;
    *out = v;
    return 0;
}

/* ------------------------------------------------------------------ */
/* values                                                              */
/* ------------------------------------------------------------------ */

static void fmt_bounds(char *buf, size_t bufsz, double lo, double hi, int bounds)
{
    snprintf(buf, bufsz, "%c%.15g, %.15g%c", (bounds & KX_YAML_LO_OPEN) ? '(' : '[', lo, hi,
             (bounds & KX_YAML_HI_OPEN) ? ')' : ']');
}

/* YAML 1.2 core float syntax, minus leading zeros: [+-]?(D+(.D*)?|.D+)([eE][+-]?D+)? */
static int number_syntax(const char *s, size_t len)
{
    size_t i = 0, i0, nint, nfrac = 0;
    if (i < len && (s[i] == '+' || s[i] == '-'))
        i++;
    i0 = i;
    while (i < len && s[i] >= '0' && s[i] <= '9')
        i++;
    nint = i - i0;
    if (i < len && s[i] == '.') {
        i++;
        while (i < len && s[i] >= '0' && s[i] <= '9') {
            i++;
            nfrac++;
        }
    }
    if (nint == 0 && nfrac == 0)
        return 0;
    if (nint > 1 && s[i0] == '0')
        return 0;
    if (i < len && (s[i] == 'e' || s[i] == 'E')) {
        size_t d0;
        i++;
        if (i < len && (s[i] == '+' || s[i] == '-'))
            i++;
        d0 = i;
        while (i < len && s[i] >= '0' && s[i] <= '9')
            i++;
        if (i == d0)
            return 0;
    }
    return i == len;
}

/* strtod independent of LC_NUMERIC: the '.' becomes the locale's point. */
static double parse_double(const char *s, size_t len)
{
    char tmp[NUMBER_MAX + 16], *d = tmp, *end;
    const char *point = localeconv()->decimal_point;
    size_t plen = point ? strlen(point) : 0, i;
    if (plen == 0 || plen > 8) {
        point = ".";
        plen = 1;
    }
    for (i = 0; i < len; i++) {
        if (s[i] == '.') {
            memcpy(d, point, plen);
            d += plen;
        } else {
            *d++ = s[i];
        }
    }
    *d = '\0';
    return strtod(tmp, &end);
}

/* 1 if a plain scalar reads as a number with a decimal comma ("2,5", "-0,8"). */
static int decimal_comma(const kx_yaml_node *node)
{
    size_t i = 0, ncomma = 0, ndig = 0;
    if (node->kind != KX_YAML_SCALAR || !node->plain || node->len == 0 || node->len > 64)
        return 0;
    if (node->str[0] == '-' || node->str[0] == '+')
        i++;
    for (; i < node->len; i++) {
        char c = node->str[i];
        if (c == ',') {
            if (ndig == 0 || i + 1 >= node->len)
                return 0;
            ncomma++;
        } else if (c >= '0' && c <= '9') {
            ndig++;
        } else {
            return 0;
        }
    }
    return ncomma == 1;
}

/* The scalar with its comma as a point, into buf (for decimal_comma ones). */
static const char *comma_fixed(const kx_yaml_node *node, char *buf, size_t bufsz)
{
    size_t i;
    for (i = 0; i < node->len && i + 1 < bufsz; i++)
        buf[i] = node->str[i] == ',' ? '.' : node->str[i];
    buf[i] = '\0';
    return buf;
}

int kx_yaml_number_b(const kx_yaml_node *node, const char *name, double lo, double hi,
                     int bounds, double *out, char *err, size_t errsz)
{
    char pbuf[512], what[TEXT_MAX * 4 + 32], range[96], fixed[80];
    const char *nm;
    double v;
    int unbounded = isinf(lo) && lo < 0 && isinf(hi) && hi > 0;
    if (!node)
        return fail(err, errsz, NULL, 0, 0, name, "expected a number, got nothing");
    nm = name_of(node, name, pbuf, sizeof pbuf);
    fmt_bounds(range, sizeof range, lo, hi, bounds);
    if (unbounded)
        snprintf(range, sizeof range, "any value");
    describe(node, what, sizeof what);
    if (node->kind != KX_YAML_SCALAR || !node->plain ||
        !number_syntax(node->str, node->len) || node->len > NUMBER_MAX) {
        if (decimal_comma(node))
            return node_fail(node, nm, err, errsz,
                             "expected a number%s%s, got %s: the decimal separator is a "
                             "point (write %s)", unbounded ? "" : " in ", unbounded ? "" : range,
                             what, comma_fixed(node, fixed, sizeof fixed));
        if (unbounded)
            return node_fail(node, nm, err, errsz, "expected a number, got %s", what);
        return node_fail(node, nm, err, errsz, "expected a number in %s, got %s", range, what);
    }
    v = parse_double(node->str, node->len);
    if (!isfinite(v))
        return node_fail(node, nm, err, errsz, "number out of range (not finite), got %s", what);
    if (v < lo || v > hi || ((bounds & KX_YAML_LO_OPEN) && v == lo) ||
        ((bounds & KX_YAML_HI_OPEN) && v == hi))
        return node_fail(node, nm, err, errsz, "expected a number in %s, got %s", range, what);
    *out = v;
    return 0;
}

int kx_yaml_number(const kx_yaml_node *node, const char *name, double lo, double hi,
                   double *out, char *err, size_t errsz)
{
    return kx_yaml_number_b(node, name, lo, hi, KX_YAML_CLOSED, out, err, errsz);
}

int kx_yaml_int(const kx_yaml_node *node, const char *name, long lo, long hi,
                long *out, char *err, size_t errsz)
{
    char pbuf[512], what[TEXT_MAX * 4 + 32];
    const char *nm;
    size_t i = 0, i0;
    long v;
    char *end;
    if (!node)
        return fail(err, errsz, NULL, 0, 0, name, "expected an integer, got nothing");
    nm = name_of(node, name, pbuf, sizeof pbuf);
    describe(node, what, sizeof what);
    if (node->kind == KX_YAML_SCALAR && node->plain) {
        if (i < node->len && (node->str[i] == '+' || node->str[i] == '-'))
            i++;
        i0 = i;
        while (i < node->len && node->str[i] >= '0' && node->str[i] <= '9')
            i++;
        if (i == node->len && i > i0 && !(i - i0 > 1 && node->str[i0] == '0') && i < 64) {
            errno = 0;
            v = strtol(node->str, &end, 10);
            if (errno == 0 && *end == '\0' && v >= lo && v <= hi) {
                *out = v;
                return 0;
            }
        }
    }
    return node_fail(node, nm, err, errsz, "expected an integer in [%ld, %ld], got %s",
                     lo, hi, what);
}

int kx_yaml_bool(const kx_yaml_node *node, const char *name, int *out,
                 char *err, size_t errsz)
{
    char pbuf[512], what[TEXT_MAX * 4 + 32];
    if (!node)
        return fail(err, errsz, NULL, 0, 0, name, "expected true or false, got nothing");
    if (node->kind == KX_YAML_SCALAR && node->plain) {
        if (strcmp(node->str, "true") == 0 && node->len == 4) {
            *out = 1;
            return 0;
        }
        if (strcmp(node->str, "false") == 0 && node->len == 5) {
            *out = 0;
            return 0;
        }
    }
    describe(node, what, sizeof what);
    return node_fail(node, name_of(node, name, pbuf, sizeof pbuf), err, errsz,
                     "expected true or false, got %s", what);
}

int kx_yaml_string(const kx_yaml_node *node, const char *name, size_t maxlen,
                   char *buf, size_t bufsz, char *err, size_t errsz)
{
    char pbuf[512], what[TEXT_MAX * 4 + 32];
    const char *nm;
    size_t i;
    if (!node)
        return fail(err, errsz, NULL, 0, 0, name, "expected a string, got nothing");
    nm = name_of(node, name, pbuf, sizeof pbuf);
    describe(node, what, sizeof what);
    if (node->kind != KX_YAML_SCALAR)
        return node_fail(node, nm, err, errsz, "expected a string, got %s", what);
    if (node->plain && (node->len == 0 || strcmp(node->str, "~") == 0 ||
                        strcmp(node->str, "null") == 0 || strcmp(node->str, "Null") == 0 ||
                        strcmp(node->str, "NULL") == 0))
        return node_fail(node, nm, err, errsz, "expected a string, got %s%s",
                         node->len ? "null " : "", what);
    if (node->len == 0 || strspn(node->str, " ") == node->len)
        return node_fail(node, nm, err, errsz, "expected a string that is not empty, got %s",
                         what);
    if (node->len > maxlen)
        return node_fail(node, nm, err, errsz,
                         "string too long (%zu bytes, at most %zu), got %s",
                         node->len, maxlen, what);
    for (i = 0; i < node->len; i++) {
        unsigned char c = (unsigned char)node->str[i];
        if (c < 0x20 || c == 0x7F ||
            (c == 0xC2 && i + 1 < node->len && (unsigned char)node->str[i + 1] >= 0x80 &&
             (unsigned char)node->str[i + 1] <= 0x9F))
            return node_fail(node, nm, err, errsz,
                             "control character in string (byte %zu), got %s", i, what);
    }
    if (!buf || node->len >= bufsz)
        return node_fail(node, nm, err, errsz,
                         "internal error: string buffer too small (%zu bytes for %zu)",
                         bufsz, node->len);
    memcpy(buf, node->str, node->len + 1);
    return 0;
}

int kx_yaml_range(const kx_yaml_node *node, const char *name, double lo, double hi,
                  double *a, double *b, char *err, size_t errsz)
{
    char pbuf[512], ibuf[560];
    const char *nm;
    double v[2];
    size_t i;
    if (!node)
        return fail(err, errsz, NULL, 0, 0, name, "expected [low, high], got nothing");
    nm = name_of(node, name, pbuf, sizeof pbuf);
    if (node->kind != KX_YAML_SEQUENCE || node->n != 2) {
        char what[TEXT_MAX * 4 + 32], range[96];
        describe(node, what, sizeof what);
        fmt_bounds(range, sizeof range, lo, hi, KX_YAML_CLOSED);
        if (node->kind == KX_YAML_SEQUENCE)
            snprintf(what, sizeof what, "a sequence of %zu items", node->n);
        return node_fail(node, nm, err, errsz,
                         "expected [low, high] with low < high inside %s, got %s", range, what);
    }
    for (i = 0; i < 2; i++)
        if (kx_yaml_number(node->child[i], kx_yaml_path_index(ibuf, sizeof ibuf, nm, i),
                           lo, hi, &v[i], err, errsz))
            return KX_BAD_INPUT;
    if (!(v[0] < v[1]))
        return node_fail(node, nm, err, errsz,
                         "expected [low, high] with low < high, got [%.15g, %.15g]", v[0], v[1]);
    *a = v[0];
    *b = v[1];
    return 0;
}

int kx_yaml_vector(const kx_yaml_node *node, const char *name, size_t n,
                   double lo, double hi, double *out, char *err, size_t errsz)
{
    char pbuf[512], ibuf[560];
    const char *nm;
    size_t i;
    if (!node)
        return fail(err, errsz, NULL, 0, 0, name, "expected %zu numbers, got nothing", n);
    nm = name_of(node, name, pbuf, sizeof pbuf);
    if (node->kind != KX_YAML_SEQUENCE || node->n != n) {
        char what[TEXT_MAX * 4 + 32];
        describe(node, what, sizeof what);
        if (node->kind == KX_YAML_SEQUENCE)
            snprintf(what, sizeof what, "a sequence of %zu items", node->n);
        return node_fail(node, nm, err, errsz, "expected a sequence of %zu numbers, got %s",
                         n, what);
    }
    for (i = 0; i < n; i++)
        if (kx_yaml_number(node->child[i], kx_yaml_path_index(ibuf, sizeof ibuf, nm, i),
                           lo, hi, &out[i], err, errsz))
            return KX_BAD_INPUT;
    return 0;
}

/* A getter's key in map: 1 when it is absent and a default applies (map a
** mapping), 0 with *v its value, -1 with the message (a required key
** missing, map not a mapping). */
/* 1: absent, the default applies; 0: found (*v); -1: missing (err). */
static int lookup(const kx_yaml_node *map, const char *key, int have_default,
                  const kx_yaml_node **v, char *err, size_t errsz)
{
    *v = NULL;
    if (have_default && map && map->kind == KX_YAML_MAPPING && !kx_yaml_map_find(map, key))
        return 1;
    *v = need(map, key, err, errsz);
    return *v ? 0 : -1;
}

int kx_yaml_get_number_b(const kx_yaml_node *map, const char *key, double lo, double hi,
                         int bounds, int have_default, double def, double *out,
                         char *err, size_t errsz)
{
    const kx_yaml_node *v;
    int k = lookup(map, key, have_default, &v, err, errsz);
    if (k > 0) {
        *out = def;
        return 0;
    }
    return k < 0 ? KX_BAD_INPUT : kx_yaml_number_b(v, NULL, lo, hi, bounds, out, err, errsz);
}

int kx_yaml_get_number(const kx_yaml_node *map, const char *key, double lo, double hi,
                       int have_default, double def, double *out,
                       char *err, size_t errsz)
{
    return kx_yaml_get_number_b(map, key, lo, hi, KX_YAML_CLOSED, have_default, def, out,
                                err, errsz);
}

int kx_yaml_get_int(const kx_yaml_node *map, const char *key, long lo, long hi,
                    int have_default, long def, long *out, char *err, size_t errsz)
{
    const kx_yaml_node *v;
    int k = lookup(map, key, have_default, &v, err, errsz);
    if (k > 0) {
        *out = def;
        return 0;
    }
    return k < 0 ? KX_BAD_INPUT : kx_yaml_int(v, NULL, lo, hi, out, err, errsz);
}

int kx_yaml_get_bool(const kx_yaml_node *map, const char *key,
                     int have_default, int def, int *out, char *err, size_t errsz)
{
    const kx_yaml_node *v;
    int k = lookup(map, key, have_default, &v, err, errsz);
    if (k > 0) {
        *out = def ? 1 : 0;
        return 0;
    }
    return k < 0 ? KX_BAD_INPUT : kx_yaml_bool(v, NULL, out, err, errsz);
}

int kx_yaml_get_string(const kx_yaml_node *map, const char *key, size_t maxlen,
                       const char *def, char *buf, size_t bufsz,
                       char *err, size_t errsz)
{
    const kx_yaml_node *v;
    int k = lookup(map, key, def != NULL, &v, err, errsz);
    if (k > 0) {
        size_t n = strlen(def);
        if (!buf || n >= bufsz) {
            char pbuf[512];
            return node_fail(map, kx_yaml_path(map, pbuf, sizeof pbuf), err, errsz,
                             "internal error: default for '%s' does not fit", key);
        }
        memcpy(buf, def, n + 1);
        return 0;
    }
    return k < 0 ? KX_BAD_INPUT : kx_yaml_string(v, NULL, maxlen, buf, bufsz, err, errsz);
}

int kx_yaml_get_range(const kx_yaml_node *map, const char *key, double lo, double hi,
                      double *a, double *b, char *err, size_t errsz)
{
    const kx_yaml_node *v = need(map, key, err, errsz);
    if (!v)
        return KX_BAD_INPUT;
    return kx_yaml_range(v, NULL, lo, hi, a, b, err, errsz);
}

int kx_yaml_get_vector(const kx_yaml_node *map, const char *key, size_t n,
                       double lo, double hi, double *out, char *err, size_t errsz)
{
    const kx_yaml_node *v = need(map, key, err, errsz);
    if (!v)
        return KX_BAD_INPUT;
    return kx_yaml_vector(v, NULL, n, lo, hi, out, err, errsz);
}
