# expect: 4:12: patient.mass_kg: expected a number in [30, 200], got 201
session: x
patient:
  mass_kg: 201
phases:
  - {cycles: 1, cycle_s: 2}
