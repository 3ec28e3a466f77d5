/* The linkage's clearance check (issue 10, item 14): segment distances and
** capsules on known figures, the outlines on known poses, the pairs compared,
** and the model built for a patient refused when its linkage interferes. */
#include "kx_test.h"
#include "kx_base.h"
#include "kx_clear.h"
#include "kx_assets.h"
#include "kx_kin.h"

#include <math.h>
#include <string.h>


static void segments(void)
{
    double a0[2] = { 0, 0 }, a1[2] = { 1, 0 };
    double c0[2] = { 0.5, -1 }, c1[2] = { 0.5, 1 };        /* crosses a */
    double p0[2] = { 0, 0.3 }, p1[2] = { 1, 0.3 };         /* parallel, 0.3 above */
    double e0[2] = { 2, 0 }, e1[2] = { 3, 0 };             /* collinear, 1 beyond */
    double t0[2] = { 1.3, 0.4 }, t1[2] = { 2, 2 };         /* end to end: (1,0)-(1.3,0.4) */
    double s0[2] = { 0.5, 0.2 }, s1[2] = { 0.5, 0.2 };     /* a point above a */
    CHECK_NEAR(kx_clear_segments(a0, a1, c0, c1), 0.0, 1e-15);
    CHECK_NEAR(kx_clear_segments(a0, a1, p0, p1), 0.3, 1e-15);
    CHECK_NEAR(kx_clear_segments(a0, a1, e0, e1), 1.0, 1e-15);
    CHECK_NEAR(kx_clear_segments(a0, a1, t0, t1), 0.5, 1e-15);
    CHECK_NEAR(kx_clear_segments(a0, a1, s0, s1), 0.2, 1e-15);
    CHECK_NEAR(kx_clear_segments(c0, c1, a0, a1), 0.0, 1e-15);   /* symmetric */
    kx_capsule k1 = { { 0, 0 }, { 1, 0 }, 0.1 }, k2 = { { 0, 0.3 }, { 1, 0.3 }, 0.15 };
    CHECK_NEAR(kx_clear_capsules(&k1, &k2), 0.05, 1e-15);
    k2.r = 0.25;                                             /* overlap by 0.05 */
    CHECK_NEAR(kx_clear_capsules(&k1, &k2), -0.05, 1e-15);
}

static void pairs(void)
{
    CHECK(!kx_clear_pair(1, 2));            /* the actuator telescopes */
    CHECK(!kx_clear_pair(2, 3));            /* joint A */
    CHECK(!kx_clear_pair(3, 4));            /* joint C */
    CHECK(!kx_clear_pair(6, 7));            /* joint G */
    CHECK(!kx_clear_pair(0, 5));            /* the thigh frame is not compared */
    CHECK(!kx_clear_pair(4, 4));
    CHECK(kx_clear_pair(1, 6) && kx_clear_pair(6, 1) && kx_clear_pair(1, 5) &&
          kx_clear_pair(5, 7) && kx_clear_pair(3, 5));
}

static void at_height(double h, int expect_ok)
{
    kx_patient pt = { h, 72, 0 };
    kx_model m;
    char err[1024];
    int rc = kx_assets_load_model(NULL, &pt, NULL, &m, err, sizeof err);
    if (expect_ok) {
        CHECK(rc == 0);
        if (rc) { fprintf(stderr, "%.2f m: %s\n", h, err); return; }
        /* known pose: knee 0; the cylinder's outline starts 2 mm from O along
        ** O->A (eye radius 12, barrel half-width 14) with a 14 mm half-width */
        kx_pose p;
        CHECK(kx_kin_solve_knee(&m, 0.0, NULL, &p, err, sizeof err) == 0);
        kx_capsule c[2];
        CHECK(kx_clear_outline(&m, &p, 1, c) == 1);
        CHECK_NEAR(c[0].r, 0.014, 1e-9);
        CHECK_NEAR(hypot(c[0].a[0] - p.pt[KX_PT_O][0], c[0].a[1] - p.pt[KX_PT_O][1]), 0.002,
                   1e-6);
        CHECK(kx_clear_outline(&m, &p, 5, c) == 2);        /* rocker 5: arms E-D, E-F */
        CHECK_NEAR(c[0].a[0], p.pt[KX_PT_E][0], 1e-12);
        CHECK_NEAR(c[1].b[1], p.pt[KX_PT_F][1], 1e-12);
        CHECK(kx_clear_outline(&m, &p, 0, c) == 0);
        CHECK(kx_clear_pose(&m, &p, NULL, NULL) > 0);
        kx_clear_result r;
        CHECK(kx_clear_check(&m, m.limits.knee_min, m.limits.knee_max, 0.5 * KX_DEG, &r, err,
                             sizeof err) == 0);
        CHECK(r.poses == 191 && r.clearance > 0);
        printf("%.2f m: least clearance %.2f mm (%s, %s) at knee %.1f deg\n", h,
               r.clearance * 1e3, kx_body_name[r.body_a], kx_body_name[r.body_b], r.knee / KX_DEG);
        /* a narrower half-width test: a model whose cylinder is made wider
        ** than the gap to link 6 interferes at the same pose */
        for (int i = 0; i < m.mesh[1].nvert; i++) m.mesh[1].vert[3 * i + 1] *= 20.0;
        CHECK(kx_clear_check(&m, 0.0, 0.0, 0.5 * KX_DEG, &r, err, sizeof err) == -1);
        CHECK(strstr(err, "cylinder") != NULL && strstr(err, "overlap") != NULL);
        kx_model_free(&m);
    } else {
        /* the build refuses the patient with the pair, the knee and the overlap */
        CHECK(rc == KX_BAD_INPUT);
        CHECK(strstr(err, "patient height 1.2 m") != NULL);
        CHECK(strstr(err, "cylinder and link6 overlap by") != NULL);
        CHECK(strstr(err, "at knee -5.0 deg") != NULL);
        printf("%.2f m refused: %s\n", h, err);
    }
}

int main(void)
{
    segments();
    pairs();
    at_height(1.70, 1);
    at_height(1.34, 1);
    at_height(2.20, 1);
    at_height(1.20, 0);
    return TEST_DONE();
}
