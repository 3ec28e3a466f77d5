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
