#!/usr/bin/env bash
# End-to-end tests of `armsweep emg` (docs/emg.md): synthetic trials made from a case's own
# activations (tests/reports/mk_emg.py: a Gaussian carrier modulated by them, 0.2 s late, five
# trials of different speed), as CSV and as EDF written without biosig, come back with the
# lag and small peak errors; the metrics CSV, the series CSV and the SVG are complete; every
# kind of bad input gets its message with the file and line or channel, exit 1, and nothing
# written. Prints the run time on a 60 s, 2 kHz, 3-channel recording.
# Exit 0 pass, 77 skip, else fail.
set -u
. "${ASW_ROOT:-.}/tests/common/e2e.sh"
need_py numpy python3-numpy
fails=0
check() { if [ "$1" != 0 ]; then echo "FAIL: $2"; fails=$((fails + 1)); else echo "ok: $2"; fi; }
cd "$T" || exit 1
MK="$PY $ROOT/tests/reports/mk_emg.py"
MAP=(--map biceps=biceps_brachii_ulna --map triceps=triceps_brachii_ulna
     --map fcu=flexor_carpi_ulnaris)

"$BIN" case -o case.csv > /dev/null || fail "case"
$MK case.csv csv --lag 0.2 || fail "mk_emg csv"
$MK case.csv edf --lag 0.2 --edf || fail "mk_emg edf"
trials() { for i in 1 2 3 4 5; do printf -- '--emg %s/trial%d.%s ' "$1" "$i" "$1"; done; }

# metrics FILE: python check of the metrics CSV of the synthetic trials (lag, peak error, r).
metrics_ok() {
  $PY - "$1" <<'EOF'
import csv, sys
rows = {r["channel"]: r for r in csv.DictReader(open(sys.argv[1]))}
assert set(rows) == {"biceps", "triceps", "fcu"}, rows.keys()
for ch in ("biceps", "fcu"):
    r = rows[ch]
    assert abs(float(r["lag_s"]) - 0.2) < 0.03, (ch, r["lag_s"])
    assert abs(float(r["peak_error_pct"])) < 5, (ch, r["peak_error_pct"])
    assert float(r["r"]) > 0.95, (ch, r["r"])
    assert r["mvc_source"] == "recording" and int(r["frames"]) == 801, r
for r in rows.values():
    for k, v in r.items():
        assert v not in ("nan", "inf", "-inf"), (k, v)
EOF
}

# 0. The prediction solved from the case options (here the default case, as case.csv is): the
# same metrics as from the CSV, to the CSV's printed precision.
"$BIN" emg $(trials csv) --mvc-file csv/mvc.csv --pred case.csv "${MAP[@]}" -o mp.csv > /dev/null 2>&1
"$BIN" emg $(trials csv) --mvc-file csv/mvc.csv "${MAP[@]}" -o mc.csv > out.txt 2> err.txt
rc=$?
$PY - mp.csv mc.csv <<'EOF'
import csv, sys
a, b = (list(csv.DictReader(open(f))) for f in sys.argv[1:3])
assert len(a) == len(b) == 3, (len(a), len(b))
for ra, rb in zip(a, b):
    for k in ("peak_pred_pct", "peak_meas_pct", "peak_error_pct", "rms_error_pct", "r", "lag_s"):
        # The case CSV carries 9 digits and the metrics 6: agreement to 1e-4 of the value.
        assert abs(float(ra[k]) - float(rb[k])) <= 1e-4 * max(1, abs(float(rb[k]))), (k, ra[k], rb[k])
EOF
check $((rc + $?)) "prediction from the case options equals the one from the case CSV: $(head -c 200 err.txt)"
grep -q "prediction of the case options" out.txt
check $? "... and the summary says where the prediction came from"

# 0b. The prediction as case 0 of a run (--run OUT --case N): a one-case study of the default
# case gives the same metrics as the case options.
printf 'study: one\nmodel: paper\ntask:\n  rate_hz: 100\n' > one.yaml
"$BIN" run one.yaml -o R -j 1 --quiet 2> /dev/null
"$BIN" emg $(trials csv) --mvc-file csv/mvc.csv --run R --case 0 "${MAP[@]}" -o mr.csv > outr.txt 2>&1
rc=$?
cmp -s mr.csv mc.csv; check $((rc + $?)) "prediction from case 0 of a run equals the one from the case options (exit $rc)"
grep -q "prediction of the case of the run" outr.txt; check $? "... and the summary says so"
"$BIN" emg $(trials csv) --run R --case 0 --pred case.csv > /dev/null 2> err.txt
[ $? = 1 ] && grep -q "one of --pred" err.txt; check $? "--run with --pred refused: $(head -c 200 err.txt)"

# 1. CSV trials, all three outputs.
"$BIN" emg $(trials csv) --mvc-file csv/mvc.csv --pred case.csv "${MAP[@]}" -o m.csv \
  --svg p.svg --series s.csv > out.txt 2> err.txt
check $? "emg on CSV trials: $(head -c 200 err.txt)"
grep -q "aligned on the steering angle 'angle_deg'" out.txt
check $? "the summary says how the trials are aligned"
metrics_ok m.csv
check $? "CSV trials: lag 0.2 s recovered, peak errors below 5 % MVC, r above 0.95"
[ "$(wc -l < s.csv)" = 802 ] && head -1 s.csv | grep -q "^time_s,pred_biceps_brachii_ulna_pct,emg_biceps_pct,emg_biceps_sd_pct"
check $? "series CSV: a header and 801 frames"
$PY - p.svg <<'EOF'
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
ns = "{http://www.w3.org/2000/svg}"
assert root.tag == ns + "svg", root.tag
plots = root.findall(ns + "g/" + ns + "svg")
assert len(plots) == 3, len(plots)
assert all(len(p.findall(ns + "path[@class='series']")) == 2 for p in plots)
assert "nan" not in open(sys.argv[1]).read()
EOF
check $? "SVG: a well-formed standalone document with three plots of two series"
ls *.tmp > /dev/null 2>&1; [ $? != 0 ]
check $? "no .tmp left behind"

# 2. The same trials as EDF (written by mk_emg.py, not by biosig): the same results to the
# 16-bit quantization.
"$BIN" emg $(trials edf) --mvc-file edf/mvc.edf --pred case.csv "${MAP[@]}" -o me.csv \
  > out.txt 2> err.txt
check $? "emg on EDF trials: $(head -c 200 err.txt)"
metrics_ok me.csv && $PY - m.csv me.csv <<'EOF'
import csv, sys
a = {r["channel"]: r for r in csv.DictReader(open(sys.argv[1]))}
b = {r["channel"]: r for r in csv.DictReader(open(sys.argv[2]))}
for ch in a:
    for k in ("peak_meas_pct", "rms_error_pct", "lag_s"):
        assert abs(float(a[ch][k]) - float(b[ch][k])) < 0.05, (ch, k, a[ch][k], b[ch][k])
EOF
check $? "EDF trials give the CSV trials' metrics"
grep -q "EDF raw" out.txt
check $? "the summary names the format"

# 3. Default map (channels named like muscles), given MVC values, and processed input
# aligned by time.
sed '1s/biceps/biceps_brachii_ulna/' csv/trial1.csv > named.csv
"$BIN" emg --emg named.csv --mvc biceps_brachii_ulna=0.64 --pred case.csv -o mn.csv > out.txt 2> err.txt
check $? "default map and --mvc: $(head -c 200 err.txt)"
grep -q '^biceps_brachii_ulna,biceps_brachii_ulna,801,0.64,given,' mn.csv
check $? "... the channel named like a muscle is compared, with the given MVC"
$PY - case.csv <<'EOF' > pct.csv
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
print("time_s,fcu")
for r in rows:
    print("%s,%.6f" % (r["time_s"], 100 * float(r["act_flexor_carpi_ulnaris"])))
EOF
"$BIN" emg --emg pct.csv --input percent --map fcu=flexor_carpi_ulnaris --pred case.csv -o mp.csv \
  > out.txt 2> err.txt
check $? "--input percent: $(head -c 200 err.txt)"
grep -q "aligned by time" out.txt && $PY - mp.csv <<'EOF'
import csv, sys
r = next(csv.DictReader(open(sys.argv[1])))
assert abs(float(r["peak_error_pct"])) < 1e-4 and abs(float(r["lag_s"])) < 1e-9, r
assert float(r["rms_error_pct"]) < 1e-4 and float(r["r"]) > 0.999999, r
EOF
check $? "... the prediction itself as % MVC, aligned by time: no error, no lag"

# 4. Bad input: message, exit 1, nothing written.
# bad WHAT WANT ARGS...: `armsweep emg ARGS -o bad.csv --svg bad.svg` exits 1 with WANT in its
# message and leaves neither output nor a .tmp.
bad() {
  local what=$1 want=$2; shift 2
  rm -f bad.csv bad.svg
  "$BIN" emg "$@" -o bad.csv --svg bad.svg > out.txt 2> err.txt; local rc=$?
  [ "$rc" = 1 ] && grep -qF -- "$want" err.txt && [ ! -e bad.csv ] && [ ! -e bad.svg ] &&
    ! ls ./*.tmp > /dev/null 2>&1
  check $? "$what: exit $rc: $(head -c 240 err.txt)"
}
T1=csv/trial1.csv
# badrow N ROW WHAT WANT: the first N lines of trial 1, then ROW, as the one trial.
badrow() {
  head -"$1" $T1 > t.csv; printf '%s\n' "$2" >> t.csv
  bad "$3" "$4" --emg t.csv --pred case.csv "${MAP[@]}" --mvc-file csv/mvc.csv
}
badrow 3 0.0015,0,0.1 "missing column" "t.csv:4: error: 3 fields, the header has 5 (a missing column)"
badrow 4 0.0005,0,0.1,0.1,0.1 "non-monotonic time" \
  "t.csv:5: error: column 1 'time_s': 0.0005 does not come after the previous time 0.001 (time must increase)"
badrow 5 0.002,0,nan,0.1,0.1 "NaN sample" "t.csv:6: error: column 3 'biceps': 'nan' is not a finite number"
badrow 5 0.002,0,,0.1,0.1 "empty sample" "t.csv:6: error: column 3 'biceps': '' is empty"
printf 'when,biceps\n0,1\n' > t.csv
bad "no time column" "t.csv:1: error: column 1 is 'when': the first column must be the time" \
  --emg t.csv --pred case.csv
bad "unknown muscle in the map" "case.csv: error: no muscle 'bogus' (--map biceps=bogus); its muscles: coracobrachialis, deltoid" \
  --emg $T1 --pred case.csv --map biceps=bogus --mvc-file csv/mvc.csv
bad "unknown channel in the map" "trial1.csv: error: no channel 'bogus' (--map bogus=deltoid); the recording's channels: angle_deg, biceps, triceps, fcu" \
  --emg $T1 --pred case.csv --map bogus=deltoid --mvc-file csv/mvc.csv
bad "unknown channel in the second trial" "named.csv: error: no channel 'biceps' (--map biceps=biceps_brachii_ulna)" \
  --emg $T1 --emg named.csv --pred case.csv "${MAP[@]}" --mvc-file csv/mvc.csv
bad "no MVC" "channel 'fcu' has no MVC: give --mvc fcu=VALUE or an --mvc-file recording" \
  --emg $T1 --pred case.csv --map fcu=flexor_carpi_ulnaris
head -c 100000 edf/trial1.edf > cut.edf
bad "truncated EDF" "cut.edf: error: truncated: the header announces" \
  --emg cut.edf --pred case.csv "${MAP[@]}" --mvc-file edf/mvc.edf
head -c 3000 /dev/urandom > junk.edf
bad "unreadable EDF" "junk.edf: error: not a recording biosig can read" \
  --emg junk.edf --pred case.csv "${MAP[@]}" --mvc-file edf/mvc.edf
cut -d, -f1,2 case.csv > nopred.csv
bad "prediction without activations" "nopred.csv:1: error: no column 'act_<muscle>'" \
  --emg $T1 --pred nopred.csv "${MAP[@]}"
awk 'NR == 5 { $0 = "0.01" substr($0, index($0, ",")) } { print }' case.csv > back.csv
bad "prediction going back in time" "back.csv:5: error: column 1 'time_s': 0.01 does not come after the previous time 0.02" \
  --emg $T1 --pred back.csv "${MAP[@]}" --mvc-file csv/mvc.csv
$PY - $T1 slow.csv <<'EOF'
import sys
lines = open(sys.argv[1]).read().splitlines()
out = [lines[0]] + [l for i, l in enumerate(lines[1:]) if i % 5 == 0]   # 400 Hz
open(sys.argv[2], "w").write("\n".join(out) + "\n")
EOF
bad "raw EMG sampled too slowly" "slow.csv: error: sampled at 400 Hz: the band-pass 20-450 Hz" \
  --emg slow.csv --pred case.csv "${MAP[@]}" --mvc-file csv/mvc.csv
bad "bad --bandpass" "--bandpass: expected LO,HI in Hz, got '20'" \
  --emg $T1 --pred case.csv --bandpass 20
bad "--mvc with normalized input" "no MVC is applied" \
  --emg pct.csv --input percent --pred case.csv --map fcu=flexor_carpi_ulnaris --mvc fcu=1
bad "missing angle channel" "trial1.csv: error: no steering-angle channel 'wheel' (--angle); the recording's channels: angle_deg" \
  --emg $T1 --pred case.csv "${MAP[@]}" --mvc-file csv/mvc.csv --angle wheel
bad "missing --emg" "give the EMG (--emg FILE)" --pred case.csv
bad "--pred and case options" "the prediction is one of --pred CASE.csv, --run OUT --case N or the case of the case options" \
  --emg $T1 --pred case.csv --tilt 30
bad "a bad case option" "--tilt = 100 deg out of range" --emg $T1 "${MAP[@]}" --tilt 100
cp case.csv same.csv
"$BIN" emg --emg $T1 --pred same.csv "${MAP[@]}" --mvc-file csv/mvc.csv -o same.csv > out.txt 2> err.txt
[ $? = 1 ] && grep -q "same.csv" err.txt && cmp -s same.csv case.csv
check $? "an output over an input is refused: $(head -c 160 err.txt)"
"$BIN" emg --emg nonexistent.csv --pred case.csv > out.txt 2> err.txt
[ $? = 2 ] && grep -q "cannot open 'nonexistent.csv'" err.txt
check $? "a missing file: exit 2: $(head -c 160 err.txt)"

# 5. Run time on a 60 s, 2 kHz, 3-channel recording (the turn repeated), as EDF and as CSV.
$MK case.csv long --duration 60 --edf || fail "mk_emg long"
$MK case.csv longc --duration 60 || fail "mk_emg long csv"
for f in long/trial1.edf longc/trial1.csv; do
  t1=$(date +%s%N)
  "$BIN" emg --emg $f --pred case.csv "${MAP[@]}" --mvc biceps=0.64 --mvc triceps=0.64 \
    --mvc fcu=0.64 -o long.csv > out.txt 2> err.txt; rc=$?
  t2=$(date +%s%N)
  check $rc "60 s, 2 kHz, 3 channels ($f, $(stat -c %s $f) bytes): $(( (t2 - t1) / 1000000 )) ms"
done

[ "$fails" = 0 ] || { echo "e2e_emg: $fails failed"; exit 1; }
echo "e2e_emg: all passed"
