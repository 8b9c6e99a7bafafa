#!/usr/bin/env bash
# `armsweep rank` and `armsweep report` on a hand-made results file (tests/reports/mk_results.py,
# h5py, docs/hdf5.md): ranking order, tie-breaker and exclusions in the CSV; the stored
# ranking.h5 of a run directory; messages and exit codes for bad input (docs/cli.md). The
# hand-made file has a case not run: it is read with --partial, which every output states.
set -u
. "${ASW_ROOT:-.}/tests/common/e2e.sh"
need_py h5py
need_py numpy
$PY "$ROOT/tests/reports/mk_results.py" "$T/hand.h5" || fail "mk_results.py"

# Exit code and message of one command: expect CODE PATTERN -- ARGS...
expect() {
  local code=$1 pat=$2; shift 3
  "$BIN" "$@" > "$T/out.txt" 2> "$T/err.txt"
  local rc=$?
  [ "$rc" = "$code" ] || { cat "$T/err.txt"; fail "'$*' exited $rc, expected $code"; }
  [ -z "$pat" ] || grep -q -- "$pat" "$T/err.txt" "$T/out.txt" || { cat "$T/err.txt"; fail "'$*': no '$pat' in the message"; }
}

# Incomplete results are refused unless --partial; a partial reading says so first, and in
# every verdict (the table's subject lines and rows, every CSV row).
expect 2 "incomplete: 1 of 7 cases not run.*--partial" -- rank "$T/hand.h5" -o "$T/rank.csv"
[ ! -e "$T/rank.csv" ] || fail "a refused rank wrote its CSV"
expect 2 "incomplete.*--partial" -- report "$T/hand.h5" -o "$T/r.html"
expect 0 "" -- rank "$T/hand.h5" -o "$T/rank.csv" --partial
head -n 1 "$T/out.txt" | grep -q '^PARTIAL READING of .*hand.h5: 6 of 7 cases' || fail "rank --partial: first line: $(head -n 1 "$T/out.txt")"
grep '^subject ' "$T/out.txt" | grep -vq 'PARTIAL READING' && fail "a subject line without the partial note"
head -n 1 "$T/rank.csv" | grep -q '^# PARTIAL READING' || fail "CSV: first line: $(head -n 1 "$T/rank.csv")"
[ "$(grep -v '^#' "$T/rank.csv" | tail -n +2 | grep -vc 'partial reading')" = 0 ] || fail "a CSV row without the partial note"
sed -i '/^#/d' "$T/rank.csv"
# Order: 4 (15 %, joint limit exceeded but ranked), 1 (25.0 %, margin 2), 0 (25.0 %, margin 1);
# apart: 2 (knob out of reach), 3 (over capacity); 6 (not run) last.
got=$(awk -F, 'NR > 1 && $1 == "ref" {print $3 ":" $2 ":" $(NF-2)}' "$T/rank.csv" | tr '\n' ' ')
want="4:1: 1:2: 0:3:capacity-margin 2:: 3:: "
[ "$got" = "$want" ] || fail "ref order '$got', expected '$want'"
grep -q '^ref,,2,.*knob out of reach from 60 deg on (2 of 6 frames)' "$T/rank.csv" || fail "reach reason"
grep -q '^ref,,3,.*over capacity: peak demand 130.0 % at 91 deg' "$T/rank.csv" || fail "capacity reason"
tail -n 1 "$T/rank.csv" | grep -q '^,,6,.*not run yet' || fail "not-run case last"
grep -q 'tie on demand, ordered by capacity-margin' "$T/out.txt" || fail "tie note in the table"
# Other keys, one subject.
expect 0 "" -- rank "$T/hand.h5" --by H --subject ref --top 2 -o "$T/h.csv" --partial
got=$(grep -v '^#' "$T/h.csv" | awk -F, 'NR > 1 && $2 != "" {print $3}' | tr '\n' ' ')
[ "$got" = "0 1 4 " ] || fail "by H: '$got'"
grep -q "1 more" "$T/out.txt" || fail "--top 2 hides the third"
expect 0 "" -- rank "$T/hand.h5" --by capacity-margin --no-store -o "$T/m.csv" --partial
got=$(grep -v '^#' "$T/m.csv" | awk -F, 'NR > 1 && $1 == "ref" && $2 != "" {print $3}' | tr '\n' ' ')
[ "$got" = "1 0 4 " ] || fail "by capacity-margin: '$got'"

# Bad input: usage/input errors exit 1, unreadable files exit 2; no output left behind.
expect 1 "unknown --by 'speed'" -- rank "$T/hand.h5" --by speed --partial
expect 1 "no subject 'nobody'.*subjects: ref, weak" -- rank "$T/hand.h5" --subject nobody --partial
expect 1 "no clearance metric" -- rank "$T/hand.h5" --by clearance --partial
expect 1 "--top expects a count" -- rank "$T/hand.h5" --top -3 --partial
expect 1 "no results given" -- rank
expect 2 "cannot read" -- rank "$T/missing.h5"
printf 'not an HDF5 file\n' > "$T/corrupt.h5"
expect 2 "not an HDF5 file" -- rank "$T/corrupt.h5"
$PY -c "import h5py; h5py.File('$T/other.h5', 'w').attrs['x'] = 1"
expect 1 "not an armsweep results file" -- rank "$T/other.h5"
expect 1 "no output file" -- report "$T/hand.h5"
expect 1 "unknown --format" -- report "$T/hand.h5" -o "$T/r.txt" --format pdf
expect 1 "no subject 'nobody'" -- report "$T/hand.h5" -o "$T/r.html" --subject nobody --partial
expect 2 "cannot read" -- report "$T/missing" -o "$T/r.html"
expect 2 "cannot write" -- report "$T/hand.h5" -o "$T/no/such/dir/r.html" --partial
expect 2 "cannot write" -- rank "$T/hand.h5" -o "$T/no/such/dir/r.csv" --partial
[ ! -e "$T/r.html" ] && [ ! -e "$T/r.html.tmp" ] || fail "a failed report left a file"
expect 0 "" -- report "$T/hand.h5" -o "$T/r.html" --partial
[ -s "$T/r.html" ] && [ ! -e "$T/r.html.tmp" ] || fail "report not renamed into place"

# A run directory (a real run, checked against its records): ranking.csv and ranking.h5 next
# to results.h5 (which is not modified); the stored order is the CSV's.
"$BIN" run "$ROOT/tests/studies/kill.yaml" -o "$T/run" -j 2 --quiet
rc=$?; [ "$rc" = 0 ] || [ "$rc" = 3 ] || fail "run exited $rc"
sum=$(sha256sum < "$T/run/results.h5")
expect 0 "" -- rank "$T/run"
[ "$(sha256sum < "$T/run/results.h5")" = "$sum" ] || fail "results.h5 was modified"
[ -s "$T/run/ranking.csv" ] || fail "no OUT/ranking.csv"
head -n 1 "$T/out.txt" | grep -q '^study kill-resume: 240 cases' || fail "a complete run reads as complete: $(head -n 1 "$T/out.txt")"
$PY - "$T/run/ranking.h5" "$T/run/ranking.csv" <<'PYEOF' || fail "ranking.h5"
import csv, sys, h5py
f = h5py.File(sys.argv[1], "r")
assert f.attrs["format_name"] == "armsweep-ranking"
order = list(f["/by_demand/order"][:])
assert sorted(order) == list(range(240)), "order is a permutation of the cases"
rows = [int(r["case"]) for r in csv.DictReader(open(sys.argv[2]))]
assert rows == order, "the CSV lists the cases in the stored order"
assert list(f["/by_demand/tie_chain"].asstr()[:])[:2] == ["demand", "capacity-margin"]
assert "by_H" in f and "by_reaction" in f and "by_capacity_margin" in f and "by_clearance" not in f
print("ranking.h5: order (the CSV's) and tie chain as expected")
PYEOF
echo "rank: order, ties, exclusions, stored ranking and bad input as documented"
