# expect: 4:13: phases[0].cycles: expected a number in (0, 100000], got the quoted string "3"
session: x
phases:
  - cycles: "3"
    cycle_s: 2
