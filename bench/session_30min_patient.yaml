# The benchmark session of issue 4 with every patient option of issue 12 on:
# passive knee, spasticity (with its delay), voluntary effort changing per
# phase, resistance, and the thigh swinging along CGM23's hip curve.
# Run: build/bench_session bench/session_30min_patient.yaml
session: bench 30 min patient
patient:
  height_m: 1.70
  mass_kg: 72
  limb_load: true
  passive: {model: riener1999, damping_Nm_s_rad: 0.1}
  spasticity: {gain_Nm_s_rad: 3, threshold_deg_s: 60, delay_s: 0.04}
  effort: 0.2
  resistance_Nm: 1
thigh: {motion: curve}
phases:
  - {name: warm-up, duration_s: 300, speed_kmh: 1.0, knee_deg: [0, 40], ramp_s: 5}
  - {name: training, duration_s: 1200, speed_kmh: 1.5, knee_deg: [0, 55], ramp_s: 10,
     patient: {effort: 0.5}}
  - {name: cool-down, duration_s: 300, speed_kmh: 1.0, knee_deg: [0, 40], ramp_s: 10,
     patient: {effort: 0.1}}
