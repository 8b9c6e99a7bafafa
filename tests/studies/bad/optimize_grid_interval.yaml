study: b
model: corrected
cockpit:
  knob_angle_deg: {from: -90, to: -60}
sampling: {method: lhs, samples: 4}
optimize:
  on_grid: true
