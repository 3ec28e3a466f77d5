# expect: 6:5: duplicate
session: x
phases:
  - cycles: 1
    cycle_s: 2
    cycles: 3
