# 40 variants of a 60 s session (bench/bench_study.sh).
study: bench 40
base: study_session_60s.yaml
factors:
  - key: patient.height_m
    range: {from: 1.50, to: 1.90, steps: 40}
