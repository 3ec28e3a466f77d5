# expect: 4:14: patient.limb_load: expected true or false, got yes
session: x
patient:
  limb_load: yes
phases:
  - {cycles: 1, cycle_s: 2}
