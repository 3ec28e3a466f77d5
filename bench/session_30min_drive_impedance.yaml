# The speed target of issue 13: the 30-minute limb-load session of issue 4
# with the drive AND impedance control on -- the sized drive ec22_ball (rotor
# in Bullet, slide friction, thermal model, I2t, its 7 columns) under the
# impedance law at guidance 1 (K = 1000 N m/rad, D = 2 N m s/rad), the
# forward reference integrated beside Bullet.
session: bench 30 min drive impedance
patient: {height_m: 1.70, mass_kg: 72, limb_load: true}
device: {drive: ec22_ball}
control: {impedance: {guidance: 1, stiffness_Nm_rad: 1000, damping_Nm_s_rad: 2}}
phases:
  - {name: warm-up, duration_s: 300, speed_kmh: 1.0, knee_deg: [0, 40], ramp_s: 5}
  - {name: training, duration_s: 1200, speed_kmh: 1.5, knee_deg: [0, 55], ramp_s: 10}
  - {name: cool-down, duration_s: 300, speed_kmh: 1.0, knee_deg: [0, 40], ramp_s: 10}
