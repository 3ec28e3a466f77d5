# The first-session protocol across a population: 50 patients with heights
# drawn uniformly from 1.50-2.00 m and masses from a body-mass index drawn
# from a normal distribution (mass = BMI x height^2, BMI within mean +- 2.5 SD),
# each with and without the limb load: 100 variants.
#
# BMI mean and SD from: WHO MONICA Project, MONICA Population Survey Data
# Book, Table 6.3.4 "Body mass index (kg/m2)", centre AUS-NEW, men aged
# 35-64, final survey: mean 27.9 kg/m2, standard deviation 4.0
# (http://www.ktl.fi/publications/monica/surveydb/bmi/table634.htm).
study: first-session population
base: ../sessions/examples/first_session.yaml
factors:
  - population: {n: 50, seed: 1, height_m: [1.50, 2.00], bmi_mean: 27.9, bmi_sd: 4.0}
  - key: patient.limb_load
    values: [true, false]
outputs: [peak_force_N, margin_N, rms_force_N, peak_power_W, work_positive_J]
