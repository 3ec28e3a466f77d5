/*
** kx_usage — the usage text of every kneexo command, in one table: what
** `kneexo CMD --help` prints, what `kneexo --help` lists, and the flags an
** unknown option is matched against ("did you mean").
*/
#ifndef KX_USAGE_H
#define KX_USAGE_H

#include <stddef.h>
#include <stdio.h>

typedef struct kx_usage {
    const char *name;       /* "run" */
    const char *synopsis;   /* "[SESSION.yaml] [--out DIR] ..." (may hold '\n') */
    const char *summary;    /* one or two lines */
    const char *details;    /* more, for --help ("" if none) */
} kx_usage;

/* The command's entry, or NULL. */
const kx_usage *kx_usage_of(const char *cmd);
/* The entries in order (count in *n). */
const kx_usage *kx_usage_all(int *n);

/* "usage: kneexo CMD SYNOPSIS\n\nSUMMARY\nDETAILS" to f. */
void kx_usage_print(FILE *f, const kx_usage *u);

/* The command's flag nearest to arg (an unknown "--flag"): its name in buf
** when one lies within an edit distance of 2 (or 1 for short names), else
** buf = "".  Returns buf. */
const char *kx_usage_suggest(const char *cmd, const char *arg, char *buf, size_t bufsz);

/* Edit distance (insert, delete, substitute, swap neighbours) of two strings (each at most 64 bytes counted). */
int kx_usage_distance(const char *a, const char *b);

#endif
