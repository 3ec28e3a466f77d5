# expect: 4:14: phases[0].cycles: number out of range (not finite), got 1e400
session: x
phases:
  - {cycles: 1e400, cycle_s: 2}
