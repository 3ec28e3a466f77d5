# expect: 6:13: phases[0].ramp_s: expected a ramp time in 0 or [0.25, 86400] s, got 1e-09
session: x
phases:
  - cycles: 2
    cycle_s: 2
    ramp_s: 1e-9
