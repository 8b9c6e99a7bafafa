#!/usr/bin/env bash
# make tsan: the study runner under ThreadSanitizer (clang, libomp with its archer tool, so that
# OpenMP's own synchronization is seen). Parallel runs over several shards, a resume, and the
# determinism check (-j2 against -j1, dataset by dataset); any data race report stops the
# binary with exit 66 and fails the script. Then an optimization (armsweep optimize) on two threads. Prints a closing line with the counts.
set -u
BUILD=${BUILD:-build-tsan}
BIN="$PWD/$BUILD/armsweep"
export OMP_TOOL_LIBRARIES=${OMP_TOOL_LIBRARIES:-/usr/lib/llvm-14/lib/libarcher.so}
# Only armsweep's own code is checked: HDF5, libfyaml and libomp are not instrumented.
export TSAN_OPTIONS="halt_on_error=1 exitcode=66 ignore_noninstrumented_modules=1 ${TSAN_OPTIONS:-}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0; failed=0
check() {  # check NAME COMMAND...
  local name=$1; shift
  "$@" > "$tmp/log" 2>&1
  local rc=$?
  if [ "$rc" -eq 0 ]; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAIL: $name (exit $rc)"
    grep -m 20 -A 12 "WARNING: ThreadSanitizer" "$tmp/log" || tail -n 20 "$tmp/log"
  fi
}
exits() {  # exits CODE COMMAND...: the command's exit code is CODE
  local want=$1; shift
  "$@"
  [ $? -eq "$want" ]
}
[ -f "$OMP_TOOL_LIBRARIES" ] || { echo "tsan: no OpenMP tool library at $OMP_TOOL_LIBRARIES"; exit 1; }
check "disability profiles, 6 shards, -j2" \
  "$BIN" run studies/disability-profiles.yaml -o "$tmp/d2" -j 2 --limit 48 --shard-cases 8 --quiet
check "resume to completion, -j2" "$BIN" run --resume "$tmp/d2" -j 2 --quiet
check "the same at -j1" "$BIN" run studies/disability-profiles.yaml -o "$tmp/d1" -j 1 --shard-cases 8 --quiet
check "-j2 equals -j1" /usr/bin/python3 tests/studies/h5compare.py "$tmp/d2/results.h5" "$tmp/d1/results.h5"
check "reach filter and envelopes, -j2" \
  "$BIN" run studies/knob-placement.yaml -o "$tmp/k" -j 2 --limit 32 --shard-cases 4 --quiet
# Exit 3: complete, with the case out of reach that the study holds on purpose.
check "reach and clearance study, -j2" exits 3 "$BIN" run tests/studies/reach.yaml -o "$tmp/r" -j 2 --quiet
# The optimizer: six problems, their local runs side by side, the log appended from both threads.
check "optimize, -j2" "$BIN" optimize tests/studies/optimize.yaml -o "$tmp/o" -j 2 --quiet
echo "tsan: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
