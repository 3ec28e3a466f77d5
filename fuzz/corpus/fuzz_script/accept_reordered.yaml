phases:
  - rest_s: 0.5
    ramp_s: 1
    knee_deg: [0, 40]
    cycle_s: 1.6
    cycles: 2
    name: warm up
  - knee_deg: normative
    speed_kmh: 3.5
    duration_s: 3
    name: brisk
output:
  log_rate_hz: 100
steady: false
gait: schwartz2008_slow
device:
  knee_range_deg: [-2, 80]
  max_force_N: 2450
patient:
  limb_load: false
  mass_kg: 80
  height_m: 1.76
session: accept
