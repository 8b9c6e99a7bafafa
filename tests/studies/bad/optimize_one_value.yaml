study: b
model: corrected
cockpit:
  knob_angle_deg: [-90, -60]
  knob_height_mm: [50]
optimize:
  variables: [knob_angle_deg, knob_height_mm]
