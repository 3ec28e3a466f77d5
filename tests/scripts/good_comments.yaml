# comment before the document
%YAML 1.1
---   # document start
session: full   # the name
# between keys
patient:        # the patient
  # inside a mapping
  height_m: 1.80   # m
  mass_kg: 90.5    # kg

  limb_load: true  # carried
device:
  max_force_N: 2000          # N
  stroke_mm: [20, 90]        # mm
  knee_range_deg:            # block sequence
    - -2     # low
    - 80     # high
  max_knee_velocity_deg_s: 300
gait: schwartz2008_free   # built in
steady: false
output:
  video: true
  fps: 25
  size: 640x480
  camera: three-quarter
  log_rate_hz: 400
phases:   # three phases
  # first
  - name: warm          # named
    cycles: 10
    cycle_s: 3
    knee_deg: [0, 40]
    ramp_s: 4
    rest_s: 5
  # second, unnamed
  - duration_s: 60
    speed_kmh: 2.7
    knee_deg: normative   # the curve unscaled
  - name: last
    cycles: 2.5
    cycle_s: 1.5
...   # document end
# comment after the document
