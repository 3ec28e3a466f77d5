# A progression: the cycle time steps down 3.5 -> 3.0 -> 2.6 -> 2.2 s while
# the knee range widens [0, 40] -> [0, 50] -> [0, 58] -> [0, 65], with a
# 30 s standing rest after the first and the third step (9 min in all).
# Reference dynamics (steady cycle, this patient, limb load on): peak
# |actuator force| about 550 N in the first step and 1830 N in the last,
# inside the device's 2500 N.
session: progression
patient:
  height_m: 1.72
  mass_kg: 75
  limb_load: true
phases:
  - name: step 1
    duration_s: 120
    cycle_s: 3.5
    knee_deg: [0, 40]
    ramp_s: 5
    rest_s: 30                 # standing in the pose of the curve at 0 %
  - name: step 2
    cycles: 40                 # 40 x 3.0 s = 120 s
    cycle_s: 3.0
    knee_deg: [0, 50]
    ramp_s: 5                  # from rest: ramps up again
  - name: step 3
    duration_s: 120
    cycle_s: 2.6
    knee_deg: [0, 58]
    ramp_s: 8
    rest_s: 30
  - name: step 4
    duration_s: 120
    cycle_s: 2.2
    knee_deg: [0, 65]
    ramp_s: 5
