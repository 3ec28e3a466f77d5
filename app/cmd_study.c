/*
** kneexo study STUDY.yaml [--out DIR] [-j N] [--quiet]
** kneexo study STUDY.yaml --slurm [--partition P] [--time T] [--max-parallel N]
** kneexo study summary|collect|status STUDY_DIR
**
** Every variant is a plain `kneexo run BASE --set ... --out DIR/vNNNNNN
** --quiet` child process (its output in child.log, its exit status in
** exit_code); this process runs N at a time and is the only writer of
** DIR/study.sqlite (studies/README.md).
*/
#define _GNU_SOURCE
#include "kx_args.h"
#include "kx_clock.h"
#include "kx_cmd.h"
#include "kx_file.h"
#include "kx_path.h"
#include "kx_session_set.h"
#include "kx_study.h"
#include "kx_studydb.h"

#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* Messages and paths here are built from folders the study already created
** (realpath'd, under PATH_MAX) and argument strings kx_override_parse
** bounded; gcc cannot see those bounds. */
#pragma GCC diagnostic ignored "-Wformat-truncation"

#define MAX_JOBS 256

static volatile sig_atomic_t got_signal;
static void on_signal(int sig) { got_signal = sig; }

static int rm_entry(const char *p, const struct stat *sb, int type, struct FTW *f)
{
    (void)sb; (void)type; (void)f;
    return remove(p);
}

/* Removes a variant's earlier, unfinished attempt (its folder). */
static void clear_dir(const char *p)
{
    struct stat sb;
    if (lstat(p, &sb) == 0) nftw(p, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
}

/* DIR/NAME replaced atomically by text (kx_file.h: a temporary of its own
** beside it, renamed over it); KX_OK, or the status with "PATH: reason". */
static int write_file(const char *dir, const char *name, const char *text, char *err,
                      size_t errsz)
{
    char fin[4200];
    if (kx_path_fmt(fin, sizeof fin, err, errsz, "%s/%s", dir, name) != KX_OK) return KX_IO;
    return kx_file_write_atomic(fin, text, strlen(text), 0, err, errsz);
}

static void self_exe(char *buf, size_t bufsz)
{
    ssize_t n = readlink("/proc/self/exe", buf, bufsz - 1);
    if (n <= 0) snprintf(buf, bufsz, "kneexo");
    else buf[n] = 0;
}

static void fmt_time(double s, char *buf, size_t n)
{
    if (!(s >= 0) || s > 1e7) { snprintf(buf, n, "--"); return; }
    long t = (long)(s + 0.5);
    if (t >= 3600) snprintf(buf, n, "%ldh%02ldm", t / 3600, t / 60 % 60);
    else if (t >= 60) snprintf(buf, n, "%ldm%02lds", t / 60, t % 60);
    else snprintf(buf, n, "%lds", t);
}

/* ---- checks before anything runs ---- */

/* A level's value as a number, if it is one. */
static int num_of(const char *t, double *v)
{
    char *end;
    *v = strtod(t, &end);
    return *t && !*end && strcspn(t, "xXnN") == strlen(t);
}

/* The levels of a factor that need a check: the extremes of each key when
** every level is a number (bounds are intervals), else every level. */
static size_t levels_to_check(const kx_study_factor *f, size_t *out, size_t cap)
{
    size_t n = 0;
    for (int k = 0; k < f->nkeys; k++) {
        size_t lo = 0, hi = 0;
        double vlo = 0, vhi = 0, x;
        for (size_t l = 0; l < f->nlev; l++) {
            if (!num_of(f->text[l * (size_t)f->nkeys + (size_t)k], &x)) {
                for (size_t j = 0; j < f->nlev && j < cap; j++) out[j] = j;
                return f->nlev < cap ? f->nlev : cap;
            }
            if (l == 0 || x < vlo) { vlo = x; lo = l; }
            if (l == 0 || x > vhi) { vhi = x; hi = l; }
        }
        size_t c[2] = { lo, hi };
        for (int i = 0; i < 2; i++) {
            int seen = 0;
            for (size_t j = 0; j < n; j++) seen |= out[j] == c[i];
            if (!seen && n < cap) out[n++] = c[i];
        }
    }
    return n;
}

/* One level of a factor on the base: its overrides, checked in full (the
** session prepared as a run would) or against the keys' bounds only. */
static int check_level(const kx_study *st, int i, size_t l, int full, char *err, size_t errsz)
{
    const kx_study_factor *f = &st->f[i];
    kx_override ov[2];
    kx_session s;
    char e[2048];
    for (int k = 0; k < f->nkeys; k++) {
        snprintf(ov[k].path, sizeof ov[k].path, "%s", f->key[k]);
        snprintf(ov[k].value, sizeof ov[k].value, "%s", f->text[l * (size_t)f->nkeys + (size_t)k]);
    }
    int rc = full ? kx_session_load_set(st->base, ov, f->nkeys, &s, e, sizeof e)
                  : kx_session_check_set(st->base, ov, f->nkeys, &s, e, sizeof e);
    kx_session_free(&s);
    if (rc != 0)
        snprintf(err, errsz, "%s: factor %d (%s), level %zu: %s", f->where, i + 1, f->key[0],
                 l + 1, e);
    return rc;
}

/* The base script, then every level of every factor on the base: each value
** against its key's bounds (the script parsed with it, as if written there),
** and the full check (model, patient scaling, the design's linkage, the
** script's checks against the model) of the extremes of numeric factors and
** of every level of the others.  A level in between is checked in full when
** its variant starts (a design: level whose linkage does not assemble, drops
** a transmission angle or interferes is refused there, recorded with its
** reason). */
static int check_study(const kx_study *st, int quiet, char *err, size_t errsz)
{
    kx_session s;
    char e[2048];
    int rc = kx_session_load(st->base, &s, e, sizeof e);
    if (rc != KX_OK) {
        kx_session_free(&s);
        snprintf(err, errsz, "%s: the base session: %s", st->path, e);
        return rc;
    }
    kx_session_free(&s);
    size_t checked = 0, total = 0;
    size_t *lv = NULL;
    unsigned char *full = NULL;
    for (int i = 0; i < st->nf; i++) {
        const kx_study_factor *f = &st->f[i];
        total += f->nlev;
        free(lv);
        free(full);
        lv = malloc((f->nlev + 4) * sizeof *lv);
        full = calloc(f->nlev + 1, 1);
        if (!lv || !full) {
            free(lv);
            free(full);
            snprintf(err, errsz, "out of memory");
            return KX_INTERNAL;
        }
        size_t nl = levels_to_check(f, lv, f->nlev + 4);
        for (size_t j = 0; j < nl; j++) {
            if ((rc = check_level(st, i, lv[j], 1, err, errsz)) != KX_OK) {
                free(lv);
                free(full);
                return rc;
            }
            full[lv[j]] = 1;
            checked++;
        }
        for (size_t l = 0; l < f->nlev; l++)
            if (!full[l] && (rc = check_level(st, i, l, 0, err, errsz)) != KX_OK) {
                free(lv);
                free(full);
                return rc;
            }
    }
    free(lv);
    free(full);
    if (!quiet)
        fprintf(stderr, "kneexo study: '%s': base valid, %zu factor levels within their keys' "
                "bounds (%zu checked in full: the extremes of numeric factors, every level of "
                "the others); %zu variant%s\n", st->name, total, checked,
                st->nvariants, st->nvariants == 1 ? "" : "s");
    return 0;
}

/* ---- local runs ---- */

typedef struct job { pid_t pid; size_t v; double t0; } job;

static pid_t start_variant(const char *exe, const kx_study *st, const char *dir, size_t v,
                           char *err, size_t errsz)
{
    static kx_override ov[2 * KX_STUDY_MAX_FACTORS];
    static char sets[2 * KX_STUDY_MAX_FACTORS][KX_OVERRIDE_PATH_MAX + KX_OVERRIDE_VALUE_MAX + 2];
    char vdir[2200], log[2300];
    kx_studydb_variant_dir(dir, v, vdir, sizeof vdir);
    clear_dir(vdir);
    if (mkdir(vdir, 0777) != 0) {
        snprintf(err, errsz, "%s: %s", vdir, strerror(errno));
        return -1;
    }
    int n = kx_study_variant(st, v, ov);
    char *argv[8 + 4 * KX_STUDY_MAX_FACTORS];
    int a = 0;
    argv[a++] = (char *)exe;
    argv[a++] = "run";
    argv[a++] = (char *)st->base;
    for (int i = 0; i < n; i++) {
        snprintf(sets[i], sizeof sets[i], "%s=%s", ov[i].path, ov[i].value);
        argv[a++] = "--set";
        argv[a++] = sets[i];
    }
    argv[a++] = "--out";
    argv[a++] = vdir;
    argv[a++] = "--quiet";
    argv[a] = NULL;
    snprintf(log, sizeof log, "%s/child.log", vdir);
    int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) {
        snprintf(err, errsz, "%s: %s", log, strerror(errno));
        return -1;
    }
    pid_t pid = fork();
    if (pid < 0) {
        close(fd);
        snprintf(err, errsz, "fork: %s", strerror(errno));
        return -1;
    }
    if (pid == 0) {
        sigset_t none;
        sigemptyset(&none);
        sigprocmask(SIG_SETMASK, &none, NULL);
        signal(SIGINT, SIG_DFL);
        signal(SIGTERM, SIG_DFL);
        int nul = open("/dev/null", O_RDONLY);
        if (nul >= 0) dup2(nul, 0);
        dup2(fd, 1);
        dup2(fd, 2);
        execv(exe, argv);
        fprintf(stderr, "kneexo study: cannot start %s: %s\n", exe, strerror(errno));
        _exit(127);
    }
    close(fd);
    return pid;
}

typedef struct progress {
    int tty, quiet;
    size_t total, done, failed, todo, finished_here;
    int running;
    double t0;
} progress;

static void draw(const progress *p, int final)
{
    if (p->quiet || !p->tty) return;
    double el = kx_clock_s() - p->t0;
    size_t left = p->todo - p->finished_here;
    double eta = p->finished_here ? el / (double)p->finished_here * (double)left : -1;
    char e1[32], e2[32];
    fmt_time(el, e1, sizeof e1);
    fmt_time(final ? 0 : eta, e2, sizeof e2);
    int w = 30, nb = p->total ? (int)((double)w * (double)(p->done + p->failed) / (double)p->total) : w;
    char bar[40];
    for (int i = 0; i < w; i++) bar[i] = i < nb ? '#' : '.';
    bar[w] = 0;
    fprintf(stderr, "\r[%s] %zu/%zu done  %d running  %zu failed  %s  ETA %s ", bar,
            p->done, p->total, p->running, p->failed, e1, e2);
    if (final) fputc('\n', stderr);
    fflush(stderr);
}

static int run_local(const kx_study *st, const char *dir, kx_studydb *db, int jobs,
                     int quiet, char *err, size_t errsz)
{
    size_t n = st->nvariants;
    unsigned char *final = calloc(n + 1, 1);
    size_t *todo = malloc((n + 1) * sizeof *todo);
    if (!final || !todo) {
        free(final);
        free(todo);
        snprintf(err, errsz, "out of memory");
        return KX_EXIT_INTERNAL;
    }
    if (kx_studydb_final(db, final, err, errsz)) { free(final); free(todo); return KX_EXIT_IO; }
    progress p = { isatty(2), quiet, n, 0, 0, 0, 0, 0, kx_clock_s() };
    size_t nt = 0;
    for (size_t v = 1; v <= n; v++) {
        int state = kx_studydb_state(dir, v);
        if (state == KX_VARIANT_FINAL) {
            if (!final[v]) {           /* finished but not collected (a crash) */
                char stt[32];
                if (kx_studydb_collect(db, v, &state, stt, err, errsz)) {
                    free(final); free(todo);
                    return KX_EXIT_IO;
                }
            }
            p.done++;
        } else {
            todo[nt++] = v;
        }
    }
    p.todo = nt;
    if (!quiet && p.done)
        fprintf(stderr, "kneexo study: %zu variant%s already complete, %zu to run\n", p.done,
                p.done == 1 ? "" : "s", nt);
    char exe[PATH_MAX];
    self_exe(exe, sizeof exe);
    struct sigaction sa, old_int, old_term;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
    /* children's ends wake the loop at once (SIGCHLD blocked, waited for) */
    sigset_t chld, oldmask;
    sigemptyset(&chld);
    sigaddset(&chld, SIGCHLD);
    sigprocmask(SIG_BLOCK, &chld, &oldmask);
    job running[MAX_JOBS];
    int nr = 0, rc = KX_EXIT_OK;
    size_t next = 0;
    double last_draw = 0;
    while ((next < nt || nr > 0) && rc == KX_EXIT_OK) {
        while (!got_signal && nr < jobs && next < nt) {
            size_t v = todo[next++];
            pid_t pid = start_variant(exe, st, dir, v, err, errsz);
            if (pid < 0) { rc = KX_EXIT_IO; break; }
            running[nr].pid = pid;
            running[nr].v = v;
            running[nr].t0 = kx_clock_s();
            nr++;
        }
        p.running = nr;
        if (got_signal) break;
        int status;
        pid_t w = waitpid(-1, &status, WNOHANG);
        if (w == 0) {
            double now = kx_clock_s();
            if (now - last_draw > 0.5) { draw(&p, 0); last_draw = now; }
            struct timespec ts = { 0, 500 * 1000 * 1000 };   /* redraw at least 2/s */
            sigtimedwait(&chld, NULL, &ts);
            continue;
        }
        if (w < 0) {
            if (errno == EINTR) continue;
            snprintf(err, errsz, "waitpid: %s", strerror(errno));
            rc = KX_EXIT_INTERNAL;
            break;
        }
        int k;
        for (k = 0; k < nr && running[k].pid != w; k++) {}
        if (k == nr) continue;
        size_t v = running[k].v;
        running[k] = running[--nr];
        int code = WIFEXITED(status) ? WEXITSTATUS(status)
                 : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : 1;
        char vdir[2200], num[16], stt[32];
        kx_studydb_variant_dir(dir, v, vdir, sizeof vdir);
        snprintf(num, sizeof num, "%d\n", code);
        if (write_file(vdir, "exit_code", num, err, errsz) != KX_OK) {
            rc = KX_EXIT_IO;
            break;
        }
        int state;
        if (kx_studydb_collect(db, v, &state, stt, err, errsz)) { rc = KX_EXIT_IO; break; }
        p.finished_here++;
        if (state == KX_VARIANT_FINAL) p.done++;
        else p.failed++;
        p.running = nr;
        if (!quiet && !p.tty)
            fprintf(stderr, "kneexo study: v%06zu %s (%zu/%zu done, %zu failed)\n", v, stt,
                    p.done, p.total, p.failed);
        draw(&p, 0);
        last_draw = kx_clock_s();
    }
    /* Interrupted (or an I/O failure): stop the children, reap them, record them. */
    if (nr > 0) {
        for (int k = 0; k < nr; k++) kill(running[k].pid, got_signal ? got_signal : SIGTERM);
        for (int k = 0; k < nr; k++) {
            int status;
            while (waitpid(running[k].pid, &status, 0) < 0 && errno == EINTR) {}
            int code = WIFEXITED(status) ? WEXITSTATUS(status)
                     : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : 1;
            char vdir[2200], num[16], stt[32], e2[512];
            kx_studydb_variant_dir(dir, running[k].v, vdir, sizeof vdir);
            snprintf(num, sizeof num, "%d\n", code);
            int state;
            if (write_file(vdir, "exit_code", num, e2, sizeof e2) == KX_OK)
                kx_studydb_collect(db, running[k].v, &state, stt, e2, sizeof e2);
        }
        nr = 0;
    }
    p.running = 0;
    draw(&p, 1);
    sigprocmask(SIG_SETMASK, &oldmask, NULL);
    sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);
    free(final);
    free(todo);
    if (got_signal) {
        fprintf(stderr, "kneexo study: interrupted: %zu of %zu variants done; run the same "
                "command again to run the rest\n", p.done, p.total);
        return got_signal == SIGTERM ? 143 : 130;
    }
    if (rc != KX_EXIT_OK) return rc;
    if (!quiet)
        fprintf(stderr, "kneexo study: %zu complete or stopped, %zu failed of %zu; %s/study.sqlite\n",
                p.done, p.failed, p.total, dir);
    if (p.failed) {
        snprintf(err, errsz, "%zu variant%s failed or refused (reasons: kneexo study summary %s, "
                 "or the runs table)", p.failed, p.failed == 1 ? "" : "s", dir);
        return KX_EXIT_INTERNAL;
    }
    return KX_EXIT_OK;
}

/* ---- Slurm ---- */

/* 'text' with single quotes escaped, for sh. */
static void sh_quote(FILE *f, const char *s)
{
    fputc('\'', f);
    for (; *s; s++) {
        if (*s == '\'') fputs("'\\''", f);
        else fputc(*s, f);
    }
    fputc('\'', f);
}

static int run_cmd_capture(char *const argv[], char *out, size_t outsz, char *err, size_t errsz)
{
    int pfd[2];
    if (pipe(pfd) != 0) { snprintf(err, errsz, "pipe: %s", strerror(errno)); return -1; }
    pid_t pid = fork();
    if (pid < 0) { snprintf(err, errsz, "fork: %s", strerror(errno)); return -1; }
    if (pid == 0) {
        close(pfd[0]);
        dup2(pfd[1], 1);
        dup2(pfd[1], 2);
        execvp(argv[0], argv);
        fprintf(stderr, "cannot run %s: %s\n", argv[0], strerror(errno));
        _exit(127);
    }
    close(pfd[1]);
    size_t n = 0;
    ssize_t r;
    while ((r = read(pfd[0], out + n, outsz - 1 - n)) > 0 || (r < 0 && errno == EINTR))
        if (r > 0) { n += (size_t)r; if (n + 1 >= outsz) break; }
    out[n] = 0;
    close(pfd[0]);
    int st;
    while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {}
    while (n && (out[n - 1] == '\n' || out[n - 1] == ' ')) out[--n] = 0;
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
        snprintf(err, errsz, "%s failed: %s", argv[0], out);
        return -1;
    }
    return 0;
}

static int run_slurm(const kx_study *st, const char *dir, kx_studydb *db, const char *part,
                     const char *tlimit, long maxpar, char *err, size_t errsz)
{
    size_t n = st->nvariants;
    char adir[PATH_MAX], abase[PATH_MAX], exe[PATH_MAX], sdir[PATH_MAX + 16];
    kx_studydb_close(db);   /* the collect job writes the database, not this process */
    if (!realpath(dir, adir) || !realpath(st->base, abase)) {
        snprintf(err, errsz, "%s: %s", dir, strerror(errno));
        return KX_EXIT_IO;
    }
    self_exe(exe, sizeof exe);
    unsigned char *final = calloc(n + 1, 1);
    size_t *todo = malloc((n + 1) * sizeof *todo);
    if (!final || !todo) { free(final); free(todo); return KX_EXIT_INTERNAL; }
    size_t nt = 0;
    for (size_t v = 1; v <= n; v++)
        if (kx_studydb_state(dir, v) != KX_VARIANT_FINAL) todo[nt++] = v;
    free(final);
    if (nt == 0) {
        free(todo);
        printf("every variant is complete; nothing to submit (kneexo study collect %s)\n", dir);
        return KX_EXIT_OK;
    }
    /* at most 1000 tasks (Slurm's default MaxArraySize is 1001) */
    size_t ntasks = nt < 1000 ? nt : 1000;
    size_t per = (nt + ntasks - 1) / ntasks;
    ntasks = (nt + per - 1) / per;
    snprintf(sdir, sizeof sdir, "%s/slurm", adir);
    if (mkdir(sdir, 0777) != 0 && errno != EEXIST) {
        free(todo);
        snprintf(err, errsz, "%s: %s", sdir, strerror(errno));
        return KX_EXIT_IO;
    }
    static kx_override ov[2 * KX_STUDY_MAX_FACTORS];
    for (size_t t = 0; t < ntasks; t++) {
        char p[PATH_MAX + 64];
        snprintf(p, sizeof p, "%s/chunk_%zu.sh", sdir, t);
        FILE *f = fopen(p, "w");
        if (!f) { free(todo); snprintf(err, errsz, "%s: %s", p, strerror(errno)); return KX_EXIT_IO; }
        fprintf(f, "#!/bin/sh\n# kneexo study '%s': task %zu of %zu, plain kneexo runs.\n", st->name,
                t, ntasks);
        fprintf(f, "KX=");
        sh_quote(f, exe);
        fprintf(f, "\nBASE=");
        sh_quote(f, abase);
        fprintf(f, "\nOUT=");
        sh_quote(f, adir);
        fprintf(f, "\nrun() {\n  d=\"$OUT/$1\"; shift\n"
                   "  if [ -f \"$d/exit_code\" ] && grep -qx '[03]' \"$d/exit_code\"; then return 0; fi\n"
                   "  rm -rf \"$d\" && mkdir -p \"$d\" || return 1\n"
                   "  \"$KX\" run \"$BASE\" \"$@\" --out \"$d\" --quiet >\"$d/child.log\" 2>&1 </dev/null\n"
                   "  rc=$?; t=$(mktemp \"$d/.exit_code.XXXXXX\") && echo $rc >\"$t\" &&\n"
                   "    mv -f \"$t\" \"$d/exit_code\"\n}\n");
        for (size_t i = t * per; i < nt && i < (t + 1) * per; i++) {
            size_t v = todo[i];
            int k = kx_study_variant(st, v, ov);
            fprintf(f, "run v%06zu", v);
            for (int j = 0; j < k; j++) {
                char a[KX_OVERRIDE_PATH_MAX + KX_OVERRIDE_VALUE_MAX + 2];
                snprintf(a, sizeof a, "%s=%s", ov[j].path, ov[j].value);
                fputs(" --set ", f);
                sh_quote(f, a);
            }
            fputc('\n', f);
        }
        if (fclose(f) != 0) { free(todo); snprintf(err, errsz, "%s: write failed", p); return KX_EXIT_IO; }
    }
    free(todo);
    char arr[PATH_MAX + 64];
    snprintf(arr, sizeof arr, "%s/array.sh", sdir);
    FILE *f = fopen(arr, "w");
    if (!f) { snprintf(err, errsz, "%s: %s", arr, strerror(errno)); return KX_EXIT_IO; }
    fprintf(f, "#!/bin/sh\nexec sh \"%s/chunk_${SLURM_ARRAY_TASK_ID}.sh\"\n", sdir);
    fclose(f);
    char range[64], outopt[PATH_MAX + 32], partopt[200], timeopt[100], jobname[200];
    if (maxpar > 0) snprintf(range, sizeof range, "--array=0-%zu%%%ld", ntasks - 1, maxpar);
    else snprintf(range, sizeof range, "--array=0-%zu", ntasks - 1);
    snprintf(outopt, sizeof outopt, "--output=%s/task_%%a.log", sdir);
    snprintf(jobname, sizeof jobname, "--job-name=kx-%s", st->name);
    for (char *c = jobname; *c; c++) if (*c == ' ') *c = '_';
    char *av[16];
    int a = 0;
    av[a++] = "sbatch";
    av[a++] = "--parsable";
    av[a++] = range;
    av[a++] = outopt;
    av[a++] = jobname;
    if (part) { snprintf(partopt, sizeof partopt, "--partition=%s", part); av[a++] = partopt; }
    if (tlimit) { snprintf(timeopt, sizeof timeopt, "--time=%s", tlimit); av[a++] = timeopt; }
    av[a++] = arr;
    av[a] = NULL;
    char jid[256], jid2[256];
    if (run_cmd_capture(av, jid, sizeof jid, err, errsz) != 0) return KX_EXIT_IO;
    char *semi = strchr(jid, ';');
    if (semi) *semi = 0;
    char dep[300], wrap[PATH_MAX * 2 + 64], cout[PATH_MAX + 32];
    snprintf(dep, sizeof dep, "--dependency=afterany:%s", jid);
    snprintf(cout, sizeof cout, "--output=%s/collect.log", sdir);
    snprintf(wrap, sizeof wrap, "--wrap=exec '%s' study collect '%s'", exe, adir);
    a = 0;
    av[a++] = "sbatch";
    av[a++] = "--parsable";
    av[a++] = dep;
    av[a++] = cout;
    av[a++] = jobname;
    if (part) av[a++] = partopt;
    av[a++] = wrap;
    av[a] = NULL;
    if (run_cmd_capture(av, jid2, sizeof jid2, err, errsz) != 0) return KX_EXIT_IO;
    semi = strchr(jid2, ';');
    if (semi) *semi = 0;
    char jobs[600];
    snprintf(jobs, sizeof jobs, "%s %s\n", jid, jid2);
    if (write_file(sdir, "jobs", jobs, err, errsz) != KX_OK) return KX_EXIT_IO;
    printf("submitted job array %s (%zu task%s, %zu variant%s) and collect job %s; "
           "progress: kneexo study status %s\n", jid, ntasks, ntasks == 1 ? "" : "s", nt,
           nt == 1 ? "" : "s", jid2, dir);
    return KX_EXIT_OK;
}

/* ---- subcommands on a study folder ---- */

static int cmd_summary(const char *dir)
{
    kx_studydb *db;
    char err[2048];
    int st = kx_studydb_open_dir(dir, 0, &db, err, sizeof err);
    if (st != KX_OK)
        return kx_cmd_fail("study summary", kx_cmd_exit_code(st), err);
    int rc = kx_studydb_print_summary(db, stdout, err, sizeof err);
    kx_studydb_close(db);
    if (rc) return kx_cmd_fail("study summary", KX_EXIT_IO, err);
    return kx_cmd_finish_stdout("study summary");
}

static int cmd_collect(const char *dir)
{
    kx_studydb *db;
    char err[2048];
    int st = kx_studydb_open_dir(dir, 1, &db, err, sizeof err);
    if (st != KX_OK)
        return kx_cmd_fail("study collect", kx_cmd_exit_code(st), err);
    size_t n = kx_studydb_nvariants(db), fin = 0, failed = 0, pending = 0;
    for (size_t v = 1; v <= n; v++) {
        int state;
        char stt[32];
        if (kx_studydb_collect(db, v, &state, stt, err, sizeof err)) {
            kx_studydb_close(db);
            return kx_cmd_fail("study collect", KX_EXIT_IO, err);
        }
        if (state == KX_VARIANT_FINAL) fin++;
        else if (!strcmp(stt, "pending")) pending++;
        else failed++;
    }
    kx_studydb_close(db);
    printf("collected %zu variants: %zu complete or stopped, %zu failed, %zu not run\n", n, fin,
           failed, pending);
    return kx_cmd_finish_stdout("study collect");
}

static int cmd_status(const char *dir)
{
    kx_studydb *db;
    char err[2048];
    int st = kx_studydb_open_dir(dir, 0, &db, err, sizeof err);
    if (st != KX_OK)
        return kx_cmd_fail("study status", kx_cmd_exit_code(st), err);
    size_t n = kx_studydb_nvariants(db), fin = 0, failed = 0, started = 0, pending = 0;
    size_t c = 0, s = 0, f = 0;
    kx_studydb_counts(db, &c, &s, &f, err, sizeof err);
    kx_studydb_close(db);
    for (size_t v = 1; v <= n; v++) {
        int st = kx_studydb_state(dir, v);
        if (st == KX_VARIANT_FINAL) fin++;
        else if (st == KX_VARIANT_FAILED) failed++;
        else {
            char vd[2200];
            struct stat sb;
            kx_studydb_variant_dir(dir, v, vd, sizeof vd);
            if (stat(vd, &sb) == 0) started++;
            else pending++;
        }
    }
    printf("%zu variants: %zu complete or stopped, %zu failed, %zu running or interrupted, "
           "%zu not started; in study.sqlite: %zu\n", n, fin, failed, started, pending,
           c + s + f);
    char jp[2300];
    snprintf(jp, sizeof jp, "%s/slurm/jobs", dir);
    FILE *jf = fopen(jp, "r");
    if (jf) {
        char a[128] = "", b[128] = "";
        if (fscanf(jf, "%127s %127s", a, b) == 2) {
            char ids[300], out[8192], e2[8400];
            snprintf(ids, sizeof ids, "--jobs=%s,%s", a, b);
            char *av[] = { "squeue", "-h", ids, "-o", "%i %T", NULL };
            if (run_cmd_capture(av, out, sizeof out, e2, sizeof e2) == 0) {
                size_t pend = 0, run = 0;
                int coll = 0;
                for (char *l = strtok(out, "\n"); l; l = strtok(NULL, "\n")) {
                    if (!strncmp(l, b, strlen(b)) && l[strlen(b)] == ' ') { coll = 1; continue; }
                    if (strstr(l, "RUNNING")) run++;
                    else if (strstr(l, "PENDING")) pend++;
                }
                printf("slurm: array %s: %zu task%s running, %zu pending; collect job %s %s\n",
                       a, run, run == 1 ? "" : "s", pend, b, coll ? "queued" : "finished");
            } else {
                printf("slurm: squeue failed: %s\n", e2);
            }
        }
        fclose(jf);
    }
    return kx_cmd_finish_stdout("study status");
}

static const char usage[] =
    "usage: kneexo study STUDY.yaml [--out DIR] [-j N] [--quiet]\n"
    "       kneexo study STUDY.yaml --slurm [--out DIR] [--partition P] [--time T] [--max-parallel N]\n"
    "       kneexo study summary|collect|status STUDY_DIR";

int kx_cmd_study(int argc, char **argv)
{
    if (argc >= 1 && (!strcmp(argv[0], "summary") || !strcmp(argv[0], "collect") ||
                      !strcmp(argv[0], "status"))) {
        if (argc != 2) return kx_cmd_fail("study", KX_EXIT_USAGE, usage);
        if (!strcmp(argv[0], "summary")) return cmd_summary(argv[1]);
        if (!strcmp(argv[0], "collect")) return cmd_collect(argv[1]);
        return cmd_status(argv[1]);
    }
    const char *path = NULL, *out = NULL, *part = NULL, *tlimit = NULL;
    long jobs = 1, maxpar = 0;
    int quiet = 0, slurm = 0;
    char err[4096];
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--out") || !strcmp(a, "--partition") || !strcmp(a, "--time")) {
            if (!v || !*v) {
                snprintf(err, sizeof err, "%s: missing value", a);
                return kx_cmd_fail("study", KX_EXIT_USAGE, err);
            }
            if (!strcmp(a, "--out")) out = v;
            else if (!strcmp(a, "--partition")) part = v;
            else tlimit = v;
            i++;
        } else if (!strcmp(a, "-j") || !strcmp(a, "--max-parallel")) {
            long *dst = !strcmp(a, "-j") ? &jobs : &maxpar;
            if (kx_arg_int(a, v, 1, MAX_JOBS, dst, err, sizeof err) != 0)
                return kx_cmd_fail("study", KX_EXIT_USAGE, err);
            i++;
        } else if (!strcmp(a, "--quiet")) {
            quiet = 1;
        } else if (!strcmp(a, "--slurm")) {
            slurm = 1;
        } else if (a[0] == '-' && a[1]) {
            return kx_cmd_unknown_option("study", a);
        } else if (!path) {
            path = a;
        } else {
            return kx_cmd_fail("study", KX_EXIT_USAGE, usage);
        }
    }
    if (!path) return kx_cmd_fail("study", KX_EXIT_USAGE, usage);
    if (!slurm && (part || tlimit || maxpar))
        return kx_cmd_fail("study", KX_EXIT_USAGE, "--partition, --time and --max-parallel "
                           "need --slurm");
    static kx_study st;
    int lst = kx_study_load(path, &st, err, sizeof err);
    if (lst != KX_OK) {
        kx_study_free(&st);
        return kx_cmd_fail("study", kx_cmd_exit_code(lst), err);
    }
    char defout[1200];
    if (!out) {   /* runs/<study file name without .yaml> */
        const char *b = strrchr(path, '/');
        b = b ? b + 1 : path;
        size_t l = strlen(b);
        if (l > 5 && !strcmp(b + l - 5, ".yaml")) l -= 5;
        if (mkdir("runs", 0777) != 0 && errno != EEXIST) {
            kx_study_free(&st);
            snprintf(err, sizeof err, "runs: %s", strerror(errno));
            return kx_cmd_fail("study", KX_EXIT_IO, err);
        }
        snprintf(defout, sizeof defout, "runs/%.*s", (int)l, b);
        out = defout;
    }
    int cst = check_study(&st, quiet, err, sizeof err);
    if (cst != KX_OK) {
        kx_study_free(&st);
        return kx_cmd_fail("study", kx_cmd_exit_code(cst), err);
    }
    kx_studydb *db;
    int ost = kx_studydb_open(out, &st, &db, err, sizeof err);
    if (ost != KX_OK) {
        kx_study_free(&st);
        return kx_cmd_fail("study", kx_cmd_exit_code(ost), err);
    }
    int rc;
    if (slurm) {
        rc = run_slurm(&st, out, db, part, tlimit, maxpar, err, sizeof err);   /* closes db */
    } else {
        rc = run_local(&st, out, db, (int)jobs, quiet, err, sizeof err);
        kx_studydb_close(db);
    }
    kx_study_free(&st);
    if (rc != KX_EXIT_OK && rc != 130 && rc != 143) return kx_cmd_fail("study", rc, err);
    if (rc != KX_EXIT_OK) return rc;
    return kx_cmd_finish_stdout("study");
}
