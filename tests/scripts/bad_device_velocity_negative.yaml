# expect: 4:28: device.max_knee_velocity_deg_s: expected a velocity > 0 deg/s, got -10
session: x
device:
  max_knee_velocity_deg_s: -10
phases:
  - {cycles: 1, cycle_s: 2}
