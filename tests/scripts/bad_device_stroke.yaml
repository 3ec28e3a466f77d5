# expect: 4:14: device.stroke_mm: [5, 100] mm loosens the model's stroke range [10, 100] mm
session: x
device:
  stroke_mm: [5, 100]
phases:
  - {cycles: 1, cycle_s: 2}
