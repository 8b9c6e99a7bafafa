// rng.h: splitmix64, the fixed-seed generator of the tests that draw random problems and points
// (tests/engine/test_qp.c, tests/geometry/test_geom.c, tests/bench/bench_qp.c): every run draws
// the same numbers. Header-only, without Criterion, so the benchmark has it too.
#ifndef ASW_TEST_RNG_H
#define ASW_TEST_RNG_H

#include <stdint.h>

typedef struct Rng_ {
  uint64_t s;
} Rng;

static inline uint64_t rngNext(Rng* r) {
  uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Uniform in [0, 1), 53 bits.
static inline double rngUniform(Rng* r) {
  return (double)(rngNext(r) >> 11) * 0x1.0p-53;
}

// Uniform in [lo, hi).
static inline double rngRange(Rng* r, double lo, double hi) {
  return lo + (hi - lo) * rngUniform(r);
}

#endif
