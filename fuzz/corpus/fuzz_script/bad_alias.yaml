# expect: 3:10: anchor
session: x
patient: &p {height_m: 1.7}
phases:
  - {cycles: 1, cycle_s: 2}
