/*
** kx_phase — one phase of a session script (kx_script.h): its length, speed,
** knee range, ramp, rest and control.  Its own header so that the script's
** sections (the patient's per-phase steps, kx_script_patient) can read the
** phases without the whole script, which holds them.
*/
#ifndef KX_PHASE_H
#define KX_PHASE_H

#include <math.h>
#include "kx_script_control.h"

#define KX_SCRIPT_NAME_MAX 128            /* characters in a name */
#define KX_SCRIPT_WHERE_MAX 320           /* "FILE:LINE:COL" text */

enum kx_len_kind { KX_LEN_CYCLES, KX_LEN_DURATION };
enum kx_speed_kind { KX_SPEED_CYCLE_S, KX_SPEED_KMH };

typedef struct kx_phase {
    char name[KX_SCRIPT_NAME_MAX + 1];
    int length_kind;                 /* enum kx_len_kind */
    double cycles;                   /* if KX_LEN_CYCLES */
    double duration;                 /* s, of the walking part (cycles x cycle_s if given in cycles) */
    int speed_kind;                  /* enum kx_speed_kind (how it was given) */
    double speed_kmh;                /* if given as speed_kmh */
    double cycle_s;                  /* stride time, s (resolved) */
    int normative;                   /* 1: knee range is the curve unscaled */
    double knee_lo, knee_hi;         /* rad (resolved from the curve if normative) */
    double ramp_s;                   /* s, transition at the start of the phase */
    int ramp_given;                  /* 1: ramp_s was given in the script */
    double rest_s;                   /* s, standing still at the end (0: none) */
    char where[KX_SCRIPT_WHERE_MAX]; /* location of the phase's mapping, for messages */
    char where_knee[KX_SCRIPT_WHERE_MAX]; /* location of knee_deg (or the phase) */
    kx_ctl ctl;                      /* interaction control from this phase on (issue 13) */
} kx_phase;

/* The length of the ramp into a phase for the schedules that follow it (the
** control's gains, the patient's torques), s: its ramp_s, at most its walking
** time, half of that when it also ramps down (it rests at its end, or it is
** the last phase of a session that is not steady). */
static inline double kx_phase_ramp_in(const kx_phase *ph, int last, int steady)
{
    int down = ph->rest_s > 0 || (last && !steady);
    return fmin(ph->ramp_s, down ? 0.5 * ph->duration : ph->duration);
}

#endif
