// bench_posture.c: time per frame of the posture solver along the shipped default turn, and
// the same frames solved by NLopt's SLSQP (tests/common/ref_posture.c) in the same run.
//
// Default cockpit, min-jerk turn 0 -> pi over 8 s sampled at 100 Hz (801 frames), one thread.
// armsweep: asw_solvePosture warm-started frame to frame (the turn repeated REPS times, each
// repetition from a reset workspace; its cold first frame is timed apart), and asw_solveFrame
// (posture plus velocities and accelerations). SLSQP: the 7 joint coordinates and the 5 grip
// equations, each frame started from the previous frame's SLSQP solution, one SLSQP run per
// frame with tight tolerances; also the 24 body coordinates with all 22 equations (the
// posture tests' reference). Times are per frame from clock_gettime(CLOCK_MONOTONIC), sorted
// for the median and the 90th percentile.
#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armsweep.h"
#include "bench.h"
#include "fixtures.h"
#include "kinematics.h"
#include "ref_posture.h"

void bench_posture(void);

enum { NFRAME = 801, REPS = 100, REPS_FRAME = 20, REPS_SLSQP = 20, REPS_BODY = 4 };

// The paper's kinematic model (Tables 1, 3, 4), under its own name in the table's title.
static void paperModel(aswModel* m) {
  fixture_paperKinematics(m);
  snprintf(m->name, sizeof(m->name), "paper (built in)");
}

static int cmpInt(const void* a, const void* b) {
  int x = *(const int*)a, y = *(const int*)b;
  return (x > y) - (x < y);
}

typedef struct {
  double median, p90;  // [s]
  int iters;           // median iterations or evaluations
  int n;               // samples
} Stat;

static Stat stats(double* t, int* it, int n) {
  Stat s;
  bench_sort(t, n);
  qsort(it, (size_t)n, sizeof(int), cmpInt);
  s.median = t[n / 2];
  s.p90 = t[(int)(0.9 * (n - 1))];
  s.iters = it[n / 2];
  s.n = n;
  return s;
}

static void row(const char* name, const char* unit, Stat s) {
  printf("  %-40s %10.2f %10.2f %10d %-5s %8d\n", name, 1e6 * s.median, 1e6 * s.p90, s.iters, unit,
         s.n);
}

// How SLSQP's solutions along the turn compare with armsweep's (its first repetition).
typedef struct {
  double maxdH;  // max |H - H_armsweep|
  double maxda;  // max |alpha - alpha_armsweep| [rad] (joint coordinates)
  int failed;    // frames SLSQP failed on (joint coordinates)
} Agree;

// SLSQP along the turn, in joint (body = 0) or body coordinates (body = 1), `reps` times: each
// frame started from the previous frame's SLSQP solution, frame 0 from armsweep's frame-0
// posture (armsweep's cold start is not timed against it). The times and evaluations of frames
// 1-800 go to t and it.
static Stat slsqpTurn(int body, int reps, const aswModel* m, const aswCockpit* c,
                      const double* theta, const aswFrame* ref, const refOptions* ro, double* t,
                      int* it, Agree* ag) {
  int k = 0;
  for (int r = 0; r < reps; r++) {
    aswPose p = ref[0].pose;
    aswBodies bs = ref[0].bodies;
    for (int i = 0; i < NFRAME; i++) {
      aswGrip g;
      refInfo info;
      int res;
      double a = bench_now();
      asw_grip(c, theta[i], &g);
      if (body)
        res = ref_solveBodies(m, &g, &bs, ro, &bs, &info);
      else
        res = ref_solveJoints(m, &g, &p, ro, &p, &info);
      double b = bench_now();
      if (i > 0) {
        t[k] = b - a;
        it[k++] = info.evals;
      }
      if (r > 0) continue;
      ag->maxdH = fmax(ag->maxdH, fabs(info.H - ref[i].H));
      if (body) continue;
      aswKin kin;
      double al[ASW_NANGLE];
      aswk_forward(m, &p, &kin);
      aswk_angles(m, &kin, al, NULL);
      for (int j = 0; j < ASW_NANGLE; j++)
        ag->maxda = fmax(ag->maxda, fabs(al[j] - ref[i].alpha[j]));
      if (res < 0 && res != NLOPT_ROUNDOFF_LIMITED) ag->failed++;
      if (info.residual > 1e-10) ag->failed++;
    }
  }
  return stats(t, it, k);
}

void bench_posture(void) {
  aswModel m;
  paperModel(&m);
  benchTurn tn;
  bench_defaultTurn(&tn, 0);
  static double theta[NFRAME], dtheta[NFRAME], ddtheta[NFRAME];
  for (int i = 0; i < NFRAME; i++)
    asw_profileEval(&tn.profile, i / 100.0, &theta[i], &dtheta[i], &ddtheta[i]);

  const int nw = REPS * (NFRAME - 1);
  double* tw = malloc(sizeof(double) * (size_t)nw);
  int* iw = malloc(sizeof(int) * (size_t)nw);
  double tcold[REPS];
  int icold[REPS];
  static aswFrame ref[NFRAME];
  aswData* d = asw_makeData(&m);
  if (!tw || !iw || !d) {
    printf("bench_posture: out of memory\n");
    free(tw);
    free(iw);
    asw_freeData(d);
    return;
  }
  const double t0 = bench_now();

  // armsweep: asw_solvePosture.
  int k = 0, nonconv = 0;
  for (int r = 0; r < REPS; r++) {
    asw_resetData(d);
    for (int i = 0; i < NFRAME; i++) {
      aswFrame f;
      double a = bench_now();
      asw_solvePosture(&m, d, &tn.opt, &tn.cockpit, theta[i], &f);
      double b = bench_now();
      if (f.status != ASW_FRAME_OK && f.status != ASW_FRAME_JOINT_LIMIT) nonconv++;
      if (i == 0) {
        tcold[r] = b - a;
        icold[r] = f.iterations;
      } else {
        tw[k] = b - a;
        iw[k++] = f.iterations;
      }
      if (r == 0) ref[i] = f;
    }
  }
  Stat sPost = stats(tw, iw, k);
  Stat sCold = stats(tcold, icold, REPS);

  // armsweep: asw_solveFrame (posture, then velocities and accelerations).
  k = 0;
  for (int r = 0; r < REPS_FRAME; r++) {
    asw_resetData(d);
    for (int i = 0; i < NFRAME; i++) {
      aswFrame f;
      double a = bench_now();
      asw_solveFrame(&m, d, &tn.opt, &tn.cockpit, theta[i], dtheta[i], ddtheta[i], &f);
      double b = bench_now();
      if (i > 0) {
        tw[k] = b - a;
        iw[k++] = f.iterations;
      }
    }
  }
  Stat sFrame = stats(tw, iw, k);

  // SLSQP: one run per frame (tight tolerances), in joint coordinates and, for scale, in the
  // body coordinates of the posture tests' reference.
  refOptions ro;
  ref_defaultOptions(&ro);
  ro.maxpass = 1;
  Agree aj = {0, 0, 0}, ab = {0, 0, 0};
  Stat sJoint = slsqpTurn(0, REPS_SLSQP, &m, &tn.cockpit, theta, ref, &ro, tw, iw, &aj);
  Stat sBody = slsqpTurn(1, REPS_BODY, &m, &tn.cockpit, theta, ref, &ro, tw, iw, &ab);
  const double total = bench_now() - t0;

  printf(
      "posture benchmark: default turn (default cockpit, min-jerk 0 -> pi in 8 s at 100 Hz, "
      "%d frames), model %s, one thread\n",
      NFRAME, m.name);
  printf("  %-40s %10s %10s %10s %-5s %8s\n", "solver (warm-started, frames 1-800)", "median",
         "p90", "median", "", "samples");
  printf("  %-40s %10s %10s %10s %-5s %8s\n", "", "[us]", "[us]", "", "", "");
  row("armsweep asw_solvePosture", "iter", sPost);
  row("armsweep asw_solveFrame (+ vel, acc)", "iter", sFrame);
  row("NLopt SLSQP, 7 joint coordinates", "evals", sJoint);
  row("NLopt SLSQP, 24 body coordinates", "evals", sBody);
  row("armsweep cold start (frame 0, multistart)", "iter", sCold);
  printf("  ratio SLSQP (joint coordinates) / armsweep, median time per frame: %.1f\n",
         sJoint.median / sPost.median);
  printf("  ratio SLSQP (body coordinates) / armsweep, median time per frame:  %.1f\n",
         sBody.median / sPost.median);
  printf(
      "  same solutions: SLSQP (joint) vs armsweep max |dH| %.2e, max |d alpha| %.2e rad; "
      "SLSQP (body) max |dH| %.2e\n",
      aj.maxdH, aj.maxda, ab.maxdH);
  printf("  armsweep frames not converged: %d; SLSQP (joint) frames failed: %d\n", nonconv,
         aj.failed);
  printf(
      "  SLSQP tolerances: xtol_rel %.0e, ftol_rel %.0e, constraints %.0e, one run per frame;"
      " armsweep: posture_tol %.0e, constraint_tol %.0e\n",
      ro.xtol_rel, ro.ftol_rel, ro.ctol, tn.opt.posture_tol, tn.opt.constraint_tol);
  printf("  total benchmark time %.1f s\n", total);
  free(tw);
  free(iw);
  asw_freeData(d);
}
