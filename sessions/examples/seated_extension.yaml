# Seated knee extension (issue 12), as on a knee-rehabilitation chair: the
# thigh fixed at 90 deg of hip flexion (horizontal; gravity in the thigh
# frame along -x), the passive knee of Riener & Edrich 1999 with the hip at
# 90 deg (its moment grows fast towards extension: 16.7 N m at 20 deg,
# 47 N m at 0 deg), the limb load on, the knee moved through [25, 90] deg.
# The range stops short of full extension on purpose: at 20 deg the passive
# moment alone would need about 2300 N from the actuator.
session: seated extension
patient:
  height_m: 1.70
  mass_kg: 72
  limb_load: true
  passive: {model: riener1999}
thigh: {motion: fixed, hip_deg: 90}
phases:
  - name: slow extension
    cycles: 3
    cycle_s: 6.0
    knee_deg: [25, 90]
    ramp_s: 3
