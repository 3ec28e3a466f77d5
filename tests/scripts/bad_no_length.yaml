# expect: 4:5: phases[0]: missing the length
session: x
phases:
  - cycle_s: 2
