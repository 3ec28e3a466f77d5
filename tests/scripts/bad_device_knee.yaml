# expect: 4:19: device.knee_range_deg: [-5, 95] deg loosens the model's knee range [-5, 90] deg
session: x
device:
  knee_range_deg: [-5, 95]
phases:
  - {cycles: 1, cycle_s: 2}
