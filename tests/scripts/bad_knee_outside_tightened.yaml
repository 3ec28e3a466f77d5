# expect: 8:15: phases[0].knee_deg: [0, 70] deg is outside the device knee range [0, 60] deg
session: x
device:
  knee_range_deg: [0, 60]
phases:
  - cycles: 2
    cycle_s: 2
    knee_deg: [0, 70]
