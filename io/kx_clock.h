/* kx_clock — a monotonic clock for wall times, progress and benchmarks. */
#ifndef KX_CLOCK_H
#define KX_CLOCK_H

/* Seconds on CLOCK_MONOTONIC (only differences mean anything). */
double kx_clock_s(void);

#endif
