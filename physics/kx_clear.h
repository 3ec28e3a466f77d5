/*
** kx_clear — the linkage's clearance with itself (issue 10, item 14).
**
** A 2-D check in the plane of the mechanism: every moving element's outline
** is one or two capsules (a centre-line segment and a half-width, from the
** mesh's extents in its element frame: a bar's x range shortened by its
** half-width at both ends, the half-width half its y extent; rocker 5, a
** triangle, as the two arms E-D and E-F with the plate's half-width).  The
** clearance of two elements is the least distance between their centre
** lines minus the two half-widths (negative: the outlines overlap, by that
** much).  Elements joined by a joint, and the cylinder with its own rod
** (they telescope), are not compared; the thigh frame (0) is not either.
** The meshes sit in distinct z layers, so the check is deliberately
** stricter than the 3-D solids: the outlines must stay clear in the plane.
*/
#ifndef KX_CLEAR_H
#define KX_CLEAR_H

#include <stddef.h>
#include "kx_kin.h"
#include "kx_model.h"

typedef struct kx_capsule {
    double a[2], b[2];      /* centre-line ends, m */
    double r;               /* half-width, m */
} kx_capsule;

/* Least distance between segments a0-a1 and b0-b1 (m). */
double kx_clear_segments(const double a0[2], const double a1[2], const double b0[2],
                         const double b1[2]);

/* Clearance of two capsules: centre-line distance minus both half-widths, m. */
double kx_clear_capsules(const kx_capsule *p, const kx_capsule *q);

/* The outline of element body (1..7) in the thigh frame at pose p; returns
** the number of capsules written to out (1 or 2), 0 for the thigh frame. */
int kx_clear_outline(const kx_model *m, const kx_pose *p, int body, kx_capsule out[2]);

/* 1 if elements a and b are compared (not joined, not the actuator's pair). */
int kx_clear_pair(int a, int b);

/* Least clearance over the compared pairs at pose p; *ba, *bb (may be NULL)
** get the pair. */
double kx_clear_pose(const kx_model *m, const kx_pose *p, int *ba, int *bb);

typedef struct kx_clear_result {
    double clearance;        /* least clearance found, m (negative: overlap) */
    int body_a, body_b;      /* the pair */
    double knee;             /* at this knee angle, rad */
    int poses;               /* poses checked */
} kx_clear_result;

/*
** Checks the clearance over the knee range [knee_lo, knee_hi] (rad) in steps
** of at most `step` rad (both ends included), following the assembly branch
** from knee_lo.  A knee angle the linkage cannot reach is not checked (the
** session's own kinematics refuses it).  Returns 0 when every pose is clear
** (res filled with the least clearance), -1 with the reason in err (the
** pair, the knee angle, the overlap in mm) at the first pose that overlaps.
*/
int kx_clear_check(const kx_model *m, double knee_lo, double knee_hi, double step,
                   kx_clear_result *res, char *err, size_t errsz);

#endif
