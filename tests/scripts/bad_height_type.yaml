# expect: 3:21: patient.height_m: expected a number in [1.2, 2.2], got tall
session: x
patient: {height_m: tall}
phases:
  - {cycles: 1, cycle_s: 2}
