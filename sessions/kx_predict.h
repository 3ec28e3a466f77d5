/*
** kx_predict — the effort a script will ask of the actuator, predicted per
** phase with the reference dynamics on one steady cycle of the phase (its
** cycle time and range, its final patient values, the thigh as scripted),
** KX_PREDICT_SAMPLES samples per cycle.  Ramps, rests and Bullet are left
** out: it is a forecast for `kneexo validate` and `kneexo run`, not the run.
*/
#ifndef KX_PREDICT_H
#define KX_PREDICT_H

#include <stddef.h>
#include "kx_gait.h"
#include "kx_model.h"
#include "kx_script.h"

#define KX_PREDICT_SAMPLES 200

typedef struct kx_phase_forecast {
    double peak_force;            /* max |F| over the cycle, N */
    double peak_force_u;          /* its gait phase, cycles in [0, 1) */
    double peak_knee_vel;         /* max |theta'|, rad/s */
    double patient_force;         /* the patient torques' part of F at the peak, N */
    double peak_patient_torque;   /* max |patient torque|, N m */
    int over_limit;               /* 1: peak_force >= the script's force limit */
} kx_phase_forecast;

/* Fills out[0 .. s->nphases-1].  The script must be checked (ranges
** resolved) and, for a thigh curve, its curves loaded.  Returns 0, or -1
** with the reason (a pose out of reach). */
int kx_predict_phases(const kx_model *m, const kx_script *s, const kx_gait_curve *c,
                      kx_phase_forecast *out, char *err, size_t errsz);

#endif
