# expect: 5:17: give exactly one length: cycles or duration_s, not both
session: x
phases:
  - cycles: 2
    duration_s: 10
    cycle_s: 2
