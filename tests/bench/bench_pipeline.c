// bench_pipeline.c: the whole single-case pipeline per frame along the default turn: posture
// with velocities and accelerations (asw_solveFrame), then inverse dynamics, activations,
// demand, capacity and reactions (asw_solveLoads). One thread, warm; median and percentiles
// over repeated turns. Two settings: the paper model against 0.5 N m (over capacity on most
// frames, where the demand's own activations are computed too) and the corrected design
// model against the 1 N m of the shipped design studies.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "armsweep.h"

void bench_pipeline(void);

static double nowSec(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmpD(const void* a, const void* b) {
  double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

static void report(const char* name, double* t, int n) {
  qsort(t, (size_t)n, sizeof(double), cmpD);
  printf("  %-44s median %7.2f us   p10 %7.2f   p90 %7.2f   p99 %7.2f\n", name, 1e6 * t[n / 2],
         1e6 * t[n / 10], 1e6 * t[(9 * n) / 10], 1e6 * t[(99 * n) / 100]);
}

static void run(const char* model, double torque) {
  aswModel m;
  aswError err;
  if (asw_loadModel(&m, model, &err) != ASW_OK) {
    printf("bench_pipeline: %s\n", err.msg);
    return;
  }
  aswCockpit c;
  asw_defaultCockpit(&c);
  aswOption opt;
  asw_defaultOption(&opt);
  aswSteering st;
  memset(&st, 0, sizeof(st));
  st.mode = ASW_KNOB_TORQUE;
  st.torque = torque;
  aswProfile pr;
  asw_profileMinJerk(&pr, 0, M_PI, 8);
  aswData* d = asw_makeData(&m);
  if (!d) return;
  enum { NF = 801, REPS = 10 };
  const int n = (NF - 1) * REPS;
  double* tp = malloc(sizeof(double) * (size_t)n * 4);
  if (!tp) {
    asw_freeData(d);
    return;
  }
  double *tl = tp + n, *tall = tl + n, *tlite = tall + n;
  aswLoadOption lo, lite;
  asw_defaultLoadOption(&lo);
  lite = lo;
  lite.reactions = 0;
  lite.capacity = 0;
  int k = 0, over = 0;
  for (int r = 0; r < REPS; r++) {
    asw_resetData(d);
    for (int i = 0; i < NF; i++) {
      double t = i * 0.01, th, dth, ddth;
      asw_profileEval(&pr, t, &th, &dth, &ddth);
      aswFrame f;
      double t0 = nowSec();
      asw_solveFrame(&m, d, &opt, &c, th, dth, ddth, &f);
      f.t = t;
      double t1 = nowSec();
      asw_solveLoads(&m, d, &lo, &c, &st, &f);
      double t2 = nowSec();
      aswFrame g = f;
      asw_solveLoads(&m, d, &lite, &c, &st, &g);
      double t3 = nowSec();
      if (i == 0) continue;  // the cold start is not a per-frame cost
      over += f.status == ASW_FRAME_OVER_CAPACITY;
      tp[k] = t1 - t0;
      tl[k] = t2 - t1;
      tall[k] = t2 - t0;
      tlite[k] = t3 - t2;
      k++;
    }
  }
  printf("Whole pipeline per frame, default turn (801 frames x %d), %s, %.1f N m torque,\n"
         "one core, warm; over capacity on %.0f%% of the frames:\n",
         REPS, model, torque, 100.0 * over / k);
  report("posture + velocities (asw_solveFrame)", tp, k);
  report("loads: dynamics, QP, demand, capacity, reactions", tl, k);
  report("loads without capacity and reactions", tlite, k);
  report("whole pipeline (frame + loads)", tall, k);
  free(tp);
  asw_freeData(d);
}

void bench_pipeline(void) {
  run("engine/models/paper.yaml", 0.5);
  printf("\n");
  run("engine/models/corrected.yaml", 1.0);
}
