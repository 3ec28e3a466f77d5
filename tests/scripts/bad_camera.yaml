# expect: 4:11: output.camera: expected one of side, front, three-quarter, got 'top'
session: x
output:
  camera: top
phases:
  - {cycles: 1, cycle_s: 2}
