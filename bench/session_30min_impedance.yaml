# The benchmark session of issue 4 in impedance control (issue 13): 30
# minutes with the limb load, guidance 1 (K = 1000 N m/rad, D = 2
# N m s/rad), the forward reference integrated beside Bullet.
session: bench 30 min impedance
patient: {height_m: 1.70, mass_kg: 72, limb_load: true}
control: {impedance: {guidance: 1, stiffness_Nm_rad: 1000, damping_Nm_s_rad: 2}}
phases:
  - {name: warm-up, duration_s: 300, speed_kmh: 1.0, knee_deg: [0, 40], ramp_s: 5}
  - {name: training, duration_s: 1200, speed_kmh: 1.5, knee_deg: [0, 55], ramp_s: 10}
  - {name: cool-down, duration_s: 300, speed_kmh: 1.0, knee_deg: [0, 40], ramp_s: 10}
