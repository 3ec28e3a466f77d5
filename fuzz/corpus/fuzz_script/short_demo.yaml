# A short demo (20 s in all) for quick tests: two phases and a rest.
session: short demo
phases:
  - name: easy
    duration_s: 8
    cycle_s: 2.5
    knee_deg: [0, 45]
    ramp_s: 2
  - name: faster
    duration_s: 8
    cycle_s: 2.0
    knee_deg: [0, 55]
    ramp_s: 2
    rest_s: 4
