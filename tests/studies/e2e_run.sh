#!/usr/bin/env bash
# End-to-end tests of `armsweep run`: -j1 and -j2 identical; 10 SIGKILLs at random moments,
# each resumed, give the uninterrupted results; SIGINT mid-run exits 130 and resumes the same
# way (more on signals: e2e_signals.sh);
# a changed study is refused unless forced; another build's resume warns; info; pack. Exit 0 pass, 77 skip, else fail.
set -u
. "${ASW_ROOT:-.}/tests/common/e2e.sh"
need_py h5py
STUDY=$ROOT/tests/studies/kill.yaml
CMP="$PY $ROOT/tests/studies/h5compare.py"

# A complete run exits 0, or 3 when some cases could not be solved; every completion of this
# study must give the exit code of the reference run.
"$BIN" run "$STUDY" -o "$T/j1" -j 1 --quiet; REF_RC=$?
[ "$REF_RC" = 0 ] || [ "$REF_RC" = 3 ]; check $? "run -j1 completes (exit $REF_RC)"
done_rc() { [ "$1" = "$REF_RC" ]; }

# 1. Reference runs with 1 and 2 threads.
"$BIN" run "$STUDY" -o "$T/j2" -j 2 --quiet; done_rc $?; check $? "run -j2 completes"
$CMP "$T/j1/results.h5" "$T/j2/results.h5"; check $? "-j1 and -j2 results identical, dataset by dataset"
"$BIN" run "$STUDY" -o "$T/j2" -j 2 --quiet; done_rc $?; check $? "re-running a complete run computes nothing and exits as before"

# 2. SIGKILLs at random moments, each followed by a resume (the same command), until at least
#    ten runs were killed while running; whenever a run completes, its results are compared
#    with the uninterrupted run and a new round starts in a fresh directory.
RANDOM=4242
kills=0; round=1; rounds_ok=0
for i in $(seq 1 60); do
  [ "$kills" -ge 10 ] && break
  "$BIN" run "$STUDY" -o "$T/kill$round" -j 2 --quiet 2>/dev/null &
  pid=$!
  sleep "0.$((RANDOM % 6 + 1))$((RANDOM % 10))"
  if kill -9 "$pid" 2>/dev/null; then
    kills=$((kills + 1))
    wait "$pid" 2>/dev/null
    # Nothing half-written may look complete: every published shard opens, .tmp files are ignored.
    "$BIN" info "$T/kill$round" > "$T/info.txt" || check 1 "info after kill $kills"
  else
    wait "$pid" 2>/dev/null
    $CMP "$T/j1/results.h5" "$T/kill$round/results.h5" > /dev/null; check $? "round $round (killed and resumed) identical to the uninterrupted run"
    rounds_ok=$((rounds_ok + 1)); round=$((round + 1))
  fi
done
"$BIN" run --resume "$T/kill$round" -j 2 --quiet; done_rc $?; check $? "resume after the last kill completes"
$CMP "$T/j1/results.h5" "$T/kill$round/results.h5"; check $? "round $round (killed and resumed) identical to the uninterrupted run"
"$BIN" info "$T/kill$round" --verify | grep -q "verify:   ok"; check $? "info --verify after the kills"
echo "SIGKILLed $kills running runs over $round rounds"
[ "$kills" -ge 10 ]; check $? "at least 10 runs killed by SIGKILL while running ($kills)"

# 3. SIGINT: exit 130 with a resume hint, then resume. Started by sigrun.py with SIGINT at its
#    default action (a background job of this shell would start with SIGINT ignored, and
#    armsweep keeps ignored signals ignored); sent once the first shard is published, so the
#    run is mid-way.
SIGRUN="$PY $ROOT/tests/common/sigrun.py"
line=$($SIGRUN "exists:$T/int/shards/shard_000000.h5,send:INT" -- "$BIN" run "$STUDY" -o "$T/int" -j 2 --progress plain 2> "$T/int.err")
[ "${line%% *}" = "rc=130" ]; check $? "SIGINT mid-run exits 130 ($line)"
grep -q "armsweep run --resume" "$T/int.err"; check $? "SIGINT prints a resume hint"
grep -q '"interrupted"' "$T/int/run_status.json"; check $? "run_status.json says interrupted"
"$BIN" info "$T/int" | grep -q "incomplete"; check $? "info shows the interrupted run incomplete"
"$BIN" run --resume "$T/int" -j 1 --quiet; done_rc $?; check $? "resume after SIGINT completes"
$CMP "$T/j1/results.h5" "$T/int/results.h5"; check $? "SIGINT-and-resumed results identical"

# 4. Two SIGINTs: the second exits at once; published shards stay intact and the resume completes.
line=$($SIGRUN "exists:$T/int2/shards/shard_000000.h5,send:INT,wait:0.005,send:INT" -- "$BIN" run "$STUDY" -o "$T/int2" -j 2 --quiet 2> /dev/null)
[ "${line%% *}" = "rc=killed:INT" ] || [ "${line%% *}" = "rc=130" ]; check $? "double SIGINT stops the run ($line)"
"$BIN" run --resume "$T/int2" -j 2 --quiet; done_rc $?; check $? "resume after a double SIGINT"
$CMP "$T/j1/results.h5" "$T/int2/results.h5"; check $? "double-SIGINT-and-resumed results identical"

# 5. A changed study is refused unless forced.
sed 's/seed: 11/seed: 12/' "$STUDY" > "$T/changed.yaml"
"$BIN" run "$T/changed.yaml" -o "$T/j1" --quiet 2> "$T/changed.err"; rc=$?
[ "$rc" = 1 ] && grep -q "refusing" "$T/changed.err"; check $? "a changed study is refused (exit 1)"
"$BIN" run "$T/changed.yaml" -o "$T/j1" --quiet --force; done_rc $?; check $? "--force continues it"

# 5b. A run continued by another build (here: its manifest says other arithmetic) goes on with
#     a warning; the same build's resume says nothing.
"$BIN" run --resume "$T/j2" -j 2 --quiet 2> "$T/same.err"; done_rc $?; check $? "resume by the same build"
! grep -q "warning" "$T/same.err"; check $? "the same build's resume gives no warning"
cp -r "$T/j2" "$T/other"
sed 's/"build_arith":[[:space:]]*"[^"]*"/"build_arith": "another"/' "$T/j2/manifest.json" > "$T/other/manifest.json"
grep -q '"build_arith": "another"' "$T/other/manifest.json"; check $? "manifest edited for another build"
"$BIN" run --resume "$T/other" -j 2 --quiet 2> "$T/other.err"; done_rc $?; check $? "resume by another build completes"
grep -q "warning: this run was started by .*arithmetic: another" "$T/other.err"; check $? "another build's resume warns: $(head -c 160 "$T/other.err")"

# 6. pack: one self-contained file with the same data.
"$BIN" pack "$T/j2" "$T/packed.h5" 2>/dev/null; check $? "pack exits 0"
$CMP "$T/j2/results.h5" "$T/packed.h5"; check $? "packed file identical to results.h5"
$PY - "$T/packed.h5" <<'PYEOF'
import sys, h5py
f = h5py.File(sys.argv[1], "r")
assert not f["/cases/status"].is_virtual
PYEOF
check $? "packed file has no virtual datasets"

# 7. Bad output locations: a read-only directory, a full disk (file size limit), a non-run dir.
mkdir -p "$T/ro"; chmod 555 "$T/ro"
if [ "$(id -u)" != 0 ]; then
  "$BIN" run "$STUDY" -o "$T/ro/out" --quiet 2> "$T/ro.err"; rc=$?
  [ "$rc" = 2 ]; check $? "read-only output directory: exit 2"
fi
mkdir -p "$T/notrun"; echo x > "$T/notrun/file"
"$BIN" run "$STUDY" -o "$T/notrun" --quiet 2> "$T/nr.err"; rc=$?
[ "$rc" = 1 ]; check $? "a non-empty directory without a run is refused (exit 1)"
( ulimit -f 40; trap '' XFSZ; exec "$BIN" run "$STUDY" -o "$T/full" --quiet --shard-cases 60 ) 2> "$T/full.err"; rc=$?
if [ "$rc" = 2 ]; then
  echo "ok: full disk (file size limit): exit 2: $(head -c 200 "$T/full.err")"
  ! ls "$T/full/shards/"*.tmp >/dev/null 2>&1; check $? "no .tmp left after the disk-full failure"
  "$BIN" info "$T/full" | grep -q "incomplete"; check $? "the failed run is shown incomplete"
else
  check 1 "full disk: exit 2 (got $rc)"
fi

finish e2e_run
