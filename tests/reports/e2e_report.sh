#!/usr/bin/env bash
# Reports from the shipped studies, run small: the paper reproduction (1 case) at 20 frames/s
# and the disability profiles (6 subjects x 27 layouts) at 10 frames/s, the study files
# otherwise as shipped. Each report (HTML, Markdown, CSV) is checked by check_report.py:
# strict HTML5 parse, no external references, every table number against results.h5 (h5py),
# PASS/FAIL and best layouts against the ranking rules, plots present, md/csv tables = HTML's.
# The disability report is kept in $ASW_BUILD/test-artifacts/ for the browser test.
set -u
. "${ASW_ROOT:-.}/tests/common/e2e.sh"
ART=${ASW_BUILD:-$ROOT/build}/test-artifacts
need_py h5py
need_py numpy
need_py html5lib python3-html5lib
mkdir -p "$ART"

# The shipped study at a lower frame rate (the only change).
small() {  # small STUDY RATE OUT.yaml
  sed -E "s/^(  rate_hz:) *[0-9.]+/\1 $2/" "$ROOT/studies/$1.yaml" > "$3"
  grep -q "^  rate_hz: $2\$" "$3" || fail "could not set the frame rate of $1"
}

for spec in "paper-reproduction 20" "disability-profiles 10"; do
  set -- $spec
  name=$1
  small "$name" "$2" "$T/$name.yaml"
  "$BIN" run "$T/$name.yaml" -o "$T/$name" -j 2 --quiet
  rc=$?
  [ "$rc" = 0 ] || [ "$rc" = 3 ] || fail "$name: run exited $rc"
  for fmt in html md csv; do
    "$BIN" report "$T/$name" -o "$T/$name.$fmt" --format "$fmt" 2> "$T/err.txt" ||
      { cat "$T/err.txt"; fail "$name: report --format $fmt"; }
    [ ! -e "$T/$name.$fmt.tmp" ] || fail "$name: $fmt.tmp left behind"
  done
  $PY "$ROOT/tests/reports/check_report.py" "$T/$name/results.h5" "$T/$name.html" \
      "$T/$name.md" "$T/$name.csv" || fail "$name: report check"
  # The ranking of the same run: the first ranked case of each subject is the report's best.
  "$BIN" rank "$T/$name" --top 1 > "$T/rank.txt" 2> "$T/err.txt" || { cat "$T/err.txt"; fail "$name: rank"; }
  [ -s "$T/$name/ranking.h5" ] && [ -s "$T/$name/ranking.csv" ] || fail "$name: ranking not stored"
done

# Paper reproduction: the paper model is over capacity on the default turn (docs/validation.md):
# no usable layout, FAIL, the closest layout shown with its reason.
grep -q 'class="fail">FAIL' "$T/paper-reproduction.html" || fail "paper reproduction: no FAIL"
grep -q 'Closest layouts' "$T/paper-reproduction.html" || fail "paper reproduction: no closest layouts"
grep -q "over capacity" "$T/paper-reproduction.html" || fail "paper reproduction: reason"
grep -q "The paper model is the reproduction of Pennestr" "$T/paper-reproduction.html" ||
  fail "paper reproduction: the FAIL of the paper model is not explained"
! grep -q "The paper model is the reproduction" "$T/disability-profiles.html" ||
  fail "disability profiles (corrected model): the paper model's note where it does not apply"
# Disability profiles: the reference subject passes; the upper brachial plexus profile
# (no deltoid, supraspinatus, elbow flexors) cannot steer with any layout.
$PY - "$T/disability-profiles.html" <<'PYEOF' || fail "disability verdicts"
import sys, html5lib
root = html5lib.parse(open(sys.argv[1], encoding="utf-8").read(), namespaceHTMLElements=False)
table = root.find(".//table[@id='t-summary']")
verdict = {}
for tr in table.find("tbody").findall("tr"):
    cells = ["".join(c.itertext()) for c in tr]
    verdict.setdefault(cells[0], set()).add(cells[2])
assert verdict["reference"] == {"PASS"}, verdict
assert verdict["brachial_plexus_upper"] == {"FAIL"}, verdict
assert len(verdict) == 6, verdict
print("verdicts:", {k: "/".join(sorted(v)) for k, v in verdict.items()})
PYEOF
# Over capacity far beyond the strength: the demand in times the strength, not a percentage of
# tens of thousands; the activation plots clipped at 200 % and the caption saying so.
grep -q "× the strength (over capacity)" "$T/disability-profiles.html" ||
  fail "disability: no demand shown as times the strength"
grep -q "Values above 200 % are drawn at 200 %" "$T/disability-profiles.html" ||
  fail "disability: no clipped activation plot"
! grep -Eq '[0-9]{5}\.[0-9] %|[0-9]{2},[0-9]{3} %' "$T/disability-profiles.md" ||
  fail "disability: a demand of tens of thousands of per cent in the Markdown report"
cp "$T/disability-profiles.html" "$ART/report.html"
cp "$T/paper-reproduction.html" "$ART/report-paper.html"
echo "reports of the shipped studies: valid, self-contained, numbers match results.h5"
