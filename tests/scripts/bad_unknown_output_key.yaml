# expect: 4:3: output: unknown key 'format'
session: x
output:
  format: mp4
phases:
  - {cycles: 1, cycle_s: 2}
