// test_qp.c: tests of the activation solvers (engine/src/qp.c).
//
// Every solver is checked against answers it did not compute itself: the optimality (KKT)
// conditions, NLopt's SLSQP, a dense primal active-set method written below, GLPK's simplex
// (its optimal basis re-evaluated in long double), and bisection. Problems are random with fixed
// seeds; each test logs what it measured (counts, largest residuals and differences).
#include <criterion/criterion.h>
#include <criterion/logging.h>
#include <math.h>
#include <nlopt.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qp.h"
#include "ref_lp.h"
#include "ref_qp.h"
#include "rng.h"

//------------------------------------------------------------------------------------------------
// Problem generators (random numbers: rng.h).

typedef struct Prob_ {
  int n, k;
  double c;
  double W[ASW_QP_MAXK * ASW_QP_MAXN];
  double b[ASW_QP_MAXK];
  double atrue[ASW_QP_MAXN];
} Prob;

// Moment-arm-like W: column i is F0_i [N] times moment arms of either sign [m].
static void genW(Rng* r, double* W, int n, int k) {
  for (int i = 0; i < n; i++) {
    double f0 = rngRange(r, 30, 400);
    for (int j = 0; j < k; j++)
      W[j * n + i] = f0 * rngRange(r, -0.04, 0.04);
  }
}

static void mulW(double* out, const double* W, const double* a, int n, int k) {
  for (int j = 0; j < k; j++) {
    double s = 0;
    for (int i = 0; i < n; i++)
      s += W[j * n + i] * a[i];
    out[j] = s;
  }
}

// Feasible problem: a_true in [0, c]^n with about 20% at 0 and 10% at c, b = W a_true.
static void genProblem(Rng* r, Prob* p, int n, int k, double c) {
  memset(p, 0, sizeof(*p));
  p->n = n, p->k = k, p->c = c;
  genW(r, p->W, n, k);
  for (int i = 0; i < n; i++) {
    double u = rngUniform(r);
    p->atrue[i] = u < 0.2 ? 0 : (u < 0.3 ? c : rngRange(r, 0, c));
  }
  mulW(p->b, p->W, p->atrue, n, k);
}

static double probScale(const Prob* p) {
  double s = 0;
  for (int j = 0; j < p->k; j++) {
    double rs = 0;
    for (int i = 0; i < p->n; i++)
      rs += fabs(p->W[j * p->n + i]);
    s = fmax(s, fmax(fabs(p->b[j]), p->c * rs));
  }
  return s;
}

// Support function of the zonotope {W a : 0 <= a <= c} in direction y.
static double support(const Prob* p, const double* y) {
  double h = 0;
  for (int i = 0; i < p->n; i++) {
    double s = 0;
    for (int j = 0; j < p->k; j++)
      s += p->W[j * p->n + i] * y[j];
    h += p->c * fmax(0, s);
  }
  return h;
}

// A random direction y (k entries uniform in [-1, 1]); returns |y|^2.
static double randomDirection(Rng* rng, double* y, int k) {
  double yy = 0;
  for (int j = 0; j < k; j++)
    y[j] = rngRange(rng, -1, 1), yy += y[j] * y[j];
  return yy;
}

// Column i of p->W made orthogonal to y (yy = |y|^2); returns the column's new |w_i|^2.
static double orthogonalizeColumn(Prob* p, int i, const double* y, double yy) {
  double s = 0, wn = 0;
  for (int j = 0; j < p->k; j++)
    s += p->W[j * p->n + i] * y[j];
  for (int j = 0; j < p->k; j++) {
    p->W[j * p->n + i] -= s / yy * y[j];
    wn += p->W[j * p->n + i] * p->W[j * p->n + i];
  }
  return wn;
}

// b = W atrue on the face of Z with outer normal y: columns below nfree (orthogonal to y) free
// in [0.1, 0.9], the others at the bound that maximizes (W a) . y.
static void faceLoad(Prob* p, Rng* rng, const double* y, int nfree) {
  for (int i = 0; i < p->n; i++) {
    double s = 0;
    for (int j = 0; j < p->k; j++)
      s += p->W[j * p->n + i] * y[j];
    p->atrue[i] = i < nfree ? rngRange(rng, 0.1, 0.9) : (s > 0 ? p->c : 0);
  }
  mulW(p->b, p->W, p->atrue, p->n, p->k);
}

static double maxAbsDiff(const double* x, const double* y, int n) {
  double m = 0;
  for (int i = 0; i < n; i++)
    m = fmax(m, fabs(x[i] - y[i]));
  return m;
}

static double normInfT(const double* v, int n) {
  double m = 0;
  for (int i = 0; i < n; i++)
    m = fmax(m, fabs(v[i]));
  return m;
}

// Test output: one line per measurement on stdout (shown without --verbose).
__attribute__((format(printf, 1, 2))) static void report(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  printf("[qp] ");
  vprintf(fmt, ap);
  printf("\n");
  fflush(stdout);
  va_end(ap);
}

// Median of v (n entries, sorted in place).
static int medianInt(int* v, int n) {
  for (int i = 1; i < n; i++) {
    int x = v[i], j = i - 1;
    while (j >= 0 && v[j] > x)
      v[j + 1] = v[j], j--;
    v[j + 1] = x;
  }
  return n ? v[n / 2] : -1;
}

static int allFiniteT(const double* v, int n) {
  for (int i = 0; i < n; i++) {
    if (!isfinite(v[i])) return 0;
  }
  return 1;
}

//------------------------------------------------------------------------------------------------
// KKT conditions of min sum f(a_i) s.t. W a = b, 0 <= a <= c, with grad_i = f'(a_i) given.
// Multipliers: a_i at 0 (within 1e-12 c) -> mu_lo = grad_i - w_i.nu >= 0; a_i at c -> mu_hi =
// w_i.nu - grad_i >= 0; otherwise grad_i - w_i.nu = 0. All values are absolute except primal,
// which is relative to the problem scale.

typedef struct Kkt_ {
  double primal, bound, stat, sign, compl ;
} Kkt;

static Kkt kktCheck(const Prob* p, const double* a, const double* grad, const double* nu) {
  Kkt r = {0, 0, 0, 0, 0};
  double Wa[ASW_QP_MAXK];
  mulW(Wa, p->W, a, p->n, p->k);
  for (int j = 0; j < p->k; j++)
    r.primal = fmax(r.primal, fabs(Wa[j] - p->b[j]));
  r.primal /= probScale(p);
  const double tb = 1e-12 * p->c;
  for (int i = 0; i < p->n; i++) {
    r.bound = fmax(r.bound, fmax(-a[i], a[i] - p->c));
    double wn = 0;
    for (int j = 0; j < p->k; j++)
      wn += p->W[j * p->n + i] * nu[j];
    double m = grad[i] - wn;
    if (a[i] <= tb) {
      r.sign = fmax(r.sign, -m);
      r.compl = fmax(r.compl, fabs(m * a[i]));
    } else if (a[i] >= p->c - tb) {
      r.sign = fmax(r.sign, m);
      r.compl = fmax(r.compl, fabs(m * (p->c - a[i])));
    } else {
      r.stat = fmax(r.stat, fabs(m));
    }
  }
  return r;
}

static double kktMax(Kkt k) {
  return fmax(fmax(fmax(k.primal, k.bound), fmax(k.stat, k.sign)), k.compl );
}

static void kktAccum(Kkt* acc, Kkt k) {
  acc->primal = fmax(acc->primal, k.primal);
  acc->bound = fmax(acc->bound, k.bound);
  acc->stat = fmax(acc->stat, k.stat);
  acc->sign = fmax(acc->sign, k.sign);
  acc->compl = fmax(acc->compl, k.compl );
}

//------------------------------------------------------------------------------------------------
// Dense linear solve with partial pivoting (for the reference active-set method).

static int gaussSolve(double* M, double* rhs, int N) {
  for (int c = 0; c < N; c++) {
    int p = c;
    for (int i = c + 1; i < N; i++) {
      if (fabs(M[i * N + c]) > fabs(M[p * N + c])) p = i;
    }
    if (fabs(M[p * N + c]) < 1e-300) return -1;
    if (p != c) {
      for (int j = 0; j < N; j++) {
        double t = M[c * N + j];
        M[c * N + j] = M[p * N + j], M[p * N + j] = t;
      }
      double t = rhs[c];
      rhs[c] = rhs[p], rhs[p] = t;
    }
    for (int i = c + 1; i < N; i++) {
      double f = M[i * N + c] / M[c * N + c];
      for (int j = c; j < N; j++)
        M[i * N + j] -= f * M[c * N + j];
      rhs[i] -= f * rhs[c];
    }
  }
  for (int i = N - 1; i >= 0; i--) {
    double s = rhs[i];
    for (int j = i + 1; j < N; j++)
      s -= M[i * N + j] * rhs[j];
    rhs[i] = s / M[i * N + i];
  }
  return 0;
}

// Does W restricted to the free columns keep full row rank? (Cholesky of W_F W_F^T.)
static int freeRankOk(const Prob* p, const int* fixed) {
  double H[16] = {0}, tr = 0;
  for (int j = 0; j < p->k; j++) {
    for (int l = 0; l < p->k; l++) {
      for (int i = 0; i < p->n; i++) {
        if (!fixed[i]) H[j * p->k + l] += p->W[j * p->n + i] * p->W[l * p->n + i];
      }
    }
    tr += H[j * p->k + j];
  }
  for (int j = 0; j < p->k; j++) {
    for (int l = 0; l <= j; l++) {
      double s = H[j * p->k + l];
      for (int m = 0; m < l; m++)
        s -= H[j * p->k + m] * H[l * p->k + m];
      if (j == l) {
        if (s <= 1e-10 * tr) return 0;
        H[j * p->k + j] = sqrt(s);
      } else {
        H[j * p->k + l] = s / H[l * p->k + l];
      }
    }
  }
  return 1;
}

// Primal active-set method (Nocedal and Wright, Algorithm 16.3) for min |a|^2 / 2 s.t.
// W a = b, 0 <= a <= c, started from the feasible a_true. Each step solves the full KKT system
// of the equality-constrained subproblem on the free variables. fixed[i]: 0 free, 1 at 0,
// 2 at c. Returns the number of iterations, or -1 on failure.
static int refActiveSet(double* a, double* nu, const Prob* p) {
  const int n = p->n, k = p->k;
  int fixed[ASW_QP_MAXN] = {0};
  memcpy(a, p->atrue, sizeof(double) * (size_t)n);
  for (int i = 0; i < n; i++) {
    if (a[i] == 0 || a[i] == p->c) {
      fixed[i] = (a[i] == 0) ? 1 : 2;
      if (!freeRankOk(p, fixed)) fixed[i] = 0;
    }
  }
  for (int it = 0; it < 500; it++) {
    int idx[ASW_QP_MAXN], nf = 0;
    for (int i = 0; i < n; i++) {
      if (!fixed[i]) idx[nf++] = i;
    }
    const int N = nf + k;
    double M[(ASW_QP_MAXN + ASW_QP_MAXK) * (ASW_QP_MAXN + ASW_QP_MAXK)] = {0};
    double rhs[ASW_QP_MAXN + ASW_QP_MAXK] = {0};
    for (int f = 0; f < nf; f++) {
      M[f * N + f] = 1;
      rhs[f] = -a[idx[f]];
      for (int j = 0; j < k; j++) {
        M[f * N + nf + j] = p->W[j * n + idx[f]];
        M[(nf + j) * N + f] = p->W[j * n + idx[f]];
      }
    }
    if (gaussSolve(M, rhs, N) != 0) return -1;
    for (int j = 0; j < k; j++)
      nu[j] = -rhs[nf + j];
    double pmax = 0;
    for (int f = 0; f < nf; f++)
      pmax = fmax(pmax, fabs(rhs[f]));
    if (pmax <= 1e-14 * p->c) {
      // Multipliers of the fixed bounds; release the most negative one.
      int worst = -1;
      double wv = -1e-13;
      for (int i = 0; i < n; i++) {
        if (!fixed[i]) continue;
        double wn = 0;
        for (int j = 0; j < k; j++)
          wn += p->W[j * n + i] * nu[j];
        double mu = (fixed[i] == 1) ? a[i] - wn : wn - a[i];
        if (mu < wv) wv = mu, worst = i;
      }
      if (worst < 0) return it;
      fixed[worst] = 0;
      continue;
    }
    double alpha = 1;
    int block = -1, bside = 0;
    for (int f = 0; f < nf; f++) {
      int i = idx[f];
      double pi = rhs[f];
      if (pi < 0 && -a[i] / pi < alpha) alpha = -a[i] / pi, block = i, bside = 1;
      if (pi > 0 && (p->c - a[i]) / pi < alpha) alpha = (p->c - a[i]) / pi, block = i, bside = 2;
    }
    for (int f = 0; f < nf; f++)
      a[idx[f]] += alpha * rhs[f];
    if (block >= 0) {
      a[block] = (bside == 1) ? 0 : p->c;
      fixed[block] = bside;
    }
  }
  return -1;
}

//------------------------------------------------------------------------------------------------
// NLopt SLSQP reference (tests/common/ref_qp.c): min sum a^2 / 2 (pexp = 2) or sum a^pexp,
// s.t. W a = b, 0 <= a <= c.

static nlopt_result slsqp(double* a, const Prob* p, double pexp) {
  const refQpOptions o = {p->c, pexp, 1e-13 * probScale(p), 1e-15, 1e-16, 3000};
  return ref_qpSlsqp(a, NULL, p->W, p->b, p->n, p->k, &o);
}

//------------------------------------------------------------------------------------------------
// QP: random feasible problems against KKT, SLSQP and the reference active-set method.

Test(qp, qp_random_kkt_slsqp_activeset, .timeout = 300) {
  Rng rng = {20240611};
  const int nprob = 1200;
  Kkt worst = {0, 0, 0, 0, 0};
  double dsl = 0, das = 0, resmax = 0;
  int iters = 0, maxit = 0, nconv = 0, nas = 0, nsl = 0;
  for (int t = 0; t < nprob; t++) {
    Prob p;
    genProblem(&rng, &p, 24, 2 + t % 3, 1.0);
    double a[ASW_QP_MAXN], nu[ASW_QP_MAXK] = {0};
    aswQpInfo info;
    cr_assert_eq(aswq_qpSolve(a, nu, &info, p.W, p.b, p.c, p.n, p.k, NULL), ASW_OK);
    cr_assert_eq(info.status, ASW_SOLVE_OPTIMAL, "problem %d: status %s after %d iterations", t,
                 asw_solveStatusName(info.status), info.iterations);
    nconv++;
    iters += info.iterations;
    if (info.iterations > maxit) maxit = info.iterations;
    resmax = fmax(resmax, info.residual / info.scale);
    Kkt kk = kktCheck(&p, a, a, nu);
    kktAccum(&worst, kk);
    cr_assert(kktMax(kk) <= 1e-9,
              "problem %d: KKT primal %.3g bound %.3g stat %.3g sign %.3g "
              "compl %.3g",
              t, kk.primal, kk.bound, kk.stat, kk.sign, kk.compl );
    double aref[ASW_QP_MAXN], nuref[ASW_QP_MAXK];
    int ras = refActiveSet(aref, nuref, &p);
    cr_assert(ras >= 0, "problem %d: the reference active-set method failed", t);
    nas++;
    double d1 = maxAbsDiff(a, aref, p.n);
    das = fmax(das, d1);
    cr_assert(d1 <= 1e-7, "problem %d: |a - a_activeset|_inf = %.3g", t, d1);
    double asl[ASW_QP_MAXN];
    nlopt_result nr = slsqp(asl, &p, 2);
    cr_assert(nr > 0, "problem %d: SLSQP returned %d", t, (int)nr);
    nsl++;
    double d2 = maxAbsDiff(a, asl, p.n);
    dsl = fmax(dsl, d2);
    cr_assert(d2 <= 1e-7, "problem %d: |a - a_slsqp|_inf = %.3g", t, d2);
  }
  report("qp: %d problems (n=24, k=2..4), %d converged, mean %.2f / max %d iterations (cold)",
         nprob, nconv, (double)iters / nprob, maxit);
  report(
      "qp: max KKT: primal %.2e (rel) bound %.2e stat %.2e sign %.2e compl %.2e; "
      "max residual/scale %.2e",
      worst.primal, worst.bound, worst.stat, worst.sign, worst.compl, resmax);
  report("qp: max |a - a_activeset| = %.2e over %d, max |a - a_slsqp| = %.2e over %d", das, nas,
         dsl, nsl);
}

Test(qp, qp_warm_start) {
  Rng rng = {77};
  int total = 0, maxit = 0, zero = 0;
  const int nprob = 500;
  for (int t = 0; t < nprob; t++) {
    Prob p;
    genProblem(&rng, &p, 24, 3, 1.0);
    double a[ASW_QP_MAXN], nu[ASW_QP_MAXK] = {0}, b0[ASW_QP_MAXK];
    aswQpInfo info;
    aswq_qpSolve(a, nu, &info, p.W, p.b, p.c, p.n, p.k, NULL);
    cr_assert_eq(info.status, ASW_SOLVE_OPTIMAL);
    // Same problem again: the warm start is already optimal.
    aswq_qpSolve(a, nu, &info, p.W, p.b, p.c, p.n, p.k, NULL);
    cr_assert_eq(info.iterations, 0, "problem %d: %d iterations from its own optimum", t,
                 info.iterations);
    zero += info.iterations == 0;
    // A 1% change of b.
    memcpy(b0, p.b, sizeof(b0));
    for (int j = 0; j < p.k; j++)
      p.b[j] *= 1 + 0.01 * rngRange(&rng, -1, 1);
    aswq_qpSolve(a, nu, &info, p.W, p.b, p.c, p.n, p.k, NULL);
    cr_assert_eq(info.status, ASW_SOLVE_OPTIMAL);
    Kkt kk = kktCheck(&p, a, a, nu);
    cr_assert(kktMax(kk) <= 1e-9, "problem %d: KKT %.3g after a warm start", t, kktMax(kk));
    total += info.iterations;
    if (info.iterations > maxit) maxit = info.iterations;
  }
  report(
      "qp warm: %d problems: re-solve from own optimum 0 iterations in %d; after a 1%% "
      "change of b mean %.2f / max %d iterations",
      nprob, zero, (double)total / nprob, maxit);
  cr_assert(maxit <= 6, "warm starts took up to %d iterations", maxit);
}

// b outside the zonotope by a relative margin delta along a random direction y: y.b = (1 +
// delta) h(y). Must be reported infeasible with a valid certificate, and nothing non-finite.
Test(qp, qp_infeasible_certified) {
  Rng rng = {4242};
  const double deltas[] = {1e-6, 1e-4, 1e-2, 0.3, 3, 100};
  int count = 0, maxit = 0;
  double minmargin = HUGE_VAL;
  for (int t = 0; t < 300; t++) {
    Prob p;
    genProblem(&rng, &p, 24, 2 + t % 3, 1.0);
    double y[ASW_QP_MAXK], yy = randomDirection(&rng, y, p.k);
    double h = support(&p, y), yb = 0, delta = deltas[t % 6];
    for (int j = 0; j < p.k; j++)
      yb += y[j] * p.b[j];
    for (int j = 0; j < p.k; j++)
      p.b[j] += ((1 + delta) * h - yb) / yy * y[j];
    double a[ASW_QP_MAXN], nu[ASW_QP_MAXK] = {0};
    aswQpInfo info;
    cr_assert_eq(aswq_qpSolve(a, nu, &info, p.W, p.b, p.c, p.n, p.k, NULL), ASW_OK);
    cr_assert_eq(info.status, ASW_SOLVE_INFEASIBLE, "problem %d (delta %g): status %s", t, delta,
                 asw_solveStatusName(info.status));
    cr_assert(allFiniteT(a, p.n) && allFiniteT(nu, p.k) && isfinite(info.residual),
              "problem %d: non-finite output", t);
    double hb = support(&p, info.ray), rb = 0;
    for (int j = 0; j < p.k; j++)
      rb += info.ray[j] * p.b[j];
    cr_assert(rb > hb, "problem %d: certificate b.y = %.17g <= h(y) = %.17g", t, rb, hb);
    minmargin = fmin(minmargin, (rb - hb) / fmax(fabs(hb), 1e-300));
    for (int i = 0; i < p.n; i++)
      cr_assert(a[i] >= 0 && a[i] <= p.c);
    if (info.iterations > maxit) maxit = info.iterations;
    count++;
  }
  report(
      "qp infeasible: %d problems (margins 1e-6..100) all certified; max %d iterations; "
      "smallest certificate margin (b.y - h)/h = %.2e",
      count, maxit, minmargin);
}

// known_feasible skips only the certificate tests and input_finite only the finiteness scan:
// on feasible problems the same iterates bit for bit; on an infeasible one (a caller's mistake)
// the QP ends without OPTIMAL, with finite outputs in the bounds.
Test(qp, qp_known_feasible) {
  Rng rng = {5151};
  aswQpOption o1, o2;
  aswq_qpDefaultOption(&o1);
  o2 = o1;
  o2.known_feasible = 1;
  o2.input_finite = 1;  // the inputs are finite: the same results again, demand and capacity too
  int same = 0;
  for (int t = 0; t < 200; t++) {
    Prob p;
    genProblem(&rng, &p, 24, 2 + t % 3, 1.0);
    double a1[ASW_QP_MAXN], a2[ASW_QP_MAXN], nu1[ASW_QP_MAXK] = {0}, nu2[ASW_QP_MAXK] = {0};
    aswQpInfo i1, i2;
    cr_assert_eq(aswq_qpSolve(a1, nu1, &i1, p.W, p.b, p.c, p.n, p.k, &o1), ASW_OK);
    cr_assert_eq(aswq_qpSolve(a2, nu2, &i2, p.W, p.b, p.c, p.n, p.k, &o2), ASW_OK);
    cr_assert_eq(i1.status, ASW_SOLVE_OPTIMAL);
    cr_assert_eq(i2.status, ASW_SOLVE_OPTIMAL);
    cr_assert_eq(i1.iterations, i2.iterations);
    cr_assert(memcmp(a1, a2, sizeof(double) * (size_t)p.n) == 0, "problem %d differs", t);
    aswDemandInfo d1, d2;
    aswq_demand(a1, NULL, &d1, NULL, p.W, p.b, p.n, p.k, &o1);
    aswq_demand(a2, NULL, &d2, NULL, p.W, p.b, p.n, p.k, &o2);
    cr_assert(d1.demand == d2.demand && memcmp(a1, a2, sizeof(double) * (size_t)p.n) == 0);
    double g[ASW_QP_MAXK] = {0, 0, 1}, T1, T2;
    aswCapacityInfo c1, c2;
    aswq_capacity(&T1, a1, &c1, NULL, p.W, p.b, g, p.n, p.k, 0, &o1);
    aswq_capacity(&T2, a2, &c2, NULL, p.W, p.b, g, p.n, p.k, 0, &o2);
    cr_assert(c1.status == c2.status && (T1 == T2 || (isnan(T1) && isnan(T2))));
    same++;
  }
  Prob p;
  genProblem(&rng, &p, 24, 3, 1.0);
  for (int j = 0; j < p.k; j++)
    p.b[j] *= 50;  // far outside what activations up to 1 can balance
  double a[ASW_QP_MAXN], nu[ASW_QP_MAXK] = {0};
  aswQpInfo info;
  cr_assert_eq(aswq_qpSolve(a, nu, &info, p.W, p.b, p.c, p.n, p.k, &o2), ASW_OK);
  cr_assert(info.status != ASW_SOLVE_OPTIMAL && info.status != ASW_SOLVE_INFEASIBLE, "status %s",
            asw_solveStatusName(info.status));
  cr_assert(allFiniteT(a, p.n) && allFiniteT(nu, p.k) && isfinite(info.residual));
  for (int i = 0; i < p.n; i++)
    cr_assert(a[i] >= 0 && a[i] <= p.c);
  report(
      "qp known_feasible: %d feasible problems solved identically; an infeasible one ends %s "
      "after %d iterations with finite outputs",
      same, asw_solveStatusName(info.status), info.iterations);
}

// b = s W a_true for s in {1.5, 3, 10}: GLPK decides feasibility; the QP must agree.
Test(qp, qp_scaled_b_agrees_with_glpk) {
  Rng rng = {99};
  const double scales[] = {1.5, 3, 10};
  int nfeas = 0, ninf = 0;
  for (int t = 0; t < 300; t++) {
    Prob p;
    genProblem(&rng, &p, 24, 2 + t % 3, 1.0);
    for (int j = 0; j < p.k; j++)
      p.b[j] *= scales[t % 3];
    double zero[ASW_QP_MAXN] = {0}, l[ASW_QP_MAXN], u[ASW_QP_MAXN], obj, xg[ASW_QP_MAXN];
    for (int i = 0; i < p.n; i++)
      l[i] = 0, u[i] = p.c;
    int g = ref_glpkLp(&obj, xg, zero, p.W, p.b, NULL, l, u, p.k, p.n);
    cr_assert(g == 0 || g == 1, "GLPK status %d", g);
    double a[ASW_QP_MAXN], nu[ASW_QP_MAXK] = {0};
    aswQpInfo info;
    aswq_qpSolve(a, nu, &info, p.W, p.b, p.c, p.n, p.k, NULL);
    cr_assert(allFiniteT(a, p.n) && allFiniteT(nu, p.k));
    if (g == 0) {
      cr_assert_eq(info.status, ASW_SOLVE_OPTIMAL, "problem %d: GLPK feasible, QP %s", t,
                   asw_solveStatusName(info.status));
      cr_assert(kktMax(kktCheck(&p, a, a, nu)) <= 1e-9);
      nfeas++;
    } else {
      cr_assert_eq(info.status, ASW_SOLVE_INFEASIBLE, "problem %d: GLPK infeasible, QP %s", t,
                   asw_solveStatusName(info.status));
      ninf++;
    }
  }
  report("qp scaled b: %d feasible (KKT ok), %d infeasible, all agreeing with GLPK", nfeas, ninf);
  cr_assert(nfeas > 20 && ninf > 20, "the test needs both kinds: %d feasible, %d infeasible", nfeas,
            ninf);
}

// Boundary: b a vertex of the zonotope (a unique feasible point), or on a face.
Test(qp, qp_boundary) {
  Rng rng = {31337};
  double dv = 0, kmax = 0;
  int maxit = 0, nvert = 0, nface = 0, itv[150], itf[150];
  for (int t = 0; t < 300; t++) {
    Prob p;
    const int face = t % 2;
    genProblem(&rng, &p, 24, 2 + t % 3, 1.0);
    double y[ASW_QP_MAXK], yy = randomDirection(&rng, y, p.k);
    if (face) {
      // Make columns 0..2 orthogonal to y: they are free to move within the face.
      for (int i = 0; i < 3; i++)
        orthogonalizeColumn(&p, i, y, yy);
    }
    faceLoad(&p, &rng, y, face ? 3 : 0);
    double a[ASW_QP_MAXN], nu[ASW_QP_MAXK] = {0};
    aswQpInfo info;
    aswq_qpSolve(a, nu, &info, p.W, p.b, p.c, p.n, p.k, NULL);
    cr_assert_eq(info.status, ASW_SOLVE_OPTIMAL, "problem %d (%s): %s after %d iterations", t,
                 face ? "face" : "vertex", asw_solveStatusName(info.status), info.iterations);
    Kkt kk = kktCheck(&p, a, a, nu);
    kmax = fmax(kmax, kktMax(kk));
    cr_assert(kktMax(kk) <= 1e-9, "problem %d: KKT %.3g", t, kktMax(kk));
    if (!face) {
      double d = maxAbsDiff(a, p.atrue, p.n);
      dv = fmax(dv, d);
      cr_assert(d <= 1e-8, "vertex problem %d: |a - a_vertex| = %.3g", t, d);
      itv[nvert++] = info.iterations;
    } else {
      itf[nface++] = info.iterations;
    }
    if (info.iterations > maxit) maxit = info.iterations;
    // Any step outward along b leaves the zonotope.
    for (int j = 0; j < p.k; j++)
      p.b[j] *= 1 + 1e-6;
    double nu2[ASW_QP_MAXK] = {0};
    aswq_qpSolve(a, nu2, &info, p.W, p.b, p.c, p.n, p.k, NULL);
    cr_assert_eq(info.status, ASW_SOLVE_INFEASIBLE, "problem %d: b (1 + 1e-6) gives %s", t,
                 asw_solveStatusName(info.status));
  }
  report(
      "qp boundary: %d vertex + %d face problems converged (max %d iterations), max KKT "
      "%.2e, max |a - vertex| %.2e; b (1 + 1e-6) infeasible in all",
      nvert, nface, maxit, kmax, dv);
  report("qp boundary: median iterations %d (vertex), %d (face)", medianInt(itv, nvert),
         medianInt(itf, nface));
}

// Loads on a face of Z whose dual solutions lie far out: columns 0..2 span the face (orthogonal
// to its normal y), column 3 is tilted off it by only tilt |w_3| and sits at the ceiling, so a
// dual vector reaches w_3 . nu >= c only at |nu| ~ c / tilt. The Newton iterates' residual
// stalls there at the rounding of W^T nu; the free-set polish (docs/solvers.md, S6) finishes.
Test(qp, qp_far_dual_face) {
  Rng rng = {4242};
  const double tilts[] = {1e-2, 1e-3, 1e-4};
  int npol = 0, maxit = 0;
  double kmax = 0, numax = 0;
  for (int t = 0; t < 150; t++) {
    Prob p;
    genProblem(&rng, &p, 24, 2 + t % 3, 1.0);
    double y[ASW_QP_MAXK], yy = randomDirection(&rng, y, p.k);
    for (int i = 0; i < 3; i++)
      orthogonalizeColumn(&p, i, y, yy);
    // Column 3 tilted by tilt |w_3| along y/|y|: w_3 . y/|y| = tilt |w_3|.
    const double wn = orthogonalizeColumn(&p, 3, y, yy);
    for (int j = 0; j < p.k; j++)
      p.W[j * p.n + 3] += tilts[t % 3] * sqrt(wn) * y[j] / sqrt(yy);
    faceLoad(&p, &rng, y, 3);
    double a[ASW_QP_MAXN], nu[ASW_QP_MAXK] = {0};
    aswQpInfo info;
    aswq_qpSolve(a, nu, &info, p.W, p.b, p.c, p.n, p.k, NULL);
    cr_assert_eq(info.status, ASW_SOLVE_OPTIMAL, "problem %d (tilt %g): %s after %d iterations", t,
                 tilts[t % 3], asw_solveStatusName(info.status), info.iterations);
    Kkt kk = kktCheck(&p, a, a, nu);
    kmax = fmax(kmax, kktMax(kk));
    cr_assert(kktMax(kk) <= 1e-9, "problem %d (tilt %g, %s): KKT %.3g", t, tilts[t % 3],
              info.polished ? "polished" : "not polished", kktMax(kk));
    npol += info.polished;
    numax = fmax(numax, normInfT(nu, p.k));
    if (info.iterations > maxit) maxit = info.iterations;
  }
  report(
      "qp far-dual faces: 150 optimal (max %d iterations, max |nu| %.2g), %d by the polish, "
      "max KKT %.2e",
      maxit, numax, npol, kmax);
  cr_assert(npol > 0, "no problem needed the polish: the test no longer exercises it");
}

Test(qp, qp_degenerate_W) {
  Rng rng = {555};
  double kmax = 0, dsl = 0;
  int nrep = 0, nzero = 0, nrank = 0, nrankinf = 0, nsmall = 0;
  for (int t = 0; t < 400; t++) {
    Prob p;
    const int kind = t % 4;
    genProblem(&rng, &p, 24, 3 + (t / 4) % 2, 1.0);
    const int n = p.n, k = p.k;
    if (kind == 0) {
      // Repeated columns: 1 = 0, 5 = 4 = 3.
      for (int j = 0; j < k; j++) {
        p.W[j * n + 1] = p.W[j * n + 0];
        p.W[j * n + 4] = p.W[j * n + 5] = p.W[j * n + 3];
      }
    } else if (kind == 1) {
      for (int j = 0; j < k; j++)
        p.W[j * n + 0] = p.W[j * n + 7] = p.W[j * n + 8] = 0;
    } else if (kind == 2) {
      // Last row a combination of the others.
      for (int i = 0; i < n; i++)
        p.W[(k - 1) * n + i] = p.W[i] - 0.5 * p.W[n + i];
    } else {
      // Fewer muscles than equations.
      p.n = 2;
      for (int j = 0; j < k; j++) {
        for (int i = 0; i < 2; i++)
          p.W[j * 2 + i] = p.W[j * n + i];
      }
      p.atrue[0] = 0.3, p.atrue[1] = 0.8;
    }
    mulW(p.b, p.W, p.atrue, p.n, k);
    double a[ASW_QP_MAXN], nu[ASW_QP_MAXK] = {0};
    aswQpInfo info;
    aswq_qpSolve(a, nu, &info, p.W, p.b, p.c, p.n, k, NULL);
    cr_assert_eq(info.status, ASW_SOLVE_OPTIMAL, "problem %d kind %d: %s", t, kind,
                 asw_solveStatusName(info.status));
    Kkt kk = kktCheck(&p, a, a, nu);
    kmax = fmax(kmax, kktMax(kk));
    cr_assert(kktMax(kk) <= 1e-9, "problem %d kind %d: KKT %.3g", t, kind, kktMax(kk));
    if (kind == 0) {
      cr_assert(
          fabs(a[0] - a[1]) <= 1e-12 && fabs(a[3] - a[4]) <= 1e-12 && fabs(a[4] - a[5]) <= 1e-12,
          "problem %d: repeated columns differ", t);
      nrep++;
    } else if (kind == 1) {
      cr_assert(a[0] == 0 && a[7] == 0 && a[8] == 0, "problem %d: zero column active", t);
      nzero++;
    } else if (kind == 3) {
      cr_assert(maxAbsDiff(a, p.atrue, 2) <= 1e-9, "problem %d: n < k solution", t);
      nsmall++;
    } else {
      nrank++;
    }
    if (kind != 3) {
      // SLSQP needs independent equality rows: drop the dependent one (same feasible set).
      Prob q = p;
      if (kind == 2) q.k = k - 1;
      double asl[ASW_QP_MAXN];
      cr_assert(slsqp(asl, &q, 2) > 0);
      double d = maxAbsDiff(a, asl, p.n);
      dsl = fmax(dsl, d);
      cr_assert(d <= 1e-7, "problem %d kind %d: |a - a_slsqp| = %.3g", t, kind, d);
    }
    if (kind == 2 || kind == 3) {
      // Inconsistent right-hand side: infeasible, with a certificate.
      p.b[k - 1] += 0.05 * probScale(&p);
      double nu2[ASW_QP_MAXK] = {0};
      aswq_qpSolve(a, nu2, &info, p.W, p.b, p.c, p.n, k, NULL);
      cr_assert_eq(info.status, ASW_SOLVE_INFEASIBLE, "problem %d kind %d inconsistent: %s", t,
                   kind, asw_solveStatusName(info.status));
      double rb = 0;
      for (int j = 0; j < k; j++)
        rb += info.ray[j] * p.b[j];
      cr_assert(rb > support(&p, info.ray));
      cr_assert(allFiniteT(a, p.n) && allFiniteT(nu2, k));
      nrankinf++;
    }
  }
  report(
      "qp degenerate W: %d repeated-column, %d zero-column, %d rank-deficient, %d n<k "
      "problems optimal (max KKT %.2e, max |a - a_slsqp| %.2e); %d inconsistent ones "
      "certified infeasible",
      nrep, nzero, nrank, nsmall, kmax, dsl, nrankinf);
}

Test(qp, qp_trivial_cases) {
  double W[6] = {1, -2, 0.5, 3, 1, -1}, b[2] = {0, 0}, a[3], nu[2] = {0, 0};
  aswQpInfo info;
  aswq_qpSolve(a, nu, &info, W, b, 1.0, 3, 2, NULL);
  cr_assert_eq(info.status, ASW_SOLVE_OPTIMAL);
  cr_assert(a[0] == 0 && a[1] == 0 && a[2] == 0, "b = 0 must give a = 0");
  // W = 0: b = 0 is feasible, b != 0 is not.
  double Z[6] = {0}, b1[2] = {1, 0};
  aswq_qpSolve(a, nu, &info, Z, b, 1.0, 3, 2, NULL);
  cr_assert_eq(info.status, ASW_SOLVE_OPTIMAL);
  aswq_qpSolve(a, nu, &info, Z, b1, 1.0, 3, 2, NULL);
  cr_assert_eq(info.status, ASW_SOLVE_INFEASIBLE, "W = 0, b != 0: %s",
               asw_solveStatusName(info.status));
  // A ceiling other than 1: the unconstrained minimum-norm solution when it fits.
  double W1[3] = {1, 1, 1}, bb = 1.5;
  double nu1 = 0;
  aswq_qpSolve(a, &nu1, &info, W1, &bb, 0.6, 3, 1, NULL);
  cr_assert(fabs(a[0] - 0.5) < 1e-15 && fabs(a[2] - 0.5) < 1e-15 && fabs(nu1 - 0.5) < 1e-15);
  bb = 1.8;  // exactly 3 c: the single point a = c
  aswq_qpSolve(a, &nu1, &info, W1, &bb, 0.6, 3, 1, NULL);
  cr_assert_eq(info.status, ASW_SOLVE_OPTIMAL);
  cr_assert(fabs(a[1] - 0.6) <= 1e-12, "a[1] = %.17g, want 0.6", a[1]);
}

Test(qp, api_errors) {
  double W[6] = {1, 2, 3, 4, 5, 6}, b[2] = {1, 1}, a[3] = {7, 7, 7}, nu[2] = {0, 0};
  aswQpInfo info;
  cr_assert_eq(aswq_qpSolve(NULL, nu, &info, W, b, 1, 3, 2, NULL), ASW_ERR_INVALID);
  cr_assert_eq(aswq_qpSolve(a, NULL, &info, W, b, 1, 3, 2, NULL), ASW_ERR_INVALID);
  cr_assert_eq(aswq_qpSolve(a, nu, &info, NULL, b, 1, 3, 2, NULL), ASW_ERR_INVALID);
  cr_assert_eq(aswq_qpSolve(a, nu, &info, W, b, 1, 0, 2, NULL), ASW_ERR_RANGE);
  cr_assert_eq(aswq_qpSolve(a, nu, &info, W, b, 1, 33, 2, NULL), ASW_ERR_RANGE);
  cr_assert_eq(aswq_qpSolve(a, nu, &info, W, b, 1, 3, 5, NULL), ASW_ERR_RANGE);
  cr_assert_eq(aswq_qpSolve(a, nu, &info, W, b, 0, 3, 2, NULL), ASW_ERR_RANGE);
  cr_assert_eq(aswq_qpSolve(a, nu, &info, W, b, nan(""), 3, 2, NULL), ASW_ERR_RANGE);
  cr_assert_eq(aswq_qpSolvePow(a, nu, &info, W, b, 1, 1.0, 3, 2, NULL), ASW_ERR_RANGE);
  W[4] = nan("");
  cr_assert_eq(aswq_qpSolve(a, nu, &info, W, b, 1, 3, 2, NULL), ASW_ERR_INVALID);
  cr_assert(a[0] == 7 && a[1] == 7 && a[2] == 7, "outputs written on an API error");
  double cst[2] = {1, 1}, A[2] = {1, 1}, l[2] = {0, 0}, u[2] = {1, -1}, x[2];
  cr_assert_eq(aswq_lpSolve(x, NULL, NULL, NULL, cst, A, b, l, u, 1, 2, NULL), ASW_ERR_INVALID);
  u[1] = nan("");
  cr_assert_eq(aswq_lpSolve(x, NULL, NULL, NULL, cst, A, b, l, u, 1, 2, NULL), ASW_ERR_INVALID);
  u[1] = 1;
  cr_assert_eq(aswq_lpSolve(x, NULL, NULL, NULL, cst, A, b, l, u, 9, 2, NULL), ASW_ERR_RANGE);
  l[0] = -HUGE_VAL;
  cr_assert_eq(aswq_lpSolve(x, NULL, NULL, NULL, cst, A, b, l, u, 1, 2, NULL), ASW_ERR_INVALID);
  cr_assert_eq(aswq_demand(a, NULL, NULL, NULL, W, b, 3, 2, NULL), ASW_ERR_INVALID);
  cr_assert_str_eq(asw_solveStatusName(ASW_SOLVE_INFEASIBLE),
                   "infeasible: the load is outside the muscles' reach");
  cr_assert_str_eq(asw_solveStatusName((aswSolveStatus)42), "unknown solver status");
}

//------------------------------------------------------------------------------------------------
// LP against GLPK.

typedef struct Lp_ {
  int m, n;
  double c[ASW_LP_MAXN], A[ASW_LP_MAXM * ASW_LP_MAXN], b[ASW_LP_MAXM];
  double l[ASW_LP_MAXN], u[ASW_LP_MAXN];
} Lp;

// kind 0: feasible and bounded; 1: feasible, with free directions that may be unbounded;
// 2: infeasible by construction (two equal rows with different right-hand sides).
static void genLp(Rng* r, Lp* lp, int kind) {
  memset(lp, 0, sizeof(*lp));
  const int m = 1 + (int)(rngUniform(r) * 8), n = m + 1 + (int)(rngUniform(r) * (72 - m));
  lp->m = m, lp->n = n;
  double x0[ASW_LP_MAXN];
  for (int j = 0; j < n; j++) {
    for (int i = 0; i < m; i++) {
      lp->A[i * n + j] = rngUniform(r) < 0.3 ? 0 : rngRange(r, -1, 1);
    }
    lp->l[j] = rngRange(r, -2, 0.5);
    double v = rngUniform(r);
    lp->u[j] = v < 0.2 ? HUGE_VAL : (v < 0.25 ? lp->l[j] : lp->l[j] + rngRange(r, 0.1, 3));
    double w = rngUniform(r);
    if (w < 0.3) {
      x0[j] = lp->l[j];
    } else if (w < 0.45 && isfinite(lp->u[j])) {
      x0[j] = lp->u[j];
    } else {
      x0[j] = lp->l[j] + rngRange(r, 0, isfinite(lp->u[j]) ? lp->u[j] - lp->l[j] : 2);
    }
    lp->c[j] = rngRange(r, -1, 1);
    if (kind == 0 && !isfinite(lp->u[j])) lp->c[j] = rngRange(r, 0, 1);
  }
  if (kind == 1 && n >= 3) {
    // Columns 0 and 1 opposite, both unbounded above: a free direction with cost c0 + c1.
    for (int i = 0; i < m; i++)
      lp->A[i * n + 1] = -lp->A[i * n + 0];
    lp->u[0] = lp->u[1] = HUGE_VAL;
  }
  for (int i = 0; i < m; i++) {
    double s = 0;
    for (int j = 0; j < n; j++)
      s += lp->A[i * n + j] * x0[j];
    lp->b[i] = s;
  }
  if (kind == 2 && m >= 2) {
    for (int j = 0; j < n; j++)
      lp->A[(m - 1) * n + j] = lp->A[j];
    lp->b[m - 1] = lp->b[0] + 1 + fabs(lp->b[0]);
  }
}

// KKT of the LP from the solver's x and y (d is recomputed here from y).
static double lpKkt(const Lp* lp, const double* x, const double* y, double* gap) {
  const int m = lp->m, n = lp->n;
  double bmax = 1, worst = 0, P = 0, D = 0;
  for (int i = 0; i < m; i++) {
    double s = 0;
    for (int j = 0; j < n; j++)
      s += lp->A[i * n + j] * x[j];
    bmax = fmax(bmax, fabs(lp->b[i]));
    worst = fmax(worst, fabs(s - lp->b[i]) / bmax);
    D += lp->b[i] * y[i];
  }
  for (int j = 0; j < n; j++) {
    worst = fmax(worst, fmax(lp->l[j] - x[j], x[j] - lp->u[j]));
    double dj = lp->c[j];
    for (int i = 0; i < m; i++)
      dj -= lp->A[i * n + j] * y[i];
    const double tx = 1e-9 * fmax(1, fabs(x[j]));
    int atl = x[j] <= lp->l[j] + tx, atu = x[j] >= lp->u[j] - tx;
    if (atl && atu) {
      // fixed: any sign
    } else if (atl) {
      worst = fmax(worst, -dj);
    } else if (atu) {
      worst = fmax(worst, dj);
    } else {
      worst = fmax(worst, fabs(dj));
    }
    P += lp->c[j] * x[j];
    if (dj >= 0) {
      D += dj * lp->l[j];
    } else if (isfinite(lp->u[j])) {
      D += dj * lp->u[j];
    } else {
      D += dj * x[j];
      worst = fmax(worst, -dj);
    }
  }
  *gap = fabs(P - D) / fmax(1, fabs(P));
  return worst;
}

Test(qp, lp_random_vs_glpk, .timeout = 300) {
  Rng rng = {8675309};
  int nopt = 0, ninf = 0, nunb = 0, ntotal = 0, maxit = 0;
  double dobj = 0, kkt = 0, gapmax = 0;
  for (int t = 0; nopt < 400 || t < 600; t++) {
    Lp lp;
    const int kind = (t % 5 == 3) ? 1 : (t % 5 == 4 ? 2 : 0);
    genLp(&rng, &lp, kind);
    double x[ASW_LP_MAXN], y[ASW_LP_MAXM], d[ASW_LP_MAXN], xg[ASW_LP_MAXN], og = 0;
    aswLpInfo info;
    cr_assert_eq(aswq_lpSolve(x, y, d, &info, lp.c, lp.A, lp.b, lp.l, lp.u, lp.m, lp.n, NULL),
                 ASW_OK);
    int g = ref_glpkLp(&og, xg, lp.c, lp.A, lp.b, NULL, lp.l, lp.u, lp.m, lp.n);
    cr_assert(g >= 0, "LP %d (m=%d n=%d kind %d): GLPK failed (%d); ours: %s", t, lp.m, lp.n, kind,
              g, asw_solveStatusName(info.status));
    const aswSolveStatus want[] = {ASW_SOLVE_OPTIMAL, ASW_SOLVE_INFEASIBLE, ASW_SOLVE_UNBOUNDED};
    cr_assert_eq(info.status, want[g], "LP %d (m=%d n=%d kind %d): %s, GLPK %d", t, lp.m, lp.n,
                 kind, asw_solveStatusName(info.status), g);
    cr_assert(allFiniteT(x, lp.n) && allFiniteT(y, lp.m) && allFiniteT(d, lp.n));
    ntotal++;
    if (info.iterations > maxit) maxit = info.iterations;
    if (g == 0) {
      double rel = fabs(info.objective - og) / fmax(1, fabs(og)), gap;
      double kk = lpKkt(&lp, x, y, &gap);
      dobj = fmax(dobj, rel);
      cr_assert(rel <= 1e-9,
                "LP %d (m=%d n=%d): objective %.17g, GLPK %.17g (our KKT "
                "%.3g, gap %.3g, infeasibility %.3g, |y| %.3g |x| %.3g)",
                t, lp.m, lp.n, info.objective, og, kk, gap, info.infeasibility, normInfT(y, lp.m),
                normInfT(x, lp.n));
      kkt = fmax(kkt, kk);
      gapmax = fmax(gapmax, gap);
      cr_assert(kk <= 1e-9 && gap <= 1e-9, "LP %d: KKT %.3g, duality gap %.3g", t, kk, gap);
      for (int j = 0; j < lp.n; j++) {
        double dj = lp.c[j];
        for (int i = 0; i < lp.m; i++)
          dj -= lp.A[i * lp.n + j] * y[i];
        cr_assert(fabs(dj - d[j]) <= 1e-12 * fmax(1, fabs(dj)), "LP %d: d[%d] inconsistent", t, j);
      }
      nopt++;
    } else if (g == 1) {
      ninf++;
    } else {
      nunb++;
    }
  }
  report(
      "lp: %d random LPs (m 1..8, n up to 72): %d optimal, %d infeasible, %d unbounded, "
      "all statuses equal to GLPK's; max |obj - obj_glpk| / max(1,|obj|) = %.2e; "
      "max KKT %.2e; max duality gap %.2e; max %d iterations",
      ntotal, nopt, ninf, nunb, dobj, kkt, gapmax, maxit);
  cr_assert(ninf >= 50 && nunb >= 20, "too few infeasible (%d) or unbounded (%d) cases", ninf,
            nunb);
}

// Warm starts: sequences of nearby LPs (A, b and the feasible point moved by 1e-4 .. 3e-2
// relative per step), each solved from the previous basis and from scratch. The optimum must be
// the same; the warm start must be taken whenever the old basis is still primal feasible, and
// refused (falling back to a cold start) for a stale or malformed basis.
static void perturbLp(Rng* r, Lp* lp, double* x0, double eps) {
  const int m = lp->m, n = lp->n;
  for (int j = 0; j < n; j++) {
    for (int i = 0; i < m; i++)
      if (lp->A[i * n + j] != 0) lp->A[i * n + j] *= 1 + eps * rngRange(r, -1, 1);
    const double hi = isfinite(lp->u[j]) ? lp->u[j] : lp->l[j] + 3;
    x0[j] = fmin(hi, fmax(lp->l[j], x0[j] + eps * rngRange(r, -1, 1)));
  }
  for (int i = 0; i < m; i++) {
    double s = 0;
    for (int j = 0; j < n; j++)
      s += lp->A[i * n + j] * x0[j];
    lp->b[i] = s;
  }
}

Test(qp, lp_warm_start, .timeout = 300) {
  Rng rng = {2718};
  int nsolve = 0, nwarm = 0, itw = 0, itc = 0, nsmall = 0, nfast = 0;
  double dobj = 0, kkt = 0;
  for (int t = 0; t < 150; t++) {
    Lp lp;
    genLp(&rng, &lp, 0);
    double x0[ASW_LP_MAXN];
    for (int j = 0; j < lp.n; j++)
      x0[j] = lp.l[j];
    perturbLp(&rng, &lp, x0, 0);
    aswLpBasis basis;
    memset(&basis, 0, sizeof(basis));
    const double eps = t % 3 == 0 ? 1e-4 : (t % 3 == 1 ? 3e-3 : 3e-2);
    for (int step = 0; step < 12; step++) {
      double xw[ASW_LP_MAXN], yw[ASW_LP_MAXM], xc[ASW_LP_MAXN];
      aswLpInfo iw, ic;
      cr_assert_eq(aswq_lpSolveWarm(xw, yw, NULL, &iw, &basis, lp.c, lp.A, lp.b, lp.l, lp.u, lp.m,
                                    lp.n, NULL),
                   ASW_OK);
      cr_assert_eq(
          aswq_lpSolve(xc, NULL, NULL, &ic, lp.c, lp.A, lp.b, lp.l, lp.u, lp.m, lp.n, NULL),
          ASW_OK);
      cr_assert_eq(iw.status, ic.status, "LP %d step %d: warm %s, cold %s", t, step,
                   asw_solveStatusName(iw.status), asw_solveStatusName(ic.status));
      cr_assert_eq(step == 0 ? 0 : iw.warm, iw.warm);
      if (step == 0) cr_assert_eq(iw.warm, 0, "no basis yet: must start cold");
      if (ic.status == ASW_SOLVE_OPTIMAL) {
        double rel = fabs(iw.objective - ic.objective) / fmax(1, fabs(ic.objective)), gap;
        double kk = lpKkt(&lp, xw, yw, &gap);
        dobj = fmax(dobj, rel);
        kkt = fmax(kkt, fmax(kk, gap));
        cr_assert(rel <= 1e-9 && kk <= 1e-9 && gap <= 1e-9,
                  "LP %d step %d (warm %d): objective %.17g vs cold %.17g, KKT %.3g, gap %.3g", t,
                  step, iw.warm, iw.objective, ic.objective, kk, gap);
        cr_assert(basis.valid, "LP %d step %d: an optimal solve keeps its basis", t, step);
      }
      if (step > 0) {
        nsolve++;
        nwarm += iw.warm;
        itw += iw.iterations;
        itc += ic.iterations;
        // Up to 3 rows a kept basis that is still optimal is confirmed without a pivot by the
        // written-out check (lpWarmOptimal); its x and y went through the KKT test above.
        nsmall += lp.m <= 3;
        nfast += lp.m <= 3 && iw.warm && iw.iterations == 0;
      }
      perturbLp(&rng, &lp, x0, eps);
    }
    // A stale basis of another size, and a malformed one, are refused: cold start, same optimum.
    aswLpBasis bad = basis;
    bad.n = lp.n + 1;
    double x1[ASW_LP_MAXN], x2[ASW_LP_MAXN];
    aswLpInfo i1, i2;
    aswq_lpSolveWarm(x1, NULL, NULL, &i1, &bad, lp.c, lp.A, lp.b, lp.l, lp.u, lp.m, lp.n, NULL);
    cr_assert_eq(i1.warm, 0);
    bad = basis;
    bad.head[0] = bad.m > 1 ? bad.head[1] : -1;  // a column twice (or none)
    aswq_lpSolveWarm(x2, NULL, NULL, &i2, &bad, lp.c, lp.A, lp.b, lp.l, lp.u, lp.m, lp.n, NULL);
    cr_assert_eq(i2.warm, 0);
    cr_assert_eq(i1.status, i2.status);
    if (i1.status == ASW_SOLVE_OPTIMAL) cr_assert(fabs(i1.objective - i2.objective) <= 1e-9);
  }
  report(
      "lp warm start: %d re-solves of perturbed LPs, %d from the previous basis; objective "
      "equal to the cold solve's to %.2e, KKT/gap %.2e; iterations %.2f warm vs %.2f cold on "
      "average; %d of %d re-solves with at most 3 rows confirmed the kept basis without a pivot",
      nsolve, nwarm, dobj, kkt, (double)itw / nsolve, (double)itc / nsolve, nfast, nsmall);
  cr_assert(nfast >= nsmall / 4, "the kept basis was confirmed only %d times of %d", nfast, nsmall);
  cr_assert(nwarm >= nsolve / 2, "the warm start was taken only %d times of %d", nwarm, nsolve);
  cr_assert(itw < itc, "warm starts saved no iterations (%d vs %d)", itw, itc);
}

// The demand and the capacity along a sequence of nearby problems, with the bases kept: the
// same values as from scratch.
Test(qp, demand_capacity_warm) {
  Rng rng = {4242};
  double dd = 0, dT = 0;
  int warmIters = 0, coldIters = 0;
  for (int t = 0; t < 40; t++) {
    Prob p;
    genProblem(&rng, &p, 24, 2 + t % 2, 1.0);
    double g[ASW_QP_MAXK] = {0.3, -1.0, 0.5};
    aswLpBasis bd, bc;
    memset(&bd, 0, sizeof(bd));
    memset(&bc, 0, sizeof(bc));
    for (int step = 0; step < 20; step++) {
      aswDemandInfo d1, d2;
      cr_assert_eq(aswq_demand(NULL, NULL, &d1, &bd, p.W, p.b, p.n, p.k, NULL), ASW_OK);
      double a[ASW_QP_MAXN], T1, T2;
      cr_assert_eq(aswq_demand(a, NULL, &d2, NULL, p.W, p.b, p.n, p.k, NULL), ASW_OK);
      cr_assert_eq(d1.status, d2.status);
      dd = fmax(dd, fabs(d1.demand - d2.demand) / fmax(1e-300, d2.demand));
      cr_assert(fabs(d1.demand - d2.demand) <= 1e-9 * d2.demand, "case %d step %d: %.17g vs %.17g",
                t, step, d1.demand, d2.demand);
      cr_assert_eq(d1.nceiling, 0, "no activations asked: no ceiling set");
      aswCapacityInfo c1, c2;
      aswq_capacity(&T1, a, &c1, &bc, p.W, p.b, g, p.n, p.k, 0, NULL);
      aswq_capacity(&T2, a, &c2, NULL, p.W, p.b, g, p.n, p.k, 0, NULL);
      cr_assert_eq(c1.status, c2.status);
      if (c2.status == ASW_SOLVE_OPTIMAL) {
        dT = fmax(dT, fabs(T1 - T2) / fmax(1, fabs(T2)));
        cr_assert(fabs(T1 - T2) <= 1e-9 * fmax(1, fabs(T2)), "case %d step %d: T %.17g vs %.17g", t,
                  step, T1, T2);
      }
      if (step > 0) warmIters += d1.lp_iterations + c1.iterations;
      if (step > 0) coldIters += d2.lp_iterations + c2.iterations;
      // The next frame: W and the load move a little.
      for (int i = 0; i < p.n * p.k; i++)
        p.W[i] *= 1 + 2e-3 * rngRange(&rng, -1, 1);
      for (int i = 0; i < p.n; i++)
        p.atrue[i] = fmin(1, fmax(0, p.atrue[i] + 0.01 * rngRange(&rng, -1, 1)));
      mulW(p.b, p.W, p.atrue, p.n, p.k);
    }
  }
  report(
      "demand and capacity with kept bases: max relative difference from scratch %.2e / %.2e; "
      "%d LP iterations warm against %d cold over 760 re-solves of each",
      dd, dT, warmIters, coldIters);
  cr_assert(warmIters < coldIters / 2);
}

// Degenerate LPs that cycle under Dantzig's rule without an anti-cycling device, and a
// heavily degenerate random family (all x0 at bounds, b = A x0 with b = 0 rows).
Test(qp, lp_degenerate) {
  // Beale's example (cycles with the textbook rule): min -3/4 x4 + 20 x5 - 1/2 x6 + 6 x7.
  double A[3 * 7] = {1, 0, 0, 0.25, -8,  -1,   9,  //
                     0, 1, 0, 0.5,  -12, -0.5, 3,  //
                     0, 0, 1, 0,    0,   1,    0};
  double b[3] = {0, 0, 1}, c[7] = {0, 0, 0, -0.75, 20, -0.5, 6}, l[7] = {0}, u[7], x[7], y[3];
  for (int j = 0; j < 7; j++)
    u[j] = HUGE_VAL;
  aswLpInfo info;
  aswq_lpSolve(x, y, NULL, &info, c, A, b, l, u, 3, 7, NULL);
  cr_assert_eq(info.status, ASW_SOLVE_OPTIMAL, "Beale: %s", asw_solveStatusName(info.status));
  cr_assert(fabs(info.objective + 1.25) < 1e-12, "Beale objective %.17g (want -1.25)",
            info.objective);
  Rng rng = {2718};
  int n = 0, maxit = 0;
  for (int t = 0; t < 200; t++) {
    Lp lp;
    genLp(&rng, &lp, 0);
    double x0[ASW_LP_MAXN];
    for (int j = 0; j < lp.n; j++) {
      x0[j] = (rngUniform(&rng) < 0.5 || !isfinite(lp.u[j])) ? lp.l[j] : lp.u[j];
    }
    for (int i = 0; i < lp.m; i++) {
      double s = 0;
      for (int j = 0; j < lp.n; j++)
        s += lp.A[i * lp.n + j] * x0[j];
      lp.b[i] = s;
    }
    double xx[ASW_LP_MAXN], yy[ASW_LP_MAXM], xg[ASW_LP_MAXN], og, gap;
    aswq_lpSolve(xx, yy, NULL, &info, lp.c, lp.A, lp.b, lp.l, lp.u, lp.m, lp.n, NULL);
    cr_assert(ref_glpkLp(&og, xg, lp.c, lp.A, lp.b, NULL, lp.l, lp.u, lp.m, lp.n) == 0);
    cr_assert_eq(info.status, ASW_SOLVE_OPTIMAL, "degenerate LP %d: %s", t,
                 asw_solveStatusName(info.status));
    cr_assert(fabs(info.objective - og) <= 1e-9 * fmax(1, fabs(og)),
              "degenerate LP %d (m=%d n=%d): objective %.17g, GLPK %.17g", t, lp.m, lp.n,
              info.objective, og);
    cr_assert(lpKkt(&lp, xx, yy, &gap) <= 1e-9 && gap <= 1e-9);
    if (info.iterations > maxit) maxit = info.iterations;
    n++;
  }
  report(
      "lp degenerate: Beale's cycling example solved (%d iterations); %d degenerate "
      "random LPs equal to GLPK, max %d iterations",
      info.iterations, n, maxit);
}

//------------------------------------------------------------------------------------------------
// Muscle demand.

// Smallest ceiling s at which the QP is feasible, by bisection on [0, s_hi].
static double demandBisect(const Prob* p, double shi) {
  double lo = 0, hi = shi, a[ASW_QP_MAXN];
  for (int it = 0; it < 200 && hi - lo > 1e-13 * hi; it++) {
    double mid = 0.5 * (lo + hi), nu[ASW_QP_MAXK] = {0};
    aswQpInfo info;
    aswq_qpSolve(a, nu, &info, p->W, p->b, mid, p->n, p->k, NULL);
    if (info.status == ASW_SOLVE_OPTIMAL) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  return hi;
}

Test(qp, demand_vs_bisection_and_glpk, .timeout = 300) {
  Rng rng = {1618};
  double dbis = 0, dglpk = 0, dscale = 0, worst_ss = -HUGE_VAL, resmax = 0;
  int nprob = 0, nceil = 0;
  for (int t = 0; t < 300; t++) {
    Prob p;
    genProblem(&rng, &p, 24, 2 + t % 3, 1.0);
    double amax = 0;
    for (int i = 0; i < p.n; i++)
      amax = fmax(amax, p.atrue[i]);
    double a[ASW_QP_MAXN], nu[ASW_QP_MAXK] = {0};
    aswDemandInfo info;
    cr_assert_eq(aswq_demand(a, nu, &info, NULL, p.W, p.b, p.n, p.k, NULL), ASW_OK);
    cr_assert_eq(info.status, ASW_SOLVE_OPTIMAL, "problem %d: %s", t,
                 asw_solveStatusName(info.status));
    cr_assert_eq(info.qp_status, ASW_SOLVE_OPTIMAL, "problem %d: secondary QP %s", t,
                 asw_solveStatusName(info.qp_status));
    const double s = info.demand;
    cr_assert(s <= amax * (1 + 1e-12), "problem %d: demand %.17g > max a_true %.17g", t, s, amax);
    // Bisection with the QP as the feasibility oracle.
    double sb = demandBisect(&p, amax);
    double rel = fabs(sb - s) / s;
    dbis = fmax(dbis, rel);
    cr_assert(rel <= 1e-9, "problem %d: demand %.17g, bisection %.17g", t, s, sb);
    // GLPK: min s s.t. W a = b, a_i - s <= 0, a >= 0.
    const int n = p.n, k = p.k, nc = n + 1, mr = k + n;
    double A[(ASW_QP_MAXK + ASW_QP_MAXN) * (ASW_QP_MAXN + 1)] = {0}, rhs[ASW_QP_MAXK + ASW_QP_MAXN];
    double cst[ASW_QP_MAXN + 1] = {0}, l[ASW_QP_MAXN + 1] = {0}, u[ASW_QP_MAXN + 1], xg[64],
                             og = NAN;
    int le[ASW_QP_MAXK + ASW_QP_MAXN] = {0};
    for (int j = 0; j < k; j++) {
      for (int i = 0; i < n; i++)
        A[j * nc + i] = p.W[j * n + i];
      rhs[j] = p.b[j];
    }
    for (int i = 0; i < n; i++) {
      A[(k + i) * nc + i] = 1, A[(k + i) * nc + n] = -1, rhs[k + i] = 0, le[k + i] = 1;
      u[i] = HUGE_VAL;
    }
    u[n] = HUGE_VAL, cst[n] = 1;
    cr_assert(ref_glpkLp(&og, xg, cst, A, rhs, le, l, u, mr, nc) == 0);
    rel = fabs(og - s) / s;
    dglpk = fmax(dglpk, rel);
    cr_assert(rel <= 1e-9, "problem %d: demand %.17g, GLPK %.17g", t, s, og);
    // The activations: W a = b, max a = s* (1 + slack), least squares among GLPK's optimum too.
    Kkt kk = kktCheck(&p, a, a, a);  // only primal and bound are used here
    resmax = fmax(resmax, kk.primal);
    cr_assert(kk.primal <= 1e-9, "problem %d: residual %.3g", t, kk.primal);
    double am = 0, ss = 0, ssg = 0;
    aswQpOption qo;
    aswq_qpDefaultOption(&qo);
    const double slack = qo.demand_slack;  // the secondary QP's ceiling is s* (1 + slack)
    for (int i = 0; i < n; i++) {
      cr_assert(a[i] >= 0 && a[i] <= s * (1 + 1.0000001 * slack), "problem %d: a[%d] = %.17g", t, i,
                a[i]);
      am = fmax(am, a[i]), ss += a[i] * a[i], ssg += xg[i] * xg[i];
      int bit = (info.ceiling >> i) & 1u;
      cr_assert(bit == (a[i] >= s * (1 + slack)), "problem %d: ceiling bit %d wrong", t, i);
    }
    cr_assert(am >= s * (1 - 1e-9), "problem %d: max a %.17g below demand %.17g", t, am, s);
    cr_assert(info.nceiling >= 1);
    cr_assert(ss <= ssg + 1e-9, "problem %d: sum a^2 = %.17g > GLPK's solution's %.17g", t, ss,
              ssg);
    worst_ss = fmax(worst_ss, ss - ssg);
    nceil += info.nceiling;
    // Scaling b by 2 doubles the demand.
    for (int j = 0; j < k; j++)
      p.b[j] *= 2;
    aswDemandInfo info2;
    aswq_demand(a, NULL, &info2, NULL, p.W, p.b, n, k, NULL);
    rel = fabs(info2.demand - 2 * s) / (2 * s);
    dscale = fmax(dscale, rel);
    cr_assert(rel <= 1e-12, "problem %d: demand(2b) = %.17g, 2 demand(b) = %.17g", t, info2.demand,
              2 * s);
    nprob++;
  }
  report(
      "demand: %d problems: max rel diff vs bisection %.2e, vs GLPK %.2e, demand(2b) vs "
      "2 demand(b) %.2e; max residual %.2e; mean %.2f muscles at the ceiling; "
      "max (sum a^2 - sum a_glpk^2) = %.2e",
      nprob, dbis, dglpk, dscale, resmax, (double)nceil / nprob, worst_ss);
}

Test(qp, demand_edge_cases) {
  Rng rng = {11};
  Prob p;
  genProblem(&rng, &p, 24, 3, 1.0);
  double a[ASW_QP_MAXN], nu[ASW_QP_MAXK] = {0.5, -0.25, 2};
  aswDemandInfo info;
  // b = 0.
  double b0[3] = {0, 0, 0};
  aswq_demand(a, nu, &info, NULL, p.W, b0, p.n, p.k, NULL);
  cr_assert_eq(info.status, ASW_SOLVE_OPTIMAL);
  cr_assert(info.demand == 0 && info.ceiling == 0 && info.nceiling == 0);
  for (int i = 0; i < p.n; i++)
    cr_assert(a[i] == 0);
  // Outside the cone: every muscle pulls row 0 positive, b_0 < 0.
  int nunb = 0;
  for (int t = 0; t < 50; t++) {
    genProblem(&rng, &p, 24, 2 + t % 3, 1.0);
    for (int i = 0; i < p.n; i++)
      p.W[i] = fabs(p.W[i]);
    p.b[0] = -rngRange(&rng, 1e-3, 10);
    aswq_demand(a, nu, &info, NULL, p.W, p.b, p.n, p.k, NULL);
    cr_assert_eq(info.status, ASW_SOLVE_UNBALANCEABLE, "case %d: %s", t,
                 asw_solveStatusName(info.status));
    cr_assert(info.demand == 0 && isfinite(info.residual));
    for (int i = 0; i < p.n; i++)
      cr_assert(a[i] == 0);
    cr_assert(allFiniteT(nu, p.k));
    nunb++;
  }
  // W = 0, b != 0.
  double Z[3 * 24] = {0}, b1[3] = {0, 1, 0};
  aswq_demand(a, nu, &info, NULL, Z, b1, 24, 3, NULL);
  cr_assert_eq(info.status, ASW_SOLVE_UNBALANCEABLE);
  // b on the cone's boundary direction but inside it: a single muscle (column 5) times 0.37.
  genProblem(&rng, &p, 24, 3, 1.0);
  for (int j = 0; j < 3; j++)
    p.b[j] = 0.37 * p.W[j * 24 + 5];
  aswq_demand(a, nu, &info, NULL, p.W, p.b, 24, 3, NULL);
  cr_assert_eq(info.status, ASW_SOLVE_OPTIMAL);
  cr_assert(info.demand <= 0.37 * (1 + 1e-12));
  report(
      "demand edge cases: b = 0 gives 0; %d loads outside the cone reported "
      "unbalanceable with finite zero outputs; W = 0 unbalanceable",
      nunb);
}

//------------------------------------------------------------------------------------------------
// Capacity LP.

Test(qp, capacity_vs_glpk) {
  Rng rng = {1414};
  int nopt = 0, ninf = 0, nunb = 0, none = 0;
  double dT = 0, resmax = 0;
  for (int t = 0; t < 400; t++) {
    Prob p;
    genProblem(&rng, &p, 24, 2 + t % 3, 1.0);
    const int n = p.n, k = p.k, nonneg = t % 2;
    double g[ASW_QP_MAXK];
    for (int j = 0; j < k; j++)
      p.b[j] *= 0.5, g[j] = rngRange(&rng, -5, 5);
    if (t % 5 >= 3) {
      // T on one row only, as in the loads (g = +-e_2): with T free, the one-row LP.
      const int jt = (int)(rngRange(&rng, 0, k - 1e-9));
      for (int j = 0; j < k; j++)
        g[j] = j == jt ? g[j] : 0;
      none += !nonneg;
    }
    if (t % 7 == 6) {
      // No load direction: unlimited when b is reachable, infeasible when it is not.
      for (int j = 0; j < k; j++)
        g[j] = 0;
      if (t % 14 == 13) {
        for (int j = 0; j < k; j++)
          p.b[j] *= 100;
      }
    }
    double T, a[ASW_QP_MAXN];
    aswCapacityInfo info;
    cr_assert_eq(aswq_capacity(&T, a, &info, NULL, p.W, p.b, g, n, k, nonneg, NULL), ASW_OK);
    // GLPK: min -T.
    double A[ASW_QP_MAXK * (ASW_QP_MAXN + 1)], cst[ASW_QP_MAXN + 1] = {0}, l[ASW_QP_MAXN + 1];
    double u[ASW_QP_MAXN + 1], xg[ASW_QP_MAXN + 1], og;
    for (int j = 0; j < k; j++) {
      for (int i = 0; i < n; i++)
        A[j * (n + 1) + i] = p.W[j * n + i];
      A[j * (n + 1) + n] = g[j];
    }
    for (int i = 0; i < n; i++)
      l[i] = 0, u[i] = 1;
    l[n] = nonneg ? 0 : -HUGE_VAL, u[n] = HUGE_VAL, cst[n] = -1;
    int gs = ref_glpkLp(&og, xg, cst, A, p.b, NULL, l, u, k, n + 1);
    cr_assert(gs >= 0);
    const aswSolveStatus want[] = {ASW_SOLVE_OPTIMAL, ASW_SOLVE_INFEASIBLE, ASW_SOLVE_UNBOUNDED};
    cr_assert_eq(info.status, want[gs], "case %d: %s, GLPK %d", t, asw_solveStatusName(info.status),
                 gs);
    cr_assert(isfinite(T) && allFiniteT(a, n) && isfinite(info.residual));
    if (gs == 0) {
      double rel = fabs(T + og) / fmax(1, fabs(og));
      dT = fmax(dT, rel);
      cr_assert(rel <= 1e-9, "case %d: T = %.17g, GLPK %.17g", t, T, -og);
      resmax = fmax(resmax, info.residual / probScale(&p));
      cr_assert(info.residual <= 1e-9 * probScale(&p));
      nopt++;
    } else {
      cr_assert(T == 0);
      cr_assert_eq(info.unlimited, gs == 2);
      ninf += gs == 1, nunb += gs == 2;
    }
  }
  report(
      "capacity: %d optimal (max rel |T - T_glpk| %.2e, max residual/scale %.2e), %d "
      "infeasible, %d unlimited, %d with a free T on one row, statuses equal to GLPK's",
      nopt, dT, resmax, ninf, nunb, none);
  cr_assert(ninf > 0 && nunb > 0 && none > 50);
}

//------------------------------------------------------------------------------------------------
// Polynomial criterion.

Test(qp, pow3_kkt_and_slsqp, .timeout = 300) {
  Rng rng = {3};
  Kkt worst = {0, 0, 0, 0, 0};
  double dsl = 0;
  int nprob = 400, maxit = 0, tot = 0;
  for (int t = 0; t < nprob; t++) {
    Prob p;
    genProblem(&rng, &p, 24, 2 + t % 3, 1.0);
    double a[ASW_QP_MAXN], nu[ASW_QP_MAXK] = {0}, grad[ASW_QP_MAXN];
    aswQpInfo info;
    aswq_qpSolvePow(a, nu, &info, p.W, p.b, p.c, 3.0, p.n, p.k, NULL);
    cr_assert_eq(info.status, ASW_SOLVE_OPTIMAL, "problem %d: %s after %d iterations", t,
                 asw_solveStatusName(info.status), info.iterations);
    for (int i = 0; i < p.n; i++)
      grad[i] = 3 * a[i] * a[i];
    Kkt kk = kktCheck(&p, a, grad, nu);
    kktAccum(&worst, kk);
    cr_assert(kktMax(kk) <= 1e-9, "problem %d: KKT primal %.3g stat %.3g sign %.3g compl %.3g", t,
              kk.primal, kk.stat, kk.sign, kk.compl );
    double asl[ASW_QP_MAXN];
    cr_assert(slsqp(asl, &p, 3) > 0);
    double d = maxAbsDiff(a, asl, p.n);
    dsl = fmax(dsl, d);
    cr_assert(d <= 1e-6, "problem %d: |a - a_slsqp| = %.3g", t, d);
    tot += info.iterations;
    if (info.iterations > maxit) maxit = info.iterations;
  }
  report(
      "pow p=3: %d problems converged, mean %.2f / max %d iterations; max KKT primal "
      "%.2e bound %.2e stat %.2e sign %.2e compl %.2e; max |a - a_slsqp| %.2e",
      nprob, (double)tot / nprob, maxit, worst.primal, worst.bound, worst.stat, worst.sign,
      worst.compl, dsl);
}

Test(qp, pow_other_exponents) {
  Rng rng = {5};
  const double ps[] = {1.5, 2, 2.5, 4};
  double d2 = 0, kmax = 0;
  for (int t = 0; t < 200; t++) {
    Prob p;
    genProblem(&rng, &p, 24, 2 + t % 3, 1.0);
    const double pe = ps[t % 4];
    double a[ASW_QP_MAXN], nu[ASW_QP_MAXK] = {0}, grad[ASW_QP_MAXN];
    aswQpInfo info;
    aswq_qpSolvePow(a, nu, &info, p.W, p.b, p.c, pe, p.n, p.k, NULL);
    cr_assert_eq(info.status, ASW_SOLVE_OPTIMAL, "problem %d p=%g: %s", t, pe,
                 asw_solveStatusName(info.status));
    for (int i = 0; i < p.n; i++)
      grad[i] = pe * pow(a[i], pe - 1);
    Kkt kk = kktCheck(&p, a, grad, nu);
    kmax = fmax(kmax, kktMax(kk));
    cr_assert(kktMax(kk) <= 1e-9, "problem %d p=%g: KKT %.3g", t, pe, kktMax(kk));
    if (pe == 2) {
      double aq[ASW_QP_MAXN], nq[ASW_QP_MAXK] = {0};
      aswq_qpSolve(aq, nq, &info, p.W, p.b, p.c, p.n, p.k, NULL);
      double d = maxAbsDiff(a, aq, p.n);
      for (int j = 0; j < p.k; j++)
        d = fmax(d, fabs(nu[j] - 2 * nq[j]) / fmax(1, fabs(nu[j])));
      d2 = fmax(d2, d);
      cr_assert(d <= 1e-9, "problem %d: p = 2 differs from the QP by %.3g", t, d);
    }
  }
  // Infeasible loads are reported by this solver too.
  Prob p;
  genProblem(&rng, &p, 24, 3, 1.0);
  for (int j = 0; j < 3; j++)
    p.b[j] *= 50;
  double a[ASW_QP_MAXN], nu[ASW_QP_MAXK] = {0};
  aswQpInfo info;
  aswq_qpSolvePow(a, nu, &info, p.W, p.b, p.c, 3.0, p.n, p.k, NULL);
  double rb = 0;
  for (int j = 0; j < 3; j++)
    rb += info.ray[j] * p.b[j];
  cr_assert_eq(info.status, ASW_SOLVE_INFEASIBLE, "50 b: %s", asw_solveStatusName(info.status));
  cr_assert(rb > support(&p, info.ray) && allFiniteT(a, 24) && allFiniteT(nu, 3));
  report(
      "pow p in {1.5, 2, 2.5, 4}: 200 problems, max KKT %.2e; p = 2 vs QP (a, nu/2) "
      "max diff %.2e; 50 b infeasible with certificate",
      kmax, d2);
}

//------------------------------------------------------------------------------------------------
// The paper's iterative scheme.

Test(qp, paper_scheme, .timeout = 300) {
  Rng rng = {2007};
  const int nprob = 500;
  int nconv = 0, itmax = 0, itsum = 0, nzero = 0, it0sum = 0;
  int its[500];
  double dmax = 0, dsum = 0, excess = 0;
  for (int t = 0; t < nprob; t++) {
    Prob p;
    genProblem(&rng, &p, 24, 2 + t % 3, 1.0);
    double a[ASW_QP_MAXN], aq[ASW_QP_MAXN], nu[ASW_QP_MAXK] = {0};
    aswQpInfo info, qi;
    cr_assert_eq(aswq_qpSolvePaper(a, &info, p.W, p.b, NULL, 1.0, p.n, p.k, NULL), ASW_OK);
    aswq_qpSolve(aq, nu, &qi, p.W, p.b, 1.0, p.n, p.k, NULL);
    cr_assert_eq(qi.status, ASW_SOLVE_OPTIMAL);
    cr_assert(info.status == ASW_SOLVE_OPTIMAL || info.status == ASW_SOLVE_MAXITER);
    if (info.status != ASW_SOLVE_OPTIMAL) continue;
    Kkt kk = kktCheck(&p, a, a, nu);
    cr_assert(kk.primal <= 1e-10, "problem %d: paper residual %.3g", t, kk.primal);
    for (int i = 0; i < p.n; i++) {
      cr_assert(a[i] >= 0 && a[i] <= 1, "problem %d: paper a[%d] = %.17g", t, i, a[i]);
    }
    double sp = 0, sq = 0;
    for (int i = 0; i < p.n; i++)
      sp += a[i] * a[i], sq += aq[i] * aq[i];
    // The QP optimum is the least sum of squares: the scheme can only do worse.
    cr_assert(sq <= sp + 1e-12, "problem %d: paper %.17g below the QP optimum %.17g", t, sp, sq);
    excess = fmax(excess, 0.5 * (sp - sq));
    double d = maxAbsDiff(a, aq, p.n);
    dmax = fmax(dmax, d), dsum += d;
    its[nconv++] = info.iterations;
    itsum += info.iterations;
    if (info.iterations > itmax) itmax = info.iterations;
    // From a zero start (the paper's): one more step, the projection of 0.
    double zero[ASW_QP_MAXN] = {0};
    aswq_qpSolvePaper(a, &info, p.W, p.b, zero, 1.0, p.n, p.k, NULL);
    if (info.status == ASW_SOLVE_OPTIMAL) nzero++, it0sum += info.iterations;
  }
  report(
      "paper scheme (eps 0.01): %d of %d problems converged; iterations median %d, mean "
      "%.1f, max %d; from a = 0: %d converged, mean %.1f iterations",
      nconv, nprob, medianInt(its, nconv), nconv ? (double)itsum / nconv : 0.0, itmax, nzero,
      nzero ? (double)it0sum / nzero : 0.0);
  report(
      "paper scheme: distance from the QP optimum |a - a_qp|_inf: max %.3f, mean %.3f; "
      "largest excess of sum a^2/2 over the optimum %.3g",
      dmax, nconv ? dsum / nconv : 0.0, excess);
  cr_assert(nconv > 0, "the scheme never converged");
  // A load outside the reach: the scheme cannot converge and must say so.
  Prob p;
  genProblem(&rng, &p, 24, 3, 1.0);
  for (int j = 0; j < 3; j++)
    p.b[j] *= 50;
  double a[ASW_QP_MAXN];
  aswQpInfo info;
  aswQpOption opt;
  aswq_qpDefaultOption(&opt);
  opt.paper_maxiter = 2000;
  aswq_qpSolvePaper(a, &info, p.W, p.b, NULL, 1.0, 24, 3, &opt);
  cr_assert_eq(info.status, ASW_SOLVE_MAXITER);
  cr_assert_eq(info.iterations, 2000);
  cr_assert(allFiniteT(a, 24));
}

//------------------------------------------------------------------------------------------------
// Poisoned memory: unused parts of every buffer hold NaN; results must equal the clean run's
// bit for bit, and nothing beyond the used sizes may be written.

static int nanTail(const double* v, int from, int to) {
  for (int i = from; i < to; i++) {
    if (!isnan(v[i])) return 0;
  }
  return 1;
}

Test(qp, poisoned_memory) {
  Rng rng = {404};
  for (int t = 0; t < 30; t++) {
    Prob p;
    const int n = 20 + t % 5, k = 2 + t % 3;
    genProblem(&rng, &p, n, k, 1.0);
    double W[ASW_QP_MAXK * ASW_QP_MAXN], b[ASW_QP_MAXK], a[ASW_QP_MAXN], nu[ASW_QP_MAXK];
    double g[ASW_QP_MAXK], ac[ASW_QP_MAXN], nuc[ASW_QP_MAXK] = {0};
    for (int i = 0; i < ASW_QP_MAXK * ASW_QP_MAXN; i++)
      W[i] = nan("");
    for (int i = 0; i < ASW_QP_MAXN; i++)
      a[i] = nan("");
    for (int j = 0; j < ASW_QP_MAXK; j++)
      b[j] = nu[j] = g[j] = nan("");
    memcpy(W, p.W, sizeof(double) * (size_t)(n * k));
    memcpy(b, p.b, sizeof(double) * (size_t)k);
    for (int j = 0; j < k; j++)
      nu[j] = 0, g[j] = 1.0 + j;
    aswQpInfo i1, i2;
    aswq_qpSolve(ac, nuc, &i1, p.W, p.b, 1.0, n, k, NULL);
    aswq_qpSolve(a, nu, &i2, W, b, 1.0, n, k, NULL);
    cr_assert(memcmp(a, ac, sizeof(double) * (size_t)n) == 0 && i1.iterations == i2.iterations,
              "qp %d: poisoned buffers changed the result", t);
    cr_assert(nanTail(a, n, ASW_QP_MAXN) && nanTail(nu, k, ASW_QP_MAXK), "qp %d: wrote past n", t);
    // Polynomial.
    for (int j = 0; j < k; j++)
      nu[j] = 0, nuc[j] = 0;
    aswq_qpSolvePow(ac, nuc, &i1, p.W, p.b, 1.0, 3.0, n, k, NULL);
    aswq_qpSolvePow(a, nu, &i2, W, b, 1.0, 3.0, n, k, NULL);
    cr_assert(memcmp(a, ac, sizeof(double) * (size_t)n) == 0, "pow %d: poisoned result", t);
    cr_assert(nanTail(a, n, ASW_QP_MAXN) && nanTail(nu, k, ASW_QP_MAXK));
    // Paper scheme.
    aswq_qpSolvePaper(ac, &i1, p.W, p.b, NULL, 1.0, n, k, NULL);
    aswq_qpSolvePaper(a, &i2, W, b, NULL, 1.0, n, k, NULL);
    cr_assert(memcmp(a, ac, sizeof(double) * (size_t)n) == 0, "paper %d: poisoned result", t);
    cr_assert(nanTail(a, n, ASW_QP_MAXN));
    // Demand.
    aswDemandInfo d1, d2;
    aswq_demand(ac, NULL, &d1, NULL, p.W, p.b, n, k, NULL);
    aswq_demand(a, NULL, &d2, NULL, W, b, n, k, NULL);
    cr_assert(memcmp(a, ac, sizeof(double) * (size_t)n) == 0 && d1.demand == d2.demand &&
                  d1.ceiling == d2.ceiling,
              "demand %d: poisoned result", t);
    cr_assert(nanTail(a, n, ASW_QP_MAXN));
    // Capacity.
    double T1, T2;
    aswCapacityInfo c1, c2;
    double gc[ASW_QP_MAXK];
    memcpy(gc, g, sizeof(gc));
    aswq_capacity(&T1, ac, &c1, NULL, p.W, p.b, gc, n, k, t % 2, NULL);
    aswq_capacity(&T2, a, &c2, NULL, W, b, g, n, k, t % 2, NULL);
    cr_assert(memcmp(a, ac, sizeof(double) * (size_t)n) == 0 && T1 == T2,
              "capacity %d: poisoned result", t);
    cr_assert(nanTail(a, n, ASW_QP_MAXN));
  }
  // LP: A, b, cost, l, u in maximum-size buffers with NaN beyond the used parts.
  for (int t = 0; t < 30; t++) {
    Lp lp;
    genLp(&rng, &lp, 0);
    const int m = lp.m, n = lp.n;
    double A[ASW_LP_MAXM * ASW_LP_MAXN], b[ASW_LP_MAXM], c[ASW_LP_MAXN], l[ASW_LP_MAXN];
    double u[ASW_LP_MAXN], x[ASW_LP_MAXN], y[ASW_LP_MAXM], d[ASW_LP_MAXN];
    double xc[ASW_LP_MAXN], yc[ASW_LP_MAXM], dc[ASW_LP_MAXN];
    for (int i = 0; i < ASW_LP_MAXM * ASW_LP_MAXN; i++)
      A[i] = nan("");
    for (int i = 0; i < ASW_LP_MAXN; i++)
      c[i] = l[i] = u[i] = x[i] = d[i] = nan("");
    for (int i = 0; i < ASW_LP_MAXM; i++)
      b[i] = y[i] = nan("");
    memcpy(A, lp.A, sizeof(double) * (size_t)(m * n));
    memcpy(b, lp.b, sizeof(double) * (size_t)m);
    memcpy(c, lp.c, sizeof(double) * (size_t)n);
    memcpy(l, lp.l, sizeof(double) * (size_t)n);
    memcpy(u, lp.u, sizeof(double) * (size_t)n);
    aswLpInfo i1, i2;
    aswq_lpSolve(xc, yc, dc, &i1, lp.c, lp.A, lp.b, lp.l, lp.u, m, n, NULL);
    aswq_lpSolve(x, y, d, &i2, c, A, b, l, u, m, n, NULL);
    cr_assert(memcmp(x, xc, sizeof(double) * (size_t)n) == 0 &&
                  memcmp(y, yc, sizeof(double) * (size_t)m) == 0 && i1.status == i2.status,
              "lp %d: poisoned buffers changed the result", t);
    cr_assert(
        nanTail(x, n, ASW_LP_MAXN) && nanTail(y, m, ASW_LP_MAXM) && nanTail(d, n, ASW_LP_MAXN),
        "lp %d: wrote past the used sizes", t);
  }
  report(
      "poisoned memory: 30 QP/pow/paper/demand/capacity and 30 LP problems give "
      "bit-identical results with NaN in the unused buffer parts, which stay untouched");
}

//------------------------------------------------------------------------------------------------
// The checkers used above must be able to fail: feed them slightly wrong answers.
Test(qp, checkers_detect_errors) {
  Rng rng = {8};
  Prob p;
  genProblem(&rng, &p, 24, 3, 1.0);
  double a[ASW_QP_MAXN], nu[ASW_QP_MAXK] = {0}, bad[ASW_QP_MAXN], nub[ASW_QP_MAXK];
  aswQpInfo info;
  aswq_qpSolve(a, nu, &info, p.W, p.b, p.c, p.n, p.k, NULL);
  cr_assert(kktMax(kktCheck(&p, a, a, nu)) <= 1e-9);
  int ifree = -1, ilow = -1;
  for (int i = 0; i < p.n; i++) {
    if (a[i] > 0.1 && a[i] < 0.9) ifree = i;
    if (a[i] == 0) ilow = i;
  }
  cr_assert(ifree >= 0 && ilow >= 0, "fixture: need a free and a lower-bound muscle");
  // A free activation moved by 1e-6: stationarity (and the residual) must notice.
  memcpy(bad, a, sizeof(a));
  bad[ifree] += 1e-6;
  Kkt k1 = kktCheck(&p, bad, bad, nu);
  cr_assert(k1.stat > 1e-9 && k1.primal > 1e-12, "stat %.3g primal %.3g", k1.stat, k1.primal);
  // A muscle at 0 lifted to 1e-3: complementarity or stationarity must notice.
  memcpy(bad, a, sizeof(a));
  bad[ilow] = 1e-3;
  Kkt k2 = kktCheck(&p, bad, bad, nu);
  cr_assert(kktMax(k2) > 1e-9);
  // Multipliers of the wrong sign.
  for (int j = 0; j < p.k; j++)
    nub[j] = -nu[j];
  cr_assert(kktMax(kktCheck(&p, a, a, nub)) > 1e-9);
  // A bound violation.
  memcpy(bad, a, sizeof(a));
  bad[ifree] = 1.5;
  cr_assert(kktCheck(&p, bad, bad, nu).bound > 0.4);
  // No direction certifies a reachable b infeasible.
  for (int t = 0; t < 100; t++) {
    double y[ASW_QP_MAXK], yb = 0;
    for (int j = 0; j < p.k; j++)
      y[j] = rngRange(&rng, -1, 1), yb += y[j] * p.b[j];
    cr_assert(yb <= support(&p, y) * (1 + 1e-12));
  }
  // LP: perturbed duals break the KKT/duality check.
  Lp lp;
  genLp(&rng, &lp, 0);
  double x[ASW_LP_MAXN], y[ASW_LP_MAXM], gap;
  aswLpInfo li;
  aswq_lpSolve(x, y, NULL, &li, lp.c, lp.A, lp.b, lp.l, lp.u, lp.m, lp.n, NULL);
  cr_assert_eq(li.status, ASW_SOLVE_OPTIMAL);
  cr_assert(lpKkt(&lp, x, y, &gap) <= 1e-9 && gap <= 1e-9);
  y[0] += 1e-3;
  double kk = lpKkt(&lp, x, y, &gap);
  cr_assert(kk > 1e-9 || gap > 1e-9, "LP checker missed a dual error: %.3g %.3g", kk, gap);
  report(
      "checkers: KKT, certificate and LP checks reject perturbed answers (stat %.2e, "
      "compl/sign %.2e)",
      k1.stat, kktMax(k2));
}
