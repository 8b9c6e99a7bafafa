# The study of tests/studies/e2e_optimize.sh: two subjects and three steering torques (six
# problems) over knob position and height, the default stages with smaller budgets: long
# enough (a few seconds) to be killed part way.
study: optimize-e2e
model: corrected
task:
  turn: {from_deg: 0, to_deg: 180, duration_s: 8}
  rate_hz: 100
  steering: {mode: torque, torque_Nm: [0.5, 1.0, 1.5]}
cockpit:
  knob_angle_deg: {from: -150, to: 0, step: 15}
  knob_height_mm: {from: 20, to: 100, step: 20}
subjects:
  - profile: reference
  - profile: c7_tetraplegia
store:
  envelope: none
optimize:
  objective: demand
  global: {algorithm: direct-l, max_evaluations: 60}
  local: {algorithm: bobyqa, max_evaluations: 40, starts: 2}
  seed: 3
