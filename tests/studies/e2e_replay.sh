#!/usr/bin/env bash
# `armsweep case --run OUT --case N` (docs/cli.md): a case of a run computed again from the
# run's own study equals its stored record bit for bit, for cases of every subject and of
# several shards, with an envelope per frame and the capacity at mean - 1 SD stored; its CSV
# is the case's frames. A model changed since the run is caught (exit 3, the datasets named);
# bad use is refused (exit 1, nothing written; no output inside the run directory).
set -u
. "${ASW_ROOT:-.}/tests/common/e2e.sh"
cd "$T" || exit 1
cp "$ROOT/engine/models/paper.yaml" m.yaml
cat > s.yaml <<'YAML'
study: replay
model: ./m.yaml
task:
  turn: {from_deg: 0, to_deg: 90, duration_s: 3}
  rate_hz: 10
  steering: {mode: torque, torque_Nm: [0.5, 2.0]}
cockpit:
  knob_angle_deg: [-120, -90, -60]
subjects:
  - name: reference
    strength: {sd: 0.2}
  - name: weak_wrist
    strength: {groups: {wrist_flexor: 0.3, wrist_extensor: 0.3}, sd: 0}
store:
  envelope: frames
  shard_cases: 4
YAML
run_study s.yaml R
[ "$rc" = 0 ] || [ "$rc" = 3 ]; check $? "the run (exit $rc)"
for n in 0 5 7 11; do
  "$BIN" case --run R --case "$n" -o "c$n.csv" > "c$n.txt" 2>&1; rc=$?
  { [ "$rc" = 0 ] || [ "$rc" = 3 ]; } && grep -q "replay: case $n of R/shards/shard_00000$((n / 4)).h5 equals its stored record bit for bit" "c$n.txt"
  check $? "case $n replayed bit for bit (exit $rc): $(grep replay "c$n.txt")"
  [ "$(wc -l < "c$n.csv")" = 32 ]; check $? "case $n: a header and 31 frames in its CSV"
done
# Every per-case dataset of the run was compared (the manifest's columns).
ncol=$($PY -c "import json; print(len(json.load(open('R/manifest.json'))['outputs']))")
grep -q "($ncol datasets" c0.txt; check $? "the whole record compared: $(grep -o '([0-9]* datasets' c0.txt), the run has $ncol"

# A model file changed after the run: the replay differs, says where, exit 3.
sed -i 's/^    F0_N: 63$/    F0_N: 126/' m.yaml
"$BIN" case --run R --case 0 -o changed.csv > changed.txt 2>&1; rc=$?
[ "$rc" = 3 ] && grep -q "differs from its stored record" changed.txt; check $? "a changed model: exit 3 ($rc): $(grep -o 'differs.*' changed.txt | head -c 200)"

expect 1 "no case 12" case --run R --case 12
expect 1 "go together" case --run R
expect 1 "no other case options" case --run R --case 1 --tilt 30
expect 1 "inside the run directory" case --run R --case 1 -o R/x.csv
[ ! -e R/x.csv ] && [ ! -e R/x.csv.tmp ]; check $? "nothing written inside the run"
expect 2 "manifest" case --run nowhere --case 0
# A damaged shard is not read: exit 2, naming it.
printf 'x' >> R/shards/shard_000001.h5
expect 2 "shard_000001.h5" case --run R --case 5
finish e2e_replay
