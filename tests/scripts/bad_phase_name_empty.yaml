# expect: 4:11: phases[0].name: expected a string that is not empty
session: x
phases:
  - name: ""
    cycles: 1
    cycle_s: 2
