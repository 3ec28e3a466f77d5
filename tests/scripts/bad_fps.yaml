# expect: 4:8: output.fps: expected an integer in [1, 120], got 121
session: x
output:
  fps: 121
phases:
  - {cycles: 1, cycle_s: 2}
