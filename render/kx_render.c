/*
** kx_render — OSMesa (llvmpipe) renderer.  Fixed-function GL 1.5 with
** vertex buffers: each mesh becomes one array of positions and normals
** (normals averaged across edges sharper than a crease angle, so turned
** parts look round and plates keep their edges), each distinct corner once,
** drawn with indices (the paper's model: 8,358 vertices to light a frame
** instead of 31,440 corners; the same pixels), one model-view per element.
**
** Speed: on llvmpipe the full-screen background and floor cost 4x as much
** as the exoskeleton itself, and they never change for a camera.  They are
** drawn once per camera into a CPU image; each frame then draws only the
** elements and the leg over a transparent clear, with premultiplied alpha,
** and is composited over that image on the CPU (the floor is below
** everything, so it never hides anything).  The HUD is blended in last.
** Multisampling (kx_render_set_antialias) is off by default: 4x costs
** llvmpipe 4-8x the frame time, which stills can afford and videos cannot.
**
** OSMesa exports the GL entry points itself: GL_GLEXT_PROTOTYPES, and no
** libGL in the link (stack notes).
*/
#define GL_GLEXT_PROTOTYPES 1
#include "kx_render.h"
#include "kx_base.h"
#include "kx_bounds.h"

#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <malloc.h>
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>



static const unsigned char body_rgb[KX_NBODY][3] = {
    { 150, 158, 172 },   /* 0 thigh frame: anodised grey */
    {  62,  66,  76 },   /* 1 actuator cylinder: dark */
    { 205, 208, 214 },   /* 2 actuator rod: chrome */
    { 240, 140,  30 },   /* 3 rocker about B: orange */
    {  50, 115, 220 },   /* 4 coupler: blue */
    {  70, 185,  95 },   /* 5 rocker about E: green */
    { 170,  80, 200 },   /* 6 link: purple */
    {  30, 170, 175 },   /* 7 tibia: teal */
};
static const unsigned char leg_rgb[3] = { 242, 200, 172 };
#define LEG_ALPHA 0.38f

void kx_render_body_rgb(int body, unsigned char rgb[3])
{
    const unsigned char *c = body >= 0 && body < KX_NBODY ? body_rgb[body] : leg_rgb;
    memcpy(rgb, c, 3);
}

/* A mesh in GL: interleaved position and normal (6 floats a vertex), each
** distinct corner once, and the triangles as indices into them. */
typedef struct gl_mesh {
    GLuint vbo, ibo;
    int nindex;
} gl_mesh;

enum { LEG_THIGH, LEG_KNEE, LEG_SHANK, LEG_ANKLE, LEG_FOOT, NLEG };

struct kx_render {
    int w, h;
    const kx_model *m;
    OSMesaContext ctx;
    unsigned char *buf;           /* OSMesa's colour buffer, w x h RGBA */
    kx_hud *hud;
    int leg;
    double hip;        /* thigh's hip flexion for the next frames, rad (issue 12) */
    int samples;                  /* multisampling (0: none) */
    unsigned char *bg[KX_NCAM];   /* background and floor per camera, lazily */
    GLuint fbo, rb_color, rb_depth;
    gl_mesh body[KX_NBODY];
    gl_mesh legm[NLEG];
    long tri_body, tri_leg;
    double floor_y;
    double tibia_end;             /* the drawn tibia's distal end, m along its x */
    double view[KX_NCAM][16], proj[16];
    double eye_dist[KX_NCAM];
};

/* ---- small matrix helpers (column-major, as GL) ---- */

static void mat_mul(const double a[16], const double b[16], double o[16])
{
    double r[16];
    for (int c = 0; c < 4; c++)
        for (int rr = 0; rr < 4; rr++) {
            double s = 0;
            for (int k = 0; k < 4; k++) s += a[k * 4 + rr] * b[c * 4 + k];
            r[c * 4 + rr] = s;
        }
    memcpy(o, r, sizeof r);
}

static void look_at(const double eye[3], const double at[3], double o[16])
{
    double f[3] = { at[0] - eye[0], at[1] - eye[1], at[2] - eye[2] };
    double up[3] = { 0, 1, 0 };
    double n = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    for (int k = 0; k < 3; k++) f[k] /= n;
    double s[3] = { f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2],
                    f[0] * up[1] - f[1] * up[0] };
    n = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    for (int k = 0; k < 3; k++) s[k] /= n;
    double u[3] = { s[1] * f[2] - s[2] * f[1], s[2] * f[0] - s[0] * f[2],
                    s[0] * f[1] - s[1] * f[0] };
    memset(o, 0, 16 * sizeof *o);
    for (int k = 0; k < 3; k++) {
        o[k * 4 + 0] = s[k];
        o[k * 4 + 1] = u[k];
        o[k * 4 + 2] = -f[k];
    }
    o[12] = -(s[0] * eye[0] + s[1] * eye[1] + s[2] * eye[2]);
    o[13] = -(u[0] * eye[0] + u[1] * eye[1] + u[2] * eye[2]);
    o[14] = f[0] * eye[0] + f[1] * eye[1] + f[2] * eye[2];
    o[15] = 1;
}

static void perspective(double fovy, double aspect, double zn, double zf, double o[16])
{
    double f = 1.0 / tan(fovy / 2);
    memset(o, 0, 16 * sizeof *o);
    o[0] = f / aspect;
    o[5] = f;
    o[10] = (zf + zn) / (zn - zf);
    o[11] = -1;
    o[14] = 2 * zf * zn / (zn - zf);
}

/* Model matrix of an element frame: translate (x, y), rotate about z. */
static void frame_matrix(double x, double y, double ang, double o[16])
{
    double c = cos(ang), s = sin(ang);
    memset(o, 0, 16 * sizeof *o);
    o[0] = c; o[1] = s;
    o[4] = -s; o[5] = c;
    o[10] = 1;
    o[12] = x; o[13] = y;
    o[15] = 1;
}

/* ---- meshes ---- */

/*
** Expands an indexed mesh into per-corner positions and normals: a corner's
** normal averages (area-weighted) the faces around its vertex whose normal is
** within the crease angle of its own face.
*/
static float *expand_mesh(const kx_mesh *m, double cos_crease)
{
    int nt = m->ntri, nv = m->nvert;
    double *fn = malloc(sizeof(double) * 3 * (size_t)(nt > 0 ? nt : 1));
    int *cnt = calloc((size_t)nv + 1, sizeof(int));
    int *adj = malloc(sizeof(int) * 3 * (size_t)(nt > 0 ? nt : 1));
    float *out = malloc(sizeof(float) * 18 * (size_t)(nt > 0 ? nt : 1));
    if (!fn || !cnt || !adj || !out) {
        free(fn); free(cnt); free(adj); free(out);
        return NULL;
    }
    for (int t = 0; t < nt; t++) {
        const double *a = m->vert + 3 * m->tri[3 * t], *b = m->vert + 3 * m->tri[3 * t + 1],
                     *c = m->vert + 3 * m->tri[3 * t + 2];
        double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
        double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
        double *n = fn + 3 * t;
        n[0] = u[1] * v[2] - u[2] * v[1];     /* length = twice the area */
        n[1] = u[2] * v[0] - u[0] * v[2];
        n[2] = u[0] * v[1] - u[1] * v[0];
        for (int k = 0; k < 3; k++) cnt[m->tri[3 * t + k] + 1]++;
    }
    for (int i = 0; i < nv; i++) cnt[i + 1] += cnt[i];
    int *fill = calloc((size_t)nv, sizeof(int));
    if (!fill) {
        free(fn); free(cnt); free(adj); free(out);
        return NULL;
    }
    for (int t = 0; t < nt; t++)
        for (int k = 0; k < 3; k++) {
            int v = m->tri[3 * t + k];
            adj[cnt[v] + fill[v]++] = t;
        }
    for (int t = 0; t < nt; t++) {
        const double *n0 = fn + 3 * t;
        double l0 = sqrt(n0[0] * n0[0] + n0[1] * n0[1] + n0[2] * n0[2]);
        for (int k = 0; k < 3; k++) {
            int v = m->tri[3 * t + k];
            double s[3] = { 0, 0, 0 };
            for (int j = cnt[v]; j < cnt[v + 1]; j++) {
                const double *n1 = fn + 3 * adj[j];
                double l1 = sqrt(n1[0] * n1[0] + n1[1] * n1[1] + n1[2] * n1[2]);
                double d = (n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2]) / (l0 * l1 + 1e-300);
                if (d >= cos_crease)
                    for (int q = 0; q < 3; q++) s[q] += n1[q];
            }
            double l = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
            if (!(l > 0)) { memcpy(s, n0, sizeof s); l = l0 > 0 ? l0 : 1; }
            float *o = out + 18 * t + 6 * k;
            for (int q = 0; q < 3; q++) {
                o[q] = (float)m->vert[3 * v + q];
                o[3 + q] = (float)(s[q] / l);
            }
        }
    }
    free(fn); free(cnt); free(adj); free(fill);
    return out;
}

/*
** Corners that are equal in position and normal (bit for bit) become one
** vertex: the same triangles as a flat array, drawn with indices, so
** llvmpipe's vertex stage lights each shared corner once instead of up to
** six times (its vertex cache).  Returns the vertex count, or -1.
*/
static int dedup_corners(const float *a, int ncorner, float **vout, GLuint **iout)
{
    int cap = 1;
    while (cap < 2 * ncorner) cap <<= 1;
    int *slot = malloc(sizeof(int) * (size_t)cap);
    float *v = malloc(sizeof(float) * 6 * (size_t)(ncorner > 0 ? ncorner : 1));
    GLuint *idx = malloc(sizeof(GLuint) * (size_t)(ncorner > 0 ? ncorner : 1));
    if (!slot || !v || !idx) {
        free(slot); free(v); free(idx);
        return -1;
    }
    memset(slot, 0xff, sizeof(int) * (size_t)cap);
    int nv = 0;
    for (int c = 0; c < ncorner; c++) {
        const float *p = a + 6 * c;
        uint32_t h = 2166136261u;                 /* FNV-1a over the 24 bytes */
        const unsigned char *b = (const unsigned char *)p;
        for (int k = 0; k < 24; k++) h = (h ^ b[k]) * 16777619u;
        int j = (int)(h & (uint32_t)(cap - 1));
        while (slot[j] >= 0 && memcmp(v + 6 * slot[j], p, 24) != 0) j = (j + 1) & (cap - 1);
        if (slot[j] < 0) {
            memcpy(v + 6 * nv, p, 24);
            slot[j] = nv++;
        }
        idx[c] = (GLuint)slot[j];
    }
    free(slot);
    *vout = v;
    *iout = idx;
    return nv;
}

static int upload(const kx_mesh *m, double crease_deg, gl_mesh *g)
{
    float *a = expand_mesh(m, cos(crease_deg * KX_DEG));
    if (!a) return -1;
    float *v = NULL;
    GLuint *idx = NULL;
    int nv = dedup_corners(a, 3 * m->ntri, &v, &idx);
    free(a);
    if (nv < 0) return -1;
    glGenBuffers(1, &g->vbo);
    glBindBuffer(GL_ARRAY_BUFFER, g->vbo);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(sizeof(float) * 6 * (size_t)nv), v,
                 GL_STATIC_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glGenBuffers(1, &g->ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g->ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, (GLsizeiptr)(sizeof(GLuint) * 3 * (size_t)m->ntri),
                 idx, GL_STATIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
    free(v);
    free(idx);
    g->nindex = 3 * m->ntri;
    return 0;
}

/* A growable indexed mesh for the patient leg's procedural parts. */
typedef struct builder {
    kx_mesh m;
    int cap_v, cap_t;
    int fail;
} builder;

static int add_vert(builder *b, double x, double y, double z)
{
    if (b->m.nvert == b->cap_v) {
        int nc = b->cap_v ? 2 * b->cap_v : 256;
        double *nv = realloc(b->m.vert, sizeof(double) * 3 * (size_t)nc);
        if (!nv) { b->fail = 1; return 0; }
        b->m.vert = nv;
        b->cap_v = nc;
    }
    double *v = b->m.vert + 3 * b->m.nvert;
    v[0] = x; v[1] = y; v[2] = z;
    return b->m.nvert++;
}

static void add_tri(builder *b, int i, int j, int k)
{
    if (b->fail) return;
    if (b->m.ntri == b->cap_t) {
        int nc = b->cap_t ? 2 * b->cap_t : 512;
        int *nt = realloc(b->m.tri, sizeof(int) * 3 * (size_t)nc);
        if (!nt) { b->fail = 1; return; }
        b->m.tri = nt;
        b->cap_t = nc;
    }
    int *t = b->m.tri + 3 * b->m.ntri++;
    t[0] = i; t[1] = j; t[2] = k;
}

/* Makes the mesh's triangles face outwards (positive signed volume). */
static void orient_outward(builder *b)
{
    double vol = 0;
    for (int t = 0; t < b->m.ntri; t++) {
        const double *p = b->m.vert + 3 * b->m.tri[3 * t], *q = b->m.vert + 3 * b->m.tri[3 * t + 1],
                     *r = b->m.vert + 3 * b->m.tri[3 * t + 2];
        vol += p[0] * (q[1] * r[2] - q[2] * r[1]) - p[1] * (q[0] * r[2] - q[2] * r[0])
             + p[2] * (q[0] * r[1] - q[1] * r[0]);
    }
    if (vol < 0)
        for (int t = 0; t < b->m.ntri; t++) {
            int s = b->m.tri[3 * t + 1];
            b->m.tri[3 * t + 1] = b->m.tri[3 * t + 2];
            b->m.tri[3 * t + 2] = s;
        }
}

#define RING 32

/*
** A closed tube along the direction d (unit, in the xy plane) from origin o:
** stations s[i] with radii r[i], each ring centred at z = -(gap + r) so the
** lateral surface stays flat against the exoskeleton.  Radii between the
** stations follow a smoothstep, sub rings per interval.
*/
static void tube(builder *b, const double o[2], const double d[2], const double *s,
                 const double *r, int ns, double gap, int sub)
{
    double n[2] = { -d[1], d[0] };
    int nr = (ns - 1) * sub + 1, first = b->m.nvert;
    for (int i = 0; i < nr; i++) {
        int seg = i / sub, k = i % sub;
        if (seg >= ns - 1) { seg = ns - 2; k = sub; }
        double u = (double)k / sub, w = u * u * (3 - 2 * u);
        double si = s[seg] + (s[seg + 1] - s[seg]) * u;
        double ri = r[seg] + (r[seg + 1] - r[seg]) * w;
        double zc = -(gap + ri);
        for (int j = 0; j < RING; j++) {
            double ph = 2 * KX_PI * j / RING;
            double a = ri * cos(ph);
            add_vert(b, o[0] + si * d[0] + a * n[0], o[1] + si * d[1] + a * n[1],
                     zc + ri * sin(ph));
        }
    }
    for (int i = 0; i + 1 < nr; i++)
        for (int j = 0; j < RING; j++) {
            int a = first + i * RING + j, bb = first + i * RING + (j + 1) % RING;
            add_tri(b, a, bb, a + RING);
            add_tri(b, bb, bb + RING, a + RING);
        }
    /* caps */
    int c0 = add_vert(b, o[0] + s[0] * d[0], o[1] + s[0] * d[1], -(gap + r[0]));
    int c1 = add_vert(b, o[0] + s[ns - 1] * d[0], o[1] + s[ns - 1] * d[1], -(gap + r[ns - 1]));
    int last = first + (nr - 1) * RING;
    for (int j = 0; j < RING; j++) {
        add_tri(b, c0, first + (j + 1) % RING, first + j);
        add_tri(b, c1, last + j, last + (j + 1) % RING);
    }
}

/* An ellipsoid-like closed surface: semi-axes a[3], signed power e (1: an
** ellipsoid, < 1: boxier). */
static void blob(builder *b, const double c[3], const double a[3], double e)
{
    const int nlat = 14;
    int top = add_vert(b, c[0], c[1] + a[1], c[2]);
    int first = b->m.nvert;
    for (int i = 1; i < nlat; i++) {
        double th = KX_PI * i / nlat;
        for (int j = 0; j < RING; j++) {
            double ph = 2 * KX_PI * j / RING;
            double x = sin(th) * cos(ph), y = cos(th), z = sin(th) * sin(ph);
            x = copysign(pow(fabs(x), e), x);
            y = copysign(pow(fabs(y), e), y);
            z = copysign(pow(fabs(z), e), z);
            add_vert(b, c[0] + a[0] * x, c[1] + a[1] * y, c[2] + a[2] * z);
        }
    }
    int bot = add_vert(b, c[0], c[1] - a[1], c[2]);
    for (int j = 0; j < RING; j++) {
        int j1 = (j + 1) % RING;
        add_tri(b, top, first + j1, first + j);
        add_tri(b, bot, first + (nlat - 2) * RING + j, first + (nlat - 2) * RING + j1);
    }
    for (int i = 0; i + 2 < nlat; i++)
        for (int j = 0; j < RING; j++) {
            int j1 = (j + 1) % RING;
            int p = first + i * RING;
            add_tri(b, p + j, p + j1, p + RING + j);
            add_tri(b, p + j1, p + RING + j1, p + RING + j);
        }
}

static int finish_part(builder *b, gl_mesh *g, long *ntri)
{
    if (b->fail) return -1;
    orient_outward(b);
    int rc = upload(&b->m, 50, g);
    *ntri += b->m.ntri;
    free(b->m.vert);
    free(b->m.tri);
    memset(b, 0, sizeof *b);
    return rc;
}

/*
** The patient's leg, sized from the height h (Winter: thigh 0.245 h, shank
** 0.246 h, foot length 0.152 h, ankle height 0.039 h; girths from a 1.70 m
** adult, scaled with h).  Thigh and knee in the thigh frame (knee centre at
** H), shank, ankle and foot in the tibia's frame (x down the shank, y
** anterior at full extension).
*/
static int build_leg(kx_render *r)
{
    const kx_model *m = r->m;
    double h = m->patient.height, k = h / 1.70, gap = 0.013;
    double H[2] = { m->geom.H[0], m->geom.H[1] };
    builder b = { { 0, 0, NULL, NULL, 0 }, 0, 0, 0 };
    int rc = 0;
    /* thigh: from the knee up past the hip */
    double ts[] = { 0, 0.10 * k, 0.24 * k, 0.245 * h - 0.04 * k, 0.245 * h + 0.03 * k };
    double tr[] = { 0.055 * k, 0.064 * k, 0.078 * k, 0.084 * k, 0.076 * k };
    tube(&b, H, (double[2]){ 0, 1 }, ts, tr, 5, gap, 4);
    rc |= finish_part(&b, &r->legm[LEG_THIGH], &r->tri_leg);
    blob(&b, (double[3]){ H[0], H[1], -(gap + 0.055 * k) },
         (double[3]){ 0.055 * k, 0.055 * k, 0.055 * k }, 1.0);
    rc |= finish_part(&b, &r->legm[LEG_KNEE], &r->tri_leg);
    /* shank, in the tibia frame */
    double L = 0.246 * h;
    double ss[] = { 0, 0.08 * k, 0.15 * k, 0.30 * k, L - 0.03 * k, L };
    double sr[] = { 0.053 * k, 0.057 * k, 0.058 * k, 0.040 * k, 0.027 * k, 0.026 * k };
    tube(&b, (double[2]){ 0, 0 }, (double[2]){ 1, 0 }, ss, sr, 6, gap, 4);
    rc |= finish_part(&b, &r->legm[LEG_SHANK], &r->tri_leg);
    blob(&b, (double[3]){ L, 0, -(gap + 0.028 * k) },
         (double[3]){ 0.028 * k, 0.028 * k, 0.028 * k }, 1.0);
    rc |= finish_part(&b, &r->legm[LEG_ANKLE], &r->tri_leg);
    /* foot: 0.152 h long, 1/4 of it behind the ankle, sole 0.039 h below it */
    double fa = 0.5 * 0.039 * h + 0.004 * k;
    blob(&b, (double[3]){ L + 0.039 * h - fa, 0.25 * 0.152 * h, -(gap + 0.045 * k) },
         (double[3]){ fa, 0.5 * 0.152 * h, 0.045 * k }, 0.55);
    rc |= finish_part(&b, &r->legm[LEG_FOOT], &r->tri_leg);
    /* the floor: just under the sole at full extension */
    r->floor_y = H[1] - (L + 0.039 * h) - 0.006 * k;
    return rc;
}

/*
** The tibia (element 7) drawn to the patient's size: its mesh is the 1.70 m
** patient's (433 mm, ending just below the ankle of a 0.246 h shank), which
** would go through the floor of a short patient.  Past the knee joint's eyes
** (x > TIBIA_KEEP) the mesh is mapped linearly so that its distal end scales
** with the shank (Winter 0.246 h, the model's shank_factor), x_end h / 1.70.
** Drawing only: the physics keeps the model's element 7.
*/
#define TIBIA_KEEP 0.06
static double tibia_to_patient(kx_mesh *t, double h)
{
    double xmax = -INFINITY;
    for (int i = 0; i < t->nvert; i++)
        if (t->vert[3 * i] > xmax) xmax = t->vert[3 * i];
    if (!(xmax > TIBIA_KEEP)) return xmax;
    double end = xmax * h / 1.70;
    if (end < TIBIA_KEEP + 0.01) end = TIBIA_KEEP + 0.01;
    double s = (end - TIBIA_KEEP) / (xmax - TIBIA_KEEP);
    for (int i = 0; i < t->nvert; i++) {
        double *x = &t->vert[3 * i];
        if (*x > TIBIA_KEEP) *x = TIBIA_KEEP + (*x - TIBIA_KEEP) * s;
    }
    return end;
}

/* ---- cameras ---- */

static void setup_cameras(kx_render *r)
{
    double h = r->m->patient.height, k = h / 1.70;
    double ytop = r->m->geom.H[1] + 0.245 * h + 0.05 * k, ybot = r->floor_y - 0.02;
    double ymid = 0.5 * (ytop + ybot), half = 0.5 * (ytop - ybot) * 1.06;
    double fovy = 30 * KX_DEG, aspect = (double)r->w / r->h;
    double hfit = half;
    /* a frame narrower than wide enough for ~0.85 m side to side: fit width */
    if (aspect * half < 0.45 * k) hfit = 0.45 * k / aspect;
    double D = hfit / tan(fovy / 2);
    perspective(fovy, aspect, 0.3 * D, 3.5 * D, r->proj);
    static const double el[KX_NCAM] = { 6, 6, 16 }, az[KX_NCAM] = { 0, 90, 42 };
    double tgt[KX_NCAM][3] = {
        { -0.13 * k, ymid, 0 },
        { -0.05 * k, ymid, 0.06 * k },       /* lateral (+z) is image-left: keep the
                                                exoskeleton clear of the HUD */
        { -0.12 * k, ymid, -0.03 * k },
    };
    for (int c = 0; c < KX_NCAM; c++) {
        double e = el[c] * KX_DEG, a = az[c] * KX_DEG;
        double Dc = c == KX_CAM_THREE_QUARTER ? 1.12 * D : D;
        double eye[3] = { tgt[c][0] + Dc * cos(e) * sin(a), tgt[c][1] + Dc * sin(e),
                          tgt[c][2] + Dc * cos(e) * cos(a) };
        look_at(eye, tgt[c], r->view[c]);
        r->eye_dist[c] = Dc;
    }
}

/* ---- GL state and drawing ---- */

static int make_current(kx_render *r)
{
    if (OSMesaGetCurrentContext() == r->ctx) return 0;
    return OSMesaMakeCurrent(r->ctx, r->buf, GL_UNSIGNED_BYTE, r->w, r->h) ? 0 : -1;
}

static void drop_fbo(kx_render *r)
{
    if (!r->fbo) return;
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteFramebuffers(1, &r->fbo);
    glDeleteRenderbuffers(1, &r->rb_color);
    glDeleteRenderbuffers(1, &r->rb_depth);
    r->fbo = r->rb_color = r->rb_depth = 0;
    r->samples = 0;
}

static void setup_fbo(kx_render *r, int want)
{
    GLint maxs = 0;
    drop_fbo(r);
    glGetIntegerv(GL_MAX_SAMPLES, &maxs);
    r->samples = want > maxs ? maxs : want;
    if (r->samples < 2) { r->samples = 0; return; }
    glGenFramebuffers(1, &r->fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo);
    glGenRenderbuffers(1, &r->rb_color);
    glBindRenderbuffer(GL_RENDERBUFFER, r->rb_color);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, r->samples, GL_RGBA8, r->w, r->h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              r->rb_color);
    glGenRenderbuffers(1, &r->rb_depth);
    glBindRenderbuffer(GL_RENDERBUFFER, r->rb_depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, r->samples, GL_DEPTH_COMPONENT24,
                                     r->w, r->h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                              r->rb_depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) drop_fbo(r);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

static void setup_gl(void)
{
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glShadeModel(GL_SMOOTH);
    glEnable(GL_COLOR_MATERIAL);
    glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
    GLfloat amb[4] = { 0.30f, 0.30f, 0.33f, 1 };
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, amb);
    GLfloat spec[4] = { 0.35f, 0.35f, 0.35f, 1 };
    glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, spec);
    glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 40);
    GLfloat d0[4] = { 0.72f, 0.72f, 0.70f, 1 }, s0[4] = { 0.6f, 0.6f, 0.6f, 1 };
    GLfloat d1[4] = { 0.28f, 0.30f, 0.34f, 1 }, s1[4] = { 0, 0, 0, 1 };
    glLightfv(GL_LIGHT0, GL_DIFFUSE, d0);
    glLightfv(GL_LIGHT0, GL_SPECULAR, s0);
    glLightfv(GL_LIGHT1, GL_DIFFUSE, d1);
    glLightfv(GL_LIGHT1, GL_SPECULAR, s1);
    glEnable(GL_LIGHT0);
    glEnable(GL_LIGHT1);
    /* premultiplied: colour and coverage both composite "over" */
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glFogi(GL_FOG_MODE, GL_LINEAR);
    glHint(GL_FOG_HINT, GL_NICEST);
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
}

int kx_render_create(int w, int h, const kx_model *m, kx_render **out,
                     char *err, size_t errsz)
{
    *out = NULL;
    const kx_bound *sz = kx_bound_get(KX_BOUND_SIZE_PX);
    if (w < sz->lo || h < sz->lo || w > sz->hi || h > sz->hi || (w | h) & 1) {
        snprintf(err, errsz, "render: frame size %dx%d: expected even sizes in %g..%g", w, h,
                 sz->lo, sz->hi);
        return -1;
    }
    /* llvmpipe allocates and frees big buffers on every draw; keep glibc
    ** from returning them to the system each time (3-4x, stack notes). */
    static int malloc_tuned;
    if (!malloc_tuned) {
        mallopt(M_MMAP_THRESHOLD, 256 << 20);
        mallopt(M_TRIM_THRESHOLD, 512 << 20);
        malloc_tuned = 1;
    }
    kx_render *r = calloc(1, sizeof *r);
    if (!r) { snprintf(err, errsz, "render: out of memory"); return -1; }
    r->w = w;
    r->h = h;
    r->m = m;
    r->leg = 1;
    if (kx_hud_create(w, h, NULL, &r->hud, err, errsz) != 0) {
        free(r);
        return -1;
    }
    r->buf = malloc((size_t)w * h * 4);
    r->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, NULL);
    if (!r->buf || !r->ctx) {
        snprintf(err, errsz, "render: cannot create an OSMesa context%s",
                 r->buf ? "" : " (out of memory)");
        kx_render_destroy(r);
        return -1;
    }
    if (make_current(r) != 0) {
        snprintf(err, errsz, "render: OSMesaMakeCurrent failed for %dx%d", w, h);
        kx_render_destroy(r);
        return -1;
    }
    OSMesaPixelStore(OSMESA_Y_UP, 0);
    setup_gl();
    const char *env = getenv("KX_RENDER_MSAA");
    if (env) setup_fbo(r, atoi(env));
    for (int i = 0; i < KX_NBODY; i++) {
        kx_mesh tib = { 0, 0, NULL, NULL, 0 };
        char msg[128];
        if (i == 7) {
            if (kx_mesh_copy(&tib, &m->mesh[i], msg, sizeof msg) != 0) {
                snprintf(err, errsz, "render: %s", msg);
                kx_render_destroy(r);
                return -1;
            }
            r->tibia_end = tibia_to_patient(&tib, m->patient.height);
        }
        int up = upload(i == 7 ? &tib : &m->mesh[i], 35, &r->body[i]);
        kx_mesh_free(&tib);
        if (up != 0) {
            snprintf(err, errsz, "render: out of memory preparing mesh %s", kx_body_name[i]);
            kx_render_destroy(r);
            return -1;
        }
        r->tri_body += m->mesh[i].ntri;
    }
    if (build_leg(r) != 0) {
        snprintf(err, errsz, "render: out of memory preparing the leg");
        kx_render_destroy(r);
        return -1;
    }
    setup_cameras(r);
    GLenum e = glGetError();
    if (e != GL_NO_ERROR) {
        snprintf(err, errsz, "render: GL error 0x%x while setting up", (unsigned)e);
        kx_render_destroy(r);
        return -1;
    }
    *out = r;
    return 0;
}

void kx_render_destroy(kx_render *r)
{
    if (!r) return;
    if (r->ctx && make_current(r) == 0) {
        for (int i = 0; i < KX_NBODY; i++) {
            if (r->body[i].vbo) glDeleteBuffers(1, &r->body[i].vbo);
            if (r->body[i].ibo) glDeleteBuffers(1, &r->body[i].ibo);
        }
        for (int i = 0; i < NLEG; i++) {
            if (r->legm[i].vbo) glDeleteBuffers(1, &r->legm[i].vbo);
            if (r->legm[i].ibo) glDeleteBuffers(1, &r->legm[i].ibo);
        }
        drop_fbo(r);
    }
    for (int c = 0; c < KX_NCAM; c++) free(r->bg[c]);
    if (r->ctx) OSMesaDestroyContext(r->ctx);
    kx_hud_destroy(r->hud);
    free(r->buf);
    free(r);
}

void kx_render_set_hip(kx_render *r, double psi)
{
    if (r && isfinite(psi)) r->hip = psi;
}

void kx_render_set_leg(kx_render *r, int on) { r->leg = on != 0; }

int kx_render_set_antialias(kx_render *r, int samples)
{
    if (make_current(r) != 0) return 0;
    setup_fbo(r, samples);
    for (int c = 0; c < KX_NCAM; c++) {   /* redrawn at the new quality */
        free(r->bg[c]);
        r->bg[c] = NULL;
    }
    return r->samples;
}

const unsigned char *kx_render_pixels(const kx_render *r) { return r->buf; }

long kx_render_triangles(const kx_render *r)
{
    return r->tri_body + (r->leg ? r->tri_leg : 0);
}

double kx_render_floor_y(const kx_render *r) { return r->floor_y; }
double kx_render_tibia_end(const kx_render *r) { return r->tibia_end; }

void kx_render_view_proj(const kx_render *r, int camera, double vp[16])
{
    if (camera < 0 || camera >= KX_NCAM) camera = KX_CAM_SIDE;
    mat_mul(r->proj, r->view[camera], vp);
}

double kx_render_project(const kx_render *r, int camera, const double p[3], double px[2])
{
    double vp[16];
    kx_render_view_proj(r, camera, vp);
    double c[4];
    for (int i = 0; i < 4; i++)
        c[i] = vp[i] * p[0] + vp[4 + i] * p[1] + vp[8 + i] * p[2] + vp[12 + i];
    px[0] = (c[0] / c[3] + 1) * 0.5 * r->w;
    px[1] = (1 - c[1] / c[3]) * 0.5 * r->h;
    return c[3];
}

static void draw_mesh(const gl_mesh *g)
{
    glBindBuffer(GL_ARRAY_BUFFER, g->vbo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g->ibo);
    glVertexPointer(3, GL_FLOAT, 6 * sizeof(float), (const void *)0);
    glNormalPointer(GL_FLOAT, 6 * sizeof(float), (const void *)(3 * sizeof(float)));
    glDrawElements(GL_TRIANGLES, g->nindex, GL_UNSIGNED_INT, (const void *)0);
}

static void load_model_view(const double view[16], double x, double y, double ang)
{
    double mm[16], mv[16];
    frame_matrix(x, y, ang, mm);
    mat_mul(view, mm, mv);
    glLoadMatrixd(mv);
}

/* Background: a vertical gradient, in the floor's GL state (render_background):
** at eye z = 0 the fog factor clamps to 1, so fog leaves its colours as
** they are, and the depth test passes without writing. */
static void draw_background(void)
{
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glBegin(GL_QUADS);
    glColor3ub(34, 38, 46);
    glVertex2f(-1, 1);
    glVertex2f(1, 1);
    glColor3ub(74, 79, 90);
    glVertex2f(1, -1);
    glVertex2f(-1, -1);
    glEnd();
}

static void draw_floor(const kx_render *r, int cam)
{
    double y = r->floor_y, ext = 2.0, step = 0.1;
    glLoadMatrixd(r->view[cam]);
    glBegin(GL_QUADS);
    glColor3ub(52, 56, 64);
    glVertex3d(-ext, y, -ext);
    glVertex3d(-ext, y, ext);
    glVertex3d(ext, y, ext);
    glVertex3d(ext, y, -ext);
    glEnd();
    glDisable(GL_POLYGON_OFFSET_FILL);
    glBegin(GL_LINES);
    int n = (int)lround(ext / step);
    for (int i = -n; i <= n; i++) {
        if (i == 0) glColor3ub(120, 126, 140);
        else glColor3ub(84, 90, 102);
        glVertex3d(i * step, y, -ext);
        glVertex3d(i * step, y, ext);
        glVertex3d(-ext, y, i * step);
        glVertex3d(ext, y, i * step);
    }
    glEnd();
}

static void begin_pass(kx_render *r)
{
    if (r->fbo) glBindFramebuffer(GL_FRAMEBUFFER, r->fbo);
    glViewport(0, 0, r->w, r->h);
}

/* Resolves the multisampled buffer (if any) into OSMesa's and waits. */
static void end_pass(kx_render *r)
{
    if (r->fbo) {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, r->fbo);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
        glBlitFramebuffer(0, 0, r->w, r->h, 0, 0, r->w, r->h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
    }
    glFinish();
}

/* The camera's background and floor, drawn once into r->bg[camera]. */
static int render_background(kx_render *r, int camera)
{
    size_t n = (size_t)r->w * r->h * 4;
    unsigned char *img = malloc(n);
    if (!img) return -1;
    begin_pass(r);
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    /* One GL state for the gradient, the floor and its grid (fog, depth
    ** test without writes, no culling, no lighting, polygon offset), so they
    ** share llvmpipe's vertex, fragment and setup variants: each distinct
    ** state is a shader compiled (or loaded from Mesa's cache) at first use,
    ** most of a short render's first frame.  The same pixels as drawing the
    ** gradient without fog or depth test. */
    const double ext = 2.0;
    GLfloat fogc[4] = { 60 / 255.f, 65 / 255.f, 75 / 255.f, 1 };
    glFogfv(GL_FOG_COLOR, fogc);
    glFogf(GL_FOG_START, (GLfloat)(r->eye_dist[camera] * 0.9));
    glFogf(GL_FOG_END, (GLfloat)(r->eye_dist[camera] + ext));
    glEnable(GL_FOG);
    glDepthMask(GL_FALSE);
    glDisable(GL_LIGHTING);
    glDisable(GL_CULL_FACE);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1, 1);
    draw_background();
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(r->proj);
    glMatrixMode(GL_MODELVIEW);
    draw_floor(r, camera);
    glDisable(GL_POLYGON_OFFSET_FILL);
    glEnable(GL_CULL_FACE);
    glDisable(GL_FOG);
    glDepthMask(GL_TRUE);
    end_pass(r);
    memcpy(img, r->buf, n);
    for (size_t i = 3; i < n; i += 4) img[i] = 255;
    r->bg[camera] = img;
    return 0;
}

/* buf = buf (premultiplied colour and coverage) over bg.  Most pixels are
** empty or opaque: those take the short paths (measured 4x faster than a
** branch-free loop that divides every pixel). */
static void composite(unsigned char *restrict buf, const unsigned char *restrict bg, size_t npx)
{
    uint32_t *p = (uint32_t *)buf;
    const uint32_t *q = (const uint32_t *)bg;
    for (size_t i = 0; i < npx; i++) {
        unsigned a = buf[4 * i + 3];
        if (a == 255) continue;
        if (a == 0) { p[i] = q[i]; continue; }
        unsigned k = 255 - a;
        for (int c = 0; c < 3; c++) {
            unsigned v = buf[4 * i + c] + (bg[4 * i + c] * k + 127) / 255;
            buf[4 * i + c] = (unsigned char)(v > 255 ? 255 : v);
        }
        buf[4 * i + 3] = 255;
    }
}

int kx_render_draw(kx_render *r, const kx_pose *pose, int camera,
                   const kx_hud_info *hud, char *err, size_t errsz)
{
    if (camera < 0 || camera >= KX_NCAM) camera = KX_CAM_SIDE;
    if (make_current(r) != 0) {
        snprintf(err, errsz, "render: OSMesaMakeCurrent failed");
        return -1;
    }
    if (!r->bg[camera] && render_background(r, camera) != 0) {
        snprintf(err, errsz, "render: out of memory");
        return -1;
    }
    const double *view = r->view[camera];
    double view_hip[16];
    if (r->hip != 0.0) {
        /* the thigh (and everything strapped to it) swings about the hip
        ** pivot, the thigh frame's origin; the floor and camera stay */
        double rz[16];
        frame_matrix(0.0, 0.0, r->hip, rz);
        mat_mul(view, rz, view_hip);
        view = view_hip;
    }
    begin_pass(r);
    glClearColor(0, 0, 0, 0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(r->proj);
    glMatrixMode(GL_MODELVIEW);
    /* lights fixed to the camera: key from the upper left, fill from the right */
    glLoadIdentity();
    GLfloat l0[4] = { -0.45f, 0.55f, 0.70f, 0 }, l1[4] = { 0.7f, -0.1f, 0.5f, 0 };
    glLightfv(GL_LIGHT0, GL_POSITION, l0);
    glLightfv(GL_LIGHT1, GL_POSITION, l1);

    glEnable(GL_LIGHTING);
    for (int b = 0; b < KX_NBODY; b++) {
        kx_frame_state f;
        kx_kin_frame(r->m, pose, b, &f);
        load_model_view(view, f.p[0], f.p[1], f.ang);
        glColor4ub(body_rgb[b][0], body_rgb[b][1], body_rgb[b][2], 255);
        draw_mesh(&r->body[b]);
    }
    if (r->leg) {
        kx_frame_state f;
        kx_kin_frame(r->m, pose, 7, &f);
        glEnable(GL_BLEND);
        glDepthMask(GL_FALSE);
        glColor4ub(leg_rgb[0], leg_rgb[1], leg_rgb[2], (GLubyte)(LEG_ALPHA * 255));
        load_model_view(view, f.p[0], f.p[1], f.ang);
        draw_mesh(&r->legm[LEG_FOOT]);
        draw_mesh(&r->legm[LEG_ANKLE]);
        draw_mesh(&r->legm[LEG_SHANK]);
        glLoadMatrixd(view);
        draw_mesh(&r->legm[LEG_KNEE]);
        draw_mesh(&r->legm[LEG_THIGH]);
        glDepthMask(GL_TRUE);
        glDisable(GL_BLEND);
    }
    glDisable(GL_LIGHTING);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
    end_pass(r);
    GLenum e = glGetError();
    if (e != GL_NO_ERROR) {
        snprintf(err, errsz, "render: GL error 0x%x while drawing", (unsigned)e);
        return -1;
    }
    composite(r->buf, r->bg[camera], (size_t)r->w * r->h);
    if (hud) kx_hud_draw(r->hud, r->buf, hud);
    return 0;
}
