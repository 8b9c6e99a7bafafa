# e2e.sh: the preamble the end-to-end scripts share; source it after `set -u`:
#   . "${ASW_ROOT:-.}/tests/common/e2e.sh"
# Sets BIN (the armsweep binary), ROOT (the source tree), PY (Debian's python3, which has h5py)
# and T (a temporary directory removed on exit); skips (exit 77) when the binary is missing.
# fail MSG: print "FAIL: MSG" and exit 1. need_py MODULE [HINT]: skip unless PY imports MODULE.
# Checks that go on after a failure, counted in `fails`: no MSG prints "FAIL: MSG"; check STATUS
# MSG prints "ok: MSG" when STATUS is 0, else as no; expect CODE PATTERN ARGS...: armsweep ARGS
# exits CODE with a line matching PATTERN on stderr; finish NAME: the closing line
# "NAME: N failure(s)", and the script's status (0 when nothing failed).
# run_study STUDY OUT [ARGS...]: armsweep run STUDY -o OUT on two threads, quiet; rc its exit code.
BIN=${ASW_BIN:-build/armsweep}
ROOT=${ASW_ROOT:-.}
PY=/usr/bin/python3
[ -x "$BIN" ] || { echo "skip: no $BIN"; exit 77; }
need_py() {
  $PY -c "import $1" 2>/dev/null || { echo "skip: no $1 for $PY${2:+ ($2)}"; exit 77; }
}
fail() { echo "FAIL: $*"; exit 1; }
fails=0
no() { echo "FAIL: $*"; fails=$((fails + 1)); }
check() { if [ "$1" != 0 ]; then no "$2"; else echo "ok: $2"; fi; }
expect() {
  local code=$1 pat=$2; shift 2
  "$BIN" "$@" >"$T/expect.out" 2>"$T/expect.err"
  local rc=$?
  if [ "$rc" -ne "$code" ] || ! grep -q -- "$pat" "$T/expect.err"; then
    no "armsweep $* -> exit $rc (want $code), stderr: $(head -c 300 "$T/expect.err")"
  fi
}
finish() { echo "$1: $fails failure(s)"; [ "$fails" = 0 ]; }
run_study() {
  local study=$1 out=$2; shift 2
  "$BIN" run "$study" -o "$out" -j 2 --quiet "$@"
  rc=$?
}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
