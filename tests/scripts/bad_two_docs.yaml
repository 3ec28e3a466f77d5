# expect: 5:1: 
session: x
phases:
  - {cycles: 1, cycle_s: 2}
---
session: y
