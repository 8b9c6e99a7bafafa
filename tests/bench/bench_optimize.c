// bench_optimize.c: `armsweep optimize` against the grid sweep on the shipped studies
// (studies/knob-placement.yaml, studies/disability-profiles.yaml, each with the default
// optimize section): evaluations per second on one and two threads, and the evaluations the
// optimizer needs against the cases of the grid, with the demand each reaches. Ratios and
// rates, not a test: nothing here fails on a slow machine.
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "fixtures.h"
#include "optimize.h"
#include "study.h"

void bench_optimize(void);

static int loadWithOptimize(aswsStudy* s, const char* rel) {
  char path[1024], dir[1024];
  fixture_path(path, sizeof(path), rel);
  fixture_path(dir, sizeof(dir), "studies");
  size_t len = 0;
  char* text = fixture_readAll(path, &len);
  if (!text) return -1;
  static const char sec[] = "optimize:\n  objective: demand\n";
  char* t = realloc(text, len + sizeof(sec));
  if (!t) return free(text), -1;
  memcpy(t + len, sec, sizeof(sec));
  aswError err;
  aswStatus st =
      asws_loadStudyString(s, t, len + sizeof(sec) - 1, rel, dir, fixture_modelsDir(), &err);
  free(t);
  if (st != ASW_OK) fprintf(stderr, "bench_optimize: %s\n", err.msg);
  return st == ASW_OK ? 0 : -1;
}

// The grid: every case of the study evaluated as the optimizer evaluates (asws_optEvaluate), on
// `threads` threads; the best feasible demand of each problem into best[] (NaN: none).
static double gridSweep(const aswsStudy* s, int threads, double* best) {
  const int np = s->opt.nproblems;
  for (int j = 0; j < np; j++)
    best[j] = (double)NAN;
  aswsOptEval* ev = calloc((size_t)s->ncases, sizeof(*ev));
  if (!ev) return -1;
  const double t0 = bench_now();
#pragma omp parallel num_threads(threads)
  {
    aswData* d = asw_makeData(&s->subjects[0].model);
#pragma omp for schedule(dynamic, 1)
    for (int64_t i = 0; i < s->ncases; i++) {
      double p[ASWS_NPARAM];
      int subj;
      asws_caseParams(s, i, p, &subj);
      if (d) asws_optEvaluate(s, d, p, subj, NULL, &ev[i]);
    }
    asw_freeData(d);
  }
  const double wall = bench_now() - t0;
  // The problem of each case: the one whose parameters it shares.
  for (int j = 0; j < np; j++) {
    double q[ASWS_NPARAM];
    int subj;
    asws_optProblem(s, j, q, &subj);
    for (int64_t i = 0; i < s->ncases; i++) {
      double p[ASWS_NPARAM];
      int si;
      asws_caseParams(s, i, p, &si);
      int same = si == subj;
      for (int k = 0; k < ASWS_NPARAM && same; k++) {
        int design = 0;
        for (int v = 0; v < s->opt.nvar; v++)
          design |= s->opt.var[v] == k;
        same = design || p[k] == q[k];
      }
      if (same && ev[i].feasible && !(ev[i].demand >= best[j])) best[j] = ev[i].demand;
    }
  }
  free(ev);
  return wall;
}

static void benchStudy(const char* rel) {
  aswsStudy s;
  if (loadWithOptimize(&s, rel) != 0) return;
  const int np = s.opt.nproblems;
  double* gbest = malloc(sizeof(double) * (size_t)np);
  if (!gbest) {
    asws_freeStudy(&s);
    return;
  }
  const double gwall = gridSweep(&s, 2, gbest);
  printf("  %s: %d problem%s, grid %lld cases (%.1f per problem), %.0f cases/s on 2 threads\n", rel,
         np, np == 1 ? "" : "s", (long long)s.ncases, (double)s.ncases / np,
         (double)s.ncases / gwall);
  for (int threads = 1; threads <= 2; threads++) {
    aswsOptOptions o;
    memset(&o, 0, sizeof(o));
    o.threads = threads;
    aswsOptResult r;
    const int rc = asws_optimize(&s, &o, &r);
    if (rc != 0 && rc != 3) {
      printf("    optimize failed (%d): %s\n", rc, r.msg);
      asws_optResultFree(&r);
      break;
    }
    int reached = 0, below = 0, found = 0;
    double worst = 0;
    for (int j = 0; j < np; j++) {
      if (r.problems[j].best < 0 || isnan(gbest[j])) continue;
      const double d = r.history[r.problems[j].best].demand, rel_d = (d - gbest[j]) / gbest[j];
      found++;
      reached += rel_d <= 0.005;
      below += rel_d < 0;
      if (rel_d > worst) worst = rel_d;
    }
    printf(
        "    optimize -j%d: %lld evaluations (%.1f per problem, grid/optimizer %.2f) in %.2f s, "
        "%.0f evaluations/s\n",
        threads, (long long)r.computed, (double)r.computed / np,
        (double)s.ncases / (double)r.computed, r.wall_s, (double)r.computed / r.wall_s);
    if (threads == 1) {
      printf(
          "      against the grid: %d of %d problems within 0.5 %% of its best demand (%d "
          "below it), the worst %+.1f %%\n",
          reached, found, below, 100 * worst);
    }
    asws_optResultFree(&r);
  }
  free(gbest);
  asws_freeStudy(&s);
}

void bench_optimize(void) {
  printf("optimize (default stages: DIRECT-L 40, BOBYQA 2 x 30; docs/optimize.md)\n");
  benchStudy("studies/knob-placement.yaml");
  benchStudy("studies/disability-profiles.yaml");
}
