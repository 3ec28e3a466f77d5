# expect: 5:14: phases[0].cycle_s: expected a number in [0.8, 20], got 2,5: the decimal separator is a point (write 2.5)
session: x
phases:
  - cycles: 1
    cycle_s: 2,5
