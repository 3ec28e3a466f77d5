/*
** kx_model — building the immutable mechanism model for a patient.
*/
#include "kx_model.h"
#include "kx_base.h"
#include "kx_bounds.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

const char *const kx_solver_name[KX_NSOLVER + 1] = { "dantzig", "lemke", "pgs", NULL };
const char *const kx_layout_name[KX_NLAYOUT + 1] = { "chains", "single", NULL };


const char *const kx_point_name[KX_NPOINT] = {
    "O", "A", "B", "C", "D", "E", "F", "G", "H", "I"
};
const char *const kx_body_name[KX_NBODY] = {
    "thigh_frame", "cylinder", "rod", "rocker3", "coupler", "rocker5",
    "link6", "tibia"
};
const char *const kx_joint_name[KX_NJOINT] = {
    "O", "A", "B", "C", "D", "E", "F", "G", "H"
};
const int kx_joint_body[KX_NJOINT][2] = {
    {0, 1}, {2, 3}, {0, 3}, {3, 4}, {4, 5}, {0, 5}, {5, 6}, {6, 7}, {0, 7}
};

static const char *const default_mesh[KX_NBODY] = {
    "thigh_frame.obj", "cylinder.obj", "rod.obj", "rocker3.obj",
    "coupler.obj", "rocker5.obj", "link6.obj", "tibia.obj"
};

void kx_drive_ideal(kx_drive_param *d)
{
    memset(d, 0, sizeof *d);
    snprintf(d->name, sizeof d->name, "ideal");
    d->ideal = 1;
}

void kx_model_set_drive(kx_model *m, const kx_drive_param *d)
{
    m->drive = *d;
    m->rotor_mass = kx_drive_rotor_mass(d);
}

void kx_model_spec_default(kx_model_spec *s)
{
    memset(s, 0, sizeof *s);
    kx_drive_ideal(&s->drive[0]);
    s->ndrive = 1;
    kx_geometry *g = &s->geom;
    g->O[0] = 6.62e-3;   g->O[1] = -257.91e-3;
    g->B[0] = 0.0;       g->B[1] = 0.0;
    g->E[0] = -73.99e-3; g->E[1] = -385.74e-3;
    g->H[0] = 0.0;       g->H[1] = -419.87e-3;
    g->L2 = 0.200;
    g->AB = 39.18e-3; g->BC = 63.8e-3; g->beta = 180.0 * KX_DEG;
    g->CD = 0.392;
    g->ED = 39.18e-3; g->EF = 0.060; g->DF = 0.090;
    g->GF = 75.76e-3;
    g->GH = 0.030; g->delta = 166.2 * KX_DEG;
    g->HI = 0.250;
    s->ref_height = 1.70;
    s->femur_factor = 0.245;
    s->shank_factor = 0.246;
    s->limb_mass_factor = 0.061;
    s->limb_com_factor = 0.606;
    s->limb_gyr_factor = 0.416;
    s->gravity = 9.81;
    s->limits.knee_min = -5.0 * KX_DEG;
    s->limits.knee_max = 90.0 * KX_DEG;
    s->limits.stroke_min = 0.010;
    s->limits.stroke_max = 0.100;
    s->limits.force_max = 2500.0;
    s->limits.knee_vel_max = 360.0 * KX_DEG;
    s->solver.dt = 2.5e-3;
    s->solver.solver = KX_SOLVER_DANTZIG;
    s->solver.layout = KX_LAYOUT_CHAINS;
    s->solver.iterations = 50;
    s->solver.cfm = 1e-12;
    s->solver.erp = 1.0;
    s->solver.preroll_steps = 20;
    s->patient_default.height = 1.70;
    s->patient_default.mass = 72.0;
    s->patient_default.limb_load = 0;
    for (int i = 0; i < KX_NBODY; i++) {
        snprintf(s->element[i].mesh, sizeof s->element[i].mesh, "%s",
                 default_mesh[i]);
        s->element[i].density = 2700.0;
        s->element[i].mass_override = 0.0;
    }
    s->element[1].mass_override = 0.9;
    s->element[2].mass_override = 0.25;
    s->thigh_split_y = -0.322;
}

void kx_model_free(kx_model *m)
{
    if (!m) return;
    for (int i = 0; i < KX_NBODY; i++) kx_mesh_free(&m->mesh[i]);
}

static int finite_pos(double v) { return isfinite(v) && v > 0; }

/* The geometry part of a build: patient, limits, solver, the scaled
** geometry and alpha (no meshes). */
static int build_geometry(const kx_model_spec *spec, const kx_patient *patient,
                          kx_model *out, char *err, size_t errsz)
{
    memset(out, 0, sizeof *out);
    const kx_patient *pt = patient ? patient : &spec->patient_default;
    if (kx_bound_check(KX_BOUND_HEIGHT_M, pt->height, "patient height", err, errsz) ||
        kx_bound_check(KX_BOUND_MASS_KG, pt->mass, "patient mass", err, errsz))
        return -1;
    const kx_geometry *g0 = &spec->geom;
    double lens[] = { g0->L2, g0->AB, g0->BC, g0->CD, g0->ED, g0->EF,
                      g0->DF, g0->GF, g0->GH, g0->HI };
    for (size_t i = 0; i < sizeof lens / sizeof lens[0]; i++)
        if (!finite_pos(lens[i])) {
            snprintf(err, errsz, "model geometry: length #%zu is %g m, "
                     "expected a positive number", i, lens[i]);
            return -1;
        }
    out->patient = *pt;
    out->limits = spec->limits;
    kx_drive_ideal(&out->drive);
    out->rotor_mass = 0.0;
    out->solver = spec->solver;
    out->gravity = spec->gravity;
    out->geom = *g0;

    /* Patient scaling: the femur-equivalent length follows femur_factor*h;
    ** E and H move down by delta and the coupler CD grows by delta. */
    double delta = spec->femur_factor * (pt->height - spec->ref_height);
    out->delta_femur = delta;
    out->geom.E[1] -= delta;
    out->geom.H[1] -= delta;
    out->geom.CD += delta;

    /* Element 5: alpha is the angle F-E-D of the triangle ED, EF, DF. */
    const kx_geometry *g = &out->geom;
    double c = (g->ED * g->ED + g->EF * g->EF - g->DF * g->DF)
             / (2.0 * g->ED * g->EF);
    if (!(c > -1.0 && c < 1.0)) {
        snprintf(err, errsz, "model geometry: element 5 sides ED %.2f, EF %.2f, "
                 "DF %.2f mm do not form a triangle",
                 g->ED * 1e3, g->EF * 1e3, g->DF * 1e3);
        return -1;
    }
    out->alpha = acos(c);
    return 0;
}

int kx_model_geometry(const kx_model_spec *spec, const kx_patient *patient,
                      kx_model *out, char *err, size_t errsz)
{
    return build_geometry(spec, patient, out, err, errsz);
}
