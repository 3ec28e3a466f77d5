/*
** bench_studydb — study.sqlite at scale (issue 14): a 10,000-variant study
** (a 100 x 100 grid) whose variant folders all hold a copy of one real
** run.json (synthetic rows: the same figures everywhere), collected into a
** fresh database; prints the collector's time per variant, the database's
** size, the time of `kneexo study summary` over it and of writing its page
** (`kneexo report STUDY_DIR`: wall, size, bytes a variant; medians of 5,
** with the load average at the time: the machine may be shared).
**
** usage: bench_studydb RUN.json [WORKDIR]   (WORKDIR default /tmp; removed after)
** Targets: database under 50 MB, summary under 1 s.
*/
#define _GNU_SOURCE
#include "kx_clock.h"
#include "kx_study.h"
#include "kx_studydb.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* The median of 5. */
static double median5(double t[5])
{
    qsort(t, 5, sizeof t[0], cmp_d);
    return t[2];
}

static double loadavg(void)
{
    double l = -1;
    FILE *f = fopen("/proc/loadavg", "r");
    if (f) {
        if (fscanf(f, "%lf", &l) != 1) l = -1;
        fclose(f);
    }
    return l;
}

static const char study_yaml[] =
    "study: synthetic\nbase: base.yaml\nfactors:\n"
    "  - {key: patient.height_m, range: {from: 1.5, to: 2.0, steps: 100}}\n"
    "  - {key: patient.mass_kg, range: {from: 50, to: 120, steps: 100}}\n";

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: bench_studydb RUN.json [WORKDIR]\n");
        return 2;
    }
    FILE *f = fopen(argv[1], "rb");
    if (!f) { perror(argv[1]); return 2; }
    static char json[1 << 20];
    size_t jn = fread(json, 1, sizeof json - 1, f);
    fclose(f);
    char dir[1024];
    snprintf(dir, sizeof dir, "%s/kx_bench_studydb.%ld", argc > 2 ? argv[2] : "/tmp",
             (long)getpid());
    static kx_study st;
    char err[2048];
    if (kx_study_load_buffer(study_yaml, sizeof study_yaml - 1, "synthetic.yaml", &st, err,
                             sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    double t0 = kx_clock_s();
    kx_studydb *db;
    if (kx_studydb_open(dir, &st, &db, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    double t_open = kx_clock_s() - t0;
    /* the variant folders: exit_code 0 and a run directory with the run.json */
    for (size_t v = 1; v <= st.nvariants; v++) {
        char vd[1200], rd[1300], p[1400];
        kx_studydb_variant_dir(dir, v, vd, sizeof vd);
        snprintf(rd, sizeof rd, "%s/20260101T000000Z-synthetic-000000", vd);
        if (mkdir(vd, 0777) != 0 || mkdir(rd, 0777) != 0) { perror(rd); return 1; }
        snprintf(p, sizeof p, "%s/run.json", rd);
        FILE *o = fopen(p, "wb");
        if (!o || fwrite(json, 1, jn, o) != jn || fclose(o) != 0) { perror(p); return 1; }
        snprintf(p, sizeof p, "%s/exit_code", vd);
        o = fopen(p, "w");
        if (!o || fputs("0\n", o) < 0 || fclose(o) != 0) { perror(p); return 1; }
    }
    t0 = kx_clock_s();
    for (size_t v = 1; v <= st.nvariants; v++) {
        int state;
        if (kx_studydb_collect(db, v, &state, NULL, err, sizeof err) != 0) {
            fprintf(stderr, "%s\n", err);
            return 1;
        }
    }
    double t_collect = kx_clock_s() - t0;
    kx_studydb_close(db);
    char p[1200];
    snprintf(p, sizeof p, "%s/study.sqlite", dir);
    struct stat sb;
    stat(p, &sb);
    /* kneexo study summary, as a user runs it */
    char cmd[2400];
    const char *kx = getenv("KNEEXO") ? getenv("KNEEXO") : "build/kneexo";
    snprintf(cmd, sizeof cmd, "%s study summary %s > /dev/null", kx, dir);
    double ts[5], load0 = loadavg();
    for (int i = 0; i < 5; i++) {
        t0 = kx_clock_s();
        if (system(cmd) != 0) { fprintf(stderr, "%s failed\n", cmd); return 1; }
        ts[i] = kx_clock_s() - t0;
    }
    double best = median5(ts);
    /* the same in-process (no program start-up) */
    double tin[5];
    for (int i = 0; i < 5; i++) {
        if (kx_studydb_open_dir(dir, 0, &db, err, sizeof err) != 0) {
            fprintf(stderr, "%s\n", err);
            return 1;
        }
        FILE *nul = fopen("/dev/null", "w");
        if (!nul) { perror("/dev/null"); return 1; }
        t0 = kx_clock_s();
        int rc = kx_studydb_print_summary(db, nul, err, sizeof err);
        double t = kx_clock_s() - t0;
        fclose(nul);
        kx_studydb_close(db);
        if (rc != 0) { fprintf(stderr, "%s\n", err); return 1; }
        tin[i] = t;
    }
    double best_in = median5(tin);
    snprintf(cmd, sizeof cmd, "%s version > /dev/null", kx);
    double tv[5];
    for (int i = 0; i < 5; i++) {
        t0 = kx_clock_s();
        if (system(cmd) != 0) return 1;
        tv[i] = kx_clock_s() - t0;
    }
    double best_v = median5(tv);
    /* the study's page (kneexo report STUDY_DIR), as a user writes it */
    char page[1300];
    snprintf(page, sizeof page, "%s/study.html", dir);
    snprintf(cmd, sizeof cmd, "%s report %s --out %s > /dev/null", kx, dir, page);
    double tr[5];
    for (int i = 0; i < 5; i++) {
        t0 = kx_clock_s();
        if (system(cmd) != 0) { fprintf(stderr, "%s failed\n", cmd); return 1; }
        tr[i] = kx_clock_s() - t0;
    }
    double best_r = median5(tr);
    struct stat pb;
    if (stat(page, &pb) != 0) { fprintf(stderr, "%s: not written\n", page); return 1; }
    printf("variants: %zu\n", st.nvariants);
    printf("create + variants table: %.3f s\n", t_open);
    printf("collect: %.3f s total, %.2f ms per variant (run.json %zu bytes)\n", t_collect,
           t_collect / (double)st.nvariants * 1e3, jn);
    printf("study.sqlite: %.2f MB (target < 50 MB)\n", (double)sb.st_size / 1e6);
    printf("kneexo study summary: %.3f s wall, median of 5 (target < 1 s); the query and "
           "table in-process %.3f s; `kneexo version` alone %.3f s (medians of 5); load "
           "average %.2f before, %.2f after\n", best, best_in, best_v, load0, loadavg());
    printf("kneexo report (the study's page): %.3f s wall, median of 5; %.2f MB, %.0f bytes "
           "a variant\n", best_r, (double)pb.st_size / 1e6,
           (double)pb.st_size / (double)st.nvariants);
    if (getenv("KEEP")) { printf("kept %s\n", dir); return 0; }
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", dir);
    kx_study_free(&st);
    return 0;
}
