# expect: 5:1: syntax error
session: x
phases:
  - {cycles: 1, cycle_s: 2
