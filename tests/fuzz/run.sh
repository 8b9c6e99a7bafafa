#!/usr/bin/env bash
# Build and run the libFuzzer targets (clang) against BUILD/libarmsweep.a for SECONDS in all.
#   bash tests/fuzz/run.sh BUILD SECONDS      (make fuzz does this with build-fuzz)
# Seeds: the malformed-study and malformed-model corpora, the shipped files and the inputs of
# earlier findings (tests/fuzz/regress: each is run first, so a regression fails at once). A crash, a
# leak or a hang (-timeout) fails the run; the failing input is left in BUILD/fuzz/.
# FUZZ_SEED=N fixes libFuzzer's seed (CI does, so a failure there can be replayed with the same
# seed); unset, each run draws its own.
set -eu
BUILD=${1:-build-fuzz}
SECONDS_ALL=${2:-60}
cd "$(dirname "$0")/../.."
OUT=$BUILD/fuzz
mkdir -p "$OUT"
LIBS="$(pkg-config --libs hdf5-serial nlopt libfyaml libcjson) -lhdf5_hl -lglpk -lgmp -lmpfr -lz -lm -lstdc++"
CFLAGS="-std=c11 -D_XOPEN_SOURCE=700 -g -O1 -fopenmp -fsanitize=address,undefined,fuzzer \
  -fno-omit-frame-pointer -Iengine/include -Igeometry -Istudies $(pkg-config --cflags hdf5-serial)"
targets="fuzz_study fuzz_model"
per=$(( SECONDS_ALL / 2 )); [ "$per" -ge 1 ] || per=1
for t in $targets; do
  # Link with clang++: the library holds the C++ geometry shim, whose UBSan checks (vptr)
  # need the sanitizers' C++ runtime.
  clang $CFLAGS -c -o "$OUT/$t.o" "tests/fuzz/$t.c"
  clang++ -g -fopenmp -fsanitize=address,undefined,fuzzer -o "$OUT/$t" "$OUT/$t.o" \
    "$BUILD/libarmsweep.a" $LIBS
done
mkdir -p "$OUT/corpus_study" "$OUT/corpus_model"
cp tests/studies/bad/*.yaml studies/*.yaml tests/studies/*.yaml tests/fuzz/regress/*.yaml \
  "$OUT/corpus_study/" 2>/dev/null || true
cp tests/engine/bad_models/*.yaml engine/models/*.yaml tests/fuzz/regress/*.yaml \
  "$OUT/corpus_model/" 2>/dev/null || true
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}:allocator_may_return_null=1
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/lsan.supp:print_suppressions=0}
for t in $targets; do
  corpus=$OUT/corpus_${t#fuzz_}
  echo "fuzz: $t for ${per}s"
  ( cd "$OUT" && "./$t" -max_total_time="$per" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
      ${FUZZ_SEED:+-seed=$FUZZ_SEED} -print_final_stats=1 "corpus_${t#fuzz_}" ) 2>&1 | tail -n 12
  status=${PIPESTATUS[0]}
  [ "$status" = 0 ] || { echo "fuzz: $t failed (status $status)"; exit 1; }
done
echo "fuzz: no crash, leak or hang"
