# expect: 4:13: phases[0].cycles: expected a number in (0, 100000], got 0
session: x
phases:
  - cycles: 0
    cycle_s: 2
