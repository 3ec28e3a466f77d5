/*
** kx_model — the knee exoskeleton mechanism (Dumitru, Copilusi et al.).
**
** Model/data split: a kx_model is built once from a kx_model_spec (what the
** model file says, converted to SI), the element meshes and the patient, and
** is read-only afterwards.  Everything is SI inside: m, kg, s, N, rad.
**
** Thigh frame: origin at the hip pivot B, x anterior, y superior, z lateral;
** gravity along -y.  Element ids follow the paper: 1 actuator cylinder,
** 2 actuator rod, 3 rocker about B, 4 coupler, 5 rocker about E, 6 link,
** 7 tibia; id 0 is the thigh frame (the fixed base).
**
** Element frames (z out of the plane, y = z x x):
**   1 origin O, x along phi1    2 origin A, x along phi1
**   3 origin B, x along phi3    4 origin D, x along phi4
**   5 origin E, x along phi5    6 origin G, x along phi6
**   7 origin H, x along phi7 (tibia axis, H towards the ankle)
**   0 the thigh frame itself.
*/
#ifndef KX_MODEL_H
#define KX_MODEL_H

#include <stddef.h>
#include "kx_mesh.h"
#include "kx_drive.h"
#include "kx_base.h"        /* KX_PI */

#define KX_NBODY 8          /* 0 thigh frame, 1..7 moving elements */

enum kx_point {
    KX_PT_O, KX_PT_A, KX_PT_B, KX_PT_C, KX_PT_D,
    KX_PT_E, KX_PT_F, KX_PT_G, KX_PT_H, KX_PT_I, KX_NPOINT
};
extern const char *const kx_point_name[KX_NPOINT];   /* "O", "A", ... "I" */
extern const char *const kx_body_name[KX_NBODY];     /* "thigh_frame", "cylinder", ... */

/* The joints (declared once: the reference's and Bullet's reactions, the
** runner's samples and the logs all use this order). */
enum kx_joint { KX_J_O, KX_J_A, KX_J_B, KX_J_C, KX_J_D, KX_J_E, KX_J_F,
                KX_J_G, KX_J_H, KX_NJOINT };
extern const char *const kx_joint_name[KX_NJOINT];   /* "O", "A", ... "H" */
/* The two elements each joint connects: kx_joint_body[j] = {lower, higher}. */
extern const int kx_joint_body[KX_NJOINT][2];

/* Geometry at the reference patient height (the paper's table), SI. */
typedef struct kx_geometry {
    double O[2], B[2], E[2], H[2];   /* fixed pivots in the thigh frame, m */
    double L2;                       /* actuator length O->A = S1 + L2, m */
    double AB, BC, beta;             /* element 3: m, m, rad (angle C-B-A) */
    double CD;                       /* element 4, m */
    double ED, EF, DF;               /* element 5, m (alpha follows) */
    double GF;                       /* element 6, m */
    double GH, delta;                /* element 7: m, rad */
    double HI;                       /* point I on the tibia axis below H, m */
} kx_geometry;

typedef struct kx_limits {
    double knee_min, knee_max;       /* knee flexion range, rad */
    double stroke_min, stroke_max;   /* S1 range, m */
    double force_max;                /* |actuator force| limit, N */
    double knee_vel_max;             /* |knee velocity| limit, rad/s */
} kx_limits;

typedef struct kx_patient {
    double height;                   /* m */
    double mass;                     /* kg */
    int limb_load;                   /* 1: element 7 carries shank + foot */
} kx_patient;

enum kx_solver_kind { KX_SOLVER_DANTZIG, KX_SOLVER_LEMKE, KX_SOLVER_PGS, KX_NSOLVER };
enum kx_layout_kind { KX_LAYOUT_CHAINS, KX_LAYOUT_SINGLE, KX_NLAYOUT };
/* Their names in the model file and run.json, by enum, NULL-terminated:
** "dantzig", "lemke", "pgs"; "chains", "single". */
extern const char *const kx_solver_name[KX_NSOLVER + 1];
extern const char *const kx_layout_name[KX_NLAYOUT + 1];

typedef struct kx_solver {
    double dt;                       /* time step, s */
    int solver;                      /* enum kx_solver_kind */
    int layout;                      /* enum kx_layout_kind */
    int iterations;                  /* solver iterations */
    double cfm;                      /* global constraint force mixing */
    double erp;                      /* global error reduction parameter */
    int preroll_steps;               /* steps simulated before t0 */
} kx_solver;

#define KX_MAX_DRIVES 8               /* `ideal` and up to 7 named drives */

typedef struct kx_element_spec {
    char mesh[64];                   /* mesh file name under assets/meshes */
    double density;                  /* kg/m^3 */
    double mass_override;            /* kg; <= 0: mass = density x volume */
} kx_element_spec;

/* Everything the model file gives, in SI. */
typedef struct kx_model_spec {
    kx_geometry geom;                /* at ref_height */
    double ref_height;               /* m, the height the geometry is for (1.70) */
    double femur_factor;             /* femur-equivalent length / height (0.245) */
    double shank_factor;             /* shank length / height (0.246, Winter) */
    double limb_mass_factor;         /* shank+foot mass / body mass (0.061) */
    double limb_com_factor;          /* shank+foot CoM below knee / shank length (0.606) */
    double limb_gyr_factor;          /* radius of gyration about CoM / shank length (0.416) */
    double gravity;                  /* m/s^2, along -y */
    kx_limits limits;                /* device limits */
    kx_solver solver;                /* Bullet settings */
    kx_patient patient_default;      /* 1.70 m, 72 kg, no limb load */
    kx_element_spec element[KX_NBODY];
    double thigh_split_y;            /* thigh mesh: vertices below this y stretch, m */
    /* issue 13: the named drives of the model file's optional `drive:`
    ** section; drive[0] is always the built-in `ideal` (the force source) */
    kx_drive_param drive[KX_MAX_DRIVES];
    int ndrive;
} kx_model_spec;

/* Mass properties of a body in its element frame. */
typedef struct kx_body {
    double mass;                     /* kg */
    double com[3];                   /* m, element frame */
    double inertia[3][3];            /* about the CoM, element frame, kg m^2 */
} kx_body;

typedef struct kx_model {
    kx_geometry geom;                /* after patient scaling */
    double alpha;                    /* angle F-E-D of element 5, rad (from ED, EF, DF) */
    double delta_femur;              /* patient scaling shift, m (0 at ref_height) */
    kx_limits limits;
    kx_solver solver;
    kx_patient patient;
    double gravity;                  /* m/s^2 */
    kx_body body[KX_NBODY];          /* element 7 includes the limb load when on */
    kx_body structure[KX_NBODY];     /* mesh-only mass properties (no limb load) */
    kx_body limb;                    /* the limb load alone, element-7 frame (mass 0 if off) */
    kx_mesh mesh[KX_NBODY];          /* meshes after patient scaling, element frames, m */
    double ref_pose[7];              /* assembly at knee 0: phi1,S1,phi3,phi4,phi5,phi6,phi7 */
    /* issue 13: the drive the session chose (kx_model_build sets `ideal`;
    ** kx_model_set_drive changes it before a sim is created) and its rotor
    ** inertia seen at the slide J (2 pi i / p)^2 (0 for ideal), kg */
    kx_drive_param drive;
    double rotor_mass;
} kx_model;

void kx_model_free(kx_model *m);

/* Chooses the model's drive (copied) and its rotor mass at the slide. */
void kx_model_set_drive(kx_model *m, const kx_drive_param *d);

/* Fills d with the built-in ideal drive (name "ideal"). */
void kx_drive_ideal(kx_drive_param *d);

/*
** The geometry part of kx_model_build (kx_model_build.h) only: patient, limits, solver, the
** patient-scaled geometry and alpha; no meshes, no masses, no assembly
** (enough for kx_kin on the positions).  Nothing to free.  Returns 0, or -1
** with the reason (patient out of range, a length not positive, element 5
** not a triangle).
*/
int kx_model_geometry(const kx_model_spec *spec, const kx_patient *patient,
                      kx_model *out, char *err, size_t errsz);

/* Fills a spec with the paper's values (used by tests and as the documented
** defaults; the model file is the source of truth at run time). */
void kx_model_spec_default(kx_model_spec *spec);

#endif
