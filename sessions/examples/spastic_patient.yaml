# A spastic patient (issue 12): a moderate velocity-dependent stretch reflex
# (Lance 1980; gain 10 N m s/rad beyond 60 deg/s after 40 ms, "moderate" in
# the 9-20 N m/rad class of the spasticity simulators' notes) with the limb
# load (the passive knee is left out here so that the stop is the reflex's
# alone: see seated_extension.yaml for the passive model).  The slow phase
# walks below the device's force limit; the faster one stretches the knee
# beyond the reflex threshold hard enough that the reflex drives the
# actuator to its limit: a force-limit safety stop (exit 3), the cause in
# events.csv and run.json.  Measured: the slow phase peaks at 645 N; in the
# faster one the reflex reaches 12.4 N m and the force 1500 N at 14.62 s,
# during the transition (without the reflex, gain 0, the same session
# completes with a 1293 N peak).  The stop ends with the knee inside the
# phase's range (34-52 deg while stopping).  `kneexo validate` predicts it.
session: spastic patient
patient:
  height_m: 1.70
  mass_kg: 72
  limb_load: true
  spasticity: {gain_Nm_s_rad: 10, threshold_deg_s: 60, delay_s: 0.04}
device:
  max_force_N: 1500             # tightened from the model's 2500 N
phases:
  - name: slow
    duration_s: 12
    cycle_s: 4.0
    knee_deg: [0, 50]
    ramp_s: 2
  - name: faster
    duration_s: 12
    cycle_s: 2.4
    knee_deg: [0, 60]
    ramp_s: 3
