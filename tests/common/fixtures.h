// fixtures.h: shared test fixtures (independent of the model-file loader).
//
// fixtures_core.c holds the ones that do not use Criterion, so the benchmark can compile them
// in (tests/bench/bench_common.c); fixtures.c the ones that assert.
#ifndef ASW_TEST_FIXTURES_H
#define ASW_TEST_FIXTURES_H

#include <stddef.h>

#include "armsweep.h"

// The paper's reference model typed in from Tables 1, 3 and 4 (no muscles), in SI units.
// Used to check the loader and to test kinematics without reading a file.
void fixture_paperKinematics(aswModel* m);

// Deterministic uniform random numbers in [0, 1) (xorshift64*), seeded per test.
double fixture_rand(unsigned long long* state);

// A random pose in a broad working range (angles in radians).
void fixture_randomPose(aswPose* p, unsigned long long* state);

// The repository root: $ASW_ROOT (set by tests/run.sh) or, unset or empty, ".".
const char* fixture_root(void);

// out = <root>/<rel>.
void fixture_path(char* out, size_t cap, const char* rel);

// <root>/engine/models (a static buffer).
const char* fixture_modelsDir(void);

// The whole file, NUL-terminated (malloc'd; *len its length without the NUL), or NULL when it
// cannot be read.
char* fixture_readAll(const char* path, size_t* len);

// --- fixtures.c (Criterion) ----------------------------------------------------------------------

// Load engine/models/<name> relative to the repository root; aborts the test on failure with
// the loader's message.
void fixture_loadModel(aswModel* m, const char* name);

// A corpus of malformed inputs: the directory <root>/<rel> (tests/engine/bad_models,
// tests/studies/bad) and its file EXPECTED, one "FILE MESSAGE" a line ('#' lines and empty ones
// skipped). check(path, name, want) runs for every listed file, in order: path is the
// file's, name as listed, want the message expected. Every *.yaml in the directory must be
// listed, and at least `min` files. Returns the number listed.
typedef void (*fixtureCorpusCheck)(const char* path, const char* name, const char* want);
int fixture_corpus(const char* rel, int min, fixtureCorpusCheck check);

// A message expected with a ":LINE:COL:" prefix: `where` must be exactly path:LINE:COL (name
// labels the failure). Nothing to check for other messages.
void fixture_expectWhere(const char* where, const char* path, const char* want, const char* name);

#endif
