#include "kx_control.h"
#include "kx_base.h"
#include "kx_args.h"
#include "kx_script.h"
#include "kx_bounds.h"
#include "kx_ctl_sched.h"

#include <ctype.h>
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const names[] = { "speed", "cycle", "range", "pause", "resume",
                                      "stop", "end", "guidance" };

int kx_control_parse(const char *line, kx_control *out, char *err, size_t errsz)
{
    char buf[512], *tok[8];
    int n = 0;
    memset(out, 0, sizeof *out);
    size_t len = strlen(line);
    if (len >= sizeof buf) {
        snprintf(err, errsz, "line too long (%zu bytes, at most %zu)", len, sizeof buf - 1);
        return -1;
    }
    memcpy(buf, line, len + 1);
    for (size_t i = 0; i < len; i++)
        if ((unsigned char)buf[i] < 32 && buf[i] != '\t' && buf[i] != '\r' && buf[i] != '\n') {
            snprintf(err, errsz, "control character in the line");
            return -1;
        }
    char *save = NULL;
    for (char *t = strtok_r(buf, " \t\r\n", &save); t; t = strtok_r(NULL, " \t\r\n", &save)) {
        if (n == 8) {
            snprintf(err, errsz, "too many words");
            return -1;
        }
        tok[n++] = t;
    }
    if (n == 0 || tok[0][0] == '#') return 0;
    int i = 0;
    if (!strcmp(tok[0], "at")) {
        if (n < 2 || kx_arg_number("at", tok[1], 0, 86400, &out->at, err, errsz) != 0) {
            if (n < 2) snprintf(err, errsz, "at: missing time");
            return -1;
        }
        out->has_at = 1;
        i = 2;
        if (n == 2) {
            snprintf(err, errsz, "at %s: missing command", tok[1]);
            return -1;
        }
    }
    const char *cmd = tok[i];
    int kind = -1;
    for (int k = 0; k < 8; k++) if (!strcmp(cmd, names[k])) kind = k;
    if (kind < 0) {
        snprintf(err, errsz, "unknown command '%.40s' (expected speed, cycle, range, pause, "
                 "resume, stop, end or guidance)", cmd);
        return -1;
    }
    out->kind = kind;
    int nargs = n - i - 1;
    char **arg = tok + i + 1;
    static const int want_min[] = { 1, 1, 2, 0, 0, 0, 0, 1 };
    static const int want_max[] = { 1, 1, 2, 0, 0, 0, 1, 1 };
    if (nargs < want_min[kind] || nargs > want_max[kind]) {
        static const char *const usage[] = { "speed F", "cycle S", "range LO HI", "pause",
                                             "resume", "stop", "end [RAMP_S]", "guidance G" };
        snprintf(err, errsz, "%s: expected '%s'", cmd, usage[kind]);
        return -1;
    }
    out->nargs = nargs;
    switch (kind) {
    case KX_CTL_SPEED:
        return kx_arg_number("speed", arg[0], 0.05, 20, &out->a, err, errsz) ? -1 : 1;
    case KX_CTL_CYCLE:
        /* the bounds of a script's cycle_s, checked in one place */
        return kx_arg_number("cycle", arg[0], -1e9, 1e9, &out->a, err, errsz) ||
               kx_script_check_cycle(out->a, "cycle", err, errsz) ? -1 : 1;
    case KX_CTL_RANGE:
        if (kx_arg_number("range LO", arg[0], -180, 180, &out->a, err, errsz) ||
            kx_arg_number("range HI", arg[1], -180, 180, &out->b, err, errsz))
            return -1;
        if (!(out->a < out->b)) {
            snprintf(err, errsz, "range: expected LO < HI, got %g %g", out->a, out->b);
            return -1;
        }
        return 1;
    case KX_CTL_GUIDANCE:
        /* the bounds of a script's guidance, checked in one place */
        return kx_arg_number("guidance", arg[0], -1e9, 1e9, &out->a, err, errsz) ||
               kx_bound_check(KX_BOUND_GUIDANCE, out->a, "guidance", err, errsz) ? -1 : 1;
    case KX_CTL_END:
        out->a = 2.0;
        if (nargs == 1 && kx_arg_number("end", arg[0], 0.01, 60, &out->a, err, errsz)) return -1;
        return 1;
    default:
        return 1;
    }
}

/* The shortest decimal text that reads back as exactly v. */
static void shortest(double v, char *buf, size_t bufsz)
{
    for (int p = 6; p <= 17; p++) {
        snprintf(buf, bufsz, "%.*g", p, v);
        if (strtod(buf, NULL) == v) return;
    }
}

void kx_control_format(const kx_control *c, char *buf, size_t bufsz)
{
    char at[48] = "", x[32], y[32];
    if (c->has_at) {
        shortest(c->at, x, sizeof x);
        snprintf(at, sizeof at, "at %s ", x);
    }
    shortest(c->a, x, sizeof x);
    shortest(c->b, y, sizeof y);
    switch (c->kind) {
    case KX_CTL_SPEED: case KX_CTL_CYCLE: case KX_CTL_END: case KX_CTL_GUIDANCE:
        snprintf(buf, bufsz, "%s%s %s", at, names[c->kind], x);
        break;
    case KX_CTL_RANGE:
        snprintf(buf, bufsz, "%s%s %s %s", at, names[c->kind], x, y);
        break;
    default:
        snprintf(buf, bufsz, "%s%s", at, names[c->kind]);
    }
}

int kx_control_read_line(FILE *f, kx_control_line *out)
{
    size_t n = 0;
    int c;
    out->len = 0;
    out->too_long = out->binary = 0;
    out->text[0] = 0;
    for (;;) {
        c = getc(f);
        if (c == EOF) {
            if (ferror(f)) return -1;
            if (n == 0) return 0;
            break;
        }
        if (c == '\n') break;
        if (c == 0) {
            /* binary: the line is refused and the input ends here */
            out->binary = 1;
            break;
        }
        if (n < KX_CONTROL_LINE_MAX) out->text[n] = (char)c;
        n++;
        if (n > KX_CONTROL_RUN_MAX) {
            out->binary = 1;
            break;
        }
    }
    out->len = n;
    out->too_long = n > KX_CONTROL_LINE_MAX;
    out->text[n < KX_CONTROL_LINE_MAX ? n : KX_CONTROL_LINE_MAX] = 0;
    return 1;
}

void kx_control_seq_init(kx_control_seq *q, double t_script)
{
    q->last_at = 0;
    q->t_script = t_script;
}

int kx_control_check(const kx_control_line *l, kx_control_seq *q, kx_control *out,
                     char *err, size_t errsz)
{
    memset(out, 0, sizeof *out);
    if (l->binary) {
        if (l->len > KX_CONTROL_RUN_MAX)
            snprintf(err, errsz, "binary input (more than %d bytes without a newline); "
                     "not a control file", KX_CONTROL_RUN_MAX);
        else
            snprintf(err, errsz, "binary input (a NUL byte after %zu bytes of the line); "
                     "not a control file", l->len);
        return -1;
    }
    if (l->too_long) {
        snprintf(err, errsz, "line too long (%zu bytes, at most %d); refused whole",
                 l->len, KX_CONTROL_LINE_MAX);
        return -1;
    }
    int r = kx_control_parse(l->text, out, err, errsz);
    if (r != 1) return r;
    if (out->has_at) {
        double t_max = q->t_script + KX_CONTROL_EXTEND_MAX_S;
        if (out->at < q->last_at) {
            snprintf(err, errsz, "at %g: before the previous command's time (at %g); "
                     "`at` times must not go back", out->at, q->last_at);
            return -1;
        }
        if (out->at > t_max) {
            snprintf(err, errsz, "at %g: more than %g s past the script's end (%g s): "
                     "at most at %g", out->at, KX_CONTROL_EXTEND_MAX_S, q->t_script, t_max);
            return -1;
        }
        q->last_at = out->at;
    }
    return 1;
}

/* The refusals of one file, gathered into the caller's message buffer: the
** first KX_CONTROL_REPORTED as "NAME:LINE: text", one a line, each whole
** or not at all, then "NAME: N more refused lines" for those not listed
** (refusals_end).  Room for that count is kept while listing. */
typedef struct refusals {
    char *err;
    size_t errsz, used, reserve;
    const char *name;
    int n, shown, full;      /* refusals, those listed, no room for another */
} refusals;

static void refusals_init(refusals *r, const char *name, char *err, size_t errsz)
{
    /* "\nNAME: 2147483647 more refused lines" */
    *r = (refusals){ .err = err, .errsz = errsz, .name = name,
                     .reserve = strlen(name) + sizeof "\n: 2147483647 more refused lines" };
    if (errsz) err[0] = 0;
}

__attribute__((format(printf, 3, 4)))
static void refusals_add(refusals *r, int lineno, const char *fmt, ...)
{
    r->n++;
    if (r->full || r->shown >= KX_CONTROL_REPORTED) return;
    char head[64];
    int hn = snprintf(head, sizeof head, ":%d: ", lineno);
    va_list ap;
    va_start(ap, fmt);
    int tn = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (hn < 0 || tn < 0) return;
    size_t need = (r->used ? 1 : 0) + strlen(r->name) + (size_t)hn + (size_t)tn;
    if (r->used + need + r->reserve >= r->errsz) {
        r->full = 1;                               /* no room: the rest is counted */
        return;
    }
    char *o = r->err + r->used;
    size_t room = r->errsz - r->used;
    int w = snprintf(o, room, "%s%s%s", r->used ? "\n" : "", r->name, head);
    va_start(ap, fmt);
    vsnprintf(o + w, room - (size_t)w, fmt, ap);
    va_end(ap);
    r->used += need;
    r->shown++;
}

/* Appends the count of the refusals not listed ("NAME: N more refused
** lines"; "NAME: N refused lines" when none could be); returns how many
** refusals there were. */
static int refusals_end(refusals *r)
{
    int rest = r->n - r->shown;
    if (rest > 0 && r->used + 1 < r->errsz)
        snprintf(r->err + r->used, r->errsz - r->used, r->shown ? "\n%s: %d more refused lines"
                 : "%s: %d refused lines", r->name, rest);
    return r->n;
}

int kx_control_load(FILE *f, const char *name, double t_script, kx_control_item **items,
                    int *nitems, char *err, size_t errsz)
{
    kx_control_line l;
    kx_control_seq q;
    kx_control_item *v = NULL;
    int n = 0, cap = 0, lineno = 0;
    long total = 0;
    refusals bad;
    *items = NULL;
    *nitems = 0;
    refusals_init(&bad, name, err, errsz);
    kx_control_seq_init(&q, t_script);
    for (;;) {
        int r = kx_control_read_line(f, &l);
        if (r < 0) {
            snprintf(err, errsz, "%s: reading failed: %s", name, strerror(errno));
            free(v);
            return KX_IO;
        }
        if (r == 0) break;
        lineno++;
        total += (long)l.len + 1;
        if (total > KX_CONTROL_FILE_MAX) {
            snprintf(err, errsz, "%s:%d: control file too large (more than %ld bytes)",
                     name, lineno, KX_CONTROL_FILE_MAX);
            free(v);
            return KX_BAD_INPUT;
        }
        kx_control c;
        char why[400];
        int k = kx_control_check(&l, &q, &c, why, sizeof why);
        if (k == 0) continue;
        if (k < 0) {
            refusals_add(&bad, lineno, "%s", why);
            if (l.binary) break;          /* nothing after binary data is read */
            continue;
        }
        if (n == cap) {
            int nc = cap ? 2 * cap : 64;
            kx_control_item *nv = realloc(v, (size_t)nc * sizeof *nv);
            if (!nv) {
                snprintf(err, errsz, "%s: out of memory", name);
                free(v);
                return KX_INTERNAL;
            }
            v = nv;
            cap = nc;
        }
        v[n].c = c;
        v[n].lineno = lineno;
        n++;
    }
    if (refusals_end(&bad)) {
        free(v);
        return KX_BAD_INPUT;
    }
    *items = v;
    *nitems = n;
    return KX_OK;
}

int kx_control_check_guidance(const kx_control_item *items, int nitems,
                              const struct kx_script *sc, const char *name, char *err,
                              size_t errsz)
{
    kx_ctl_sched sch;
    if (kx_ctl_sched_init(&sch, sc) != 0) {
        snprintf(err, errsz, "out of memory for the control schedule");
        return KX_INTERNAL;
    }
    refusals bad;
    refusals_init(&bad, name, err, errsz);
    double t = 0.0;
    for (int i = 0; i < nitems; i++) {
        const kx_control *c = &items[i].c;
        char why[300], text[160];
        if (c->has_at) t = c->at;
        if (c->kind != KX_CTL_GUIDANCE || !kx_ctl_sched_guidance_ok(&sch, t, why, sizeof why))
            continue;
        kx_control_format(c, text, sizeof text);
        refusals_add(&bad, items[i].lineno, "%s: refused: %s", text, why);
    }
    kx_ctl_sched_free(&sch);
    return refusals_end(&bad) ? KX_BAD_INPUT : KX_OK;
}
