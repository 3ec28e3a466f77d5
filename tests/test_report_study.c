/* test_report_study — a study folder read back (kx_studydb_read) and its
** page (kx_report_study): four variants as rows (a number and a text
** factor) whose folders hold what `kneexo run` leaves — a complete run, a
** safety stop, a refusal (exit 2, its message in child.log), one not run —
** collected into study.sqlite, then read and written as HTML. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "kx_test.h"
#include "kx_base.h"
#include "kx_report_study.h"
#include "kx_studydb.h"

static char err[2048];

/* needle inside the table that starts at t (before its </table>), or NULL */
static const char *in_table(const char *t, const char *needle)
{
    if (!t) return NULL;
    const char *end = strstr(t, "</table>"), *p = strstr(t, needle);
    return p && end && p < end ? p : NULL;
}

static void put(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (!f) { perror(path); exit(1); }
    fputs(text, f);
    fclose(f);
}

/* variant v's folder: a run directory with this run.json, an exit code */
static void variant(const char *dir, int v, const char *runjson, int code, const char *log)
{
    char p[1024], q[1200];
    snprintf(p, sizeof p, "%s/v%06d", dir, v);
    mkdir(p, 0777);
    if (runjson) {
        snprintf(q, sizeof q, "%s/20260101T000000Z-x-00000%d", p, v);
        mkdir(q, 0777);
        snprintf(q, sizeof q, "%s/20260101T000000Z-x-00000%d/run.json", p, v);
        put(q, runjson);
    }
    if (log) { snprintf(q, sizeof q, "%s/child.log", p); put(q, log); }
    if (code >= 0) {
        char c[16];
        snprintf(c, sizeof c, "%d\n", code);
        snprintf(q, sizeof q, "%s/exit_code", p);
        put(q, c);
    }
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)n + 1);
    if (b && fread(b, 1, (size_t)n, f) != (size_t)n) { free(b); b = NULL; }
    if (b) b[n] = 0;
    fclose(f);
    return b;
}

static const char run_ok[] =
    "{\"status\": \"complete\", \"software\": \"kneexo 0.1.0\", \"wall_time_s\": 1.5,"
    " \"simulated_s\": 6, \"steps\": 6000, \"mlcp_fallbacks\": 0,"
    " \"device_limits\": {\"max_force_N\": 2500},"
    " \"script\": {\"sha256\": \"aa\", \"phases\": [{\"duration_s\": 3, \"cycle_s\": 2.5,"
    " \"knee_deg\": [0, 40]}, {\"duration_s\": 3, \"cycle_s\": 2.0, \"knee_deg\": [0, 55]}]},"
    " \"summary\": {\"total\": {\"t_start_s\": 0, \"t_end_s\": 6, \"peak_force_N\": 123.456789,"
    " \"rms_force_N\": 40.5, \"peak_power_W\": 2.25},"
    " \"phases\": [{\"name\": \"a\", \"peak_force_N\": 100}, {\"name\": \"b\", \"peak_force_N\": 123.456789}]}}";
static const char run_stop[] =
    "{\"status\": \"stopped\", \"software\": \"kneexo 0.1.0\", \"wall_time_s\": 0.75,"
    " \"device_limits\": {\"max_force_N\": 60},"
    " \"safety_stop\": {\"t_s\": 4.125, \"cause\": \"force limit: |F| reached 60.0 N\"},"
    " \"script\": {\"sha256\": \"aa\", \"phases\": [{\"duration_s\": 3, \"knee_deg\": [0, 40]}]},"
    " \"summary\": {\"total\": {\"peak_force_N\": 60, \"rms_force_N\": 20},"
    " \"phases\": [{\"name\": \"a\", \"peak_force_N\": 60}]}}";

int main(void)
{
    char dir[] = "/tmp/kxtrs.XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    kx_study st;
    memset(&st, 0, sizeof st);
    static const char y[] =
        "study: page test\nbase: b.yaml\ncombine: rows\nfactors:\n"
        "  - {key: device.max_force_N, values: [2500, 60, 2500, 1000]}\n"
        "  - {key: session, values: [walk, walk, 'run fast', walk]}\n";
    CHECK(kx_study_load_buffer(y, strlen(y), "dir/s.yaml", &st, err, sizeof err) == 0);
    kx_studydb *db;
    CHECK(kx_studydb_open(dir, &st, &db, err, sizeof err) == 0);
    variant(dir, 1, run_ok, 0, NULL);
    variant(dir, 2, run_stop, 3, NULL);
    variant(dir, 3, NULL, 2, "kneexo run: --set session=run fast: phases[0].ramp_s: too long\n");
    /* variant 4: not run */
    for (size_t v = 1; v <= 3; v++) {
        int state;
        CHECK(kx_studydb_collect(db, v, &state, NULL, err, sizeof err) == 0);
    }
    kx_studydb_close(db);
    kx_study_free(&st);

    /* read back */
    CHECK(kx_studydb_open_dir(dir, 0, &db, err, sizeof err) == 0);
    kx_studydb_table t;
    CHECK(kx_studydb_read(db, &t, err, sizeof err) == 0);
    kx_studydb_close(db);
    CHECK(!strcmp(t.name, "page test") && !strcmp(t.combine, "rows"));
    CHECK(t.nkeys == 2 && !strcmp(t.key[0].key, "device.max_force_N") && t.key[1].factor == 1);
    CHECK(t.key[0].levels == 4);
    CHECK(t.nrows == 4 && t.row[0].id == 1 && t.row[3].id == 4);
    CHECK(!strcmp(t.row[0].status, "complete") && !strcmp(t.row[1].status, "stopped"));
    CHECK(!strcmp(t.row[2].status, "refused") && t.row[3].status[0] == 0);
    CHECK(t.row[2].exit_code == 2 && t.row[2].reason && strstr(t.row[2].reason, "too long"));
    CHECK(t.row[0].num[0] == 2500 && isnan(t.row[0].num[1]) && !strcmp(t.row[2].text[1], "'run fast'"));
    int pk = kx_studydb_col_index("peak_force_N"), mg = kx_studydb_col_index("margin_N");
    CHECK(pk >= 0 && mg >= 0 && kx_studydb_col_index("nonesuch") == -1);
    CHECK(t.row[0].has_summary && t.row[0].fig[pk] == 123.456789);
    CHECK(fabs(t.row[0].fig[mg] - (2500 - 123.456789)) < 1e-9);
    CHECK(t.row[1].fig[mg] == 0 && t.row[1].stop_cause && strstr(t.row[1].stop_cause, "force limit"));
    CHECK(!t.row[2].has_summary && isnan(t.row[2].fig[pk]));
    CHECK(t.row[0].peak_knee_deg == 55 && t.row[1].peak_knee_deg == 40 && isnan(t.row[2].peak_knee_deg));
    CHECK(t.row[0].wall_time_s == 1.5 && isnan(t.row[3].wall_time_s));
    CHECK(t.row[0].run_dir && !strcmp(t.row[0].run_dir, "v000001/20260101T000000Z-x-000001"));
    CHECK(!strcmp(t.software, "kneexo 0.1.0"));
    kx_studydb_table_free(&t);
    CHECK(t.nrows == 0 && t.row == NULL);

    /* the page: numbers as stored, statuses, the worst cases in order, the
    ** run's report linked once it exists, the text factor as categories */
    char p[1200], out[1200];
    snprintf(p, sizeof p, "%s/v000001/20260101T000000Z-x-000001/report.html", dir);
    put(p, "<html></html>");
    snprintf(out, sizeof out, "%s/report.html", dir);
    kx_report_stats rs;
    CHECK(kx_report_study(dir, out, &rs, err, sizeof err) == 0);
    CHECK(rs.runs == 4 && rs.bytes > 1000);
    char *h = slurp(out);
    CHECK(h != NULL);
    CHECK(strstr(h, "<td data-key=\"v1.peak_force_N\">123.457</td>") != NULL);
    CHECK(strstr(h, "<td data-key=\"v2.stop_t_s\">4.125</td>") != NULL);
    CHECK(strstr(h, "<td data-key=\"v3.peak_force_N\">–</td>") != NULL);   /* no summary */
    CHECK(strstr(h, "<td data-key=\"count.complete\">1</td>") != NULL);
    CHECK(strstr(h, "<td data-key=\"count.stopped\">1</td><td>force limit: |F| reached (1)</td>") != NULL);
    CHECK(strstr(h, "<td data-key=\"count.refused\">1</td><td>phases[0].ramp_s: too long (1)</td>") != NULL);
    CHECK(strstr(h, "<td data-key=\"count.not run\">1</td>") != NULL);
    CHECK(strstr(h, "<td data-key=\"factor[0].levels\">4</td>") != NULL);
    /* highest peak first: variant 1 then 2; smallest margin first: 2 then 1 */
    const char *w = strstr(h, "id=\"kx-worst-peak\""), *m = strstr(h, "id=\"kx-worst-margin\"");
    CHECK(w && m && w < m);
    /* rows looked for inside each table only (up to its </table>), and
    ** both found: a missing row must not pass as "before" (NULL < p) */
    const char *w1 = in_table(w, "<tr data-variant=\"1\""), *w2 = in_table(w, "<tr data-variant=\"2\"");
    const char *m1 = in_table(m, "<tr data-variant=\"1\""), *m2 = in_table(m, "<tr data-variant=\"2\"");
    CHECK(w1 && w2 && w1 < w2);
    CHECK(m1 && m2 && m2 < m1);
    /* variant 3 (no summary) and 4 (not run) are in neither table */
    CHECK(!in_table(w, "<tr data-variant=\"3\"") && !in_table(w, "<tr data-variant=\"4\""));
    CHECK(!in_table(m, "<tr data-variant=\"3\"") && !in_table(m, "<tr data-variant=\"4\""));
    CHECK(strstr(h, "<a href=\"v000001/20260101T000000Z-x-000001/report.html\">") != NULL);
    CHECK(strstr(h, "<a href=\"v000002/") == NULL);          /* no report there: named only */
    CHECK(strstr(h, "\"cats\":[\"walk\",\"'run fast'\"]") != NULL);
    CHECK(strstr(h, "\"st\":\"csfp\"") != NULL);
    CHECK(strstr(h, "http://") == NULL && strstr(h, "https://") == NULL);
    free(h);

    /* refusals: no study, an empty database, an output that cannot be written */
    char none[1200];
    snprintf(none, sizeof none, "%s/v000004", dir);
    CHECK(kx_report_study(none, out, &rs, err, sizeof err) == KX_BAD_INPUT);
    CHECK(strstr(err, "no study here") != NULL);
    snprintf(out, sizeof out, "%s/nodir/r.html", dir);
    CHECK(kx_report_study(dir, out, &rs, err, sizeof err) == KX_IO);

    char cmd[1300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (!getenv("KX_KEEP")) CHECK(system(cmd) == 0);
    return TEST_DONE();
}
