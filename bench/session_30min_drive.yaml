# session_30min.yaml on the sized drive ec22_ball (issue 13, its speed target):
# 30 minutes with the limb load, at the
# default settings.  5 min warm-up, 20 min training, 5 min cool-down.
session: bench 30 min drive
patient: {height_m: 1.70, mass_kg: 72, limb_load: true}
device: {drive: ec22_ball}
phases:
  - {name: warm-up, duration_s: 300, speed_kmh: 1.0, knee_deg: [0, 40], ramp_s: 5}
  - {name: training, duration_s: 1200, speed_kmh: 1.5, knee_deg: [0, 55], ramp_s: 10}
  - {name: cool-down, duration_s: 300, speed_kmh: 1.0, knee_deg: [0, 40], ramp_s: 10}
