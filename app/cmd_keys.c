/*
** kneexo keys [--model] [--markdown] — the session-script keys from the one
** key table (sessions/kx_keys.h), or with --model the model file's
** (io/kx_model_file.h): a plain list, or the Markdown tables that
** sessions/README.md (README.md for the model file) carries
** (tests/cli/keys.sh diffs them).
*/
#include "kx_cmd.h"
#include "kx_keys.h"
#include "kx_model_file.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int kx_cmd_keys(int argc, char **argv)
{
    int md = 0, model = 0;
    for (int i = 0; i < argc; i++) {
        if (!strcmp(argv[i], "--markdown")) {
            md = 1;
        } else if (!strcmp(argv[i], "--model")) {
            model = 1;
        } else {
            char err[300];
            snprintf(err, sizeof err, "unknown option '%.200s' (usage: kneexo keys [--model] [--markdown])",
                     argv[i]);
            return kx_cmd_fail("keys", KX_EXIT_USAGE, err);
        }
    }
    if (md) {
        char *t = model ? kx_model_file_keys_markdown() : kx_keys_markdown();
        if (!t) return kx_cmd_fail("keys", KX_EXIT_INTERNAL, "out of memory");
        fputs(t, stdout);
        free(t);
    } else {
        size_t n;
        const kx_key *k = model ? kx_model_file_keys(&n) : kx_keys_table(&n);
        for (size_t i = 0; i < n; i++)
            printf("%s%s%s\t%s\t%s\n", k[i].section, k[i].section[0] ? "." : "", k[i].name,
                   k[i].unit[0] ? k[i].unit : "-", k[i].def_text ? k[i].def_text : "-");
    }
    return kx_cmd_finish_stdout("keys");
}
