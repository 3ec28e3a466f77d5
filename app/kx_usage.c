#include "kx_usage.h"
#include "kx_base.h"

#include <string.h>

#define PATIENT "[--height-m H] [--mass-kg M] [--limb-load]"

static const kx_usage table[] = {
    { "model", PATIENT " [--json]",
      "the mechanism model (geometry, limits, mass properties)", "" },
    { "kinematics", "--knee-deg THETA " PATIENT " [--json]",
      "the solved pose for a knee angle (degrees)", "" },
    { "inverse", "[--cycle-s T] [--knee-range-deg LO HI] [--samples N]\n"
      "       " PATIENT " [--gait NAME]",
      "reference inverse dynamics over one steady gait cycle (CSV on stdout)",
      "--cycle-s is a script's cycle_s, inside its bounds (kneexo keys).\n" },
    { "simulate", "[--cycle-s T] [--cycles N] [--knee-range-deg LO HI]\n"
      "       " PATIENT " [--dt S] [--rate HZ]",
      "steady gait on the Bullet model beside the reference (CSV on stdout)", "" },
    { "run", "[SESSION.yaml] [--out DIR] [--quiet] [--rate HZ] [--video]\n"
      "       [--set KEY=VALUE ...]",
      "simulate a session script (default: the paper's case) into a new run\n"
      "directory under DIR (default runs/)",
      "The run directory's path is the last line on stdout (with --quiet, the only\n"
      "one: R=$(kneexo run --quiet)); DIR/latest is a symlink to the newest run.\n"
      "--set overrides a script key by its path, checked as if written in the\n"
      "script (patient.mass_kg=90, phases[1].speed_kmh=2.5; studies/README.md).\n" },
    { "validate", "SESSION.yaml ... [--set KEY=VALUE ...]",
      "check scripts without running them (every error of each, up to 20)",
      "With --set (applied to each script) the first error, naming the --set\n"
      "that wrote the value.\n" },
    { "study", "STUDY.yaml [--out DIR] [-j N] [--quiet]\n"
      "       kneexo study STUDY.yaml --slurm [--out DIR] [--partition P] [--time T]\n"
      "       [--max-parallel N]\n"
      "       kneexo study summary|collect|status STUDY_DIR",
      "run every variant of a study as plain runs, N at a time (or as a Slurm job\n"
      "array), into DIR/study.sqlite; a study's results and progress",
      "Resumable: the same command again runs only the variants that did not\n"
      "complete.  The study file and the database: studies/README.md.\n" },
    { "summary", "RUN_DIR", "the summary table of a run", "" },
    { "compare", "RUN_DIR GOLDEN_DIR [--tol NAME=ABS[,REL] ...]\n"
      "       kneexo compare --write-golden RUN_DIR GOLDEN_DIR [--every N]",
      "compare a run with a golden log (exit 1 on a mismatch)",
      "A sample passes when |run - golden| <= ABS + REL*|golden|.  NAME is a column,\n"
      "'events' (event and stop times, s) or 'summary.KEY'.  Defaults by family:\n"
      "  positions *_mm 1e-3 mm + 1e-6 rel   loop errors *loop* 1e-4 mm\n"
      "  angles *_deg 1e-4 deg + 1e-6 rel    *_deg_s 1e-3 + 1e-6   *_deg_s2 1e-2 + 1e-6\n"
      "  forces *_N 1e-3 N + 1e-5 rel        power *_W, work *_J 1e-4 + 1e-5 rel\n"
      "  *_pct 1e-3 + 1e-2 rel   phase, state, counts exact   events 1e-3 s\n"
      "Output: a table per column, then 'MISMATCH NAME ...' per failure and\n"
      "'RESULT: PASS' or 'RESULT: FAIL (N mismatches)'.\n"
      "Exit 0 within tolerance, 1 mismatch, 2 bad input.\n" },
    { "render", "RUN_DIR [--out FILE.mp4] [--fps N] [--size WxH]\n"
      "       [--camera " KX_CAM_NAMES_BAR "] [--from T] [--to T] [--no-leg]\n"
      "       [--no-hud] [--preset P] [--quiet]",
      "render a run to an H.264 MP4", "" },
    { "snapshot", "RUN_DIR --t SECONDS [--out FILE.png] [--size WxH]\n"
      "       [--camera " KX_CAM_NAMES_BAR "] [--no-leg] [--no-hud]",
      "a still of a run", "" },
    { "plot", "RUN_DIR [--out DIR] [--size WxH] [--format png|svg|both]\n"
      "       [--max-points N] [--quiet]",
      "figures like the paper's (B force, point I, actuator, knee)", "" },
    { "live", "[SESSION.yaml] [--realtime X] [--size WxH] [--out DIR] [--ramp-s S]\n"
      "       kneexo live [SESSION.yaml] --headless --control FILE|- [--out DIR]\n"
      "       [--ramp-s S] [--quiet]\n"
      "       kneexo live --headless --replay RUN_DIR [--out DIR] [--quiet]",
      "a session changed as it runs (a window, or control commands)",
      "Control commands, one a line: [at T] speed F | cycle S | range LO HI |\n"
      "pause | resume | stop | end [RAMP_S].  A stop ends the run 'stopped' with\n"
      "the cause 'operator', exit 3.\n" },
    { "report", "RUN_DIR [--out FILE.html] [--quiet]\n"
      "       kneexo report RUN_A RUN_B [...] [--out FILE.html]\n"
      "       kneexo report --patient ID --runs DIR [--out FILE.html]\n"
      "       kneexo report STUDY_DIR [--out FILE.html]",
      "one self-contained HTML page per run, per comparison, per patient, per study", "" },
    { "keys", "[--model] [--markdown]",
      "the session-script keys (sessions/README.md's table), or the model file's (README.md's)",
      "" },
};

const kx_usage *kx_usage_of(const char *cmd)
{
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
        if (!strcmp(table[i].name, cmd)) return &table[i];
    return NULL;
}

const kx_usage *kx_usage_all(int *n)
{
    *n = (int)(sizeof table / sizeof table[0]);
    return table;
}

void kx_usage_print(FILE *f, const kx_usage *u)
{
    fprintf(f, "usage: kneexo %s %s\n\n%s\n", u->name, u->synopsis, u->summary);
    if (u->details[0]) fprintf(f, "\n%s", u->details);
    fprintf(f, "\nexit codes: 0 ok, 1 internal failure, 2 bad input, 3 a stop (safety or\n"
               "operator), 4 I/O failure, 130/143 SIGINT/SIGTERM\n");
}

int kx_usage_distance(const char *a, const char *b)
{
    /* optimal string alignment: insertions, deletions, substitutions and
    ** swaps of two neighbours each count 1 ("--fsp" is 1 from "--fps") */
    enum { N = 64 };
    size_t la = strlen(a), lb = strlen(b);
    if (la > N) la = N;
    if (lb > N) lb = N;
    static int d[N + 1][N + 1];
    for (size_t i = 0; i <= la; i++) d[i][0] = (int)i;
    for (size_t j = 0; j <= lb; j++) d[0][j] = (int)j;
    for (size_t i = 1; i <= la; i++)
        for (size_t j = 1; j <= lb; j++) {
            int best = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
            if (d[i - 1][j] + 1 < best) best = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < best) best = d[i][j - 1] + 1;
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
                d[i - 2][j - 2] + 1 < best)
                best = d[i - 2][j - 2] + 1;
            d[i][j] = best;
        }
    return d[la][lb];
}

const char *kx_usage_suggest(const char *cmd, const char *arg, char *buf, size_t bufsz)
{
    const kx_usage *u = kx_usage_of(cmd);
    buf[0] = 0;
    if (!u || bufsz == 0) return buf;
    /* the flag part of arg: "--out=x" is matched as "--out" */
    char want[65];
    size_t n = strcspn(arg, "=");
    if (n >= sizeof want) return buf;
    memcpy(want, arg, n);
    want[n] = 0;
    int best = 1 << 30;
    const char *texts[2] = { u->synopsis, u->details };
    for (int k = 0; k < 2; k++) {
        const char *p = texts[k];
        while ((p = strstr(p, "--")) != NULL) {
            char flag[65];
            size_t m = 0;
            while (m + 1 < sizeof flag && (p[m] == '-' || (p[m] >= 'a' && p[m] <= 'z') ||
                                            (p[m] >= '0' && p[m] <= '9')))
                flag[m] = p[m], m++;
            flag[m] = 0;
            p += m ? m : 2;
            if (m < 3) continue;
            int d = kx_usage_distance(want, flag);
            int limit = strlen(flag) <= 5 ? 1 : 2;
            /* a prefix of a flag is a match too ("--qui" for "--quiet") */
            if (strlen(want) >= 4 && !strncmp(flag, want, strlen(want))) d = 1;
            if (d <= limit && d < best) {
                best = d;
                snprintf(buf, bufsz, "%s", flag);
            }
        }
    }
    return buf;
}
