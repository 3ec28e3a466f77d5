# expect: 6:13: phases[0].rest_s: expected a time in [0, 86400] s, got -0.5
session: x
phases:
  - cycles: 2
    cycle_s: 2
    rest_s: -0.5
