// bench_main.c: entry point of `make bench` (build/bench). Each benchmark prints its own
// table; none of them is a test (nothing here fails on a slow machine).
//
// build/bench [NAME ...] runs only the named benchmarks (posture, pipeline, qp, geometry,
// studies, optimize); without names it runs all of them.
#include <stdio.h>
#include <string.h>

void bench_posture(void);
void bench_pipeline(void);
// Written separately; each runs only when it is linked in.
__attribute__((weak)) void bench_qp(void);
__attribute__((weak)) void bench_studies(void);
__attribute__((weak)) void bench_geometry(void);
__attribute__((weak)) void bench_optimize(void);

static int wanted(int argc, char** argv, const char* name) {
  if (argc < 2) return 1;
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], name) == 0) return 1;
  }
  return 0;
}

// In the order they run; a benchmark not linked in has a null entry point.
static const struct {
  const char* name;
  void (*run)(void);
} kBenches[] = {{"posture", bench_posture}, {"pipeline", bench_pipeline},
                {"qp", bench_qp},           {"geometry", bench_geometry},
                {"studies", bench_studies}, {"optimize", bench_optimize}};

enum { NBENCH = sizeof(kBenches) / sizeof(kBenches[0]) };

int main(int argc, char** argv) {
  for (int i = 1; i < argc; i++) {
    int ok = 0;
    for (int k = 0; k < NBENCH; k++)
      ok |= !strcmp(argv[i], kBenches[k].name);
    if (!ok) {
      fprintf(
          stderr,
          "bench: unknown benchmark '%s' (posture, pipeline, qp, geometry, studies, optimize)\n",
          argv[i]);
      return 2;
    }
  }
  const char* sep = "";
  for (int k = 0; k < NBENCH; k++) {
    if (!kBenches[k].run || !wanted(argc, argv, kBenches[k].name)) continue;
    printf("%s", sep);
    kBenches[k].run();
    sep = "\n";
  }
  return 0;
}
