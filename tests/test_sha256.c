/*
** test_sha256 — FIPS 180-4 test vectors, and the SHA-extension path equal
** to the portable code at every length around the block boundaries.
*/
#include "kx_test.h"
#include "kx_sha256.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void vec(const char *msg, size_t len, const char *want)
{
    char a[65], b[65];
    kx_sha256_hex(msg, len, a);
    kx_sha256_hex_portable(msg, len, b);
    if (strcmp(a, want) != 0) fprintf(stderr, "sha256 of %zu bytes: %s, want %s\n", len, a, want);
    CHECK(strcmp(a, want) == 0);
    CHECK(strcmp(b, want) == 0);
}

int main(void)
{
    vec("", 0, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    vec("abc", 3, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    const char *m448 = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
    vec(m448, strlen(m448), "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    const char *m896 = "abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmno"
                       "ijklmnopjklmnopqklmnopqrlmnopqrsmnopqrstnopqrstu";
    vec(m896, strlen(m896), "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
    size_t n = 1000000;
    char *big = malloc(n);
    CHECK(big != NULL);
    if (!big) return TEST_DONE();
    memset(big, 'a', n);
    vec(big, n, "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
    /* pseudo-random bytes, every length 0..300 and some large ones */
    unsigned x = 12345;
    for (size_t i = 0; i < n; i++) { x = x * 1103515245u + 12345u; big[i] = (char)(x >> 16); }
    int same = 1;
    for (size_t len = 0; len <= 300; len++) {
        char a[65], b[65];
        kx_sha256_hex(big + len % 7, len, a);
        kx_sha256_hex_portable(big + len % 7, len, b);
        same &= !strcmp(a, b);
    }
    char a[65], b[65];
    kx_sha256_hex(big + 3, n - 3, a);
    kx_sha256_hex_portable(big + 3, n - 3, b);
    same &= !strcmp(a, b);
    CHECK(same);
    printf("SHA extensions: %s\n", kx_sha256_accelerated() ? "used" : "not available");
    free(big);
    return TEST_DONE();
}
