# expect: 4:13: patient.height_m: expected a number in [1.2, 2.2], got 1.19
session: x
patient:
  height_m: 1.19
phases:
  - {cycles: 1, cycle_s: 2}
