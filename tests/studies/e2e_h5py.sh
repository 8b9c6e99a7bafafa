#!/usr/bin/env bash
# A real third-party reader: Debian's h5py reads results.h5 (virtual datasets over the shards)
# and checks values and units against `armsweep case` run with the same parameters.
set -u
. "${ASW_ROOT:-.}/tests/common/e2e.sh"
need_py h5py
need_py numpy
"$BIN" run "$ROOT/tests/studies/h5py.yaml" -o "$T/out" -j 2 --quiet
rc=$?
[ "$rc" = 0 ] || [ "$rc" = 3 ] || { echo "FAIL: run exited $rc"; exit 1; }
csvs=()
for i in 0 1 2; do
  angle=$(( -120 + 30 * i ))
  "$BIN" case --model paper --from 0 --to 90 --duration 2 --rate 10 --knob-angle "$angle" \
    -o "$T/case$i.csv" > /dev/null
  csvs+=("$T/case$i.csv")
done
# Read from another working directory: the shards are found next to results.h5.
cd "$T" && $PY "$ROOT/tests/studies/check_h5py.py" "$T/out/results.h5" "${csvs[@]}"
