#include "kx_control.h"
#include "kx_args.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const names[] = { "speed", "cycle", "range", "pause", "resume",
                                      "stop", "end" };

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
    for (int k = 0; k < 7; k++) if (!strcmp(cmd, names[k])) kind = k;
    if (kind < 0) {
        snprintf(err, errsz, "unknown command '%.40s' (expected speed, cycle, range, pause, "
                 "resume, stop or end)", cmd);
        return -1;
    }
    out->kind = kind;
    int nargs = n - i - 1;
    char **arg = tok + i + 1;
    static const int want_min[] = { 1, 1, 2, 0, 0, 0, 0 }, want_max[] = { 1, 1, 2, 0, 0, 0, 1 };
    if (nargs < want_min[kind] || nargs > want_max[kind]) {
        static const char *const usage[] = { "speed F", "cycle S", "range LO HI", "pause",
                                             "resume", "stop", "end [RAMP_S]" };
        snprintf(err, errsz, "%s: expected '%s'", cmd, usage[kind]);
        return -1;
    }
    out->nargs = nargs;
    switch (kind) {
    case KX_CTL_SPEED:
        return kx_arg_number("speed", arg[0], 0.05, 20, &out->a, err, errsz) ? -1 : 1;
    case KX_CTL_CYCLE:
        return kx_arg_number("cycle", arg[0], 0.3, 60, &out->a, err, errsz) ? -1 : 1;
    case KX_CTL_RANGE:
        if (kx_arg_number("range LO", arg[0], -180, 180, &out->a, err, errsz) ||
            kx_arg_number("range HI", arg[1], -180, 180, &out->b, err, errsz))
            return -1;
        if (!(out->a < out->b)) {
            snprintf(err, errsz, "range: expected LO < HI, got %g %g", out->a, out->b);
            return -1;
        }
        return 1;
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
    case KX_CTL_SPEED: case KX_CTL_CYCLE: case KX_CTL_END:
        snprintf(buf, bufsz, "%s%s %s", at, names[c->kind], x);
        break;
    case KX_CTL_RANGE:
        snprintf(buf, bufsz, "%s%s %s %s", at, names[c->kind], x, y);
        break;
    default:
        snprintf(buf, bufsz, "%s%s", at, names[c->kind]);
    }
}
