# A 45-minute session at the default 200 Hz log rate (540,000 samples,
# ~2,000 cycles): the size and speed target of `kneexo report` (issue 15),
# measured by bench/bench_report.sh.
session: bench 45 min
patient: {height_m: 1.70, mass_kg: 72, limb_load: true}
phases:
  - {name: warm-up, duration_s: 600, speed_kmh: 1.0, knee_deg: [0, 40], ramp_s: 5}
  - {name: training, duration_s: 1500, speed_kmh: 1.5, knee_deg: [0, 55], ramp_s: 10, rest_s: 30}
  - {name: cool-down, duration_s: 570, speed_kmh: 1.0, knee_deg: [0, 40], ramp_s: 10}
