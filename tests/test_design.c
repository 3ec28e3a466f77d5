/* Device designs (issue 14): the mesh generator as a library gives the
** shipped OBJ files' meshes; the shipped design builds bit for bit as
** kx_model_build; a changed design follows the shipped assembly branch,
** regenerates the changed elements so masses follow the lengths, and is
** refused with the reason when it does not assemble, leaves its stroke,
** drops a transmission angle under 20 degrees or interferes with itself. */
#include "kx_test.h"
#include "kx_model_build.h"
#include "kx_assets.h"
#include "kx_design.h"
#include "kx_kin.h"
#include "kx_mesh_load.h"
#include "kx_meshgen.h"
#include "kx_model_file.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static kx_model_spec spec;
static kx_mesh shipped[KX_NBODY];

static int load(void)
{
    char p[4096], err[512];
    snprintf(p, sizeof p, "%s/kneexo-model.yaml", kx_assets_dir());
    if (kx_model_file_load(p, &spec, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    for (int i = 0; i < KX_NBODY; i++) {
        snprintf(p, sizeof p, "%s/meshes/%s", kx_assets_dir(), spec.element[i].mesh);
        if (kx_mesh_load(p, 1e-3, &shipped[i], err, sizeof err) != 0) {
            fprintf(stderr, "%s\n", err);
            return -1;
        }
    }
    return 0;
}

/* The generator at the model file's geometry writes the shipped meshes. */
static void generator_is_the_files(void)
{
    kx_meshgen_geom g, s;
    kx_meshgen_geom_from_spec(&spec, &g);
    kx_meshgen_geom_shipped(&s);
    /* the model file and the generator's shipped table agree (all doubles) */
    const double *pg = (const double *)&g, *ps = (const double *)&s;
    for (size_t k = 0; k < sizeof g / sizeof(double); k++) CHECK_NEAR(pg[k], ps[k], 1e-9);
    for (int i = 0; i < KX_NBODY; i++) {
        kx_mesh m;
        char err[256];
        CHECK(kx_meshgen_element(&s, i, 1e-3, &m, err, sizeof err) == 0);
        CHECK(m.nvert == shipped[i].nvert && m.ntri == shipped[i].ntri);
        if (m.nvert != shipped[i].nvert || m.ntri != shipped[i].ntri) {
            kx_mesh_free(&m);
            continue;
        }
        /* the importer orders vertices its own way: compare the solids */
        kx_massprops a, b;
        CHECK(kx_mesh_massprops(&m, 2700, 0, &a, err, sizeof err) == 0);
        CHECK(kx_mesh_massprops(&shipped[i], 2700, 0, &b, err, sizeof err) == 0);
        CHECK_NEAR(a.volume, b.volume, 1e-6 * b.volume);
        for (int k = 0; k < 3; k++) CHECK_NEAR(a.com[k], b.com[k], 1e-8);
        for (int k = 0; k < 3; k++)
            CHECK_NEAR(a.inertia[k][k], b.inertia[k][k], 1e-6 * b.inertia[k][k]);
        CHECK(kx_mesh_check(&m, err, sizeof err) == 0);
        kx_mesh_free(&m);
    }
    kx_mesh m;
    char err[256];
    CHECK(kx_meshgen_element(&s, 8, 1e-3, &m, err, sizeof err) == -1 && strstr(err, "no element"));
}

/* The shipped design (none, or every value the model's) is kx_model_build. */
static void shipped_is_bit_identical(void)
{
    kx_model a, b;
    char err[512];
    kx_design d;
    kx_design_of(&spec.geom, &d);
    d.given = 1u << KX_DES_AB;                  /* given, equal to the model's */
    kx_design_report rep;
    CHECK(kx_model_build(&spec, shipped, NULL, &a, err, sizeof err) == 0);
    CHECK(kx_design_build(&spec, &d, shipped, NULL, NULL, &b, &rep, err, sizeof err) == 0);
    CHECK(!rep.applied);
    CHECK(memcmp(a.body, b.body, sizeof a.body) == 0);
    CHECK(memcmp(a.ref_pose, b.ref_pose, sizeof a.ref_pose) == 0);
    CHECK(memcmp(&a.geom, &b.geom, sizeof a.geom) == 0);
    kx_model_free(&a);
    kx_model_free(&b);
}

/* AB + 5 mm: on the shipped branch, rocker 3 heavier, the others unchanged. */
static void changed_design(void)
{
    kx_model a, b;
    char err[512];
    kx_design d;
    kx_design_of(&spec.geom, &d);
    d.v[KX_DES_AB] += 5e-3;
    d.given = 1u << KX_DES_AB;
    kx_design_report rep;
    CHECK(kx_model_build(&spec, shipped, NULL, &a, err, sizeof err) == 0);
    int rc = kx_design_build(&spec, &d, shipped, NULL, NULL, &b, &rep, err, sizeof err);
    CHECK(rc == 0);
    if (rc != 0) {
        fprintf(stderr, "%s\n", err);
        kx_model_free(&a);
        return;
    }
    CHECK(rep.applied && rep.steps == 20);      /* 5 mm in 0.25 mm steps */
    CHECK(rep.regenerated == 1u << 3);          /* rocker 3 only */
    CHECK_NEAR(b.geom.AB, spec.geom.AB + 5e-3, 1e-15);
    CHECK(b.body[3].mass > a.body[3].mass + 1e-4);   /* the arm is 5 mm longer */
    for (int i = 0; i < KX_NBODY; i++)
        if (i != 3) CHECK(memcmp(&a.body[i], &b.body[i], sizeof a.body[i]) == 0);
    /* the rocker's CoM moved toward A (at beta = 180 deg: -x) */
    CHECK(b.body[3].com[0] < a.body[3].com[0]);
    /* the branch: the closed form (the paper's branch) agrees at knee 0 */
    double q[KX_NQ];
    CHECK(kx_kin_assemble(&b, 0.0, q, err, sizeof err) == 0);
    for (int k = 0; k < KX_NQ; k++) CHECK_NEAR(q[k], b.ref_pose[k], 1e-6);
    /* a longer AB: less force per knee torque, more stroke over the range */
    CHECK(rep.stroke_max - rep.stroke_min > 0.0);
    kx_design_report r0;
    kx_model c;
    d.v[KX_DES_AB] -= 10e-3;                    /* AB - 5 mm */
    CHECK(kx_design_build(&spec, &d, shipped, NULL, NULL, &c, &r0, err, sizeof err) == 0);
    CHECK(rep.stroke_max - rep.stroke_min > r0.stroke_max - r0.stroke_min);
    CHECK(c.body[3].mass < a.body[3].mass);
    kx_model_free(&c);
    kx_model_free(&a);
    kx_model_free(&b);
}

static void refused(double ox, double oy, double bc, double cd, double ef, double gh,
                    const char *why)
{
    kx_design d;
    kx_design_of(&spec.geom, &d);
    if (ox) d.v[KX_DES_O_X] = ox * 1e-3;
    if (oy) d.v[KX_DES_O_Y] = oy * 1e-3;
    if (bc) d.v[KX_DES_BC] = bc * 1e-3;
    if (cd) d.v[KX_DES_CD] = cd * 1e-3;
    if (ef) d.v[KX_DES_EF] = ef * 1e-3;
    if (gh) d.v[KX_DES_GH] = gh * 1e-3;
    d.given = 0xff;
    kx_model m;
    char err[512] = "";
    int rc = kx_design_build(&spec, &d, shipped, NULL, NULL, &m, NULL, err, sizeof err);
    CHECK(rc == -1);
    if (rc == 0) kx_model_free(&m);
    CHECK(strncmp(err, "design (", 8) == 0);
    if (!strstr(err, why)) {
        fprintf(stderr, "expected '%s' in: %s\n", why, err);
        CHECK(0);
    }
}

int main(void)
{
    if (load() != 0) return 1;
    generator_is_the_files();
    shipped_is_bit_identical();
    changed_design();
    refused(0, 0, 40, 350, 0, 0, "does not assemble");
    refused(0, -210, 0, 0, 0, 0, "leaves its stroke");
    refused(0, -300, 0, 0, 0, 0, "leaves its stroke");        /* already at knee 0 */
    refused(0, 0, 40, 430, 0, 0, "transmission angle at A");
    refused(0, 0, 0, 0, 55, 45, "interferes with itself");
    for (int i = 0; i < KX_NBODY; i++) kx_mesh_free(&shipped[i]);
    return TEST_DONE();
}
