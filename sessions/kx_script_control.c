/*
** kx_script_control — `control:` values and the interaction schedule (see
** kx_script_control.h).
*/
#include "kx_script_control.h"
#include "kx_script.h"
#include "kx_yaml.h"
#include "kx_keys.h"
#include "kx_bounds.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const mode_names[] = { "position", "free", "impedance", "transparent" };

const char *kx_ctl_mode_name(int mode)
{
    return mode >= 0 && mode < 4 ? mode_names[mode] : "?";
}

void kx_ctl_default(kx_ctl *c)
{
    c->mode = KX_MODE_POSITION;
    c->guidance = kx_keys_find("impedance", "guidance")->def;
    c->stiffness = kx_keys_find("impedance", "stiffness_Nm_rad")->def;
    c->damping = kx_keys_find("impedance", "damping_Nm_s_rad")->def;
}

int kx_ctl_parse(const kx_yaml_node *node, const kx_ctl *prev, kx_ctl *out,
                 char *err, size_t errsz)
{
    kx_ctl c = *prev;
    if (node->kind == KX_YAML_SCALAR) {
        char m[32];
        if (kx_yaml_string(node, NULL, sizeof m - 1, m, sizeof m, err, errsz)) return -1;
        int k;
        for (k = 0; k < 4 && strcmp(m, mode_names[k]); k++)
            ;
        if (k == 4)
            return kx_yaml_error(node, err, errsz, "'%s': expected position, free, "
                                 "transparent, impedance or {impedance: {guidance, "
                                 "stiffness_Nm_rad, damping_Nm_s_rad}}", m);
        c.mode = k;
        if (k == KX_MODE_IMPEDANCE && prev->mode != KX_MODE_IMPEDANCE)
            c.guidance = kx_keys_find("impedance", "guidance")->def;
        *out = c;
        return 0;
    }
    static const char *const top[] = { "impedance", NULL };
    if (node->kind != KX_YAML_MAPPING)
        return kx_yaml_error(node, err, errsz, "expected a mode name or {impedance: {...}}");
    if (kx_yaml_map_check_keys(node, top, NULL, err, errsz)) return -1;
    const kx_yaml_node *imp = kx_yaml_map_find(node, "impedance");
    if (!imp || imp->n == 0) {
        if (imp && imp->kind == KX_YAML_MAPPING) {
            c.mode = KX_MODE_IMPEDANCE;
            if (prev->mode != KX_MODE_IMPEDANCE)
                c.guidance = kx_keys_find("impedance", "guidance")->def;
            *out = c;
            return 0;
        }
        return kx_yaml_error(imp ? imp : node, err, errsz,
                             "expected {impedance: {guidance, stiffness_Nm_rad, "
                             "damping_Nm_s_rad}}");
    }
    if (kx_yaml_expect_mapping(imp, NULL, err, errsz) ||
        kx_yaml_map_check_keys(imp, kx_keys_allowed("impedance"), NULL, err, errsz))
        return -1;
    double g0 = prev->mode == KX_MODE_IMPEDANCE ? prev->guidance
                                                : kx_keys_find("impedance", "guidance")->def;
    if (kx_keys_get_number(imp, "impedance", "guidance", 1, g0, &c.guidance, err, errsz) ||
        kx_keys_get_number(imp, "impedance", "stiffness_Nm_rad", 1, prev->stiffness,
                           &c.stiffness, err, errsz) ||
        kx_keys_get_number(imp, "impedance", "damping_Nm_s_rad", 1, prev->damping,
                           &c.damping, err, errsz))
        return -1;
    c.mode = KX_MODE_IMPEDANCE;
    *out = c;
    return 0;
}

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
        int down = ph->rest_s > 0 || (i == sc->nphases - 1 && !sc->steady);
        s->ctl[i] = ph->ctl;
        s->t0[i] = t;
        s->tau[i] = fmin(ph->ramp_s, down ? 0.5 * ph->duration : ph->duration);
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
