/*
** kx_drive — the actuator's drive (issue 13): a DC brushless motor through a
** gearhead and a screw onto the slide (the prismatic joint S1), with slide
** friction, a two-node thermal model and an I^2 t rule.  Pure physics, SI
** (temperatures in degrees C).
**
** Transmission.  G = 2 pi i / p (rad of motor per m of slide; i gearhead
** ratio, p screw lead in m/rev).  Motor angular speed w = G v (v the slide
** speed dS1/dt), back-EMF kt w (kt in N m/A = V s/rad).
**   driving (thrust F and v of one sign, or v = 0):  F = eta G kt I,
**       eta = eta_gear eta_screw;
**   back-driven (F v < 0, the slide drives the motor): F = G kt I / eta_b,
**       eta_b = eta_gear eta_screw_back; eta_b <= 0 is a self-locking screw
**       (the current then has the sign of the motion: the motor must drive
**       the load down).
** Gearhead + screw loss P_gs = kt I w - F v >= 0 in both cases.
**
** Electrical: the controller commands the current (an ideal current loop:
** the motor's electrical time constant L/R is ~0.1 ms, the current loop of
** a servo amplifier has a bandwidth of some kHz, so at the physics step
** (2.5 ms) the current is taken to follow its command within the step; the
** position/impedance loop runs at the physics rate).  Voltage V = R(T_w) I +
** kt w, R(T) = R25 (1 + 0.00393 (T - 25)), electrical power P_el = V I
** (negative when regenerating: the energy returns to the supply), copper
** loss P_cu = I^2 R(T_w).  Iron and bearing losses of the motor are not
** modelled.
**
** Force limit (thrust magnitude, N) at slide speed v for a thrust of a given
** sign: the smallest of the device's max_force_N, the peak-current force and
** the voltage-limited force (|V| <= supply: I <= (V_s - kt w sgn) / R(T_w)).
**
** Rotor inertia seen at the slide: m_r = J G^2 (kg).  The thrust F is the
** motor's share on the slide BEFORE friction and rotor inertia: the net force
** of the rod on the linkage is F - F_fric(v) - m_r dv/dt.
**
** Slide friction: F_fric(v) = c_v v + F_c tanh(v / KX_DRIVE_V_COULOMB)
** (viscous plus a Coulomb term regularized over 1 mm/s).
**
** Thermal (two nodes; Dephy-actuator form, see the notes in the README):
**   C_w dT_w/dt = P_cu + (T_h - T_w) / R_wh
**   C_h dT_h/dt = (T_w - T_h) / R_wh + (T_a - T_h) / R_ha
** integrated by explicit Euler at the physics step (the fastest time
** constant C_w R_wh is ~17 s against a 2.5 ms step).  Steady state at a
** constant current I: T_w = (T_a + I^2 R25 Rt (1 - 25 a)) / (1 - I^2 R25 a Rt),
** Rt = R_wh + R_ha, a = 0.00393.
**
** I^2 t rule for the peak current: the accumulator A = max(0, A + (I^2 -
** I_c^2) dt) (I_c the continuous rating) trips when A exceeds (I_p^2 - I_c^2)
** t_p (I_p the peak current, t_p the time it is allowed from a cold start);
** from A = 0 a constant I > I_c trips after (I_p^2 - I_c^2) t_p / (I^2 - I_c^2).
** Currents above I_p are never commanded (the force limit).
*/
#ifndef KX_DRIVE_H
#define KX_DRIVE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define KX_DRIVE_NAME 32
#define KX_DRIVE_ALPHA_CU 0.00393     /* copper, 1/K */
#define KX_DRIVE_V_COULOMB 1e-3       /* Coulomb friction regularization, m/s */
/* Standstill, m/s: under this slide speed the drive counts as driving (the
** motor holds the load with the driving efficiency, the larger current, and
** the motoring limits apply), so that round-off in a speed that is zero
** does not flip the branch between 1/eta and eta_back (a factor 1.39 in the
** current for ec22_small) from one step to the next. */
#define KX_DRIVE_V_STANDSTILL 1e-5

typedef struct kx_drive_param {
    char name[KX_DRIVE_NAME];
    int ideal;                   /* 1: the ideal force source (every field below unused) */
    double kt;                   /* N m/A */
    double r25;                  /* winding resistance at 25 C, ohm */
    double rotor_j;              /* kg m^2 */
    double v_supply;             /* V */
    double i_peak, i_cont;       /* A */
    double t_peak;               /* s, I^2 t: time allowed at i_peak */
    double ratio;                /* gearhead ratio i (1: none) */
    double eta_gear;             /* (0, 1] */
    double lead;                 /* screw lead, m/rev */
    double eta_screw;            /* driving, (0, 1] */
    double eta_screw_back;       /* back-driven, <= 0: self-locking */
    double visc;                 /* slide viscous friction, N s/m */
    double coulomb;              /* slide Coulomb friction, N */
    double r_wh, r_ha;           /* thermal resistances winding-housing, housing-ambient, K/W */
    double c_w, c_h;             /* thermal capacities, J/K */
    double t_amb;                /* ambient, C */
    double t_w_max;              /* winding limit, C */
} kx_drive_param;

typedef struct kx_drive_state {
    double t_w, t_h;             /* winding and housing temperatures, C */
    double i2t;                  /* I^2 t accumulator, A^2 s */
} kx_drive_state;

/* What one step does (the values at the step's start, SI). */
typedef struct kx_drive_out {
    double thrust;               /* N, the motor's share on the slide */
    double current;              /* A */
    double voltage;              /* V */
    double p_el;                 /* W, V I */
    double p_cu;                 /* W */
    double p_gs;                 /* W, gearhead + screw loss */
    double resistance;           /* ohm, R(T_w) */
} kx_drive_out;

/* G = 2 pi i / p, rad/m. */
double kx_drive_gain(const kx_drive_param *d);
/* m_r = J G^2, kg (0 for the ideal drive). */
double kx_drive_rotor_mass(const kx_drive_param *d);
/* eta_gear eta_screw and eta_gear eta_screw_back. */
double kx_drive_eta(const kx_drive_param *d);
double kx_drive_eta_back(const kx_drive_param *d);
int kx_drive_self_locking(const kx_drive_param *d);
/* R(T), ohm. */
double kx_drive_resistance(const kx_drive_param *d, double t_c);
/* The slide friction force at v (opposes v), N. */
double kx_drive_friction(const kx_drive_param *d, double v);
/* Motor current for thrust F at slide speed v, A. */
double kx_drive_current(const kx_drive_param *d, double thrust, double v);
/* Thrust from current I at slide speed v, N (the inverse of kx_drive_current). */
double kx_drive_thrust(const kx_drive_param *d, double current, double v);
/* The largest thrust magnitude for a thrust of sign `sign` (+1/-1) at v with
** the winding at the state's temperature (current and voltage limits only;
** the caller takes the min with max_force_N). */
double kx_drive_thrust_limit(const kx_drive_param *d, const kx_drive_state *s,
                             double v, double sign);
/* The I^2 t threshold (I_p^2 - I_c^2) t_p, A^2 s. */
double kx_drive_i2t_limit(const kx_drive_param *d);

void kx_drive_init(const kx_drive_param *d, kx_drive_state *s);
/* The electrical values of thrust F at v (from the state's temperature),
** then the thermal and I^2 t state advanced by dt. */
void kx_drive_step(const kx_drive_param *d, kx_drive_state *s, double thrust,
                   double v, double dt, kx_drive_out *out);
/* The steady winding temperature at a constant current (C); +inf when the
** thermal runaway makes none exist. */
double kx_drive_steady_winding(const kx_drive_param *d, double current);

#ifdef __cplusplus
}
#endif

#endif
