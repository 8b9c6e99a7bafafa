#!/usr/bin/env bash
# End-to-end tests of signals (docs/cli.md, "Signals"), without a shell's job control: the
# command is started by tests/common/sigrun.py with explicit dispositions, and signals are
# sent at chosen moments, from the first instant the handler exists to mid-run.
#  - the handlers exist before any file is created, and SIGINT, SIGTERM, SIGHUP at any moment
#    of a run end it cleanly: exit 128 + signal, no .tmp left, a session record with the same
#    exit code, run_status.json "interrupted";
#  - a signal the caller ignores stays ignored: `nohup armsweep run` survives SIGHUP, a run
#    started with SIGINT ignored survives SIGINT;
#  - `case -o FILE` stopped by SIGTERM or SIGINT leaves no FILE.tmp and exits 128 + signal.
# Exit 0 pass, 77 skip, else fail.
set -u
. "${ASW_ROOT:-.}/tests/common/e2e.sh"
SIGRUN="$PY $ROOT/tests/common/sigrun.py"
cd "$T" || exit 1

cp "$ROOT/tests/studies/signals.yaml" long.yaml

# done_ok LINE: the run completed (exit 0, or 3 when some cases could not be solved).
done_ok() { [ "${1%% *}" = "rc=0" ] || [ "${1%% *}" = "rc=3" ]; }
# clean DIR CODE: nothing temporary left, and the records say what the exit code says.
clean() {
  ! ls "$1"/*.tmp "$1"/shards/*.tmp > /dev/null 2>&1 &&
    tail -n 1 "$1/sessions.jsonl" | grep -q "\"state\":\"interrupted\",\"exit_code\":$2," &&
    grep -q '"state":[[:space:]]*"interrupted"' "$1/run_status.json"
}
# ms: the latency of a sigrun line in milliseconds.
ms() { sed -n 's/.*latency=\([0-9.]*\).*/\1/p' <<<"$1" | awk '{printf "%d", $1 * 1000}'; }

# 1. SIGINT / SIGTERM / SIGHUP at the first instant the handler exists (installed first thing
#    in main, before any file is created) and at delays after it, through the study's loading,
#    the run directory's creation and the cases.
n=0; worst=0
for sig in INT TERM HUP; do
  case $sig in INT) code=130 ;; TERM) code=143 ;; HUP) code=129 ;; esac
  for when in "" wait:0.01, wait:0.05, wait:0.15, wait:0.3, wait:1.0,; do
    n=$((n + 1)); d="r$n"
    line=$($SIGRUN "handled:$sig,${when}send:$sig" -- "$BIN" run long.yaml -o "$d" -j 2 --quiet 2> "$d.err")
    [ "${line%% *}" = "rc=$code" ] && clean "$d" "$code"
    check $? "SIG$sig at handler+${when:-0}: exit $code, no .tmp, session and status interrupted ($line)"
    l=$(ms "$line"); [ "$l" -gt "$worst" ] && worst=$l
    grep -q "resume with: armsweep run --resume $d\$" "$d.err"; check $? "SIG$sig at handler+${when:-0}: resume hint"
  done
done
# While the study loads (here: a reach envelope built for the subject, about 2 s), before the
# run directory exists.
sed -e 's/^store:/geometry:\n  reach_filter: true\nstore:/' -e '/weak_wrist/,/strength/d' long.yaml > load.yaml
for sig in INT TERM; do
  case $sig in INT) code=130 ;; TERM) code=143 ;; esac
  line=$($SIGRUN "handled:$sig,wait:0.3,absent:load$sig,send:$sig" -- "$BIN" run load.yaml -o "load$sig" -j 2 --quiet 2> /dev/null)
  [ "${line%% *}" = "rc=$code" ] && [ "${line#*present=}" = "$line" ] && clean "load$sig" "$code"
  check $? "SIG$sig while the study loads (no run directory yet): exit $code, session recorded ($line)"
done
# Before main (the dynamic loader's few tens of milliseconds) nothing can catch a signal, and
# nothing exists yet: either nothing is created, or the run stops as above.
for i in 1 2 3; do
  rm -rf pre
  line=$($SIGRUN "send:TERM" -- "$BIN" run long.yaml -o pre -j 2 --quiet 2> /dev/null)
  { [ "${line%% *}" = "rc=killed:TERM" ] && [ ! -e pre ]; } || { [ "${line%% *}" = "rc=143" ] && clean pre 143; }
  check $? "SIGTERM at once after exec: nothing created, or a clean stop ($line)"
done
echo "shutdown latency after a signal: at most ${worst} ms over $n runs"
"$BIN" run --resume r6 -j 2 --quiet; rc=$?; [ "$rc" = 0 ] || [ "$rc" = 3 ]; check $? "a run interrupted mid-way resumes to completion"

# 2. Ignored signals stay ignored: nohup (SIGHUP), a caller that ignores SIGINT.
line=$($SIGRUN "wait:0.3,send:HUP" -- nohup "$BIN" run long.yaml -o nohup -j 2 --quiet 2> /dev/null)
done_ok "$line" && grep -q '"state":[[:space:]]*"complete"' nohup/run_status.json
check $? "nohup armsweep run survives SIGHUP and completes ($line)"
line=$($SIGRUN "ign:HUP,wait:0.3,send:HUP" -- "$BIN" run long.yaml -o ighup -j 2 --quiet)
done_ok "$line"; check $? "SIGHUP ignored by the caller stays ignored ($line)"
line=$($SIGRUN "ign:INT,wait:0.3,send:INT" -- "$BIN" run long.yaml -o igint -j 2 --quiet)
done_ok "$line"; check $? "SIGINT ignored by the caller stays ignored ($line)"
line=$($SIGRUN "ign:INT,wait:0.3,send:TERM" -- "$BIN" run long.yaml -o igint2 -j 2 --quiet 2> /dev/null)
[ "${line%% *}" = "rc=143" ] && clean igint2 143; check $? "SIGTERM still stops a run that ignores SIGINT ($line)"

# 3. A second signal stops at once; the published shards stay intact and the run resumes.
line=$($SIGRUN "wait:0.5,send:INT,wait:0.01,send:INT" -- "$BIN" run long.yaml -o twice -j 2 --quiet 2> /dev/null)
[ "${line%% *}" = "rc=killed:INT" ] || [ "${line%% *}" = "rc=130" ]; check $? "a second SIGINT stops at once ($line)"
"$BIN" run --resume twice -j 2 --quiet; rc=$?; [ "$rc" = 0 ] || [ "$rc" = 3 ]; check $? "resume after a second SIGINT completes"

# 4. case: SIGTERM / SIGINT mid-write leave no FILE.tmp; exit 128 + signal.
for sig in TERM INT; do
  case $sig in INT) code=130 ;; TERM) code=143 ;; esac
  rm -f c.csv c.csv.tmp
  line=$($SIGRUN "out:c.out,exists:c.csv.tmp,wait:0.2,send:$sig" -- "$BIN" case --rate 2000 --duration 60 -o c.csv 2> c.err)
  [ "${line%% *}" = "rc=$code" ] && [ ! -e c.csv.tmp ] && [ ! -e c.csv ]
  check $? "case stopped by SIG$sig: exit $code, no c.csv.tmp, no c.csv ($line)"
  echo "case: shutdown latency $(ms "$line") ms after SIG$sig"
done

finish e2e_signals
