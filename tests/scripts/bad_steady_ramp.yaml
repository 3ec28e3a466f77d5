# expect: 5:37: phases[0].ramp_s: steady: true starts the motion on the periodic cycle
session: x
steady: true
phases:
  - {cycles: 2, cycle_s: 2, ramp_s: 1}
