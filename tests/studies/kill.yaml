# 6 variants for the killed-worker test: variant 2 is a 15-minute session
# (a few seconds of simulation) so that the test can find its `kneexo run`
# and kill it before it ends; the others are ~20 s sessions.
study: kill
base: tiny_base.yaml
combine: rows
factors:
  - key: patient.height_m
    values: [1.6, 1.7, 1.8, 1.6, 1.7, 1.8]
  - key: phases[1].duration_s
    values: [20, 900, 20, 21, 21, 21]
