#!/usr/bin/env bash
# The cost of starting a run does not grow with the study (docs/hdf5.md, "Results index"):
# a five-line study of 10^9 cases (1,953,125 shards) passes `check`, which prints the run's
# estimate and that `run` refuses it; `run --limit 2` finishes in seconds under 200 MB (GNU
# time measures the peak resident memory) with a small results.h5 that h5py reads; a run over
# the limits is refused before anything is written, unless --yes; run_limits raise the limits.
# Exit 0 pass, 77 skip, else fail.
set -u
. "${ASW_ROOT:-.}/tests/common/e2e.sh"
need_py h5py
[ -x /usr/bin/time ] || { echo "skip: no /usr/bin/time (Debian package time)"; exit 77; }

cat > "$T/big.yaml" <<'EOF'
study: big
cockpit:
  knob_angle_deg: {from: -180, to: 180, count: 1000}
  tilt_deg: {from: 0, to: 45, count: 1000}
  radius_mm: {from: 150, to: 250, count: 1000}
EOF

"$BIN" check "$T/big.yaml" > "$T/check.txt"; rc=$?
[ "$rc" = 0 ]; check $? "check of 10^9 cases exits 0 ($rc)"
grep -q "estimate: 1000000000 cases in 1953125 shards of 512" "$T/check.txt"; check $? "check: cases and shards"
grep -q "^    time .* on .* timed" "$T/check.txt" && grep -q "^    disk " "$T/check.txt" &&
  grep -q "^    memory " "$T/check.txt"; check $? "check: time, disk and memory"
grep -q "armsweep run refuses it without --yes" "$T/check.txt"; check $? "check: says run refuses it"

# --limit 2: seconds and under 200 MB (before, it grew by about 200 MB/s building an index over
# every shard and had not started a case after two minutes).
# (time inside timeout: a run killed at the timeout leaves no measurement, and fails.)
timeout -s KILL 60 /usr/bin/time -v -o "$T/time.txt" "$BIN" run "$T/big.yaml" -o "$T/out" \
  --limit 2 -j 2 --quiet; rc=$?
[ "$rc" = 0 ]; check $? "run --limit 2 exits 0 within 60 s ($rc)"
secs=$(awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, a, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + a[i]; print s}' "$T/time.txt")
kb=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$T/time.txt")
echo "run --limit 2 of 10^9 cases: ${secs:-?} s, ${kb:-?} kB peak"
awk -v s="${secs:-999}" 'BEGIN { exit !(s < 20) }'; check $? "finishes in under 20 s (${secs:-?} s)"
# Under AddressSanitizer (its shadow memory and allocator quarantine count in the resident set)
# the bound is twice as large.
limit=204800; grep -qa __asan_init "$BIN" && limit=409600
[ "${kb:-999999}" -lt "$limit" ]; check $? "peak memory under $((limit / 1024)) MB (${kb:-?} kB)"
size=$(stat -c %s "$T/out/results.h5" 2>/dev/null || echo 0)
[ "$size" -gt 0 ] && [ "$size" -lt 1000000 ]; check $? "results.h5 is small ($size bytes)"
$PY - "$T/out/results.h5" <<'PYEOF'; check $? "h5py reads results.h5: 10^9 cases, 2 done, the rest not run"
import sys, h5py
f = h5py.File(sys.argv[1], "r")
st = f["/cases/status"]
assert st.shape == (10**9,), st.shape
assert (st[0:2] > 0).all() and (st[2:600] == 0).all(), st[0:4]
assert f.attrs["n_done"] == 2 and f.attrs["n_shards"] == 1953125
PYEOF
"$BIN" info "$T/out" > "$T/info.txt"; check $? "info of the --limit run"
grep -q "2 of 1000000000 cases" "$T/info.txt"; check $? "info counts the two cases"

# The whole study is refused before anything is written (exit 1), unless --yes.
"$BIN" run "$T/big.yaml" -o "$T/whole" --quiet 2> "$T/err.txt"; rc=$?
[ "$rc" = 1 ] && grep -q "not started: .*--yes" "$T/err.txt"; check $? "run over the limits refused (exit $rc): $(head -c 200 "$T/err.txt")"
[ ! -e "$T/whole" ]; check $? "the refused run wrote nothing"
timeout --preserve-status -s INT 4 "$BIN" run "$T/big.yaml" -o "$T/yes" --quiet --yes -j 1 2> "$T/err.txt"; rc=$?
[ "$rc" = 130 ]; check $? "--yes starts it (stopped by SIGINT: exit $rc)"
# run_limits raise the time and disk limits, not the free space of the disk.
{ cat "$T/big.yaml"; printf 'run_limits: {time_h: 1000000, disk_GB: 1000000000}\n'; } > "$T/raised.yaml"
"$BIN" run "$T/raised.yaml" -o "$T/raised" --quiet 2> "$T/err.txt"; rc=$?
[ "$rc" = 1 ] && grep -q "free in" "$T/err.txt"; check $? "run_limits: the free space still counts (exit $rc): $(head -c 200 "$T/err.txt")"
sed 's/count: 1000}/count: 2}/' "$T/big.yaml" > "$T/small.yaml"
{ cat "$T/small.yaml"; printf 'run_limits: {time_h: 0.000001}\n'; } > "$T/tight.yaml"
"$BIN" run "$T/tight.yaml" -o "$T/tight" --quiet 2> "$T/err.txt"; rc=$?
[ "$rc" = 1 ] && grep -q "limit of" "$T/err.txt"; check $? "run_limits lower the time limit (exit $rc)"
"$BIN" run "$T/small.yaml" -o "$T/small" --quiet; rc=$?
[ "$rc" = 0 ] || [ "$rc" = 3 ]; check $? "within the limits: runs (exit $rc)"

echo "e2e_scale: $fails failure(s)"
[ "$fails" = 0 ]
