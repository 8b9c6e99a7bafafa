// bench_main.c: entry point of `make bench` (build/bench). Each benchmark prints its own
// table; none of them is a test (nothing here fails on a slow machine).
//
// build/bench [NAME ...] runs only the named benchmarks (posture, pipeline, qp, geometry,
// studies); without names it runs all of them.
#include <stdio.h>
#include <string.h>

void bench_posture(void);
void bench_pipeline(void);
// Written separately; each runs only when it is linked in.
__attribute__((weak)) void bench_qp(void);
__attribute__((weak)) void bench_studies(void);
__attribute__((weak)) void bench_geometry(void);

static int wanted(int argc, char** argv, const char* name) {
  if (argc < 2) return 1;
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], name) == 0) return 1;
  }
  return 0;
}

int main(int argc, char** argv) {
  static const char* known[] = {"posture", "pipeline", "qp", "geometry", "studies"};
  for (int i = 1; i < argc; i++) {
    int ok = 0;
    for (size_t k = 0; k < sizeof(known) / sizeof(known[0]); k++) ok |= !strcmp(argv[i], known[k]);
    if (!ok) {
      fprintf(stderr, "bench: unknown benchmark '%s' (posture, pipeline, qp, geometry, studies)\n",
              argv[i]);
      return 2;
    }
  }
  const char* sep = "";
  if (wanted(argc, argv, "posture")) {
    bench_posture();
    sep = "\n";
  }
  if (wanted(argc, argv, "pipeline")) {
    printf("%s", sep);
    bench_pipeline();
    sep = "\n";
  }
  if (bench_qp && wanted(argc, argv, "qp")) {
    printf("%s", sep);
    bench_qp();
    sep = "\n";
  }
  if (bench_geometry && wanted(argc, argv, "geometry")) {
    printf("%s", sep);
    bench_geometry();
    sep = "\n";
  }
  if (bench_studies && wanted(argc, argv, "studies")) {
    printf("%s", sep);
    bench_studies();
  }
  return 0;
}
