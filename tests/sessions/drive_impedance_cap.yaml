# Impedance on the small drive at 3 km/h with the limb load (issue 13): the
# law asks more than the drive's current limit; the force is capped at the
# drive's effective limit for the thrust's own sign, the run stops at the
# force limit (exit 3), and the logged current never passes the 15 A peak --
# neither while the law drives nor in the brake to a hold after the stop,
# where the servo's thrust reverses.
session: impedance at the drive's limit
patient: {height_m: 1.70, mass_kg: 70, limb_load: true}
device: {drive: ec22_small}
control: {impedance: {guidance: 1, stiffness_Nm_rad: 3000, damping_Nm_s_rad: 2}}
phases:
  - {name: fast, duration_s: 10, speed_kmh: 3}
