# A first therapy session: 2 min warm-up, 8 min training, 2 min cool-down
# (12 min in all), with the patient's shank and foot carried by the device.
# Speeds are given as treadmill speeds; kneexo maps them to the stride time
# T = 0.52 + 0.72 / v (v in m/s), see sessions/README.md:
#   1.0 km/h -> T = 3.112 s,  1.5 km/h -> T = 2.248 s.
# Reference dynamics (steady cycle, this patient, limb load on): peak
# |actuator force| about 490 N over [0, 35] at 3.11 s and 1470 N over [0, 55]
# at 2.25 s, inside the device's 2500 N.
session: first session
patient:
  height_m: 1.68
  mass_kg: 78
  limb_load: true
gait: cgm23
phases:
  - name: warm-up
    duration_s: 120
    speed_kmh: 1.0
    knee_deg: [0, 35]          # a reduced range to start with
    ramp_s: 5                  # from standing to walking
  - name: training
    duration_s: 480
    speed_kmh: 1.5
    knee_deg: [0, 55]
    ramp_s: 10                 # from the warm-up's speed and range
  - name: cool-down
    duration_s: 120
    speed_kmh: 1.0
    knee_deg: [0, 35]
    ramp_s: 10
output:
  video: false
  log_rate_hz: 100
