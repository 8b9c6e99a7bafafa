#!/usr/bin/env bash
# End-to-end check of the two shipped models on the default turn (docs/validation.md): in the
# paper's setting (knob free) neither model is over capacity, but on a frictionless wheel (the
# knob may not push the hand along the rim) the paper model is over capacity for part of the
# turn and the corrected model is not; the corrected model's steering capacity stays above
# 7.9 N m, the one-handed torque of C7-C8 tetraplegic drivers (Mitarai 1992), on every frame.
# (With alpha2 read as external rotation the paper model was over capacity in the paper's
# setting too, 67 frames past the top; docs/validation.md §1.2.)
# Exit 0 pass, 77 skip, anything else fail. $ASW_BIN: the binary.
set -u
. "${ASW_ROOT:-.}/tests/common/e2e.sh"
"$BIN" case --model paper -o "$T/p.csv" >"$T/p.txt" || no "paper case"
"$BIN" case --model corrected -o "$T/c.csv" >"$T/c.txt" || no "corrected case"
grep -q 'over capacity' "$T/p.txt" && no "the paper model is over capacity in the paper's setting"
grep -q 'over capacity' "$T/c.txt" && no "the corrected model is over capacity on the default turn"
"$BIN" case --model paper --knob torque -o "$T/p0.csv" >"$T/p0.txt" || no "paper case, frictionless"
"$BIN" case --model corrected --knob torque -o "$T/c0.csv" >"$T/c0.txt" ||
  no "corrected case, frictionless"
grep -Eq '^  over capacity +[0-9]+ frames' "$T/p0.txt" ||
  no "the paper model is no longer over capacity on a frictionless wheel"
grep -q 'over capacity' "$T/c0.txt" && no "the corrected model is over capacity on a frictionless wheel"
# capacity_Nm column of the corrected run: minimum over the frames.
col=$(head -n 1 "$T/c.csv" | tr ',' '\n' | grep -n '^capacity_Nm$' | cut -d: -f1)
if [ -z "$col" ]; then
  no "no capacity_Nm column"
else
  min=$(tail -n +2 "$T/c.csv" | cut -d, -f"$col" | sort -g | head -n 1)
  awk -v m="$min" 'BEGIN { exit !(m > 7.9) }' ||
    no "corrected capacity down to $min N m (want > 7.9 N m)"
  echo "e2e_models: corrected capacity >= $min N m"
fi
finish e2e_models
