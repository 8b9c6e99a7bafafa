study: b
model: corrected
cockpit:
  knob_angle_deg: [-90, -60]
  knob_height_mm: [30, 50]
sampling:
  zip: [[knob_angle_deg, knob_height_mm]]
optimize:
  variables: [knob_angle_deg]
