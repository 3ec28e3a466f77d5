/*
** kx_ctl_sched — interaction control over a session: the phases' control
** modes and gains (kx_script_control.h) as a schedule in time, ramped at
** the phases' starts, with live `guidance` changes.  Apart from
** kx_script_control (the types kx_script holds and their parser) because it
** reads a whole kx_script: so the script depends on its sections' types and
** the schedule on the script, never the other way.
*/
#ifndef KX_CTL_SCHED_H
#define KX_CTL_SCHED_H

#include <stddef.h>
#include "kx_script_control.h"

#define KX_CTL_GUIDANCE_RAMP_S 1.0       /* live `guidance`: ramped over, s */

typedef struct kx_ctl_now {
    int force;               /* 1: a force mode (free, transparent, impedance) */
    int mode;                /* the phase's mode */
    int phase;               /* its index */
    double guidance;         /* 0..1 */
    double K, D, comp;       /* N m/rad, N m s/rad, 0..1 */
    double ff;               /* 0..1: the limb's feed-forward (kx_imp.h), 1 -> 0 over
                                the ramp out of position, else 0 */
} kx_ctl_now;

typedef struct kx_ctl_sched {
    int n;
    kx_ctl *ctl;             /* n, one per phase (owned copies) */
    double *t0, *tau;        /* phase start, ramp length, s (owned) */
    /* live guidance: from t_live on, ramped over KX_CTL_GUIDANCE_RAMP_S from
    ** g_from to g_live, until the next phase starts (whose ramp starts
    ** from g_live) */
    int live;
    double t_live, g_from, g_live;
    int live_phase;
} kx_ctl_sched;

/* Builds the schedule from the phases (t0 from their durations and rests,
** each ramp kx_phase_ramp_in's, as the patient's schedule).  Returns 0 or
** -1 (out of memory). */
struct kx_script;
int kx_ctl_sched_init(kx_ctl_sched *s, const struct kx_script *sc);
void kx_ctl_sched_free(kx_ctl_sched *s);

/* The gains at time t.  Within phase i's ramp the gains go from phase
** i-1's to phase i's with the quintic smoothstep; position counts as
** guidance 1 at the next phase's stiffness and damping, free as gains 0 and
** no compensation. */
void kx_ctl_sched_eval(const kx_ctl_sched *s, double t, kx_ctl_now *out);

/* Live `guidance G` at time t: 0, or -1 with the reason (the phase then is
** not in impedance or transparent control, or G out of [0, 1]). */
int kx_ctl_sched_guidance(kx_ctl_sched *s, double t, double g, char *err, size_t errsz);

/* Whether a `guidance` command at time t would be taken (the phase at t is
** in impedance or transparent control): 0, or -1 with the reason.  A
** control file's lines are checked with it before the session starts. */
int kx_ctl_sched_guidance_ok(const kx_ctl_sched *s, double t, char *err, size_t errsz);

#endif
