// bench_studies.c: the study runner on a prefix of the overnight study (studies/overnight.yaml).
//
// Each measurement runs in a child process (fork) so that its peak memory (VmHWM from
// /proc/self/status) is its own: cases/s and frames/s with 1 and 2 threads, the scaling, the
// peak memory against the number of cases (target: flat), and the share of the wall time the
// writer thread spends writing shards (target <= 5 %).
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bench.h"
#include "fixtures.h"
#include "study.h"

void bench_studies(void);

typedef struct {
  double wall, write, write_cpu, cases, frames, hwm_mb;
  int rc;
} Result;

static double vmHWM(void) {
  FILE* f = fopen("/proc/self/status", "r");
  if (!f) return -1;
  char line[256];
  double kb = -1;
  while (fgets(line, sizeof(line), f)) {
    if (strncmp(line, "VmHWM:", 6) == 0) kb = atof(line + 6);
  }
  fclose(f);
  return kb / 1024;
}

static void runChild(const char* study, int threads, long cases, int fd) {
  Result r;
  memset(&r, 0, sizeof(r));
  char tmpl[] = "/tmp/armsweep-bench-XXXXXX";
  aswsStudy s;
  aswError err;
  r.rc = -1;
  if (asws_loadStudy(&s, study, fixture_modelsDir(), &err) == ASW_OK && mkdtemp(tmpl)) {
    char out[1100];
    snprintf(out, sizeof(out), "%s/run", tmpl);
    aswsRunOptions o;
    memset(&o, 0, sizeof(o));
    o.out_dir = out;
    o.threads = threads;
    o.progress = ASWS_PROGRESS_NONE;
    o.case_limit = cases;
    o.shard_cases = 256;
    o.command_line = "bench_studies";
    aswsRunReport rep;
    r.rc = asws_run(&s, &o, &rep);
    r.wall = rep.wall_s;
    r.write = rep.write_s;
    r.write_cpu = rep.write_cpu_s;
    r.cases = (double)rep.computed;
    r.frames = (double)rep.frames;
    r.hwm_mb = vmHWM();
    char cmd[1200];
    snprintf(cmd, sizeof(cmd), "rm -rf '%s'", tmpl);
    if (system(cmd) != 0) r.rc = -2;
    asws_freeStudy(&s);
  } else {
    fprintf(stderr, "bench_studies: %s\n", err.msg);
  }
  ssize_t w = write(fd, &r, sizeof(r));
  (void)w;
  _exit(0);
}

// The hardware's own scaling, for comparison: the same cases computed by a plain OpenMP loop
// (asws_runCase, dynamic schedule), nothing stored.
static void plainChild(const char* study, int threads, long cases, int fd) {
  Result r;
  memset(&r, 0, sizeof(r));
  aswsStudy s;
  aswError err;
  r.rc = -1;
  if (asws_loadStudy(&s, study, fixture_modelsDir(), &err) == ASW_OK) {
    const double t0 = omp_get_wtime();
#pragma omp parallel num_threads(threads)
    {
      aswData* d = asw_makeData(&s.subjects[0].model);
      aswsRecord rec;
      const int ok = d && asws_recordInit(&rec, &s) == ASW_OK;
#pragma omp for schedule(dynamic, 1)
      for (long c = 0; c < cases; c++) {
        if (ok) asws_runCase(&s, d, c, &rec);
      }
      if (ok) asws_recordFree(&rec);
      asw_freeData(d);
    }
    r.wall = omp_get_wtime() - t0;
    r.cases = (double)cases;
    r.rc = 0;
    asws_freeStudy(&s);
  }
  ssize_t w = write(fd, &r, sizeof(r));
  (void)w;
  _exit(0);
}

// Run child(study, threads, cases, fd) in a child process and read its Result from the pipe.
static Result inChild(void (*child)(const char*, int, long, int), const char* study, int threads,
                      long cases) {
  Result r;
  memset(&r, 0, sizeof(r));
  r.rc = -1;
  int p[2];
  if (pipe(p) != 0) return r;
  fflush(stdout);
  pid_t pid = fork();
  if (pid == 0) {
    close(p[0]);
    child(study, threads, cases, p[1]);
  }
  close(p[1]);
  if (pid > 0 && read(p[0], &r, sizeof(r)) != (ssize_t)sizeof(r)) r.rc = -1;
  close(p[0]);
  if (pid > 0) waitpid(pid, NULL, 0);
  return r;
}

static Result measure(const char* study, int threads, long cases) {
  return inChild(runChild, study, threads, cases);
}

static Result measurePlain(const char* study, int threads, long cases) {
  return inChild(plainChild, study, threads, cases);
}

static double median3(double a, double b, double c) {
  double v[3] = {a, b, c};
  return bench_median(v, 3);
}

void bench_studies(void) {
  enum { REPS = 3 };

  char study[1024];
  fixture_path(study, sizeof(study), "studies/overnight.yaml");
  const long n = 3000;
  printf(
      "\n== study runner: the first %ld cases of studies/overnight.yaml (101 frames each);\n"
      "   -j1 and -j2 interleaved %d times, medians (single runs vary by 10-20 %% here)\n",
      n, REPS);
  // The whole-run figures include fixed, serial costs (loading, the manifest, building the
  // results index over all of the study's 1240 shards) that an overnight run pays once; the
  // cases themselves are what scales. The fixed part is measured with 2-case runs and taken out.
  Result r[2][REPS], f[2][REPS];
  double rate[2][REPS], comp[2][REPS], wr[2][REPS], wc[2][REPS], fx[2][REPS], plain[2][REPS];
  for (int k = 0; k < REPS; k++) {
    for (int t = 0; t < 2; t++) {
      Result pl = measurePlain(study, t + 1, n / 2);
      plain[t][k] = pl.rc == 0 ? pl.cases / pl.wall : 0;
      r[t][k] = measure(study, t + 1, n);
      f[t][k] = measure(study, t + 1, 2);
      if (r[t][k].rc < 0 || f[t][k].rc < 0 || !(r[t][k].wall > f[t][k].wall)) {
        printf("study runner: the runs failed (rc %d, %d)\n", r[t][k].rc, f[t][k].rc);
        return;
      }
      rate[t][k] = r[t][k].cases / r[t][k].wall;
      comp[t][k] = (r[t][k].cases - f[t][k].cases) / (r[t][k].wall - f[t][k].wall);
      wr[t][k] = 100 * r[t][k].write / r[t][k].wall;
      wc[t][k] = 100 * r[t][k].write_cpu / r[t][k].wall;
      fx[t][k] = f[t][k].wall;
    }
  }
  // Writer share: elapsed time in the shard writes (on 2 cores at -j2 the writer shares them
  // with both workers, so this includes time it waits for a core) and its own CPU time.
  double med[2];
  for (int t = 0; t < 2; t++) {
    med[t] = median3(comp[t][0], comp[t][1], comp[t][2]);
    const double rt = median3(rate[t][0], rate[t][1], rate[t][2]);
    printf(
        "  -j%d: %6.1f cases/s %8.0f frames/s (whole runs)  writer busy %.2f%% of wall (CPU "
        "%.2f%%)  peak %.0f MB\n",
        t + 1, rt, rt * r[t][0].frames / r[t][0].cases, median3(wr[t][0], wr[t][1], wr[t][2]),
        median3(wc[t][0], wc[t][1], wc[t][2]), r[t][0].hwm_mb);
    printf("       case computation %.1f cases/s (runs: %.1f, %.1f, %.1f); fixed cost %.2f s\n",
           med[t], comp[t][0], comp[t][1], comp[t][2], median3(fx[t][0], fx[t][1], fx[t][2]));
  }
  printf("  scaling -j2 / -j1, whole runs: %.2fx\n",
         median3(rate[1][0], rate[1][1], rate[1][2]) / median3(rate[0][0], rate[0][1], rate[0][2]));
  const double p1 = median3(plain[0][0], plain[0][1], plain[0][2]);
  const double p2 = median3(plain[1][0], plain[1][1], plain[1][2]);
  printf("  scaling -j2 / -j1 of the case computation: %.2fx (target >= 1.9x on 2 cores)\n",
         med[1] / med[0]);
  printf(
      "  reference, a plain OpenMP loop over the first %ld cases (nothing stored): %.1f / %.1f "
      "cases/s, scaling %.2fx; the runner's scaling relative to it: %.2f\n",
      n / 2, p1, p2, p2 / p1, (med[1] / med[0]) / (p2 / p1));
  printf("  peak memory against cases (-j2):");
  const long sizes[3] = {250, 750, 1500};
  for (int i = 0; i < 3; i++) {
    Result m = measure(study, 2, sizes[i]);
    printf("  %ld: %.0f MB", sizes[i], m.hwm_mb);
  }
  printf("  (target: flat)\n");
}
