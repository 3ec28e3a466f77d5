# 6 variants of ~2-minute sessions (about a second of simulation each), for the
# interrupt-and-resume test: long enough that the interrupt lands while some run.
study: resume
base: tiny_base.yaml
factors:
  - key: patient.height_m
    values: [1.6, 1.7, 1.8]
  - key: phases[1].duration_s
    values: [120, 121]
