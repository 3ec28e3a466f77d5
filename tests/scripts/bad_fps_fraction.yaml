# expect: 4:8: output.fps: expected an integer in [1, 120], got 29.97
session: x
output:
  fps: 29.97
phases:
  - {cycles: 1, cycle_s: 2}
