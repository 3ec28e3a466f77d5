/*
** kx_rundrive — the runner's drive (see the header).
*/
#include "kx_rundrive.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void kx_rundrive_init(kx_rundrive *d, const kx_model *m)
{
    memset(d, 0, sizeof *d);
    d->m = m;
    d->p = m->drive;
    d->on = !m->drive.ideal;
    d->sign = 1.0;
    d->limit_by = "max_force_N";
    if (d->on) kx_drive_init(&d->p, &d->st);
    d->sum.peak_t_w = d->st.t_w;
    d->sum.peak_t_h = d->st.t_h;
}

void kx_rundrive_before(kx_rundrive *d, kx_sim *sim, double force_max, double thrust)
{
    double v = kx_sim_slide_vel(sim);
    d->fric = kx_drive_friction(&d->p, v);
    kx_sim_set_slide_force(sim, -d->fric);
    /* Bullet's motor row has one symmetric limit; the position servo's
    ** thrust may reverse inside the step, and braking allows more force per
    ** ampere than motoring: without the sign, the smaller of the two, so
    ** the current never passes its peak.  A force mode knows the thrust it
    ** asks (thrust != 0): the limit is for that sign. */
    if (thrust != 0.0) d->sign = thrust > 0.0 ? 1.0 : -1.0;
    double lim = d->locked ? INFINITY : kx_drive_thrust_limit(&d->p, &d->st, v, d->sign);
    if (!d->locked && thrust == 0.0) {
        double other = kx_drive_thrust_limit(&d->p, &d->st, v, -d->sign);
        if (other < lim) lim = other;
    }
    d->limit = force_max;
    d->limit_by = "max_force_N";
    if (lim < d->limit) {
        d->limit = lim;
        /* which of the two drive limits: the current limit's force at rest */
        kx_drive_state cold = d->st;
        double at_rest = kx_drive_thrust_limit(&d->p, &cold, 0.0, d->sign);
        d->limit_by = (d->sign * v >= 0 && lim < at_rest * (1 - 1e-12)) ? "voltage" : "current";
    }
    kx_sim_set_force_limit(sim, d->limit > 1e-9 ? d->limit : 1e-9);
}

void kx_rundrive_after(kx_rundrive *d, const kx_sim_out *so, double t, double dt,
                       int logged)
{
    double v = so->s1_vel;
    double thrust = so->motor_force;
    if (thrust != 0.0) d->sign = thrust > 0 ? 1.0 : -1.0;
    if (d->locked) {
        /* the screw holds: no current; the thermal state cools */
        kx_drive_step(&d->p, &d->st, 0.0, v, dt, &d->out);
        d->out.thrust = thrust;
        d->out.p_gs = -thrust * v;
    } else {
        kx_drive_step(&d->p, &d->st, thrust, v, dt, &d->out);
    }
    d->v_half = so->s1_vel_half;
    if (!logged) return;
    kx_rundrive_summary *u = &d->sum;
    if (!d->have_v0) {
        /* the step's mean is (v(t-dt/2) + v(t+dt/2)) / 2 */
        d->v0_half = 2.0 * v - so->s1_vel_half;
        d->have_v0 = 1;
    }
    (void)t;
    double fric = -so->slide_force;
    u->t += dt;
    u->n++;
    u->e_el += d->out.p_el * dt;
    u->e_abs += fabs(d->out.p_el) * dt;
    if (d->out.p_el < 0) u->e_regen += d->out.p_el * dt;
    u->e_cu += d->out.p_cu * dt;
    u->e_gs += d->out.p_gs * dt;
    u->e_fric += fric * v * dt;
    u->w_link += so->actuator_force * v * dt;
    double i = fabs(d->out.current);
    u->sum_i2 += i * i;
    u->sum_f2 += thrust * thrust;
    if (i > u->peak_current) u->peak_current = i;
    if (fabs(thrust) > u->peak_thrust) u->peak_thrust = fabs(thrust);
    if (fabs(v) > u->peak_speed) u->peak_speed = fabs(v);
    if (fabs(d->out.voltage) > u->peak_voltage) u->peak_voltage = fabs(d->out.voltage);
    if (d->st.t_w > u->peak_t_w) u->peak_t_w = d->st.t_w;
    if (d->st.t_h > u->peak_t_h) u->peak_t_h = d->st.t_h;
    double fr = d->st.i2t / kx_drive_i2t_limit(&d->p);
    if (fr > u->peak_i2t_frac) u->peak_i2t_frac = fr;
}

void kx_rundrive_check(const kx_rundrive *d, char *cause, size_t causesz)
{
    cause[0] = 0;
    if (!d->on) return;
    double lim = kx_drive_i2t_limit(&d->p);
    if (d->st.i2t > lim)
        snprintf(cause, causesz, "over-current: drive %s, I^2 t %.1f A^2 s over its %.1f A^2 s "
                 "((%.1f^2 - %.1f^2) A^2 x %.1f s; current %.2f A)", d->p.name, d->st.i2t, lim,
                 d->p.i_peak, d->p.i_cont, d->p.t_peak, d->out.current);
    else if (d->st.t_w > d->p.t_w_max)
        snprintf(cause, causesz, "winding over-temperature: drive %s, winding %.1f C over its "
                 "%.1f C limit (housing %.1f C)", d->p.name, d->st.t_w, d->p.t_w_max,
                 d->st.t_h);
}

void kx_rundrive_limit_cause(const kx_rundrive *d, char *cause, size_t causesz)
{
    if (!strcmp(d->limit_by, "max_force_N"))
        snprintf(cause, causesz, "force limit: |F| reached %.1f N", d->limit);
    else
        snprintf(cause, causesz, "force limit: drive %s thrust reached its %s limit %.1f N "
                 "(winding %.1f C)", d->p.name, d->limit_by, d->limit, d->st.t_w);
}

void kx_rundrive_finish(kx_rundrive *d)
{
    kx_rundrive_summary *u = &d->sum;
    double mr = d->m->rotor_mass;
    u->rms_current = u->n ? sqrt(u->sum_i2 / (double)u->n) : 0.0;
    u->rms_thrust = u->n ? sqrt(u->sum_f2 / (double)u->n) : 0.0;
    u->dke = d->have_v0 ? 0.5 * mr * (d->v_half * d->v_half - d->v0_half * d->v0_half) : 0.0;
    u->residual = u->e_el - (u->w_link + u->e_cu + u->e_gs + u->e_fric + u->dke);
}
