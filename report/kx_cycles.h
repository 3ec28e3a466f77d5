/*
** kx_cycles — a run's log cut into gait cycles and reduced per cycle.
**
** Segmentation: a cycle starts at a row where gait_pct falls by more than
** 50 (the motion law's phase wrapping from ~100 % to ~0 %) and ends at the
** next such row (its first row is the next cycle's); the first row starts
** one too when gait_pct is below 0.5 there (a run starting at 0 %, like a
** steady one).  The rows before the first start and after the last wrap
** are no cycle.  A cycle is "full" when all
** its rows have the same phase index and state 0 (running) and it lasts no
** more than 1.5 times the median of its phase's cycles (a rest or a pause
** inside one makes it longer): only full cycles go into the per-cycle
** means, overlays and trends.
**
** Per cycle: peak |actuator force|, RMS force (sample mean of F^2), peak
** knee angle, work (trapezoid integral of actuator power over the cycle, J).
** kx_cycles_resample puts one signal of one cycle onto npts points at
** 0, 100/(npts-1), ... 100 % by linear interpolation in gait_pct.
*/
#ifndef KX_CYCLES_H
#define KX_CYCLES_H

#include <stddef.h>
#include "kx_runread.h"

typedef struct kx_cycle {
    long i0, i1;               /* rows: i0 .. i1 (i1 is the next cycle's first row) */
    double t0, t1;             /* s */
    int phase;                 /* phase index (column "phase" at i0) */
    int full;
    double peak_force;         /* N, max |F| */
    double rms_force;          /* N */
    double peak_knee;          /* deg */
    double work;               /* J, integral of power */
} kx_cycle;

typedef struct kx_cycles {
    int n;
    kx_cycle *c;
    int nfull;
} kx_cycles;

/* Cuts d into cycles.  Needs t_s, gait_pct, phase, state, actuator_force_N,
** actuator_power_W and knee_deg; returns -1 with "DIR/samples.csv: no
** gait_pct column ..." when one is missing. */
int kx_cycles_find(const kx_run_data *d, kx_cycles *out, char *err, size_t errsz);
void kx_cycles_free(kx_cycles *c);

/* Signal v (one value per row of d) over cycle c at npts points (>= 2). */
void kx_cycles_resample(const kx_run_data *d, const double *v, const kx_cycle *c,
                        int npts, double *out);

#endif
