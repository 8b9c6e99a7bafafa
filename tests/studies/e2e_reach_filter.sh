#!/usr/bin/env bash
# The reach filter and the cockpit clearance of a study run (geometry: in the study file,
# docs/study-format.md): tests/studies/reach.yaml has one wheel out of reach (2000 mm forward)
# and the default one; h5py checks the per-case datasets, `armsweep info` the count of filtered
# cases. A variant with run_filtered: true and no mesh runs the filtered case anyway and stores
# no clearance datasets.
set -u
. "${ASW_ROOT:-.}/tests/common/e2e.sh"
need_py h5py
need_py numpy

run_study "$ROOT/tests/studies/reach.yaml" "$T/out"
# Exit 3: complete with failed cases (the filtered one is "knob out of reach").
[ "$rc" = 3 ] || fail "run exited $rc, expected 3"
$PY - "$T/out/results.h5" <<'PYEOF' || fail "results of reach.yaml"
import sys, math, h5py
f = h5py.File(sys.argv[1], "r")
cx = list(f["/cases/center_x_mm"][:])
far, near = cx.index(2000.0), cx.index(400.0)
st = f["/cases/status"][:]
filt = f["/cases/reach_filtered"][:]
share = f["/metrics/reach_share"][:]
nfr = f["/cases/n_frames"][:]
clr = f["/metrics/clearance_min_mm"][:]
clr_th = f["/metrics/clearance_min_theta_deg"][:]
assert f["/metrics/reach_share"].attrs["units"] in (b"1", "1")
assert f["/metrics/clearance_min_mm"].attrs["units"] in (b"mm", "mm")
assert f["/cases/reach_filtered"].dtype == "u1", f["/cases/reach_filtered"].dtype
# Out of reach: filtered, not run.
assert filt[far] == 1 and st[far] == 4, (filt[far], st[far])
assert share[far] < 1, share[far]
assert f["/cases/status_frame"][far] == 0, f["/cases/status_frame"][far]
assert nfr[far] == 0 and math.isnan(f["/metrics/H_peak"][far]) and math.isnan(clr[far])
# In reach: run, clear of the default cockpit.
assert filt[near] == 0 and share[near] == 1.0, (filt[near], share[near])
assert st[near] in (1, 2, 3), st[near]
assert nfr[near] == 11, nfr[near]
assert math.isfinite(clr[near]) and clr[near] > 0, clr[near]
assert 0 <= clr_th[near] <= 60, clr_th[near]
assert (f["/cases/flags"][near] & 32) == 0
print("reach.yaml: filtered case %d (share %.2f), case %d in reach, clearance %.1f mm at %.0f deg"
      % (far, share[far], near, clr[near], clr_th[near]))
PYEOF
"$BIN" info "$T/out" > "$T/info.txt" 2>&1 || fail "info exited $?"
grep -q "filtered by reach *1 " "$T/info.txt" || { cat "$T/info.txt"; fail "info: no filtered count"; }
grep -Eq '"filtered_by_reach":[[:space:]]*1,' "$T/out/run_status.json" || fail "run_status.json: no filtered count"
"$BIN" info --verify "$T/out" > /dev/null 2>&1 || fail "info --verify failed (CRC)"

# run_filtered: true, no cockpit mesh: the far case is run (its frames out of reach), the share
# still stored, no clearance datasets.
sed -e 's/^  cockpit_mesh:.*$/  run_filtered: true/' "$ROOT/tests/studies/reach.yaml" > "$T/run_all.yaml"
run_study "$T/run_all.yaml" "$T/all"
[ "$rc" = 0 ] || [ "$rc" = 3 ] || fail "run_filtered run exited $rc"
$PY - "$T/all/results.h5" <<'PYEOF' || fail "results with run_filtered"
import sys, h5py
f = h5py.File(sys.argv[1], "r")
cx = list(f["/cases/center_x_mm"][:])
far = cx.index(2000.0)
assert list(f["/cases/reach_filtered"][:]) == [0, 0]
assert f["/metrics/reach_share"][far] < 1
assert f["/cases/n_frames"][far] == 11, f["/cases/n_frames"][far]
assert "clearance_min_mm" not in f["/metrics"], list(f["/metrics"])
print("run_filtered: the out-of-reach case was run; no clearance without a mesh")
PYEOF
grep -q "filtered by reach" <("$BIN" info "$T/all") && fail "info counts filtered cases with run_filtered"
echo "reach filter: filtered and reachable cases, clearance and counts as documented"
