# expect: 4:3: device: unknown key 'max_force_n': did you mean 'max_force_N'?
session: x
device:
  max_force_n: 100
phases:
  - {cycles: 1, cycle_s: 2}
