# expect: 4:13: phases[0].cycles: expected a number in (0, 100000], got 100001
session: x
phases:
  - cycles: 100001
    cycle_s: 0.8
