/*
** kx_control — live control commands, one a line:
**
**     [at T] COMMAND ARGS          (T: seconds of simulated time)
**
**   speed F        walking speed relative to the script's (1 = as scripted;
**                  the cycle time is the script's divided by F)
**   cycle S        cycle time, s
**   range LO HI    knee range, degrees
**   pause          ramp down to rest and hold (simulated time goes on)
**   resume         ramp back up
**   stop           controlled stop (rest within 0.25 s); ends the run
**   end [RAMP_S]   ramp down to rest and end the run
**
** Blank lines and lines starting with '#' are ignored.  Parsing checks
** the syntax and the numbers (finite, in range); whether a change is within
** the device's limits is decided when it is applied.
*/
#ifndef KX_CONTROL_H
#define KX_CONTROL_H

#include <stddef.h>

enum kx_control_kind {
    KX_CTL_SPEED, KX_CTL_CYCLE, KX_CTL_RANGE, KX_CTL_PAUSE, KX_CTL_RESUME,
    KX_CTL_STOP, KX_CTL_END
};

typedef struct kx_control {
    int has_at;         /* 1: at T given */
    double at;          /* s */
    int kind;           /* enum kx_control_kind */
    double a, b;        /* arguments (speed factor; cycle s; range deg; end ramp s) */
    int nargs;
} kx_control;

/* Parses one line.  Returns 1 for a command, 0 for a blank or comment
** line, -1 for a malformed one (the reason in err, without the location). */
int kx_control_parse(const char *line, kx_control *out, char *err, size_t errsz);

/* The canonical text of a command ("at 10 speed 1.2"), full precision. */
void kx_control_format(const kx_control *c, char *buf, size_t bufsz);

#endif
