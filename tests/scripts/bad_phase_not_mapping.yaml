# expect: 4:5: phases[0]: expected a mapping, got 3
session: x
phases:
  - 3
