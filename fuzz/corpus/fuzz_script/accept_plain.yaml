session: accept
patient:
  height_m: 1.76
  mass_kg: 80
  limb_load: false
device:
  max_force_N: 2450
  knee_range_deg: [-2, 80]
gait: schwartz2008_slow
steady: false
output:
  log_rate_hz: 100
phases:
  - name: warm up
    cycles: 2
    cycle_s: 1.6
    knee_deg: [0, 40]
    ramp_s: 1
    rest_s: 0.5
  - name: brisk
    duration_s: 3
    speed_kmh: 3.5
    knee_deg: normative
