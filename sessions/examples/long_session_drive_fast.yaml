# long_session_drive.yaml compressed 20 times (issue 13): the same phases at
# 1/20 of their length on `ec22_small_fast` (ec22_small with both thermal
# capacities / 20: its temperatures move 20 times faster), so the winding
# reaches its limit in the training phase as in 45 minutes (sooner: see the
# model file's note on ec22_small_fast).  The golden of the drive.
#   kneexo run sessions/examples/long_session_drive_fast.yaml   # exit 3
session: long session drive fast
patient: {height_m: 1.70, mass_kg: 72, limb_load: true}
device: {drive: ec22_small_fast}
phases:
  - {name: warm-up, duration_s: 30, speed_kmh: 1.0, knee_deg: [0, 40], ramp_s: 5}
  - {name: training, duration_s: 75, speed_kmh: 1.5, knee_deg: [0, 55], ramp_s: 10, rest_s: 2}
  - {name: cool-down, duration_s: 28.5, speed_kmh: 1.0, knee_deg: [0, 40], ramp_s: 10}
