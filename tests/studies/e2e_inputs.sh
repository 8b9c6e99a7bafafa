#!/usr/bin/env bash
# End-to-end tests of the user's input files (docs/cli.md, "Files read and written"): a FIFO,
# a device or a directory given as a study, model, steering CSV, mesh or results file is
# refused with a message and exit 1 at once, never waited on; a binary file is refused with a
# message that quotes none of its bytes; files beyond the size limits are refused; a measured
# steering CSV of 3 million rows costs per frame about what a short one does.
# Exit 0 pass, 77 skip, else fail.
set -u
. "${ASW_ROOT:-.}/tests/common/e2e.sh"
cd "$T" || exit 1

# refused WHAT WANT ARGS...: armsweep ARGS exits 1 within a second with WANT in its message.
refused() {
  local what=$1 want=$2; shift 2
  local t0 t1 rc
  t0=$(date +%s%N)
  timeout 10 "$BIN" "$@" > out.txt 2> err.txt < /dev/null; rc=$?
  t1=$(date +%s%N)
  local ms=$(( (t1 - t0) / 1000000 ))
  [ "$rc" = 1 ] && grep -q -- "$want" err.txt && [ "$ms" -lt 1000 ]
  check $? "$what: exit $rc in $ms ms: $(head -c 160 err.txt)"
}
# no_raw FILE: only printable ASCII and line breaks (a message never echoes an input's bytes).
no_raw() { ! LC_ALL=C grep -q '[^[:print:]]' "$1"; }

mkfifo fifo.yaml fifo.csv fifo.off fifo.h5
cp "$ROOT/tests/studies/h5py.yaml" ok.yaml
printf 'study: m\nmodel: ./fifo.yaml\n' > model_fifo.yaml
printf 'study: c\ntask:\n  csv: {file: fifo.csv}\n' > csv_fifo.yaml
printf 'study: g\ngeometry:\n  cockpit_mesh: fifo.off\n' > mesh_fifo.yaml

# 1. FIFOs and other non-regular files.
FIFO="is a FIFO (named pipe), not a regular file"
refused "check FIFO-study" "$FIFO" check fifo.yaml
refused "run FIFO-study" "$FIFO" run fifo.yaml -o r1
[ ! -e r1 ]; check $? "... and no run directory was created"
refused "study naming a FIFO model" "$FIFO" check model_fifo.yaml
refused "study naming a FIFO CSV" "$FIFO" check csv_fifo.yaml
refused "study naming a FIFO mesh" "$FIFO" check mesh_fifo.yaml
refused "run of a study naming a FIFO CSV" "$FIFO" run csv_fifo.yaml -o r2
refused "case --model FIFO" "$FIFO" case --model ./fifo.yaml
refused "case --csv FIFO" "$FIFO" case --csv fifo.csv
refused "case --cockpit-mesh FIFO" "$FIFO" case --cockpit-mesh fifo.off
refused "muscles --model FIFO" "$FIFO" muscles --joint elbow --model ./fifo.yaml
refused "reach --model FIFO" "$FIFO" reach --model ./fifo.yaml
refused "rank FIFO" "$FIFO" rank fifo.h5
refused "report FIFO" "$FIFO" report fifo.h5 -o r.html
refused "check /dev/zero" "is a character device, not a regular file" check /dev/zero
refused "case --csv DIRECTORY" "is a directory, not a regular file" case --csv .
refused "case --model DIRECTORY" "is a directory, not a regular file" case --model ./

# 2. Binary input: a program given as a study, a model, a CSV; control characters in a study.
BINARY=/bin/ls
refused "check BINARY" "NUL byte in input (a binary file, not YAML text?)" check "$BINARY"
no_raw err.txt; check $? "... the message quotes no raw byte"
refused "case --model BINARY" "NUL byte in input" case --model "$BINARY"
no_raw err.txt; check $? "... the message quotes no raw byte"
refused "case --csv BINARY" "is not text (a NUL byte)" case --csv "$BINARY"
no_raw err.txt; check $? "... the message quotes no raw byte"
printf 'study: "x\\e]0;owned\\a\\e[2J"\ncockpit:\n  tilt_deg: "\\e[31mred"\n' > esc.yaml
refused "a study with escape sequences in its strings" "expected a number, got the quoted string '\\\\x1b\[31mred'" check esc.yaml
no_raw err.txt; check $? "... shown as \\xNN, never sent raw"
printf 'study: x\n"\033[2J": 1\n"\033[2J": 2\n' > esckey.yaml
refused "duplicate keys with escape sequences" "duplicate key '\\\\x1b\[2J'" check esckey.yaml
no_raw err.txt; check $? "... shown as \\xNN, never sent raw"

# 3. Size limits (sparse files: refused by their size before a byte is read).
truncate -s 65M big.yaml; truncate -s 257M big.csv; truncate -s 257M big.off
refused "a 65 MiB study" "larger than the 64 MiB allowed" check big.yaml
refused "a 65 MiB model" "larger than the 64 MiB allowed" case --model ./big.yaml
refused "a 257 MiB CSV" "larger than the 256 MiB allowed" case --csv big.csv
refused "a 257 MiB mesh" "larger than the 256 MiB allowed" case --cockpit-mesh big.off

# 4. A measured steering CSV of 3 million rows (5 minutes at 10 kHz), 6000 frames at 20 Hz:
#    about a second here, most of it reading the CSV (the interpolation finds its window by a
#    binary search; a scan of the whole series per frame took 3.5 ms a frame, 21 s for these).
$PY - <<'PYEOF'
import math
with open("long.csv", "w") as f:
    f.write("time_s,angle_deg\n")
    for i in range(3000000):
        t = i * 1e-4
        f.write("%.4f,%.4f\n" % (t, 90 * math.sin(0.02 * t)))
PYEOF
t0=$(date +%s%N)
"$BIN" case --csv long.csv --rate 20 --no-loads -o long_out.csv > long.txt; rc=$?
ms=$(( ($(date +%s%N) - t0) / 1000000 ))
frames=$(($(wc -l < long_out.csv) - 1))
[ "$rc" = 0 ] || [ "$rc" = 3 ]; check $? "case --csv of 3 million rows: exit $rc, $frames frames in $ms ms"
[ "$frames" = 6000 ] && [ "$ms" -lt 8000 ]; check $? "... 6000 frames in less than 8 s ($ms ms)"

finish e2e_inputs
