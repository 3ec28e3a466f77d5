# expect: 6:5: phases[2]: the session is 90000 s long up to this phase, over the 24 h limit (86400 s)
session: x
phases:
  - {duration_s: 40000, cycle_s: 2}
  - {duration_s: 40000, cycle_s: 2, rest_s: 1000}
  - {duration_s: 9000, cycle_s: 2}
