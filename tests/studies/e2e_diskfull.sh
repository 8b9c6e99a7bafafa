#!/usr/bin/env bash
# End-to-end tests of write failures (docs/hdf5.md, "Crash safety and resume"): a file size
# limit (ulimit -f, what a full disk or a quota does to a write) at every point of a run, and
# status files that cannot be written. Whatever fails:
#  - no temporary file remains,
#  - the records agree with the exit code: no session line or status file says the run went
#    well when it exits 2,
#  - the message is one line, with no HDF5 diagnostic stack on the terminal.
# Exit 0 pass, 77 skip, else fail.
set -u
. "${ASW_ROOT:-.}/tests/common/e2e.sh"
cd "$T" || exit 1

# 24 cases; with 24 cases per shard its one shard (about 140 kB) is larger than results.h5
# (about 70 kB), with 4 per shard the six shards (about 45 kB) are smaller (results.h5 about
# 90 kB): a size limit then strikes during the shards or during results.h5.
cat > tiny.yaml <<'EOF'
study: full-disk
model: paper
task:
  turn: {from_deg: 0, to_deg: 90, duration_s: 2}
  rate_hz: 40
cockpit:
  knob_angle_deg: {from: -150, to: -40, step: 10}
  knob_height_mm: [30, 60]
store:
  envelope: frames
EOF

# limited KiB DIR ARGS...: run with a file size limit; sets rc, err (its stderr).
limited() {
  local kib=$1 dir=$2; shift 2
  rm -rf "$dir"
  ( ulimit -f "$kib"; trap '' XFSZ; exec "$BIN" run tiny.yaml -o "$dir" --quiet "$@" ) 2> "$dir.err"
  rc=$?
  err=$(cat "$dir.err")
}
# consistent DIR: no .tmp; one line of message at most; the last session line and the status
# file say what rc says.
consistent() {
  local dir=$1 last state
  ! ls "$dir"/*.tmp "$dir"/shards/*.tmp > /dev/null 2>&1 || { echo "  .tmp left in $dir"; return 1; }
  [ "$(wc -l < "$dir.err")" -le 1 ] && ! grep -q "HDF5-DIAG\|#00\|#01" "$dir.err" || { echo "  message: $(head -c 300 "$dir.err")"; return 1; }
  last=$(tail -n 1 "$dir/sessions.jsonl" 2> /dev/null)
  state=$(sed -n 's/.*"state":[[:space:]]*"\([a-z]*\)".*/\1/p' "$dir/run_status.json" 2> /dev/null)
  case $rc in
    0 | 3) grep -q "\"state\":\"complete\",\"exit_code\":$rc," <<<"$last" && [ "$state" = complete ] ;;
    2) { [ -z "$last" ] || grep -q '"state":"failed","exit_code":2,' <<<"$last"; } &&
         [ "$state" != complete ] && [ "$state" != running ] ;;
    *) false ;;
  esac || { echo "  rc $rc, status '$state', session: ${last:0:120}"; return 1; }
}

# 1. A sweep of size limits over both layouts: each run fails at some point or completes, and
#    is consistent; the points struck are counted.
in_shards=0; in_index=0; completed=0; n=0
for k in 24 4; do
  for kib in $(seq 8 12 248); do
    n=$((n + 1)); d="s${k}_$kib"
    limited "$kib" "$d" --shard-cases "$k"
    consistent "$d"; check $? "limit $kib KiB, $k cases per shard: exit $rc, consistent: ${err:0:160}"
    case $rc in
      2) if grep -q "shards/shard_" <<<"$err"; then in_shards=$((in_shards + 1));
         elif grep -q "results.h5" <<<"$err"; then in_index=$((in_index + 1)); fi ;;
      0 | 3) completed=$((completed + 1)) ;;
    esac
  done
done
echo "size limits: $n runs: $in_shards failed writing a shard, $in_index writing results.h5, $completed completed"
[ "$in_shards" -gt 0 ] && [ "$in_index" -gt 0 ] && [ "$completed" -gt 0 ]
check $? "the sweep struck the shards, results.h5 and nothing"

# 2. results.h5 at the very end: every shard written, then the final index does not fit. The
#    final index is larger than the first one by this session's line, made long here by a long
#    (valid) option value; the limit goes between the two sizes.
long=60.$(printf '0%.0s' $(seq 1 3000))
"$BIN" run tiny.yaml -o ref --quiet --shard-cases 4 --progress-interval "$long"; final=$(stat -c %s ref/results.h5)
$PY "$ROOT/tests/common/sigrun.py" "exists:first/results.h5,send:KILL" -- "$BIN" run tiny.yaml -o first --quiet --shard-cases 4 --progress-interval "$long" > /dev/null
first=$(stat -c %s first/results.h5)
kib=$(( (first + 1023) / 1024 ))
if [ $((kib * 1024)) -lt "$final" ]; then
  limited "$kib" end --shard-cases 4 --progress-interval "$long"
  [ "$rc" = 2 ] && grep -q "results.h5.tmp': file write failed: File too large (errno 27)" end.err && [ "$(ls end/shards | wc -l)" = 6 ]
  check $? "results.h5 at the end does not fit ($first < $((kib * 1024)) < $final bytes): exit 2, every shard published: $err"
  consistent end; check $? "... records say failed, no .tmp left"
  "$BIN" run --resume end --quiet; rc=$?; [ "$rc" = 0 ] || [ "$rc" = 3 ]; check $? "a resume without the limit completes it (exit $rc)"
else
  check 1 "no size limit between the first ($first bytes) and the final results.h5 ($final bytes)"
fi

# 3. The system error of a failed write is HDF5's own, not text of the same shape in the run
#    directory's name (which HDF5 quotes before it): named, with its number, errno 27.
planted="o errno = 99999999999, error message = 'planted'"
limited 20 "$planted" --shard-cases 24
[ "$rc" = 2 ] && grep -q "file write failed: File too large (errno 27)$" "$planted.err" &&
  ! grep -q "planted'\|9999\|1215752191" <<<"${err##*failed: }"
check $? "a run directory named like a system error: exit 2, HDF5's errno in the message: $err"

# 4. The status files: run_status.json.tmp or sessions.jsonl made unwritable while the run goes
#    (a file size limit cannot strike them alone: results.h5, which holds every session line,
#    is always larger).
cp "$ROOT/tests/studies/signals.yaml" slow.yaml
for what in run_status.json.tmp sessions.jsonl; do
  d="st_${what%%.*}"
  "$BIN" run slow.yaml -o "$d" --quiet 2> "$d.err" &
  pid=$!
  for i in $(seq 1 3000); do [ -e "$d/shards/shard_000000.h5" ] && break; sleep 0.002; done
  rm -f "$d/$what"; mkdir "$d/$what"
  wait "$pid"; rc=$?
  rmdir "$d/$what"
  [ "$rc" = 2 ] && grep -q "$what" "$d.err"; check $? "$what not writable at the end: exit 2: $(head -c 200 "$d.err")"
  consistent "$d"; check $? "... the records agree with exit 2, no .tmp left"
done

finish e2e_diskfull
