# expect: 4:9: output.size: expected "WxH" with W and H even integers in [16, 4096] (e.g. 1280x720), got 641x480
session: x
output:
  size: 641x480
phases:
  - {cycles: 1, cycle_s: 2}
