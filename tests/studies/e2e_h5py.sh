#!/usr/bin/env bash
# A real third-party reader: Debian's h5py reads results.h5 (virtual datasets over the shards)
# and checks values and units against `armsweep case` run with the same parameters.
set -u
. "${ASW_ROOT:-.}/tests/common/e2e.sh"
need_py h5py
need_py numpy
run_study "$ROOT/tests/studies/h5py.yaml" "$T/out"
[ "$rc" = 0 ] || [ "$rc" = 3 ] || { echo "FAIL: run exited $rc"; exit 1; }
csvs=()
for i in 0 1 2; do
  angle=$(( -120 + 30 * i ))
  "$BIN" case --model paper --from 0 --to 90 --duration 2 --rate 10 --knob-angle "$angle" \
    -o "$T/case$i.csv" > /dev/null
  csvs+=("$T/case$i.csv")
done
# Read from another working directory: the shards are found next to results.h5.
( cd "$T" && $PY "$ROOT/tests/studies/check_h5py.py" "$T/out/results.h5" "${csvs[@]}" )
[ $? = 0 ] || { echo "FAIL: check_h5py.py"; exit 1; }

# Every dataset has `units` and `long_name`, the string datasets too (docs/hdf5.md).
$PY - "$T/out/results.h5" <<'PYEOF' || { echo "FAIL: units on every dataset"; exit 1; }
import sys, h5py
f = h5py.File(sys.argv[1], "r")
missing = []
def visit(name, obj):
    if isinstance(obj, h5py.Dataset) and not ("units" in obj.attrs and "long_name" in obj.attrs):
        missing.append(name)
f.visititems(visit)
assert not missing, "without units or long_name: %s" % missing
assert f["/muscle"].attrs["units"] == "" and f["/study/spec_yaml"].attrs["units"] == ""
print("units and long_name on every dataset, strings included")
PYEOF

# The Python example of docs/hdf5.md, as written there, on this run (pandas from Debian).
need_py pandas python3-pandas
awk '/^Reading it:/ {f = 1} f && /^```python/ {p = 1; next} p && /^```/ {exit} p' \
  "$ROOT/docs/hdf5.md" | sed "s|OUT/results.h5|$T/out/results.h5|" > "$T/example.py"
grep -q 'pd.DataFrame' "$T/example.py" || { echo "FAIL: no example found in docs/hdf5.md"; exit 1; }
cat >> "$T/example.py" <<'PYEOF'
assert len(table) == 3 and "frames converged" in table.columns and "status" in table.columns
assert env.shape == (f["/envelope/activation"].shape[1],)
print("docs/hdf5.md example: %d cases x %d columns" % table.shape)
PYEOF
$PY "$T/example.py" || { echo "FAIL: the docs/hdf5.md example"; exit 1; }
