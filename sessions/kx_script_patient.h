/*
** kx_script_patient — the script's patient-torque and thigh keys (issue 12):
** patient.{passive, spasticity, effort, resistance_Nm}, thigh.{motion,
** hip_deg} and each phase's patient: overrides.  Kept apart from
** kx_script.c; the format is in sessions/README.md.
*/
#ifndef KX_SCRIPT_PATIENT_H
#define KX_SCRIPT_PATIENT_H

#include <stddef.h>
#include "kx_patient.h"
#include "kx_thigh.h"

struct kx_script;
struct kx_yaml_node;
struct kx_model_spec;

/* What the script says (SI); the limb and gravity fields of spec are left
** for the runner to fill from the model. */
typedef struct kx_script_patient {
    kx_patient_spec spec;         /* spec.step points at steps */
    kx_pat_step *steps;           /* one per phase, owned */
    int thigh_curve;              /* 1: thigh.motion: curve */
    double hip;                   /* rad, thigh.hip_deg (fixed thigh) */
    char where[320];              /* location of patient: (or "") */
    char where_thigh[320];        /* location of thigh.motion (or "") */
    kx_gait_curve *hip_curve, *ankle_curve;  /* curve only, kx_script_load_thigh; owned */
    kx_thigh thigh;               /* what the runner follows (curves filled by _load_thigh) */
} kx_script_patient;


/*
** Parses the keys into *p after the phases are parsed (phases[0..nphases):
** their start times, durations and ramps known; steady and limb_load the
** script's).  Every value is range-checked with its
** FILE:LINE:COL.  Returns 0 or -1.
*/
struct kx_phase;
int kx_script_patient_parse(const struct kx_yaml_node *root,
                            const struct kx_model_spec *mspec, const struct kx_phase *phases,
                            int nphases, int steady, int limb_load, kx_script_patient *p,
                            char *err, size_t errsz);

/*
** For thigh.motion: curve, loads the hip (and ankle) curves from the
** script's gait (its name or CSV path, gait_is_file): the built-in cgm23 (its hip_mean_deg and ankle_mean_deg
** columns) or a CSV gait's hip_deg column (the ankle is then ankle_deg).
** Nothing to do for a fixed thigh.  Returns 0, or -1 with "FILE:LINE:COL: ...".
*/
int kx_script_load_thigh(kx_script_patient *p, const char *gait, int gait_is_file,
                         const char *asset_dir, char *err, size_t errsz);

void kx_script_patient_free(kx_script_patient *p);

#endif
