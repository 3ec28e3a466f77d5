/*
** kneexo — the command.  Only this file (and app/) prints or exits.
** Exit codes: 0 success, 1 internal failure or failed comparison, 2 bad
** input or usage, 3 a stop (safety or operator), 4 an I/O failure.
*/
#include "kx_args.h"
#include "kx_assets.h"
#include "kx_cmd.h"
#include "kx_usage.h"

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
    { "summary", kx_cmd_summary },
    { "render", kx_cmd_render },
    { "snapshot", kx_cmd_snapshot },
    { "plot", kx_cmd_plot },
    { "live", kx_cmd_live },
    { "compare", kx_cmd_compare },
    { "keys", kx_cmd_keys },
    { "report", kx_cmd_report },
};

const kx_command *kx_command_find(const char *name)
{
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (!strcmp(commands[i].name, name)) return &commands[i];
    return NULL;
}

static void usage(FILE *f)
{
    int n;
    const kx_usage *u = kx_usage_all(&n);
    fprintf(f, "usage: kneexo COMMAND [OPTIONS]      (kneexo COMMAND --help for one)\n\n"
               "commands:\n");
    for (int i = 0; i < n; i++) {
        fprintf(f, "  %-11s ", u[i].name);
        /* the synopsis, its later lines indented under the first */
        for (const char *p = u[i].synopsis; *p; p++) {
            fputc(*p, f);
            if (*p == '\n') fputs("       ", f);
        }
        fputs("\n              ", f);
        for (const char *p = u[i].summary; *p; p++) {
            fputc(*p, f);
            if (*p == '\n') fputs("              ", f);
        }
        fputc('\n', f);
    }
    fprintf(f, "  version     print the version\n\n"
               "exit codes: 0 ok, 1 internal failure, 2 bad input, 3 a stop (safety or operator),\n"
               "            4 I/O failure, 130/143 SIGINT/SIGTERM\n");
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
        char near[32] = "";
        int n, best = 3;
        const kx_usage *u = kx_usage_all(&n);
        for (int i = 0; i < n; i++) {
            int d = kx_usage_distance(cmd, u[i].name);
            if (d < best) { best = d; snprintf(near, sizeof near, "%s", u[i].name); }
        }
        if (near[0]) fprintf(stderr, "kneexo: unknown command '%.100s' (did you mean '%s'?)\n",
                             cmd, near);
        else fprintf(stderr, "kneexo: unknown command '%.100s'\n", cmd);
        usage(stderr);
        return KX_EXIT_USAGE;
    }
    /* --help (or -h) anywhere after the command: its usage, never an
    ** argument ("validate --help" is not a file). */
    const kx_usage *cu = kx_usage_of(cmd);
    for (int i = 2; cu && i < argc; i++)
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            kx_usage_print(stdout, cu);
            return kx_cmd_finish_stdout(cmd);
        }
    return c->run(argc - 2, argv + 2);
}
