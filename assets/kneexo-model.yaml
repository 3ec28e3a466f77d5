# kneexo — the knee exoskeleton mechanism model.
#
# Dumitru N., Copilusi C., Dumitru S., Rusu L., Rosu E., "A Knee Exoskeleton
# Mechanism Dynamic Analysis" (text: docs/knee-exoskeleton-paper.txt).
# Read by app/kx_model_file.c: every key is required unless marked optional,
# unknown keys are refused, units are in the key names (mm, deg, m, kg, s, N)
# and are converted to SI on loading.  Points are [x, y] in the thigh frame:
# origin at the hip pivot B, x anterior, y superior (gravity along -y).

# Geometry at the reference height (the paper's Fig. 4 kinematic scheme and
# its table of dimensions; the lengths AB, BC, CD, DE, DF, GH and the stroke
# range are also stated in the text of Sec. III).
geometry:
  O_mm: [6.62, -257.91]     # actuator pivot on the thigh (element 1)
  B_mm: [0, 0]              # hip joint, rocker 3 pivot
  E_mm: [-73.99, -385.74]   # knee joint, rocker 5 pivot (BE = femur)
  H_mm: [0, -419.87]        # tibia (element 7) pivot
  L2_mm: 200                # actuator: O->A = S1 + L2
  AB_mm: 39.18              # element 3 (Sec. III: 39.18 mm)
  BC_mm: 63.8               # element 3 (Sec. III: 63.8 mm)
  beta_deg: 180             # element 3, angle C-B-A
  CD_mm: 392                # element 4, coupler (Sec. III: 392 mm)
  ED_mm: 39.18              # element 5 (Sec. III: DE 39.18 mm)
  EF_mm: 60                 # element 5
  DF_mm: 90                 # element 5 (Sec. III: 90 mm)
  GF_mm: 75.76              # element 6
  GH_mm: 30                 # element 7 (Sec. III: 30 mm)
  delta_deg: 166.2          # element 7, angle at H
  HI_mm: 250                # point I on the tibia axis below H (Figs. 9-10)

# Patient scaling: the geometry above is for ref_height_m; segment lengths
# scale with height (Winter, "Biomechanics and Motor Control of Human
# Movement", anthropometric table: thigh 0.245 H, leg 0.246 H, leg + foot
# 0.061 of body mass, CoM 0.606 of the leg length below the knee, radius of
# gyration about the CoM 0.416 of the leg length).
anthropometry:
  ref_height_m: 1.70        # the paper's subject (Sec. II: 1.70 m)
  femur_factor: 0.245
  shank_factor: 0.246
  limb_mass_factor: 0.061
  limb_com_factor: 0.606
  limb_gyration_factor: 0.416

gravity_m_s2: 9.81

# Device limits.
limits:
  knee_deg: [-5, 90]        # knee flexion range
  stroke_mm: [10, 100]      # S1, the actuator stroke (Sec. III: 10 to 100 mm)
  force_max_N: 2500         # |actuator force|
  knee_velocity_max_deg_s: 360

# Bullet settings (see docs/stack-notes.md: chains + Dantzig, cfm 1e-12).
solver:
  dt_s: 0.0025              # largest step meeting the accuracy targets with margin (README sweep)
  solver: dantzig           # dantzig | lemke | pgs
  layout: chains            # chains (one multibody per open chain) | single
  iterations: 50
  cfm: 1.0e-12
  erp: 1.0                  # loop drift correction per step (README sweep)
  preroll_steps: 20

# The paper's subject (Sec. II: male, 47 years, 72 kg, 1.70 m).
patient_default:
  height_m: 1.70
  mass_kg: 72
  limb_load: false          # true: element 7 carries the shank and foot

# One entry per element, in element-id order (0 thigh frame, 1..7 as in
# Fig. 4).  Meshes are under assets/meshes.  Solid aluminium alloy links
# (Sec. IV): 2700 kg/m^3.  mass_override_kg is optional: when given it
# replaces density x mesh volume (the cylinder carries its motor).
elements:
  - {name: thigh_frame, mesh: thigh_frame.obj, density_kg_m3: 2700}
  - {name: cylinder,    mesh: cylinder.obj,    density_kg_m3: 2700, mass_override_kg: 0.9}
  - {name: rod,         mesh: rod.obj,         density_kg_m3: 2700, mass_override_kg: 0.25}
  - {name: rocker3,     mesh: rocker3.obj,     density_kg_m3: 2700}
  - {name: coupler,     mesh: coupler.obj,     density_kg_m3: 2700}
  - {name: rocker5,     mesh: rocker5.obj,     density_kg_m3: 2700}
  - {name: link6,       mesh: link6.obj,       density_kg_m3: 2700}
  - {name: tibia,       mesh: tibia.obj,       density_kg_m3: 2700}

# Thigh frame mesh: vertices below this y stretch with the femur when the
# patient's height differs from ref_height_m.
thigh_split_y_mm: -322

# Drives (issue 13), optional.  A session chooses one with `device.drive:
# NAME`; the default `ideal` is built in (today's force source: no motor, no
# rotor, no friction; the paper's case).  Units in the key names; efficiencies
# are fractions; screw_efficiency_back <= 0 is a self-locking screw.
# Sources (the project's drive notes, with their own sources):
#  - motor: "Example brushless motor class (maxon EC-4pole 22; secondary
#    source)": maxon motor's EC-4pole 22 (22 mm, brushless) datasheet values
#    as tabulated in "Table A1: Motor Specification Summary" of a bionic-
#    hamstring course project (UCLA MAE 263E, github.com/nzge, report
#    MAE-263E_report.pdf), not checked against maxon's datasheet itself:
#    90 W: 2.37 ohm, 0.201 mH, 28.1 mN m/A, 340 rpm/V, 5.54 g cm^2;
#    120 W: 1.27 ohm, 0.123 mH, 27.1 mN m/A, 352 rpm/V, 8.91 g cm^2.
#  - thermal: "Thermal values for this motor could not be read from a
#    datasheet; a two-node model with published parameters (an open-source
#    leg's Dephy actuator)": opensourceleg (github.com/neurobionics/
#    opensourceleg), opensourceleg/hardware/thermal.py, ThermalModel by
#    Jianping Lin and Gray C. Thomas, U-M Locomotion Lab ("from Jack
#    Schuchmann's test with no fans"): C_w = 0.20 x 81.46 = 16.3 J/K,
#    R_WC 1.07 K/W, C_c 512 J/K, R_CA 1.94 K/W, windings 115 C, case 80 C.  Ball screw efficiency ~0.9 driving (lead-screw
# handbooks; Acme ~0.3 and self-locking).  ASSUMED (no source): supply 48 V,
# peak and continuous currents, the I^2 t time, gearhead ratios and
# efficiencies, the back-driven ball-screw efficiency 0.8, the slide
# friction.
# Sizing study and choice: README, *Drives*.
drive:
  # The sized drive: EC-4pole 22 120 W, planetary gearhead 5.4:1, ball screw
  # 2 mm lead: 352 N/A, 3517 N at the 10 A peak (the device's 2500 N cap
  # comes first), rotor 8.91 g cm^2 -> 256 kg at the slide.
  ec22_ball:
    torque_constant_mNm_A: 27.1
    resistance_25C_ohm: 1.27
    rotor_inertia_gcm2: 8.91
    supply_V: 48
    peak_current_A: 10
    continuous_current_A: 4
    peak_time_s: 1
    gear_ratio: 5.4
    gear_efficiency: 0.85
    lead_mm: 2
    screw_efficiency: 0.9
    screw_efficiency_back: 0.8
    viscous_friction_N_s_m: 100
    coulomb_friction_N: 5
    thermal: {winding_housing_K_W: 1.07, housing_ambient_K_W: 1.94, winding_capacity_J_K: 16.3,
              housing_capacity_J_K: 512, ambient_C: 25, winding_max_C: 115}
  # The small drive: EC-4pole 22 90 W directly on a 1.5 mm ball screw (no
  # gearhead): 106 N/A, 1589 N at its 15 A peak, rotor 5.54 g cm^2 -> 9.7 kg
  # at the slide; enough force for the limb-load sessions, but its winding
  # passes 115 C about 24 minutes into the 45-minute session.
  ec22_small:
    torque_constant_mNm_A: 28.1
    resistance_25C_ohm: 2.37
    rotor_inertia_gcm2: 5.54
    supply_V: 48
    peak_current_A: 15
    continuous_current_A: 3.6
    peak_time_s: 1
    gear_ratio: 1
    gear_efficiency: 1
    lead_mm: 1.5
    screw_efficiency: 0.9
    screw_efficiency_back: 0.8
    viscous_friction_N_s_m: 100
    coulomb_friction_N: 5
    thermal: {winding_housing_K_W: 1.07, housing_ambient_K_W: 1.94, winding_capacity_J_K: 16.3,
              housing_capacity_J_K: 512, ambient_C: 25, winding_max_C: 115}
  # ec22_small with both thermal capacities divided by 20, for the golden
  # (long_session_drive_fast.yaml, the 45-minute session 20 times shorter):
  # it overheats in the training phase like ec22_small in 45 minutes, but
  # sooner (about 20 s into training, i.e. 7 min scaled, against 14 min):
  # the winding's time constant, 17 s / 20, is then shorter than a gait
  # cycle and follows each cycle's current peaks instead of their mean.
  ec22_small_fast:
    torque_constant_mNm_A: 28.1
    resistance_25C_ohm: 2.37
    rotor_inertia_gcm2: 5.54
    supply_V: 48
    peak_current_A: 15
    continuous_current_A: 3.6
    peak_time_s: 1
    gear_ratio: 1
    gear_efficiency: 1
    lead_mm: 1.5
    screw_efficiency: 0.9
    screw_efficiency_back: 0.8
    viscous_friction_N_s_m: 100
    coulomb_friction_N: 5
    thermal: {winding_housing_K_W: 1.07, housing_ambient_K_W: 1.94, winding_capacity_J_K: 0.815,
              housing_capacity_J_K: 25.6, ambient_C: 25, winding_max_C: 115}
  # A self-locking lead screw (Acme, 0.3 driving, back-driven -0.2): `free`
  # holds, for the tests.
  ec22_acme:
    torque_constant_mNm_A: 27.1
    resistance_25C_ohm: 1.27
    rotor_inertia_gcm2: 8.91
    supply_V: 48
    peak_current_A: 10
    continuous_current_A: 4
    peak_time_s: 1
    gear_ratio: 1
    gear_efficiency: 1
    lead_mm: 2
    screw_efficiency: 0.3
    screw_efficiency_back: -0.2
    viscous_friction_N_s_m: 100
    coulomb_friction_N: 5
    thermal: {winding_housing_K_W: 1.07, housing_ambient_K_W: 1.94, winding_capacity_J_K: 16.3,
              housing_capacity_J_K: 512, ambient_C: 25, winding_max_C: 115}
