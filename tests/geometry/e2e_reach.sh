#!/usr/bin/env bash
# End-to-end checks of `armsweep reach` and of the cockpit-mesh options of `armsweep case`
# (docs/cli.md): option errors exit 1 with a message, file errors exit 2, nothing half-written
# is left; the envelope file is an OFF whose header counts match its body and whose volume the
# command prints; the per-frame clearance columns are present and positive on the default case,
# equal with the shipped rim file and with the rim built from the wheel, and equal for a left arm
# in the mirrored cockpit; --skip-unreachable refuses a cockpit out of reach with exit 3.
# Exit 0 pass, 77 skip, anything else fail. $ASW_BIN: the binary, $ASW_ROOT: the repo root.
set -u
. "${ASW_ROOT:-.}/tests/common/e2e.sh"
MESH="$ROOT/geometry/cockpit-default.off"
RIM="$ROOT/geometry/cockpit-default-rim.off"

# --- armsweep reach: bad input ------------------------------------------------------------------
expect 1 "expected ANGLE=MIN:MAX" reach --limit elbow=-120:0
expect 1 "no angle 'alpha0'" reach --limit alpha0=0:10
expect 1 "MIN = 5, MAX = 0 deg" reach --limit alpha4=5:0
expect 1 "expected MIN:MAX in degrees" reach --limit alpha4=-120
expect 1 "expected a whole number within 4..4000000" reach --samples 3
expect 1 "expected a whole number within 4..4000000" reach --samples 12x
expect 1 "expected 'alpha' or 'hull'" reach --kind sphere
expect 1 "--alpha applies to --kind alpha only" reach --kind hull --alpha 0.02
expect 1 "--alpha = -1 m^2 out of range" reach --alpha -1
expect 1 "written as .off or .ply" reach -o "$T/env.stl"
expect 1 "give both --stature and --mass" reach --stature 1.8
expect 1 "unexpected argument 'extra'" reach extra
expect 1 "unknown or incomplete option" reach --bogus
expect 1 "the reach envelope is empty" reach --samples 500 --limit alpha1=10:10 \
  --limit alpha2=0:0 --limit alpha3=0:0 --limit alpha4=-90:-90 --limit alpha7=0:0 \
  --limit alpha8=0:0 --limit alpha9=0:0
expect 1 "without volume" reach --samples 500 --limit alpha1=10:10 --limit alpha2=0:0 \
  --limit alpha3=0:0 --limit alpha7=0:0 --limit alpha8=0:0 --limit alpha9=0:0
expect 2 "cannot open" reach --model "$T/nonexistent.yaml"
expect 2 "cannot write" reach --samples 1000 -o "$T/no/such/dir/env.off"
ls "$T"/no 2>/dev/null && no "output directory appeared"

# --- armsweep reach: an OFF that reads back -----------------------------------------------------
if ! "$BIN" reach --samples 20000 -o "$T/env.off" >"$T/reach.txt" 2>"$T/err"; then
  no "reach -o env.off exited non-zero: $(head -c 300 "$T/err")"
fi
[ -e "$T/env.off.tmp" ] && no "env.off.tmp left behind"
grep -q "volume: .* L = .* m^3" "$T/reach.txt" || no "no volume line"
# OFF header: "OFF", comments, then "nv nf 0", nv vertex lines, nf triangle lines "3 i j k".
awk -v want_litres="$(sed -n 's/.*volume: \([0-9.]*\) L.*/\1/p' "$T/reach.txt")" '
  NR == 1 { if ($0 != "OFF") { print "FAIL: first line " $0; bad = 1 } ; next }
  /^#/ { if ($0 ~ /units: millimetres/) mm = 1; next }
  !counts { nv = $1; nf = $2; counts = 1; next }
  v < nv { if (NF != 3) bad = 1; for (i = 1; i <= 3; i++) x[v + 0, i] = $i; v++; next }
  { if ($1 != 3 || NF != 4 || $2 >= nv || $3 >= nv || $4 >= nv) bad = 1
    # signed volume of the closed surface (divergence theorem), mm^3
    a1 = x[$2, 1]; a2 = x[$2, 2]; a3 = x[$2, 3]; b1 = x[$3, 1]; b2 = x[$3, 2]; b3 = x[$3, 3]
    c1 = x[$4, 1]; c2 = x[$4, 2]; c3 = x[$4, 3]
    vol += (a1 * (b2 * c3 - b3 * c2) - a2 * (b1 * c3 - b3 * c1) + a3 * (b1 * c2 - b2 * c1)) / 6
    f++ }
  END {
    if (!mm) { print "FAIL: no units comment"; bad = 1 }
    if (f != nf || v != nv || nf < 100) { print "FAIL: counts " nv " " nf " read " v " " f; bad = 1 }
    litres = vol * 1e-6
    if (litres < 0.999 * want_litres || litres > 1.001 * want_litres) {
      print "FAIL: file encloses " litres " L, the command printed " want_litres " L"; bad = 1 }
    exit bad }' "$T/env.off" || fails=$((fails + 1))
# The same envelope as PLY, hull and left arm: the PLY header states its counts.
if "$BIN" reach --samples 5000 --kind hull --side left -o "$T/env.ply" >"$T/out" 2>&1; then
  nv=$(sed -n 's/^element vertex //p' "$T/env.ply"); nf=$(sed -n 's/^element face //p' "$T/env.ply")
  body=$(awk '/^end_header/ { h = 1; next } h' "$T/env.ply" | wc -l)
  [ "$((nv + nf))" -eq "$body" ] || no "PLY counts $nv + $nf, body $body"
  grep -q "convex hull" "$T/out" || no "hull not reported"
else
  no "reach --kind hull -o env.ply: $(head -c 300 "$T/out")"
fi
# Tighter limits, smaller volume.
vfull=$(sed -n 's/.*= \([0-9.]*\) m^3/\1/p' "$T/reach.txt")
"$BIN" reach --samples 20000 --limit alpha4=-100:-30 >"$T/tight.txt" 2>&1
vtight=$(sed -n 's/.*= \([0-9.]*\) m^3/\1/p' "$T/tight.txt")
awk -v a="$vtight" -v b="$vfull" 'BEGIN { exit !(a > 0 && a < b) }' ||
  no "tightened elbow gives $vtight m^3, full $vfull m^3"

# --- armsweep case with a cockpit mesh ----------------------------------------------------------
expect 1 "expected 'mm' or 'm'" case --cockpit-mesh "$MESH" --mesh-units cm
expect 1 "--rim-tube needs --cockpit-mesh" case --rim-tube 10
expect 1 "--rim-tube = 150 mm out of range" case --cockpit-mesh "$MESH" --rim-tube 150
expect 1 "give --rim-tube or --rim-mesh" case --cockpit-mesh "$MESH" --rim-tube 10 --rim-mesh "$RIM"
expect 1 "expected 'alpha' or 'hull'" case --reach-check --reach-kind box
expect 2 "cannot open" case --cockpit-mesh "$T/nonexistent.off" -o "$T/x.csv"
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n' >"$T/bad.off"
expect 1 "bad.off" case --cockpit-mesh "$T/bad.off" -o "$T/x.csv"
ls "$T"/x.csv* 2>/dev/null && no "x.csv written on a refused case"

# Default case: clearance columns, all positive, no interference.
if ! "$BIN" case --no-loads --cockpit-mesh "$MESH" --reach-check -o "$T/c.csv" >"$T/sum.txt" 2>&1
then
  no "case --cockpit-mesh exited non-zero: $(head -c 300 "$T/sum.txt")"
fi
grep -q "reach check: 100.0 % of the knob path (801 frames)" "$T/sum.txt" ||
  no "reach check line: $(grep reach "$T/sum.txt")"
grep -q "no interference" "$T/sum.txt" || no "summary says interference"
awk -F, '
  NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i
            n = split("clear_humerus_mm clear_ulna_mm clear_radius_mm clear_hand_mm interference", w, " ")
            for (k = 1; k <= n; k++) if (!(w[k] in col)) { print "FAIL: no column " w[k]; bad = 1 }
            if (col["interference"] != NF) { print "FAIL: clearance columns are not last"; bad = 1 }
            next }
  { rows++
    for (k = 1; k <= 4; k++) { v = $(col[w[k]]); if (!(v + 0 > 0)) { print "FAIL: row " NR " " w[k] " = " v; bad = 1; exit } }
    if ($(col["interference"]) != 0) { print "FAIL: interference on row " NR; bad = 1; exit } }
  END { if (rows != 801) { print "FAIL: " rows " rows"; bad = 1 } ; exit bad }' "$T/c.csv" || fails=$((fails + 1))

# The shipped rim file (the 96 x 12 mesh of the default rim) gives the same columns as the
# exact rim built from the wheel, to within the mesh's facet deviation (0.621 mm), and the
# same interference flags. The hand column is not checked against a rim: equal either way.
"$BIN" case --no-loads --cockpit-mesh "$MESH" --rim-mesh "$RIM" -o "$T/c2.csv" >/dev/null 2>&1 ||
  no "case --rim-mesh exited non-zero"
paste -d, <(cut -d, -f1 "$T/c.csv") <(rev "$T/c.csv" | cut -d, -f1-5 | rev) >"$T/a"
paste -d, <(cut -d, -f1 "$T/c2.csv") <(rev "$T/c2.csv" | cut -d, -f1-5 | rev) >"$T/b"
paste -d, "$T/a" "$T/b" | awk -F, '
  NR == 1 { next }
  { if ($1 != $7 || $6 != $12) { print "FAIL: row " NR ": time or interference differ"; bad = 1; exit }
    for (k = 2; k <= 5; k++) { d = $k - $(k + 6); if (d < 0) d = -d; if (d > mx) mx = d }
    rows++ }
  END { if (bad) exit 1
        if (rows != 801 || !(mx <= 0.621)) { print "FAIL: rim file and exact rim differ by " mx " mm over " rows " rows"; exit 1 }
        printf "exact rim vs the shipped rim mesh: max difference %.3f mm over %d frames\n", mx, rows }' ||
  fails=$((fails + 1))

# A left arm in the mirrored cockpit (mesh mirrored in Y) has the same clearance.
awk 'NR == 1 || /^#/ { print; next } !c { print; c = 1; nv = $1; next }
     v < nv { printf "%s %s %s\n", $1, -$2, $3; v++; next } { print }' "$MESH" >"$T/left.off"
"$BIN" case --no-loads --side left --center 400,-180,-150 --knob-angle 90 --to -180 \
  --cockpit-mesh "$T/left.off" -o "$T/l.csv" >/dev/null 2>&1 ||
  no "left case exited non-zero"
paste -d, <(cut -d, -f1 "$T/l.csv") <(rev "$T/l.csv" | cut -d, -f1-5 | rev) >"$T/l"
awk -F, 'NR == FNR { for (i = 2; i <= NF; i++) r[FNR, i] = $i; next }
         FNR > 1 { for (i = 2; i <= 5; i++) if ((r[FNR, i] - $i) ^ 2 > 4e-6) {
                     print "FAIL: left arm row " FNR " col " i ": " $i " vs " r[FNR, i]; bad = 1; exit } }
         END { exit bad }' "$T/a" "$T/l" || fails=$((fails + 1))

# A box through the default posture's forearm is interference: a finding, exit 0.
printf 'OFF\n8 12 0\n300 -60 -250\n420 -60 -250\n420 60 -250\n300 60 -250\n300 -60 -130\n420 -60 -130\n420 60 -130\n300 60 -130\n3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n3 2 3 7\n3 2 7 6\n3 1 2 6\n3 1 6 5\n3 3 0 4\n3 3 4 7\n' >"$T/box.off"
if "$BIN" case --no-loads --to 10 --duration 1 --cockpit-mesh "$T/box.off" -o "$T/i.csv" >"$T/i.txt" 2>&1; then
  grep -q "interference on .* frames" "$T/i.txt" || no "no interference reported"
  awk -F, 'NR > 1 && $NF == 1 { n++ } END { exit !(n > 0) }' "$T/i.csv" ||
    no "no interference flag in the CSV"
else
  no "interference case exited non-zero: $(head -c 300 "$T/i.txt")"
fi

# --skip-unreachable: a wheel 2 m away is refused before solving, exit 3, nothing written.
expect 3 "case skipped: the knob path leaves the reach envelope at frame 0" \
  case --center 2400,180,-150 --skip-unreachable --reach-samples 5000 -o "$T/far.csv"
ls "$T"/far.csv* 2>/dev/null && no "far.csv written"

finish e2e_reach
