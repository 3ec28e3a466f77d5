/* kx_sha256 — SHA-256 (FIPS 180-4) of a buffer, as lowercase hex. */
#ifndef KX_SHA256_H
#define KX_SHA256_H
#include <stddef.h>
/* hex must hold 65 bytes. */
void kx_sha256_hex(const void *data, size_t len, char hex[65]);
#endif
