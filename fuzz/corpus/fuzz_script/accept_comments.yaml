# before the directive
%YAML 1.1
# before the document
--- # document start
# before the first key
session: accept # the name
patient: # the patient
  # first patient key
  height_m: 1.76 # m
  mass_kg: 80 # kg
  # a blank line follows

  limb_load: false # carried
device:
  max_force_N: 2450 # N
  knee_range_deg: # block sequence
    - -2 # low
    # between items
    - 80 # high
gait: schwartz2008_slow # built in
steady: false # ramps and rests
output: # output
  log_rate_hz: 100 # Hz
phases: # two phases
  # first
  - name: warm up # named
    cycles: 2 # cycles
    cycle_s: 1.6 # s
    knee_deg: [0, 40] # deg
    ramp_s: 1 # s
    rest_s: 0.5 # s
  # second
  - name: brisk
    duration_s: 3
    speed_kmh: 3.5
    knee_deg: normative # the curve unscaled
... # document end
# after the document
