# Safety demo: a slow, high-range protocol for a heavy patient with the limb
# load on, on a device whose force limit is narrowed to 1200 N, so that the
# actuator's force limit trips a safety stop on purpose (exit code 3, the
# cause in events.csv and run.json).
#
# Reference dynamics (kx_ref_at_knee over the steady cycle: 1.85 m, 120 kg,
# limb load on, cgm23 scaled to [0, 85], cycle 5.0 s): the actuator force
# is -224 N at rest (knee 6.8 deg, the curve at 0 %), passes -1200 N at
# 57 % of the cycle (knee 38.8 deg, rising) and peaks at -2251 N at 72 %
# (knee 85 deg).  1200 N is clearly below the peak and five times the force
# at rest: the stop comes in the first cycle after the ramp.
session: safety demo
patient:
  height_m: 1.85
  mass_kg: 120
  limb_load: true
device:
  max_force_N: 1200            # tightened from the model's 2500 N
phases:
  - name: slow high range
    duration_s: 40
    cycle_s: 5.0
    knee_deg: [0, 85]
    ramp_s: 2
