/*
** bench_startup — issue 11's start-up benchmark: whole `kneexo` processes,
** the tree before a change ("base", built side by side) against this one
** ("new"), run alternately in the same benchmark run (base, new, then new,
** base, ...) because these machines differ by 30 % from one day to the next.
**
**   bench_startup --base BASE/kneexo [--new NEW/kneexo] [--reps N] [--quick]
**                 [--render]
**
** For each figure: median of N (default 5) runs of each binary, wall time
** (fork to wait4), CPU time (user + system, wait4's rusage: the steadier
** figure on a loaded machine) and peak resident memory (ru_maxrss):
**   validate   kneexo validate bench/session_60s.yaml
**   run        kneexo run of the paper's case (the built-in script), run
**              directory on a tmpfs (/dev/shm); "fsync" is the same run
**              into a folder on disk minus the tmpfs run (fsync and disk)
**   render     kneexo render of the paper's run directory at 640x480;
**              "render, cold cache" gives each run an empty XDG_CACHE_HOME,
**              so the mesh cache and Mesa's shader cache (llvmpipe keeps
**              its compiled shaders in $XDG_CACHE_HOME/mesa_shader_cache)
**              start empty: a first render on a fresh machine
**   60 s       kneexo run bench/session_60s.yaml (limb load), start-up and
**              log included, on the tmpfs
**   30 min     kneexo run bench/session_30min.yaml on the tmpfs (--quick
**              leaves it out)
** The mesh cache (io/kx_mesh_cache) lives in a fresh XDG_CACHE_HOME that
** one untimed warm-up run of each binary fills first, so "new" is a normal
** (warm) start; "validate, cold cache" gives each new run an empty cache.
** --render times the two render figures only.
** Prints the table and each target; exit 0 even when a target is missed
** (the figures are the result), 1 when a run fails.
*/
#define _GNU_SOURCE
#include "kx_bench.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define MAXREP 15

static const char *bin[2];          /* base, new */
static char root[256];              /* tmpfs scratch */
static char disk[PATH_MAX];         /* scratch on disk */
static char cache_warm[300];

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Runs argv with XDG_CACHE_HOME=cache, output discarded; wall s, peak
** RSS MB and CPU s (user + system; NULL: not wanted).  Returns the exit status (or 128 + signal). */
static int spawn(char *const argv[], const char *cache, double *wall, double *rss_mb,
                 double *cpu)
{
    double t0 = now_s();
    pid_t pid = fork();
    if (pid < 0) { perror("fork"); exit(1); }
    if (pid == 0) {
        int nul = open("/dev/null", O_WRONLY);
        if (nul >= 0) { dup2(nul, 1); dup2(nul, 2); }
        setenv("XDG_CACHE_HOME", cache, 1);
        execv(argv[0], argv);
        _exit(127);
    }
    int st = 0;
    struct rusage ru;
    if (wait4(pid, &st, 0, &ru) != pid) { perror("wait4"); exit(1); }
    *wall = now_s() - t0;
    *rss_mb = (double)ru.ru_maxrss / 1024.0;
    if (cpu)
        *cpu = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
               (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

static void rm_rf(const char *path)
{
    char cmd[PATH_MAX + 32];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", path);
    if (system(cmd) != 0) fprintf(stderr, "bench_startup: could not remove %s\n", path);
}

/* The only run directory inside out (a fresh folder per run). */
static int first_run_dir(const char *out, char *dir, size_t dirsz)
{
    char cmd[PATH_MAX + 40];
    snprintf(cmd, sizeof cmd, "ls -d '%s'/*/ 2>/dev/null | head -1", out);
    FILE *p = popen(cmd, "r");
    if (!p) return -1;
    int ok = fgets(dir, (int)dirsz, p) != NULL;
    pclose(p);
    if (!ok) return -1;
    dir[strcspn(dir, "\n")] = 0;
    size_t n = strlen(dir);
    if (n > 1 && dir[n - 1] == '/') dir[n - 1] = 0;
    return 0;
}

typedef struct {
    const char *name;
    double wall[2][MAXREP], rss[2][MAXREP], cpu[2][MAXREP];
    double med_wall[2], min_wall[2], max_wall[2], med_rss[2], med_cpu[2];
} figure;

enum { T_VALIDATE, T_VALIDATE_COLD, T_RUN, T_RUN_DISK, T_RENDER, T_RENDER_COLD, T_S60,
       T_S30M, T_N };

/* One run of task t with binary b; rep for unique names. */
static void one(int t, int b, int rep, figure *f, int slot, const char *paper_dir[2])
{
    char out[PATH_MAX], file[PATH_MAX + 16], cache[400];
    char *argv[16];
    int n = 0;
    const char *cache_use = cache_warm;
    argv[n++] = (char *)bin[b];
    snprintf(out, sizeof out, "%s/out-%d-%d-%d", t == T_RUN_DISK ? disk : root, t, b, rep);
    switch (t) {
    case T_VALIDATE:
    case T_VALIDATE_COLD:
        argv[n++] = "validate";
        argv[n++] = KX_ASSET_DIR "/../bench/session_60s.yaml";
        if (t == T_VALIDATE_COLD) {
            snprintf(cache, sizeof cache, "%s/cold-%d-%d", root, b, rep);
            cache_use = cache;
        }
        break;
    case T_RUN:
    case T_RUN_DISK:
        argv[n++] = "run";
        argv[n++] = "--out"; argv[n++] = out; argv[n++] = "--quiet";
        break;
    case T_RENDER:
    case T_RENDER_COLD:
        if (t == T_RENDER_COLD) {
            snprintf(cache, sizeof cache, "%s/cold-render-%d-%d", root, b, rep);
            cache_use = cache;
        }
        snprintf(file, sizeof file, "%s.mp4", out);
        argv[n++] = "render";
        argv[n++] = (char *)paper_dir[b];
        argv[n++] = "--out"; argv[n++] = file;
        argv[n++] = "--size"; argv[n++] = "640x480"; argv[n++] = "--quiet";
        break;
    case T_S60:
    case T_S30M:
        argv[n++] = "run";
        argv[n++] = t == T_S60 ? KX_ASSET_DIR "/../bench/session_60s.yaml"
                               : KX_ASSET_DIR "/../bench/session_30min.yaml";
        argv[n++] = "--out"; argv[n++] = out; argv[n++] = "--quiet";
        break;
    }
    argv[n] = NULL;
    int rc = spawn(argv, cache_use, &f->wall[b][slot], &f->rss[b][slot], &f->cpu[b][slot]);
    if (rc != 0) {
        fprintf(stderr, "bench_startup: %s: %s %s exited %d\n", f->name, bin[b], argv[1], rc);
        exit(1);
    }
    rm_rf(out);
    if (t == T_RENDER || t == T_RENDER_COLD) unlink(file);
    if (t == T_VALIDATE_COLD || t == T_RENDER_COLD) rm_rf(cache);
}

static int skip(int t, int quick, int render_only)
{
    if (render_only) return t != T_RENDER && t != T_RENDER_COLD;
    return quick && t == T_S30M;
}

static void summarize(figure *f, int reps)
{
    for (int b = 0; b < 2; b++) {
        double w[MAXREP], r[MAXREP], c[MAXREP];
        memcpy(w, f->wall[b], sizeof w);
        memcpy(r, f->rss[b], sizeof r);
        memcpy(c, f->cpu[b], sizeof c);
        kx_bench_sort(w, (size_t)reps);
        kx_bench_sort(r, (size_t)reps);
        kx_bench_sort(c, (size_t)reps);
        f->med_cpu[b] = c[reps / 2];
        f->med_wall[b] = w[reps / 2];
        f->min_wall[b] = w[0];
        f->max_wall[b] = w[reps - 1];
        f->med_rss[b] = r[reps / 2];
    }
}

int main(int argc, char **argv)
{
    static char newbin[PATH_MAX];
    int reps = 5, quick = 0, render_only = 0;
    bin[0] = NULL;
    /* default "new": the kneexo next to this program */
    ssize_t k = readlink("/proc/self/exe", newbin, sizeof newbin - 16);
    if (k > 0) {
        newbin[k] = 0;
        char *sl = strrchr(newbin, '/');
        if (sl) strcpy(sl + 1, "kneexo");
    }
    bin[1] = newbin;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--base") && i + 1 < argc) bin[0] = argv[++i];
        else if (!strcmp(argv[i], "--new") && i + 1 < argc) bin[1] = argv[++i];
        else if (!strcmp(argv[i], "--reps") && i + 1 < argc) reps = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--quick")) quick = 1;
        else if (!strcmp(argv[i], "--render")) render_only = 1;
        else {
            fprintf(stderr, "usage: bench_startup --base BASE/kneexo [--new NEW/kneexo] "
                    "[--reps N (1-%d)] [--quick] [--render]\n", MAXREP);
            return 2;
        }
    }
    if (!bin[0] || reps < 1 || reps > MAXREP) {
        fprintf(stderr, "bench_startup: --base BASE/kneexo is required (the tree "
                "before the change, built side by side); --reps 1..%d\n", MAXREP);
        return 2;
    }
    for (int b = 0; b < 2; b++)
        if (access(bin[b], X_OK) != 0) {
            fprintf(stderr, "bench_startup: %s: %s\n", bin[b], strerror(errno));
            return 2;
        }
    snprintf(root, sizeof root, "/dev/shm/kx_bench_startup.XXXXXX");
    if (!mkdtemp(root)) { perror("mkdtemp /dev/shm"); return 1; }
    snprintf(disk, sizeof disk, "%s", newbin);
    char *sl = strrchr(disk, '/');
    if (sl) *sl = 0;
    strncat(disk, "/bench_startup_disk.XXXXXX", sizeof disk - strlen(disk) - 1);
    if (!mkdtemp(disk)) { perror("mkdtemp (disk)"); return 1; }
    snprintf(cache_warm, sizeof cache_warm, "%s/cache", root);

    figure fig[T_N] = {
        [T_VALIDATE] = { .name = "validate 60 s script" },
        [T_VALIDATE_COLD] = { .name = "validate, cold mesh cache" },
        [T_RUN] = { .name = "run paper (tmpfs)" },
        [T_RUN_DISK] = { .name = "run paper (disk)" },
        [T_RENDER] = { .name = "render paper 640x480" },
        [T_RENDER_COLD] = { .name = "render, cold cache" },
        [T_S60] = { .name = "60 s limb-load session" },
        [T_S30M] = { .name = "30 min session" },
    };

    /* Warm-up (untimed): fills the mesh cache and the page cache, and
    ** makes each binary's paper run directory for render. */
    char paper_out[2][PATH_MAX], paper_dir_s[2][PATH_MAX];
    const char *paper_dir[2];
    for (int b = 0; b < 2; b++) {
        double w, r;
        char *va[] = { (char *)bin[b], "validate", KX_ASSET_DIR "/../bench/session_60s.yaml", NULL };
        if (spawn(va, cache_warm, &w, &r, NULL) != 0) {
            fprintf(stderr, "bench_startup: %s validate failed\n", bin[b]);
            return 1;
        }
        snprintf(paper_out[b], sizeof paper_out[b], "%s/paper-%d", root, b);
        char *ra[] = { (char *)bin[b], "run", "--out", paper_out[b], "--quiet", NULL };
        if (spawn(ra, cache_warm, &w, &r, NULL) != 0 ||
            first_run_dir(paper_out[b], paper_dir_s[b], sizeof paper_dir_s[b]) != 0) {
            fprintf(stderr, "bench_startup: %s run (paper) failed\n", bin[b]);
            return 1;
        }
        paper_dir[b] = paper_dir_s[b];
    }

    printf("bench_startup: base %s\n               new  %s\n", bin[0], bin[1]);
    printf("%d runs of each, alternating; tmpfs %s\n", reps, root);
    fflush(stdout);
    for (int t = 0; t < T_N; t++) {
        if (skip(t, quick, render_only)) continue;
        for (int rep = 0; rep < reps; rep++)
            for (int j = 0; j < 2; j++) {
                int b = (rep % 2 == 0) ? j : 1 - j;
                one(t, b, rep, &fig[t], rep, paper_dir);
            }
        summarize(&fig[t], reps);
        fprintf(stderr, "  %s done\n", fig[t].name);
    }

    printf("\n%-27s %21s %21s %8s\n", "figure (median)", "base", "new", "base/new");
    for (int t = 0; t < T_N; t++) {
        if (skip(t, quick, render_only)) continue;
        figure *f = &fig[t];
        printf("%-27s %8.1f ms %7.1f MB %8.1f ms %7.1f MB %7.2fx   (new %.1f-%.1f ms)\n",
               f->name, 1e3 * f->med_wall[0], f->med_rss[0], 1e3 * f->med_wall[1],
               f->med_rss[1], f->med_wall[0] / f->med_wall[1],
               1e3 * f->min_wall[1], 1e3 * f->max_wall[1]);
        printf("%-27s %8.1f ms cpu    %11.1f ms cpu    %7.2fx\n", "", 1e3 * f->med_cpu[0],
               1e3 * f->med_cpu[1], f->med_cpu[0] / f->med_cpu[1]);
    }
    const double paper_s = 2.8, s60 = 60.0, s30 = 1800.0;
    double render_x = paper_s / fig[T_RENDER].med_wall[1];
    if (render_only) {
        printf("\ntargets (issue 11, whole process, new):\n");
        printf("  render paper 640x480   %6.1fx real time (base %.1fx) [>= 8x]    %s\n",
               render_x, paper_s / fig[T_RENDER].med_wall[0], render_x >= 8.0 ? "met" : "NOT MET");
        printf("  render, cold cache     %6.1fx real time (base %.1fx)\n",
               paper_s / fig[T_RENDER_COLD].med_wall[1], paper_s / fig[T_RENDER_COLD].med_wall[0]);
        rm_rf(root);
        rm_rf(disk);
        return 0;
    }
    double fs[2];
    for (int b = 0; b < 2; b++)
        fs[b] = fig[T_RUN_DISK].med_wall[b] - fig[T_RUN].med_wall[b];
    double r60[2] = { s60 / fig[T_S60].med_wall[0], s60 / fig[T_S60].med_wall[1] };
    printf("\nfsync and disk (run on disk - run on tmpfs): base %.1f ms, new %.1f ms\n",
           1e3 * fs[0], 1e3 * fs[1]);
    printf("\ntargets (issue 11, whole process, new):\n");
    printf("  validate 60 s script   %6.1f ms, %5.1f MB   [<= 30 ms, <= 15 MB]  %s\n",
           1e3 * fig[T_VALIDATE].med_wall[1], fig[T_VALIDATE].med_rss[1],
           fig[T_VALIDATE].med_wall[1] <= 0.030 && fig[T_VALIDATE].med_rss[1] <= 15.0
           ? "met" : "NOT MET");
    printf("  run paper (tmpfs)      %6.1f ms             [<= 60 ms]            %s\n",
           1e3 * fig[T_RUN].med_wall[1], fig[T_RUN].med_wall[1] <= 0.060 ? "met" : "NOT MET");
    printf("  render paper 640x480   %6.1fx real time (base %.1fx) [>= 8x]    %s\n",
           render_x, paper_s / fig[T_RENDER].med_wall[0], render_x >= 8.0 ? "met" : "NOT MET");
    printf("  render, cold cache     %6.1fx real time (base %.1fx)\n",
           paper_s / fig[T_RENDER_COLD].med_wall[1], paper_s / fig[T_RENDER_COLD].med_wall[0]);
    printf("  60 s session           %6.1fx real time, base %.1fx: %.2fx base [>= 1.6x]  %s\n",
           r60[1], r60[0], r60[1] / r60[0], r60[1] / r60[0] >= 1.6 ? "met" : "NOT MET");
    if (!quick) {
        double r30[2] = { s30 / fig[T_S30M].med_wall[0], s30 / fig[T_S30M].med_wall[1] };
        printf("  30 min session         %6.1fx real time, base %.1fx: %.2fx base [>= 1.4x]  %s\n",
               r30[1], r30[0], r30[1] / r30[0], r30[1] / r30[0] >= 1.4 ? "met" : "NOT MET");
    }
    rm_rf(root);
    rm_rf(disk);
    return 0;
}
