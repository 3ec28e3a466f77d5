# expect: 4:3: phases: expected a sequence
session: x
phases:
  cycles: 1
