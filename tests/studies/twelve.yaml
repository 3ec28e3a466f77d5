# 12 variants (3 heights x 4 speeds) for the Slurm test.
study: twelve
base: tiny_base.yaml
factors:
  - key: patient.height_m
    values: [1.6, 1.75, 1.9]
  - key: phases[1].speed_kmh
    range: {from: 1.0, to: 2.5, steps: 4}
