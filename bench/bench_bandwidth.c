/*
** bench_bandwidth — the interaction loop's bandwidth figures (issue 13,
** README "Interaction control"), not a speed benchmark: the reduced knee
** inertia M(theta) of the device alone (what the impedance law acts on when
** the patient adds nothing, the worst case) and of the device with the
** limb load (1.70 m, 72 kg), tabulated by kx_fwd over the device's range,
** and the impedance law's natural frequency f_n = sqrt(K/M)/(2 pi) and
** damping ratio D/(2 sqrt(K M)) at the default (300, 1.5) and the maximum
** (3000, 2) stiffness and damping, against the 400 Hz loop (Nyquist 200 Hz;
** the explicit law's stability limit omega dt = 2, f = 127 Hz).
**   usage: build/bench_bandwidth   (from the repository root)
*/
#include "kx_fwd.h"
#include "kx_base.h"
#include "kx_imp.h"
#include "kx_session.h"

#include <math.h>
#include <stdio.h>
#include <string.h>


static int range_of(const kx_fwd_table *t, double lo, double hi, double *mmin, double *mmax)
{
    *mmin = 1e300;
    *mmax = 0;
    for (double th = lo; th <= hi; th += 0.5 * KX_DEG) {
        kx_fwd_coef c;
        if (kx_fwd_eval(t, th, &c) != 0) return -1;
        if (c.M < *mmin) *mmin = c.M;
        if (c.M > *mmax) *mmax = c.M;
    }
    return 0;
}

int main(void)
{
    static const char *yaml[2] = {
        "session: a\nphases:\n  - {duration_s: 2.8, cycle_s: 2.8}\n",
        "session: b\npatient: {height_m: 1.70, mass_kg: 72, limb_load: true}\n"
        "phases:\n  - {duration_s: 2.8, cycle_s: 2.8}\n" };
    static const char *what[2] = { "device alone (no limb load)", "device + limb (1.70 m, 72 kg)" };
    static const double K[2] = { 300, 3000 }, D[2] = { 1.5, 2.0 };
    const double dt = 0.0025;
    char err[1024];
    printf("loop: %.0f Hz (dt %.4g s), Nyquist %.0f Hz, explicit-law stability omega dt = 2: "
           "%.0f Hz\n", 1 / dt, dt, 0.5 / dt, 2 / dt / (2 * KX_PI));
    for (int k = 0; k < 2; k++) {
        kx_session s;
        memset(&s, 0, sizeof s);
        if (kx_session_begin(NULL, yaml[k], strlen(yaml[k]), "bw.yaml", &s, err, sizeof err) ||
            kx_session_prepare(&s, err, sizeof err)) {
            fprintf(stderr, "bench_bandwidth: %s\n", err);
            return 1;
        }
        double lo = s.script.limits.knee_min, hi = s.script.limits.knee_max;
        kx_fwd_table t;
        int rc = k == 0 ? kx_imp_device_table(&s.model, 0.0, lo, hi, 0.1 * KX_DEG, &t, err, sizeof err)
                        : kx_fwd_build(&s.model, 0.0, lo, hi, 0.1 * KX_DEG, &t, err, sizeof err);
        double mn, mx;
        if (rc || range_of(&t, lo, hi, &mn, &mx)) {
            fprintf(stderr, "bench_bandwidth: %s\n", rc ? err : "outside the table");
            return 1;
        }
        printf("%s: M %.4g .. %.4g kg m^2 over [%.0f, %.0f] deg\n", what[k], mn, mx, lo / KX_DEG,
               hi / KX_DEG);
        for (int j = 0; j < 2; j++)
            printf("  K %5.0f N m/rad, D %.1f N m s/rad: f_n %.1f .. %.1f Hz, zeta %.3f .. %.3f\n",
                   K[j], D[j], sqrt(K[j] / mx) / (2 * KX_PI),
                   sqrt(K[j] / mn) / (2 * KX_PI),
                   D[j] / (2 * sqrt(K[j] * mx)), D[j] / (2 * sqrt(K[j] * mn)));
        kx_fwd_free(&t);
        kx_session_free(&s);
    }
    return 0;
}
