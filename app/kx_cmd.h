/*
** kx_cmd — the registry of kneexo's commands and what they share:
** exit codes, common flags (patient), output checks.
*/
#ifndef KX_CMD_H
#define KX_CMD_H

#include <stdio.h>
#include "kx_base.h"   /* enum kx_status */
#include "kx_model.h"

/* kneexo's exit codes: app/ alone speaks them (below app/ a function
** returns an enum kx_status, kx_cmd_exit_code maps it). */
enum {
    KX_EXIT_OK = 0,
    KX_EXIT_INTERNAL = 1,     /* internal failure or a failed comparison */
    KX_EXIT_USAGE = 2,        /* bad input or usage */
    KX_EXIT_SAFETY = 3,       /* a stop: safety, or the operator's (live) */
    KX_EXIT_IO = 4            /* an I/O failure */
};


typedef struct kx_command {
    const char *name;
    int (*run)(int argc, char **argv);   /* argv after the command name */
} kx_command;

const kx_command *kx_command_find(const char *name);

/* Patient flags --height-m, --mass-kg, --limb-load.  Returns 1 if argv[*i]
** was one (advancing *i past its value), 0 if not, -1 on a bad value. */
int kx_cmd_patient_flag(int argc, char **argv, int *i, kx_patient *p,
                        char *err, size_t errsz);

/* The exit code of an enum kx_status (kx_base.h): ok 0, bad input 2, I/O 4,
** internal 1 (the one place the library's statuses become exit codes). */
int kx_cmd_exit_code(int status);

/* Prints "kneexo CMD: MSG" to stderr and returns code. */
int kx_cmd_fail(const char *cmd, int code, const char *msg);

/* An unknown option: "kneexo CMD: unknown option 'ARG' (did you mean
** '--FLAG'?)", the nearest of the command's flags (kx_usage); returns
** KX_EXIT_USAGE. */
int kx_cmd_unknown_option(const char *cmd, const char *arg);

/* Flushes stdout; on a write error reports it and returns KX_EXIT_IO. */
int kx_cmd_finish_stdout(const char *cmd);

/* The commands. */
int kx_cmd_model(int argc, char **argv);
int kx_cmd_kinematics(int argc, char **argv);
int kx_cmd_inverse(int argc, char **argv);
int kx_cmd_simulate(int argc, char **argv);
int kx_cmd_run(int argc, char **argv);
int kx_cmd_validate(int argc, char **argv);
int kx_cmd_study(int argc, char **argv);
int kx_cmd_summary(int argc, char **argv);
int kx_cmd_render(int argc, char **argv);     /* app/cmd_render.c */
int kx_cmd_snapshot(int argc, char **argv);
int kx_cmd_plot(int argc, char **argv);
int kx_cmd_compare(int argc, char **argv);
int kx_cmd_live(int argc, char **argv);
int kx_cmd_keys(int argc, char **argv);       /* app/cmd_keys.c */
int kx_cmd_report(int argc, char **argv);    /* app/cmd_report.c */

/* Runs a prepared session into a new run directory under out_dir; returns
** the exit code.  The run directory's path goes to run_dir if non-NULL. */
struct kx_session;
int kx_cmd_run_session(const char *cmd, struct kx_session *s, const char *out_dir,
                       int quiet, double rate, char *run_dir, size_t run_dir_sz);

#endif
