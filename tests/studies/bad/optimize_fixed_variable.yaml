study: b
model: corrected
cockpit:
  knob_angle_deg: [-90, -60]
  knob_height_mm: [30, 50]
optimize:
  variables: [tilt_deg]
