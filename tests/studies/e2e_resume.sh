#!/usr/bin/env bash
# Resuming (docs/hdf5.md, docs/cli.md): an edit of the study's comments alone continues the run
# (its canonical form is compared, docs/study-format.md); any other edit is refused; a deleted
# manifest.json is rebuilt by running the study again (also by --resume when the study loads
# from the run directory, else the message says what to run); --resume of no run or an invalid
# manifest exits 1 as docs/cli.md says; info on a running run says who runs it instead of a
# resume command. Exit 0 pass, 77 skip, else fail.
set -u
. "${ASW_ROOT:-.}/tests/common/e2e.sh"
need_py h5py
CMP="$PY $ROOT/tests/studies/h5compare.py"
done_rc() { [ "$1" = 0 ] || [ "$1" = 3 ]; }

STUDY=$ROOT/tests/studies/kill.yaml
"$BIN" run "$STUDY" -o "$T/ref" -j 2 --quiet; done_rc $?; check $? "reference run"

# 1. Comments, blank lines and quoting changed: the run continues.
"$BIN" run "$STUDY" -o "$T/c" -j 2 --quiet --limit 100 2>/dev/null; check $? "a run of 100 cases"
{ echo "# an added comment"; echo; sed -e 's/^study: kill-resume/study: "kill-resume"   # quoted now/' "$STUDY"; } > "$T/commented.yaml"
"$BIN" run "$T/commented.yaml" -o "$T/c" -j 2 --quiet 2> "$T/err.txt"; rc=$?
done_rc $rc; check $? "the commented study continues the run (exit $rc): $(head -c 200 "$T/err.txt")"
$CMP "$T/ref/results.h5" "$T/c/results.h5" --skip /study > /dev/null; check $? "its results are the uninterrupted run's (the study text aside)"
cmp -s "$T/commented.yaml" "$T/c/study.yaml"; check $? "OUT/study.yaml holds the new text"
grep -q '"rewritten_because":.*text changed, not its content' "$T/c/manifest.json"; check $? "the manifest says why it was rewritten"
sed 's/seed: 11/seed: 12/' "$STUDY" > "$T/changed.yaml"
"$BIN" run "$T/changed.yaml" -o "$T/c" --quiet 2> "$T/err.txt"; rc=$?
[ "$rc" = 1 ] && grep -q refusing "$T/err.txt"; check $? "a change of content is still refused (exit $rc)"

# 2. A deleted manifest.json: the same command rebuilds it, checking every shard.
"$BIN" run "$STUDY" -o "$T/m" -j 2 --quiet --limit 120 2>/dev/null
rm "$T/m/manifest.json"
"$BIN" info "$T/m" > "$T/out.txt" 2> "$T/err.txt"; rc=$?
[ "$rc" = 2 ] && grep -q "manifest.json is missing.*armsweep run STUDY.yaml -o" "$T/err.txt"; check $? "info names the way back (exit $rc)"
"$BIN" run "$STUDY" -o "$T/m" -j 2 --quiet 2> "$T/err.txt"; rc=$?
done_rc $rc && grep -q "manifest.json' was missing: rebuilt from this study and the 15 shards" "$T/err.txt"; check $? "run STUDY -o OUT rebuilds the manifest (exit $rc): $(head -c 300 "$T/err.txt")"
$CMP "$T/ref/results.h5" "$T/m/results.h5" > /dev/null; check $? "rebuilt and completed: the uninterrupted run's results"
"$BIN" info "$T/m" --verify | grep -q "verify:   ok"; check $? "info --verify after the rebuild"
# ... and --resume, the study loading from the run directory (a shipped model).
"$BIN" run "$STUDY" -o "$T/m2" -j 2 --quiet --limit 120 2>/dev/null
rm "$T/m2/manifest.json"
"$BIN" run --resume "$T/m2" -j 2 --quiet 2> "$T/err.txt"; rc=$?
done_rc $rc; check $? "--resume rebuilds the manifest too (exit $rc)"
$CMP "$T/ref/results.h5" "$T/m2/results.h5" > /dev/null; check $? "... with the same results"
# A study whose model path does not resolve from the run directory: --resume says what to run.
cp "$ROOT/engine/models/paper.yaml" "$T/model.yaml"
sed 's/^model: paper/model: model.yaml/' "$STUDY" > "$T/own.yaml"
"$BIN" run "$T/own.yaml" -o "$T/m3" -j 2 --quiet --limit 50 2>/dev/null
rm "$T/m3/manifest.json"
"$BIN" run --resume "$T/m3" --quiet 2> "$T/err.txt"; rc=$?
[ "$rc" = 1 ] && grep -q "armsweep run STUDY.yaml -o $T/m3.*started with: armsweep run $T/own.yaml" "$T/err.txt"; check $? "--resume without a loadable study: exit 1 with the command to run (exit $rc): $(head -c 300 "$T/err.txt")"
"$BIN" run "$T/own.yaml" -o "$T/m3" -j 2 --quiet 2>/dev/null; rc=$?
done_rc $rc; check $? "... which rebuilds it (exit $rc)"
# A shard of another study is not taken over: the manifest is not rebuilt.
"$BIN" run "$T/changed.yaml" -o "$T/other" -j 2 --quiet --limit 16 2>/dev/null
"$BIN" run "$STUDY" -o "$T/m4" -j 2 --quiet --limit 16 2>/dev/null
rm "$T/m4/manifest.json"; cp "$T/other/shards/shard_000001.h5" "$T/m4/shards/"
"$BIN" run "$STUDY" -o "$T/m4" --quiet 2> "$T/err.txt"; rc=$?
[ "$rc" = 1 ] && grep -q "shard_000001.h5 does not belong to this study" "$T/err.txt" && [ ! -e "$T/m4/manifest.json" ]; check $? "a foreign shard stops the rebuild (exit $rc)"

# 3. --resume of no run: exit 1 (docs/cli.md), for a missing directory, an empty one and an
#    invalid manifest.
mkdir -p "$T/empty"; mkdir -p "$T/bad"; echo '{"format": "armsweep-run"' > "$T/bad/manifest.json"
for d in "$T/none" "$T/empty" "$T/bad"; do
  "$BIN" run --resume "$d" --quiet 2> "$T/err.txt"; rc=$?
  [ "$rc" = 1 ] && grep -q "no armsweep run to resume" "$T/err.txt"; check $? "--resume $(basename "$d"): exit 1 ($rc)"
done

# 4. info while a run is going: it names the running armsweep, and no resume command (stopped
#    by SIGTERM: a background job of this shell ignores SIGINT, and armsweep keeps it ignored).
sed -e 's/rate_hz: 20/rate_hz: 400/' "$STUDY" > "$T/slow.yaml"
"$BIN" run "$T/slow.yaml" -o "$T/live" -j 1 --quiet 2>/dev/null &
pid=$!
for i in $(seq 1 100); do [ -s "$T/live/.lock" ] && [ -s "$T/live/published.jsonl" ] && break; sleep 0.1; done
"$BIN" info "$T/live" > "$T/info.txt"; rc=$?
"$BIN" rank "$T/live" --no-store > /dev/null 2> "$T/rank.txt"
kill -TERM "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
[ "$rc" = 0 ] && grep -q "running now (armsweep pid $pid on " "$T/info.txt"; check $? "info on a running run names it (exit $rc): $(grep done: "$T/info.txt")"
! grep -q "run --resume" "$T/info.txt"; check $? "... and suggests no resume"
grep -q "still running (armsweep pid $pid" "$T/rank.txt"; check $? "rank says the run is still running: $(head -c 200 "$T/rank.txt")"
"$BIN" info "$T/live" | grep -q "incomplete: resume with 'armsweep run --resume $T/live'"; check $? "after it stopped: the resume command with the directory"

echo "e2e_resume: $fails failure(s)"
[ "$fails" = 0 ]
