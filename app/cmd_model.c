/*
** kneexo model | kinematics | inverse — the foundation's commands.
*/
#include "kx_args.h"
#include "kx_base.h"
#include "kx_cmd.h"
#include "kx_script.h"
#include "kx_gait.h"
#include "kx_gait_csv.h"
#include "kx_kin.h"
#include "kx_ref.h"
#include "kx_assets.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


static cJSON *pair(double a, double b)
{
    cJSON *arr = cJSON_CreateArray();
    cJSON_AddItemToArray(arr, cJSON_CreateNumber(a));
    cJSON_AddItemToArray(arr, cJSON_CreateNumber(b));
    return arr;
}

static double r6(double v) { return round(v * 1e6) / 1e6; }

static int print_json(const char *cmd, cJSON *root)
{
    char *s = cJSON_Print(root);
    cJSON_Delete(root);
    if (!s) return kx_cmd_fail(cmd, KX_EXIT_INTERNAL, "out of memory");
    fputs(s, stdout);
    fputc('\n', stdout);
    free(s);
    return kx_cmd_finish_stdout(cmd);
}

static cJSON *model_json(const kx_model *m)
{
    const kx_geometry *g = &m->geom;
    cJSON *root = cJSON_CreateObject();
    cJSON *pts = cJSON_AddObjectToObject(root, "points_mm");
    cJSON_AddItemToObject(pts, "O", pair(r6(g->O[0] * 1e3), r6(g->O[1] * 1e3)));
    cJSON_AddItemToObject(pts, "B", pair(r6(g->B[0] * 1e3), r6(g->B[1] * 1e3)));
    cJSON_AddItemToObject(pts, "E", pair(r6(g->E[0] * 1e3), r6(g->E[1] * 1e3)));
    cJSON_AddItemToObject(pts, "H", pair(r6(g->H[0] * 1e3), r6(g->H[1] * 1e3)));
    cJSON *len = cJSON_AddObjectToObject(root, "lengths_mm");
    struct { const char *k; double v; } L[] = {
        {"L2", g->L2}, {"AB", g->AB}, {"BC", g->BC}, {"CD", g->CD},
        {"ED", g->ED}, {"EF", g->EF}, {"DF", g->DF}, {"GF", g->GF},
        {"GH", g->GH}, {"HI", g->HI},
    };
    for (size_t i = 0; i < sizeof L / sizeof L[0]; i++)
        cJSON_AddNumberToObject(len, L[i].k, r6(L[i].v * 1e3));
    cJSON *ang = cJSON_AddObjectToObject(root, "angles_deg");
    cJSON_AddNumberToObject(ang, "alpha", r6(m->alpha / KX_DEG));
    cJSON_AddNumberToObject(ang, "beta", r6(g->beta / KX_DEG));
    cJSON_AddNumberToObject(ang, "delta", r6(g->delta / KX_DEG));
    cJSON *lim = cJSON_AddObjectToObject(root, "device_limits");
    cJSON_AddItemToObject(lim, "knee_range_deg",
                          pair(r6(m->limits.knee_min / KX_DEG), r6(m->limits.knee_max / KX_DEG)));
    cJSON_AddItemToObject(lim, "stroke_mm",
                          pair(r6(m->limits.stroke_min * 1e3), r6(m->limits.stroke_max * 1e3)));
    cJSON_AddNumberToObject(lim, "max_force_N", m->limits.force_max);
    cJSON_AddNumberToObject(lim, "max_knee_velocity_deg_s", r6(m->limits.knee_vel_max / KX_DEG));
    cJSON *pat = cJSON_AddObjectToObject(root, "patient");
    cJSON_AddNumberToObject(pat, "height_m", m->patient.height);
    cJSON_AddNumberToObject(pat, "mass_kg", m->patient.mass);
    cJSON_AddBoolToObject(pat, "limb_load", m->patient.limb_load);
    cJSON_AddNumberToObject(pat, "femur_shift_mm", r6(m->delta_femur * 1e3));
    if (m->patient.limb_load) {
        cJSON *limb = cJSON_AddObjectToObject(pat, "limb_load_body");
        cJSON_AddNumberToObject(limb, "mass_kg", m->limb.mass);
        cJSON_AddNumberToObject(limb, "com_below_H_mm", r6(m->limb.com[0] * 1e3));
        cJSON_AddNumberToObject(limb, "izz_com_kg_m2", m->limb.inertia[2][2]);
    }
    cJSON *els = cJSON_AddArrayToObject(root, "elements");
    for (int i = 0; i < KX_NBODY; i++) {
        const kx_body *b = &m->body[i];
        cJSON *e = cJSON_CreateObject();
        cJSON_AddNumberToObject(e, "id", i);
        cJSON_AddStringToObject(e, "name", kx_body_name[i]);
        cJSON_AddNumberToObject(e, "mass_kg", b->mass);
        cJSON *com = cJSON_AddArrayToObject(e, "com_mm");
        for (int k = 0; k < 3; k++)
            cJSON_AddItemToArray(com, cJSON_CreateNumber(r6(b->com[k] * 1e3)));
        cJSON *in = cJSON_AddArrayToObject(e, "inertia_com_kg_m2");
        for (int r = 0; r < 3; r++) {
            cJSON *row = cJSON_CreateArray();
            for (int c = 0; c < 3; c++)
                cJSON_AddItemToArray(row, cJSON_CreateNumber(b->inertia[r][c]));
            cJSON_AddItemToArray(in, row);
        }
        cJSON_AddItemToArray(els, e);
    }
    return root;
}

static int load(const char *cmd, const kx_patient *pt, kx_model *m)
{
    char err[512];
    if (kx_assets_load_model(NULL, pt, NULL, m, err, sizeof err) != 0)
        return kx_cmd_fail(cmd, KX_EXIT_USAGE, err);
    return 0;
}

static void default_patient(kx_patient *p)
{
    p->height = 1.70;
    p->mass = 72.0;
    p->limb_load = 0;
}

int kx_cmd_model(int argc, char **argv)
{
    kx_patient pt;
    default_patient(&pt);
    int json = 0;
    char err[512];
    for (int i = 0; i < argc; i++) {
        int r = kx_cmd_patient_flag(argc, argv, &i, &pt, err, sizeof err);
        if (r < 0) return kx_cmd_fail("model", KX_EXIT_USAGE, err);
        if (r > 0) continue;
        if (!strcmp(argv[i], "--json")) { json = 1; continue; }
        return kx_cmd_unknown_option("model", argv[i]);
    }
    kx_model m;
    int rc = load("model", &pt, &m);
    if (rc) return rc;
    if (json) {
        rc = print_json("model", model_json(&m));
    } else {
        printf("patient %.2f m, %.1f kg, limb load %s (femur shift %+.2f mm)\n",
               m.patient.height, m.patient.mass, m.patient.limb_load ? "on" : "off",
               m.delta_femur * 1e3);
        printf("%-3s %-12s %10s %28s %12s\n", "id", "element", "mass_kg",
               "com_mm (element frame)", "Izz_kg_m2");
        for (int i = 0; i < KX_NBODY; i++)
            printf("%-3d %-12s %10.4f %9.2f %9.2f %8.2f %12.4e\n", i, kx_body_name[i],
                   m.body[i].mass, m.body[i].com[0] * 1e3, m.body[i].com[1] * 1e3,
                   m.body[i].com[2] * 1e3, m.body[i].inertia[2][2]);
        rc = kx_cmd_finish_stdout("model");
    }
    kx_model_free(&m);
    return rc;
}

int kx_cmd_kinematics(int argc, char **argv)
{
    kx_patient pt;
    default_patient(&pt);
    int json = 0, have = 0;
    double knee = 0;
    char err[512];
    for (int i = 0; i < argc; i++) {
        int r = kx_cmd_patient_flag(argc, argv, &i, &pt, err, sizeof err);
        if (r < 0) return kx_cmd_fail("kinematics", KX_EXIT_USAGE, err);
        if (r > 0) continue;
        if (!strcmp(argv[i], "--json")) { json = 1; continue; }
        if (!strcmp(argv[i], "--knee-deg")) {
            if (kx_arg_number("--knee-deg", i + 1 < argc ? argv[i + 1] : NULL,
                              -180, 180, &knee, err, sizeof err) != 0)
                return kx_cmd_fail("kinematics", KX_EXIT_USAGE, err);
            i++;
            have = 1;
            continue;
        }
        return kx_cmd_unknown_option("kinematics", argv[i]);
    }
    if (!have) return kx_cmd_fail("kinematics", KX_EXIT_USAGE, "--knee-deg THETA is required");
    kx_model m;
    int rc = load("kinematics", &pt, &m);
    if (rc) return rc;
    kx_pose p;
    if (kx_kin_solve_knee(&m, knee * KX_DEG, NULL, &p, err, sizeof err) != 0) {
        kx_model_free(&m);
        return kx_cmd_fail("kinematics", KX_EXIT_USAGE, err);
    }
    static const char *const qn[] = { "phi1_deg", NULL, "phi3_deg", "phi4_deg",
                                      "phi5_deg", "phi6_deg", "phi7_deg" };
    static const char *const trn[] = { "A", "C", "D", "F", "G" };
    if (json) {
        cJSON *root = cJSON_CreateObject();
        cJSON_AddNumberToObject(root, "knee_deg", knee);
        cJSON_AddNumberToObject(root, "s1_mm", r6(p.q[KX_Q_S1] * 1e3));
        for (int j = 0; j < KX_NQ; j++)
            if (qn[j]) cJSON_AddNumberToObject(root, qn[j], r6(p.q[j] / KX_DEG));
        cJSON *pts = cJSON_AddObjectToObject(root, "points_mm");
        for (int k = 0; k < KX_NPOINT; k++)
            cJSON_AddItemToObject(pts, kx_point_name[k],
                                  pair(r6(p.pt[k][0] * 1e3), r6(p.pt[k][1] * 1e3)));
        cJSON *tr = cJSON_AddObjectToObject(root, "transmission_deg");
        for (int k = 0; k < KX_NTR; k++)
            cJSON_AddNumberToObject(tr, trn[k], r6(p.transmission[k] / KX_DEG));
        rc = print_json("kinematics", root);
    } else {
        printf("knee %.3f deg  S1 %.3f mm\n", knee, p.q[KX_Q_S1] * 1e3);
        for (int j = 0; j < KX_NQ; j++)
            if (qn[j]) printf("  %-9s %10.4f\n", qn[j], p.q[j] / KX_DEG);
        for (int k = 0; k < KX_NPOINT; k++)
            printf("  %s  %9.3f %9.3f mm\n", kx_point_name[k], p.pt[k][0] * 1e3,
                   p.pt[k][1] * 1e3);
        printf("  transmission:");
        for (int k = 0; k < KX_NTR; k++)
            printf(" %s %.2f", trn[k], p.transmission[k] / KX_DEG);
        printf(" deg\n");
        rc = kx_cmd_finish_stdout("kinematics");
    }
    kx_model_free(&m);
    return rc;
}

int kx_cmd_inverse(int argc, char **argv)
{
    kx_patient pt;
    default_patient(&pt);
    double T = 2.8, lo = 0, hi = 0;
    int scaled = 0;
    long n = 281;
    const char *gait = NULL;
    char err[512];
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        int r = kx_cmd_patient_flag(argc, argv, &i, &pt, err, sizeof err);
        if (r < 0) return kx_cmd_fail("inverse", KX_EXIT_USAGE, err);
        if (r > 0) continue;
        if (!strcmp(a, "--cycle-s")) {
            /* the bounds of a script's cycle_s (and of simulate's --cycle-s) */
            if (kx_arg_number(a, v, -1e9, 1e9, &T, err, sizeof err) != 0 ||
                kx_script_check_cycle(T, a, err, sizeof err) != 0)
                return kx_cmd_fail("inverse", KX_EXIT_USAGE, err);
            i++;
        } else if (!strcmp(a, "--samples")) {
            if (kx_arg_int(a, v, 2, 10000000, &n, err, sizeof err) != 0)
                return kx_cmd_fail("inverse", KX_EXIT_USAGE, err);
            i++;
        } else if (!strcmp(a, "--gait")) {
            if (!v) return kx_cmd_fail("inverse", KX_EXIT_USAGE, "--gait: missing name");
            gait = v;
            i++;
        } else if (!strcmp(a, "--knee-range-deg")) {
            const char *v2 = i + 2 < argc ? argv[i + 2] : NULL;
            if (kx_arg_range(a, v, v2, -180, 180, &lo, &hi, err, sizeof err) != 0)
                return kx_cmd_fail("inverse", KX_EXIT_USAGE, err);
            scaled = 1;
            i += 2;
        } else {
            return kx_cmd_unknown_option("inverse", a);
        }
    }
    kx_model m;
    int rc = load("inverse", &pt, &m);
    if (rc) return rc;
    static kx_gait_curve curve;
    if (kx_gait_builtin(kx_assets_dir(), gait, &curve, err, sizeof err) != 0) {
        kx_model_free(&m);
        return kx_cmd_fail("inverse", KX_EXIT_USAGE, err);
    }
    double rlo = scaled ? lo * KX_DEG : curve.fmin, rhi = scaled ? hi * KX_DEG : curve.fmax;
    if (rlo < m.limits.knee_min - 1e-12 || rhi > m.limits.knee_max + 1e-12) {
        snprintf(err, sizeof err, "knee range %.2f..%.2f deg is outside the device's "
                 "%.1f..%.1f deg", rlo / KX_DEG, rhi / KX_DEG, m.limits.knee_min / KX_DEG,
                 m.limits.knee_max / KX_DEG);
        kx_model_free(&m);
        return kx_cmd_fail("inverse", KX_EXIT_USAGE, err);
    }
    printf("t_s,knee_deg,knee_vel_deg_s,knee_acc_deg_s2,s1_mm,s1_vel_mm_s,"
           "s1_acc_mm_s2,actuator_force_N,actuator_power_W,i_x_mm,i_y_mm");
    for (int j = 0; j < KX_NJOINT; j++) {
        char c = (char)(kx_joint_name[j][0] - 'A' + 'a');
        printf(",%c_fx_N,%c_fy_N", c, c);
    }
    printf("\n");
    kx_pose p;
    kx_ref_out o;
    double guess[KX_NQ];
    const double *gp = NULL;
    double vmax = 0;
    for (long k = 0; k < n; k++) {
        double t = T * (double)k / (double)(n - 1), th, thd, thdd;
        kx_gait_scaled_at_time(&curve, t, T, rlo, rhi, &th, &thd, &thdd);
        if (fabs(thd) > vmax) vmax = fabs(thd);
        if (kx_ref_at_knee(&m, th, thd, thdd, gp, &p, &o, err, sizeof err) != 0) {
            kx_model_free(&m);
            fflush(stdout);
            char msg[700];
            snprintf(msg, sizeof msg, "t = %.4f s: %s", t, err);
            return kx_cmd_fail("inverse", KX_EXIT_USAGE, msg);
        }
        memcpy(guess, p.q, sizeof guess);
        gp = guess;
        printf("%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", t,
               th / KX_DEG, thd / KX_DEG, thdd / KX_DEG, p.q[KX_Q_S1] * 1e3,
               p.qd[KX_Q_S1] * 1e3, p.qdd[KX_Q_S1] * 1e3, o.actuator_force,
               o.actuator_power, p.pt[KX_PT_I][0] * 1e3, p.pt[KX_PT_I][1] * 1e3);
        for (int j = 0; j < KX_NJOINT; j++)
            printf(",%.6f,%.6f", o.joint[j][0], o.joint[j][1]);
        printf("\n");
    }
    if (vmax > m.limits.knee_vel_max)
        fprintf(stderr, "kneexo inverse: warning: the knee velocity reaches %.1f deg/s, above "
                "the device's limit %.1f deg/s (a run of this gait would stop)\n", vmax / KX_DEG,
                m.limits.knee_vel_max / KX_DEG);
    kx_model_free(&m);
    return kx_cmd_finish_stdout("inverse");
}
