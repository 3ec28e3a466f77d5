# expect: 4:28: device.max_knee_velocity_deg_s: 400 deg/s loosens the model's knee velocity limit of 360 deg/s
session: x
device:
  max_knee_velocity_deg_s: 400
phases:
  - {cycles: 1, cycle_s: 2}
