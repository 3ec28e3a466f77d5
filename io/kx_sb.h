/*
** kx_sb — a growing text buffer (string builder).  Appends never fail
** loudly: a buffer that could not grow remembers it (b->failed) and ignores
** later appends, so a writer checks once at the end.  b->p is
** NUL-terminated whenever it is not NULL.
*/
#ifndef KX_SB_H
#define KX_SB_H

#include <stddef.h>

typedef struct kx_sb {
    char *p;
    size_t len, cap;
    int failed;                /* 1: out of memory at some append */
} kx_sb;

void kx_sb_init(kx_sb *b);
/* Room for extra more bytes (and the NUL) at b->p + b->len: 0, or -1 when
** the buffer has failed (now or before). */
int kx_sb_reserve(kx_sb *b, size_t extra);
void kx_sb_free(kx_sb *b);
void kx_sb_put(kx_sb *b, const char *s, size_t n);
void kx_sb_puts(kx_sb *b, const char *s);
void kx_sb_printf(kx_sb *b, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

#endif
