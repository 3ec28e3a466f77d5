# expect: 5:5: phases[1]: missing the speed
session: x
phases:
  - {cycles: 1, cycle_s: 2}
  - name: second
    cycles: 2
