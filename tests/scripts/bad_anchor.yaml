# expect: 4:5: anchor
session: x
phases:
  - &first {cycles: 1, cycle_s: 2}
  - *first
