/*
** kx_drive — motor, gearhead, screw, slide friction, thermal model and I^2 t
** rule (the equations are in the header).
*/
#include "kx_drive.h"
#include "kx_base.h"

#include <math.h>
#include <string.h>


double kx_drive_gain(const kx_drive_param *d)
{
    return 2.0 * KX_PI * d->ratio / d->lead;
}

double kx_drive_rotor_mass(const kx_drive_param *d)
{
    if (d->ideal) return 0.0;
    double g = kx_drive_gain(d);
    return d->rotor_j * g * g;
}

double kx_drive_eta(const kx_drive_param *d) { return d->eta_gear * d->eta_screw; }
double kx_drive_eta_back(const kx_drive_param *d) { return d->eta_gear * d->eta_screw_back; }
int kx_drive_self_locking(const kx_drive_param *d) { return !d->ideal && d->eta_screw_back <= 0.0; }

double kx_drive_resistance(const kx_drive_param *d, double t_c)
{
    return d->r25 * (1.0 + KX_DRIVE_ALPHA_CU * (t_c - 25.0));
}

double kx_drive_friction(const kx_drive_param *d, double v)
{
    if (d->ideal) return 0.0;
    return d->visc * v + d->coulomb * tanh(v / KX_DRIVE_V_COULOMB);
}

/* Back-driven: the thrust opposes a motion (faster than standstill). */
static int back_driven(double thrust, double v)
{
    return thrust * v < 0.0 && fabs(v) > KX_DRIVE_V_STANDSTILL;
}

double kx_drive_current(const kx_drive_param *d, double thrust, double v)
{
    double g = kx_drive_gain(d);
    if (back_driven(thrust, v)) return thrust * kx_drive_eta_back(d) / (g * d->kt);
    return thrust / (kx_drive_eta(d) * g * d->kt);
}

double kx_drive_thrust(const kx_drive_param *d, double current, double v)
{
    double g = kx_drive_gain(d);
    double eb = kx_drive_eta_back(d);
    /* driving when the motor's torque works on the motion (I v >= 0 and the
    ** thrust has I's sign); otherwise the back-driven relation */
    double f_drive = kx_drive_eta(d) * g * d->kt * current;
    if (!back_driven(f_drive, v)) return f_drive;
    if (eb == 0.0) return 0.0;
    return g * d->kt * current / eb;
}

double kx_drive_thrust_limit(const kx_drive_param *d, const kx_drive_state *s,
                             double v, double sign)
{
    double g = kx_drive_gain(d), w = fabs(g * v);
    double r = kx_drive_resistance(d, s->t_w);
    double eb = kx_drive_eta_back(d);
    int braking = back_driven(sign, v);
    double i_v, f_i, f_v;
    if (!braking) {
        /* motoring: the back-EMF eats into the supply */
        i_v = (d->v_supply - d->kt * w) / r;
        if (i_v < 0.0) i_v = 0.0;
        f_i = kx_drive_eta(d) * g * d->kt * d->i_peak;
        f_v = kx_drive_eta(d) * g * d->kt * i_v;
    } else if (eb > 0.0) {
        /* generating: |R I - kt w| <= V_s */
        i_v = (d->v_supply + d->kt * w) / r;
        f_i = g * d->kt * d->i_peak / eb;
        f_v = g * d->kt * i_v / eb;
    } else if (eb == 0.0) {
        return INFINITY;   /* the screw alone holds the load */
    } else {
        /* self-locking, the load aiding the motion: the motor drives it down */
        i_v = (d->v_supply - d->kt * w) / r;
        if (i_v < 0.0) i_v = 0.0;
        f_i = g * d->kt * d->i_peak / -eb;
        f_v = g * d->kt * i_v / -eb;
    }
    return f_i < f_v ? f_i : f_v;
}

double kx_drive_i2t_limit(const kx_drive_param *d)
{
    return (d->i_peak * d->i_peak - d->i_cont * d->i_cont) * d->t_peak;
}

void kx_drive_init(const kx_drive_param *d, kx_drive_state *s)
{
    memset(s, 0, sizeof *s);
    s->t_w = s->t_h = d->t_amb;
}

void kx_drive_step(const kx_drive_param *d, kx_drive_state *s, double thrust,
                   double v, double dt, kx_drive_out *o)
{
    double g = kx_drive_gain(d), w = g * v;
    double i = kx_drive_current(d, thrust, v);
    double r = kx_drive_resistance(d, s->t_w);
    o->thrust = thrust;
    o->current = i;
    o->resistance = r;
    o->voltage = r * i + d->kt * w;
    o->p_el = o->voltage * i;
    o->p_cu = i * i * r;
    o->p_gs = d->kt * i * w - thrust * v;
    /* thermal, explicit Euler */
    double q_wh = (s->t_w - s->t_h) / d->r_wh;
    double q_ha = (s->t_h - d->t_amb) / d->r_ha;
    s->t_w += dt * (o->p_cu - q_wh) / d->c_w;
    s->t_h += dt * (q_wh - q_ha) / d->c_h;
    s->i2t += (i * i - d->i_cont * d->i_cont) * dt;
    if (s->i2t < 0.0) s->i2t = 0.0;
}

double kx_drive_steady_winding(const kx_drive_param *d, double current)
{
    double a = KX_DRIVE_ALPHA_CU, rt = d->r_wh + d->r_ha;
    double k = current * current * d->r25 * rt;
    double den = 1.0 - k * a;
    if (den <= 0.0) return INFINITY;
    return (d->t_amb + k * (1.0 - 25.0 * a)) / den;
}
