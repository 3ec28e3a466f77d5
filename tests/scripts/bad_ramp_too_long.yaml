# expect: 6:13: phases[0].ramp_s: the ramp (5 s) is longer than the phase's walking time (4 s)
session: x
phases:
  - cycles: 2
    cycle_s: 2
    ramp_s: 5
