/*
** kx_ctl_sched — the control schedule of a session (see kx_ctl_sched.h).
*/
#include "kx_ctl_sched.h"
#include "kx_base.h"
#include "kx_script.h"
#include "kx_bounds.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int kx_ctl_sched_init(kx_ctl_sched *s, const kx_script *sc)
{
    memset(s, 0, sizeof *s);
    int n = sc->nphases > 0 ? sc->nphases : 1;
    s->t0 = calloc((size_t)n, sizeof *s->t0);
    s->tau = calloc((size_t)n, sizeof *s->tau);
    s->ctl = calloc((size_t)n, sizeof *s->ctl);
    if (!s->t0 || !s->tau || !s->ctl) {
        kx_ctl_sched_free(s);
        return -1;
    }
    s->n = sc->nphases;
    double t = 0.0;
    for (int i = 0; i < sc->nphases; i++) {
        const kx_phase *ph = &sc->phases[i];
        s->ctl[i] = ph->ctl;
        s->t0[i] = t;
        s->tau[i] = kx_phase_ramp_in(ph, i == sc->nphases - 1, sc->steady);
        t += ph->duration + ph->rest_s;
    }
    s->live_phase = -1;
    return 0;
}

void kx_ctl_sched_free(kx_ctl_sched *s)
{
    free(s->t0);
    free(s->tau);
    free(s->ctl);
    memset(s, 0, sizeof *s);
}

static double smooth(double x)
{
    if (x <= 0) return 0;
    if (x >= 1) return 1;
    return x * x * x * (10 - 15 * x + 6 * x * x);
}

/* Gains of a mode held (position: guidance 1 at `at`'s stiffness). */
static void gains_of(const kx_ctl *c, const kx_ctl *at, kx_ctl_now *o)
{
    switch (c->mode) {
    case KX_MODE_POSITION:
        o->guidance = 1; o->K = at->stiffness; o->D = at->damping; o->comp = 1;
        break;
    case KX_MODE_FREE:
        o->guidance = 0; o->K = 0; o->D = 0; o->comp = 0;
        break;
    case KX_MODE_TRANSPARENT:
        o->guidance = 0; o->K = 0; o->D = 0; o->comp = 1;
        break;
    default:
        o->guidance = c->guidance; o->K = c->guidance * c->stiffness;
        o->D = c->guidance * c->damping; o->comp = 1;
    }
}

static int phase_at(const kx_ctl_sched *s, double t)
{
    int i = 0;
    while (i + 1 < s->n && t >= s->t0[i + 1] - 1e-12) i++;
    return i;
}

void kx_ctl_sched_eval(const kx_ctl_sched *s, double t, kx_ctl_now *o)
{
    memset(o, 0, sizeof *o);
    if (s->n <= 0 || !s->ctl) return;
    int i = phase_at(s, t);
    const kx_ctl *c = &s->ctl[i];
    o->phase = i;
    o->mode = c->mode;
    o->force = c->mode != KX_MODE_POSITION;
    if (!o->force) return;
    gains_of(c, c, o);
    double u = t - s->t0[i];
    if (i > 0 && s->tau[i] > 0 && u < s->tau[i]) {
        kx_ctl_now a;
        gains_of(&s->ctl[i - 1], c, &a);
        if (s->live && s->live_phase == i - 1) {
            /* a live guidance in the phase before: the ramp starts from it */
            const kx_ctl *p = &s->ctl[i - 1];
            a.guidance = s->g_live;
            a.K = s->g_live * p->stiffness;
            a.D = s->g_live * p->damping;
            a.comp = 1;
        }
        double w = smooth(u / s->tau[i]);
        o->guidance = a.guidance + w * (o->guidance - a.guidance);
        o->K = a.K + w * (o->K - a.K);
        o->D = a.D + w * (o->D - a.D);
        o->comp = a.comp + w * (o->comp - a.comp);
        if (s->ctl[i - 1].mode == KX_MODE_POSITION) o->ff = 1.0 - w;
    }
    if (s->live && s->live_phase == i && t >= s->t_live) {
        double w = smooth((t - s->t_live) / KX_CTL_GUIDANCE_RAMP_S);
        double g = s->g_from + w * (s->g_live - s->g_from);
        o->guidance = g;
        o->K = g * c->stiffness;
        o->D = g * c->damping;
        o->comp = 1;
    }
}

int kx_ctl_sched_guidance_ok(const kx_ctl_sched *s, double t, char *err, size_t errsz)
{
    if (s->n <= 0 || !s->ctl) {
        snprintf(err, errsz, "guidance: no phases");
        return -1;
    }
    int i = phase_at(s, t);
    int m = s->ctl[i].mode;
    if (m != KX_MODE_IMPEDANCE && m != KX_MODE_TRANSPARENT) {
        snprintf(err, errsz, "guidance: the phase '%d' is in %s control (guidance needs "
                 "impedance or transparent)", i + 1, kx_ctl_mode_name(m));
        return -1;
    }
    return 0;
}

int kx_ctl_sched_guidance(kx_ctl_sched *s, double t, double g, char *err, size_t errsz)
{
    if (kx_bound_check(KX_BOUND_GUIDANCE, g, "guidance", err, errsz)) return -1;
    if (s->n <= 0 || !s->ctl) {
        snprintf(err, errsz, "guidance: no phases");
        return -1;
    }
    if (kx_ctl_sched_guidance_ok(s, t, err, errsz)) return -1;
    int i = phase_at(s, t);
    kx_ctl_now now;
    kx_ctl_sched_eval(s, t, &now);
    s->live = 1;
    s->live_phase = i;
    s->t_live = t;
    s->g_from = now.guidance;
    s->g_live = g;
    return 0;
}
