/* test_yaml — the strict YAML reader: refusals with their locations,
** accepted variants, number strictness, getters' messages. */
#define _POSIX_C_SOURCE 200809L

#include <fcntl.h>
#include <locale.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "kx_test.h"
#include "kx_base.h"
#include "kx_yaml.h"

static char err[2048];

/* err must start with `prefix` and contain `needle`. */
static int msg_is(const char *prefix, const char *needle)
{
    int ok = strncmp(err, prefix, strlen(prefix)) == 0 && (!needle || strstr(err, needle));
    if (!ok)
        fprintf(stderr, "  message was: '%s'\n  wanted: '%s' ... '%s'\n", err, prefix,
                needle ? needle : "");
    return ok;
}

/* Loading `src` (len bytes) as "t.yaml" must fail with prefix ... needle. */
static void refuse_n(const char *src, size_t len, const char *prefix, const char *needle,
                     int line)
{
    kx_yaml_doc doc;
    int rc = kx_yaml_load_buffer(src, len, "t.yaml", &doc, err, sizeof err);
    kx_test_checks++;
    if (rc != KX_BAD_INPUT || !msg_is(prefix, needle)) {
        kx_test_failures++;
        fprintf(stderr, "%s:%d: refusal check failed (rc %d)\n", __FILE__, line, rc);
    }
    CHECK(doc.root == NULL && doc.file == NULL);
    kx_yaml_free(&doc);
}
#define REFUSE(src, prefix, needle) refuse_n(src, strlen(src), prefix, needle, __LINE__)
#define REFUSE_N(src, len, prefix, needle) refuse_n(src, len, prefix, needle, __LINE__)

static int load(const char *src, kx_yaml_doc *doc, const kx_yaml_node **root)
{
    int rc = kx_yaml_load_buffer(src, strlen(src), "t.yaml", doc, err, sizeof err);
    if (rc)
        fprintf(stderr, "  unexpected load error: %s\n", err);
    if (rc == 0 && root) {
        rc = kx_yaml_doc_mapping(doc, root, err, sizeof err);
        if (rc)
            fprintf(stderr, "  unexpected root error: %s\n", err);
    }
    return rc;
}

static char tmpname[256];
static int tmpcount;

/* Writes a unique /tmp file; returns its name (static buffer). */
static const char *write_tmp(const char *data, size_t len)
{
    int fd;
    snprintf(tmpname, sizeof tmpname, "/tmp/kx_test_yaml_%ld_%d.yaml", (long)getpid(),
             tmpcount++);
    fd = open(tmpname, O_WRONLY | O_CREAT | O_EXCL, 0600);
    if (fd < 0)
        return NULL;
    while (len > 0) {
        ssize_t w = write(fd, data, len);
        if (w <= 0)
            break;
        data += w;
        len -= (size_t)w;
    }
    close(fd);
    return tmpname;
}

static void test_syntax_and_structure(void)
{
    char deep[200];
    int i;
    kx_yaml_doc doc;
    const kx_yaml_node *root;

    REFUSE("a: [1, 2\nb: 3\n", "t.yaml:2:2: syntax error: ",
           "did not find expected ',' or ']' (while parsing a flow sequence at 1:4)");
    REFUSE("a:\n\tb: 1\n", "t.yaml:2:1: syntax error: ", "cannot start any token");
    REFUSE("a: 1\n b: 2\n", "t.yaml:2:3: syntax error: ", "mapping values are not allowed");
    REFUSE("a: 'unterminated\n", "t.yaml:2:1: syntax error: ", "quoted scalar");

    REFUSE("a: &x 1\nb: 2\n", "t.yaml:1:4: ", "anchors are not allowed (&x)");
    REFUSE("a: 1\nb: *x\n", "t.yaml:2:4: ", "aliases are not allowed (*x)");
    REFUSE("a: &m {c: 1}\n", "t.yaml:1:4: ", "anchors are not allowed (&m)");
    REFUSE("a:\n  - &s [1]\n", "t.yaml:2:5: ", "anchors are not allowed (&s)");
    /* columns count characters, not bytes */
    REFUSE("k\xc3\xa9: &x 1\n", "t.yaml:1:5: ", "anchors are not allowed");

    REFUSE("a: !!str 1\n", "t.yaml:1:4: ", "tags are not allowed (!!str)");
    REFUSE("a: 1\nb: !foo x\n", "t.yaml:2:4: ", "tags are not allowed (!foo)");
    REFUSE("a: ! x\n", "t.yaml:1:4: ", "tags are not allowed (!)");
    REFUSE("a: !!map {b: 1}\n", "t.yaml:1:4: ", "tags are not allowed (!!map)");
    REFUSE("a: !!seq [1]\n", "t.yaml:1:4: ", "tags are not allowed (!!seq)");
    REFUSE("%TAG !e! tag:e.com,2000:\n---\na: 1\n", "t.yaml:1:1: ",
           "%TAG directives are not allowed");

    REFUSE("a: 1\nb: 2\na: 3\n", "t.yaml:3:1: ", "duplicate key 'a' (first at 1:1)");
    REFUSE("m:\n  x: 1\n  y: 2\n  'x': 2\n", "t.yaml:4:3: m: ", "duplicate key 'x' (first at 2:3)");
    REFUSE("{1: a, \"1\": b}\n", "t.yaml:1:8: ", "duplicate key '1' (first at 1:2)");
    /* three copies: the first repeat in file order, against the first */
    REFUSE("c: 0\nb: 1\na: 1\nb: 2\na: 2\nb: 3\n", "t.yaml:4:1: ",
           "duplicate key 'b' (first at 2:1)");
    REFUSE("? [1, 2]\n: 3\n", "t.yaml:1:3: ", "mapping keys must be scalars (found a sequence)");
    REFUSE("{{a: 1}: 2}\n", "t.yaml:1:2: ", "mapping keys must be scalars (found a mapping)");
    REFUSE("a: 1\n'': 2\n", "t.yaml:2:1: ", "empty mapping key");

    REFUSE("a: 1\n---\nb: 2\n", "t.yaml:2:1: ", "more than one document");
    REFUSE("---\na: 1\n...\n---\nb: 2\n", "t.yaml:4:1: ", "more than one document");

    /* nesting: 64 levels load, 65 do not (at the 65th bracket) */
    for (i = 0; i < 64; i++) {
        deep[i] = '[';
        deep[64 + i] = ']';
    }
    deep[128] = '\0';
    CHECK(load(deep, &doc, NULL) == 0);
    kx_yaml_free(&doc);
    for (i = 0; i < 65; i++) {
        deep[i] = '[';
        deep[65 + i] = ']';
    }
    deep[130] = '\0';
    REFUSE(deep, "t.yaml:1:65: ", "nesting deeper than 64 levels");

    /* bytes */
    REFUSE_N("a: 1\nb: x\0y\n", 12, "t.yaml:2:5: ", "NUL byte");
    REFUSE("a: 1\nbb: \xc3\x28\n", "t.yaml:2:5: ", "invalid UTF-8 (byte 0xC3)");
    REFUSE("a: \xc0\xaf\n", "t.yaml:1:4: ", "invalid UTF-8 (byte 0xC0)");       /* overlong */
    REFUSE("a: \xed\xa0\x80\n", "t.yaml:1:4: ", "invalid UTF-8 (byte 0xED)");   /* surrogate */
    REFUSE("a: \xf4\x90\x80\x80\n", "t.yaml:1:4: ", "invalid UTF-8");           /* > U+10FFFF */
    REFUSE("a: \xff\n", "t.yaml:1:4: ", "invalid UTF-8 (byte 0xFF)");
    REFUSE("a: x\xe2\x82", "t.yaml:1:5: ", "invalid UTF-8 (byte 0xE2)");        /* truncated */
    REFUSE("a: 1\r\nb: \x01\n", "t.yaml:2:4: ", "control characters are not allowed");
    /* UTF-16 is not UTF-8 */
    REFUSE_N("\xff\xfe" "a\0:\0", 6, "t.yaml:", NULL);

    /* empty documents where a mapping is expected */
    CHECK(load("", &doc, NULL) == 0 && doc.root == NULL);
    CHECK(kx_yaml_doc_mapping(&doc, &root, err, sizeof err) == KX_BAD_INPUT && root == NULL);
    CHECK(msg_is("t.yaml:1:1: ", "empty document (expected a mapping)"));
    kx_yaml_free(&doc);
    CHECK(load("# nothing here\n", &doc, NULL) == 0 && doc.root == NULL);
    CHECK(kx_yaml_doc_mapping(&doc, &root, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:2:1: ", "empty document"));
    kx_yaml_free(&doc);
    CHECK(load("---\n", &doc, NULL) == 0);
    CHECK(kx_yaml_doc_mapping(&doc, &root, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:2:1: ", "expected a mapping at the top level, got an empty value"));
    kx_yaml_free(&doc);
    CHECK(load("\n\n  - 1\n", &doc, NULL) == 0);
    CHECK(kx_yaml_doc_mapping(&doc, &root, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:3:3: ", "expected a mapping at the top level, got a sequence"));
    kx_yaml_free(&doc);

    /* one document with markers and a %YAML directive is fine */
    CHECK(load("%YAML 1.1\n---\na: 1\n...\n", &doc, &root) == 0);
    kx_yaml_free(&doc);
    kx_yaml_free(&doc); /* twice is harmless */
}

static void test_files(void)
{
    kx_yaml_doc doc;
    const char *name;
    char want[512], *big;
    size_t n, i;
    int fd;

    snprintf(want, sizeof want, "/tmp/kx_test_yaml_missing_%ld.yaml", (long)getpid());
    CHECK(kx_yaml_load_file(want, &doc, err, sizeof err) == KX_BAD_INPUT);
    {
        char w2[600];
        snprintf(w2, sizeof w2, "%s: cannot open: ", want);
        CHECK(msg_is(w2, "No such file or directory"));
    }
    CHECK(doc.root == NULL);

    CHECK(kx_yaml_load_file("/tmp", &doc, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("/tmp: ", "is a directory"));

    /* a file with content and a syntax error: the path is the file name */
    name = write_tmp("a: 1\nb: [\n", 10);
    CHECK(name != NULL);
    if (name) {
        snprintf(want, sizeof want, "%s:3:1: syntax error: ", name);
        CHECK(kx_yaml_load_file(name, &doc, err, sizeof err) == KX_BAD_INPUT);
        CHECK(msg_is(want, NULL));
        unlink(name);
    }

    /* exactly 16 MiB loads, one byte more does not */
    n = KX_YAML_MAX_BYTES;
    big = malloc(n + 1);
    CHECK(big != NULL);
    if (!big)
        return;
    memcpy(big, "a: 1\n", 5);
    for (i = 5; i < n; i += 64) {
        size_t k, m = n - i < 64 ? n - i : 64;
        big[i] = '#';
        for (k = 1; k < m; k++)
            big[i + k] = 'x';
        big[i + m - 1] = '\n';
    }
    name = write_tmp(big, n);
    CHECK(name != NULL);
    if (name) {
        const kx_yaml_node *root;
        double v = 0;
        CHECK(kx_yaml_load_file(name, &doc, err, sizeof err) == 0);
        CHECK(kx_yaml_doc_mapping(&doc, &root, err, sizeof err) == 0 &&
              kx_yaml_get_number(root, "a", 0, 10, 0, 0, &v, err, sizeof err) == 0 && v == 1);
        kx_yaml_free(&doc);
        fd = open(name, O_WRONLY | O_APPEND);
        CHECK(fd >= 0 && write(fd, "\n", 1) == 1);
        if (fd >= 0)
            close(fd);
        snprintf(want, sizeof want, "%s: file too large", name);
        CHECK(kx_yaml_load_file(name, &doc, err, sizeof err) == KX_BAD_INPUT);
        CHECK(msg_is(want, NULL));
        unlink(name);
    }
    big[n] = '\n';
    CHECK(kx_yaml_load_buffer(big, n + 1, "big.yaml", &doc, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("big.yaml: input too large", NULL));
    free(big);
}

/* The same content written four ways gives the same values and types. */
static void same_values(const char *src, const char *what)
{
    kx_yaml_doc doc;
    const kx_yaml_node *root, *c, *b;
    double a = 0, v[2] = { 0, 0 };
    char s[32] = "";
    int ok;
    ok = load(src, &doc, &root) == 0;
    CHECK(ok);
    if (!ok) {
        fprintf(stderr, "  (variant %s)\n", what);
        return;
    }
    CHECK(kx_yaml_get_number(root, "a", 0, 10, 0, 0, &a, err, sizeof err) == 0 && a == 1.5);
    CHECK(kx_yaml_get_vector(root, "b", 2, -10, 10, v, err, sizeof err) == 0 && v[0] == 1 &&
          v[1] == -2);
    CHECK(kx_yaml_get_mapping(root, "c", &c, err, sizeof err) == 0);
    CHECK(kx_yaml_get_string(c, "d", 31, NULL, s, sizeof s, err, sizeof err) == 0 &&
          strcmp(s, "x y") == 0);
    b = kx_yaml_map_find(root, "b");
    CHECK(b && b->kind == KX_YAML_SEQUENCE && b->n == 2);
    CHECK(root->n == 3);
    kx_yaml_free(&doc);
}

static void test_accepted_variants(void)
{
    kx_yaml_doc doc;
    const kx_yaml_node *root, *d;
    char where[256];

    same_values("a: 1.5\nb: [1, -2]\nc:\n  d: x y\n", "block");
    same_values("\xEF\xBB\xBF" "a: 1.5\nb: [1, -2]\nc:\n  d: x y\n", "BOM");
    same_values("# header\r\na: 1.5   # comment\r\nb:\r\n  - 1\r\n  - -2\r\n"
                "c:\r\n  d: x y\r\n", "CRLF + comments");
    same_values("{a: 1.5, b: [1, -2], c: {d: \"x y\"}}", "flow");
    same_values("\xEF\xBB\xBF---\r\n{a: 1.5,\r\n b: [1,\r\n  -2], # c\r\n c: {d: 'x y'}}\r\n...\r\n",
                "BOM + CRLF + flow");

    /* locations survive BOM and CRLF */
    CHECK(load("\xEF\xBB\xBF" "a: 1\r\nc:\r\n  # x\r\n  d: 2\r\n", &doc, &root) == 0);
    CHECK(root->line == 1 && root->col == 1);
    d = kx_yaml_map_find(kx_yaml_map_find(root, "c"), "d");
    CHECK(d && d->line == 4 && d->col == 6);
    CHECK(strcmp(kx_yaml_where(d, where, sizeof where), "t.yaml:4:6") == 0);
    CHECK(strcmp(kx_yaml_path(d, where, sizeof where), "c.d") == 0);
    CHECK(kx_yaml_map_key(root, 1) && kx_yaml_map_key(root, 1)->is_key &&
          kx_yaml_map_key(root, 1)->line == 2);
    kx_yaml_free(&doc);
    /* an error after a BOM on line 1 counts columns without it */
    REFUSE("\xEF\xBB\xBF" "a: &x 1\n", "t.yaml:1:4: ", "anchors are not allowed");
    REFUSE("a: 1\r\nb: 2\r\na: 3\r\n", "t.yaml:3:1: ", "duplicate key 'a'");
}

static void test_numbers(void)
{
    static const char *const bad[] = {
        ".nan", ".NaN", ".NAN", "nan", "NaN", ".inf", "-.inf", "+.inf", ".Inf", "inf",
        "-inf", "infinity", "0x10", "0X1A", "0o17", "0b101", "1_000", "~", "null",
        "1e", "e5", "+", "-e", ".", "1.2.3", "007", "-01", "00.5", "1,5", "1e400",
        "-1e400", "1e+", "--1", "+-1", "1d", "1.5f", "true", "0x1p3", NULL
    };
    static const struct { const char *text; double v; } good[] = {
        { "0", 0 }, { "-0", 0 }, { "+1", 1 }, { "1.", 1 }, { ".5", 0.5 }, { "-.5", -0.5 },
        { "1e3", 1000 }, { "1E-3", 0.001 }, { "2.5e+2", 250 }, { "0.001", 0.001 },
        { "123456789", 123456789 }, { "-257.91", -257.91 }, { "1.0e-12", 1e-12 },
        { "0e0", 0 }, { "1e-400", 0 }, { NULL, 0 }
    };
    char src[128];
    int i;
    kx_yaml_doc doc;
    const kx_yaml_node *root;
    double v;

    for (i = 0; bad[i]; i++) {
        snprintf(src, sizeof src, "x: %s\n", bad[i]);
        if (load(src, &doc, &root) != 0) {
            CHECK(0);
            continue;
        }
        v = -99;
        kx_test_checks++;
        if (kx_yaml_get_number(root, "x", -1e300, 1e300, 0, 0, &v, err, sizeof err) != KX_BAD_INPUT ||
            v != -99 || strncmp(err, "t.yaml:1:4: x: ", 15) != 0) {
            kx_test_failures++;
            fprintf(stderr, "number '%s' not refused properly: %s\n", bad[i], err);
        }
        kx_yaml_free(&doc);
    }
    for (i = 0; good[i].text; i++) {
        snprintf(src, sizeof src, "x: %s\n", good[i].text);
        if (load(src, &doc, &root) != 0) {
            fprintf(stderr, "  (good number '%s')\n", good[i].text);
            CHECK(0);
            continue;
        }
        v = -99;
        kx_test_checks++;
        if (kx_yaml_get_number(root, "x", -1e300, 1e300, 0, 0, &v, err, sizeof err) != 0 ||
            v != good[i].v) {
            kx_test_failures++;
            fprintf(stderr, "number '%s' not read as %g: %s (got %g)\n", good[i].text,
                    good[i].v, err, v);
        }
        kx_yaml_free(&doc);
    }

    CHECK(load("q: \"1.5\"\ns: '2'\nb: |\n  3\np: 1.5\ne:\nbig: 1e400\n", &doc, &root) == 0);
    CHECK(kx_yaml_get_number(root, "q", 0, 10, 0, 0, &v, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:1:4: q: ", "expected a number in [0, 10], got the quoted string \"1.5\""));
    CHECK(kx_yaml_get_number(root, "s", 0, 10, 0, 0, &v, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:2:4: s: ", "quoted string \"2\""));
    CHECK(kx_yaml_get_number(root, "b", 0, 10, 0, 0, &v, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:3:4: b: ", "expected a number"));
    CHECK(kx_yaml_get_number(root, "p", 0, 10, 0, 0, &v, err, sizeof err) == 0 && v == 1.5);
    {
        char s[8];
        CHECK(kx_yaml_get_string(root, "q", 7, NULL, s, sizeof s, err, sizeof err) == 0 &&
              strcmp(s, "1.5") == 0);
    }
    /* present but empty: an error even with a default */
    v = -1;
    CHECK(kx_yaml_get_number(root, "e", 0, 10, 1, 5.0, &v, err, sizeof err) == KX_BAD_INPUT && v == -1);
    CHECK(msg_is("t.yaml:6:3: e: ", "expected a number in [0, 10], got an empty value"));
    CHECK(kx_yaml_get_number(root, "big", -1e300, 1e300, 0, 0, &v, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:7:6: big: ", "not finite"));
    /* absent: the default, or an error at the mapping */
    CHECK(kx_yaml_get_number(root, "zz", 0, 10, 1, 5.0, &v, err, sizeof err) == 0 && v == 5.0);
    CHECK(kx_yaml_get_number(root, "zz", 0, 10, 0, 5.0, &v, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:1:1: ", "missing key 'zz'"));
    kx_yaml_free(&doc);

    /* a number under a comma locale still reads with '.' (when such a locale
    ** is installed; skipped otherwise) */
    if (setlocale(LC_NUMERIC, "de_DE.UTF-8") || setlocale(LC_NUMERIC, "fr_FR.UTF-8")) {
        CHECK(load("x: 1.25\n", &doc, &root) == 0);
        CHECK(kx_yaml_get_number(root, "x", 0, 10, 0, 0, &v, err, sizeof err) == 0 &&
              v == 1.25);
        kx_yaml_free(&doc);
        setlocale(LC_NUMERIC, "C");
    } else {
        printf("comma locale not installed: locale check skipped\n");
    }
}

static void test_getters(void)
{
    kx_yaml_doc doc;
    const kx_yaml_node *root, *phases, *ph, *m;
    double v, a, b, vec[3];
    long n;
    int flag;
    char s[16], name[128];
    size_t i;
    static const char *const phase_keys[] = { "cycle_s", "knee_deg", NULL };

    CHECK(load("phases:\n"
               "  - {cycle_s: 2, knee_deg: [0, 60]}\n"
               "  - cycle_s: 3\n"
               "    knee_deg: [5, 50]\n"
               "  - {cycle_s: 0.1, knee_deg: [0, 60]}\n"
               "  - {cyle_s: 1}\n"
               "m:\n"
               "  it: 50\n"
               "  frac: 1.5\n"
               "  huge: 99999999999999999999\n"
               "  lead: 010\n"
               "  t: true\n"
               "  f: false\n"
               "  y: yes\n"
               "  T: True\n"
               "  qt: 'true'\n"
               "  one: 1\n"
               "  name: rod.obj\n"
               "  long: abcdefghijklmnopq\n"
               "  tab: \"a\\tb\"\n"
               "  c1: \"a\\u0085b\"\n"
               "  del: \"a\\x7fb\"\n"
               "  nul: \"a\\0b\"\n"
               "  none: ~\n"
               "  nul2: null\n"
               "  empty: \"\"\n"
               "  utf: \"h\\u00e9\"\n"
               "  seq: [1]\n"
               "  r: [1, 2]\n"
               "  rr: [2, 1]\n"
               "  req: [1, 1]\n"
               "  r1: [1]\n"
               "  r3: [1, 300]\n"
               "  rq: [1, '2']\n"
               "  v3: [1, 2, 3]\n"
               "  lim: 2000\n"
               "  zero: 0\n",
               &doc, &root) == 0);

    /* walking a sequence: the path names the item, the location the value */
    CHECK(kx_yaml_get_sequence(root, "phases", 1, 10, &phases, err, sizeof err) == 0);
    CHECK(kx_yaml_get_sequence(root, "phases", 5, 10, &phases, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:2:3: phases: ", "expected 5 to 10 items, got 4"));
    CHECK(kx_yaml_get_sequence(root, "phases", 1, 10, &phases, err, sizeof err) == 0);
    for (i = 0; i < 3; i++) {
        ph = kx_yaml_seq_item(phases, i);
        CHECK(kx_yaml_map_check_keys(ph, phase_keys, NULL, err, sizeof err) == 0);
        CHECK(kx_yaml_get_range(ph, "knee_deg", -10, 120, &a, &b, err, sizeof err) == 0);
        if (i == 1)
            CHECK(a == 5 && b == 50);
        flag = kx_yaml_get_number(ph, "cycle_s", 0.5, 20, 0, 0, &v, err, sizeof err);
        CHECK(flag == (i == 2 ? KX_BAD_INPUT : 0));
        if (i == 1)
            CHECK(v == 3);
    }
    CHECK(msg_is("t.yaml:5:15: phases[2].cycle_s: ", "expected a number in [0.5, 20], got 0.1"));
    /* node-level, with the caller's name or the tree's */
    ph = kx_yaml_seq_item(phases, 2);
    CHECK(kx_yaml_number(kx_yaml_map_find(ph, "cycle_s"), "p3.cycle", 0.5, 20, &v, err,
                         sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:5:15: p3.cycle: ", "got 0.1"));
    CHECK(kx_yaml_number(kx_yaml_map_find(ph, "cycle_s"), NULL, 0, 20, &v, err, sizeof err) == 0
          && v == 0.1);
    CHECK(strcmp(kx_yaml_path(kx_yaml_seq_item(kx_yaml_map_find(ph, "knee_deg"), 1), name,
                              sizeof name), "phases[2].knee_deg[1]") == 0);
    CHECK(strcmp(kx_yaml_path_index(name, sizeof name, "phases", 3), "phases[3]") == 0);
    CHECK(strcmp(kx_yaml_path_key(name, sizeof name, name, "knee_deg"),
                 "phases[3].knee_deg") == 0);
    CHECK(strcmp(kx_yaml_path_key(name, sizeof name, "", "top"), "top") == 0);
    CHECK(strcmp(kx_yaml_path(root, name, sizeof name), "") == 0);
    /* unknown keys, at the key */
    CHECK(kx_yaml_map_check_keys(kx_yaml_seq_item(phases, 3), phase_keys, NULL, err,
                                 sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:6:6: phases[3]: ",
                 "unknown key 'cyle_s': did you mean 'cycle_s'? (expected one of: cycle_s, knee_deg)"));
    CHECK(kx_yaml_map_check_keys(kx_yaml_seq_item(phases, 3), phase_keys, "phase 4", err,
                                 sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:6:6: phase 4: unknown key 'cyle_s'", NULL));
    CHECK(kx_yaml_map_check_keys(phases, phase_keys, NULL, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:2:3: phases: ", "expected a mapping, got a sequence"));
    /* semantic errors found later */
    CHECK(kx_yaml_error(kx_yaml_seq_item(phases, 1), err, sizeof err, "overlaps phase %d", 0)
          == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:3:5: phases[1]: overlaps phase 0", NULL));

    CHECK(kx_yaml_get_mapping(root, "m", &m, err, sizeof err) == 0);
    CHECK(kx_yaml_get_mapping(root, "phases", &m, err, sizeof err) == KX_BAD_INPUT && m == NULL);
    CHECK(msg_is("t.yaml:2:3: phases: expected a mapping, got a sequence", NULL));
    CHECK(kx_yaml_get_mapping(root, "m", &m, err, sizeof err) == 0);
    CHECK(kx_yaml_get_mapping(root, "nope", &ph, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:1:1: missing key 'nope'", NULL));
    CHECK(kx_yaml_get_number(m, "absent", 0, 1, 0, 0, &v, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:8:3: m: missing key 'absent'", NULL));

    /* integers */
    CHECK(kx_yaml_get_int(m, "it", 1, 100, 0, 0, &n, err, sizeof err) == 0 && n == 50);
    CHECK(kx_yaml_get_int(m, "it", 1, 10, 0, 0, &n, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:8:7: m.it: ", "expected an integer in [1, 10], got 50"));
    CHECK(kx_yaml_get_int(m, "frac", 1, 100, 0, 0, &n, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:9:9: m.frac: ", "got 1.5"));
    CHECK(kx_yaml_get_int(m, "huge", 0, 2147483647L, 0, 0, &n, err, sizeof err) == KX_BAD_INPUT);
    CHECK(kx_yaml_get_int(m, "lead", 0, 100, 0, 0, &n, err, sizeof err) == KX_BAD_INPUT);
    CHECK(kx_yaml_get_int(m, "absent", 0, 100, 1, 7, &n, err, sizeof err) == 0 && n == 7);
    CHECK(kx_yaml_get_int(m, "qt", 0, 100, 0, 0, &n, err, sizeof err) == KX_BAD_INPUT);

    /* booleans: true/false only */
    CHECK(kx_yaml_get_bool(m, "t", 0, 0, &flag, err, sizeof err) == 0 && flag == 1);
    CHECK(kx_yaml_get_bool(m, "f", 0, 1, &flag, err, sizeof err) == 0 && flag == 0);
    CHECK(kx_yaml_get_bool(m, "y", 0, 0, &flag, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:14:6: m.y: ", "expected true or false, got yes"));
    CHECK(kx_yaml_get_bool(m, "T", 0, 0, &flag, err, sizeof err) == KX_BAD_INPUT);
    CHECK(kx_yaml_get_bool(m, "qt", 0, 0, &flag, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:16:7: m.qt: ", "got the quoted string \"true\""));
    CHECK(kx_yaml_get_bool(m, "one", 0, 0, &flag, err, sizeof err) == KX_BAD_INPUT);
    CHECK(kx_yaml_get_bool(m, "absent", 1, 1, &flag, err, sizeof err) == 0 && flag == 1);

    /* strings */
    CHECK(kx_yaml_get_string(m, "name", 15, NULL, s, sizeof s, err, sizeof err) == 0 &&
          strcmp(s, "rod.obj") == 0);
    CHECK(kx_yaml_get_string(m, "long", 15, NULL, s, sizeof s, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:19:9: m.long: ", "string too long (17 bytes, at most 15)"));
    CHECK(kx_yaml_get_string(m, "tab", 15, NULL, s, sizeof s, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:20:8: m.tab: ", "control character"));
    CHECK(strstr(err, "a\\x09b") != NULL);
    CHECK(kx_yaml_get_string(m, "c1", 15, NULL, s, sizeof s, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:21:7: m.c1: ", "control character"));
    CHECK(kx_yaml_get_string(m, "del", 15, NULL, s, sizeof s, err, sizeof err) == KX_BAD_INPUT);
    CHECK(kx_yaml_get_string(m, "nul", 15, NULL, s, sizeof s, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:23:8: m.nul: ", "control character in string (byte 1)"));
    CHECK(kx_yaml_get_string(m, "none", 15, NULL, s, sizeof s, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:24:9: m.none: ", "expected a string, got null"));
    CHECK(kx_yaml_get_string(m, "nul2", 15, NULL, s, sizeof s, err, sizeof err) == KX_BAD_INPUT);
    CHECK(kx_yaml_get_string(m, "empty", 15, NULL, s, sizeof s, err, sizeof err) == KX_BAD_INPUT);
    CHECK(strstr(err, "expected a string that is not empty") != NULL);
    CHECK(kx_yaml_get_string(m, "utf", 15, NULL, s, sizeof s, err, sizeof err) == 0 &&
          strcmp(s, "h\xc3\xa9") == 0);
    CHECK(kx_yaml_get_string(m, "seq", 15, NULL, s, sizeof s, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:28:8: m.seq: ", "expected a string, got a sequence"));
    CHECK(kx_yaml_get_string(m, "absent", 15, "dflt", s, sizeof s, err, sizeof err) == 0 &&
          strcmp(s, "dflt") == 0);
    CHECK(kx_yaml_get_string(m, "absent", 15, NULL, s, sizeof s, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:8:3: m: missing key 'absent'", NULL));

    /* ranges [lo, hi] */
    CHECK(kx_yaml_get_range(m, "r", 0, 10, &a, &b, err, sizeof err) == 0 && a == 1 && b == 2);
    CHECK(kx_yaml_get_range(m, "rr", 0, 10, &a, &b, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:30:7: m.rr: ", "expected [low, high] with low < high, got [2, 1]"));
    CHECK(kx_yaml_get_range(m, "req", 0, 10, &a, &b, err, sizeof err) == KX_BAD_INPUT);
    CHECK(kx_yaml_get_range(m, "r1", 0, 10, &a, &b, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:32:7: m.r1: ", "got a sequence of 1 items"));
    CHECK(kx_yaml_get_range(m, "r3", 0, 200, &a, &b, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:33:11: m.r3[1]: ", "expected a number in [0, 200], got 300"));
    CHECK(kx_yaml_get_range(m, "rq", 0, 200, &a, &b, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:34:11: m.rq[1]: ", "quoted string"));
    CHECK(kx_yaml_get_range(m, "it", 0, 200, &a, &b, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:8:7: m.it: ", "expected [low, high]"));
    /* vectors */
    CHECK(kx_yaml_get_vector(m, "v3", 3, 0, 5, vec, err, sizeof err) == 0 && vec[2] == 3);
    CHECK(kx_yaml_get_vector(m, "v3", 2, 0, 5, vec, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:35:7: m.v3: ", "expected a sequence of 2 numbers, got a sequence of 3"));
    CHECK(kx_yaml_get_vector(m, "v3", 3, 0, 2.5, vec, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:35:14: m.v3[2]: ", "expected a number in [0, 2.5], got 3"));

    /* open and closed bounds */
    CHECK(kx_yaml_get_number(m, "lim", 0, 2000, 0, 0, &v, err, sizeof err) == 0 && v == 2000);
    CHECK(kx_yaml_get_number_b(m, "lim", 0, 2000, KX_YAML_OPEN, 0, 0, &v, err, sizeof err)
          == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:36:8: m.lim: ", "expected a number in (0, 2000), got 2000"));
    CHECK(kx_yaml_get_number_b(m, "lim", 0, 2000, KX_YAML_LO_OPEN, 0, 0, &v, err, sizeof err)
          == 0);
    CHECK(kx_yaml_get_number_b(m, "zero", 0, 2000, KX_YAML_LO_OPEN, 0, 0, &v, err, sizeof err)
          == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:37:9: m.zero: ", "expected a number in (0, 2000], got 0"));
    CHECK(kx_yaml_get_number_b(m, "zero", 0, 2000, KX_YAML_HI_OPEN, 0, 0, &v, err, sizeof err)
          == 0);
    CHECK(kx_yaml_get_number(m, "lim", 1e-5, 0.01, 0, 0, &v, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:36:8: m.lim: ", "expected a number in [1e-05, 0.01], got 2000"));
    kx_yaml_free(&doc);

    /* a key with control characters is echoed escaped */
    CHECK(load("\"a\\x01b\": 1\n", &doc, &root) == 0);
    CHECK(kx_yaml_map_check_keys(root, phase_keys, NULL, err, sizeof err) == KX_BAD_INPUT);
    CHECK(msg_is("t.yaml:1:1: unknown key 'a\\x01b'", NULL));
    kx_yaml_free(&doc);
}

/* Mutated inputs never crash, and every refusal says where. */
static void test_mutations(void)
{
    static const char base[] =
        "a: 1.5\nb: [1, -2, {c: d}]\nc:\n  d: 'x y'\n  e: \"q\\tz\"\n  f: |\n    block\n"
        "g: {h: [1, 2], i: ~}\n";
    char buf[sizeof base + 8];
    unsigned long seed = 12345;
    static const char pool[] = "[]{}:,-#&*!|>'\"\n\r\t ?%@`\x01\x80\xc3\xff" "0a";
    int i, refused = 0, loaded = 0, bad_msg = 0;
    for (i = 0; i < 20000; i++) {
        size_t len = sizeof base - 1, k, nmut;
        kx_yaml_doc doc;
        memcpy(buf, base, len);
        seed = seed * 6364136223846793005UL + 1442695040888963407UL;
        nmut = 1 + (seed >> 33) % 3;
        for (k = 0; k < nmut; k++) {
            size_t pos;
            seed = seed * 6364136223846793005UL + 1442695040888963407UL;
            pos = (seed >> 33) % len;
            buf[pos] = pool[(seed >> 17) % (sizeof pool - 1)];
        }
        if (kx_yaml_load_buffer(buf, len, "t.yaml", &doc, err, sizeof err) == 0) {
            loaded++;
            kx_yaml_free(&doc);
        } else {
            refused++;
            if (strncmp(err, "t.yaml:", 7) != 0 || err[7] < '1' || err[7] > '9')
                bad_msg++;
        }
    }
    printf("mutations: %d loaded, %d refused, %d without a location\n", loaded, refused,
           bad_msg);
    CHECK(refused > 1000 && loaded > 1000);
    CHECK(bad_msg == 0);
}

int main(void)
{
    test_syntax_and_structure();
    test_files();
    test_accepted_variants();
    test_numbers();
    test_getters();
    test_mutations();
    return TEST_DONE();
}
