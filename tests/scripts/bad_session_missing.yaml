# expect: 2:1: missing key 'session'
phases:
  - {cycles: 1, cycle_s: 2}
