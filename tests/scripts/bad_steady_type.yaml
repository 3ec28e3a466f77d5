# expect: 3:9: steady: expected true or false, got True
session: x
steady: True
phases:
  - {cycles: 1, cycle_s: 2}
