# expect: 2:7: gait: unknown gait 'cgm22'
gait: cgm22
session: x
phases:
  - {cycles: 1, cycle_s: 2}
