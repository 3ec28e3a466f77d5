# expect: 2:7: gait: gait file 'no_such_curve.csv' (resolved to 'tests/scripts/no_such_curve.csv'): No such file
gait: no_such_curve.csv
session: x
phases:
  - {cycles: 1, cycle_s: 2}
