# expect: 6:15: phases[0].knee_deg: expected [low, high] in degrees or normative, got normal
session: x
phases:
  - cycles: 2
    cycle_s: 2
    knee_deg: normal
