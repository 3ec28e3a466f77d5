/*
** test_runlog_row — a samples.csv row (kx_runlog_row, written without
** printf) against the same row by snprintf: byte for byte, on random
** samples (signs, zeros, -0, ties, every phase and state number up to
** INT_MIN and INT_MAX), with and without the drive's columns.
*/
#include "kx_runlog.h"
#include "kx_base.h"
#include "kx_test.h"

#include <limits.h>
#include <stdint.h>
#include <string.h>


static char *put(char *p, const char *fmt, int d, double x)
{
    return p + sprintf(p, fmt, d, x);
}

/* The row as kx_runlog_row's comment gives it, by printf. */
static void by_printf(const kx_run_sample *s, char *p)
{
    p = put(p, "%.*f", 4, s->t);
    p += sprintf(p, ",%d", s->phase);
    const double v[18] = {
        s->knee_cmd / KX_DEG, s->knee_cmd_vel / KX_DEG, s->knee_cmd_acc / KX_DEG,
        s->knee / KX_DEG, s->knee_vel / KX_DEG, s->s1_cmd * 1e3, s->s1 * 1e3, s->force,
        s->power, s->b[0], s->b[1], s->i[0] * 1e3, s->i[1] * 1e3,
        s->ref_force, s->ref_b[0], s->ref_b[1], s->ref_i[0] * 1e3, s->ref_i[1] * 1e3
    };
    static const int dec[18] = { 6, 5, 4, 6, 5, 6, 6, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5 };
    for (int i = 0; i < 18; i++) {
        p = put(p, ",%.*f", dec[i], v[i]);
        if (i == 12) p += sprintf(p, ",%.3e", s->loop_err * 1e3);
    }
    p += sprintf(p, ",%d", s->state);
    const double w[9] = { s->hip / KX_DEG, s->hip_vel / KX_DEG, s->hip_acc / KX_DEG,
                          s->patient_torque, s->passive_torque, s->spastic_torque,
                          s->voluntary_torque, s->resistance_torque, s->ref_patient_torque };
    static const int dw[9] = { 6, 5, 4, 5, 5, 5, 5, 5, 5 };
    for (int i = 0; i < 9; i++) p = put(p, ",%.*f", dw[i], w[i]);
    p = put(p, ",%.*f", 3, kx_runlog_gait_pct(s->gait_u));
    if (s->drive_on) {
        const double x[7] = { s->motor_current, s->motor_voltage, s->electrical_power,
                              s->winding_temp, s->housing_temp, s->friction_force,
                              s->motor_thrust };
        static const int dx[7] = { 5, 4, 4, 4, 4, 4, 4 };
        for (int i = 0; i < 7; i++) p = put(p, ",%.*f", dx[i], x[i]);
    }
}

static uint64_t rng = 0x2545f4914f6cdd1dull;
static uint64_t next(void)
{
    rng ^= rng << 13; rng ^= rng >> 7; rng ^= rng << 17;
    return rng;
}

static double value(void)
{
    uint64_t u = next();
    switch (u % 8) {
    case 0: return 0.0;
    case 1: return -0.0;
    case 2: return (double)((int)(u >> 8 & 0xffff) - 32768) / 64.0;   /* ties */
    default: {
        double m = (double)(u >> 11) * 0x1p-53;
        int e = (int)((u >> 3) % 40) - 20;
        return (u & 4 ? -1 : 1) * m * pow(10.0, e);
    }
    }
}

int main(void)
{
    static const int ints[] = { 0, 1, 2, 9, 10, 99, 100, 12345, -1, -10, INT_MAX, INT_MIN };
    long bad = 0;
    for (int it = 0; it < 20000; it++) {
        kx_run_sample s;
        double *d[] = { &s.t, &s.knee_cmd, &s.knee_cmd_vel, &s.knee_cmd_acc, &s.knee,
                        &s.knee_vel, &s.s1_cmd, &s.s1, &s.s1_vel, &s.force, &s.power,
                        &s.b[0], &s.b[1], &s.i[0], &s.i[1], &s.loop_err, &s.ref_force,
                        &s.ref_power, &s.ref_b[0], &s.ref_b[1], &s.ref_i[0], &s.ref_i[1],
                        &s.gait_u, &s.hip, &s.hip_vel, &s.hip_acc, &s.patient_torque,
                        &s.passive_torque, &s.spastic_torque, &s.voluntary_torque,
                        &s.resistance_torque, &s.ref_patient_torque, &s.motor_current,
                        &s.motor_voltage, &s.electrical_power, &s.winding_temp,
                        &s.housing_temp, &s.friction_force, &s.motor_thrust };
        memset(&s, 0, sizeof s);
        for (size_t k = 0; k < sizeof d / sizeof d[0]; k++) *d[k] = value();
        s.t = fabs(s.t);
        s.gait_u = fabs(s.gait_u);
        s.phase = ints[it % 12];
        s.state = ints[(it / 12) % 12];
        s.drive_on = it % 2;
        char a[4096], b[4096];
        kx_runlog_row(&s, a, sizeof a);
        by_printf(&s, b);
        if (strcmp(a, b) != 0 && bad++ < 5) fprintf(stderr, "row\n  %s\nprintf\n  %s\n", a, b);
    }
    CHECK(bad == 0);
    /* a short buffer: cut, terminated */
    kx_run_sample s;
    memset(&s, 0, sizeof s);
    char small[8];
    kx_runlog_row(&s, small, sizeof small);
    CHECK(strlen(small) == 7 && strncmp(small, "0.0000,", 7) == 0);
    return TEST_DONE();
}
