design.O_x_mm=16.62
device.max_force_N=1800
phases[0].cycles=2

# The paper's case (Dumitru, Copilusi et al., "A Knee Exoskeleton Mechanism
# Dynamic Analysis"): one steady gait cycle of 2.8 s over the normative knee
# curve, for the paper's subject (1.70 m, 72 kg), without the limb load.
# `kneexo run` with no script runs exactly this (built into the program).
session: paper
patient:
  height_m: 1.70
  mass_kg: 72
  limb_load: false
gait: cgm23
steady: true          # start and end on the periodic cycle: no ramp, no rest
phases:
  - name: paper cycle
    cycles: 1
    cycle_s: 2.8
    knee_deg: normative
