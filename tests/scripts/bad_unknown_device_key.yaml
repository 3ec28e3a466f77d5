# expect: 4:3: device: unknown key 'force_N'
session: x
device:
  force_N: 100
phases:
  - {cycles: 1, cycle_s: 2}
