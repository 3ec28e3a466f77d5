# expect: 4:3: patient: unknown key 'weight_kg'
session: x
patient:
  weight_kg: 70
phases:
  - {cycles: 1, cycle_s: 2}
