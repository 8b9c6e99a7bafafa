#!/usr/bin/env bash
# End-to-end check of `armsweep strength`, `armsweep calibrate` and the subject profiles on the
# command line (docs/strength.md, docs/calibration.md, docs/profiles.md): CSV columns and the
# limiting muscles, the shipped calibration verified against the model file and refused when a
# factor is changed, `case` and `strength` with a shipped profile and a profile file, and bad
# input refused with a message and exit 1 (2 for a missing file).
# Exit 0 pass, 77 skip, anything else fail. $ASW_BIN: the binary; $ASW_ROOT: the repository.
set -u
. "${ASW_ROOT:-.}/tests/common/e2e.sh"

# strength: one row per angle, the columns of docs/strength.md, limiting muscles at 1.
"$BIN" strength --action elbow_flexion --from 30 --to 90 --step 30 -o "$T/s.csv" >"$T/s.txt" ||
  no "strength exited $?"
[ "$(wc -l <"$T/s.csv")" -eq 4 ] || no "strength: $(wc -l <"$T/s.csv") lines, want 4"
head -1 "$T/s.csv" | grep -q '^elbow_flexion_deg,torque_Nm,passive_Nm,status,limiting,act_' ||
  no "strength: header $(head -c 80 "$T/s.csv")"
grep -q 'limited by .*biceps_brachii_long' "$T/s.txt" || no "strength: summary $(cat "$T/s.txt")"
$PY - "$T/s.csv" <<'EOF' || no "strength: limiting muscles not at activation 1"
import csv, sys
for r in csv.DictReader(open(sys.argv[1])):
    lim = [m for m in r["limiting"].split(";") if m]
    assert lim and r["status"] == "optimal", r["limiting"]
    assert all(abs(float(r["act_" + m]) - 1) < 1e-12 for m in lim), r
    assert float(r["torque_Nm"]) > 20, r["torque_Nm"]
EOF
# A subject by name weakens it; balancing every joint never adds strength.
"$BIN" strength --action elbow_flexion --from 90 --to 90 --subject c6_tetraplegia -o "$T/c6.csv" \
  >"$T/c6.txt" || no "strength --subject exited $?"
grep -q "subject 'c6_tetraplegia'" "$T/c6.txt" || no "strength --subject: $(cat "$T/c6.txt")"
"$BIN" strength --action elbow_flexion --from 90 --to 90 --balance all -o "$T/b.csv" >/dev/null ||
  no "strength --balance all exited $?"
$PY - "$T/s.csv" "$T/c6.csv" "$T/b.csv" <<'EOF' || no "strength: subject or balance"
import csv, sys
t90 = [float(r["torque_Nm"]) for r in csv.DictReader(open(sys.argv[1]))][-1]
c6 = float(next(csv.DictReader(open(sys.argv[2])))["torque_Nm"])
bal = float(next(csv.DictReader(open(sys.argv[3])))["torque_Nm"])
assert 0 < c6 < 0.5 * t90, (c6, t90)
assert bal <= t90 + 1e-9, (bal, t90)
EOF
# Bad input: exit 1 with the allowed values; a missing profile: exit 2.
"$BIN" strength --action elbow 2>"$T/e.txt"
[ $? -eq 1 ] && grep -q 'expected one of shoulder_flexion' "$T/e.txt" || no "strength --action elbow: $(cat "$T/e.txt")"
"$BIN" strength --action elbow_flexion --balance knee 2>"$T/e.txt"
[ $? -eq 1 ] && grep -q "unknown joint 'knee'" "$T/e.txt" || no "--balance knee: $(cat "$T/e.txt")"
"$BIN" strength --action elbow_flexion --subject c6_tetraplegia --model paper 2>"$T/e.txt"
[ $? -eq 1 ] || no "--subject with --model accepted"
"$BIN" case --subject no_such_profile -o "$T/x.csv" 2>"$T/e.txt"
[ $? -eq 2 ] && grep -q "cannot open" "$T/e.txt" || no "case --subject missing: $(cat "$T/e.txt")"
[ ! -e "$T/x.csv" ] || no "case --subject missing left an output"

# case with a profile file: its name, side and strength; the median capacity in the summary.
cat >"$T/mine.yaml" <<'EOF'
name: mine
side: right
strength:
  mmt: {groups: {elbow_extensor: 3}}
EOF
"$BIN" case --subject "$T/mine.yaml" --duration 2 --rate 20 --knob torque -o "$T/m.csv" >"$T/m.txt" ||
  no "case --subject FILE exited $?"
grep -q "subject 'mine', model 'corrected'" "$T/m.txt" || no "case summary: $(head -1 "$T/m.txt")"
grep -q "median steering capacity" "$T/m.txt" || no "case: no median capacity"
printf 'name: bad\nstrength:\n  isncsci: {level: C6, key_muscles: {C7: 4}}\n' >"$T/bad.yaml"
"$BIN" case --subject "$T/bad.yaml" 2>"$T/e.txt"
[ $? -eq 1 ] && grep -q "bad.yaml:3:.*key muscle C7 = 4 with motor level C6" "$T/e.txt" ||
  no "inconsistent ISNCSCI grades: $(cat "$T/e.txt")"

# calibrate: the shipped model is the fit; a changed factor is caught.
"$BIN" calibrate "$ROOT/engine/models/calibration/healthy-male.yaml" --check -o "$T/cal.csv" \
  >"$T/cal.txt" || no "calibrate --check exited $?"
grep -q 'inside mean +- SD: 13 of 13 fitted' "$T/cal.txt" || no "calibrate: $(tail -3 "$T/cal.txt")"
[ "$(wc -l <"$T/cal.csv")" -eq 18 ] || no "calibrate CSV: $(wc -l <"$T/cal.csv") lines"
sed 's/F0_scale: 0.6497 /F0_scale: 0.7000 /' "$ROOT/engine/models/corrected.yaml" >"$T/changed.yaml"
grep -q 'F0_scale: 0.7000' "$T/changed.yaml" || no "could not change a factor"
sed "s|^model: corrected|model: $T/changed.yaml|" \
  "$ROOT/engine/models/calibration/healthy-male.yaml" >"$T/cal2.yaml"
"$BIN" calibrate "$T/cal2.yaml" --check >"$T/cal2.txt" 2>&1
[ $? -eq 3 ] && grep -q "F0_scale 0.7000" "$T/cal2.txt" || no "calibrate --check missed a changed factor"

finish e2e_strength
