/* Live control input (kx_control): whole lines whatever their length, NUL
** bytes and binary input, `at` order and its bound past the script's end, a
** control file checked in full; the usage table's "did you mean" (kx_usage);
** the runs folder's latest link (kx_latest). */
#define _POSIX_C_SOURCE 200809L
#include "kx_test.h"
#include "kx_base.h"
#include "kx_control.h"
#include "kx_latest.h"
#include "kx_model.h"
#include "kx_script.h"
#include "kx_usage.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <sys/stat.h>

static FILE *mem(const char *bytes, size_t n)
{
    FILE *f = tmpfile();
    fwrite(bytes, 1, n, f);
    rewind(f);
    return f;
}

static void test_lines(void)
{
    /* a 1100-byte line is one line, refused whole; the next line is read */
    char buf[1300];
    memcpy(buf, "at 2 speed 1.1 ", 15);
    memset(buf + 15, 'x', 1100);
    memcpy(buf + 1115, " range 0 80\nat 3 stop\n", 22);
    FILE *f = mem(buf, 1137);
    kx_control_line l;
    kx_control_seq q;
    kx_control c;
    char err[400];
    kx_control_seq_init(&q, 20);
    CHECK(kx_control_read_line(f, &l) == 1);
    CHECK(l.len == 1126 && l.too_long && !l.binary);
    CHECK(kx_control_check(&l, &q, &c, err, sizeof err) == -1);
    CHECK(strstr(err, "line too long (1126 bytes") != NULL);
    CHECK(kx_control_read_line(f, &l) == 1);
    CHECK(kx_control_check(&l, &q, &c, err, sizeof err) == 1);
    CHECK(c.kind == KX_CTL_STOP && c.has_at && c.at == 3);
    CHECK(kx_control_read_line(f, &l) == 0);
    fclose(f);

    /* a NUL byte: binary, refused, never cut to "at 2 stop" */
    f = mem("at 2 stop\0junk\n", 15);
    CHECK(kx_control_read_line(f, &l) == 1);
    CHECK(l.binary);
    CHECK(kx_control_check(&l, &q, &c, err, sizeof err) == -1);
    CHECK(strstr(err, "binary input") != NULL);
    fclose(f);

    /* no newline for more than KX_CONTROL_RUN_MAX bytes: binary, reading stops */
    size_t big = KX_CONTROL_RUN_MAX + 100;
    char *z = malloc(big);
    memset(z, 'a', big);
    f = mem(z, big);
    CHECK(kx_control_read_line(f, &l) == 1);
    CHECK(l.binary && l.len == (size_t)KX_CONTROL_RUN_MAX + 1);
    fclose(f);
    free(z);
}

static void test_order(void)
{
    kx_control_line l = { "", 0, 0, 0 };
    kx_control_seq q;
    kx_control c;
    char err[400];
    kx_control_seq_init(&q, 20);
#define LINE(s) (snprintf(l.text, sizeof l.text, "%s", s), l.len = strlen(s), &l)
    CHECK(kx_control_check(LINE("at 3 speed 1.5"), &q, &c, err, sizeof err) == 1);
    CHECK(kx_control_check(LINE("at 2 speed 0.8"), &q, &c, err, sizeof err) == -1);
    CHECK(strstr(err, "before the previous command's time (at 3)") != NULL);
    CHECK(kx_control_check(LINE("at 3 range 0 40"), &q, &c, err, sizeof err) == 1);
    CHECK(kx_control_check(LINE("speed 1"), &q, &c, err, sizeof err) == 1);
    CHECK(kx_control_check(LINE("at 620 end"), &q, &c, err, sizeof err) == 1);
    CHECK(kx_control_check(LINE("at 620.5 end"), &q, &c, err, sizeof err) == -1);
    CHECK(strstr(err, "past the script's end") != NULL);
    /* a script's cycle bounds */
    CHECK(kx_control_check(LINE("cycle 30"), &q, &c, err, sizeof err) == -1);
    CHECK(strstr(err, "[0.8, 20]") != NULL);
    CHECK(kx_control_check(LINE("cycle 0.8"), &q, &c, err, sizeof err) == 1);
    CHECK(kx_script_check_cycle(0.79, "x", err, sizeof err) == -1);
    CHECK(kx_script_check_cycle(20, "x", err, sizeof err) == 0);
#undef LINE
}

static void test_load(void)
{
    const char text[] = "at 1 speed 1.1\nbogus\n# c\n\nat 3 cycle 2\nat 2 stop\n";
    FILE *f = mem(text, sizeof text - 1);
    kx_control_item *it;
    int n;
    char err[2000];
    CHECK(kx_control_load(f, "c.txt", 20, &it, &n, err, sizeof err) == KX_BAD_INPUT);
    CHECK(strstr(err, "c.txt:2: unknown command 'bogus'") != NULL);
    CHECK(strstr(err, "\nc.txt:6: at 2: before") != NULL);
    fclose(f);
    const char good[] = "at 1 speed 1.1\n\nat 3 cycle 2\nat 4 stop\n";
    f = mem(good, sizeof good - 1);
    CHECK(kx_control_load(f, "g.txt", 20, &it, &n, err, sizeof err) == KX_OK);
    CHECK(n == 3 && it[0].lineno == 1 && it[1].lineno == 3 && it[2].c.kind == KX_CTL_STOP);
    free(it);
    fclose(f);
}

/* More refusals than are listed: the first KX_CONTROL_REPORTED, then a
** count; guidance refused before the session by a phase in position
** control, allowed in an impedance phase (its time the last `at` before). */
static void test_refusals(void)
{
    char text[2000] = "";
    for (int i = 0; i < KX_CONTROL_REPORTED + 5; i++) strcat(text, "nope\n");
    FILE *f = mem(text, strlen(text));
    kx_control_item *it;
    int n;
    char err[4000];
    CHECK(kx_control_load(f, "r.txt", 20, &it, &n, err, sizeof err) == KX_BAD_INPUT);
    fclose(f);
    CHECK(strstr(err, "r.txt:20: unknown command 'nope'") != NULL);
    CHECK(strstr(err, "r.txt:21:") == NULL);
    CHECK(strstr(err, "\nr.txt: 5 more refused lines") != NULL);
    /* a small buffer lists whole lines only, and always keeps room for the count */
    char small[160];
    f = mem(text, strlen(text));
    CHECK(kx_control_load(f, "r.txt", 20, &it, &n, small, sizeof small) == KX_BAD_INPUT);
    fclose(f);
    CHECK(!strcmp(small, "r.txt:1: unknown command 'nope' (expected speed, cycle, range, "
                         "pause, resume, stop, end or guidance)\nr.txt: 24 more refused lines"));
    char tiny[40];
    f = mem(text, strlen(text));
    CHECK(kx_control_load(f, "r.txt", 20, &it, &n, tiny, sizeof tiny) == KX_BAD_INPUT);
    fclose(f);
    CHECK(!strcmp(tiny, "r.txt: 25 refused lines"));

    kx_model_spec spec;
    kx_model_spec_default(&spec);
    const char yaml[] =
        "session: g\n"
        "phases:\n"
        "  - {name: pos, duration_s: 5, cycle_s: 2.8}\n"
        "  - {name: imp, duration_s: 5, cycle_s: 2.8,\n"
        "     control: {impedance: {guidance: 1}}}\n";
    kx_script sc;
    CHECK(kx_script_load_buffer(yaml, strlen(yaml), "g.yaml", &spec, &sc, err, sizeof err) ==
          KX_OK);
    const char ctl[] = "guidance 0.5\nat 6 guidance 0.4\nguidance 0.3\nat 2 speed 1\n";
    f = mem(ctl, strlen(ctl));
    CHECK(kx_control_load(f, "c.txt", sc.total_s, &it, &n, err, sizeof err) == KX_BAD_INPUT);
    fclose(f);                     /* "at 2" after "at 6": refused by the load */
    const char ctl2[] = "guidance 0.5\nat 6 guidance 0.4\nguidance 0.3\nat 7 speed 1\n"
                        "guidance 0.2\nat 8 range 0 60\n";
    f = mem(ctl2, strlen(ctl2));
    CHECK(kx_control_load(f, "c.txt", sc.total_s, &it, &n, err, sizeof err) == KX_OK);
    fclose(f);
    CHECK(n == 6);
    CHECK(kx_control_check_guidance(it, n, &sc, "c.txt", err, sizeof err) == KX_BAD_INPUT);
    CHECK(strstr(err, "c.txt:1: guidance 0.5: refused: ") != NULL);
    CHECK(strstr(err, "c.txt:2:") == NULL && strstr(err, "c.txt:3:") == NULL &&
          strstr(err, "c.txt:5:") == NULL);
    CHECK(strchr(err, '\n') == NULL);          /* one refusal, one line */
    CHECK(kx_control_check_guidance(it + 1, n - 1, &sc, "c.txt", err, sizeof err) == KX_OK);
    free(it);
    kx_script_free(&sc);
}

static void test_usage(void)
{
    char b[80];
    CHECK(kx_usage_distance("--fsp", "--fps") == 1);
    CHECK(kx_usage_distance("--ouut", "--out") == 1);
    CHECK(kx_usage_distance("abc", "abc") == 0);
    CHECK(!strcmp(kx_usage_suggest("run", "--ouut", b, sizeof b), "--out"));
    CHECK(!strcmp(kx_usage_suggest("live", "--contrl", b, sizeof b), "--control"));
    CHECK(!strcmp(kx_usage_suggest("model", "--hieght-m", b, sizeof b), "--height-m"));
    CHECK(!strcmp(kx_usage_suggest("run", "--out=x/y", b, sizeof b), "--out"));
    CHECK(!strcmp(kx_usage_suggest("run", "--zzzzzz", b, sizeof b), ""));
    CHECK(kx_usage_of("validate") != NULL && kx_usage_of("nosuch") == NULL);
}

static void test_latest(void)
{
    char dir[] = "/tmp/kxlatestXXXXXX", run[64], path[128], got[64], err[600];
    CHECK(mkdtemp(dir) != NULL);
    snprintf(run, sizeof run, "%s/run-a", dir);
    mkdir(run, 0755);
    CHECK(kx_latest_update(dir, run, err, sizeof err) == 0);
    snprintf(path, sizeof path, "%s/latest", dir);
    ssize_t k = readlink(path, got, sizeof got - 1);
    CHECK(k == 5 && !memcmp(got, "run-a", 5));
    snprintf(run, sizeof run, "%s/run-b", dir);
    mkdir(run, 0755);
    CHECK(kx_latest_update(dir, run, err, sizeof err) == 0);
    k = readlink(path, got, sizeof got - 1);
    CHECK(k == 5 && !memcmp(got, "run-b", 5));
    CHECK(kx_latest_is_link("latest") && !kx_latest_is_link("run-b"));
    /* a latest that is not a symlink is left alone */
    unlink(path);
    FILE *f = fopen(path, "w");
    fputs("keep", f);
    fclose(f);
    CHECK(kx_latest_update(dir, run, err, sizeof err) == -1);
    CHECK(strstr(err, "not a symlink") != NULL);
    unlink(path);
    rmdir(run);
    snprintf(run, sizeof run, "%s/run-a", dir);
    rmdir(run);
    CHECK(rmdir(dir) == 0);        /* nothing else (no temporary link) was left */
}

int main(void)
{
    test_lines();
    test_order();
    test_load();
    test_refusals();
    test_usage();
    test_latest();
    return TEST_DONE();
}
