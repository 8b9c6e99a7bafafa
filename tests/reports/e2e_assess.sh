#!/usr/bin/env bash
# `armsweep assess` (docs/cli.md): one layout and one subject from a layout file with an
# assessment section: the report holds the assessment's fields (escaped), the verdict with its
# grade, and a signature block; every number of its tables is a value of the run's results and
# the md/csv forms hold the same tables (check_report.py); a second assess of the same file
# reuses its run; a swept study, a bad date and a missing -o are refused (exit 1, nothing
# written).
set -u
. "${ASW_ROOT:-.}/tests/common/e2e.sh"
need_py h5py
need_py html5lib python3-html5lib
cd "$T" || exit 1
cat > layout.yaml <<'YAML'
study: van-adaptation
model: corrected
task:
  turn: {from_deg: 0, to_deg: 180, duration_s: 8}
  rate_hz: 20
  steering: {mode: torque, torque_Nm: 1.5}
cockpit:
  knob_angle_deg: -60
  knob_height_mm: 70
subjects:
  - profile: c7_tetraplegia
assessment:
  person: "J. <b>Doe</b>"
  vehicle: VW Caddy, spinner knob
  assessor: A. Assessor
  date: 2026-12-18
  notes: right hand; tri-pin not tried
YAML
"$BIN" assess layout.yaml -o a.html > out.txt 2>&1; rc=$?
check $rc "assess writes the report (exit $rc): $(tail -c 200 out.txt)"
for f in md csv; do
  "$BIN" assess layout.yaml -o "a.$f" --format "$f" --run-dir a.html.run > /dev/null 2>&1
  check $? "assess --format $f"
done
$PY "$ROOT/tests/reports/check_report.py" a.html.run/results.h5 a.html a.md a.csv
check $? "the form: strict HTML, every number from the results, md and csv agree"
grep -q 'J. &lt;b&gt;Doe&lt;/b&gt;' a.html && ! grep -q '<b>Doe</b>' a.html
check $? "the assessment's fields are escaped"
grep -q 'id="signature"' a.html && grep -q 'class="signature"' a.html
check $? "a signature block"
grep -q 'id="assessment"' a.html && grep -q '2026-12-18' a.html && grep -q 'VW Caddy' a.html
check $? "the assessment's fields"
grep -Eq 'class="(green|amber|fail)">(GREEN|AMBER|RED)' a.html
check $? "the verdict's grade"
# The run is reused: a second assess computes nothing (the same results file).
before=$(sha256sum a.html.run/shards/*.h5 | sha256sum)
"$BIN" assess layout.yaml -o a.html > /dev/null 2>&1
[ "$(sha256sum a.html.run/shards/*.h5 | sha256sum)" = "$before" ]; check $? "a second assess reuses the run"
# Refusals.
sed 's/knob_angle_deg: -60/knob_angle_deg: [-90, -60]/' layout.yaml > swept.yaml
expect 1 "assess takes one layout" assess swept.yaml -o s.html
[ ! -e s.html ] && [ ! -e s.html.run ]; check $? "a swept study writes nothing"
sed 's/date: 2026-12-18/date: 2026-02-30/' layout.yaml > date.yaml
expect 1 "date.yaml:16:9: error: '/assessment/date': '2026-02-30' is not a date" assess date.yaml -o d.html
expect 1 "give a layout file and -o REPORT" assess layout.yaml
finish e2e_assess
