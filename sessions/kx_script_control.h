/*
** kx_script_control — the script's `control:` value (issue 13), at the
** session level and in a phase, and the interaction schedule the runner
** follows (modes per phase, ramps at phase changes, the live `guidance`).
**
**   control: position                 the servo follows the command (default)
**   control: free                     no actuator force
**   control: transparent              guidance 0: only the device's own
**                                     gravity and inertia compensated
**   control: impedance                impedance with the default gains
**   control: {impedance: {guidance, stiffness_Nm_rad, damping_Nm_s_rad}}
**
** A phase's `control:` holds from that phase on (as its `patient:`); keys of
** an impedance left out keep the previous impedance's (else the defaults).
** The law is kx_imp.h's; the bounds are kx_bounds' rows.
*/
#ifndef KX_SCRIPT_CONTROL_H
#define KX_SCRIPT_CONTROL_H

#include <stddef.h>

struct kx_yaml_node;

/* Interaction control (issue 13): position (the servo follows the
** command; the default, today's behaviour), free (no actuator force: the
** knee moves under gravity and the patient's torques), impedance (a
** guidance force about the command), transparent (guidance 0). */
enum kx_control_mode { KX_MODE_POSITION, KX_MODE_FREE, KX_MODE_IMPEDANCE,
                       KX_MODE_TRANSPARENT };

#define KX_CTL_GUIDANCE_RAMP_S 1.0       /* live `guidance`: ramped over, s */

typedef struct kx_ctl {
    int mode;                /* enum kx_control_mode */
    double guidance;         /* 0..1 (impedance; 0 transparent and free) */
    double stiffness;        /* N m/rad */
    double damping;          /* N m s/rad */
} kx_ctl;

/* "position", "free", "impedance", "transparent". */
const char *kx_ctl_mode_name(int mode);

/* The default: position, with the default impedance gains. */
void kx_ctl_default(kx_ctl *c);

/* Parses a `control:` value; prev gives what an impedance leaves out.
** Returns 0, or -1 with "FILE:LINE:COL: ..." in err. */
int kx_ctl_parse(const struct kx_yaml_node *node, const kx_ctl *prev, kx_ctl *out,
                 char *err, size_t errsz);

/* ---- the schedule ---- */

/* The gains of the force-controlled modes at one instant (kx_imp_gains'
** fields plus what the log and the runner need). */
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
** the ramp as the patient's schedule: ramp_s, at most the walking time,
** half of it when the phase ramps down).  Returns 0 or -1 (out of memory). */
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
