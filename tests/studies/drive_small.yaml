# 2 variants on a drive: the sized drive against the small one on the tiny
# session with the limb load (the summary's drive columns, issue 14).
study: drive small
base: tiny_base.yaml
factors:
  - key: device.drive
    values: [ec22_ball, ec22_small]
  - key: patient.limb_load
    values: [true]
outputs: [peak_force_N, peak_winding_temp_C]
