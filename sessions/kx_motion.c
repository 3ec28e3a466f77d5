/*
** kx_motion — the session's C2 knee motion law (see kx_motion.h).
*/
#include "kx_motion.h"
#include "kx_base.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define GL_N 12                     /* Gauss-Legendre nodes: exact to degree 23 */
#define DONE_EPS 1e-9               /* s: a transition this close to its end is done */

enum { CH_NU, CH_LO, CH_HI, CH_A };

/*
** One transition of a channel: from t0 over tau to v1, blending out of
** v0 (pred < 0) or out of segment pred (the transition it interrupted).
** U0 and I only for the nu channel: u at t0 and the integral over
** [t0, t0 + tau].
*/
typedef struct seg {
    double t0, tau, v0, v1;
    int pred, depth;
    double U0, I;
} seg;

typedef struct chan {
    seg *s;                 /* n, sorted by t0 (ties: later wins) */
    int n, cap;
    double v_init;          /* value before the first segment */
} chan;

struct kx_motion {
    kx_gait_curve curve;
    double fmin, frange, g0;
    chan ch[KX_MOTION_NCHAN];
    double *ph_t;           /* nph phase start times, s */
    double *ph_cycle;       /* nph cycle times, s */
    int nph, nph_kept;      /* phases still in force (live controls drop later ones) */
    kx_motion_event *ev;
    int nev, evcap;
    double t_end;
    int steady;
    int live;               /* a control happened */
    double t_last;          /* time of the last control, s */
    double cycle_cmd;       /* last commanded cycle time (live), s */
    kx_limits lim;
    int have_range, have_vel;
    int stopped;
    double t_stop, tau_stop, th_s, th_end, jerk;
    kx_motion_sample at_stop;
    double glx[GL_N], glw[GL_N];
    unsigned long rev;      /* counts calls that may rewrite the schedule */
};

#define fail kx_fail       /* kx_base.h: the one formatter */

/* ---- the quintic smoothstep ---- */

static double sm(double x)   { return kx_smoothstep5(x); }
static double sm1(double x)  { double q = x * (1.0 - x); return 30.0 * q * q; }
static double sm2(double x)  { return x * (60.0 + x * (-180.0 + 120.0 * x)); }
static double smi(double x)  { double x2 = x * x; return x2 * x2 * (2.5 + x * (-3.0 + x)); }

/* ---- channels ---- */

static double seg_end(const seg *s) { return s->t0 + s->tau; }

/* Value, first and second time derivative of segment k at t >= its t0. */
static void seg_eval(const chan *c, int k, double t,
                     double *v, double *d, double *dd)
{
    const seg *s = &c->s[k];
    double x = (t - s->t0) / s->tau;
    if (x >= 1.0) { *v = s->v1; *d = 0.0; *dd = 0.0; return; }
    if (x < 0.0) x = 0.0;
    double B = s->v0, B1 = 0.0, B2 = 0.0;
    if (s->pred >= 0) seg_eval(c, s->pred, t, &B, &B1, &B2);
    double S = sm(x), S1 = sm1(x) / s->tau, S2 = sm2(x) / (s->tau * s->tau);
    double diff = s->v1 - B;
    *v = B + S * diff;
    *d = (1.0 - S) * B1 + S1 * diff;
    *dd = (1.0 - S) * B2 - 2.0 * S1 * B1 + S2 * diff;
}

static void chan_eval(const chan *c, int k, double t,
                      double *v, double *d, double *dd)
{
    if (k < 0) { *v = c->v_init; *d = 0.0; *dd = 0.0; return; }
    seg_eval(c, k, t, v, d, dd);
}

/* Last segment with t0 <= t (-1: none); hint is a previous answer or < -1. */
static int chan_find(const chan *c, double t, int hint)
{
    if (hint >= -1 && hint < c->n && (hint < 0 || c->s[hint].t0 <= t)) {
        int k = hint;
        for (int step = 0; step < 4; step++) {
            if (k + 1 < c->n && c->s[k + 1].t0 <= t) k++;
            else return k;
        }
    }
    int lo = 0, hi = c->n - 1, ans = -1;
    while (lo <= hi) {
        int mid = lo + (hi - lo) / 2;
        if (c->s[mid].t0 <= t) { ans = mid; lo = mid + 1; }
        else hi = mid - 1;
    }
    return ans;
}

static double seg_int(const kx_motion *m, const chan *c, int k, double a, double b);

static int cmp_double(const void *pa, const void *pb)
{
    double a = *(const double *)pa, b = *(const double *)pb;
    return (a > b) - (a < b);
}

/*
** Integral over [a, b] of S(x(t)) B(t), B = segment k's predecessor:
** piecewise polynomial between the ends of the chain, Gauss-Legendre on
** each piece.
*/
static double prod_int(const kx_motion *m, const chan *c, int k, double a, double b)
{
    const seg *s = &c->s[k];
    double bp[KX_MOTION_MAX_NEST + 4];
    int nb = 0;
    bp[nb++] = a;
    for (int p = s->pred; p >= 0 && nb < KX_MOTION_MAX_NEST + 3; p = c->s[p].pred) {
        double e = seg_end(&c->s[p]);
        if (e > a && e < b) bp[nb++] = e;
    }
    qsort(bp + 1, (size_t)(nb - 1), sizeof bp[0], cmp_double);
    bp[nb++] = b;
    double tot = 0.0;
    for (int i = 0; i + 1 < nb; i++) {
        double mid = 0.5 * (bp[i] + bp[i + 1]), half = 0.5 * (bp[i + 1] - bp[i]);
        if (half <= 0.0) continue;
        double sum = 0.0;
        for (int j = 0; j < GL_N; j++) {
            double t = mid + half * m->glx[j], B, B1, B2;
            double x = (t - s->t0) / s->tau;
            if (x < 0.0) x = 0.0;
            if (x > 1.0) x = 1.0;
            seg_eval(c, s->pred, t, &B, &B1, &B2);
            sum += m->glw[j] * sm(x) * B;
        }
        tot += sum * half;
    }
    return tot;
}

/* Integral over [a, b] of segment k's function, t0_k <= a <= b. */
static double seg_int(const kx_motion *m, const chan *c, int k, double a, double b)
{
    const seg *s = &c->s[k];
    double end = seg_end(s), tot = 0.0;
    if (b > end) {
        tot += s->v1 * (b - (a > end ? a : end));
        b = end;
    }
    if (a >= b) return tot;
    double xa = (a - s->t0) / s->tau, xb = (b - s->t0) / s->tau;
    if (xa < 0.0) xa = 0.0;
    if (xb > 1.0) xb = 1.0;
    double dS = smi(xb) - smi(xa);
    if (s->pred < 0)
        return tot + s->v0 * (b - a) + (s->v1 - s->v0) * s->tau * dS;
    return tot + seg_int(m, c, s->pred, a, b) + s->v1 * s->tau * dS
               - prod_int(m, c, k, a, b);
}

/* The integral of the channel from 0 to t, k = chan_find(c, t). */
static double chan_u(const kx_motion *m, const chan *c, int k, double t)
{
    if (k < 0) return c->v_init * t;
    const seg *s = &c->s[k];
    double end = seg_end(s);
    if (t >= end) return s->U0 + s->I + s->v1 * (t - end);
    return s->U0 + seg_int(m, c, k, s->t0, t);
}

/* The value the channel is heading to at t (after dropping later segments). */
static double chan_target(const chan *c)
{
    return c->n ? c->s[c->n - 1].v1 : c->v_init;
}

/*
** Starts a transition of channel ci at t over tau to v1, after dropping
** every segment that starts after t.  *added = 0 when the channel already
** heads to v1.  Fails on no memory or too deep a nesting.
*/
static int chan_transition(kx_motion *m, int ci, double t, double tau, double v1,
                           int *added, char *err, size_t errsz)
{
    chan *c = &m->ch[ci];
    *added = 0;
    while (c->n > 0 && c->s[c->n - 1].t0 > t) c->n--;
    if (chan_target(c) == v1) return 0;
    int k = c->n - 1;
    int ongoing = k >= 0 && t < seg_end(&c->s[k]) - DONE_EPS;
    int depth = ongoing ? c->s[k].depth + 1 : 0;
    if (depth > KX_MOTION_MAX_NEST)
        return fail(err, errsz, "at t = %.6g s: more than %d overlapping transitions "
                    "(wait for the current ramp to end)", t, KX_MOTION_MAX_NEST);
    if (c->n == c->cap) {
        int cap = c->cap ? 2 * c->cap : 16;
        seg *ns = realloc(c->s, (size_t)cap * sizeof *ns);
        if (!ns) return fail(err, errsz, "kx_motion: out of memory");
        c->s = ns;
        c->cap = cap;
    }
    seg *s = &c->s[c->n];
    s->t0 = t;
    s->tau = tau;
    s->v1 = v1;
    s->pred = ongoing ? k : -1;
    s->depth = depth;
    s->v0 = ongoing ? 0.0 : chan_target(c);
    s->U0 = 0.0;
    s->I = 0.0;
    if (ci == CH_NU) s->U0 = chan_u(m, c, k, t);
    c->n++;
    if (ci == CH_NU) c->s[c->n - 1].I = seg_int(m, c, c->n - 1, t, t + tau);
    *added = 1;
    return 0;
}

/* ---- events ---- */

static int add_event(kx_motion *m, double t, int kind, int phase,
                     char *err, size_t errsz, const char *fmt, ...)
{
    if (m->nev == m->evcap) {
        int cap = m->evcap ? 2 * m->evcap : 32;
        kx_motion_event *ne = realloc(m->ev, (size_t)cap * sizeof *ne);
        if (!ne) return fail(err, errsz, "kx_motion: out of memory");
        m->ev = ne;
        m->evcap = cap;
    }
    kx_motion_event *e = &m->ev[m->nev];
    /* rounding may put t a hair before the previous event: keep the order */
    if (m->nev && t < m->ev[m->nev - 1].t) t = m->ev[m->nev - 1].t;
    e->t = t;
    e->kind = kind;
    e->phase = phase;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(e->detail, sizeof e->detail, fmt, ap);
    va_end(ap);
    m->nev++;
    return 0;
}

const char *kx_motion_event_kind_name(int kind)
{
    switch (kind) {
    case KX_MOTION_EV_PHASE_START: return "phase_start";
    case KX_MOTION_EV_RAMP_START:  return "ramp_start";
    case KX_MOTION_EV_RAMP_END:    return "ramp_end";
    case KX_MOTION_EV_REST_START:  return "rest_start";
    case KX_MOTION_EV_CONTROL:     return "control";
    case KX_MOTION_EV_STOP:        return "stop";
    case KX_MOTION_EV_END:         return "end";
    default:                       return "unknown";
    }
}

const kx_motion_event *kx_motion_events(const kx_motion *m, int *n)
{
    if (n) *n = m->nev;
    return m->ev;
}

/* ---- build ---- */

static void gauss_legendre(double *x, double *w)
{
    for (int i = 0; i < GL_N; i++) {
        double z = cos(KX_PI * (i + 0.75) / (GL_N + 0.5)), dp = 1.0;
        for (int it = 0; it < 100; it++) {
            double p0 = 1.0, p1 = z;
            for (int j = 2; j <= GL_N; j++) {
                double p2 = ((2.0 * j - 1.0) * z * p1 - (j - 1.0) * p0) / j;
                p0 = p1;
                p1 = p2;
            }
            dp = GL_N * (z * p1 - p0) / (z * z - 1.0);
            double dz = p1 / dp;
            z -= dz;
            if (fabs(dz) < 1e-16) break;
        }
        x[i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
}

void kx_motion_free(kx_motion *m)
{
    if (!m) return;
    for (int i = 0; i < KX_MOTION_NCHAN; i++) free(m->ch[i].s);
    free(m->ph_t);
    free(m->ph_cycle);
    free(m->ev);
    free(m);
}

static int phase_fail(const kx_phase *p, int i, char *err, size_t errsz,
                      const char *what, double v)
{
    if (p->where[0])
        return fail(err, errsz, "%s: phase %d '%s': %s (got %g)", p->where, i + 1,
                    p->name, what, v);
    return fail(err, errsz, "phase %d '%s': %s (got %g)", i + 1, p->name, what, v);
}

int kx_motion_build(const kx_script *s, const kx_gait_curve *c,
                    kx_motion **out, char *err, size_t errsz)
{
    *out = NULL;
    if (!s || !c) return fail(err, errsz, "kx_motion_build: no script or curve");
    if (s->nphases < 1 || !s->phases)
        return fail(err, errsz, "kx_motion_build: the script has no phases");
    if (!(c->fmax - c->fmin > 0.0) || !isfinite(c->fmax - c->fmin))
        return fail(err, errsz, "kx_motion_build: the gait curve has no range");
    const kx_phase *P = s->phases;
    int n = s->nphases;
    for (int i = 0; i < n; i++) {
        const kx_phase *p = &P[i];
        if (!isfinite(p->cycle_s) || p->cycle_s <= 0.0)
            return phase_fail(p, i, err, errsz, "cycle_s must be a finite time > 0 s", p->cycle_s);
        if (!isfinite(p->knee_lo) || !isfinite(p->knee_hi) || !(p->knee_lo < p->knee_hi))
            return phase_fail(p, i, err, errsz, "knee range must have lo < hi (finite, rad); lo",
                              p->knee_lo);
        if (!isfinite(p->duration) || p->duration <= 0.0)
            return phase_fail(p, i, err, errsz, "walking duration must be > 0 s", p->duration);
        if (!isfinite(p->rest_s) || p->rest_s < 0.0)
            return phase_fail(p, i, err, errsz, "rest_s must be >= 0 s", p->rest_s);
        if (!isfinite(p->ramp_s) || p->ramp_s < 0.0)
            return phase_fail(p, i, err, errsz, "ramp_s must be >= 0 s", p->ramp_s);
    }

    kx_motion *m = calloc(1, sizeof *m);
    if (!m) return fail(err, errsz, "kx_motion: out of memory");
    m->curve = *c;
    m->fmin = c->fmin;
    m->frange = c->fmax - c->fmin;
    double f0;
    kx_gait_eval(c, 0.0, &f0, NULL, NULL);
    m->g0 = (f0 - m->fmin) / m->frange;
    gauss_legendre(m->glx, m->glw);
    m->steady = s->steady ? 1 : 0;
    m->lim = s->limits;
    m->have_range = s->limits.knee_max > s->limits.knee_min;
    m->have_vel = s->limits.knee_vel_max > 0.0;
    m->ph_t = malloc((size_t)n * sizeof *m->ph_t);
    m->ph_cycle = malloc((size_t)n * sizeof *m->ph_cycle);
    if (!m->ph_t || !m->ph_cycle) {
        kx_motion_free(m);
        return fail(err, errsz, "kx_motion: out of memory");
    }
    m->nph = m->nph_kept = n;
    m->ch[CH_NU].v_init = m->steady ? 1.0 / P[0].cycle_s : 0.0;
    m->ch[CH_A].v_init = m->steady ? 1.0 : 0.0;
    m->ch[CH_LO].v_init = P[0].knee_lo;
    m->ch[CH_HI].v_init = P[0].knee_hi;

    double t = 0.0;
    int added;
#define TRY(x) do { if ((x) != 0) { kx_motion_free(m); return -1; } } while (0)
    for (int i = 0; i < n; i++) {
        const kx_phase *p = &P[i];
        double d = p->duration, e = t + d;
        int from_rest = i == 0 ? !m->steady : P[i - 1].rest_s > 0.0;
        int down = p->rest_s > 0.0 || (i == n - 1 && !m->steady);
        int changes = i > 0 && (p->cycle_s != P[i - 1].cycle_s ||
                                p->knee_lo != P[i - 1].knee_lo ||
                                p->knee_hi != P[i - 1].knee_hi);
        int need_in = from_rest || changes;
        if ((need_in || down) && !(p->ramp_s > 0.0)) {
            kx_motion_free(m);
            return phase_fail(p, i, err, errsz, need_in
                ? "ramp_s must be > 0 s: the phase changes speed or range or starts from rest, "
                  "and a step would break the C2 motion"
                : "ramp_s must be > 0 s: the phase ramps down to rest", p->ramp_s);
        }
        if (p->ramp_given && need_in && down && p->ramp_s > 0.5 * d * (1 + 1e-12)) {
            kx_motion_free(m);
            return phase_fail(p, i, err, errsz,
                "ramp_s does not fit: this phase ramps up and then down to rest, both "
                "inside its walking time, so each ramp can take at most half of it "
                "(a default ramp_s is shortened to fit; a given one is not)", p->ramp_s);
        }
        double r_in = 0.0, r_out = 0.0;
        if (need_in) r_in = fmin(p->ramp_s, down ? 0.5 * d : d);
        if (down) r_out = fmin(p->ramp_s, need_in ? 0.5 * d : d);
        /* A ramp faster than the safety stop's own deceleration is a step
        ** for the device (a default ramp_s shortened to a short phase). */
        if ((need_in && r_in < KX_MOTION_STOP_MAX_S * (1 - 1e-12)) ||
            (down && r_out < KX_MOTION_STOP_MAX_S * (1 - 1e-12))) {
            kx_motion_free(m);
            return phase_fail(p, i, err, errsz, need_in && down
                ? "the walking time is too short: this phase ramps up and down, and each ramp "
                  "needs at least 0.25 s (the safety stop's deceleration); walking time"
                : "the walking time is too short for its ramp of at least 0.25 s (the safety "
                  "stop's deceleration); walking time", d);
        }
        m->ph_t[i] = t;
        m->ph_cycle[i] = p->cycle_s;
        TRY(add_event(m, t, KX_MOTION_EV_PHASE_START, i, err, errsz,
                      "%s: cycle %.4g s, knee %.2f..%.2f deg, %.4g s walking, %.4g s rest",
                      p->name, p->cycle_s, p->knee_lo / KX_DEG, p->knee_hi / KX_DEG,
                      d, p->rest_s));
        if (need_in) {
            TRY(chan_transition(m, CH_NU, t, r_in, 1.0 / p->cycle_s, &added, err, errsz));
            TRY(chan_transition(m, CH_LO, t, r_in, p->knee_lo, &added, err, errsz));
            TRY(chan_transition(m, CH_HI, t, r_in, p->knee_hi, &added, err, errsz));
            if (from_rest) TRY(chan_transition(m, CH_A, t, r_in, 1.0, &added, err, errsz));
            TRY(add_event(m, t, KX_MOTION_EV_RAMP_START, i, err, errsz,
                          from_rest ? "ramp up from rest over %.4g s"
                                    : "transition to the phase's speed and range over %.4g s",
                          r_in));
            TRY(add_event(m, t + r_in, KX_MOTION_EV_RAMP_END, i, err, errsz,
                          from_rest ? "ramp up done" : "transition done"));
        }
        if (down) {
            double td = e - r_out;
            TRY(chan_transition(m, CH_NU, td, r_out, 0.0, &added, err, errsz));
            TRY(chan_transition(m, CH_A, td, r_out, 0.0, &added, err, errsz));
            TRY(add_event(m, td, KX_MOTION_EV_RAMP_START, i, err, errsz,
                          "ramp down to rest over %.4g s", r_out));
            TRY(add_event(m, e, KX_MOTION_EV_RAMP_END, i, err, errsz, "at rest"));
        }
        if (p->rest_s > 0.0)
            TRY(add_event(m, e, KX_MOTION_EV_REST_START, i, err, errsz,
                          "standing still for %.4g s", p->rest_s));
        t = e + p->rest_s;
    }
    m->t_end = t;
    TRY(add_event(m, t, KX_MOTION_EV_END, n - 1, err, errsz,
                  m->steady ? "end of session (steady)" : "end of session"));
#undef TRY
    *out = m;
    return 0;
}

/* ---- evaluation ---- */

void kx_motion_cursor_init(kx_motion_cursor *cur)
{
    for (int i = 0; i < KX_MOTION_NCHAN; i++) cur->seg[i] = -2;
    cur->phase = -2;
}

static int phase_find(const kx_motion *m, double t, int hint)
{
    int n = m->nph_kept;
    if (hint >= 0 && hint < n && m->ph_t[hint] <= t) {
        int k = hint;
        for (int step = 0; step < 4; step++) {
            if (k + 1 < n && m->ph_t[k + 1] <= t) k++;
            else return k;
        }
    }
    int lo = 0, hi = n - 1, ans = 0;
    while (lo <= hi) {
        int mid = lo + (hi - lo) / 2;
        if (m->ph_t[mid] <= t) { ans = mid; lo = mid + 1; }
        else hi = mid - 1;
    }
    return ans;
}

static void path_eval(const kx_motion *m, kx_motion_cursor *cur, double t,
                      kx_motion_sample *o);

/* Inside a controlled stop the gait's own clock decelerates: the command
** follows the scheduled path theta_p at the warped time
**     tau_w(t) = t_stop + tau (x - x^3 + x^4 / 2),   x = (t - t_stop) / tau,
** whose rate w = 1 - 3x^2 + 2x^3 goes smoothly from 1 to 0 (w' = 0 at both
** ends), so theta = theta_p(tau_w), theta' = theta_p' w, theta'' = theta_p'' w^2
** + theta_p' w'.  The stop thus stays on the path the script set (inside its
** knee range) and ends at theta_p(t_stop + tau/2). */
static void stop_eval(const kx_motion *m, double t, kx_motion_sample *o)
{
    double x = (t - m->t_stop) / m->tau_stop, tau = m->tau_stop;
    if (x >= 1.0) {
        *o = m->at_stop;
        o->t = t;
        o->theta = m->th_end;
        o->theta_d = 0.0;
        o->theta_dd = 0.0;
        o->nu = 0.0;
        o->cycle_s = 0.0;
        o->state = KX_MOTION_HELD;
        o->ramping = 0;
        o->resting = 1;
        return;
    }
    if (x < 0.0) x = 0.0;
    double sw = tau * x * (1.0 - x * x * (1.0 - 0.5 * x));
    double wv = 1.0 - x * x * (3.0 - 2.0 * x);
    double wa = 6.0 * x * (x - 1.0) / tau;
    kx_motion_sample p;
    path_eval(m, NULL, m->t_stop + sw, &p);
    *o = p;
    o->t = t;
    o->theta_d = p.theta_d * wv;
    o->theta_dd = p.theta_dd * wv * wv + p.theta_d * wa;
    o->nu = p.nu * wv;
    o->cycle_s = o->nu > 0.0 ? 1.0 / o->nu : 0.0;
    o->phase = m->at_stop.phase;
    o->state = KX_MOTION_STOPPING;
    o->ramping = 1;
    o->resting = 0;
}

void kx_motion_eval_cursor(const kx_motion *m, kx_motion_cursor *cur,
                           double t, kx_motion_sample *o)
{
    if (m->stopped && t >= m->t_stop) { stop_eval(m, t, o); return; }
    path_eval(m, cur, t, o);
}

/* The scheduled path (phases, transitions, controls) at t, no stop. */
static void path_eval(const kx_motion *m, kx_motion_cursor *cur, double t,
                      kx_motion_sample *o)
{
    double v[KX_MOTION_NCHAN], d[KX_MOTION_NCHAN], dd[KX_MOTION_NCHAN];
    int k[KX_MOTION_NCHAN], ramping = 0;
    for (int i = 0; i < KX_MOTION_NCHAN; i++) {
        const chan *c = &m->ch[i];
        k[i] = chan_find(c, t, cur ? cur->seg[i] : -2);
        if (cur) cur->seg[i] = k[i];
        chan_eval(c, k[i], t, &v[i], &d[i], &dd[i]);
        if (k[i] >= 0 && t < seg_end(&c->s[k[i]])) ramping = 1;
    }
    double nu = v[CH_NU], nu1 = d[CH_NU];
    double lo = v[CH_LO], lo1 = d[CH_LO], lo2 = dd[CH_LO];
    double R = v[CH_HI] - lo, R1 = d[CH_HI] - lo1, R2 = dd[CH_HI] - lo2;
    double a = v[CH_A], a1 = d[CH_A], a2 = dd[CH_A];
    double u = chan_u(m, &m->ch[CH_NU], k[CH_NU], t);
    double f, f1, f2;
    kx_gait_eval(&m->curve, u, &f, &f1, &f2);
    double g = (f - m->fmin) / m->frange - m->g0;   /* g(u) - g0 */
    double g1 = f1 / m->frange, g2 = f2 / m->frange;
    double w = m->g0 + a * g;
    double w1 = a1 * g + a * g1 * nu;
    double w2 = a2 * g + 2.0 * a1 * g1 * nu + a * (g2 * nu * nu + g1 * nu1);
    o->t = t;
    o->theta = lo + R * w;
    o->theta_d = lo1 + R1 * w + R * w1;
    o->theta_dd = lo2 + R2 * w + 2.0 * R1 * w1 + R * w2;
    int ph = phase_find(m, t, cur ? cur->phase : -2);
    if (cur) cur->phase = ph;
    o->phase = ph;
    o->u = u;
    o->nu = nu;
    o->cycle_s = nu > 0.0 ? 1.0 / nu : 0.0;
    o->lo = lo;
    o->hi = v[CH_HI];
    o->a = a;
    o->a_d = a1;
    o->a_dd = a2;
    o->nu_d = nu1;
    o->ramping = ramping;
    o->state = ramping ? KX_MOTION_RAMPING
                       : (a < 0.5 ? KX_MOTION_RESTING : KX_MOTION_WALKING);
    o->resting = o->state == KX_MOTION_RESTING;
}

void kx_motion_eval(const kx_motion *m, double t, kx_motion_sample *out)
{
    kx_motion_eval_cursor(m, NULL, t, out);
}

double kx_motion_end_time(const kx_motion *m) { return m->t_end; }
double kx_motion_last_control(const kx_motion *m) { return m->t_last; }
unsigned long kx_motion_revision(const kx_motion *m) { return m->rev; }

int kx_motion_nsegments(const kx_motion *m)
{
    int n = 0;
    for (int i = 0; i < KX_MOTION_NCHAN; i++) n += m->ch[i].n;
    return n;
}

int kx_motion_stop_info(const kx_motion *m, double *theta_end, double *jerk_max)
{
    if (!m->stopped) {
        if (theta_end) *theta_end = 0.0;
        if (jerk_max) *jerk_max = 0.0;
        return 0;
    }
    if (theta_end) *theta_end = m->th_end;
    if (jerk_max) *jerk_max = m->jerk;
    return 1;
}

/* ---- peak rates ---- */

int kx_motion_peak(const kx_motion *m, double t0, double t1, double dt,
                   double *vel_max, double *acc_max, double *t_vel,
                   char *err, size_t errsz)
{
    if (!isfinite(t0) || !isfinite(t1) || t1 < t0)
        return fail(err, errsz, "kx_motion_peak: bad interval [%g, %g] s", t0, t1);
    if (!(dt > 0.0) || !isfinite(dt)) dt = 1e-3;
    int nb = 2;
    for (int i = 0; i < KX_MOTION_NCHAN; i++) nb += 2 * m->ch[i].n;
    nb += 2;
    double *bp = malloc((size_t)nb * sizeof *bp);
    if (!bp) return fail(err, errsz, "kx_motion_peak: out of memory");
    int k = 0;
    bp[k++] = t0;
    bp[k++] = t1;
    for (int i = 0; i < KX_MOTION_NCHAN; i++)
        for (int j = 0; j < m->ch[i].n; j++) {
            double a = m->ch[i].s[j].t0, b = seg_end(&m->ch[i].s[j]);
            if (a > t0 && a < t1) bp[k++] = a;
            if (b > t0 && b < t1) bp[k++] = b;
        }
    if (m->stopped) {
        double a = m->t_stop, b = m->t_stop + m->tau_stop;
        if (a > t0 && a < t1) bp[k++] = a;
        if (b > t0 && b < t1) bp[k++] = b;
    }
    qsort(bp, (size_t)k, sizeof *bp, cmp_double);
    double vm = 0.0, am = 0.0, tv = t0;
    kx_motion_cursor cur;
    kx_motion_cursor_init(&cur);
    kx_motion_sample o;
    for (int i = 0; i < k; i++) {
        double p = bp[i], q = i + 1 < k ? bp[i + 1] : p;
        if (i + 1 < k && q <= p) continue;
        kx_motion_eval_cursor(m, &cur, 0.5 * (p + q), &o);
        int dense = o.ramping;
        if (!dense && o.state == KX_MOTION_WALKING && o.nu > 0.0) {
            double vb, ab;
            kx_gait_rate_bounds(&m->curve, 1.0 / o.nu, 0.0, o.a * (o.hi - o.lo), &vb, &ab);
            if (vb > vm) { vm = vb; tv = p; }
            if (ab > am) am = ab;
            continue;
        }
        int ns = dense ? (int)ceil((q - p) / dt) : 1;
        if (ns < 1) ns = 1;
        for (int j = 0; j <= ns; j++) {
            double t = j == ns ? q : p + (q - p) * j / ns;
            kx_motion_eval_cursor(m, &cur, t, &o);
            if (fabs(o.theta_d) > vm) { vm = fabs(o.theta_d); tv = t; }
            if (fabs(o.theta_dd) > am) am = fabs(o.theta_dd);
        }
    }
    free(bp);
    if (vel_max) *vel_max = vm;
    if (acc_max) *acc_max = am;
    if (t_vel) *t_vel = tv;
    return 0;
}

/* ---- live control ---- */

static kx_motion *clone(const kx_motion *m)
{
    kx_motion *n = malloc(sizeof *n);
    if (!n) return NULL;
    *n = *m;
    for (int i = 0; i < KX_MOTION_NCHAN; i++) n->ch[i].s = NULL;
    n->ph_t = n->ph_cycle = NULL;
    n->ev = NULL;
    for (int i = 0; i < KX_MOTION_NCHAN; i++) {
        size_t sz = (size_t)(m->ch[i].cap ? m->ch[i].cap : 1) * sizeof(seg);
        n->ch[i].s = malloc(sz);
        if (!n->ch[i].s) { kx_motion_free(n); return NULL; }
        if (m->ch[i].n) memcpy(n->ch[i].s, m->ch[i].s, (size_t)m->ch[i].n * sizeof(seg));
        n->ch[i].cap = m->ch[i].cap ? m->ch[i].cap : 1;
    }
    size_t ps = (size_t)(m->nph ? m->nph : 1) * sizeof(double);
    n->ph_t = malloc(ps);
    n->ph_cycle = malloc(ps);
    size_t es = (size_t)(m->evcap ? m->evcap : 1) * sizeof(kx_motion_event);
    n->ev = malloc(es);
    n->evcap = m->evcap ? m->evcap : 1;
    if (!n->ph_t || !n->ph_cycle || !n->ev) { kx_motion_free(n); return NULL; }
    memcpy(n->ph_t, m->ph_t, (size_t)m->nph * sizeof(double));
    memcpy(n->ph_cycle, m->ph_cycle, (size_t)m->nph * sizeof(double));
    if (m->nev) memcpy(n->ev, m->ev, (size_t)m->nev * sizeof(kx_motion_event));
    return n;
}

/* Moves n's contents into m and frees n's shell. */
static void adopt(kx_motion *m, kx_motion *n)
{
    for (int i = 0; i < KX_MOTION_NCHAN; i++) free(m->ch[i].s);
    free(m->ph_t);
    free(m->ph_cycle);
    free(m->ev);
    *m = *n;
    free(n);
}

/*
** Common checks and preparation of a control at t: a copy of m with the
** later script schedule dropped (phases, events, end).  NULL on refusal.
*/
static kx_motion *control_begin(const kx_motion *m, const char *what, double t,
                                double ramp_s, char *err, size_t errsz)
{
    if (m->stopped) {
        fail(err, errsz, "%s at t = %.6g s: refused, the motion was stopped at %.6g s",
             what, t, m->t_stop);
        return NULL;
    }
    if (!isfinite(t) || t < 0.0 || t < m->t_last) {
        fail(err, errsz, "%s at t = %.6g s: refused, the time must be finite, >= 0 and "
             "not before the last control (%.6g s)", what, t, m->t_last);
        return NULL;
    }
    if (!isfinite(ramp_s) || ramp_s < KX_MOTION_MIN_RAMP_S) {
        fail(err, errsz, "%s at t = %.6g s: refused, the ramp must be at least %g s (got %g)",
             what, t, KX_MOTION_MIN_RAMP_S, ramp_s);
        return NULL;
    }
    kx_motion *n = clone(m);
    if (!n) { fail(err, errsz, "%s: out of memory", what); return NULL; }
    int ph = phase_find(n, t, -2);
    if (!n->live) {
        n->cycle_cmd = n->ph_cycle[ph];
        n->live = 1;
    }
    n->nph_kept = ph + 1;
    for (int i = 0; i < KX_MOTION_NCHAN; i++) {
        chan *c = &n->ch[i];
        while (c->n > 0 && c->s[c->n - 1].t0 > t) c->n--;
    }
    while (n->nev > 0 && n->ev[n->nev - 1].t > t + DONE_EPS) n->nev--;
    n->t_end = INFINITY;
    n->t_last = t;
    return n;
}

static int heading_to_rest(const kx_motion *m)
{
    return chan_target(&m->ch[CH_A]) < 0.5;
}

int kx_motion_change(kx_motion *m, double t, double cycle_s, double lo,
                     double hi, double ramp_s, char *err, size_t errsz)
{
    m->rev++;
    if (!isfinite(cycle_s) || cycle_s <= 0.0)
        return fail(err, errsz, "change at t = %.6g s: refused, cycle_s must be > 0 s (got %g)",
                    t, cycle_s);
    if (!isfinite(lo) || !isfinite(hi) || !(lo < hi))
        return fail(err, errsz, "change at t = %.6g s: refused, the knee range needs lo < hi "
                    "(got %.3f..%.3f deg)", t, lo / KX_DEG, hi / KX_DEG);
    if (m->have_range && (lo < m->lim.knee_min || hi > m->lim.knee_max))
        return fail(err, errsz, "change at t = %.6g s: refused, knee range %.2f..%.2f deg is "
                    "outside the device range %.2f..%.2f deg", t, lo / KX_DEG, hi / KX_DEG,
                    m->lim.knee_min / KX_DEG, m->lim.knee_max / KX_DEG);
    kx_motion *n = control_begin(m, "change", t, ramp_s, err, errsz);
    if (!n) return -1;
    int ph = n->nph_kept - 1, any = 0, added;
    if (!heading_to_rest(n)) {
        if (chan_transition(n, CH_NU, t, ramp_s, 1.0 / cycle_s, &added, err, errsz)) goto bad;
        any |= added;
    }
    if (chan_transition(n, CH_LO, t, ramp_s, lo, &added, err, errsz)) goto bad;
    any |= added;
    if (chan_transition(n, CH_HI, t, ramp_s, hi, &added, err, errsz)) goto bad;
    any |= added;
    n->cycle_cmd = cycle_s;
    if (add_event(n, t, KX_MOTION_EV_CONTROL, ph, err, errsz,
                  "change: cycle %.4g s, knee %.2f..%.2f deg, ramp %.4g s%s", cycle_s,
                  lo / KX_DEG, hi / KX_DEG, ramp_s,
                  heading_to_rest(n) ? " (at rest: cycle kept for resume)" : ""))
        goto bad;
    if (any) {
        if (add_event(n, t, KX_MOTION_EV_RAMP_START, ph, err, errsz,
                      "transition over %.4g s", ramp_s)) goto bad;
        if (add_event(n, t + ramp_s, KX_MOTION_EV_RAMP_END, ph, err, errsz,
                      "transition done")) goto bad;
    }
    if (m->have_vel) {
        double vm, tv;
        if (kx_motion_peak(n, t, t + ramp_s + cycle_s, 1e-3, &vm, NULL, &tv, err, errsz))
            goto bad;
        if (vm > m->lim.knee_vel_max) {
            fail(err, errsz, "change at t = %.6g s: refused, the knee velocity would reach "
                 "%.1f deg/s (at %.3f s), above the limit %.1f deg/s", t, vm / KX_DEG, tv,
                 m->lim.knee_vel_max / KX_DEG);
            goto bad;
        }
    }
    adopt(m, n);
    return 0;
bad:
    kx_motion_free(n);
    return -1;
}

/* a and nu to 0 over ramp_s from t; with `finish`, the session ends. */
static int to_rest(kx_motion *m, double t, double ramp_s, int finish,
                   char *err, size_t errsz)
{
    const char *what = finish ? "finish" : "pause";
    kx_motion *n = control_begin(m, what, t, ramp_s, err, errsz);
    if (!n) return -1;
    int ph = n->nph_kept - 1, a1, a2;
    if (!finish && heading_to_rest(n)) {
        kx_motion_free(n);
        return fail(err, errsz, "pause at t = %.6g s: refused, already at rest or ramping "
                    "down to it", t);
    }
    if (chan_transition(n, CH_NU, t, ramp_s, 0.0, &a1, err, errsz)) goto bad;
    if (chan_transition(n, CH_A, t, ramp_s, 0.0, &a2, err, errsz)) goto bad;
    if (add_event(n, t, KX_MOTION_EV_CONTROL, ph, err, errsz, "%s: ramp down to rest over %.4g s",
                  what, ramp_s)) goto bad;
    double t_rest = t;
    static const int rest_ch[2] = { CH_NU, CH_A };
    for (int i = 0; i < 2; i++) {
        const chan *c = &n->ch[rest_ch[i]];
        if (c->n && seg_end(&c->s[c->n - 1]) > t_rest) t_rest = seg_end(&c->s[c->n - 1]);
    }
    if (a1 || a2) {
        if (add_event(n, t, KX_MOTION_EV_RAMP_START, ph, err, errsz,
                      "ramp down to rest over %.4g s", ramp_s)) goto bad;
        if (add_event(n, t + ramp_s, KX_MOTION_EV_RAMP_END, ph, err, errsz, "at rest")) goto bad;
    }
    if (finish) {
        n->t_end = t_rest;
        if (add_event(n, t_rest, KX_MOTION_EV_END, ph, err, errsz, "end of session"))
            goto bad;
    } else if (add_event(n, t_rest, KX_MOTION_EV_REST_START, ph, err, errsz, "paused")) {
        goto bad;
    }
    adopt(m, n);
    return 0;
bad:
    kx_motion_free(n);
    return -1;
}

int kx_motion_pause(kx_motion *m, double t, double ramp_s, char *err, size_t errsz)
{
    m->rev++;
    return to_rest(m, t, ramp_s, 0, err, errsz);
}

int kx_motion_finish(kx_motion *m, double t, double ramp_s, char *err, size_t errsz)
{
    m->rev++;
    return to_rest(m, t, ramp_s, 1, err, errsz);
}

int kx_motion_resume(kx_motion *m, double t, double ramp_s, char *err, size_t errsz)
{
    m->rev++;
    kx_motion *n = control_begin(m, "resume", t, ramp_s, err, errsz);
    if (!n) return -1;
    int ph = n->nph_kept - 1, added;
    if (!heading_to_rest(n)) {
        kx_motion_free(n);
        return fail(err, errsz, "resume at t = %.6g s: refused, not paused", t);
    }
    if (chan_transition(n, CH_A, t, ramp_s, 1.0, &added, err, errsz)) goto bad;
    if (chan_transition(n, CH_NU, t, ramp_s, 1.0 / n->cycle_cmd, &added, err, errsz)) goto bad;
    if (add_event(n, t, KX_MOTION_EV_CONTROL, ph, err, errsz,
                  "resume: cycle %.4g s over %.4g s", n->cycle_cmd, ramp_s)) goto bad;
    if (add_event(n, t, KX_MOTION_EV_RAMP_START, ph, err, errsz,
                  "ramp up from rest over %.4g s", ramp_s)) goto bad;
    if (add_event(n, t + ramp_s, KX_MOTION_EV_RAMP_END, ph, err, errsz, "ramp up done"))
        goto bad;
    adopt(m, n);
    return 0;
bad:
    kx_motion_free(n);
    return -1;
}

int kx_motion_stop(kx_motion *m, double t_stop, double tau, char *err, size_t errsz)
{
    m->rev++;
    if (m->stopped)
        return fail(err, errsz, "stop at t = %.6g s: refused, already stopped at %.6g s",
                    t_stop, m->t_stop);
    if (!isfinite(t_stop) || t_stop < m->t_last)
        return fail(err, errsz, "stop at t = %.6g s: refused, the time must be finite and "
                    "not before the last control (%.6g s)", t_stop, m->t_last);
    if (!isfinite(tau) || !(tau > 0.0) || tau > KX_MOTION_STOP_MAX_S)
        return fail(err, errsz, "stop at t = %.6g s: refused, the stop time must be in "
                    "(0, %g] s (got %g)", t_stop, KX_MOTION_STOP_MAX_S, tau);
    int ph;
    kx_motion_sample o;
    kx_motion_eval(m, t_stop, &o);
    ph = o.phase;
    kx_motion_sample pe;
    path_eval(m, NULL, t_stop + 0.5 * tau, &pe);   /* where the warped clock ends */
    double D = pe.theta - o.theta;
    /* the event list may need to grow: do that before changing anything */
    while (m->nev > 0 && m->ev[m->nev - 1].t > t_stop + DONE_EPS) m->nev--;
    int nev0 = m->nev;
    if (add_event(m, t_stop, KX_MOTION_EV_STOP, ph, err, errsz,
                  "controlled stop over %.4g s from %.3f deg, %.2f deg/s to %.3f deg",
                  tau, o.theta / KX_DEG, o.theta_d / KX_DEG, (o.theta + D) / KX_DEG) ||
        add_event(m, t_stop + tau, KX_MOTION_EV_END, ph, err, errsz, "held after stop")) {
        m->nev = nev0;
        return -1;
    }
    m->stopped = 1;
    m->t_stop = t_stop;
    m->tau_stop = tau;
    m->th_s = o.theta;
    m->th_end = pe.theta;
    m->at_stop = o;
    /* the largest |jerk| of the stop, from theta'' sampled densely */
    m->jerk = 0.0;
    {
        const int NJ = 4000;
        kx_motion_sample q0, q1;
        stop_eval(m, t_stop, &q0);
        for (int k = 1; k <= NJ; k++) {
            stop_eval(m, t_stop + tau * k / NJ * (1 - 1e-12), &q1);
            double j = fabs(q1.theta_dd - q0.theta_dd) / (tau / NJ);
            if (j > m->jerk) m->jerk = j;
            q0 = q1;
        }
    }
    m->t_end = t_stop + tau;
    m->t_last = t_stop;
    return 0;
}
