# The study of the results fuzzers' seeds (tests/fuzz/fuzz_shard.c, fuzz_results.c): three
# cases of four frames in shards of two, every output stored (envelope per frame).
study: fuzz-seed
model: paper
task:
  turn: {from_deg: 0, to_deg: 30, duration_s: 0.3}
  rate_hz: 10
cockpit:
  knob_angle_deg: [-120, -90, -60]
store:
  envelope: frames
  shard_cases: 2
