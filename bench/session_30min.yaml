# The benchmark session of issue 4: 30 minutes with the limb load, at the
# default settings.  5 min warm-up, 20 min training, 5 min cool-down.
session: bench 30 min
patient: {height_m: 1.70, mass_kg: 72, limb_load: true}
phases:
  - {name: warm-up, duration_s: 300, speed_kmh: 1.0, knee_deg: [0, 40], ramp_s: 5}
  - {name: training, duration_s: 1200, speed_kmh: 1.5, knee_deg: [0, 55], ramp_s: 10}
  - {name: cool-down, duration_s: 300, speed_kmh: 1.0, knee_deg: [0, 40], ramp_s: 10}
