# 6 variants as rows for the study page's test (tests/cli/report.sh): a
# 60 N force limit stops the faster variants 2 and 4, variant 6 (a 2.8 s
# ramp in a 1.5 s phase) is refused when it starts, 1, 3 and 5 complete.
study: report page
base: tiny_base.yaml
combine: rows
factors:
  - key: device.max_force_N
    values: [2500, 60, 2500, 60, 2500, 2500]
  - key: phases[1].speed_kmh
    values: [1.0, 2.0, 2.0, 3.0, 3.0, 1.5]
  - key: phases[0].ramp_s
    values: [1, 1, 1, 1, 1, 2.8]
  - key: phases[0].duration_s
    values: [3, 3, 3, 3, 3, 1.5]
