# expect: 4:10: output.video: expected true or false, got 1
session: x
output:
  video: 1
phases:
  - {cycles: 1, cycle_s: 2}
