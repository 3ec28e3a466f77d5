# expect: 4:16: device.max_force_N: expected a force > 0 N, got 0
session: x
device:
  max_force_N: 0
phases:
  - {cycles: 1, cycle_s: 2}
