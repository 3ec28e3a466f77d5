/*
** kneexo — the command.  Only this file (and app/) prints or exits.
** Exit codes: 0 success, 1 internal failure or failed comparison, 2 bad
** input or usage, 3 a safety stop, 4 an I/O failure.
*/
#include "kx_args.h"
#include "kx_setup.h"
#include "kx_cmd.h"

#include <stdio.h>
#include <string.h>

/* The command table lives here, not in a library, so that programs linking
** the library (tests, benchmarks) pull in only the commands they call. */
static const kx_command commands[] = {
    { "model", kx_cmd_model },
    { "kinematics", kx_cmd_kinematics },
    { "inverse", kx_cmd_inverse },
    { "simulate", kx_cmd_simulate },
    { "run", kx_cmd_run },
    { "validate", kx_cmd_validate },
    { "study", kx_cmd_study },
    { "summary", kx_cmd_summary },
    { "render", kx_cmd_render },
    { "snapshot", kx_cmd_snapshot },
    { "plot", kx_cmd_plot },
    { "live", kx_cmd_live },
    { "compare", kx_cmd_compare },
};

const kx_command *kx_command_find(const char *name)
{
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (!strcmp(commands[i].name, name)) return &commands[i];
    return NULL;
}

static void usage(FILE *f)
{
    fprintf(f,
"usage: kneexo COMMAND [OPTIONS]\n"
"\n"
"commands:\n"
"  model       [--height-m H] [--mass-kg M] [--limb-load] [--json]\n"
"              the mechanism model (geometry, limits, mass properties)\n"
"  kinematics  --knee-deg THETA [--height-m H] [--json]\n"
"              the solved pose for a knee angle\n"
"  inverse     [--cycle-s T] [--knee-range-deg LO HI] [--samples N]\n"
"              [--height-m H] [--mass-kg M] [--limb-load] [--gait NAME]\n"
"              reference inverse dynamics over one steady gait cycle (CSV)\n"
"  simulate    [--cycle-s T] [--cycles N] [--knee-range-deg LO HI]\n"
"              [--height-m H] [--mass-kg M] [--limb-load] [--dt S] [--rate HZ]\n"
"              steady gait on the Bullet model beside the reference (CSV)\n"
"  run         [SESSION.yaml] [--out DIR] [--quiet] [--rate HZ] [--video]\n"
"              [--set KEY=VALUE ...]\n"
"              simulate a session script (default: the paper's case) into a new\n"
"              run directory under DIR (default runs/); --set overrides a key\n"
"              (patient.mass_kg=90, phases[1].speed_kmh=2.5)\n"
"  validate    SESSION.yaml [--set KEY=VALUE ...]   check a script without running it\n"
"  study       STUDY.yaml [--out DIR] [-j N] | --slurm [--partition P] [--time T]\n"
"              [--max-parallel N]   run every variant of a study (studies/README.md)\n"
"  study       summary|collect|status STUDY_DIR   a study's results and progress\n"
"  summary     RUN_DIR           the summary table of a run\n"
"  compare     RUN_DIR GOLDEN_DIR [--tol COLUMN=ABS,REL ...]\n"
"              compare a run with a golden log (exit 1 on a mismatch)\n"
"  render      RUN_DIR [--out FILE.mp4] [--fps 30] [--size 1280x720]\n"
"              [--camera side|front|three-quarter] [--from T] [--to T]\n"
"              render a run to an H.264 MP4\n"
"  snapshot    RUN_DIR --t SECONDS [--out FILE.png]   a still of a run\n"
"  plot        RUN_DIR [--out DIR] [--size WxH] [--format png|svg|both]\n"
"              figures like the paper's (B force, point I, actuator, knee)\n"
"  live        [SESSION.yaml] [--realtime X] | --headless --control FILE|-\n"
"              [--out DIR] [--ramp-s S] | --headless --replay RUN_DIR\n"
"              a session changed as it runs (window, or control commands)\n"
"  version     print the version\n"
"\n"
"exit codes: 0 ok, 1 internal failure, 2 bad input, 3 safety stop, 4 I/O failure\n");
}

int main(int argc, char **argv)
{
    if (argc < 2) { usage(stderr); return KX_EXIT_USAGE; }
    const char *cmd = argv[1];
    if (!strcmp(cmd, "-h") || !strcmp(cmd, "--help") || !strcmp(cmd, "help")) {
        usage(stdout);
        return 0;
    }
    if (!strcmp(cmd, "version") || !strcmp(cmd, "--version")) {
        printf("kneexo %s\n", KX_VERSION);
        return 0;
    }
    const kx_command *c = kx_command_find(cmd);
    if (!c) {
        fprintf(stderr, "kneexo: unknown command '%s'\n", cmd);
        usage(stderr);
        return KX_EXIT_USAGE;
    }
    return c->run(argc - 2, argv + 2);
}
