# 6 variants: 3 heights x 2 speeds of the second phase.
study: small
base: tiny_base.yaml
factors:
  - key: patient.height_m
    values: [1.55, 1.70, 1.90]
  - key: phases[1].speed_kmh
    range: {from: 1.0, to: 2.0, steps: 2}
