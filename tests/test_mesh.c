/* test_mesh — mass properties, mesh checks, stretching, and the asset meshes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "kx_mesh.h"
#include "kx_mesh_load.h"
#include "kx_test.h"
#include "kx_base.h"


/* ---- meshes built in code -------------------------------------------- */

/* Box [0,a]x[0,b]x[0,c] shifted by lo; vertex i = (i&1, i>>1&1, i>>2&1). */
static void make_box(kx_mesh *m, const double lo[3], double a, double b, double c)
{
    static const int t[12][3] = {
        { 0, 2, 3 }, { 0, 3, 1 }, { 4, 5, 7 }, { 4, 7, 6 },   /* -z, +z */
        { 0, 1, 5 }, { 0, 5, 4 }, { 2, 6, 7 }, { 2, 7, 3 },   /* -y, +y */
        { 0, 4, 6 }, { 0, 6, 2 }, { 1, 3, 7 }, { 1, 7, 5 },   /* -x, +x */
    };
    memset(m, 0, sizeof *m);
    m->nvert = 8;
    m->ntri = 12;
    m->vert = malloc(24 * sizeof *m->vert);
    m->tri = malloc(36 * sizeof *m->tri);
    for (int i = 0; i < 8; i++) {
        m->vert[3 * i] = lo[0] + a * (i & 1);
        m->vert[3 * i + 1] = lo[1] + b * ((i >> 1) & 1);
        m->vert[3 * i + 2] = lo[2] + c * ((i >> 2) & 1);
    }
    memcpy(m->tri, t, sizeof t);
}

/* Prism over a convex counter-clockwise polygon (n points), z0..z1. */
static void make_prism(kx_mesh *m, const double (*p)[2], int n, double z0, double z1)
{
    m->nvert = 2 * n;
    m->ntri = 4 * n - 4;
    m->vert = malloc((size_t)m->nvert * 3 * sizeof *m->vert);
    m->tri = malloc((size_t)m->ntri * 3 * sizeof *m->tri);
    for (int i = 0; i < n; i++) {
        double *b = m->vert + 3 * i, *t = m->vert + 3 * (n + i);
        b[0] = t[0] = p[i][0];
        b[1] = t[1] = p[i][1];
        b[2] = z0;
        t[2] = z1;
    }
    int k = 0;
    for (int i = 1; i + 1 < n; i++) {
        int *a = m->tri + 3 * k++;
        a[0] = n; a[1] = n + i; a[2] = n + i + 1;          /* top, +z */
        a = m->tri + 3 * k++;
        a[0] = 0; a[1] = i + 1; a[2] = i;                  /* bottom, -z */
    }
    for (int i = 0; i < n; i++) {
        int j = (i + 1) % n, *a = m->tri + 3 * k++;
        a[0] = i; a[1] = j; a[2] = n + j;
        a = m->tri + 3 * k++;
        a[0] = i; a[1] = n + j; a[2] = n + i;
    }
}

static double max_abs3(const double I[3][3])
{
    double m = 0.0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            if (fabs(I[i][j]) > m) m = fabs(I[i][j]);
    return m;
}

static void check_tensor(const double got[3][3], const double want[3][3], double rel)
{
    double tol = rel * max_abs3(want);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) CHECK_NEAR(got[i][j], want[i][j], tol);
}

/* ---- mass properties ------------------------------------------------- */

static void test_box(void)
{
    const double lo[3] = { 0.5, -0.2, 0.3 }, a = 0.3, b = 0.2, c = 0.1, rho = 2700.0;
    kx_mesh m;
    make_box(&m, lo, a, b, c);
    char err[256] = "";
    CHECK(kx_mesh_check(&m, err, sizeof err) == 0);
    kx_massprops mp;
    CHECK(kx_mesh_massprops(&m, rho, 0.0, &mp, err, sizeof err) == 0);
    double V = a * b * c, M = rho * V;
    CHECK_NEAR(mp.volume, V, 1e-12 * V);
    CHECK_NEAR(mp.mass, M, 1e-12 * M);
    CHECK_NEAR(mp.com[0], lo[0] + a / 2, 1e-12);
    CHECK_NEAR(mp.com[1], lo[1] + b / 2, 1e-12);
    CHECK_NEAR(mp.com[2], lo[2] + c / 2, 1e-12);
    double want[3][3] = { { M / 12 * (b * b + c * c), 0, 0 },
                          { 0, M / 12 * (a * a + c * c), 0 },
                          { 0, 0, M / 12 * (a * a + b * b) } };
    check_tensor(mp.inertia, want, 1e-12);

    /* mass override: same shape of inertia, scaled to the given mass */
    kx_massprops mo;
    CHECK(kx_mesh_massprops(&m, rho, 2.5, &mo, err, sizeof err) == 0);
    CHECK_NEAR(mo.mass, 2.5, 1e-12);
    CHECK_NEAR(mo.volume, V, 1e-12 * V);
    for (int i = 0; i < 3; i++) want[i][i] *= 2.5 / M;
    check_tensor(mo.inertia, want, 1e-12);
    /* the override also works with no density */
    CHECK(kx_mesh_massprops(&m, 0.0, 2.5, &mo, err, sizeof err) == 0);
    CHECK_NEAR(mo.mass, 2.5, 1e-12);
    /* neither density nor mass: refused */
    CHECK(kx_mesh_massprops(&m, 0.0, 0.0, &mo, err, sizeof err) == -1);
    CHECK(strstr(err, "density") != NULL);
    kx_mesh_free(&m);
    CHECK(m.vert == NULL && m.tri == NULL && m.nvert == 0);
}

/* A box rotated and moved: CoM = R c0 + t, inertia = R I0 R^T (off-diagonal). */
static void test_rotated_box(void)
{
    const double lo[3] = { -0.15, -0.1, -0.05 }, a = 0.3, b = 0.2, c = 0.1;
    const double rho = 1000.0, t[3] = { 1.2, -0.7, 2.5 };
    kx_mesh m;
    make_box(&m, lo, a, b, c);          /* centred on the origin */
    /* R from axis (1, 2, 3)/|.| and angle 0.9 rad (Rodrigues) */
    double ax[3] = { 1, 2, 3 }, n = sqrt(14.0), th = 0.9, R[3][3];
    for (int k = 0; k < 3; k++) ax[k] /= n;
    double cs = cos(th), sn = sin(th);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) R[i][j] = (1 - cs) * ax[i] * ax[j] + (i == j ? cs : 0);
    R[0][1] -= sn * ax[2]; R[0][2] += sn * ax[1];
    R[1][0] += sn * ax[2]; R[1][2] -= sn * ax[0];
    R[2][0] -= sn * ax[1]; R[2][1] += sn * ax[0];
    for (int i = 0; i < 8; i++) {
        double *v = m.vert + 3 * i, w[3];
        for (int k = 0; k < 3; k++) w[k] = R[k][0] * v[0] + R[k][1] * v[1] + R[k][2] * v[2] + t[k];
        memcpy(v, w, sizeof w);
    }
    char err[256] = "";
    kx_massprops mp;
    CHECK(kx_mesh_massprops(&m, rho, 0.0, &mp, err, sizeof err) == 0);
    double M = rho * a * b * c;
    CHECK_NEAR(mp.mass, M, 1e-12 * M);
    for (int k = 0; k < 3; k++) CHECK_NEAR(mp.com[k], t[k], 1e-12);
    double I0[3] = { M / 12 * (b * b + c * c), M / 12 * (a * a + c * c), M / 12 * (a * a + b * b) };
    double want[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            want[i][j] = 0.0;
            for (int k = 0; k < 3; k++) want[i][j] += R[i][k] * I0[k] * R[j][k];
        }
    CHECK(fabs(want[0][1]) > 1e-3 * max_abs3(want));    /* the test means something */
    check_tensor(mp.inertia, want, 1e-12);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) CHECK(mp.inertia[i][j] == mp.inertia[j][i]);
    kx_mesh_free(&m);
}

/* Regular n-gon prism: area, polar moment J = A R^2 (1 + 2 cos^2(pi/n)) / 6. */
static void test_regular_prism(void)
{
    enum { N = 128 };
    static double p[N][2];
    const double R = 0.05, cx = 0.3, cy = -0.4, z0 = 0.01, z1 = 0.09, rho = 7800.0;
    for (int i = 0; i < N; i++) {
        p[i][0] = cx + R * cos(2 * KX_PI * i / N + 0.1);
        p[i][1] = cy + R * sin(2 * KX_PI * i / N + 0.1);
    }
    kx_mesh m;
    make_prism(&m, (const double (*)[2])p, N, z0, z1);
    char err[256] = "";
    kx_massprops mp;
    CHECK(kx_mesh_massprops(&m, rho, 0.0, &mp, err, sizeof err) == 0);
    double h = z1 - z0, A = 0.5 * N * R * R * sin(2 * KX_PI / N);
    double J = A * R * R * (1 + 2 * cos(KX_PI / N) * cos(KX_PI / N)) / 6.0, M = rho * A * h;
    CHECK_NEAR(mp.volume, A * h, 1e-12 * A * h);
    CHECK_NEAR(mp.com[0], cx, 1e-12);
    CHECK_NEAR(mp.com[1], cy, 1e-12);
    CHECK_NEAR(mp.com[2], 0.5 * (z0 + z1), 1e-12);
    double want[3][3] = { { rho * h * J / 2 + M * h * h / 12, 0, 0 },
                          { 0, rho * h * J / 2 + M * h * h / 12, 0 },
                          { 0, 0, rho * h * J } };
    check_tensor(mp.inertia, want, 1e-12);
    kx_mesh_free(&m);
}

/* Irregular convex polygon prism against the shoelace moment formulas. */
static void test_polygon_prism(void)
{
    static const double p[7][2] = {
        { 0.10, 0.02 }, { 0.25, 0.05 }, { 0.31, 0.16 }, { 0.27, 0.30 },
        { 0.15, 0.34 }, { 0.06, 0.25 }, { 0.04, 0.11 },
    };
    const int n = 7;
    const double z0 = -0.03, z1 = 0.02, rho = 2700.0, h = z1 - z0;
    double A = 0, Sx = 0, Sy = 0, Ixx = 0, Iyy = 0, Ixy = 0;   /* area moments */
    for (int i = 0; i < n; i++) {
        double x0 = p[i][0], y0 = p[i][1], x1 = p[(i + 1) % n][0], y1 = p[(i + 1) % n][1];
        double cr = x0 * y1 - x1 * y0;
        A += cr / 2;
        Sx += (x0 + x1) * cr / 6;
        Sy += (y0 + y1) * cr / 6;
        Iyy += (x0 * x0 + x0 * x1 + x1 * x1) * cr / 12;        /* int x^2 */
        Ixx += (y0 * y0 + y0 * y1 + y1 * y1) * cr / 12;        /* int y^2 */
        Ixy += (x0 * y1 + 2 * x0 * y0 + 2 * x1 * y1 + x1 * y0) * cr / 24;
    }
    double cx = Sx / A, cy = Sy / A, M = rho * A * h;
    double xx = h * (Iyy - A * cx * cx), yy = h * (Ixx - A * cy * cy);
    double xy = h * (Ixy - A * cx * cy), zz = A * h * h * h / 12;
    double want[3][3] = { { rho * (yy + zz), -rho * xy, 0 },
                          { -rho * xy, rho * (xx + zz), 0 },
                          { 0, 0, rho * (xx + yy) } };
    kx_mesh m;
    make_prism(&m, p, n, z0, z1);
    char err[256] = "";
    kx_massprops mp;
    CHECK(kx_mesh_massprops(&m, rho, 0.0, &mp, err, sizeof err) == 0);
    CHECK_NEAR(mp.mass, M, 1e-12 * M);
    CHECK_NEAR(mp.com[0], cx, 1e-12);
    CHECK_NEAR(mp.com[1], cy, 1e-12);
    CHECK_NEAR(mp.com[2], 0.5 * (z0 + z1), 1e-12);
    CHECK(fabs(xy) > 1e-3 * fabs(xx));
    check_tensor(mp.inertia, want, 1e-12);
    kx_mesh_free(&m);
}

/* ---- refusals -------------------------------------------------------- */

static void expect_refused(const kx_mesh *m, const char *what, const char *needle)
{
    char err[256] = "";
    kx_massprops mp;
    CHECK(kx_mesh_check(m, err, sizeof err) == -1);
    if (!strstr(err, needle))
        fprintf(stderr, "%s: message \"%s\" lacks \"%s\"\n", what, err, needle);
    CHECK(strstr(err, needle) != NULL);
    err[0] = '\0';
    CHECK(kx_mesh_massprops(m, 2700.0, 0.0, &mp, err, sizeof err) == -1);
    CHECK(strstr(err, needle) != NULL);
}

static void test_refusals(void)
{
    const double lo[3] = { 0, 0, 0 };
    kx_mesh box, m;
    char err[256];
    make_box(&box, lo, 0.1, 0.1, 0.1);

    kx_mesh_copy(&m, &box, err, sizeof err);         /* open: one triangle removed */
    m.ntri--;
    expect_refused(&m, "open", "not closed");
    expect_refused(&m, "open", "used by 1 triangle");
    kx_mesh_free(&m);

    kx_mesh_copy(&m, &box, err, sizeof err);         /* one triangle flipped */
    int k = m.tri[3 * 5 + 1];
    m.tri[3 * 5 + 1] = m.tri[3 * 5 + 2];
    m.tri[3 * 5 + 2] = k;
    expect_refused(&m, "flipped", "not consistently oriented");
    kx_mesh_free(&m);

    kx_mesh_copy(&m, &box, err, sizeof err);         /* all flipped: inside out */
    for (int i = 0; i < m.ntri; i++) {
        k = m.tri[3 * i + 1];
        m.tri[3 * i + 1] = m.tri[3 * i + 2];
        m.tri[3 * i + 2] = k;
    }
    expect_refused(&m, "inside out", "volume");
    kx_mesh_free(&m);

    kx_mesh_copy(&m, &box, err, sizeof err);         /* degenerate: 2 on edge 0-3 */
    for (int c = 0; c < 3; c++) m.vert[3 * 2 + c] = 0.5 * (m.vert[c] + m.vert[9 + c]);
    expect_refused(&m, "degenerate", "triangle 0 is degenerate");
    kx_mesh_free(&m);

    kx_mesh_copy(&m, &box, err, sizeof err);         /* repeated vertex */
    m.tri[3 * 7 + 2] = m.tri[3 * 7];
    expect_refused(&m, "repeated", "triangle 7 is degenerate");
    kx_mesh_free(&m);

    kx_mesh_copy(&m, &box, err, sizeof err);         /* NaN coordinate */
    m.vert[3 * 6 + 1] = NAN;
    expect_refused(&m, "nan", "vertex 6 has a non-finite");
    m.vert[3 * 6 + 1] = INFINITY;
    expect_refused(&m, "inf", "vertex 6 has a non-finite");
    kx_mesh_free(&m);

    kx_mesh_copy(&m, &box, err, sizeof err);         /* index out of range */
    m.tri[3 * 4] = 8;
    expect_refused(&m, "index", "refers to vertex 8");
    kx_mesh_free(&m);

    kx_mesh_copy(&m, &box, err, sizeof err);         /* a triangle and its back */
    m.ntri = 2;
    m.tri[3] = m.tri[0]; m.tri[4] = m.tri[2]; m.tri[5] = m.tri[1];
    expect_refused(&m, "two", "at least 4");
    kx_mesh_free(&m);

    kx_mesh_copy(&m, &box, err, sizeof err);         /* an edge used 3 times */
    m.tri = realloc(m.tri, 3 * 14 * sizeof *m.tri);  /* + a fin through edge 0-3 */
    m.vert = realloc(m.vert, 3 * 9 * sizeof *m.vert);
    m.vert[24] = 0.05; m.vert[25] = 0.05; m.vert[26] = -0.1;
    int fin[6] = { 0, 3, 8, 3, 0, 8 };
    memcpy(m.tri + 36, fin, sizeof fin);
    m.nvert = 9;
    m.ntri = 14;
    expect_refused(&m, "fin", "used by 4 triangles");
    kx_mesh_free(&m);

    kx_mesh empty = { 0 };
    expect_refused(&empty, "empty", "empty");

    /* the intact box passes, its copy is deep */
    CHECK(kx_mesh_check(&box, err, sizeof err) == 0);
    CHECK(kx_mesh_copy(&m, &box, err, sizeof err) == 0);
    CHECK(m.vert != box.vert && m.tri != box.tri);
    CHECK(memcmp(m.vert, box.vert, 24 * sizeof *m.vert) == 0);
    kx_mesh_free(&m);
    kx_mesh_free(&box);
    kx_mesh_free(&box);                              /* twice is harmless */
}

/* ---- the loader ------------------------------------------------------ */

static int write_file(const char *path, const char *text, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (!f) return -1;
    fwrite(text, 1, n, f);
    return fclose(f);
}

static void test_loader(void)
{
    char err[512], path[256];
    kx_mesh m;
    int pid = (int)getpid();

    CHECK(kx_mesh_load("/nonexistent/kx/none.obj", 1e-3, &m, err, sizeof err) == KX_BAD_INPUT);
    CHECK(strstr(err, "/nonexistent/kx/none.obj: cannot open") != NULL);
    CHECK(m.vert == NULL && m.ntri == 0);

    CHECK(kx_mesh_load(KX_ASSET_DIR "/meshes", 1e-3, &m, err, sizeof err) == KX_BAD_INPUT);
    CHECK(strstr(err, "is a directory") != NULL);

    snprintf(path, sizeof path, "/tmp/kx_test_mesh_%d_garbage.obj", pid);
    char junk[4096];
    unsigned s = 12345;
    for (size_t i = 0; i < sizeof junk; i++) {
        s = s * 1103515245u + 12345u;
        junk[i] = (char)(s >> 16);
    }
    CHECK(write_file(path, junk, sizeof junk) == 0);
    CHECK(kx_mesh_load(path, 1e-3, &m, err, sizeof err) == KX_BAD_INPUT);
    printf("garbage .obj: %s\n", err);
    CHECK(strstr(err, path) == err);
    CHECK(strstr(err, "not a mesh") != NULL || strstr(err, "no faces") != NULL);
    remove(path);

    snprintf(path, sizeof path, "/tmp/kx_test_mesh_%d_garbage.bin", pid);
    CHECK(write_file(path, junk, sizeof junk) == 0);
    CHECK(kx_mesh_load(path, 1e-3, &m, err, sizeof err) == KX_BAD_INPUT);
    printf("garbage .bin: %s\n", err);
    CHECK(strstr(err, "not a supported mesh file (expected .obj or .stl)") != NULL);
    remove(path);

    /* a garbage .stl reaches assimp and is refused by it */
    snprintf(path, sizeof path, "/tmp/kx_test_mesh_%d_garbage.stl", pid);
    CHECK(write_file(path, junk, sizeof junk) == 0);
    CHECK(kx_mesh_load(path, 1e-3, &m, err, sizeof err) == KX_BAD_INPUT);
    printf("garbage .stl: %s\n", err);
    CHECK(strstr(err, path) == err);
    remove(path);

    /* lines only: no triangles */
    snprintf(path, sizeof path, "/tmp/kx_test_mesh_%d_lines.obj", pid);
    const char *lines = "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n";
    CHECK(write_file(path, lines, strlen(lines)) == 0);
    CHECK(kx_mesh_load(path, 1e-3, &m, err, sizeof err) == KX_BAD_INPUT);
    printf("lines: %s\n", err);
    CHECK(strstr(err, path) == err);
    remove(path);

    /* a cube with one face missing: the check's message, after the path */
    snprintf(path, sizeof path, "/tmp/kx_test_mesh_%d_open.obj", pid);
    const char *open_cube =
        "v 0 0 0\nv 20 0 0\nv 0 30 0\nv 20 30 0\nv 0 0 40\nv 20 0 40\nv 0 30 40\nv 20 30 40\n"
        "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\n";
    CHECK(write_file(path, open_cube, strlen(open_cube)) == 0);
    CHECK(kx_mesh_load(path, 1e-3, &m, err, sizeof err) == KX_BAD_INPUT);
    printf("open: %s\n", err);
    CHECK(strstr(err, path) == err);
    CHECK(strstr(err, ": mesh is not closed: edge ") != NULL);
    remove(path);

    /* a cube of quads with per-corner normals: triangulated, welded, closed */
    snprintf(path, sizeof path, "/tmp/kx_test_mesh_%d_cube.obj", pid);
    const char *cube =
        "v 0 0 0\nv 20 0 0\nv 0 30 0\nv 20 30 0\nv 0 0 40\nv 20 0 40\nv 0 30 40\nv 20 30 40\n"
        "vn 0 0 -1\nvn 0 0 1\nvn 0 -1 0\nvn 0 1 0\nvn -1 0 0\nvn 1 0 0\n"
        "f 1//1 3//1 4//1 2//1\nf 5//2 6//2 8//2 7//2\nf 1//3 2//3 6//3 5//3\n"
        "f 3//4 7//4 8//4 4//4\nf 1//5 5//5 7//5 3//5\nf 2//6 4//6 8//6 6//6\n";
    CHECK(write_file(path, cube, strlen(cube)) == 0);
    int rc = kx_mesh_load(path, 1e-3, &m, err, sizeof err);
    if (rc != 0) fprintf(stderr, "cube: %s\n", err);
    CHECK(rc == 0);
    if (rc == 0) {
        CHECK(m.ntri == 12);
        CHECK(m.nvert == 8);
        kx_massprops mp;
        CHECK(kx_mesh_massprops(&m, 1000.0, 0.0, &mp, err, sizeof err) == 0);
        CHECK_NEAR(mp.volume, 0.02 * 0.03 * 0.04, 1e-9 * 2.4e-5);
        CHECK_NEAR(mp.com[2], 0.02, 1e-9);
        kx_mesh_free(&m);
    }
    /* the same cube in reverse winding: inside out */
    const char *cube_rev =
        "v 0 0 0\nv 20 0 0\nv 0 30 0\nv 20 30 0\nv 0 0 40\nv 20 0 40\nv 0 30 40\nv 20 30 40\n"
        "f 2 4 3 1\nf 7 8 6 5\nf 5 6 2 1\nf 4 8 7 3\nf 3 7 5 1\nf 6 8 4 2\n";
    CHECK(write_file(path, cube_rev, strlen(cube_rev)) == 0);
    CHECK(kx_mesh_load(path, 1e-3, &m, err, sizeof err) == KX_BAD_INPUT);
    printf("inside out: %s\n", err);
    CHECK(strstr(err, path) == err && strstr(err, "volume") != NULL);
    CHECK(kx_mesh_load(path, -1.0, &m, err, sizeof err) == KX_BAD_INPUT);
    CHECK(strstr(err, "scale") != NULL);
    remove(path);
}

/* ---- the asset meshes ------------------------------------------------ */

static const char *const asset[8] = {
    "thigh_frame.obj", "cylinder.obj", "rod.obj", "rocker3.obj",
    "coupler.obj", "rocker5.obj", "link6.obj", "tibia.obj"
};

static void test_assets(void)
{
    /* joints of each element in its frame (mm), which its mesh must cover */
    const double al = acos((39.18 * 39.18 + 60.0 * 60.0 - 90.0 * 90.0) / (2 * 39.18 * 60.0));
    const double dl = 166.2 * KX_PI / 180.0;
    const double joints[8][4][2] = {
        { { 0, 0 }, { 6.62, -257.91 }, { -73.99, -385.74 }, { 0, -419.87 } },
        { { 0, 0 }, { 0, 0 }, { 0, 0 }, { 0, 0 } },
        { { 0, 0 }, { 0, 0 }, { 0, 0 }, { 0, 0 } },
        { { -39.18, 0 }, { 0, 0 }, { 63.8, 0 }, { 0, 0 } },
        { { 0, 0 }, { 392, 0 }, { 0, 0 }, { 0, 0 } },
        { { 0, 0 }, { 60, 0 }, { 39.18 * cos(al), 39.18 * sin(al) }, { 0, 0 } },
        { { 0, 0 }, { 75.76, 0 }, { 0, 0 }, { 0, 0 } },
        { { 0, 0 }, { 30 * cos(dl), 30 * sin(dl) }, { 250, 0 }, { 420, 0 } },
    };
    int total = 0;
    printf("%-16s %5s %9s %8s   %-26s %s\n", "mesh", "tris", "volume", "mass",
           "CoM (mm)", "inertia diag about CoM (kg m^2)");
    for (int i = 0; i < 8; i++) {
        char path[512], err[512];
        snprintf(path, sizeof path, "%s/meshes/%s", KX_ASSET_DIR, asset[i]);
        kx_mesh m;
        int rc = kx_mesh_load(path, 1e-3, &m, err, sizeof err);
        if (rc != 0) fprintf(stderr, "%s\n", err);
        CHECK(rc == 0);
        if (rc != 0) continue;
        CHECK(kx_mesh_check(&m, err, sizeof err) == 0);
        /* the file's own vertices and triangles, unchanged by the import */
        FILE *f = fopen(path, "r");
        int nv = 0, nf = 0;
        char line[256];
        while (f && fgets(line, sizeof line, f)) {
            nv += line[0] == 'v' && line[1] == ' ';
            nf += line[0] == 'f' && line[1] == ' ';
        }
        if (f) fclose(f);
        CHECK(m.nvert == nv && m.ntri == nf);
        CHECK(m.ntri >= 200 && m.ntri <= 3000);
        total += m.ntri;
        kx_massprops mp;
        CHECK(kx_mesh_massprops(&m, 2700.0, 0.0, &mp, err, sizeof err) == 0);
        printf("%-16s %5d %6.1f cm3 %6.1f g   (%7.2f, %7.2f, %6.2f)   %.3e %.3e %.3e\n",
               asset[i], m.ntri, mp.volume * 1e6, mp.mass * 1e3, mp.com[0] * 1e3,
               mp.com[1] * 1e3, mp.com[2] * 1e3, mp.inertia[0][0], mp.inertia[1][1],
               mp.inertia[2][2]);
        CHECK(mp.mass > 0.02 && mp.mass < 1.0);     /* aluminium parts, 20 g .. 1 kg */
        /* bounding box (mm) covers the joints, CoM inside it */
        double lo[3] = { 1e9, 1e9, 1e9 }, hi[3] = { -1e9, -1e9, -1e9 };
        for (int v = 0; v < m.nvert; v++)
            for (int k = 0; k < 3; k++) {
                double x = m.vert[3 * v + k] * 1e3;
                if (x < lo[k]) lo[k] = x;
                if (x > hi[k]) hi[k] = x;
            }
        for (int j = 0; j < 4; j++)
            for (int k = 0; k < 2; k++) {
                CHECK(joints[i][j][k] > lo[k] && joints[i][j][k] < hi[k]);
            }
        for (int k = 0; k < 3; k++) CHECK(mp.com[k] * 1e3 > lo[k] && mp.com[k] * 1e3 < hi[k]);
        /* principal moments positive, triangle inequality */
        for (int k = 0; k < 3; k++) {
            CHECK(mp.inertia[k][k] > 0.0);
            CHECK(mp.inertia[k][k] < mp.inertia[(k + 1) % 3][(k + 1) % 3]
                                   + mp.inertia[(k + 2) % 3][(k + 2) % 3]);
        }
        /* bars along x: the centre of mass sits between their ends */
        if (i == 4) CHECK_NEAR(mp.com[0], 0.196, 1e-4);
        if (i == 6) CHECK_NEAR(mp.com[0], 0.5 * 0.07576, 1e-4);
        if (i == 1) CHECK(mp.com[0] > 0.0 && hi[0] < 200.0);       /* never reaches A */
        if (i == 2) CHECK(mp.com[0] < 0.0 && lo[0] <= -180.0);
        kx_mesh_free(&m);
    }
    printf("total triangles: %d\n", total);
    CHECK(total < 20000);
}

/* ---- patient stretch -------------------------------------------------- */

static void test_stretch(void)
{
    char path[512], err[512];
    kx_mesh m, s;
    snprintf(path, sizeof path, "%s/meshes/coupler.obj", KX_ASSET_DIR);
    int rc = kx_mesh_load(path, 1e-3, &m, err, sizeof err);
    CHECK(rc == 0);
    if (rc != 0) return;
    kx_massprops m0, m1;
    CHECK(kx_mesh_massprops(&m, 2700.0, 0.0, &m0, err, sizeof err) == 0);
    const double deltas[3] = { 0.03, -0.05, 0.1225 };
    for (int d = 0; d < 3; d++) {
        double delta = deltas[d];
        CHECK(kx_mesh_copy(&s, &m, err, sizeof err) == 0);
        kx_mesh_stretch(&s, 0, 0.196, +1, delta);
        CHECK(kx_mesh_check(&s, err, sizeof err) == 0);
        double lo0 = 1e9, hi0 = -1e9, lo1 = 1e9, hi1 = -1e9;
        int moved = 0;
        for (int v = 0; v < m.nvert; v++) {
            double x0 = m.vert[3 * v], x1 = s.vert[3 * v];
            if (x0 < lo0) lo0 = x0;
            if (x0 > hi0) hi0 = x0;
            if (x1 < lo1) lo1 = x1;
            if (x1 > hi1) hi1 = x1;
            moved += x1 != x0;
            CHECK(s.vert[3 * v + 1] == m.vert[3 * v + 1]);
        }
        CHECK(moved > 0 && moved < m.nvert);
        CHECK_NEAR(lo1, lo0, 1e-15);
        CHECK_NEAR(hi1 - lo1, hi0 - lo0 + delta, 1e-12);
        CHECK(kx_mesh_massprops(&s, 2700.0, 0.0, &m1, err, sizeof err) == 0);
        /* the bar is 24 mm x 8 mm at mid-length (kx_meshgen: 2 R_EYE x PLATE_T) */
        CHECK_NEAR((m1.volume - m0.volume) / delta, 0.024 * 0.008, 1e-6 * 0.024 * 0.008);
        if (delta > 0) CHECK(m1.volume > m0.volume);
        kx_mesh_free(&s);
    }
    kx_mesh_free(&m);

    /* the thigh frame: E and H (below the split) move down for a taller
    ** patient, up for a shorter one; still a closed solid */
    snprintf(path, sizeof path, "%s/meshes/thigh_frame.obj", KX_ASSET_DIR);
    rc = kx_mesh_load(path, 1e-3, &m, err, sizeof err);
    CHECK(rc == 0);
    if (rc != 0) return;
    CHECK(kx_mesh_massprops(&m, 2700.0, 0.0, &m0, err, sizeof err) == 0);
    const double shifts[2] = { -0.05, 0.05 };
    for (int d = 0; d < 2; d++) {
        CHECK(kx_mesh_copy(&s, &m, err, sizeof err) == 0);
        kx_mesh_stretch(&s, 1, -0.322, -1, shifts[d]);
        rc = kx_mesh_check(&s, err, sizeof err);
        if (rc != 0) fprintf(stderr, "stretched thigh: %s\n", err);
        CHECK(rc == 0);
        double lo0 = 1e9, lo1 = 1e9, hi0 = -1e9, hi1 = -1e9;
        int above = 0, below = 0;
        for (int v = 0; v < m.nvert; v++) {
            double y0 = m.vert[3 * v + 1], y1 = s.vert[3 * v + 1];
            if (y0 < lo0) lo0 = y0;
            if (y0 > hi0) hi0 = y0;
            if (y1 < lo1) lo1 = y1;
            if (y1 > hi1) hi1 = y1;
            above += y0 > -0.322;
            below += y0 < -0.322;
        }
        CHECK(above > 0 && below > 0);
        CHECK_NEAR(hi1, hi0, 1e-15);
        CHECK_NEAR(lo1, lo0 + shifts[d], 1e-12);
        CHECK(kx_mesh_massprops(&s, 2700.0, 0.0, &m1, err, sizeof err) == 0);
        if (shifts[d] < 0) CHECK(m1.volume > m0.volume);
        else CHECK(m1.volume < m0.volume);
        kx_mesh_free(&s);
    }
    /* a bad axis changes nothing */
    CHECK(kx_mesh_copy(&s, &m, err, sizeof err) == 0);
    kx_mesh_stretch(&s, 3, 0.0, 1, 1.0);
    CHECK(memcmp(s.vert, m.vert, (size_t)m.nvert * 3 * sizeof *m.vert) == 0);
    kx_mesh_free(&s);
    kx_mesh_free(&m);
}

int main(void)
{
    test_box();
    test_rotated_box();
    test_regular_prism();
    test_polygon_prism();
    test_refusals();
    test_loader();
    test_assets();
    test_stretch();
    return TEST_DONE();
}
