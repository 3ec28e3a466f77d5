# expect: 4:28: phases[0].speed_kmh: expected a number in [0.5, 9], got 0.4
session: x
phases:
  - {cycles: 1, speed_kmh: 0.4}
