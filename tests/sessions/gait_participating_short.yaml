# The short variant of sessions/examples/gait_participating.yaml for its
# golden log: the same patient, thigh curve and effort steps 0 -> 0.3 -> 0.6,
# each phase cut to 8 s (ramps 3 s).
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
    duration_s: 8
    cycle_s: 2.8
    ramp_s: 3
  - name: joining in
    duration_s: 8
    cycle_s: 2.8
    ramp_s: 3
    patient: {effort: 0.3}
  - name: participating
    duration_s: 8
    cycle_s: 2.8
    ramp_s: 3
    patient: {effort: 0.6}
