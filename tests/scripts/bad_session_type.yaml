# expect: 2:10: session: expected a string, got a sequence
session: [a, b]
phases:
  - {cycles: 1, cycle_s: 2}
