# expect: 6:15: phases[0].knee_deg: expected [low, high] with low < high, got [40, 20]
session: x
phases:
  - cycles: 2
    cycle_s: 2
    knee_deg: [40, 20]
