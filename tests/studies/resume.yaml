# 6 variants of ~20 s sessions, for the interrupt-and-resume test.
study: resume
base: tiny_base.yaml
factors:
  - key: patient.height_m
    values: [1.6, 1.7, 1.8]
  - key: phases[1].duration_s
    values: [20, 21]
