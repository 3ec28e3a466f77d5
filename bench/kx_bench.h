/* kx_bench — what the benchmark programs share: sorting run times for the
** median and the spread (header only; bench programs are single files). */
#ifndef KX_BENCH_H
#define KX_BENCH_H

#include <stdlib.h>

static int kx_bench_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Sorts v ascending: v[n/2] is the median, v[0] and v[n-1] the spread. */
static inline void kx_bench_sort(double *v, size_t n)
{
    qsort(v, n, sizeof v[0], kx_bench_cmp);
}

#endif
