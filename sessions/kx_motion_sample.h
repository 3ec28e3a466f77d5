/*
** kx_motion_sample — one evaluation of the motion law (kx_motion.h): the
** knee command and the gait's state at a time.  Its own header so that what
** reads a sample (the thigh's motion, kx_thigh) need not see the script the
** motion is built from.
*/
#ifndef KX_MOTION_SAMPLE_H
#define KX_MOTION_SAMPLE_H

enum kx_motion_state {
    KX_MOTION_WALKING,    /* every schedule constant, a = 1 */
    KX_MOTION_RAMPING,    /* some schedule in transition */
    KX_MOTION_RESTING,    /* standing still (a = 0, nu = 0), no transition */
    KX_MOTION_STOPPING,   /* inside a controlled stop */
    KX_MOTION_HELD        /* after a controlled stop: the pose is held */
};

typedef struct kx_motion_sample {
    double t;                  /* s */
    double theta;              /* knee command, rad */
    double theta_d;            /* rad/s */
    double theta_dd;           /* rad/s^2 */
    int phase;                 /* script phase index, 0-based */
    double u;                  /* gait phase, cycles (not wrapped) */
    double nu;                 /* gait frequency, cycles/s */
    double cycle_s;            /* 1/nu, s; 0 when nu = 0 */
    double lo, hi;             /* knee range now, rad */
    double a;                  /* gait amplitude, [0, 1] */
    double a_d, a_dd;          /* its rates, 1/s, 1/s^2 (the thigh's curve uses them) */
    double nu_d;               /* d nu/dt, cycles/s^2 */
    int state;                 /* enum kx_motion_state */
    int ramping;               /* 1: some schedule in transition (or stopping) */
    int resting;               /* 1: standing still (RESTING or HELD) */
} kx_motion_sample;

#endif
