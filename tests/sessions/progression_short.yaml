# A shortened sessions/examples/progression.yaml for the golden-log tests
# (tests/golden/progression): the same patient, four steps of the same
# cycle times and knee ranges, rests after the first and the third step and
# a step given by its cycle count, each cut to a few cycles (33.8 s in all
# instead of 9 min).  Keep its structure in step with the original.
session: progression short
patient:
  height_m: 1.72
  mass_kg: 75
  limb_load: true
phases:
  - name: step 1
    duration_s: 7
    cycle_s: 3.5
    knee_deg: [0, 40]
    ramp_s: 2
    rest_s: 3
  - name: step 2
    cycles: 3                  # 3 x 3.0 s = 9 s
    cycle_s: 3.0
    knee_deg: [0, 50]
    ramp_s: 2
  - name: step 3
    duration_s: 5.2
    cycle_s: 2.6
    knee_deg: [0, 58]
    ramp_s: 2
    rest_s: 3
  - name: step 4
    duration_s: 6.6
    cycle_s: 2.2
    knee_deg: [0, 65]
    ramp_s: 2
