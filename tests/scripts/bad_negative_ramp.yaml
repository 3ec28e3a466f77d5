# expect: 6:13: phases[0].ramp_s: expected a time >= 0 s, got -1
session: x
phases:
  - cycles: 2
    cycle_s: 2
    ramp_s: -1
