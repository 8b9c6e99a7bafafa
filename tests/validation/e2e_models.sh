#!/usr/bin/env bash
# End-to-end check of the two shipped models on the default turn (docs/validation.md): in the
# paper's setting (knob free) the paper model is over capacity for a stretch past the top of the
# wheel and the corrected model is not; the corrected model's steering capacity stays above
# 7.9 N m, the one-handed torque of C7-C8 tetraplegic drivers (Mitarai 1992), on every frame.
# Exit 0 pass, 77 skip, anything else fail. $ASW_BIN: the binary.
set -u
. "${ASW_ROOT:-.}/tests/common/e2e.sh"
"$BIN" case --model paper -o "$T/p.csv" >"$T/p.txt" || no "paper case"
"$BIN" case --model corrected -o "$T/c.csv" >"$T/c.txt" || no "corrected case"
grep -Eq '^  over capacity +[0-9]+ frames' "$T/p.txt" ||
  no "the paper model is no longer over capacity on the default turn"
grep -q 'over capacity' "$T/c.txt" && no "the corrected model is over capacity on the default turn"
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
