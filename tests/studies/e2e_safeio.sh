#!/usr/bin/env bash
# End-to-end tests of how armsweep writes its files (docs/cli.md, "Output files"):
#  - a symbolic link planted at every output path and temporary path leaves its target
#    untouched, and the command either writes a real file or refuses with a message;
#  - no command writes over one of its own inputs;
#  - names from the user's files are escaped in CSV (spreadsheet formulas) and Markdown (raw
#    HTML), and recorded command lines and the resume hint are shell-quoted.
# Exit 0 pass, 77 skip, else fail.
set -u
. "${ASW_ROOT:-.}/tests/common/e2e.sh"
need_py h5py
cd "$T" || exit 1

cat > s.yaml <<'EOF'
study: safeio-test
description: "<script>alert(1)</script> *bold* [link](http://x)"
model: paper
task:
  turn: {from_deg: 0, to_deg: 90, duration_s: 1}
  rate_hz: 10
cockpit:
  knob_angle_deg: [-120, -90]
subjects:
  - name: "=HYPERLINK(\"http://x\",\"y\")"
    description: "<img src=x onerror=alert(1)> _em_"
  - name: "@SUM(1+1)"
store:
  shard_cases: 1
EOF

# plant NAME: a symbolic link NAME -> a victim file of its own; victim_ok NAME: unchanged.
plant() { rm -f "$1"; printf 'VICTIM %s\n' "$1" > "$T/victim.$(basename "$1")"; ln -s "$T/victim.$(basename "$1")" "$1"; }
victim_ok() { [ "$(cat "$T/victim.$(basename "$1")")" = "VICTIM $1" ]; }
# real NAME: a regular file, not a link.
real() { [ -f "$1" ] && [ ! -L "$1" ]; }

# 1. run: a first run, then every file of the run directory planted before a resume.
"$BIN" run s.yaml -o R --quiet; check $? "run completes"
for f in R/results.h5.tmp R/run_status.json.tmp R/shards/shard_000000.h5.tmp; do plant "$f"; done
rm -f R/shards/shard_000001.h5  # recomputed: its tmp name is planted after the scan removes it
"$BIN" run --resume R --quiet 2> res.err; rc=$?
[ "$rc" = 0 ]; check $? "resume with planted tmp links completes (exit $rc: $(head -c 200 res.err))"
for f in R/results.h5.tmp R/run_status.json.tmp R/shards/shard_000000.h5.tmp; do
  victim_ok "$f"; check $? "$f: the link's target is untouched"
done
real R/results.h5 && real R/run_status.json && real R/shards/shard_000001.h5
check $? "results.h5, run_status.json and the recomputed shard are real files"
plant R/run_status.json
plant R/results.h5
"$BIN" run --resume R --quiet; check $? "resume with results.h5 and run_status.json planted"
victim_ok R/run_status.json && victim_ok R/results.h5; check $? "final-name links: targets untouched"
real R/run_status.json && real R/results.h5; check $? "final-name links replaced by real files"
# sessions.jsonl is appended to: a link there is refused, never followed.
mv R/sessions.jsonl sessions.keep; plant R/sessions.jsonl
"$BIN" run --resume R --quiet 2> sess.err; rc=$?
[ "$rc" = 2 ] && grep -q "sessions.jsonl': it is a symbolic link" sess.err
check $? "a link at sessions.jsonl is refused (exit $rc: $(head -c 200 sess.err))"
victim_ok R/sessions.jsonl; check $? "sessions.jsonl link: target untouched"
rm R/sessions.jsonl; mv sessions.keep R/sessions.jsonl
# manifest.json.tmp is written when a changed study is continued with --force.
sed 's/rate_hz: 10/rate_hz: 10 # edited/' s.yaml > s2.yaml
plant R/manifest.json.tmp
"$BIN" run s2.yaml -o R --force --quiet; check $? "--force with a planted manifest.json.tmp"
victim_ok R/manifest.json.tmp; check $? "manifest.json.tmp link: target untouched"
real R/manifest.json; check $? "manifest.json is a real file"
# A new run into a directory holding only a planted link is refused (not a run directory).
mkdir N; plant N/results.h5.tmp
"$BIN" run s.yaml -o N --quiet 2> n.err; rc=$?
[ "$rc" = 1 ] && victim_ok N/results.h5.tmp; check $? "a new run next to a planted link refuses (exit $rc)"

# 2. rank, report, pack: planted tmp names and final names.
plant R/ranking.csv.tmp; plant R/ranking.h5.tmp
"$BIN" rank R > /dev/null 2> rank.err; check $? "rank with planted ranking tmps"
victim_ok R/ranking.csv.tmp && victim_ok R/ranking.h5.tmp; check $? "ranking tmp links: targets untouched"
real R/ranking.csv && real R/ranking.h5; check $? "ranking.csv and ranking.h5 are real files"
plant out.csv.tmp
"$BIN" rank R -o out.csv --no-store > /dev/null; check $? "rank -o with a planted tmp"
victim_ok out.csv.tmp && real out.csv; check $? "rank -o: target untouched, real file written"
plant rep.html.tmp
"$BIN" report R -o rep.html 2> /dev/null; check $? "report with a planted rep.html.tmp"
victim_ok rep.html.tmp && real rep.html; check $? "report: target untouched, real file written"
plant rep2.html
"$BIN" report R -o rep2.html 2> /dev/null; check $? "report over a planted final link"
victim_ok rep2.html && real rep2.html; check $? "report: final link replaced, target untouched"
plant packed.h5.tmp
"$BIN" pack R packed.h5 2> /dev/null; check $? "pack with a planted tmp"
victim_ok packed.h5.tmp && real packed.h5; check $? "pack: target untouched, real file written"

# 3. case, muscles, reach.
plant c.csv.tmp
"$BIN" case --duration 1 --rate 10 -o c.csv > /dev/null; check $? "case with a planted tmp"
victim_ok c.csv.tmp && real c.csv; check $? "case: target untouched, real file written"
plant m.csv.tmp
"$BIN" muscles --joint elbow --step 30 -o m.csv > /dev/null; check $? "muscles with a planted tmp"
victim_ok m.csv.tmp && real m.csv; check $? "muscles: target untouched, real file written"
plant e.off.tmp
"$BIN" reach --samples 2000 --kind hull -o e.off > /dev/null; check $? "reach with a planted tmp"
victim_ok e.off.tmp && real e.off; check $? "reach: target untouched, real file written"
mkdir d.csv.tmp
"$BIN" case --duration 1 --rate 10 -o d.csv > /dev/null 2> d.err; rc=$?
[ "$rc" = 1 ] && grep -q "d.csv.tmp': it is a directory" d.err; check $? "a directory at the tmp name is refused (exit $rc)"

# 4. No writer replaces its own input.
cp "$ROOT/tests/studies/data/turn.csv" turn.csv; cp turn.csv turn.keep
"$BIN" case --csv turn.csv -o turn.csv > /dev/null 2> own.err; rc=$?
[ "$rc" = 1 ] && cmp -s turn.csv turn.keep && grep -q "it is the input" own.err
check $? "case -o onto its steering CSV is refused (exit $rc)"
cp "$ROOT/engine/models/paper.yaml" model.yaml; cp model.yaml model.keep
"$BIN" muscles --model model.yaml --joint elbow -o model.yaml > /dev/null 2>&1; rc=$?
[ "$rc" = 1 ] && cmp -s model.yaml model.keep; check $? "muscles -o onto its model is refused (exit $rc)"
cp R/results.h5 results.keep
"$BIN" report R -o R/results.h5 2> own2.err; rc=$?
[ "$rc" = 1 ] && cmp -s R/results.h5 results.keep; check $? "report -o R/results.h5 is refused (exit $rc)"
cp R/study.yaml study.keep
"$BIN" rank R -o R/study.yaml > /dev/null 2>&1; rc=$?
[ "$rc" = 1 ] && cmp -s R/study.yaml study.keep; check $? "rank -o onto the run's study is refused (exit $rc)"
"$BIN" rank R -o R/shards/x.csv > /dev/null 2>&1; rc=$?
[ "$rc" = 1 ] && [ ! -e R/shards/x.csv ]; check $? "rank -o into the run's shards is refused (exit $rc)"

# 5. Escaping: spreadsheet formulas in CSV, raw HTML in Markdown, HTML.
grep -q "^\"'=HYPERLINK(\"\"http://x\"\",\"\"y\"\")\"," R/ranking.csv; check $? "ranking.csv: a formula-like subject name is quoted with a leading apostrophe"
grep -q "^\"'@SUM(1+1)\"," R/ranking.csv; check $? "ranking.csv: @ escaped too"
! grep -q '^=\|,=\|^@\|,@' R/ranking.csv; check $? "ranking.csv: no field starts with = or @"
"$BIN" report R -o r.csv --format csv 2> /dev/null
! grep -q ',=\|,@\|^=\|^@' r.csv && grep -q "\"'=HYPERLINK" r.csv; check $? "report --format csv: formulas escaped"
"$BIN" report R -o r.md --format md 2> /dev/null
! grep -q '\(^\|[^\\]\)<\(img\|script\)' r.md && grep -q '\\<img src=x onerror=alert(1)\\> \\_em\\_' r.md
check $? "report --format md: raw HTML and emphasis escaped"
! grep -q '<img\|<script' rep.html; check $? "report HTML: user text escaped"
# (a packed file: a results index standing alone, with virtual datasets, is refused)
"$BIN" pack R evil.h5 > /dev/null 2>&1
$PY - evil.h5 <<'PYEOF'
import sys, h5py
with h5py.File(sys.argv[1], "r+") as f:
    f.attrs["state"] = "<b onmouseover=alert(1)>running"
PYEOF
"$BIN" report evil.h5 -o evil.html 2> /dev/null
! grep -q '<b onmouseover' evil.html && grep -q '&lt;b onmouseover=alert(1)&gt;running' evil.html
check $? "report HTML: the results file's own text (its state) escaped too"
$PY - r.csv <<'PYEOF'
import csv, sys
rows = [r for r in csv.reader(open(sys.argv[1], encoding="utf-8")) if r]
assert any(c == "'=HYPERLINK(\"http://x\",\"y\")" for r in rows for c in r), "subject cell"
for r in rows:
    for c in r:
        assert not c[:1] in ("=", "@") and not (c[:1] in "+-" and not c.lstrip("+-").replace(".", "").replace("e", "").isdigit() and c not in ("-", "")), c
PYEOF
check $? "report CSV read back: every formula-like cell starts with an apostrophe"

# 6. Shell quoting of recorded command lines and of the resume hint.
"$BIN" run s.yaml -o "out dir; rm -rf x" --quiet; check $? "run into a directory with a hostile name"
grep -q "\"command_line\":\"armsweep run s.yaml -o 'out dir; rm -rf x' --quiet\"" "out dir; rm -rf x/sessions.jsonl"
check $? "sessions.jsonl: the command line is shell-quoted"
$PY - "out dir; rm -rf x/results.h5" <<'PYEOF'
import sys, h5py, shlex
f = h5py.File(sys.argv[1], "r")
cl = f.attrs["command_line"]
cl = cl.decode() if isinstance(cl, bytes) else cl
assert shlex.split(cl) == ["armsweep", "run", "s.yaml", "-o", "out dir; rm -rf x", "--quiet"], cl
PYEOF
check $? "results.h5 command_line: shell-quoted, splits back into the words given"

finish e2e_safeio
