/*
** kneexo compare — a run directory against a golden log (tests/golden/).
**
**   kneexo compare RUN_DIR GOLDEN_DIR [--tol NAME=ABS[,REL] ...]
**   kneexo compare --write-golden RUN_DIR GOLDEN_DIR [--every N]
**
** Exit 0 when everything is within tolerance, 1 on a mismatch, 2 on bad
** input.  See report/kx_compare.h and tests/golden/README.md.
*/
#include "kx_args.h"
#include "kx_cmd.h"
#include "kx_usage.h"
#include "kx_compare.h"
#include "kx_golden.h"
#include "kx_runread.h"

#include <stdio.h>
#include <string.h>

/* the usage text is kx_usage's (kneexo compare --help) */
static const char usage[] = "usage: kneexo compare RUN_DIR GOLDEN_DIR [--tol NAME=ABS[,REL] ...]\n"
    "       kneexo compare --write-golden RUN_DIR GOLDEN_DIR [--every N]\n"
    "(kneexo compare --help: the tolerances)";

static int write_golden(int argc, char **argv)
{
    const char *pos[2] = { NULL, NULL };
    int npos = 0;
    long every = 10;
    char err[1400];
    for (int i = 0; i < argc; i++) {
        if (!strcmp(argv[i], "--write-golden")) continue;
        if (!strcmp(argv[i], "--every")) {
            if (kx_arg_int("--every", i + 1 < argc ? argv[i + 1] : NULL, 1, 100000, &every,
                           err, sizeof err) != 0)
                return kx_cmd_fail("compare", KX_EXIT_USAGE, err);
            i++;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return kx_cmd_unknown_option("compare", argv[i]);
        } else if (npos < 2) {
            pos[npos++] = argv[i];
        } else {
            return kx_cmd_fail("compare", KX_EXIT_USAGE, "too many arguments");
        }
    }
    if (npos != 2) {
        snprintf(err, sizeof err, "expected RUN_DIR and GOLDEN_DIR\n%s", usage);
        return kx_cmd_fail("compare", KX_EXIT_USAGE, err);
    }
    int gs = kx_golden_write(pos[0], pos[1], (int)every, err, sizeof err);
    if (gs != KX_OK) return kx_cmd_fail("compare", kx_cmd_exit_code(gs), err);
    printf("golden %s written from %s (every %ld samples)\n", pos[1], pos[0], every);
    return kx_cmd_finish_stdout("compare");
}

int kx_cmd_compare(int argc, char **argv)
{
    char err[1400];
    for (int i = 0; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            kx_usage_print(stdout, kx_usage_of("compare"));
            return kx_cmd_finish_stdout("compare");
        }
        if (!strcmp(argv[i], "--write-golden")) return write_golden(argc, argv);
    }
    kx_compare_opts opts = { 0 };
    const char *pos[2] = { NULL, NULL };
    int npos = 0;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--tol")) {
            if (kx_compare_parse_tol(i + 1 < argc ? argv[i + 1] : NULL, &opts, err,
                                     sizeof err) != 0)
                return kx_cmd_fail("compare", KX_EXIT_USAGE, err);
            i++;
        } else if (!strncmp(a, "--tol=", 6)) {
            if (kx_compare_parse_tol(a + 6, &opts, err, sizeof err) != 0)
                return kx_cmd_fail("compare", KX_EXIT_USAGE, err);
        } else if (a[0] == '-' && a[1]) {
            return kx_cmd_unknown_option("compare", a);
        } else if (npos < 2) {
            pos[npos++] = a;
        } else {
            return kx_cmd_fail("compare", KX_EXIT_USAGE, "too many arguments");
        }
    }
    if (npos != 2) {
        snprintf(err, sizeof err, "expected RUN_DIR and GOLDEN_DIR\n%s", usage);
        return kx_cmd_fail("compare", KX_EXIT_USAGE, err);
    }
    kx_run_data run, gold;
    int rs = kx_runread_load(pos[0], &run, err, sizeof err);
    if (rs != KX_OK) return kx_cmd_fail("compare", kx_cmd_exit_code(rs), err);
    if ((rs = kx_runread_load(pos[1], &gold, err, sizeof err)) != KX_OK) {
        kx_runread_free(&run);
        return kx_cmd_fail("compare", kx_cmd_exit_code(rs), err);
    }
    if (run.note[0]) fprintf(stderr, "kneexo compare: note: %s\n", run.note);
    if (gold.note[0]) fprintf(stderr, "kneexo compare: note: %s\n", gold.note);
    kx_compare_report rep;
    int code;
    if (kx_compare_runs(&run, &gold, &opts, &rep, err, sizeof err) != 0) {
        code = kx_cmd_fail("compare", KX_EXIT_USAGE, err);
    } else {
        kx_compare_print(stdout, &run, &gold, &rep);
        code = rep.nmismatch ? KX_EXIT_INTERNAL : KX_EXIT_OK;
        kx_compare_report_free(&rep);
        int io = kx_cmd_finish_stdout("compare");
        if (io != KX_EXIT_OK) code = io;
    }
    kx_runread_free(&run);
    kx_runread_free(&gold);
    return code;
}
