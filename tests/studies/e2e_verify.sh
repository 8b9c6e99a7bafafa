#!/usr/bin/env bash
# Readers verify what they read (docs/hdf5.md, "Verification"): a truncated, a deleted and a
# bit-flipped shard make rank, report, pack and info exit 2 naming the shard; with --partial
# they go on and say so on their first line; a resume recomputes the damaged shard and gives
# the results of the undamaged run. pack never writes into the run directory or over one of its
# inputs, and a shard with more cases than the run's (the old heap overflow) is refused, also
# when it has no record; HDF5 files on which libhdf5 fails end with a message, not a crash.
# Exit 0 pass, 77 skip, else fail.
set -u
. "${ASW_ROOT:-.}/tests/common/e2e.sh"
need_py h5py
CMP="$PY $ROOT/tests/studies/h5compare.py"

# The study of e2e_run (240 cases in 30 shards of 8), with its model file next to it (an input
# pack must not overwrite).
cp "$ROOT/engine/models/paper.yaml" "$T/model.yaml"
sed "s|^model: .*||" "$ROOT/tests/studies/kill.yaml" > "$T/study.yaml"
printf 'model: model.yaml\n' >> "$T/study.yaml"
"$BIN" run "$T/study.yaml" -o "$T/ok" -j 2 --quiet; rc=$?
[ "$rc" = 0 ] || [ "$rc" = 3 ]; check $? "reference run completes (exit $rc)"
SH=shards/shard_000003.h5

# Run a reader: expect CODE, a pattern in its messages, and (optional) its first output line.
reader() {  # reader CODE PATTERN FIRSTLINE -- ARGS...
  local code=$1 pat=$2 first=$3; shift 4
  "$BIN" "$@" > "$T/out.txt" 2> "$T/err.txt"; local rc=$?
  local what="$* -> $rc"
  [ "$rc" = "$code" ] || { check 1 "$what (want $code): $(head -c 300 "$T/err.txt")"; return; }
  if [ -n "$pat" ] && ! grep -q -- "$pat" "$T/err.txt" "$T/out.txt"; then
    check 1 "$what: no '$pat' in: $(head -c 300 "$T/err.txt")"; return
  fi
  if [ -n "$first" ]; then
    local line
    case "$first" in stdout) line=$(head -n 1 "$T/out.txt");; stderr) line=$(head -n 1 "$T/err.txt");;
      *) line=$(head -n 1 "$first");; esac
    echo "$line" | grep -q 'PARTIAL READING' || { check 1 "$what: first line '$line'"; return; }
  fi
  check 0 "$what"
}

damage() {  # damage KIND DIR
  case $1 in
    truncated) truncate -s 20000 "$2/$SH" ;;
    deleted) rm "$2/$SH" ;;
    flipped) $PY - "$2/$SH" <<'PYEOF'
import sys
p = sys.argv[1]
b = bytearray(open(p, "rb").read())
b[len(b) // 2] ^= 0x10
open(p, "wb").write(bytes(b))
PYEOF
    ;;
  esac
}

for kind in truncated deleted flipped; do
  D=$T/$kind
  cp -r "$T/ok" "$D"
  damage "$kind" "$D"
  rm -f "$T/r.html" "$T/p.h5"
  reader 2 "shard_000003.h5" "" -- rank "$D" --no-store
  reader 2 "shard_000003.h5" "" -- report "$D" -o "$T/r.html"
  [ ! -e "$T/r.html" ]; check $? "$kind: a refused report writes nothing"
  reader 2 "shard_000003.h5" "" -- pack "$D" "$T/p.h5"
  [ ! -e "$T/p.h5" ]; check $? "$kind: a refused pack writes nothing"
  reader 2 "shard_000003.h5" "" -- info "$D"
  # A partial reading: the first line of each output says so.
  reader 0 "" stdout -- rank "$D" --no-store --partial -o "$T/rank.csv"
  head -n 1 "$T/rank.csv" | grep -q '^# PARTIAL READING'; check $? "$kind: rank --partial: the CSV's first line"
  grep -q "232 of 240 cases" "$T/out.txt"; check $? "$kind: rank --partial counts the cases read"
  reader 0 "" "$T/r.md" -- report "$D" --partial -o "$T/r.md" --format md
  reader 0 "" "$T/r.csv" -- report "$D" --partial -o "$T/r.csv" --format csv
  "$BIN" report "$D" --partial -o "$T/r.html" 2>/dev/null
  grep -q '<body>' "$T/r.html" && sed -n '/<body>/{n;p;q}' "$T/r.html" | grep -q 'PARTIAL READING'; check $? "$kind: report --partial: the HTML body starts with the partial note"
  grep -c 'PASS (partial reading)\|FAIL (partial reading)' "$T/r.html" | grep -qv '^0$'; check $? "$kind: report --partial: verdicts say partial"
  ! grep -q '>PASS<\|>FAIL<' "$T/r.html"; check $? "$kind: report --partial: no verdict without the partial note"
  reader 0 "" stderr -- pack "$D" "$T/p.h5" --partial
  $PY -c "import h5py,sys; f=h5py.File('$T/p.h5','r'); assert f.attrs['partial'].startswith('PARTIAL READING'); assert (f['/cases/status'][24:32] == 0).all()"; check $? "$kind: the partial pack records it and leaves the shard's cases not run"
  rm -f "$T/p.h5"
  reader 0 "" stdout -- info "$D" --partial
  # A resume sets the damaged shard aside (.bad) and recomputes it: the results of the undamaged run.
  "$BIN" run --resume "$D" -j 2 --quiet 2> "$T/err.txt"; rc=$?
  [ "$rc" = 0 ] || [ "$rc" = 3 ]; check $? "$kind: resume completes (exit $rc)"
  $CMP "$T/ok/results.h5" "$D/results.h5" > /dev/null; check $? "$kind: resumed results identical to the undamaged run's"
  reader 0 "" "" -- rank "$D" --no-store
  rm -rf "$D"
done

# A shard holding more cases than the run's (another run's, shard size 16) in place of shard 3:
# refused by its checksum, and without its record by its shape, never read past a buffer.
"$BIN" run "$T/study.yaml" -o "$T/big" -j 2 --quiet --shard-cases 16
D=$T/swap
cp -r "$T/ok" "$D"
cp "$T/big/shards/shard_000001.h5" "$D/$SH"
reader 2 "shard_000003.h5" "" -- pack "$D" "$T/p.h5"
grep -v '"shard":3,' "$T/ok/published.jsonl" > "$D/published.jsonl"
reader 2 "shard_000003.h5.*holds shard 1" "" -- pack "$D" "$T/p.h5"
reader 2 "shard_000003.h5" "" -- rank "$D" --no-store
reader 2 "shard_000003.h5" "" -- info "$D"
# Without a record but intact (the writer was killed between publishing and recording it):
# checked in full, read, and recorded by the next resume.
cp -r "$T/ok" "$T/norec"
grep -v '"shard":3,' "$T/ok/published.jsonl" > "$T/norec/published.jsonl"
reader 0 "not recorded yet" "" -- info "$T/norec"
reader 0 "" "" -- rank "$T/norec" --no-store
"$BIN" run --resume "$T/norec" --quiet; rc=$?
[ "$rc" = 0 ] || [ "$rc" = 3 ]; check $? "resume of a run with an unrecorded shard (exit $rc)"
grep -q '"shard":3,' "$T/norec/published.jsonl"; check $? "the resume recorded the shard"

# pack never writes into the run directory or over one of its inputs.
for dest in "$T/ok/$SH" "$T/ok/manifest.json" "$T/ok/study.yaml" "$T/ok/results.h5" \
            "$T/ok/packed.h5" "$T/ok/shards/new.h5" "$T/study.yaml" "$T/model.yaml"; do
  before=$(sha256sum "$dest" 2>/dev/null)
  reader 1 "pack:" "" -- pack "$T/ok" "$dest"
  [ "$(sha256sum "$dest" 2>/dev/null)" = "$before" ]; check $? "pack left $dest as it was"
done
ln -s "$T/ok/results.h5" "$T/link.h5"
reader 1 "inside the run directory" "" -- pack "$T/ok" "$T/link.h5"
reader 0 "" "" -- pack "$T/ok" "$T/fine.h5"
$CMP "$T/ok/results.h5" "$T/fine.h5" > /dev/null; check $? "the packed copy holds the run's results"
# The packed copy of a complete run is complete: its report warns of no missing cases and says
# that it reads a copy.
"$BIN" report "$T/fine.h5" -o "$T/fine.html" 2> /dev/null
grep -q "a copy made .* by armsweep pack; run complete, 240 of 240 cases computed" "$T/fine.html" &&
  ! grep -q "The run is <b>" "$T/fine.html"
check $? "report of a packed complete run: a copy, complete, no warning"

# HDF5 files on which libhdf5 1.10.8 crashes, hangs or asks for gigabytes (the fuzzers'
# findings, tests/fuzz/regress): rank and report of such a file standing alone, and a run whose
# unrecorded shard is such a file, end with a message (exit 1 or 2), never a signal or a hang
# (the screen, studies/screen.h, here with a time limit of 3 s).
for f in "$ROOT"/tests/fuzz/regress/results_*.h5; do
  cp "$f" "$T/hostile.h5"
  for cmd in "rank $T/hostile.h5 --partial --no-store" "report $T/hostile.h5 --partial -o $T/h.md --format md"; do
    ARMSWEEP_SCREEN_SECONDS=3 timeout 120 "$BIN" $cmd > /dev/null 2> "$T/err.txt"; rc=$?
    { [ "$rc" = 1 ] || [ "$rc" = 2 ]; } && [ -s "$T/err.txt" ]; check $? "$(basename "$f"): ${cmd%% *} ends with a message (exit $rc): $(head -c 160 "$T/err.txt")"
  done
done
for f in "$ROOT"/tests/fuzz/regress/shard_*.h5; do
  D=$T/hostile_run
  rm -rf "$D"; cp -r "$T/ok" "$D"
  cp "$f" "$D/$SH"
  grep -v '"shard":3,' "$T/ok/published.jsonl" > "$D/published.jsonl"
  for cmd in "info $D" "rank $D --no-store" "pack $D $T/h.h5"; do
    ARMSWEEP_SCREEN_SECONDS=3 timeout 120 "$BIN" $cmd > "$T/out.txt" 2> "$T/err.txt"; rc=$?
    [ "$rc" = 2 ] && grep -q "shard_000003.h5" "$T/err.txt" "$T/out.txt"; check $? "unrecorded $(basename "$f"): ${cmd%% *} exits 2 naming the shard (exit $rc)"
  done
done

# A subject none of whose cases was run is not assessed (not FAIL), in a partial reading.
"$BIN" run "$T/study.yaml" -o "$T/half" --limit 8 -j 2 --quiet 2> /dev/null
"$BIN" report "$T/half" --partial -o "$T/half.md" --format md 2> /dev/null
row=$(grep -F '| weak\_wrist |' "$T/half.md" | head -n 1)
grep -q "NOT ASSESSED" <<<"$row" && ! grep -q "FAIL" <<<"$row"
check $? "a subject without cases: NOT ASSESSED, no FAIL: $(head -c 160 <<<"$row")"
# A killed run (SIGKILL: no final record; results.h5 still says "running") is reported as stopped.
sed -e 's/rate_hz: 20/rate_hz: 400/' "$T/study.yaml" > "$T/slow.yaml"
"$BIN" run "$T/slow.yaml" -o "$T/killed" -j 1 --quiet 2> /dev/null &
pid=$!
for i in $(seq 1 200); do [ -s "$T/killed/published.jsonl" ] && break; sleep 0.05; done
kill -KILL "$pid" 2> /dev/null; wait "$pid" 2> /dev/null
"$BIN" report "$T/killed" --partial -o "$T/killed.html" 2> /dev/null
grep -q "stopped before its end (killed" "$T/killed.html" && ! grep -q "(run running" "$T/killed.html"
check $? "a killed run: the report says it stopped, not that it runs"

echo "e2e_verify: $fails failure(s)"
[ "$fails" = 0 ]
