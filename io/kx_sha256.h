/* kx_sha256 — SHA-256 (FIPS 180-4) of a buffer, as lowercase hex. */
#ifndef KX_SHA256_H
#define KX_SHA256_H
#include <stddef.h>
/* hex must hold 65 bytes.  Uses the CPU's SHA extensions when it has them
** (kx_sha256_accelerated), else the portable code; the same digest. */
void kx_sha256_hex(const void *data, size_t len, char hex[65]);
/* The portable code alone (what the test compares the fast path with). */
void kx_sha256_hex_portable(const void *data, size_t len, char hex[65]);
/* 1 when kx_sha256_hex runs on the SHA extensions. */
int kx_sha256_accelerated(void);
#endif
