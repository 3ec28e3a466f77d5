/*
** kx_control — live control commands, one a line:
**
**     [at T] COMMAND ARGS          (T: seconds of simulated time)
**
**   speed F        walking speed relative to the script's (1 = as scripted;
**                  the cycle time is the script's divided by F, and must
**                  lie in a script's bounds too)
**   cycle S        cycle time, s (a script's bounds: [0.8, 20])
**   range LO HI    knee range, degrees
**   pause          ramp down to rest and hold (simulated time goes on)
**   resume         ramp back up
**   stop           controlled stop (rest within 0.25 s); ends the run
**   end [RAMP_S]   ramp down to rest and end the run
**   guidance G     interaction control's guidance, G in [0, 1] (a phase in
**                  impedance or transparent control; ramped over 1 s, held
**                  until the next phase starts; issue 13)
**
** Blank lines and lines starting with '#' are ignored.  Parsing checks
** the syntax and the numbers (finite, in range); whether a change is within
** the device's limits is decided when it is applied.
*/
#ifndef KX_CONTROL_H
#define KX_CONTROL_H

#include <stddef.h>
#include <stdio.h>

enum kx_control_kind {
    KX_CTL_SPEED, KX_CTL_CYCLE, KX_CTL_RANGE, KX_CTL_PAUSE, KX_CTL_RESUME,
    KX_CTL_STOP, KX_CTL_END, KX_CTL_GUIDANCE
};

typedef struct kx_control {
    int has_at;         /* 1: at T given */
    double at;          /* s */
    int kind;           /* enum kx_control_kind */
    double a, b;        /* arguments (speed factor; cycle s; range deg; end ramp s; guidance) */
    int nargs;
} kx_control;

/* Parses one line.  Returns 1 for a command, 0 for a blank or comment
** line, -1 for a malformed one (the reason in err, without the location). */
int kx_control_parse(const char *line, kx_control *out, char *err, size_t errsz);

/* The canonical text of a command ("at 10 speed 1.2"), full precision. */
void kx_control_format(const kx_control *c, char *buf, size_t bufsz);

/*
** Reading.  A line is a line whatever its length: one longer than
** KX_CONTROL_LINE_MAX bytes is read whole and refused whole (its tail is
** never taken as a command); a NUL byte makes the input binary: that line is
** refused and the input ends there.  A line of more than KX_CONTROL_RUN_MAX
** bytes (no newline in sight) is binary too.
*/
#define KX_CONTROL_LINE_MAX 511          /* bytes, without the newline */
#define KX_CONTROL_RUN_MAX 65536         /* bytes: a longer "line" is binary input */
#define KX_CONTROL_FILE_MAX (8L << 20)   /* bytes of a control file */
#define KX_CONTROL_EXTEND_MAX_S 600.0    /* an `at` at most this past the script's end */

typedef struct kx_control_line {
    char text[KX_CONTROL_LINE_MAX + 1];  /* the line (cut if too long), no newline */
    size_t len;                          /* bytes of the whole line */
    int too_long;                        /* len > KX_CONTROL_LINE_MAX */
    int binary;                          /* a NUL byte, or longer than KX_CONTROL_RUN_MAX */
} kx_control_line;

/* Reads one line.  Returns 1 (a line), 0 (end of input), -1 (a read error,
** errno set). */
int kx_control_read_line(FILE *f, kx_control_line *out);

/* The order of the commands: `at` times never go back, and stay within
** t_max (the script's length plus KX_CONTROL_EXTEND_MAX_S). */
typedef struct kx_control_seq {
    double last_at;     /* s; the latest `at` so far (0 at the start) */
    double t_script;    /* s, the script's length */
} kx_control_seq;
void kx_control_seq_init(kx_control_seq *q, double t_script);

/* Checks one line read: its length, bytes, syntax, numbers, and its place
** in the sequence (which it advances when the line is accepted).  Returns
** 1 for a command, 0 for a blank or comment line, -1 refused (the reason in
** err, without the location). */
int kx_control_check(const kx_control_line *l, kx_control_seq *q, kx_control *out,
                     char *err, size_t errsz);

/* A control file checked in full: every command with its line number, or
** every refusal (up to a bound), one a line "FILE:LINE: reason", in err.
** Returns KX_OK, or an enum kx_status with err filled: KX_BAD_INPUT (refused
** lines, a file too large), KX_IO (reading failed), KX_INTERNAL (out of
** memory). */
typedef struct kx_control_item {
    kx_control c;
    int lineno;
} kx_control_item;
int kx_control_load(FILE *f, const char *name, double t_script, kx_control_item **items,
                    int *nitems, char *err, size_t errsz);

/* The `guidance` lines of a loaded control file that the script refuses
** before the session starts: a line's time is its `at`, or the last `at`
** before it (0 without one), and a phase not in impedance or transparent
** control refuses guidance.  Each refusal is one line "NAME:LINE: COMMAND:
** refused: reason" in err (up to KX_CONTROL_REPORTED, then a count).
** Returns KX_OK, KX_BAD_INPUT with the refusals, or KX_INTERNAL (out of
** memory). */
struct kx_script;
int kx_control_check_guidance(const kx_control_item *items, int nitems,
                              const struct kx_script *sc, const char *name, char *err,
                              size_t errsz);

/* How many refused lines a file's message lists before "N more refused lines". */
#define KX_CONTROL_REPORTED 20

#endif
