study: b
model: corrected
cockpit:
  knob_angle_deg: {from: -90, to: -60}
  tilt_deg: {from: 20, to: 30}
sampling: {method: lhs, samples: 4}
optimize:
  variables: [knob_angle_deg]
