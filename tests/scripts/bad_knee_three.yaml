# expect: 6:15: phases[0].knee_deg: expected [low, high] in degrees with low < high, got a sequence of 3 items
session: x
phases:
  - cycles: 2
    cycle_s: 2
    knee_deg: [0, 30, 60]
