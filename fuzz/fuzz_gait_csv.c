/*
** fuzz_gait_csv — the gait CSV loader: kx_gait_csv_load_kind on a
** temporary file holding the input after its first byte, which picks the
** value column (the default one or a column of the shipped files) and the
** curve kind (spline, or Fourier with 0..15 harmonics).  An accepted curve
** is evaluated around the cycle.  Properties: no crash, no leak, no UB, no
** hang; every refusal has a message; an accepted curve is finite with
** fmin <= f <= fmax (within a tolerance) everywhere it is sampled.
*/
#include "kx_fuzz_util.h"
#include "kx_gait_csv.h"

#include <math.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char *const cols[] = { NULL, "knee_mean_deg", "knee_free_deg", "knee_deg" };
    if (size < 1) return 0;
    uint8_t sel = data[0];
    const char *path = kx_fuzz_file("gait.csv", data + 1, size - 1);
    int kind = (sel & 4) ? KX_GAIT_SPLINE : KX_GAIT_FOURIER;
    int harmonics = (sel >> 4) & 15;
    char err[1024];
    kx_gait_curve c;
    if (kx_gait_csv_load_kind(path, cols[sel & 3], kind, harmonics, &c, err, sizeof err) != 0) {
        kx_fuzz_expect_message(err, sizeof err, "kx_gait_csv_load_kind");
        return 0;
    }
    if (!(isfinite(c.fmin) && isfinite(c.fmax) && c.fmin <= c.fmax))
        kx_fuzz_fail("accepted curve with fmin %g, fmax %g", c.fmin, c.fmax);
    double tol = 1e-6 * (1 + c.fmax - c.fmin);
    for (int i = 0; i <= 64; i++) {
        double v, dv, ddv;
        kx_gait_eval(&c, i / 64.0, &v, &dv, &ddv);
        if (!isfinite(v) || !isfinite(dv) || !isfinite(ddv))
            kx_fuzz_fail("curve not finite at u = %g", i / 64.0);
        if (v < c.fmin - tol || v > c.fmax + tol)
            kx_fuzz_fail("f(%g) = %g outside [fmin %g, fmax %g]", i / 64.0, v, c.fmin, c.fmax);
    }
    double vmax, amax;
    kx_gait_rate_bounds(&c, 1.2, c.fmin, c.fmax, &vmax, &amax);
    if (!(isfinite(vmax) && isfinite(amax) && vmax >= 0 && amax >= 0))
        kx_fuzz_fail("rate bounds %g, %g", vmax, amax);
    return 0;
}
