# expect: 6:16: give exactly one speed: cycle_s or speed_kmh, not both
session: x
phases:
  - cycles: 2
    cycle_s: 2
    speed_kmh: 3
