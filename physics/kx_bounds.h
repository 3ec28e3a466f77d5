/*
** kx_bounds — the one table of bounds every command uses (issue 11, "declare
** once"): patient size, stride time and speed, session lengths, ramps, log
** rate, video size.  A script key, a command-line flag, a live control
** command and the model builder all check a value against the same row, so
** `kneexo simulate --cycle-s`, `cycle_s:` in a script and `cycle` in live
** control accept the same numbers and refuse with the same words.
**
** Each row is in the unit its users speak (the key's or flag's unit, e.g.
** km/h for KX_BOUND_SPEED_KMH, degrees never: knee and device limits come
** from the model file).  Device limits are not here: a script may tighten
** them and they come from assets/kneexo-model.yaml.
**
** Use:
**     if (kx_bound_check(KX_BOUND_CYCLE_S, v, "cycle", err, sizeof err)) ...
** which writes "cycle: expected a stride time in [0.8, 20] s, got 30".
** To add a bound: a new enum value here and its row in kx_bounds.c (in the
** same order; tests/test_bounds.c checks the order).
*/
#ifndef KX_BOUNDS_H
#define KX_BOUNDS_H

#include <stddef.h>

enum kx_bound_id {
    KX_BOUND_HEIGHT_M,       /* patient height, m */
    KX_BOUND_MASS_KG,        /* patient mass, kg */
    KX_BOUND_CYCLE_S,        /* stride time, s */
    KX_BOUND_SPEED_KMH,      /* walking speed, km/h */
    KX_BOUND_CYCLES,         /* a phase's length in cycles (lo open) */
    KX_BOUND_DURATION_S,     /* a phase's walking time, s (lo: one physics step) */
    KX_BOUND_REST_S,         /* a phase's rest, s */
    KX_BOUND_RAMP_S,         /* a ramp, s: 0 (nothing changes) or at least the stop time */
    KX_BOUND_SESSION_S,      /* a whole session, s */
    KX_BOUND_LOG_RATE_HZ,    /* samples.csv rows per second */
    KX_BOUND_FPS,            /* video frames per second */
    KX_BOUND_SIZE_PX,        /* video width and height, px */
    KX_BOUND_GUIDANCE,       /* interaction control's guidance, 0..1 (issue 13) */
    KX_BOUND_STIFFNESS,      /* its knee stiffness, N m/rad (stable at the physics step) */
    KX_BOUND_DAMPING,        /* its knee damping, N m s/rad */
    KX_BOUND_COUNT
};

enum { KX_BOUND_CLOSED = 0, KX_BOUND_LO_OPEN = 1, KX_BOUND_HI_OPEN = 2 };

typedef struct kx_bound {
    int id;                  /* enum kx_bound_id (its index) */
    const char *what;        /* "a stride time", for messages */
    const char *unit;        /* "s", "" if none */
    double lo, hi;           /* in unit */
    int flags;               /* KX_BOUND_LO_OPEN / HI_OPEN */
    int integer;             /* 1: whole numbers only */
} kx_bound;

/* The row of id (NULL if out of range). */
const kx_bound *kx_bound_get(int id);

/* 1 if v (finite) lies inside bound id. */
int kx_bound_ok(int id, double v);

/*
** Checks v against bound id: 0, or -1 with "NAME: expected WHAT in [LO, HI]
** UNIT, got V" in err (NAME left out when NULL or "").  A non-finite v is
** refused.  KX_BOUND_RAMP_S also accepts 0 (see kx_bounds.c).
*/
int kx_bound_check(int id, double v, const char *name, char *err, size_t errsz);

/* "[0.8, 20] s" / "(0, 100000]" into buf; returns buf. */
const char *kx_bound_text(int id, char *buf, size_t bufsz);

#endif
