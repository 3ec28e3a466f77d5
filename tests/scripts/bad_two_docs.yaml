# expect: 5:1: more than one document
session: x
phases:
  - {cycles: 1, cycle_s: 2}
---
session: y
