# expect: 8:13: phases[1].rest_s: steady: true keeps the motion on the periodic cycle
session: x
steady: true
phases:
  - {cycles: 1, cycle_s: 2}
  - cycles: 2
    cycle_s: 2
    rest_s: 1
