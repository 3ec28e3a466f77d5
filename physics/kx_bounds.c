/*
** kx_bounds — the table (see kx_bounds.h).
*/
#include "kx_bounds.h"

#include <math.h>
#include <stdio.h>

/* The physics step is at least 1e-5 s (simulate --dt) and the default
** 2.5 ms; a phase shorter than the longest step cannot be simulated at
** all.  0.01 s = the largest --dt. */
#define MIN_PHASE_S 0.01

/* Interaction control (issue 13): the largest knee stiffness and damping
** the explicit impedance law is stable with at the default 2.5 ms step,
** with margin.  Measured on the paper's cycle at guidance 1 with the device
** alone (no limb load: the smallest reduced inertia, the worst case):
** stiffness alone goes unstable between 10500 and 11000 N m/rad, damping
** alone between 6 and 7 N m s/rad, together 5000 with 3 is stable, 8000
** with 2.5 and 5000 with 5 are not (README "Interaction control"). */
#define STIFFNESS_MAX 3000.0
#define DAMPING_MAX 2.0

static const kx_bound table[KX_BOUND_COUNT] = {
    { KX_BOUND_HEIGHT_M, "a height", "m", 1.20, 2.20, KX_BOUND_CLOSED, 0 },
    { KX_BOUND_MASS_KG, "a mass", "kg", 30.0, 200.0, KX_BOUND_CLOSED, 0 },
    { KX_BOUND_CYCLE_S, "a stride time", "s", 0.8, 20.0, KX_BOUND_CLOSED, 0 },
    { KX_BOUND_SPEED_KMH, "a speed", "km/h", 0.5, 9.0, KX_BOUND_CLOSED, 0 },
    { KX_BOUND_CYCLES, "a number of cycles", "", 0.0, 100000.0, KX_BOUND_LO_OPEN, 0 },
    { KX_BOUND_DURATION_S, "a walking time", "s", MIN_PHASE_S, 86400.0, KX_BOUND_CLOSED, 0 },
    { KX_BOUND_REST_S, "a time", "s", 0.0, 86400.0, KX_BOUND_CLOSED, 0 },
    /* 0.25 s = KX_RUN_STOP_S, the safety stop's own deceleration: a ramp
    ** faster than the stop itself is a step for the device. */
    { KX_BOUND_RAMP_S, "a ramp time", "s", 0.25, 86400.0, KX_BOUND_CLOSED, 0 },
    { KX_BOUND_SESSION_S, "a session length", "s", 0.0, 86400.0, KX_BOUND_LO_OPEN, 0 },
    { KX_BOUND_LOG_RATE_HZ, "a rate", "Hz", 1.0, 1000.0, KX_BOUND_CLOSED, 0 },
    { KX_BOUND_FPS, "a frame rate", "1/s", 1.0, 120.0, KX_BOUND_CLOSED, 1 },
    { KX_BOUND_SIZE_PX, "a size", "px", 16.0, 4096.0, KX_BOUND_CLOSED, 1 },
    { KX_BOUND_GUIDANCE, "a guidance", "", 0.0, 1.0, KX_BOUND_CLOSED, 0 },
    /* STIFFNESS_MAX, DAMPING_MAX: see above */
    { KX_BOUND_STIFFNESS, "a stiffness", "N m/rad", 0.0, STIFFNESS_MAX, KX_BOUND_CLOSED, 0 },
    { KX_BOUND_DAMPING, "a damping", "N m s/rad", 0.0, DAMPING_MAX, KX_BOUND_CLOSED, 0 },
};

const kx_bound *kx_bound_get(int id)
{
    if (id < 0 || id >= KX_BOUND_COUNT)
        return NULL;
    return &table[id];
}

int kx_bound_ok(int id, double v)
{
    const kx_bound *b = kx_bound_get(id);
    if (!b || !isfinite(v))
        return 0;
    if (id == KX_BOUND_RAMP_S && v == 0.0)
        return 1;
    if ((b->flags & KX_BOUND_LO_OPEN) ? !(v > b->lo) : !(v >= b->lo))
        return 0;
    if ((b->flags & KX_BOUND_HI_OPEN) ? !(v < b->hi) : !(v <= b->hi))
        return 0;
    if (b->integer && v != floor(v))
        return 0;
    return 1;
}

const char *kx_bound_text(int id, char *buf, size_t bufsz)
{
    const kx_bound *b = kx_bound_get(id);
    if (!b) {
        snprintf(buf, bufsz, "?");
        return buf;
    }
    snprintf(buf, bufsz, "%s%s%.15g, %.15g%s%s%s", id == KX_BOUND_RAMP_S ? "0 or " : "",
             (b->flags & KX_BOUND_LO_OPEN) ? "(" : "[", b->lo, b->hi,
             (b->flags & KX_BOUND_HI_OPEN) ? ")" : "]", b->unit[0] ? " " : "", b->unit);
    return buf;
}

int kx_bound_check(int id, double v, const char *name, char *err, size_t errsz)
{
    const kx_bound *b = kx_bound_get(id);
    char range[96];
    if (kx_bound_ok(id, v))
        return 0;
    if (!b) {
        snprintf(err, errsz, "%s%sunknown bound %d", name ? name : "", name && *name ? ": " : "",
                 id);
        return -1;
    }
    snprintf(err, errsz, "%s%sexpected %s%s in %s, got %.15g", name ? name : "",
             name && *name ? ": " : "", b->integer ? "a whole number for " : "", b->what,
             kx_bound_text(id, range, sizeof range), v);
    return -1;
}
