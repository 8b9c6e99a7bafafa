# e2e.sh: the preamble the end-to-end scripts share; source it after `set -u`:
#   . "${ASW_ROOT:-.}/tests/common/e2e.sh"
# Sets BIN (the armsweep binary), ROOT (the source tree), PY (Debian's python3, which has h5py)
# and T (a temporary directory removed on exit); skips (exit 77) when the binary is missing.
# fail MSG: print "FAIL: MSG" and exit 1. need_py MODULE [HINT]: skip unless PY imports MODULE.
# check RC MSG: ok/FAIL lines, counting failures in $fails.
BIN=${ASW_BIN:-build/armsweep}
ROOT=${ASW_ROOT:-.}
PY=/usr/bin/python3
[ -x "$BIN" ] || { echo "skip: no $BIN"; exit 77; }
need_py() {
  $PY -c "import $1" 2>/dev/null || { echo "skip: no $1 for $PY${2:+ ($2)}"; exit 77; }
}
fail() { echo "FAIL: $*"; exit 1; }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
# check RC MSG: print "ok: MSG" when RC is 0, else "FAIL: MSG" and count it in $fails.
fails=0
check() { if [ "$1" != 0 ]; then echo "FAIL: $2"; fails=$((fails + 1)); else echo "ok: $2"; fi; }
