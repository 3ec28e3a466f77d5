/* The patient's knee torques (issue 12): Riener & Edrich 1999 check values,
** the reflex, the schedule's ramps, the reflex delay; the reference with a
** knee torque against virtual work and the power balance; a fixed hip's
** gravity against virtual work; the script keys and their refusals. */
#include "kx_test.h"
#include "kx_base.h"
#include "kx_gait_csv.h"
#include "kx_patient.h"
#include "kx_ref.h"
#include "kx_script.h"
#include "kx_assets.h"

#include <string.h>


static void riener_values(void)
{
    /* Issue 12 / Riener & Edrich 1999, hip 0, ankle 0 (two decimals). */
    CHECK_NEAR(kx_patient_riener(0, 0, 0), 10.42, 0.005);
    CHECK_NEAR(kx_patient_riener(13.9 * KX_DEG, 0, 0), 0.00, 0.02);
    CHECK_NEAR(kx_patient_riener(30 * KX_DEG, 0, 0), -2.70, 0.005);
    CHECK_NEAR(kx_patient_riener(60 * KX_DEG, 0, 0), -4.45, 0.005);
    CHECK_NEAR(kx_patient_riener(90 * KX_DEG, 0, 0), -6.19, 0.005);
    /* hip flexed: 16.0 at 0 (hip 30), 47 at 0 and 16.7 at 20 (hip 90) */
    CHECK_NEAR(kx_patient_riener(0, 30 * KX_DEG, 0), 16.0, 0.05);
    CHECK_NEAR(kx_patient_riener(0, 90 * KX_DEG, 0), 47.0, 0.5);
    CHECK_NEAR(kx_patient_riener(20 * KX_DEG, 90 * KX_DEG, 0), 16.7, 0.05);
    /* local stiffness about 91 N m/rad at 0 deg (the 0.150 term; 1.50 would give ~1000) */
    double h = 1e-4;
    double k0 = -(kx_patient_riener(h, 0, 0) - kx_patient_riener(-h, 0, 0)) / (2 * h);
    CHECK_NEAR(k0, 91.0, 1.0);
    /* plantarflexion lowers the first term */
    CHECK(kx_patient_riener(0, 0, 20 * KX_DEG) < kx_patient_riener(0, 0, 0));
}

static void torques(void)
{
    kx_patient_spec p;
    memset(&p, 0, sizeof p);
    p.passive_model = KX_PASSIVE_RIENER1999;
    p.damping = 0.1;
    p.threshold = 30 * KX_DEG;
    p.v0[KX_PAT_SCALE] = 2.0;
    CHECK_NEAR(kx_patient_passive(&p, 2.0, 30 * KX_DEG, 1.0), 2 * -2.70 - 0.1, 0.02);
    /* spastic: resists the stretch beyond the threshold, both ways */
    double v = 90 * KX_DEG;
    CHECK_NEAR(kx_patient_spastic(&p, 10.0, v), -10.0 * (60 * KX_DEG), 1e-12);
    CHECK_NEAR(kx_patient_spastic(&p, 10.0, -v), 10.0 * (60 * KX_DEG), 1e-12);
    CHECK(kx_patient_spastic(&p, 10.0, 20 * KX_DEG) == 0.0);
    /* tau_leg at rest: m g l sin(theta) (hip 0), flexing positive */
    p.limb_mass = 4.0;
    p.limb_com[0] = 0.25;
    p.limb_izz = 0.05;
    p.gravity = 9.81;
    CHECK_NEAR(kx_patient_leg(&p, 40 * KX_DEG, 0, 0), 4.0 * 9.81 * 0.25 * sin(40 * KX_DEG), 1e-12);
    CHECK_NEAR(kx_patient_leg(&p, 0, 0, 2.0), (0.05 + 4.0 * 0.0625) * 2.0, 1e-12);
    /* seated (hip 90): the shank hangs at knee 90 deg */
    p.hip = 90 * KX_DEG;
    CHECK_NEAR(kx_patient_leg(&p, 90 * KX_DEG, 0, 0), 0.0, 1e-12);
    CHECK(kx_patient_leg(&p, 30 * KX_DEG, 0, 0) < 0);   /* extended: gravity flexes it */
    p.hip = 0;
    /* beta = 1: the patient supplies tau_leg in all (passive + spastic + vol) */
    kx_patient_torque m, c;
    p.v0[KX_PAT_EFFORT] = 1.0;
    p.v0[KX_PAT_GAIN] = 10.0;
    kx_patient_eval(&p, 1.0, 40 * KX_DEG, 1.0, 3.0, 2.0, 40 * KX_DEG, 1.0, 2.0, &m, &c);
    CHECK_NEAR(c.total, kx_patient_leg(&p, 40 * KX_DEG, 1.0, 3.0), 1e-9);
    CHECK_NEAR(m.total, c.total, 1e-12);
    /* resistance: -R tanh(v / 10 deg/s) */
    memset(&p, 0, sizeof p);
    p.v0[KX_PAT_RESIST] = 5.0;
    kx_patient_eval(&p, 0, 0, 10 * KX_DEG, 0, 0, 0, 0, 0, NULL, &c);
    CHECK_NEAR(c.resistance, -5.0 * tanh(1.0), 1e-12);
    CHECK(kx_patient_active(&p));
    p.v0[KX_PAT_RESIST] = 0.0;
    CHECK(!kx_patient_active(&p));
}

static void schedule_and_delay(void)
{
    kx_pat_step st[2] = { { 0, 0, { 1, 0, 0, 0 } }, { 10, 2, { 1, 0, 0.6, 0 } } };
    kx_patient_spec p;
    memset(&p, 0, sizeof p);
    p.v0[KX_PAT_SCALE] = 1;
    p.nstep = 2;
    p.step = st;
    double v[KX_PAT_NCHAN];
    kx_patient_values(&p, 5, v);
    CHECK(v[KX_PAT_EFFORT] == 0.0 && v[KX_PAT_SCALE] == 1.0);
    kx_patient_values(&p, 11, v);
    CHECK_NEAR(v[KX_PAT_EFFORT], 0.3, 1e-12);     /* S(1/2) = 1/2 */
    kx_patient_values(&p, 12.5, v);
    CHECK(v[KX_PAT_EFFORT] == 0.6);
    /* C1 at the ramp's start: the slope there vanishes */
    double a, b;
    kx_patient_values(&p, 10 + 1e-4, v); a = v[KX_PAT_EFFORT];
    kx_patient_values(&p, 10, v); b = v[KX_PAT_EFFORT];
    CHECK(fabs(a - b) < 1e-10);

    kx_patient_delay d;
    CHECK(kx_patient_delay_init(&d, 3) == 0);
    for (int k = 0; k < 3; k++) {
        kx_patient_delay_push(&d, k + 1.0);
        CHECK(kx_patient_delay_get(&d, 3) == 0.0);     /* before t = delay: 0 */
    }
    kx_patient_delay_push(&d, 4.0);
    CHECK(kx_patient_delay_get(&d, 3) == 1.0);
    kx_patient_delay_push(&d, 5.0);
    CHECK(kx_patient_delay_get(&d, 3) == 2.0 && kx_patient_delay_get(&d, 0) == 5.0);
    kx_patient_delay_free(&d);
}

/* Potential energy with gravity g (-sin psi, -cos psi) in the thigh frame. */
static double potential(const kx_model *m, const kx_pose *p, double psi)
{
    double V = 0, gx = -m->gravity * sin(psi), gy = -m->gravity * cos(psi);
    for (int i = 1; i < KX_NBODY; i++) {
        kx_frame_state f;
        kx_kin_frame(m, p, i, &f);
        const double *c = m->body[i].com;
        double x = f.p[0] + cos(f.ang) * c[0] - sin(f.ang) * c[1];
        double y = f.p[1] + sin(f.ang) * c[0] + cos(f.ang) * c[1];
        V -= m->body[i].mass * (gx * x + gy * y);
    }
    return V;
}

static void virtual_work(const kx_model *m)
{
    char err[256];
    double worst = 0;
    for (double th = 0; th <= 85; th += 17) {
        kx_pose p, pp, pm;
        kx_ref_out o0, o1;
        kx_ref_load ld = { 5.0, 0, 0, 0 };
        CHECK(kx_ref_at_knee(m, th * KX_DEG, 0, 0, NULL, &p, &o0, err, sizeof err) == 0);
        CHECK(kx_ref_at_knee_load(m, th * KX_DEG, 0, 0, NULL, &ld, &p, &o1, err, sizeof err) == 0);
        /* dS1/dtheta by the positions alone */
        double h = 1e-6;
        CHECK(kx_kin_solve_knee(m, th * KX_DEG + h, p.q, &pp, err, sizeof err) == 0);
        CHECK(kx_kin_solve_knee(m, th * KX_DEG - h, p.q, &pm, err, sizeof err) == 0);
        double dsdth = (pp.q[KX_Q_S1] - pm.q[KX_Q_S1]) / (2 * h);
        double expect = -5.0 / dsdth;
        double e = fabs((o1.actuator_force - o0.actuator_force) - expect) / fabs(expect);
        if (e > worst) worst = e;
        CHECK(e < 1e-6);
        /* the torque is internal to thigh + linkage: the ground forces still
        ** balance gravity alone */
        double sum[2] = { 0, 0 };
        static const int ground[] = { KX_J_O, KX_J_B, KX_J_E, KX_J_H };
        for (int j = 0; j < 4; j++) { sum[0] += o1.joint[ground[j]][0]; sum[1] += o1.joint[ground[j]][1]; }
        double mt = 0;
        for (int i = 1; i < KX_NBODY; i++) mt += m->body[i].mass;
        CHECK_NEAR(sum[0], 0.0, 1e-6);
        CHECK_NEAR(sum[1], mt * m->gravity, 1e-6);
        /* a fixed hip at 90 deg: F dS1 = dV with the rotated gravity */
        kx_ref_load seat = { 0, 90 * KX_DEG, 0, 0 };
        kx_pose q1, q2;
        CHECK(kx_ref_at_knee_load(m, th * KX_DEG, 0, 0, NULL, &seat, &p, &o1, err, sizeof err) == 0);
        CHECK(kx_kin_solve_stroke(m, p.q[KX_Q_S1] + h, p.q, &q1, err, sizeof err) == 0);
        CHECK(kx_kin_solve_stroke(m, p.q[KX_Q_S1] - h, p.q, &q2, err, sizeof err) == 0);
        double dV = (potential(m, &q1, 90 * KX_DEG) - potential(m, &q2, 90 * KX_DEG)) / (2 * h);
        CHECK_NEAR(o1.actuator_force, dV, 1e-5 * (1 + fabs(dV)));
    }
    printf("virtual work: an added 5 N m at the knee changes F by -tau/(dS1/dtheta) "
           "to %.2e relative\n", worst);
}

static void power_balance(const kx_model *m, const kx_gait_curve *g)
{
    char err[256];
    kx_patient_spec ps;
    memset(&ps, 0, sizeof ps);
    ps.passive_model = KX_PASSIVE_RIENER1999;
    ps.damping = 0.1;
    double maxerr = 0, maxp = 0, maxtp = 0;
    double prev[KX_NQ];
    const double *gp = NULL;
    for (int k = 0; k <= 2800; k += 7) {
        double t = k * 1e-3, th, thd, thdd;
        kx_gait_at_time(g, t, 2.8, &th, &thd, &thdd);
        kx_ref_load ld = { kx_patient_passive(&ps, 1.0, th, thd), 0, 0, 0 };
        kx_pose p;
        kx_ref_out o;
        CHECK(kx_ref_at_knee_load(m, th, thd, thdd, gp, &ld, &p, &o, err, sizeof err) == 0);
        memcpy(prev, p.q, sizeof prev);
        gp = prev;
        CHECK_NEAR(o.knee_torque_power, ld.knee_torque * thd, 1e-9 * (1 + fabs(ld.knee_torque * thd)));
        double e = fabs(o.actuator_power + o.knee_torque_power - o.power_dTV);
        if (e > maxerr) maxerr = e;
        if (fabs(o.power_dTV) > maxp) maxp = fabs(o.power_dTV);
        if (fabs(o.knee_torque_power) > maxtp) maxtp = fabs(o.knee_torque_power);
    }
    printf("power balance with the passive knee: max |F dS1/dt + tau dtheta/dt - d(T+V)/dt| "
           "= %.3g W (d(T+V)/dt up to %.3g W, patient up to %.3g W)\n", maxerr, maxp, maxtp);
    CHECK(maxtp > 1.0);
    CHECK(maxerr < 1e-9 * (1 + maxp + maxtp) + 1e-9);
}

/* The moving-frame formulation against the inertial frame: a knee motion
** and a hip motion; the thigh-frame reference (gravity rotated, fictitious
** forces) gives the joint forces; in the inertial frame (positions rotated
** by psi(t), accelerations by central differences in time, no fictitious
** terms) every element's Newton-Euler equations must hold with them. */
static void frame_state(double t, double *th, double *thd, double *thdd, double psi[3])
{
    double w = 2 * KX_PI / 1.3, v = 2 * KX_PI / 1.1;
    *th = (30 + 20 * sin(w * t)) * KX_DEG;
    *thd = 20 * KX_DEG * w * cos(w * t);
    *thdd = -20 * KX_DEG * w * w * sin(w * t);
    psi[0] = (15 + 20 * sin(v * t + 0.4)) * KX_DEG;
    psi[1] = 20 * KX_DEG * v * cos(v * t + 0.4);
    psi[2] = -20 * KX_DEG * v * v * sin(v * t + 0.4);
}

/* Inertial CoM position and absolute angle of element i at time t. */
static void inertial_body(const kx_model *m, double t, int i, const double *guess,
                          double X[2], double *ang)
{
    char e[256];
    double th, thd, thdd, psi[3];
    kx_pose p;
    frame_state(t, &th, &thd, &thdd, psi);
    CHECK(kx_kin_solve_knee(m, th, guess, &p, e, sizeof e) == 0);
    kx_frame_state f;
    kx_kin_frame(m, &p, i, &f);
    const double *c = m->body[i].com;
    double x = f.p[0] + cos(f.ang) * c[0] - sin(f.ang) * c[1];
    double y = f.p[1] + sin(f.ang) * c[0] + cos(f.ang) * c[1];
    X[0] = cos(psi[0]) * x - sin(psi[0]) * y;
    X[1] = sin(psi[0]) * x + cos(psi[0]) * y;
    *ang = f.ang + psi[0];
}

static void moving_frame(const kx_model *m)
{
    char e[256];
    static const int jpt[KX_NJOINT] = { KX_PT_O, KX_PT_A, KX_PT_B, KX_PT_C, KX_PT_D,
                                        KX_PT_E, KX_PT_F, KX_PT_G, KX_PT_H };
    double worst_f = 0, worst_m = 0, peak = 0, prev[KX_NQ];
    const double *gp = NULL;
    for (int k = 0; k <= 40; k++) {
        double t = 0.05 * k, th, thd, thdd, psi[3];
        frame_state(t, &th, &thd, &thdd, psi);
        kx_ref_load ld = { 3.0, psi[0], psi[1], psi[2] };
        kx_pose p;
        kx_ref_out o;
        CHECK(kx_ref_at_knee_load(m, th, thd, thdd, gp, &ld, &p, &o, e, sizeof e) == 0);
        memcpy(prev, p.q, sizeof prev);
        gp = prev;
        for (int j = 0; j < KX_NJOINT; j++)
            peak = fmax(peak, hypot(o.joint[j][0], o.joint[j][1]));
        peak = fmax(peak, fabs(o.actuator_force));
        /* forces (thigh frame) and moments about the CoM on each element */
        double F[KX_NBODY][2] = { { 0 } }, M[KX_NBODY] = { 0 }, C[KX_NBODY][2];
        for (int i = 1; i < KX_NBODY; i++) {
            kx_frame_state f;
            kx_kin_frame(m, &p, i, &f);
            const double *c = m->body[i].com;
            C[i][0] = f.p[0] + cos(f.ang) * c[0] - sin(f.ang) * c[1];
            C[i][1] = f.p[1] + sin(f.ang) * c[0] + cos(f.ang) * c[1];
        }
        for (int j = 0; j < KX_NJOINT; j++)
            for (int side = 0; side < 2; side++) {
                int i = kx_joint_body[j][side];
                double sg = side ? 1.0 : -1.0;
                if (i == 0) continue;
                const double *P = p.pt[jpt[j]];
                double fx = sg * o.joint[j][0], fy = sg * o.joint[j][1];
                F[i][0] += fx; F[i][1] += fy;
                M[i] += (P[0] - C[i][0]) * fy - (P[1] - C[i][1]) * fx;
            }
        double p1 = p.q[KX_Q_PHI1];
        double u[2] = { cos(p1), sin(p1) }, n[2] = { -sin(p1), cos(p1) };
        const double *PA = p.pt[KX_PT_A];
        for (int i = 1; i <= 2; i++) {
            double sg = i == 2 ? 1.0 : -1.0;
            double fx = sg * (o.actuator_force * u[0] + o.prismatic_normal * n[0]);
            double fy = sg * (o.actuator_force * u[1] + o.prismatic_normal * n[1]);
            F[i][0] += fx; F[i][1] += fy;
            M[i] += (PA[0] - C[i][0]) * fy - (PA[1] - C[i][1]) * fx + sg * o.prismatic_moment;
        }
        M[7] -= ld.knee_torque;
        /* inertial frame: rotate, compare with m a - m g, Izz dd(angle) */
        double h = 1e-4;
        for (int i = 1; i < KX_NBODY; i++) {
            double Xm[2], X0[2], Xp[2], am, a0, ap;
            inertial_body(m, t - h, i, p.q, Xm, &am);
            inertial_body(m, t, i, p.q, X0, &a0);
            inertial_body(m, t + h, i, p.q, Xp, &ap);
            double acc[2] = { (Xp[0] - 2 * X0[0] + Xm[0]) / (h * h),
                              (Xp[1] - 2 * X0[1] + Xm[1]) / (h * h) };
            double dda = (ap - 2 * a0 + am) / (h * h);
            double c = cos(psi[0]), sn = sin(psi[0]);
            double Fi[2] = { c * F[i][0] - sn * F[i][1], sn * F[i][0] + c * F[i][1] };
            double mass = m->body[i].mass;
            double rx = Fi[0] - mass * acc[0], ry = Fi[1] - mass * (acc[1] + m->gravity);
            worst_f = fmax(worst_f, hypot(rx, ry));
            worst_m = fmax(worst_m, fabs(M[i] - m->body[i].inertia[2][2] * dda));
        }
    }
    printf("moving thigh vs inertial frame: Newton residual %.2e N, moment residual "
           "%.2e N m (joint forces up to %.1f N)\n", worst_f, worst_m, peak);
    CHECK(worst_f < 1e-6 * peak);
    CHECK(worst_m < 1e-6 * peak * 0.1);
}

/* Energy in the inertial frame (J): kinetic + potential of the linkage at t
** for the motion of frame_state, velocities by central differences. */
static double inertial_energy(const kx_model *m, double t, const double *guess)
{
    double h = 1e-5, E = 0;
    for (int i = 1; i < KX_NBODY; i++) {
        double Xm[2], X0[2], Xp[2], am, a0, ap;
        inertial_body(m, t - h, i, guess, Xm, &am);
        inertial_body(m, t, i, guess, X0, &a0);
        inertial_body(m, t + h, i, guess, Xp, &ap);
        double vx = (Xp[0] - Xm[0]) / (2 * h), vy = (Xp[1] - Xm[1]) / (2 * h);
        double w = (ap - am) / (2 * h);
        E += 0.5 * m->body[i].mass * (vx * vx + vy * vy) +
             0.5 * m->body[i].inertia[2][2] * w * w + m->body[i].mass * m->gravity * X0[1];
    }
    return E;
}

/* The power balance with a moving thigh, in the inertial frame:
** dE/dt = F dS1/dt + tau dtheta/dt + the hip drive's power. */
static void hip_power_balance(const kx_model *m)
{
    char e[256];
    double worst = 0, peak = 0, peak_hip = 0, prev[KX_NQ];
    const double *gp = NULL;
    for (int k = 0; k <= 20; k++) {
        double t = 0.1 * k + 0.05, th, thd, thdd, psi[3];
        frame_state(t, &th, &thd, &thdd, psi);
        kx_ref_load ld = { 3.0, psi[0], psi[1], psi[2] };
        kx_pose p;
        kx_ref_out o;
        CHECK(kx_ref_at_knee_load(m, th, thd, thdd, gp, &ld, &p, &o, e, sizeof e) == 0);
        memcpy(prev, p.q, sizeof prev);
        gp = prev;
        double h = 1e-3;
        double dE = (inertial_energy(m, t + h, p.q) - inertial_energy(m, t - h, p.q)) / (2 * h);
        double P = o.actuator_power + o.knee_torque_power + o.hip_power;
        worst = fmax(worst, fabs(dE - P));
        peak = fmax(peak, fabs(dE));
        peak_hip = fmax(peak_hip, fabs(o.hip_power));
    }
    printf("power balance with the thigh moving (inertial frame): max |dE/dt - (F dS1/dt + "
           "tau dtheta/dt + P_hip)| = %.2e W (dE/dt up to %.1f W, hip drive up to %.1f W)\n",
           worst, peak, peak_hip);
    CHECK(peak_hip > 1.0);
    CHECK(worst < 1e-4 * peak);
}

static kx_model_spec spec;
static char err[1024];

static int load(const char *yaml, kx_script *s)
{
    return kx_script_load_buffer(yaml, strlen(yaml), "t.yaml", &spec, s, err, sizeof err);
}

static void refuse(int line, const char *yaml, const char *loc, const char *what)
{
    /* the yaml gets a first line "session: p"; loc counts from the yaml's own */
    kx_script s;
    char pre[64], buf[1024];
    int ln = 0, col = 0;
    sscanf(loc, "%d:%d", &ln, &col);
    snprintf(buf, sizeof buf, "session: p\n%s", yaml);
    int rc = load(buf, &s);
    snprintf(pre, sizeof pre, "t.yaml:%d:%d: ", ln + 1, col);
    kx_test_checks++;
    if (rc != KX_BAD_INPUT || strncmp(err, pre, strlen(pre)) != 0 || !strstr(err, what)) {
        kx_test_failures++;
        fprintf(stderr, "%s:%d: expected refusal '%s...%s', got rc %d: %s\n", __FILE__, line,
                pre, what, rc, rc ? err : "(accepted)");
    }
    kx_script_free(&s);
}
#define REFUSE(yaml, loc, what) refuse(__LINE__, yaml, loc, what)

static void script_keys(void)
{
    kx_script s;
    const char *ok =
        "session: p\n"
        "patient:\n"
        "  limb_load: true\n"
        "  passive: {model: riener1999, scale: 1.5, damping_Nm_s_rad: 0.2, ankle_deg: 10}\n"
        "  spasticity: {gain_Nm_s_rad: 8, threshold_deg_s: 40, delay_s: 0.03}\n"
        "  effort: 0.2\n"
        "  resistance_Nm: 2\n"
        "thigh: {motion: fixed, hip_deg: 90}\n"
        "phases:\n"
        "  - {name: a, duration_s: 10, cycle_s: 3, knee_deg: [25, 90]}\n"
        "  - {name: b, duration_s: 10, cycle_s: 3, knee_deg: [25, 90], ramp_s: 2,\n"
        "     patient: {effort: 0.6, passive: {scale: 0.5}, spasticity: {gain_Nm_s_rad: 2}}}\n";
    CHECK(load(ok, &s) == 0);
    if (s.phases) {
        const kx_patient_spec *p = &s.ptq.spec;
        CHECK(p->passive_model == KX_PASSIVE_RIENER1999);
        CHECK_NEAR(p->damping, 0.2, 1e-15);
        CHECK_NEAR(p->ankle, 10 * KX_DEG, 1e-15);
        CHECK_NEAR(p->threshold, 40 * KX_DEG, 1e-15);
        CHECK_NEAR(p->delay, 0.03, 1e-15);
        CHECK_NEAR(p->hip, 90 * KX_DEG, 1e-15);
        CHECK(p->v0[KX_PAT_SCALE] == 1.5 && p->v0[KX_PAT_GAIN] == 8 &&
              p->v0[KX_PAT_EFFORT] == 0.2 && p->v0[KX_PAT_RESIST] == 2);
        CHECK(p->nstep == 2);
        CHECK(p->step[1].t0 == 10.0 && p->step[1].tau == 2.0);
        CHECK(p->step[1].v[KX_PAT_EFFORT] == 0.6 && p->step[1].v[KX_PAT_SCALE] == 0.5 &&
              p->step[1].v[KX_PAT_GAIN] == 2 && p->step[1].v[KX_PAT_RESIST] == 2);
        CHECK(p->step[0].v[KX_PAT_EFFORT] == 0.2);
    }
    kx_script_free(&s);
    /* defaults: everything off */
    CHECK(load("session: p\nphases:\n  - {duration_s: 5, cycle_s: 2}\n", &s) == 0);
    CHECK(!kx_patient_active(&s.ptq.spec) && s.ptq.hip == 0.0);
    kx_script_free(&s);

    REFUSE("patient: {passive: {model: stiff}}\nphases:\n  - {duration_s: 5, cycle_s: 2}\n",
           "1:28", "expected riener1999 or none");
    REFUSE("patient: {passive: {model: riener1999, scale: 9}}\nphases:\n  - {duration_s: 5, cycle_s: 2}\n",
           "1:47", "");
    REFUSE("patient: {effort: 0.5}\nphases:\n  - {duration_s: 5, cycle_s: 2}\n",
           "1:19", "limb_load: true");
    REFUSE("patient: {spasticity: {gain_Nm_s_rad: 5, delay_s: 0.0305}}\nphases:\n  - {duration_s: 5, cycle_s: 2}\n",
           "1:51", "whole number of physics steps");
    REFUSE("patient: {effort: 1.5, limb_load: true}\nphases:\n  - {duration_s: 5, cycle_s: 2}\n",
           "1:19", "in [0, 1]");
    REFUSE("thigh: {motion: fixed, hip_deg: 150}\nphases:\n  - {duration_s: 5, cycle_s: 2}\n",
           "1:33", "");
    REFUSE("thigh: {motion: wobble}\nphases:\n  - {duration_s: 5, cycle_s: 2}\n",
           "1:17", "expected fixed or curve");
    REFUSE("phases:\n  - {duration_s: 5, cycle_s: 2}\n"
           "  - {duration_s: 5, cycle_s: 2, patient: {passive: {scale: 2}}}\n",
           "3:60", "needs the session's patient.passive.model");
    REFUSE("patient: {limb_load: true}\nphases:\n  - {duration_s: 5, cycle_s: 2}\n"
           "  - {duration_s: 5, cycle_s: 3, ramp_s: 0, patient: {effort: 0.3}}\n",
           "4:62", "needs the phase's ramp");
    REFUSE("phases:\n  - {duration_s: 5, cycle_s: 2, patient: {voluntary: 1}}\n",
           "2:43", "voluntary");
}

int main(void)
{
    riener_values();
    torques();
    schedule_and_delay();
    kx_model m, ml;
    static kx_gait_curve g;
    if (kx_assets_load_model(NULL, NULL, NULL, &m, err, sizeof err) != 0 ||
        kx_gait_builtin(kx_assets_dir(), NULL, &g, err, sizeof err) != 0) {
        fprintf(stderr, "setup: %s\n", err);
        return 1;
    }
    kx_patient pl = { 1.70, 72.0, 1 };
    CHECK(kx_assets_load_model(NULL, &pl, NULL, &ml, err, sizeof err) == 0);
    virtual_work(&m);
    virtual_work(&ml);
    power_balance(&ml, &g);
    moving_frame(&ml);
    hip_power_balance(&ml);
    kx_model_spec_default(&spec);
    script_keys();
    kx_model_free(&m);
    kx_model_free(&ml);
    return TEST_DONE();
}
