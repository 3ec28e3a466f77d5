# expect: 4:14: tag
session: x
phases:
  - {cycles: !!float 1, cycle_s: 2}
