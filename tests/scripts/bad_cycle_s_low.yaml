# expect: 4:26: phases[0].cycle_s: expected a number in [0.8, 20], got 0.79
session: x
phases:
  - {cycles: 1, cycle_s: 0.79}
