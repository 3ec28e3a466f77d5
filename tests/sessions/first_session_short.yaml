# A shortened sessions/examples/first_session.yaml for the golden-log tests
# (tests/golden/first_session): the same patient, gait, speeds, ranges,
# ramps between phases and log rate, with each phase cut to a few cycles
# (26 s in all instead of 12 min).  Keep its structure in step with the
# original.
session: first session short
patient:
  height_m: 1.68
  mass_kg: 78
  limb_load: true
gait: cgm23
phases:
  - name: warm-up
    duration_s: 8
    speed_kmh: 1.0
    knee_deg: [0, 35]
    ramp_s: 2
  - name: training
    duration_s: 10
    speed_kmh: 1.5
    knee_deg: [0, 55]
    ramp_s: 3
  - name: cool-down
    duration_s: 8
    speed_kmh: 1.0
    knee_deg: [0, 35]
    ramp_s: 3
output:
  video: false
  log_rate_hz: 100
