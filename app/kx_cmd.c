#include "kx_cmd.h"
#include "kx_args.h"
#include "kx_usage.h"
#include "kx_bounds.h"

#include <errno.h>
#include <string.h>

int kx_cmd_patient_flag(int argc, char **argv, int *i, kx_patient *p,
                        char *err, size_t errsz)
{
    const char *a = argv[*i];
    const char *v = (*i + 1 < argc) ? argv[*i + 1] : NULL;
    if (!strcmp(a, "--height-m")) {
        if (kx_arg_bound(a, v, KX_BOUND_HEIGHT_M, &p->height, err, errsz) != 0) return -1;
        (*i)++;
        return 1;
    }
    if (!strcmp(a, "--mass-kg")) {
        if (kx_arg_bound(a, v, KX_BOUND_MASS_KG, &p->mass, err, errsz) != 0) return -1;
        (*i)++;
        return 1;
    }
    if (!strcmp(a, "--limb-load")) {
        p->limb_load = 1;
        return 1;
    }
    return 0;
}

int kx_cmd_exit_code(int status)
{
    switch (status) {
    case KX_OK: return KX_EXIT_OK;
    case KX_BAD_INPUT: return KX_EXIT_USAGE;
    case KX_IO: return KX_EXIT_IO;
    default: return KX_EXIT_INTERNAL;
    }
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

int kx_cmd_unknown_option(const char *cmd, const char *arg)
{
    char near[80];
    kx_usage_suggest(cmd, arg, near, sizeof near);
    if (near[0])
        fprintf(stderr, "kneexo %s: unknown option '%.100s' (did you mean '%s'?); "
                "kneexo %s --help lists them\n", cmd, arg, near, cmd);
    else
        fprintf(stderr, "kneexo %s: unknown option '%.100s'; kneexo %s --help lists the "
                "options\n", cmd, arg, cmd);
    return KX_EXIT_USAGE;
}
