# Guidance fading over training (issue 13): impedance control about the
# CGM23 gait, the guidance stepped down 1 -> 0.7 -> 0.5 -> 0.3 over the
# phases (each change ramped over the phase's ramp) while the patient, with
# the limb load and the passive knee of Riener & Edrich 1999, joins in (the
# voluntary effort rises 0.3 -> 0.6 -> 0.8).  K = guidance x 300 N m/rad and
# D = guidance x 1.5 N m s/rad act on the knee's error from the command;
# the device's own gravity and inertia are compensated.  What it shows: the
# actuator's force and work fall with the guidance, the knee strays further
# from the command where the patient's effort falls short, and Bullet stays
# on the forward reference (run.json: bullet_vs_forward_reference).
session: guidance fade
patient:
  height_m: 1.70
  mass_kg: 72
  limb_load: true
  passive: {model: riener1999}
  effort: 0.3
gait: cgm23
control: {impedance: {guidance: 1, stiffness_Nm_rad: 300, damping_Nm_s_rad: 1.5}}
phases:
  - name: full guidance
    duration_s: 14
    cycle_s: 2.8
    ramp_s: 3
  - name: guidance 0.7
    duration_s: 14
    cycle_s: 2.8
    ramp_s: 3
    control: {impedance: {guidance: 0.7}}
    patient: {effort: 0.6}
  - name: guidance 0.5
    duration_s: 14
    cycle_s: 2.8
    ramp_s: 3
    control: {impedance: {guidance: 0.5}}
  - name: guidance 0.3
    duration_s: 14
    cycle_s: 2.8
    ramp_s: 3
    control: {impedance: {guidance: 0.3}}
    patient: {effort: 0.8}
