/*
** kx_design — a device design applied to the model (see kx_design.h).
*/
#include "kx_design.h"
#include "kx_model_build.h"
#include "kx_base.h"
#include "kx_clear.h"
#include "kx_kin.h"
#include "kx_meshgen.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CONT_STEP 0.25e-3        /* largest parameter change per continuation step, m */
#define CONT_MAX 4000            /* continuation steps at most */
#define RANGE_STEP (0.5 * KX_DEG)   /* knee step of the range check */

const char *const kx_design_key[KX_NDESIGN] = {
    "O_x_mm", "O_y_mm", "AB_mm", "BC_mm", "CD_mm", "ED_mm", "EF_mm", "GH_mm"
};

/* The element each parameter's mesh belongs to. */
static const int param_body[KX_NDESIGN] = { 0, 0, 3, 3, 4, 5, 5, 7 };

static double *field(kx_geometry *g, int i)
{
    switch (i) {
    case KX_DES_O_X: return &g->O[0];
    case KX_DES_O_Y: return &g->O[1];
    case KX_DES_AB: return &g->AB;
    case KX_DES_BC: return &g->BC;
    case KX_DES_CD: return &g->CD;
    case KX_DES_ED: return &g->ED;
    case KX_DES_EF: return &g->EF;
    default: return &g->GH;
    }
}

void kx_design_of(const kx_geometry *g, kx_design *d)
{
    kx_geometry c = *g;
    d->given = 0;
    for (int i = 0; i < KX_NDESIGN; i++) d->v[i] = *field(&c, i);
}

void kx_design_apply(const kx_design *d, const kx_geometry *shipped, kx_geometry *out)
{
    *out = *shipped;
    for (int i = 0; i < KX_NDESIGN; i++) *field(out, i) = d->v[i];
}

unsigned kx_design_elements(const kx_design *d, const kx_geometry *shipped)
{
    kx_geometry c = *shipped;
    unsigned e = 0;
    for (int i = 0; i < KX_NDESIGN; i++)
        if (d->v[i] != *field(&c, i)) e |= 1u << param_body[i];
    return e;
}

int kx_design_differs(const kx_design *d, const kx_geometry *shipped)
{
    return kx_design_elements(d, shipped) != 0;
}

/* The design's values as a short text, for messages ("AB 44.18 mm, ..."). */
static void changed_text(const kx_design *d, const kx_geometry *g0, char *buf, size_t bufsz)
{
    kx_geometry c = *g0;
    size_t p = 0;
    buf[0] = 0;
    for (int i = 0; i < KX_NDESIGN && p < bufsz; i++)
        if (d->v[i] != *field(&c, i)) {
            int n = snprintf(buf + p, bufsz - p, "%s%.*s %.6g", p ? ", " : "",
                             (int)(strlen(kx_design_key[i]) - 3), kx_design_key[i],
                             d->v[i] * 1e3);
            if (n < 0) break;
            p += (size_t)n;
        }
    if (p < bufsz) snprintf(buf + p, bufsz - p, " mm");
}

/*
** Continuation of the knee-0 assembly from the shipped geometry to the
** design's: q in/out.  Returns the steps taken, or -1 with the reason.
*/
static int continuation(const kx_model_spec *spec, const kx_design *d,
                        const kx_patient *pt, double q[KX_NQ], char *err, size_t errsz)
{
    kx_model_spec s = *spec;
    kx_design d0;
    kx_design_of(&spec->geom, &d0);
    double span = 0.0;
    for (int i = 0; i < KX_NDESIGN; i++) span = fmax(span, fabs(d->v[i] - d0.v[i]));
    int n = (int)ceil(span / CONT_STEP);
    if (n < 1) n = 1;
    if (n > CONT_MAX) n = CONT_MAX;
    kx_model *m = malloc(sizeof *m);
    if (!m) {
        snprintf(err, errsz, "out of memory");
        return -1;
    }
    char msg[256];
    if (kx_model_geometry(&s, pt, m, msg, sizeof msg) != 0 ||
        kx_kin_assemble(m, 0.0, q, msg, sizeof msg) != 0 ||
        kx_kin_close_knee(m, 0.0, q, msg, sizeof msg) != 0) {
        snprintf(err, errsz, "the shipped linkage does not assemble: %s", msg);
        free(m);
        return -1;
    }
    for (int k = 1; k <= n; k++) {
        kx_design dk = *d;
        double t = (double)k / n;
        for (int i = 0; i < KX_NDESIGN; i++)
            dk.v[i] = k == n ? d->v[i] : d0.v[i] + t * (d->v[i] - d0.v[i]);
        kx_design_apply(&dk, &spec->geom, &s.geom);
        if (kx_model_geometry(&s, pt, m, msg, sizeof msg) != 0 ||
            kx_kin_close_knee(m, 0.0, q, msg, sizeof msg) != 0) {
            snprintf(err, errsz, "the linkage does not assemble (followed from the shipped "
                     "design, it stops closing %.0f%% of the way: %s)", 100.0 * t, msg);
            free(m);
            return -1;
        }
    }
    free(m);
    return n;
}

/* Stroke and transmission over [lo, hi] along the branch from knee 0. */
static int range_check(const kx_model *model, const kx_limits *lim, kx_design_report *rep,
                       char *err, size_t errsz)
{
    kx_model *m = malloc(sizeof *m);
    if (!m) {
        snprintf(err, errsz, "out of memory");
        return -1;
    }
    *m = *model;                 /* shallow: meshes are not touched */
    m->limits.stroke_min = lim->stroke_min;
    m->limits.stroke_max = lim->stroke_max;
    rep->stroke_min = INFINITY;
    rep->stroke_max = -INFINITY;
    rep->min_transmission = INFINITY;
    int rc = 0;
    for (int dir = 0; dir < 2 && rc == 0; dir++) {
        double end = dir == 0 ? lim->knee_max : lim->knee_min;
        double q[KX_NQ];
        memcpy(q, m->ref_pose, sizeof q);
        int n = (int)ceil(fabs(end) / RANGE_STEP);
        for (int k = 0; k <= n && rc == 0; k++) {
            double th = n ? end * k / n : 0.0;
            char msg[256];
            if (th < lim->knee_min - 1e-12 || th > lim->knee_max + 1e-12) {
                if (kx_kin_close_knee(m, th, q, msg, sizeof msg) != 0) {
                    snprintf(err, errsz, "the linkage does not reach the knee range: %s", msg);
                    rc = -1;
                }
                continue;
            }
            kx_pose p;
            if (kx_kin_solve_knee(m, th, q, &p, msg, sizeof msg) != 0) {
                if (strstr(msg, "stroke"))
                    snprintf(err, errsz, "the actuator leaves its stroke in the knee range "
                             "[%.6g, %.6g] deg: %s", lim->knee_min / KX_DEG, lim->knee_max / KX_DEG,
                             msg);
                else if (strstr(msg, "transmission"))
                    snprintf(err, errsz, "a transmission angle drops under %.0f deg in the "
                             "knee range [%.6g, %.6g] deg: %s", KX_MIN_TRANSMISSION / KX_DEG,
                             lim->knee_min / KX_DEG, lim->knee_max / KX_DEG, msg);
                else
                    snprintf(err, errsz, "the linkage does not reach the knee range: %s", msg);
                rc = -1;
                break;
            }
            memcpy(q, p.q, sizeof q);
            rep->stroke_min = fmin(rep->stroke_min, p.q[KX_Q_S1]);
            rep->stroke_max = fmax(rep->stroke_max, p.q[KX_Q_S1]);
            for (int t = 0; t < KX_NTR; t++)
                rep->min_transmission = fmin(rep->min_transmission, p.transmission[t]);
        }
    }
    free(m);
    return rc;
}

int kx_design_build(const kx_model_spec *spec, const kx_design *d,
                    const kx_mesh meshes[KX_NBODY], const kx_patient *patient,
                    const kx_limits *lim, kx_model *out, kx_design_report *rep,
                    char *err, size_t errsz)
{
    kx_design_report r;
    memset(&r, 0, sizeof r);
    if (rep) *rep = r;
    if (!d || !kx_design_differs(d, &spec->geom))
        return kx_model_build(spec, meshes, patient, out, err, errsz);
    if (!lim) lim = &spec->limits;
    char what[256], msg[512];
    changed_text(d, &spec->geom, what, sizeof what);
    const kx_patient *pt = patient ? patient : &spec->patient_default;

    /* 1. the branch, followed from the shipped design */
    double q[KX_NQ];
    int steps = continuation(spec, d, pt, q, msg, sizeof msg);
    if (steps < 0) {
        memset(out, 0, sizeof *out);
        snprintf(err, errsz, "design (%s): %s", what, msg);
        return -1;
    }

    /* 2. the changed elements' meshes, regenerated at the new lengths */
    kx_model_spec s = *spec;
    kx_design_apply(d, &spec->geom, &s.geom);
    unsigned regen = kx_design_elements(d, &spec->geom);
    kx_meshgen_geom mg;
    kx_meshgen_geom_from_spec(&s, &mg);
    kx_mesh mesh[KX_NBODY];
    memset(mesh, 0, sizeof mesh);
    int rc = 0;
    for (int i = 0; i < KX_NBODY && rc == 0; i++)
        rc = (regen & (1u << i)) ? kx_meshgen_element(&mg, i, 1e-3, &mesh[i], msg, sizeof msg)
                                 : kx_mesh_copy(&mesh[i], &meshes[i], msg, sizeof msg);
    if (rc == 0) rc = kx_model_build_seeded(&s, mesh, pt, q, out, msg, sizeof msg);
    for (int i = 0; i < KX_NBODY; i++) kx_mesh_free(&mesh[i]);
    if (rc != 0) {
        /* kx_model_build's assembly at knee 0 checks the stroke there */
        snprintf(err, errsz, "design (%s): %s%s", what,
                 strstr(msg, "stroke") ? "the actuator leaves its stroke: " : "", msg);
        return -1;
    }

    /* 3. stroke, transmission and clearance over the knee range */
    r.applied = 1;
    r.steps = steps;
    r.regenerated = regen;
    if (range_check(out, lim, &r, msg, sizeof msg) != 0) {
        snprintf(err, errsz, "design (%s): %s", what, msg);
        kx_model_free(out);
        return -1;
    }
    kx_clear_result cr;
    if (kx_clear_check(out, lim->knee_min, lim->knee_max, KX_MODEL_CLEAR_STEP, &cr,
                       msg, sizeof msg) != 0) {
        snprintf(err, errsz, "design (%s): %s%s", what,
                 strstr(msg, "interferes") ? "" : "the linkage interferes with itself: ", msg);
        kx_model_free(out);
        return -1;
    }
    r.min_clearance = cr.clearance;
    if (rep) *rep = r;
    return 0;
}
