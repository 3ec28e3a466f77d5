# expect: 4:9: output.size: expected "WxH" with W and H even integers in [16, 4096]
session: x
output:
  size: 1280x4098
phases:
  - {cycles: 1, cycle_s: 2}
