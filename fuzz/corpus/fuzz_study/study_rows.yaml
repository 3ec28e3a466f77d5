# 3 designs of the tiny session with the limb load, as rows: the rocker arm
# AB 5 mm shorter and 5 mm longer than the shipped 39.18 mm, then BC 40 mm
# with CD 350 mm -- each value valid alone (checked before any run), the
# pair a linkage that does not assemble (refused when it starts).
study: design small
base: tiny_base.yaml
combine: rows
factors:
  - key: design.AB_mm
    values: [34.18, 44.18, 39.18]
  - key: design.BC_mm
    values: [63.8, 63.8, 40]
  - key: design.CD_mm
    values: [392, 392, 350]
  - key: patient.limb_load
    values: [true, true, true]
outputs: [peak_force_N, stroke_span_mm]
