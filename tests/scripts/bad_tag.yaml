# expect: 4:16: tag
session: x
phases:
  - {cycles: !!float 1, cycle_s: 2}
