study: b
model: corrected
cockpit:
  knob_angle_deg: [-90, -60]
  knob_height_mm: [30, 50]
task:
  steering: {mode: torque, torque_Nm: [1, 2]}
optimize:
  variables: [torque_Nm]
