# expect: 4:16: output.log_rate_hz: expected a number in [1, 1000], got 2000
session: x
output:
  log_rate_hz: 2000
phases:
  - {cycles: 1, cycle_s: 2}
