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
} kx_script_patient;

/* Allowed keys, for the callers' key checks (NULL-terminated). */
extern const char *const kx_script_patient_keys[];   /* under patient: */

/*
** Parses the keys after the phases are parsed (phases' start times,
** durations and ramps known).  Every value is range-checked with its
** FILE:LINE:COL.  Returns 0 or -1.
*/
int kx_script_patient_parse(const struct kx_yaml_node *root,
                            const struct kx_model_spec *mspec, struct kx_script *s,
                            char *err, size_t errsz);

void kx_script_patient_free(kx_script_patient *p);

#endif
