# expect: 2:7: is a directory, expected a CSV file
gait: ../scripts/
session: x
phases:
  - {cycles: 1, cycle_s: 2}
