# expect: 4:12: patient.mass_kg: expected a number in [30, 200], got 29.9
session: x
patient:
  mass_kg: 29.9
phases:
  - {cycles: 1, cycle_s: 2}
