# expect: 4:17: phases[0].duration_s: expected a number in [0.01, 86400], got 4.9e-324
session: x
phases:
  - duration_s: 4.9e-324
    cycle_s: 2
