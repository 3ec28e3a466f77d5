# Gait with the thigh moving and a participating patient (issue 12): the
# thigh swings about the hip along CGM23's hip column at the knee's gait
# phase (the pelvis held by the harness), the passive knee of Riener &
# Edrich 1999 follows the hip and CGM23's ankle, and the patient's
# voluntary effort ramps from 0 (passive) through 0.3 to 0.6 as the
# session goes on: the actuator's share of the work falls.
session: gait participating
patient:
  height_m: 1.70
  mass_kg: 72
  limb_load: true
  passive: {model: riener1999}
  effort: 0
thigh: {motion: curve}
gait: cgm23
phases:
  - name: passive patient
    duration_s: 20
    cycle_s: 2.8
    ramp_s: 3
  - name: joining in
    duration_s: 20
    cycle_s: 2.8
    ramp_s: 5
    patient: {effort: 0.3}
  - name: participating
    duration_s: 20
    cycle_s: 2.8
    ramp_s: 5
    patient: {effort: 0.6}
