phases:
  - rest_s: 5
    ramp_s: 4
    knee_deg: [0, 40]
    cycle_s: 3
    cycles: 10
    name: warm
  - knee_deg: normative
    speed_kmh: 2.7
    duration_s: 60
  - cycle_s: 1.5
    cycles: 2.5
    name: last
output:
  log_rate_hz: 400
  camera: three-quarter
  size: 640x480
  fps: 25
  video: true
steady: false
gait: schwartz2008_free
device:
  max_knee_velocity_deg_s: 300
  knee_range_deg: [-2, 80]
  stroke_mm: [20, 90]
  max_force_N: 2000
patient:
  limb_load: true
  mass_kg: 90.5
  height_m: 1.80
session: full
