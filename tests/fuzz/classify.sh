#!/usr/bin/env bash
# classify.sh BUILD/fuzz TARGET ARTIFACT: replay a finding of the results fuzzers and say whose it
# is. Prints "libhdf5: ..." and exits 0 when the failure is inside libhdf5 (its own bugs on damaged
# files, which the product screens: studies/screen.h) or does not come back (libhdf5 reading out
# of bounds crashes as the memory beyond happens to lie); prints "armsweep: ..." and exits 1
# when it is in armsweep's code. The frame that decides is the innermost one of the last report
# that is neither the sanitizer's, libc's, libFuzzer's nor an interceptor (malloc, memcpy, ...).
set -u
dir=$1 t=$2 a=$(realpath "$3")
log=$(cd "$dir" && ASAN_OPTIONS="quarantine_size_mb=16:${ASAN_OPTIONS:-}" timeout 120 "./$t" -runs=1 \
  -rss_limit_mb=0 -malloc_limit_mb=2048 -timeout=10 "$a" 2>&1)
if grep -q "fuzz: the screen's child failed in armsweep's code" <<<"$log"; then
  echo "armsweep: $(basename "$a"): $(grep -m1 'ERROR:' <<<"$log")"; exit 1
fi
report=$(awk '/ERROR: (AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer|libFuzzer)|runtime error:|ALARM: working/ {buf = ""} {buf = buf $0 "\n"} END {printf "%s", buf}' <<<"$log")
if ! grep -qE 'ERROR:|runtime error:|ALARM:' <<<"$report"; then
  echo "libhdf5: $(basename "$a"): does not come back"; exit 0
fi
site=$(awk '
  /^ +#[0-9]+ 0x/ {
    mod = $0; sub(/.*\(/, "", mod); sub(/\+0x.*/, "", mod); sub(/\).*/, "", mod)
    fn = ""; if ($3 == "in") fn = $4
    if (mod ~ /libhdf5/) { print "libhdf5 " fn; exit }
    if (mod ~ /libc\.so|ld-linux|libgcc|libstdc\+\+|libm\.so/) next
    if (fn ~ /^(__|fuzzer::|malloc$|calloc$|realloc$|free$|memcpy$|memmove$|memset$|memcmp$|strlen$|strcmp$|strncmp$|strdup$|_start$|main$)/) next
    if (fn == "" && mod ~ /fuzz_/) next
    print "armsweep " fn; exit
  }' <<<"$report")
case $site in
  libhdf5*) echo "libhdf5: $(basename "$a"): $(grep -m1 -oE 'ERROR: .*|runtime error: .*|ALARM: .*' <<<"$report") in ${site#libhdf5 }"; exit 0 ;;
  *) echo "armsweep: $(basename "$a"): $(grep -m1 -oE 'ERROR: .*|runtime error: .*|ALARM: .*' <<<"$report") in ${site#armsweep }"; exit 1 ;;
esac
