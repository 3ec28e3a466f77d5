# expect: 6:15: phases[0].knee_deg: [-10, 40] deg is outside the device knee range [-5, 90] deg
session: x
phases:
  - cycles: 2
    cycle_s: 2
    knee_deg: [-10, 40]
