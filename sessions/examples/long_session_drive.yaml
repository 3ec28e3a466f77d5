# A 45-minute limb-load session on a real drive (issue 13): the small drive
# (`ec22_small`, EC-4pole 22 90 W directly on a 1.5 mm ball screw) overheats
# about 24 minutes in, in the training phase, and the session stops
# (winding over-temperature, exit 3); with the sized drive it completes:
#   kneexo run sessions/examples/long_session_drive.yaml
#   kneexo run sessions/examples/long_session_drive.yaml --set device.drive=ec22_ball
# tests/golden/long_session_drive is the shortened variant
# long_session_drive_fast.yaml (ec22_small_fast: the thermal capacities / 20).
session: long session drive
patient: {height_m: 1.70, mass_kg: 72, limb_load: true}
device: {drive: ec22_small}
phases:
  - {name: warm-up, duration_s: 600, speed_kmh: 1.0, knee_deg: [0, 40], ramp_s: 5}
  - {name: training, duration_s: 1500, speed_kmh: 1.5, knee_deg: [0, 55], ramp_s: 10, rest_s: 30}
  - {name: cool-down, duration_s: 570, speed_kmh: 1.0, knee_deg: [0, 40], ramp_s: 10}
