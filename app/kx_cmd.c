#include "kx_cmd.h"
#include "kx_args.h"

#include <errno.h>
#include <string.h>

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

};

const kx_command *kx_command_find(const char *name)
{
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (!strcmp(commands[i].name, name)) return &commands[i];
    return NULL;
}

int kx_cmd_patient_flag(int argc, char **argv, int *i, kx_patient *p,
                        char *err, size_t errsz)
{
    const char *a = argv[*i];
    const char *v = (*i + 1 < argc) ? argv[*i + 1] : NULL;
    if (!strcmp(a, "--height-m")) {
        if (kx_arg_number(a, v, 1.20, 2.20, &p->height, err, errsz) != 0) return -1;
        (*i)++;
        return 1;
    }
    if (!strcmp(a, "--mass-kg")) {
        if (kx_arg_number(a, v, 30.0, 200.0, &p->mass, err, errsz) != 0) return -1;
        (*i)++;
        return 1;
    }
    if (!strcmp(a, "--limb-load")) {
        p->limb_load = 1;
        return 1;
    }
    return 0;
}

int kx_cmd_fail(const char *cmd, int code, const char *msg)
{
    fprintf(stderr, "kneexo %s: %s\n", cmd, msg);
    return code;
}

int kx_cmd_finish_stdout(const char *cmd)
{
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "kneexo %s: writing the output failed: %s\n", cmd,
                strerror(errno));
        return KX_EXIT_IO;
    }
    return KX_EXIT_OK;
}
