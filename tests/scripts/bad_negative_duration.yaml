# expect: 4:17: phases[0].duration_s: expected a number in [0.01, 86400], got -5
session: x
phases:
  - duration_s: -5
    cycle_s: 2
