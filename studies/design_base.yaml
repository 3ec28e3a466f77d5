# The base of the design study (studies/design.yaml): the patient of issue
# 14's trial (1.70 m, 70 kg, with the limb load) walking 30 s at 2 km/h over
# the normative knee curve, after a 2 s ramp from standing.
session: design base
patient:
  height_m: 1.70
  mass_kg: 70
  limb_load: true
phases:
  - name: walk 2 km/h
    duration_s: 30
    speed_kmh: 2.0
    knee_deg: normative
    ramp_s: 2
output:
  log_rate_hz: 100
