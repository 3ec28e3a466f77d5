# 3 variants as rows; the second (a 2.8 s ramp in a 1.5 s phase) is refused
# when it starts, though each value alone is valid.
study: one refused
base: tiny_base.yaml
combine: rows
factors:
  - key: phases[0].ramp_s
    values: [1, 2.8, 1]
  - key: phases[0].duration_s
    values: [3, 1.5, 1.5]
