# expect: 4:13: phases[0].cycles: 1e-300 cycles of 2 s walk for 2e-300 s, expected a walking time in [0.01, 86400] s
session: x
phases:
  - cycles: 1e-300
    cycle_s: 2
