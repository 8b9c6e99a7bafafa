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

#include "armsweep.h"
#include "bench.h"

void bench_pipeline(void);

// The table row of one stage: median and percentiles of its time per frame.
static void report(const char* name, double* t, int n) {
  bench_row(name, 44, t, n);
}

static void run(const char* model, double torque) {
  aswModel m;
  aswError err;
  if (asw_loadModel(&m, model, &err) != ASW_OK) {
    printf("bench_pipeline: %s\n", err.msg);
    return;
  }
  benchTurn tn;
  bench_defaultTurn(&tn, torque);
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
  aswLoadOption lite = tn.lo;
  lite.reactions = 0;
  lite.capacity = 0;
  int k = 0, over = 0;
  for (int r = 0; r < REPS; r++) {
    asw_resetData(d);
    for (int i = 0; i < NF; i++) {
      double th, dth, ddth, t = bench_turnFrame(&tn, i, &th, &dth, &ddth);
      aswFrame f;
      double t0 = bench_now();
      asw_solveFrame(&m, d, &tn.opt, &tn.cockpit, th, dth, ddth, &f);
      f.t = t;
      double t1 = bench_now();
      asw_solveLoads(&m, d, &tn.lo, &tn.cockpit, &tn.steer, &f);
      double t2 = bench_now();
      aswFrame g = f;
      asw_solveLoads(&m, d, &lite, &tn.cockpit, &tn.steer, &g);
      double t3 = bench_now();
      if (i == 0) continue;  // the cold start is not a per-frame cost
      over += f.status == ASW_FRAME_OVER_CAPACITY;
      tp[k] = t1 - t0;
      tl[k] = t2 - t1;
      tall[k] = t2 - t0;
      tlite[k] = t3 - t2;
      k++;
    }
  }
  printf(
      "Whole pipeline per frame, default turn (801 frames x %d), %s, %.1f N m torque,\n"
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
