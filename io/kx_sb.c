#include "kx_sb.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void kx_sb_init(kx_sb *b) { memset(b, 0, sizeof *b); }

void kx_sb_free(kx_sb *b)
{
    free(b->p);
    memset(b, 0, sizeof *b);
}

int kx_sb_reserve(kx_sb *b, size_t extra)
{
    if (b->failed) return -1;
    if (b->len + extra + 1 <= b->cap) return 0;
    size_t cap = b->cap ? b->cap : 4096;
    while (cap < b->len + extra + 1) cap *= 2;
    char *p = realloc(b->p, cap);
    if (!p) { b->failed = 1; return -1; }
    b->p = p;
    b->cap = cap;
    return 0;
}

void kx_sb_put(kx_sb *b, const char *s, size_t n)
{
    if (kx_sb_reserve(b, n) != 0) return;
    memcpy(b->p + b->len, s, n);
    b->len += n;
    b->p[b->len] = 0;
}

void kx_sb_puts(kx_sb *b, const char *s) { kx_sb_put(b, s, strlen(s)); }

void kx_sb_printf(kx_sb *b, const char *fmt, ...)
{
    char tmp[512];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(tmp, sizeof tmp, fmt, ap);
    va_end(ap);
    if (n < 0) return;
    if ((size_t)n < sizeof tmp) { kx_sb_put(b, tmp, (size_t)n); return; }
    if (kx_sb_reserve(b, (size_t)n) != 0) return;
    va_start(ap, fmt);
    vsnprintf(b->p + b->len, (size_t)n + 1, fmt, ap);
    va_end(ap);
    b->len += (size_t)n;
}
