#!/usr/bin/env bash
# End-to-end checks of `armsweep muscles` (docs/cli.md): option errors exit 1 with a message,
# file errors exit 2, no half-written output is left, and the CSV agrees with an independent
# re-implementation of the kinematics (tests/validation/check_muscles_cli.py: lengths, and
# moment arms against central differences, for all seven joints of both shipped models).
# Exit 0 pass, 77 skip, anything else fail. $ASW_BIN: the binary, $ASW_ROOT: the repo root.
set -u
. "${ASW_ROOT:-.}/tests/common/e2e.sh"
expect 1 "--joint is required" muscles
expect 1 "expected one of elbow" muscles --joint knee
expect 1 "--step = 0 deg out of range" muscles --joint elbow --step 0
expect 1 "--step = -5 deg out of range" muscles --joint elbow --step -5
expect 1 "--from: expected a number" muscles --joint elbow --from abc
expect 1 "--to = 400 deg out of range" muscles --joint elbow --to 400
expect 1 "unknown key 'wrist'" muscles --joint elbow --pose wrist=10
expect 1 "elbow: expected a number of degrees" muscles --joint elbow --pose elbow=x
expect 1 "trailing ','" muscles --joint elbow --pose elbow=10,
expect 1 "unexpected argument 'extra'" muscles --joint elbow extra
expect 1 "unknown or incomplete option" muscles --joint elbow --bogus
expect 1 "at most 100000" muscles --joint elbow --from 0 --to 10 --step 1e-5
expect 1 "give both --stature and --mass" muscles --joint elbow --stature 1.8
expect 2 "cannot open" muscles --joint elbow --model "$T/nonexistent.yaml"
expect 2 "cannot write" muscles --joint elbow -o "$T/no/such/dir/x.csv"
# A good run writes the file via FILE.tmp and leaves no .tmp behind.
"$BIN" muscles --model corrected --joint elbow --step 10 -o "$T/e.csv" >/dev/null ||
  no "good run exited non-zero"
[ -e "$T/e.csv.tmp" ] && no "$T/e.csv.tmp left behind"
rows=$(wc -l <"$T/e.csv")
[ "$rows" -eq 16 ] || no "elbow 0..140 by 10 gave $rows lines, want 16"
head -n 1 "$T/e.csv" | grep -q '^elbow_flexion_deg,lnorm_coracobrachialis,' ||
  no "header $(head -c 80 "$T/e.csv")"
# Independent geometry check (needs python3 with numpy and PyYAML).
[ -x "$PY" ] || PY=$(command -v python3 || true)
if [ -n "$PY" ] && "$PY" -c 'import numpy, yaml' 2>/dev/null; then
  "$PY" "$ROOT/tests/validation/check_muscles_cli.py" "$BIN" "$ROOT" || no "check_muscles_cli.py"
else
  echo "e2e_muscles: python3 with numpy and yaml not found; geometry check skipped"
fi
finish e2e_muscles
