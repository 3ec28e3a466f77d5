# A 60 s session for the study throughput benchmark (bench/bench_study.sh,
# bench/study_40.yaml; bench/session_60s.yaml is bench_startup's).
session: bench 60 s
patient: {height_m: 1.70, mass_kg: 72}
phases:
  - {name: walk, duration_s: 60, speed_kmh: 1.5, knee_deg: [0, 50], ramp_s: 3}
output:
  log_rate_hz: 100
