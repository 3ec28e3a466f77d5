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
#endif
