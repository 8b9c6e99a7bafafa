// bench_qp.c: timings of the activation solvers (engine/src/qp.c) against NLopt's SLSQP and
// GLPK on a fixed set of random problems of the model's size (n = 24 muscles, k = 3).
//
// Each solve is repeated in a loop and timed with CLOCK_MONOTONIC; the figure reported per
// method is the median over the problems of the time per solve. The bench driver calls
// bench_qp(); nothing here is a test (no pass/fail), it prints times and ratios.
#include <glpk.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "qp.h"
#include "ref_lp.h"
#include "ref_qp.h"
#include "rng.h"

void bench_qp(void);

enum { kProblems = 2000, kN = 24, kK = 3 };

typedef struct BenchProb_ {
  double W[kK * kN];
  double b[kK];
  double nu_warm[kK];  // dual solution of the problem with b perturbed by up to 1%
} BenchProb;

// The median of the n values (the mean of the middle two when n is even).
static double median(double* v, int n) {
  bench_sort(v, n);
  return (n % 2) ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Moment-arm-like W (force [N] times arms of either sign [m]) and b = W a_true with a_true in
// [0, 1], a fifth of it at 0 and a tenth at 1: the same family as tests/engine/test_qp.c.
static void benchMakeProblems(BenchProb* P) {
  Rng r = {12345};
  for (int p = 0; p < kProblems; p++) {
    double a[kN];
    for (int i = 0; i < kN; i++) {
      double f0 = 30 + 370 * rngUniform(&r);
      for (int j = 0; j < kK; j++)
        P[p].W[j * kN + i] = f0 * (0.08 * rngUniform(&r) - 0.04);
      double u = rngUniform(&r);
      a[i] = u < 0.2 ? 0 : (u < 0.3 ? 1 : rngUniform(&r));
    }
    for (int j = 0; j < kK; j++) {
      double s = 0;
      for (int i = 0; i < kN; i++)
        s += P[p].W[j * kN + i] * a[i];
      P[p].b[j] = s;
    }
    // Warm start: the solution of a neighbouring problem (b changed by up to 1%).
    double bp[kK], aa[kN];
    for (int j = 0; j < kK; j++)
      bp[j] = P[p].b[j] * (1 + 0.02 * (rngUniform(&r) - 0.5));
    memset(P[p].nu_warm, 0, sizeof(P[p].nu_warm));
    aswq_qpSolve(aa, P[p].nu_warm, NULL, P[p].W, bp, 1.0, kN, kK, NULL);
  }
}

// One SLSQP solve, set up included (that is what a caller pays per frame).
static double slsqpSolve(const BenchProb* p, double* a) {
  static const refQpOptions o = {1, 2, 1e-10, 1e-12, 1e-14, 1000};
  double f;
  ref_qpSlsqp(a, &f, p->W, p->b, kN, kK, &o);
  return f;
}

// GLPK: min s s.t. W a = b, a_i - s <= 0, a >= 0 (the demand LP in its direct form), built,
// solved from the standard basis and deleted: the per-frame cost of using GLPK.
static double glpkDemand(const BenchProb* p) {
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MIN);
  glp_add_rows(lp, kK + kN);
  glp_add_cols(lp, kN + 1);
  int ia[1 + kK * kN + 2 * kN], ja[1 + kK * kN + 2 * kN], ne = 0;
  double ar[1 + kK * kN + 2 * kN];
  for (int j = 0; j < kK; j++) {
    glp_set_row_bnds(lp, j + 1, GLP_FX, p->b[j], p->b[j]);
    for (int i = 0; i < kN; i++)
      ne++, ia[ne] = j + 1, ja[ne] = i + 1, ar[ne] = p->W[j * kN + i];
  }
  for (int i = 0; i < kN; i++) {
    glp_set_row_bnds(lp, kK + i + 1, GLP_UP, 0, 0);
    ne++, ia[ne] = kK + i + 1, ja[ne] = i + 1, ar[ne] = 1;
    ne++, ia[ne] = kK + i + 1, ja[ne] = kN + 1, ar[ne] = -1;
    glp_set_col_bnds(lp, i + 1, GLP_LO, 0, 0);
  }
  glp_set_col_bnds(lp, kN + 1, GLP_LO, 0, 0);
  glp_set_obj_coef(lp, kN + 1, 1);
  return ref_glpkSimplex(lp, ne, ia, ja, ar);
}

// Our LP of the demand, in the form aswq_demand solves (max t s.t. W u - t b = 0, 0 <= u <= 1).
static double lpDemand(const BenchProb* p) {
  double A[kK * (kN + 1)], c[kN + 1] = {0}, l[kN + 1] = {0}, u[kN + 1], z[kK] = {0}, x[kN + 1];
  for (int j = 0; j < kK; j++) {
    for (int i = 0; i < kN; i++)
      A[j * (kN + 1) + i] = p->W[j * kN + i];
    A[j * (kN + 1) + kN] = -p->b[j];
  }
  for (int i = 0; i < kN; i++)
    u[i] = 1;
  u[kN] = HUGE_VAL, c[kN] = -1;
  aswLpInfo info;
  aswq_lpSolve(x, NULL, NULL, &info, c, A, z, l, u, kK, kN + 1, NULL);
  return x[kN];
}

// Median time per call [s] of `kind` over the problems, each timed over `reps` calls.
enum { kQpCold, kQpWarm, kSlsqp, kDemand, kLpOnly, kGlpk, kPaper, kPow3, kKinds };

static double benchKind(const BenchProb* P, int kind, int reps, int nprob, double* sink,
                        double* iters) {
  double* t = malloc(sizeof(double) * (size_t)nprob);
  double it_sum = 0;
  for (int p = 0; p < nprob; p++) {
    double a[kN], nu[kK], acc = 0;
    aswQpInfo qi;
    aswDemandInfo di;
    double t0 = bench_now();
    for (int r = 0; r < reps; r++) {
      switch (kind) {
        case kQpCold:
          memset(nu, 0, sizeof(nu));
          aswq_qpSolve(a, nu, &qi, P[p].W, P[p].b, 1.0, kN, kK, NULL);
          acc += a[0];
          break;
        case kQpWarm:
          memcpy(nu, P[p].nu_warm, sizeof(nu));
          aswq_qpSolve(a, nu, &qi, P[p].W, P[p].b, 1.0, kN, kK, NULL);
          acc += a[0];
          break;
        case kPow3:
          memset(nu, 0, sizeof(nu));
          aswq_qpSolvePow(a, nu, &qi, P[p].W, P[p].b, 1.0, 3.0, kN, kK, NULL);
          acc += a[0];
          break;
        case kPaper:
          aswq_qpSolvePaper(a, &qi, P[p].W, P[p].b, NULL, 1.0, kN, kK, NULL);
          acc += a[0];
          break;
        case kSlsqp:
          acc += slsqpSolve(&P[p], a);
          break;
        case kDemand:
          aswq_demand(a, NULL, &di, NULL, P[p].W, P[p].b, kN, kK, NULL);
          acc += di.demand;
          break;
        case kLpOnly:
          acc += lpDemand(&P[p]);
          break;
        default:
          acc += glpkDemand(&P[p]);
          break;
      }
    }
    t[p] = (bench_now() - t0) / reps;
    *sink += acc;
    if (kind == kQpCold || kind == kQpWarm || kind == kPow3 || kind == kPaper) {
      it_sum += qi.iterations;
    } else if (kind == kDemand) {
      it_sum += di.lp_iterations;
    }
  }
  double med = median(t, nprob);
  free(t);
  if (iters) *iters = it_sum / nprob;
  return med;
}

void bench_qp(void) {
  BenchProb* P = malloc(sizeof(BenchProb) * kProblems);
  if (!P) return;
  glp_term_out(GLP_OFF);
  benchMakeProblems(P);
  double sink = 0, it_cold, it_warm, it_pow, it_paper, it_lp;
  // Warm up the caches and the clock, then time.
  benchKind(P, kQpCold, 10, kProblems, &sink, NULL);
  const double qp_cold = benchKind(P, kQpCold, 200, kProblems, &sink, &it_cold);
  const double qp_warm = benchKind(P, kQpWarm, 200, kProblems, &sink, &it_warm);
  const double pow3 = benchKind(P, kPow3, 50, kProblems, &sink, &it_pow);
  const double paper = benchKind(P, kPaper, 20, kProblems, &sink, &it_paper);
  const double slsqp = benchKind(P, kSlsqp, 3, kProblems, &sink, NULL);
  const double demand = benchKind(P, kDemand, 50, kProblems, &sink, &it_lp);
  const double lponly = benchKind(P, kLpOnly, 50, kProblems, &sink, NULL);
  const double glpk = benchKind(P, kGlpk, 5, kProblems, &sink, NULL);
  printf("bench_qp: %d random problems, n = %d muscles, k = %d equations; median time per solve\n",
         kProblems, kN, kK);
  printf("  QP (dual Newton), cold nu = 0          %9.3f us   (%.2f iterations on average)\n",
         1e6 * qp_cold, it_cold);
  printf("  QP (dual Newton), warm from a 1%% nbr   %9.3f us   (%.2f iterations on average)\n",
         1e6 * qp_warm, it_warm);
  printf("  NLopt SLSQP (setup included)           %9.3f us\n", 1e6 * slsqp);
  printf("  ratio SLSQP / QP cold                  %9.1f\n", slsqp / qp_cold);
  printf("  ratio SLSQP / QP warm                  %9.1f\n", slsqp / qp_warm);
  printf("  polynomial p = 3, cold                 %9.3f us   (%.2f iterations on average)\n",
         1e6 * pow3, it_pow);
  printf("  paper scheme (eps %.3g), from min-norm  %9.3f us   (%.1f iterations on average)\n",
         0.01, 1e6 * paper, it_paper);
  printf("  demand: our LP only                    %9.3f us\n", 1e6 * lponly);
  printf("  demand: aswq_demand (LP + QP)          %9.3f us   (%.1f LP iterations on average)\n",
         1e6 * demand, it_lp);
  printf("  demand: GLPK (build + solve + delete)  %9.3f us\n", 1e6 * glpk);
  printf("  ratio GLPK / our LP                    %9.1f\n", glpk / lponly);
  printf("  ratio GLPK / aswq_demand               %9.1f\n", glpk / demand);
  printf("  (checksum %.6g)\n", sink);
  free(P);
}
