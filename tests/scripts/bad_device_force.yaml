# expect: 4:16: device.max_force_N: 3000 N loosens the model's force limit of 2500 N
session: x
device:
  max_force_N: 3000
phases:
  - {cycles: 1, cycle_s: 2}
