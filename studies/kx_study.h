/*
** kx_study — study files (studies/README.md): a base session script, the
** factors (a key path and its levels: values, a range, samples, or a
** population of height and mass), combined as a full grid or as rows, and
** the outputs `kneexo study summary` reports.  A variant is a list of
** --set overrides on the base script; variants are numbered 1..n and made on
** demand (a study of a million variants is never held in memory).
*/
#ifndef KX_STUDY_H
#define KX_STUDY_H

#include <stddef.h>
#include "kx_override.h"

#define KX_STUDY_MAX_VARIANTS 1000000
#define KX_STUDY_MAX_FACTORS 32
#define KX_STUDY_MAX_LEVELS 1000000
#define KX_STUDY_MAX_OUTPUTS 32

typedef struct kx_study_factor {
    int nkeys;                                  /* 1, or 2 for a population */
    char key[2][KX_OVERRIDE_PATH_MAX];          /* key paths into the script */
    size_t nlev;
    char **text;                                /* nlev * nkeys values (YAML text) */
    char where[320];                            /* FILE:LINE:COL of the factor */
} kx_study_factor;

typedef struct kx_study {
    char path[1024];                            /* the study file as given */
    char name[129];
    char base[4096];                            /* the base script (relative to the study file resolved) */
    int rows;                                   /* 1: combine: rows, 0: grid */
    int nf;
    kx_study_factor f[KX_STUDY_MAX_FACTORS];
    size_t nvariants;
    int nout;
    char out[KX_STUDY_MAX_OUTPUTS][64];         /* summary columns for `study summary` */
    char *text;                                 /* the study file's bytes */
    size_t text_len;
} kx_study;

/* Parses and checks a study file (syntax, keys, counts; not the values
** against the script: the caller validates them).  Returns KX_OK, or an
** enum kx_status with "FILE:LINE:COL: ..." (KX_BAD_INPUT) or the reader's
** "FILE: reason" (KX_IO when reading failed).  kx_study_free in either case. */
int kx_study_load(const char *path, kx_study *st, char *err, size_t errsz);
int kx_study_load_buffer(const char *buf, size_t len, const char *path, kx_study *st,
                         char *err, size_t errsz);

/* The overrides of variant v (1..nvariants) into ov (room for
** 2 * KX_STUDY_MAX_FACTORS); returns how many. */
int kx_study_variant(const kx_study *st, size_t v, kx_override *ov);

/* The level of factor i in variant v. */
size_t kx_study_level(const kx_study *st, size_t v, int i);

void kx_study_free(kx_study *st);

#endif
