# expect: 6:13: phases[0].rest_s: expected a number in [0, 86400], got -0.5
session: x
phases:
  - cycles: 2
    cycle_s: 2
    rest_s: -0.5
