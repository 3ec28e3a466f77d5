# expect: 2:10: session: expected a string that is not empty
session: ""
phases:
  - {cycles: 1, cycle_s: 2}
