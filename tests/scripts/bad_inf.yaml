# expect: 4:18: phases[0].duration_s: expected a number in [0.01, 86400], got .inf
session: x
phases:
  - {duration_s: .inf, cycle_s: 2}
