/*
** test_sb — io/kx_sb, the growing text buffer the report pages and the key
** tables are built in: appends of every size (across the 4096-byte first
** growth and printf's 512-byte fast path), the NUL after the text, and a
** buffer that failed staying failed (no more appends, no crash).
*/
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kx_sb.h"
#include "kx_test.h"

int main(void)
{
    kx_sb b;
    kx_sb_init(&b);
    CHECK(b.p == NULL && b.len == 0 && !b.failed);
    kx_sb_puts(&b, "");
    CHECK(b.len == 0);
    kx_sb_puts(&b, "abc");
    CHECK(b.len == 3 && !strcmp(b.p, "abc"));
    kx_sb_put(&b, "defgh", 2);
    CHECK(b.len == 5 && !strcmp(b.p, "abcde"));
    /* printf: short (the stack buffer) and long (formatted in place) */
    kx_sb_printf(&b, "|%d|%.3f|%s|", 42, 2.5, "x");
    CHECK(!strcmp(b.p, "abcde|42|2.500|x|"));
    char big[3000];
    memset(big, 'q', sizeof big - 1);
    big[sizeof big - 1] = 0;
    size_t before = b.len;
    kx_sb_printf(&b, "<%s>", big);
    CHECK(b.len == before + 2 + strlen(big));
    CHECK(b.p[before] == '<' && b.p[b.len - 1] == '>' && b.p[b.len] == 0);
    /* many small appends across several growths, the text kept */
    kx_sb c;
    kx_sb_init(&c);
    for (int i = 0; i < 20000; i++) kx_sb_printf(&c, "%d,", i % 10);
    CHECK(c.len == 40000 && c.cap > c.len && c.p[c.len] == 0);
    int bad = 0;
    for (int i = 0; i < 20000; i++)
        if (c.p[2 * i] != '0' + i % 10 || c.p[2 * i + 1] != ',') bad++;
    CHECK(bad == 0);
    /* reserve: room for that much more */
    CHECK(kx_sb_reserve(&c, 100000) == 0 && c.cap >= c.len + 100001);
    /* a failed buffer ignores appends and says so */
    c.failed = 1;
    size_t len = c.len;
    kx_sb_puts(&c, "more");
    kx_sb_printf(&c, "%s", "more");
    CHECK(c.len == len && kx_sb_reserve(&c, 1) == -1);
    kx_sb_free(&c);
    CHECK(c.p == NULL && c.len == 0 && !c.failed);
    kx_sb_free(&b);
    return TEST_DONE();
}
