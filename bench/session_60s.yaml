# The 60-second limb-load session of issue 11's start-up benchmark
# (build/bench_startup): a whole process, start-up and log included, at the
# default settings.
session: bench 60 s
patient: {height_m: 1.70, mass_kg: 72, limb_load: true}
phases:
  - {name: training, duration_s: 60, speed_kmh: 1.5, knee_deg: [0, 55], ramp_s: 5}
