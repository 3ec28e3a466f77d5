# The first session's training phase at treadmill speeds 1-3 km/h for three
# patient heights (the mass follows the base script's 78 kg): 15 variants.
study: training speed
base: ../sessions/examples/first_session.yaml
factors:
  - key: patient.height_m
    values: [1.55, 1.75, 1.95]
  - key: phases[1].speed_kmh
    range: {from: 1.0, to: 3.0, steps: 5}
outputs: [peak_force_N, margin_N, peak_power_W]
