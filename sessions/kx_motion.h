/*
** kx_motion — the knee command for a whole session: one C2-continuous
** motion law built from a script, changed live, paused, stopped.
**
** The law.  With the normalized gait curve g(u) = (f(u) - fmin)/(fmax - fmin)
** in [0, 1] (f from kx_gait, u in cycles) and g0 = g(0), the pose of the
** curve at 0 %:
**
**     theta(t) = lo(t) + (hi(t) - lo(t)) * (g0 + a(t) * (g(u(t)) - g0))
**     u(t)     = integral of nu from 0 to t      (gait phase, cycles)
**
** nu (cycles/s, 1/cycle_s), lo, hi (rad) and a (gait amplitude, 0 =
** standing in the pose of the curve at 0 %, 1 = the full curve) are four
** schedules ("channels").  Each is constant between transitions; a
** transition from t0 over tau (s) to a target v1 is
**
**     v(t) = B(t) + S(x) (v1 - B(t)),   x = (t - t0)/tau in [0, 1],
**     S(x) = 10x^3 - 15x^4 + 6x^5       (quintic smoothstep, S' = S'' = 0
**                                        at both ends)
**
** where B is what the channel would have done without the transition: a
** constant when nothing else is going on (then v is the plain smoothstep
** from B to v1), or the transition still in progress at t0 (a live change
** that interrupts a ramp).  Because S, S', S'' vanish at x = 0, v, v', v''
** equal B, B', B'' at t0 exactly, so the channel is C2 even when a change
** arrives mid-ramp; at x = 1 it reaches v1 with zero slope and curvature.
** And since v is a convex combination of B and v1, it never leaves the
** range of the values involved: a stays in [0, 1], nu >= 0 (never walks
** backwards), lo and hi stay inside the device range when every target
** does, and hi - lo stays positive (lo and hi always change together, with
** the same t0 and tau).  Hence theta is C2 and never leaves [lo(t), hi(t)]
** (theta is lo + (hi - lo) w with w = (1 - a) g0 + a g in [0, 1]).
**
** Exact derivatives (chain rule, nothing numerical): with R = hi - lo,
**     w'   = a' (g - g0) + a g' nu
**     w''  = a'' (g - g0) + 2 a' g' nu + a (g'' nu^2 + g' nu')
**     theta'  = lo' + R' w + R w'
**     theta'' = lo'' + R'' w + 2 R' w' + R w''
** (g', g'' per cycle from kx_gait_eval, divided by fmax - fmin).
**
** The phase u.  Integrated exactly: a plain smoothstep has the closed form
** integral of S, tau (2.5x^4 - 3x^5 + x^6); a transition that blends into
** an interrupted one is a polynomial product, integrated with 12-point
** Gauss-Legendre between the ends of the transitions involved, exact (to
** rounding) for up to four overlapping transitions.  u is stored at the
** start of every transition, so evaluating it costs O(1) on constant
** stretches whatever the session length.
**
** From a script (kx_motion_build).  Phase i starts at s_i (the sum of the
** earlier phases' walking duration and rest_s); its walking part lasts
** `duration` (for phases given in cycles the parser fills cycles x cycle_s:
** because of the ramps the number of cycles actually walked differs
** slightly), then it stands still for rest_s.
**   - Not steady: the session starts at rest (a = 0, nu = 0) in the pose of
**     the curve at 0 % of phase 0's range; over phase 0's ramp a -> 1 and
**     nu -> 1/cycle_s.  Steady: u(0) = 0, a = 1, nu = 1/cycle_s from the
**     start (the periodic cycle with its pose and velocities at 0 %).
**   - At a later phase's start nu, lo, hi transition over its ramp (a stays
**     1); a channel whose value does not change gets no transition, and a
**     phase that changes nothing gets no ramp at all.
**   - A phase with rest_s > 0 ramps a and nu down to 0 over its ramp,
**     ending exactly at the end of its walking part, then stands still for
**     rest_s; the next phase ramps a and nu up from rest (and lo, hi to its
**     own range) over its ramp.  u keeps the value it had at rest.
**   - Not steady: the last phase ramps down to rest over its ramp, ending
**     at the end of its walking part (then its rest_s, if any).  Steady:
**     no ramp-down (unless the last phase has rest_s > 0); the motion
**     stays on the cycle after the end time.
**   - Ramp lengths: the ramp-in of a phase is min(ramp_s, duration); when
**     the phase also ramps down, both ramps are min(ramp_s, duration/2),
**     so they never overlap.  The ramp-down uses the phase's own ramp_s.
**     A phase that needs a ramp with ramp_s <= 0 is refused (a step in
**     speed or range would break C2).
**
** Live control.  kx_motion_change / _pause / _resume / _finish take a time
** t at or after the last control (monotone) and replace everything the
** schedule had planned after t: the script's later phases, rests and its
** final ramp-down no longer apply (their events are dropped), the phase
** index stays at the phase active at t, and the end time becomes infinite
** until kx_motion_finish or kx_motion_stop sets one.  A transition in
** progress at t is not cut: the new one blends out of it (see above).  A
** change arriving while a or nu is heading to rest (a pause, a script rest
** or the final ramp-down) moves the range (and so the rest pose) through
** its ramp and only records the cycle time for kx_motion_resume.
**
** Controlled stop (kx_motion_stop).  From t_stop the gait's own clock
** decelerates to rest over tau (0 < tau <= 0.25 s): the command follows the
** path the schedule would have taken, at the warped time
**     tau_w(t) = t_stop + tau (x - x^3 + x^4/2),   x = (t - t_stop)/tau
** (its rate 1 - 3x^2 + 2x^3 goes from 1 to 0 with zero slope at both ends:
** position, velocity and acceleration continuous at t_stop, theta' =
** theta'' = 0 at the end), so theta_end is the path at t_stop + tau/2.
** The stop therefore never leaves the knee range the script set (the old
** polynomial extrapolation overshot it, e.g. to -3.59 deg in [0, 90]).
** kx_motion_stop_info's jerk is the largest |jerk| of the stop, from
** theta'' sampled densely.  Afterwards the pose is held; the runner's
** monitor is what watches the device limits.
**
** Memory and cost.  The schedule grows only with phases and controls,
** never with session length.  Evaluation finds each channel's segment by
** binary search (O(log n)); with a kx_motion_cursor and non-decreasing t
** it is O(1) amortized.  The motion is read-only during evaluation (const)
** and may be evaluated from several threads, each with its own cursor.
*/
#ifndef KX_MOTION_H
#define KX_MOTION_H

#include <stddef.h>
#include "kx_gait.h"
#include "kx_motion_sample.h"
#include "kx_script.h"

#define KX_MOTION_STOP_MAX_S   0.25   /* longest controlled stop, s */
#define KX_MOTION_MIN_RAMP_S   1e-3   /* shortest live ramp, s */
#define KX_MOTION_MAX_NEST     16     /* transitions overlapping at one time, per channel */
#define KX_MOTION_DETAIL_MAX   160    /* characters of an event's detail text */

typedef struct kx_motion kx_motion;  /* opaque */

enum kx_motion_event_kind {
    KX_MOTION_EV_PHASE_START,
    KX_MOTION_EV_RAMP_START,
    KX_MOTION_EV_RAMP_END,
    KX_MOTION_EV_REST_START,
    KX_MOTION_EV_CONTROL,      /* a live change, pause, resume or finish */
    KX_MOTION_EV_STOP,         /* a controlled stop begins */
    KX_MOTION_EV_END
};

typedef struct kx_motion_event {
    double t;                  /* s */
    int kind;                  /* enum kx_motion_event_kind */
    int phase;                 /* phase index */
    char detail[KX_MOTION_DETAIL_MAX];
} kx_motion_event;

/* Evaluation cursor: speeds up non-decreasing t.  Initialise with
** kx_motion_cursor_init; any other t still gives the right answer. */
#define KX_MOTION_NCHAN 4
typedef struct kx_motion_cursor {
    int seg[KX_MOTION_NCHAN];
    int phase;
} kx_motion_cursor;

/*
** Builds the motion of a script on curve c (copied; c may go away).
** s->phases must be resolved (cycle_s, knee_lo/hi in rad, duration of the
** walking part, ramp_s, rest_s).  s->limits (if knee_max > knee_min)
** bounds the ranges accepted by kx_motion_change.  Returns 0, or -1 with
** "phase N 'name' (where): ..." for a non-finite or out-of-range value
** (cycle_s <= 0, lo >= hi, duration <= 0, rest_s < 0, a needed ramp <= 0),
** no phases, or no memory.
*/
int kx_motion_build(const kx_script *s, const kx_gait_curve *c,
                    kx_motion **out, char *err, size_t errsz);

void kx_motion_free(kx_motion *m);

void kx_motion_cursor_init(kx_motion_cursor *cur);

/* The command at time t (s).  t before 0 evaluates the initial schedule. */
void kx_motion_eval(const kx_motion *m, double t, kx_motion_sample *out);
void kx_motion_eval_cursor(const kx_motion *m, kx_motion_cursor *cur,
                           double t, kx_motion_sample *out);

/* Changes whenever a call (_change, _pause, _resume, _finish, _stop, even
** a refused one) may have rewritten the schedule: a sample evaluated under
** the same revision at the same t is still the command. */
unsigned long kx_motion_revision(const kx_motion *m);

/* End of the session, s: the script's end (walking + rest of every phase),
** INFINITY after a live control until _finish or _stop sets it. */
double kx_motion_end_time(const kx_motion *m);
/* The time of the last control applied (0 before any), s: a later control
** may not come before it. */
double kx_motion_last_control(const kx_motion *m);

/* The events in time order (non-decreasing t); *n gets their count.  The
** pointer is valid until the next control call or kx_motion_free.  A
** control at t drops the events after t + 1 ns and appends its own, so a
** reader that emits events as simulated time reaches them can keep an index. */
const kx_motion_event *kx_motion_events(const kx_motion *m, int *n);

/* "phase_start", "ramp_start", "ramp_end", "rest_start", "control",
** "stop", "end" (the log maps "stop" to safety_stop or control). */
const char *kx_motion_event_kind_name(int kind);

/*
** Live change at time t: from the state at t, cycle_s (s), lo, hi (rad)
** transition over ramp_s (s) to the new values, which then hold.  Refused
** (-1, nothing changed): t non-finite, before the last control, or after a
** stop; cycle_s <= 0, lo >= hi, ramp_s < KX_MOTION_MIN_RAMP_S, non-finite
** values; lo or hi outside the limits' knee range; a peak |theta'| over the
** transition and the new steady cycle above the limits' knee_vel_max; more
** than KX_MOTION_MAX_NEST overlapping transitions.
*/
int kx_motion_change(kx_motion *m, double t, double cycle_s, double lo,
                     double hi, double ramp_s, char *err, size_t errsz);

/* Pause: a and nu ramp to 0 over ramp_s from t, then rest (time goes on).
** Refused when already at rest or heading there, or as for _change. */
int kx_motion_pause(kx_motion *m, double t, double ramp_s,
                    char *err, size_t errsz);

/* Resume: a -> 1 and nu -> 1/cycle_s (the last commanded cycle) over ramp_s.
** Refused when not paused (or resting), or as for _change. */
int kx_motion_resume(kx_motion *m, double t, double ramp_s,
                     char *err, size_t errsz);

/* Finish: ramp down to rest over ramp_s from t; the session ends at
** t + ramp_s (an `end` event).  For live sessions that end normally. */
int kx_motion_finish(kx_motion *m, double t, double ramp_s,
                     char *err, size_t errsz);

/*
** Controlled stop at t_stop over tau (0 < tau <= KX_MOTION_STOP_MAX_S),
** see above; the end time becomes t_stop + tau.  Refused after a stop or
** for t_stop before the last control.
*/
int kx_motion_stop(kx_motion *m, double t_stop, double tau,
                   char *err, size_t errsz);

/* The stop's end pose (rad) and jerk bound (rad/s^3); 0 if no stop. */
int kx_motion_stop_info(const kx_motion *m, double *theta_end,
                        double *jerk_max);

/*
** Peak |theta'| (rad/s) and |theta''| (rad/s^2) over [t0, t1]: sampled
** every dt (s; <= 0: 1 ms) where anything is in transition or stopping,
** exact per-cycle bounds (kx_gait_rate_bounds) on constant stretches (an
** upper bound for stretches shorter than a cycle).  *t_vel (may be NULL)
** gets a time of the velocity peak.  Returns -1 for t1 < t0 or
** non-finite bounds.
*/
int kx_motion_peak(const kx_motion *m, double t0, double t1, double dt,
                   double *vel_max, double *acc_max, double *t_vel,
                   char *err, size_t errsz);

/* Number of schedule segments (all channels), for memory checks. */
int kx_motion_nsegments(const kx_motion *m);

#endif
