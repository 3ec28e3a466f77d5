patient.mass_kg=90
phases[1].speed_kmh=2.5
design.AB_mm=44.18

# A tiny session for the study tests: two short phases (6 s of walking).
session: tiny
patient:
  height_m: 1.70
  mass_kg: 70
phases:
  - name: a
    duration_s: 3
    cycle_s: 2.5
    knee_deg: [0, 40]
    ramp_s: 1
  - name: b
    duration_s: 3
    speed_kmh: 1.5
    knee_deg: [0, 50]
    ramp_s: 1
output:
  log_rate_hz: 50
