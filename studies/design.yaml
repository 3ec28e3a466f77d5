# A design study (issue 14): the actuator's base O moved by -10, 0, +10 mm in
# x and in y and the rocker arm AB shortened or lengthened by 5 mm (the
# shipped design is the middle of the grid: O (6.62, -257.91) mm, AB
# 39.18 mm), for the base session's patient walking at 2 km/h: 27 variants.
# A longer AB needs less force for the same knee torque and more stroke;
# moving O down uses more of the stroke, up less.  design: keys are at the
# reference height (sessions/README.md, "design").
study: design
base: design_base.yaml
factors:
  - key: design.O_x_mm
    values: [-3.38, 6.62, 16.62]
  - key: design.O_y_mm
    values: [-267.91, -257.91, -247.91]
  - key: design.AB_mm
    values: [34.18, 39.18, 44.18]
outputs: [peak_force_N, margin_N, stroke_min_mm, stroke_max_mm, stroke_span_mm]
