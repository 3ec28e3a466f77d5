{session: full, patient: {height_m: 1.80, mass_kg: 90.5, limb_load: true},
 device: {max_force_N: 2000, stroke_mm: [20, 90], knee_range_deg: [-2, 80],
          max_knee_velocity_deg_s: 300},
 gait: "schwartz2008_free", steady: false,
 output: {video: true, fps: 25, size: "640x480", camera: 'three-quarter', log_rate_hz: 400},
 phases: [{name: warm, cycles: 10, cycle_s: 3, knee_deg: [0, 40], ramp_s: 4, rest_s: 5},
          {duration_s: 60, speed_kmh: 2.7, knee_deg: "normative"},
          {name: "last", cycles: 2.5, cycle_s: 1.5}]}
