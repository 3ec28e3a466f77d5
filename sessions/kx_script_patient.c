/*
** kx_script_patient — patient-torque and thigh keys of a session script
** (see kx_script_patient.h and sessions/README.md).
*/
#include "kx_script_patient.h"
#include "kx_base.h"
#include "kx_phase.h"
#include "kx_model.h"
#include "kx_yaml.h"
#include "kx_keys.h"
#include "kx_gait_csv.h"
#include "kx_path.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>



/* The per-phase scalars (session level or a phase's override). */
static int parse_scalars(const kx_yaml_node *n, int session, double v[KX_PAT_NCHAN],
                         const kx_yaml_node *where[KX_PAT_NCHAN], char *err, size_t errsz)
{
    const kx_yaml_node *x;
    if ((x = kx_yaml_map_find(n, "passive"))) {
        if (kx_yaml_expect_mapping(x, NULL, err, errsz)) return -1;
        if (!session &&
            kx_yaml_map_check_keys(x, kx_keys_allowed_phase("passive"), NULL, err, errsz))
            return -1;
        if (kx_keys_get_number(x, "passive", "scale", 1, v[KX_PAT_SCALE], &v[KX_PAT_SCALE],
                               err, errsz))
            return -1;
        if ((where[KX_PAT_SCALE] = kx_yaml_map_find(x, "scale")) == NULL && !session)
            where[KX_PAT_SCALE] = x;
    }
    if ((x = kx_yaml_map_find(n, "spasticity"))) {
        double g;
        if (kx_yaml_expect_mapping(x, NULL, err, errsz)) return -1;
        if (!session &&
            kx_yaml_map_check_keys(x, kx_keys_allowed_phase("spasticity"), NULL, err, errsz))
            return -1;
        if (kx_keys_get_number(x, "spasticity", "gain_Nm_s_rad", 1, v[KX_PAT_GAIN], &g,
                               err, errsz))
            return -1;
        v[KX_PAT_GAIN] = g;
        if ((where[KX_PAT_GAIN] = kx_yaml_map_find(x, "gain_Nm_s_rad")) == NULL && !session)
            where[KX_PAT_GAIN] = x;
    }
    if (kx_keys_get_number(n, "patient", "effort", 1, v[KX_PAT_EFFORT], &v[KX_PAT_EFFORT],
                           err, errsz) ||
        kx_keys_get_number(n, "patient", "resistance_Nm", 1, v[KX_PAT_RESIST],
                           &v[KX_PAT_RESIST], err, errsz))
        return -1;
    if ((x = kx_yaml_map_find(n, "effort"))) where[KX_PAT_EFFORT] = x;
    if ((x = kx_yaml_map_find(n, "resistance_Nm"))) where[KX_PAT_RESIST] = x;
    return 0;
}

static int parse_session(const kx_yaml_node *pn, const kx_model_spec *mspec,
                         kx_script_patient *p, const kx_yaml_node *where[KX_PAT_NCHAN],
                         char *err, size_t errsz)
{
    kx_patient_spec *sp = &p->spec;
    const kx_yaml_node *x;
    sp->v0[KX_PAT_SCALE] = kx_keys_find("passive", "scale")->def;
    sp->damping = kx_keys_find("passive", "damping_Nm_s_rad")->def;
    sp->delay = kx_keys_find("spasticity", "delay_s")->def;
    if (!pn) return 0;
    kx_yaml_where(pn, p->where, sizeof p->where);
    if ((x = kx_yaml_map_find(pn, "passive"))) {
        char model[32];
        double ankle;
        if (kx_yaml_expect_mapping(x, NULL, err, errsz) ||
            kx_yaml_map_check_keys(x, kx_keys_allowed("passive"), NULL, err, errsz) ||
            kx_yaml_get_string(x, "model", sizeof model - 1, "none", model, sizeof model,
                               err, errsz))
            return -1;
        if (strcmp(model, "riener1999") == 0)
            sp->passive_model = KX_PASSIVE_RIENER1999;
        else if (strcmp(model, "none") == 0)
            sp->passive_model = KX_PASSIVE_NONE;
        else
            return kx_yaml_error(kx_yaml_map_find(x, "model"), err, errsz,
                                 "expected riener1999 or none, got '%s'", model);
        if (kx_keys_get_number(x, "passive", "damping_Nm_s_rad", 0, 0, &sp->damping, err,
                               errsz) ||
            kx_keys_get_number(x, "passive", "ankle_deg", 0, 0, &ankle, err, errsz))
            return -1;
        sp->ankle = ankle * KX_DEG;
    }
    if ((x = kx_yaml_map_find(pn, "spasticity"))) {
        double th;
        const kx_yaml_node *d;
        if (kx_yaml_expect_mapping(x, NULL, err, errsz) ||
            kx_yaml_map_check_keys(x, kx_keys_allowed("spasticity"), NULL, err, errsz) ||
            kx_keys_get_number(x, "spasticity", "threshold_deg_s", 0, 0, &th, err, errsz) ||
            kx_keys_get_number(x, "spasticity", "delay_s", 0, 0, &sp->delay, err, errsz))
            return -1;
        sp->threshold = th * KX_DEG;
        /* the delay is a whole number of physics steps */
        if ((d = kx_yaml_map_find(x, "delay_s")) && mspec && mspec->solver.dt > 0) {
            double k2 = sp->delay / mspec->solver.dt;
            if (fabs(k2 - floor(k2 + 0.5)) > 1e-6)
                return kx_yaml_error(d, err, errsz, "expected a delay that is a whole number "
                                     "of physics steps (%g s), got %.15g s",
                                     mspec->solver.dt, sp->delay);
        }
    }
    return parse_scalars(pn, 1, sp->v0, where, err, errsz);
}

static int parse_thigh(const kx_yaml_node *root, kx_script_patient *p, char *err,
                       size_t errsz)
{
    const kx_yaml_node *t = kx_yaml_map_find(root, "thigh");
    char motion[16];
    double hip;
    if (!t) return 0;
    if (kx_yaml_expect_mapping(t, NULL, err, errsz) ||
        kx_yaml_map_check_keys(t, kx_keys_allowed("thigh"), NULL, err, errsz) ||
        kx_yaml_get_string(t, "motion", sizeof motion - 1, "fixed", motion, sizeof motion,
                           err, errsz) ||
        kx_keys_get_number(t, "thigh", "hip_deg", 0, 0, &hip, err, errsz))
        return -1;
    kx_yaml_where(kx_yaml_map_find(t, "motion") ? kx_yaml_map_find(t, "motion") : t,
                  p->where_thigh, sizeof p->where_thigh);
    if (strcmp(motion, "curve") == 0) {
        if (kx_yaml_map_find(t, "hip_deg"))
            return kx_yaml_error(kx_yaml_map_find(t, "hip_deg"), err, errsz,
                                 "hip_deg is for a fixed thigh; a curve follows the gait's "
                                 "hip column");
        p->thigh_curve = 1;
        p->thigh.curve = 1;
        return 0;
    }
    if (strcmp(motion, "fixed") != 0)
        return kx_yaml_error(kx_yaml_map_find(t, "motion"), err, errsz,
                             "expected fixed or curve, got '%s'", motion);
    p->hip = hip * KX_DEG;
    p->spec.hip = p->hip;
    p->thigh.hip_fixed = p->hip;
    return 0;
}

int kx_script_patient_parse(const kx_yaml_node *root, const kx_model_spec *mspec,
                            const kx_phase *phases, int nphases, int steady, int limb_load,
                            kx_script_patient *p, char *err, size_t errsz)
{
    const kx_yaml_node *where[KX_PAT_NCHAN] = { NULL, NULL, NULL, NULL };
    const kx_yaml_node *pn = kx_yaml_map_find(root, "patient");
    memset(p, 0, sizeof *p);
    if (parse_session(pn, mspec, p, where, err, errsz) || parse_thigh(root, p, err, errsz))
        return -1;
    const kx_yaml_node *effort_at = where[KX_PAT_EFFORT] && p->spec.v0[KX_PAT_EFFORT] != 0
                                  ? where[KX_PAT_EFFORT] : NULL;
    if (nphases > 0) {
        p->steps = calloc((size_t)nphases, sizeof *p->steps);
        if (!p->steps) return kx_yaml_error(root, err, errsz, "out of memory");
    }
    const kx_yaml_node *seq = kx_yaml_map_find(root, "phases");
    double t = 0.0;
    const double *prev = p->spec.v0;
    for (int i = 0; i < nphases; i++) {
        const kx_phase *ph = &phases[i];
        kx_pat_step *st = &p->steps[i];
        const kx_yaml_node *item = seq ? kx_yaml_seq_item(seq, (size_t)i) : NULL;
        const kx_yaml_node *o = item ? kx_yaml_map_find(item, "patient") : NULL;
        const kx_yaml_node *w[KX_PAT_NCHAN] = { NULL, NULL, NULL, NULL };
        memcpy(st->v, prev, sizeof st->v);
        st->t0 = t;
        st->tau = kx_phase_ramp_in(ph, i == nphases - 1, steady);
        if (o) {
            if (kx_yaml_expect_mapping(o, NULL, err, errsz) ||
                kx_yaml_map_check_keys(o, kx_keys_allowed_phase("patient"), NULL, err, errsz) ||
                parse_scalars(o, 0, st->v, w, err, errsz))
                return -1;
            if (w[KX_PAT_SCALE] && p->spec.passive_model == KX_PASSIVE_NONE)
                return kx_yaml_error(w[KX_PAT_SCALE], err, errsz,
                                     "passive.scale needs the session's patient.passive.model "
                                     "(riener1999)");
            for (int c = 0; c < KX_PAT_NCHAN; c++)
                if (st->v[c] != prev[c] && !(st->tau > 0))
                    return kx_yaml_error(w[c] ? w[c] : o, err, errsz,
                                         "a change of the patient's values needs the phase's "
                                         "ramp (ramp_s > 0): a step in torque is not C2");
            if (w[KX_PAT_EFFORT] && st->v[KX_PAT_EFFORT] != 0 && !effort_at)
                effort_at = w[KX_PAT_EFFORT];
        }
        prev = st->v;
        t += ph->duration + ph->rest_s;
    }
    if (effort_at && !limb_load)
        return kx_yaml_error(effort_at, err, errsz,
                             "a voluntary effort moves the patient's own shank and foot: it "
                             "needs patient.limb_load: true");
    p->spec.nstep = nphases;
    p->spec.step = p->steps;
    p->thigh.ankle_fixed = p->spec.ankle;
    return 0;
}

int kx_script_load_thigh(kx_script_patient *p, const char *gait, int gait_is_file,
                         const char *asset_dir, char *err, size_t errsz)
{
    char path[KX_PATH_MAX], msg[KX_MSG_MAX];
    const char *hipcol, *file;
    int ankle = 0;
    if (!p->thigh_curve) return 0;
    if (gait_is_file) {
        file = gait;
        hipcol = "hip_deg";
    } else if (strcmp(gait, "cgm23") == 0) {
        if (kx_path_fmt(path, sizeof path, err, errsz, "%s/gait/cgm23_spontaneous_sagittal.csv",
                        asset_dir) != 0)
            return -1;
        file = path;
        hipcol = "hip_mean_deg";
        ankle = 1;
    } else {
        snprintf(err, errsz, "%s: thigh motion curve: the gait '%s' has no hip column (cgm23 "
                 "has one; a CSV gait may add hip_deg)", p->where_thigh, gait);
        return -1;
    }
    p->hip_curve = malloc(sizeof *p->hip_curve);
    if (ankle) p->ankle_curve = malloc(sizeof *p->ankle_curve);
    if (!p->hip_curve || (ankle && !p->ankle_curve)) {
        snprintf(err, errsz, "%s: out of memory", p->where_thigh);
        return -1;
    }
    if (kx_gait_csv_load(file, hipcol, p->hip_curve, msg, sizeof msg) != 0 ||
        (ankle && kx_gait_csv_load(file, "ankle_mean_deg", p->ankle_curve, msg, sizeof msg) != 0)) {
        snprintf(err, errsz, "%s: thigh motion curve: %s", p->where_thigh, msg);
        return -1;
    }
    p->thigh.hip = p->hip_curve;
    p->thigh.ankle = p->ankle_curve;
    kx_gait_eval(p->hip_curve, 0.0, &p->thigh.h0, NULL, NULL);
    if (ankle) kx_gait_eval(p->ankle_curve, 0.0, &p->thigh.a0, NULL, NULL);
    return 0;
}

void kx_script_patient_free(kx_script_patient *p)
{
    free(p->hip_curve);
    free(p->ankle_curve);
    free(p->steps);
    memset(p, 0, sizeof *p);
}
