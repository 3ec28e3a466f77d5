/*
** kx_model_build — the model for a patient assembled (see kx_model_build.h):
** the part of building a model that needs the kinematics and the clearance
** check, kept apart from kx_model so that kx_kin and kx_clear, which work on
** a kx_model, depend on it and not the other way round.
*/
#include "kx_model_build.h"
#include "kx_base.h"
#include "kx_clear.h"
#include "kx_kin.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static void body_from_massprops(kx_body *b, const kx_massprops *mp)
{
    b->mass = mp->mass;
    memcpy(b->com, mp->com, sizeof b->com);
    memcpy(b->inertia, mp->inertia, sizeof b->inertia);
}

/* Combines two bodies given in the same frame (parallel-axis theorem). */
static void body_combine(kx_body *out, const kx_body *a, const kx_body *b)
{
    kx_body r;
    memset(&r, 0, sizeof r);
    r.mass = a->mass + b->mass;
    if (r.mass <= 0) { *out = r; return; }
    for (int k = 0; k < 3; k++)
        r.com[k] = (a->mass * a->com[k] + b->mass * b->com[k]) / r.mass;
    const kx_body *parts[2] = { a, b };
    for (int p = 0; p < 2; p++) {
        double d[3];
        for (int k = 0; k < 3; k++) d[k] = parts[p]->com[k] - r.com[k];
        double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                r.inertia[i][j] += parts[p]->inertia[i][j]
                    + parts[p]->mass * ((i == j ? dd : 0.0) - d[i] * d[j]);
    }
    *out = r;
}

static int build(const kx_model_spec *spec, const kx_mesh meshes[KX_NBODY],
                 const kx_patient *patient, const double *seed, int check_clear,
                 kx_model *out, char *err, size_t errsz)
{
    if (kx_model_geometry(spec, patient, out, err, errsz) != 0) return -1;
    const kx_patient *pt = &out->patient;
    const kx_geometry *g0 = &spec->geom;
    double delta = out->delta_femur;

    /* Meshes and mass properties. */
    for (int i = 0; i < KX_NBODY; i++) {
        char msg[256];
        if (kx_mesh_copy(&out->mesh[i], &meshes[i], msg, sizeof msg) != 0) {
            snprintf(err, errsz, "%s: %s", kx_body_name[i], msg);
            kx_model_free(out);
            return -1;
        }
    }
    if (delta != 0.0) {
        kx_mesh_stretch(&out->mesh[4], 0, 0.5 * g0->CD, +1, delta);
        kx_mesh_stretch(&out->mesh[0], 1, spec->thigh_split_y, -1, -delta);
    }
    for (int i = 0; i < KX_NBODY; i++) {
        kx_massprops mp;
        char msg[256];
        if (kx_mesh_massprops(&out->mesh[i], spec->element[i].density,
                              spec->element[i].mass_override, &mp,
                              msg, sizeof msg) != 0) {
            snprintf(err, errsz, "%s mesh (%s): %s", kx_body_name[i],
                     spec->element[i].mesh, msg);
            kx_model_free(out);
            return -1;
        }
        body_from_massprops(&out->structure[i], &mp);
        out->body[i] = out->structure[i];
    }

    /* Passive limb load on element 7 (Winter): shank + foot. The limb is
    ** taken as a body of revolution about the tibia axis (x of element 7):
    ** transverse inertia m k^2 about its centre; its axial inertia is not in
    ** Winter's tables and is set to a tenth of that (it does not enter the
    ** planar dynamics). */
    memset(&out->limb, 0, sizeof out->limb);
    if (pt->limb_load) {
        double ls = spec->shank_factor * pt->height;
        double lm = spec->limb_mass_factor * pt->mass;
        double k = spec->limb_gyr_factor * ls;
        out->limb.mass = lm;
        out->limb.com[0] = spec->limb_com_factor * ls;
        out->limb.inertia[0][0] = 0.1 * lm * k * k;
        out->limb.inertia[1][1] = lm * k * k;
        out->limb.inertia[2][2] = lm * k * k;
        body_combine(&out->body[7], &out->structure[7], &out->limb);
    }

    /* The reference assembly at knee 0 (closed form on the paper's branch,
    ** or from a seed that followed the branch, kx_design). */
    kx_pose p;
    char msg[256];
    if (seed) memcpy(out->ref_pose, seed, sizeof out->ref_pose);
    if ((!seed && kx_kin_assemble(out, 0.0, out->ref_pose, msg, sizeof msg) != 0) ||
        kx_kin_solve_knee(out, 0.0, out->ref_pose, &p, msg, sizeof msg) != 0) {
        snprintf(err, errsz, "model does not assemble at knee 0: %s", msg);
        kx_model_free(out);
        return -1;
    }
    memcpy(out->ref_pose, p.q, sizeof out->ref_pose);
    if (!check_clear) return 0;

    /* The linkage must not interfere with itself at the patient's size
    ** (kx_clear.h) anywhere in the device's knee range. */
    if (kx_clear_check(out, out->limits.knee_min, out->limits.knee_max,
                       KX_MODEL_CLEAR_STEP, NULL, msg, sizeof msg) != 0) {
        snprintf(err, errsz, "patient height %.3g m: %s; this height is not supported "
                 "by the device's geometry (README: patient scaling)", pt->height, msg);
        kx_model_free(out);
        return -1;
    }
    return 0;
}

int kx_model_build(const kx_model_spec *spec, const kx_mesh meshes[KX_NBODY],
                   const kx_patient *patient, kx_model *out,
                   char *err, size_t errsz)
{
    return build(spec, meshes, patient, NULL, 1, out, err, errsz);
}

int kx_model_build_seeded(const kx_model_spec *spec, const kx_mesh meshes[KX_NBODY],
                          const kx_patient *patient, const double seed[7], kx_model *out,
                          char *err, size_t errsz)
{
    return build(spec, meshes, patient, seed, 0, out, err, errsz);
}
