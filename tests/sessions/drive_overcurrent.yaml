# Over-current (issue 13): seated (hip 75 deg) extensions against the passive
# knee on the small drive: currents of 13-14 A against its 3.6 A rating trip the
# I^2 t rule ((15^2 - 3.6^2) A^2 x 1 s) at about 2 s, before the winding: exit 3.
session: over current
patient: {height_m: 1.70, mass_kg: 72, limb_load: true, passive: {model: riener1999}}
thigh: {motion: fixed, hip_deg: 75}
device: {drive: ec22_small}
phases:
  - {name: extension, duration_s: 30, cycle_s: 4, knee_deg: [20, 60], ramp_s: 1}
