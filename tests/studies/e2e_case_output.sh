#!/usr/bin/env bash
# End-to-end tests of the size of `armsweep case` outputs (docs/cli.md, `case`): the CSV's
# size and time are estimated before anything is written, a CSV estimated beyond 1 GiB is
# refused unless --yes, and a case stopped by a signal leaves no FILE.tmp.
# Exit 0 pass, 77 skip, else fail.
set -u
. "${ASW_ROOT:-.}/tests/common/e2e.sh"
cd "$T" || exit 1

# 1. An hour at 10 kHz (36 million frames, about 60 GB) is refused at once, nothing written.
start=$(date +%s.%N)
"$BIN" case --rate 10000 --duration 3600 -o f.csv > out.txt 2> err.txt; rc=$?
secs=$(echo "$(date +%s.%N) - $start" | bc)
[ "$rc" = 1 ] && grep -q "36000001 frames (3600 s at 10000 Hz) would write about [0-9.]* GB of CSV and take about [0-9]* s; the limit is 1 GiB" err.txt &&
  grep -q -- "--yes" err.txt && [ ! -e f.csv ] && [ ! -e f.csv.tmp ]
check $? "case --rate 10000 --duration 3600 -o f.csv refused with the estimate (exit $rc, ${secs} s): $(cat err.txt)"
echo "$secs < 5" | bc | grep -q 1; check $? "the refusal comes before any work (${secs} s)"
"$BIN" case --rate 10000 --duration 3600 > out.txt 2> err.txt; rc=$?
[ "$rc" = 1 ] && [ ! -s out.txt ]; check $? "the same to standard output: refused before the first row (exit $rc)"

# 2. With --yes it goes ahead (the estimate is printed first); SIGTERM then removes f.csv.tmp.
line=$($PY "$ROOT/tests/common/sigrun.py" "out:yes.txt,exists:f.csv.tmp,wait:0.3,send:TERM" -- "$BIN" case --rate 10000 --duration 3600 -o f.csv --yes 2> err.txt)
[ "${line%% *}" = "rc=143" ] && [ ! -e f.csv.tmp ] && [ ! -e f.csv ] && grep -q "case: 36000001 frames: about [0-9.]* GB of CSV" yes.txt
check $? "--yes writes, printing the estimate; SIGTERM: exit 143, no f.csv.tmp ($line; $(head -c 100 yes.txt))"
grep -q "case stopped by signal 15: nothing written" err.txt; check $? "the stop is reported: $(cat err.txt)"

# 3. An ordinary case is below every limit and prints no estimate.
"$BIN" case --duration 2 --rate 50 -o small.csv > out.txt; rc=$?
[ "$rc" = 0 ] && ! grep -q "about" out.txt && [ -f small.csv ]; check $? "a small case: no estimate line, written (exit $rc)"

finish e2e_case_output
