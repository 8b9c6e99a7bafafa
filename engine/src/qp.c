// qp.c: small dense solvers for muscle activations (see qp.h for the interface).
//
// The mathematics, with the labels (S1)... cited below, is in docs/solvers.md. Every scratch
// array has a fixed maximum size and lives on the stack; nothing here allocates, prints or
// keeps state between calls.
#include "qp.h"

#include <math.h>
#include <string.h>

#define QP_MAXN ASW_QP_MAXN
#define QP_MAXK ASW_QP_MAXK
#define LP_MAXM ASW_LP_MAXM
#define LP_MAXV (ASW_LP_MAXN + ASW_LP_MAXM)  // structural + artificial columns

// Smallest |v| accepted when an artificial variable is pivoted out of the basis after phase 1
// (docs/solvers.md, S7 "Phase 1 to phase 2"). A smaller pivot would move the entering
// variable by (artificial value) / |v| and could undo the feasibility phase 1 reached.
#define LP_DRIVE_PIVOT 1e-5

// Relative width of a tie in the ratio test.
#define LP_RATIO_TIE 1e-12

// Relative size under which an LU pivot of the basis matrix counts as zero.
#define LP_SINGULAR 1e-13

// Line search of the polynomial criterion: iterations, and the accuracy |phi'(t)| <=
// POW_LS_ACCURACY phi'(0) at which it stops (docs/solvers.md, S9).
#define POW_LS_MAXITER  60
#define POW_LS_ACCURACY 1e-3

// Relative size under which an accumulated line-search slope counts as zero (rounding).
#define QP_SLOPE_ZERO 1e-14
// Newton iterations after which the free-set polish (docs/solvers.md, S6) is tried at each
// iteration; the pipeline's problems take 1-6.
#define QP_POLISH_AFTER 8
// Distance past a bound, relative to c, at which a polished activation is clipped to it
// (rounding) rather than rejected.
#define QP_POLISH_BOUND 1e-12
// Tolerance of the polish's sign test on the bound columns, relative to c: w_i . y >= c - tol
// at the ceiling, <= tol at zero (at a degenerate vertex a bound column's w_i . y is c or 0 up
// to rounding).
#define QP_POLISH_SIGN 1e-9

const char* aswu_solveStatusName(aswSolveStatus s) {
  switch (s) {
#define ASW_X_CASE(name, val, msg) \
  case name:                       \
    return msg;
    ASW_SOLVE_STATUS_LIST(ASW_X_CASE)
#undef ASW_X_CASE
  }
  return "unknown solver status";
}

void aswu_lpDefaultOption(aswLpOption* opt) {
  opt->feas_tol = 1e-9;
  opt->opt_tol = 1e-9;
  opt->pivot_tol = 1e-9;
  opt->maxiter = 1000;
  opt->bland_after = 8;
}

void aswu_qpDefaultOption(aswQpOption* opt) {
  opt->tol = 1e-12;
  opt->reg = 1e-12;
  opt->infeas_tol = 1e-9;
  opt->armijo = 1e-4;
  opt->maxiter = 100;
  opt->known_feasible = 0;
  opt->input_finite = 0;
  opt->paper_eps = 0.01;
  opt->paper_box_tol = 0;
  opt->paper_maxiter = 10000;
  opt->demand_slack = 1e-6;
  opt->demand_qp_above = -HUGE_VAL;
  opt->unbal_tol = 1e-9;
  aswu_lpDefaultOption(&opt->lp);
}

//------------------------------------------------------------------------------------------------
// Small helpers shared by the QP-type solvers.

// max and min of two finite numbers (fmax/fmin are library calls that also order NaNs).
static inline aswNum maxd(aswNum x, aswNum y) {
  return x > y ? x : y;
}

static inline aswNum mind(aswNum x, aswNum y) {
  return x < y ? x : y;
}

// The reductions below over the muscles keep four partial results: a single accumulator
// makes each entry wait for the previous addition's latency (4 cycles here), and the compiler
// may not reassociate floating-point sums by itself.

static aswNum normInf(const aswNum* v, int n) {
  aswNum m0 = 0, m1 = 0, m2 = 0, m3 = 0;
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    m0 = maxd(m0, fabs(v[i]));
    m1 = maxd(m1, fabs(v[i + 1]));
    m2 = maxd(m2, fabs(v[i + 2]));
    m3 = maxd(m3, fabs(v[i + 3]));
  }
  for (; i < n; i++)
    m0 = maxd(m0, fabs(v[i]));
  return maxd(maxd(m0, m1), maxd(m2, m3));
}

static aswNum dot(const aswNum* x, const aswNum* y, int n) {
  aswNum s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += x[i] * y[i];
    s1 += x[i + 1] * y[i + 1];
    s2 += x[i + 2] * y[i + 2];
    s3 += x[i + 3] * y[i + 3];
  }
  for (; i < n; i++)
    s0 += x[i] * y[i];
  return (s0 + s1) + (s2 + s3);
}

static aswNum absSum(const aswNum* v, int n) {
  aswNum s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += fabs(v[i]);
    s1 += fabs(v[i + 1]);
    s2 += fabs(v[i + 2]);
    s3 += fabs(v[i + 3]);
  }
  for (; i < n; i++)
    s0 += fabs(v[i]);
  return (s0 + s1) + (s2 + s3);
}

// max_j sum_i |W_ji|: the largest |(W a)_j| over 0 <= a <= 1.
static aswNum rowAbsMax(const aswNum* W, int n, int k) {
  aswNum m = 0;
  for (int j = 0; j < k; j++)
    m = maxd(m, absSum(W + j * n, n));
  return m;
}

// z = W^T y (z has n entries).
static void mulWT(aswNum* z, const aswNum* W, const aswNum* y, int n, int k) {
  for (int i = 0; i < n; i++)
    z[i] = W[i] * y[0];
  for (int j = 1; j < k; j++) {
    for (int i = 0; i < n; i++)
      z[i] += W[j * n + i] * y[j];
  }
}

// r = W a - b (r has k entries).
static void residualWab(aswNum* r, const aswNum* W, const aswNum* a, const aswNum* b, int n,
                        int k) {
  for (int j = 0; j < k; j++)
    r[j] = dot(W + j * n, a, n) - b[j];
}

static aswNum clip(aswNum x, aswNum lo, aswNum hi) {
  return x < lo ? lo : (x > hi ? hi : x);
}

// Cholesky factor L (lower, k x k, row-major) of H + mu I. Returns 0, or -1 when a pivot is not
// positive and finite.
static int cholShift(aswNum* L, const aswNum* H, aswNum mu, int k) {
  for (int i = 0; i < k; i++) {
    for (int j = 0; j <= i; j++) {
      aswNum s = H[i * k + j] + (i == j ? mu : 0.0);
      for (int l = 0; l < j; l++)
        s -= L[i * k + l] * L[j * k + l];
      if (i == j) {
        if (!(s > 0) || !isfinite(s)) return -1;
        L[i * k + i] = sqrt(s);
      } else {
        L[i * k + j] = s / L[j * k + j];
      }
    }
  }
  return 0;
}

// Solve L L^T x = x in place.
static void cholSolveInPlace(const aswNum* L, aswNum* x, int k) {
  for (int i = 0; i < k; i++) {
    aswNum s = x[i];
    for (int l = 0; l < i; l++)
      s -= L[i * k + l] * x[l];
    x[i] = s / L[i * k + i];
  }
  for (int i = k - 1; i >= 0; i--) {
    aswNum s = x[i];
    for (int l = i + 1; l < k; l++)
      s -= L[l * k + i] * x[l];
    x[i] = s / L[i * k + i];
  }
}

// Infeasibility certificate test (S5): with s = W^T y, y certifies that b is outside the
// zonotope {W a : 0 <= a <= c} when b.y - c sum max(0, s_i) exceeds the rounding margin
// infeas_tol * (|b|.|y| + c sum_i |W_i|.|y|). Writes y / |y|_inf to ray when it does.
static int certifies(aswNum* ray, const aswNum* y, const aswNum* s, const aswNum* W,
                     const aswNum* b, aswNum c, int n, int k, aswNum infeas_tol) {
  aswNum gap = dot(b, y, k), mag = 0;
  for (int i = 0; i < n; i++)
    gap -= c * maxd(0.0, s[i]);
  if (!(gap > 0)) return 0;  // the usual case, and always so when b is reachable
  for (int j = 0; j < k; j++)
    mag += fabs(b[j] * y[j]);
  for (int i = 0; i < n; i++) {
    aswNum wy = 0;
    for (int j = 0; j < k; j++)
      wy += fabs(W[j * n + i] * y[j]);
    mag += c * wy;
  }
  if (!(gap > infeas_tol * mag) || !(mag > 0)) return 0;
  aswNum ymax = normInf(y, k);
  for (int j = 0; j < k; j++)
    ray[j] = y[j] / ymax;
  return 1;
}

// Checks shared by the entry points. Returns ASW_OK or the API error.
// opt->input_finite (opt nullable) vouches for the finiteness of W and b.
static aswStatus checkProblem(const aswNum* W, const aswNum* b, aswNum c, int n, int k,
                              const aswQpOption* opt) {
  if (!W || !b) return ASW_ERR_INVALID;
  if (n < 1 || n > QP_MAXN || k < 1 || k > QP_MAXK) return ASW_ERR_RANGE;
  if (!(c > 0) || !isfinite(c)) return ASW_ERR_RANGE;
  if (opt && opt->input_finite) return ASW_OK;
  if (!aswu_allFinite(W, n * k) || !aswu_allFinite(b, k)) return ASW_ERR_INVALID;
  return ASW_OK;
}

static void fillInfo(aswQpInfo* info, aswSolveStatus status, int iters, aswNum res, aswNum scale,
                     const aswNum* a, aswNum c, int n, const aswNum* ray, int k) {
  if (!info) return;
  memset(info, 0, sizeof(*info));
  info->status = status;
  info->iterations = iters;
  info->residual = res;
  info->scale = scale;
  for (int i = 0; i < n; i++) {
    if (a[i] <= 0) {
      info->nlower++;
    } else if (a[i] >= c) {
      info->nupper++;
    } else {
      info->nfree++;
    }
  }
  if (ray) {
    for (int j = 0; j < k; j++)
      info->ray[j] = ray[j];
  }
}

// H = sum_i wt_i w_i w_i^T (k x k, both triangles). The muscles with wt_i = 0 are not skipped:
// a branch per muscle on the free set costs more than their multiplications.
static void weightedGram(aswNum* H, const aswNum* W, const aswNum* wt, int n, int k) {
  if (k == 3) {
    // The pipeline's case (two null-space rows and the knob torque), with the six sums in
    // registers: the general loop's bookkeeping costs more than its arithmetic at k = 3.
    const aswNum *w0 = W, *w1 = W + n, *w2 = W + 2 * n;
    aswNum h00 = 0, h10 = 0, h11 = 0, h20 = 0, h21 = 0, h22 = 0;
    for (int i = 0; i < n; i++) {
      const aswNum a = wt[i] * w0[i], b = wt[i] * w1[i], c = wt[i] * w2[i];
      h00 += a * w0[i];
      h10 += b * w0[i];
      h11 += b * w1[i];
      h20 += c * w0[i];
      h21 += c * w1[i];
      h22 += c * w2[i];
    }
    H[0] = h00, H[1] = h10, H[2] = h20;
    H[3] = h10, H[4] = h11, H[5] = h21;
    H[6] = h20, H[7] = h21, H[8] = h22;
    return;
  }
  memset(H, 0, sizeof(aswNum) * (size_t)(k * k));
  for (int i = 0; i < n; i++) {
    for (int j = 0; j < k; j++) {
      aswNum wj = wt[i] * W[j * n + i];
      for (int l = 0; l <= j; l++)
        H[j * k + l] += wj * W[l * n + i];
    }
  }
  for (int j = 0; j < k; j++) {
    for (int l = j + 1; l < k; l++)
      H[j * k + l] = H[l * k + j];
  }
}

// The Newton direction of (S4): solve (H + mu I) d = g, where H (k x k) is the generalized
// Hessian of the negated dual and mu = reg trace(H) / k a Levenberg term that keeps the system
// solvable when H is singular. Falls back to the gradient d = g when H vanishes, the
// factorization fails or d is not an ascent direction.
static void newtonDirection(aswNum* d, const aswNum* H, const aswNum* g, aswNum reg, int k) {
  aswNum tr = 0, L[QP_MAXK * QP_MAXK];
  for (int j = 0; j < k; j++)
    tr += H[j * k + j];
  memcpy(d, g, sizeof(aswNum) * (size_t)k);
  if (!(tr > 0) || !isfinite(tr)) return;
  const aswNum mu = reg * tr / k;
  if (k == 3) {
    // The loads' case, written out (the loops above cost ten times these flops at k = 3).
    const aswNum s00 = H[0] + mu;
    if (!(s00 > 0) || !isfinite(s00)) return;
    const aswNum l00 = sqrt(s00), i00 = 1 / l00, l10 = H[3] * i00, l20 = H[6] * i00;
    const aswNum s11 = H[4] + mu - l10 * l10;
    if (!(s11 > 0) || !isfinite(s11)) return;
    const aswNum l11 = sqrt(s11), i11 = 1 / l11, l21 = (H[7] - l20 * l10) * i11;
    const aswNum s22 = H[8] + mu - l20 * l20 - l21 * l21;
    if (!(s22 > 0) || !isfinite(s22)) return;
    const aswNum i22 = 1 / sqrt(s22);
    const aswNum y0 = g[0] * i00, y1 = (g[1] - l10 * y0) * i11,
                 y2 = (g[2] - l20 * y0 - l21 * y1) * i22;
    d[2] = y2 * i22;
    d[1] = (y1 - l21 * d[2]) * i11;
    d[0] = (y0 - l10 * d[1] - l20 * d[2]) * i00;
  } else {
    if (cholShift(L, H, mu, k) != 0) return;
    cholSolveInPlace(L, d, k);
  }
  if (!(dot(d, g, k) > 0) || !aswu_allFinite(d, k)) memcpy(d, g, sizeof(aswNum) * (size_t)k);
}

// Largest step length t allowed along d (S6): |t d|_inf <= 4 max(|y|_inf, nu0), where
// nu0 = c n / max_j sum_i |W_ji| is the size of a dual vector giving activations of order c.
// Along directions where the dual is nearly flat the exact maximizer can lie very far away;
// capping the step keeps the iterates where W^T y is computed without cancellation, and a
// growing |y| still lets the iterates travel far in a few steps when they must.
static aswNum stepCap(const aswNum* y, const aswNum* d, aswNum nu0, int k) {
  aswNum dn = normInf(d, k);
  if (!(dn > 0)) return HUGE_VAL;
  return 4 * maxd(normInf(y, k), nu0) / dn;
}

//------------------------------------------------------------------------------------------------
// Exact bounded QP by the dual semismooth Newton method (S1-S6).

// Conjugate of a^2/2 restricted to [0, c] (S2).
static aswNum psiQuad(aswNum z, aswNum c) {
  // With zc = clip(z, 0, c): 0 for z <= 0, z^2 / 2 inside, c z - c^2 / 2 above (no branch).
  const aswNum zc = clip(z, 0, c);
  return zc * (z - 0.5 * zc);
}

// Dual function q(y) = b.y - sum psi(z_i) for z = W^T y (S2).
static aswNum dualQuad(const aswNum* z, const aswNum* y, const aswNum* b, aswNum c, int n, int k) {
  aswNum q = dot(b, y, k);
  for (int i = 0; i < n; i++)
    q -= psiQuad(z[i], c);
  return q;
}

// Exact line search along d (S6): maximize phi(t) = q(y + t d) over t >= 0, where
// phi'(t) = b.d - sum_i s_i clip(z_i + t s_i, 0, c) is piecewise linear and nonincreasing,
// phi'(0) = rho0 > 0. The breakpoints are sorted and scanned. When phi' stays positive past
// the last breakpoint (a ray that S5 did not certify, so a gap within rounding), the last
// breakpoint is returned.
static aswNum lineSearchQuad(const aswNum* z, const aswNum* s, aswNum rho0, aswNum c, int n) {
  aswNum et[2 * QP_MAXN], ed[2 * QP_MAXN], slope = 0, s2 = 0;
  int ne = 0;
  for (int i = 0; i < n; i++) {
    aswNum si = s[i], zi = z[i], w = si * si;
    s2 += w;
    if (si > 0) {
      if (zi >= 0 && zi < c) slope -= w;
      if (zi < 0) et[ne] = -zi / si, ed[ne++] = -w;      // enters the free set at 0
      if (zi < c) et[ne] = (c - zi) / si, ed[ne++] = w;  // leaves it at c
    } else if (si < 0) {
      if (zi > 0 && zi <= c) slope -= w;
      if (zi > c) et[ne] = (c - zi) / si, ed[ne++] = -w;  // enters at c
      if (zi > 0) et[ne] = -zi / si, ed[ne++] = w;        // leaves at 0
    }
  }
  // Insertion sort of the events by t (at most 2n = 64 of them).
  for (int e = 1; e < ne; e++) {
    aswNum t = et[e], dd = ed[e];
    int f = e - 1;
    while (f >= 0 && et[f] > t) {
      et[f + 1] = et[f], ed[f + 1] = ed[f];
      f--;
    }
    et[f + 1] = t, ed[f + 1] = dd;
  }
  aswNum val = rho0, tprev = 0, zero = QP_SLOPE_ZERO * s2;
  for (int e = 0; e < ne; e++) {
    if (slope < -zero) {
      aswNum troot = tprev + val / (-slope);
      if (troot <= et[e]) return troot;
    }
    val += slope * (et[e] - tprev);
    tprev = et[e];
    slope += ed[e];
    if (val <= 0) return tprev;
  }
  if (slope < -zero) return tprev + val / (-slope);
  return tprev;
}

// Primal polish on the free set (docs/solvers.md, S6). Once the Newton iteration has run long
// on a degenerate problem (b on a face of the zonotope, the dual solutions far out), z = W^T y
// carries about |y| eps |W| of rounding and the residual of a = clip(z) can stall above the
// tolerance. The activations of the current free set F = {0 < z_i < c} are then computed
// directly, the others held at their bounds, with the multipliers that go with them: for
// r = W a - b, a_F -= W_F^T l and y -= l with (W_F W_F^T) l = r when F has at least k
// columns; else a_F -= e with (W_F^T W_F) e = W_F^T r (a_F is then fixed by W a = b) and
// y += W_F m with (W_F^T W_F) m = a_F - W_F^T y. Two passes, the second refining the first.
// (ap, yp) is accepted when it satisfies the optimality conditions: a_F within [0, c] (up to
// QP_POLISH_BOUND c of rounding, then clipped), the residual within tolr, W_F^T yp = a_F by
// construction, and every bound column on its side (w_i . yp >= c at the ceiling, <= 0 at
// zero, to QP_POLISH_SIGN c). Returns 1 then, with *res its residual |W ap - b|_inf. Also
// tried when no step moves the iterate.
static int qpPolish(aswNum* ap, aswNum* yp, aswNum* res, const aswNum* a, const aswNum* y,
                    const aswNum* act, const aswNum* W, const aswNum* b, aswNum c, int n, int k,
                    aswNum tolr) {
  int F[QP_MAXN], nf = 0;
  for (int i = 0; i < n; i++) {
    if (act[i] != 0) F[nf++] = i;
  }
  if (nf == 0) return 0;
  memcpy(ap, a, sizeof(aswNum) * (size_t)n);
  memcpy(yp, y, sizeof(aswNum) * (size_t)k);
  aswNum r[QP_MAXK], G[QP_MAXK * QP_MAXK], L[QP_MAXK * QP_MAXK], v[QP_MAXN];
  const int wide = nf >= k, m = wide ? k : nf;  // order of the Gram matrix, at most k
  for (int p = 0; p < m; p++) {
    for (int q = 0; q <= p; q++) {
      aswNum sum = 0;
      if (wide) {
        for (int f = 0; f < nf; f++) sum += W[p * n + F[f]] * W[q * n + F[f]];
      } else {
        for (int j = 0; j < k; j++) sum += W[j * n + F[p]] * W[j * n + F[q]];
      }
      G[p * m + q] = G[q * m + p] = sum;
    }
  }
  if (cholShift(L, G, 0, m) != 0) return 0;
  for (int pass = 0; pass < 2; pass++) {
    residualWab(r, W, ap, b, n, k);
    if (wide) {
      memcpy(v, r, sizeof(aswNum) * (size_t)k);
      cholSolveInPlace(L, v, k);
      for (int j = 0; j < k; j++) yp[j] -= v[j];
      for (int f = 0; f < nf; f++) {
        aswNum sum = 0;
        for (int j = 0; j < k; j++) sum += W[j * n + F[f]] * v[j];
        ap[F[f]] -= sum;
      }
    } else {
      for (int f = 0; f < nf; f++) {
        aswNum sum = 0;
        for (int j = 0; j < k; j++) sum += W[j * n + F[f]] * r[j];
        v[f] = sum;
      }
      cholSolveInPlace(L, v, nf);
      for (int f = 0; f < nf; f++) ap[F[f]] -= v[f];
    }
  }
  if (!wide) {  // the multipliers of the new a_F
    for (int f = 0; f < nf; f++) {
      aswNum sum = 0;
      for (int j = 0; j < k; j++) sum += W[j * n + F[f]] * yp[j];
      v[f] = ap[F[f]] - sum;
    }
    cholSolveInPlace(L, v, nf);
    for (int j = 0; j < k; j++) {
      for (int f = 0; f < nf; f++) yp[j] += W[j * n + F[f]] * v[f];
    }
  }
  const aswNum eb = QP_POLISH_BOUND * c, es = QP_POLISH_SIGN * c;
  for (int f = 0; f < nf; f++) {
    if (!(ap[F[f]] >= -eb && ap[F[f]] <= c + eb)) return 0;
    ap[F[f]] = clip(ap[F[f]], 0, c);  // rounding past a bound
  }
  residualWab(r, W, ap, b, n, k);
  *res = normInf(r, k);
  if (!(*res <= tolr)) return 0;
  for (int i = 0; i < n; i++) {
    if (act[i] != 0) continue;
    aswNum zi = 0;
    for (int j = 0; j < k; j++) zi += W[j * n + i] * yp[j];
    if (a[i] > 0 ? !(zi >= c - es) : !(zi <= es)) return 0;
  }
  return 1;
}

// qpPolish applied to (a, y) when it is accepted, with *res the new residual. Returns 1 then.
static int polishInPlace(aswNum* a, aswNum* y, aswNum* res, const aswNum* act, const aswNum* W,
                         const aswNum* b, aswNum c, int n, int k, aswNum tolr) {
  aswNum ap[QP_MAXN], yp[QP_MAXK], rp;
  if (!qpPolish(ap, yp, &rp, a, y, act, W, b, c, n, k, tolr)) return 0;
  memcpy(a, ap, sizeof(aswNum) * (size_t)n);
  memcpy(y, yp, sizeof(aswNum) * (size_t)k);
  *res = rp;
  return 1;
}

// The iteration (docs/solvers.md, S1-S6). Each pass: primal point a = clip(W^T y) and its
// residual; stop if it is within tol; test y as an infeasibility certificate; Newton direction
// on the free set; test the direction as a certificate; unit step or exact line search, capped.
// Every exit leaves a = clip(W^T y) for the returned y, so bounds and complementarity hold
// exactly whatever the status.
aswStatus aswu_qpSolve(aswNum* a, aswNum* nu, aswQpInfo* info, const aswNum* W, const aswNum* b,
                       aswNum c, int n, int k, const aswQpOption* opt) {
  aswStatus st = checkProblem(W, b, c, n, k, opt);
  if (st != ASW_OK) return st;
  if (!a || !nu) return ASW_ERR_INVALID;
  aswQpOption defopt;
  if (!opt) {
    aswu_qpDefaultOption(&defopt);
    opt = &defopt;
  }

  aswNum y[QP_MAXK], z[QP_MAXN], aa[QP_MAXN], act[QP_MAXN], r[QP_MAXK], g[QP_MAXK], d[QP_MAXK];
  aswNum s[QP_MAXN], H[QP_MAXK * QP_MAXK], ray[QP_MAXK], yt[QP_MAXK];
  for (int j = 0; j < k; j++)
    y[j] = isfinite(nu[j]) ? nu[j] : 0.0;
  const aswNum wabs = rowAbsMax(W, n, k), scale = maxd(normInf(b, k), c * wabs);
  const aswNum tolr = opt->tol * scale, nu0 = wabs > 0 ? c * n / wabs : 1.0;
  aswSolveStatus status = ASW_SOLVE_MAXITER;
  int it = 0, has_ray = 0, polished = 0;
  aswNum res = 0;

  for (;;) {
    // (S3) primal point of the current dual iterate and its residual.
    mulWT(z, W, y, n, k);
    for (int i = 0; i < n; i++) {
      aa[i] = clip(z[i], 0, c);
      act[i] = (aswNum)((z[i] > 0) & (z[i] < c));  // derivative of clip: the free set
    }
    residualWab(r, W, aa, b, n, k);
    res = normInf(r, k);
    if (res <= tolr) {
      status = ASW_SOLVE_OPTIMAL;
      break;
    }
    // (S6, polish) an iteration this long is on a degenerate problem: try the free set directly.
    if (it >= QP_POLISH_AFTER && polishInPlace(aa, y, &res, act, W, b, c, n, k, tolr)) {
      status = ASW_SOLVE_OPTIMAL, polished = 1;
      break;
    }
    if (it >= opt->maxiter) break;
    if (!opt->known_feasible && certifies(ray, y, z, W, b, c, n, k, opt->infeas_tol)) {
      status = ASW_SOLVE_INFEASIBLE, has_ray = 1;
      break;
    }
    // (S4) Newton direction on the free set 0 < z_i < c: H = W_A W_A^T, g = b - W a.
    for (int j = 0; j < k; j++)
      g[j] = -r[j];
    weightedGram(H, W, act, n, k);
    newtonDirection(d, H, g, opt->reg, k);
    const aswNum rho = dot(g, d, k);
    mulWT(s, W, d, n, k);
    // (S5) a direction along which the dual grows without bound proves infeasibility.
    if (!opt->known_feasible && certifies(ray, d, s, W, b, c, n, k, opt->infeas_tol)) {
      status = ASW_SOLVE_INFEASIBLE, has_ray = 1;
      break;
    }
    // (S6) unit step if it gives sufficient ascent, else the exact line search; then the cap.
    aswNum t = 1, zt[QP_MAXN];
    const aswNum tcap = stepCap(y, d, nu0, k);
    for (int i = 0; i < n; i++)
      zt[i] = z[i] + s[i];
    for (int j = 0; j < k; j++)
      yt[j] = y[j] + d[j];
    if (tcap < 1 ||
        !(dualQuad(zt, yt, b, c, n, k) >= dualQuad(z, y, b, c, n, k) + opt->armijo * rho)) {
      t = mind(lineSearchQuad(z, s, rho, c, n), tcap);
    }
    it++;
    int moved = 0;
    for (int j = 0; j < k; j++) {
      aswNum yn = y[j] + t * d[j];
      moved |= (yn != y[j]);
      yt[j] = yn;
    }
    if (!moved || !aswu_allFinite(yt, k)) {
      // No step changes the iterate: the residual is at the rounding floor of W^T y. The free
      // set's own solution may still be within the tolerance (S6, polish).
      if (polishInPlace(aa, y, &res, act, W, b, c, n, k, tolr)) {
        status = ASW_SOLVE_OPTIMAL, polished = 1;
        break;
      }
      status = ASW_SOLVE_STALLED;
      break;
    }
    memcpy(y, yt, sizeof(aswNum) * (size_t)k);
  }

  memcpy(a, aa, sizeof(aswNum) * (size_t)n);
  memcpy(nu, y, sizeof(aswNum) * (size_t)k);
  fillInfo(info, status, it, res, scale, aa, c, n, has_ray ? ray : NULL, k);
  if (info) info->polished = polished;
  return ASW_OK;
}

//------------------------------------------------------------------------------------------------
// Polynomial criterion sum a_i^p (S9).

typedef struct powCrit_ {
  aswNum p, c, zc, cp, e;  // exponent, ceiling, z at which a reaches c, c^p, 1 / (p - 1)
} powCrit;

// a(z), a'(z) and psi(z) of (S9) for one muscle.
static void powEval(const powCrit* pc, aswNum z, aswNum* a, aswNum* da, aswNum* psi) {
  if (z <= 0) {
    *a = 0, *da = 0, *psi = 0;
    return;
  }
  if (z >= pc->zc) {
    *a = pc->c, *da = 0, *psi = pc->c * z - pc->cp;
    return;
  }
  aswNum v;
  if (pc->p == 2) {
    v = 0.5 * z;
  } else if (pc->p == 3) {
    v = sqrt(z / 3);
  } else {
    v = pow(z / pc->p, pc->e);
  }
  v = mind(v, pc->c);  // rounding near z_c
  *a = v;
  *da = pc->e * v / z;
  *psi = z * v * (1 - 1 / pc->p);
}

// phi'(t) and phi''(t) along d for the polynomial dual (S9): b.d - sum s_i a(z_i + t s_i).
static void powSlope(const powCrit* pc, const aswNum* z, const aswNum* s, aswNum bd, aswNum t,
                     int n, aswNum* d1, aswNum* d2) {
  aswNum f = bd, h = 0;
  for (int i = 0; i < n; i++) {
    aswNum ai, dai, psi;
    powEval(pc, z[i] + t * s[i], &ai, &dai, &psi);
    f -= s[i] * ai;
    h -= s[i] * s[i] * dai;
  }
  *d1 = f, *d2 = h;
}

// Line search for the polynomial dual (S9): the unit step was rejected; find a root of the
// nonincreasing phi' in [0, t_sat] (t_sat: last breakpoint, beyond which phi' is constant) by
// Newton's method safeguarded with bisection, to |phi'| <= 1e-3 phi'(0).
static aswNum lineSearchPow(const powCrit* pc, const aswNum* z, const aswNum* s, aswNum bd,
                            aswNum rho0, int n) {
  aswNum hi = 0;
  for (int i = 0; i < n; i++) {
    if (s[i] == 0) continue;
    aswNum t0 = -z[i] / s[i], t1 = (pc->zc - z[i]) / s[i];
    hi = maxd(hi, maxd(t0, t1));
  }
  if (!(hi > 0)) return 1;
  aswNum f, h, lo = 0, t = mind(1.0, hi);
  powSlope(pc, z, s, bd, hi, n, &f, &h);
  if (f > 0) return hi;
  for (int iter = 0; iter < POW_LS_MAXITER; iter++) {
    powSlope(pc, z, s, bd, t, n, &f, &h);
    if (fabs(f) <= POW_LS_ACCURACY * rho0) break;
    if (f > 0) {
      lo = t;
    } else {
      hi = t;
    }
    aswNum tn = (h < 0) ? t - f / h : 0.5 * (lo + hi);
    if (!(tn > lo && tn < hi)) tn = 0.5 * (lo + hi);
    t = tn;
  }
  return t;
}

// The same iteration as aswu_qpSolve with the map a(z) of (S9) in place of clip, the exact
// derivative a'(z) as Newton weights, and a root-finding line search instead of the breakpoint
// scan (phi' is no longer piecewise linear).
aswStatus aswu_qpSolvePow(aswNum* a, aswNum* nu, aswQpInfo* info, const aswNum* W, const aswNum* b,
                          aswNum c, aswNum p, int n, int k, const aswQpOption* opt) {
  aswStatus st = checkProblem(W, b, c, n, k, opt);
  if (st != ASW_OK) return st;
  if (!a || !nu) return ASW_ERR_INVALID;
  if (!(p > 1) || !isfinite(p)) return ASW_ERR_RANGE;
  aswQpOption defopt;
  if (!opt) {
    aswu_qpDefaultOption(&defopt);
    opt = &defopt;
  }
  powCrit pc = {p, c, p * pow(c, p - 1), pow(c, p), 1 / (p - 1)};

  aswNum y[QP_MAXK], z[QP_MAXN], aa[QP_MAXN], da[QP_MAXN], r[QP_MAXK], g[QP_MAXK], d[QP_MAXK];
  aswNum s[QP_MAXN], H[QP_MAXK * QP_MAXK], ray[QP_MAXK];
  for (int j = 0; j < k; j++)
    y[j] = isfinite(nu[j]) ? nu[j] : 0.0;
  const aswNum wabs = rowAbsMax(W, n, k), scale = maxd(normInf(b, k), c * wabs);
  const aswNum tolr = opt->tol * scale, nu0 = wabs > 0 ? c * n / wabs : 1.0;
  aswSolveStatus status = ASW_SOLVE_MAXITER;
  int it = 0, has_ray = 0;
  aswNum res = 0;

  for (;;) {
    // Primal point, its derivative and the dual value q(y) = b.y - sum psi_p(z_i).
    mulWT(z, W, y, n, k);
    aswNum q0 = dot(b, y, k);
    for (int i = 0; i < n; i++) {
      aswNum psi;
      powEval(&pc, z[i], &aa[i], &da[i], &psi);
      q0 -= psi;
    }
    residualWab(r, W, aa, b, n, k);
    res = normInf(r, k);
    if (res <= tolr) {
      status = ASW_SOLVE_OPTIMAL;
      break;
    }
    if (it >= opt->maxiter) break;
    if (!opt->known_feasible && certifies(ray, y, z, W, b, c, n, k, opt->infeas_tol)) {
      status = ASW_SOLVE_INFEASIBLE, has_ray = 1;
      break;
    }
    // Newton direction with H = sum a'(z_i) w_i w_i^T (the exact derivative).
    for (int j = 0; j < k; j++)
      g[j] = -r[j];
    weightedGram(H, W, da, n, k);
    newtonDirection(d, H, g, opt->reg, k);
    const aswNum rho = dot(g, d, k);
    mulWT(s, W, d, n, k);
    if (!opt->known_feasible && certifies(ray, d, s, W, b, c, n, k, opt->infeas_tol)) {
      status = ASW_SOLVE_INFEASIBLE, has_ray = 1;
      break;
    }
    // Unit step with the Armijo test, else the safeguarded line search.
    aswNum t = 1, q1 = dot(b, y, k) + dot(b, d, k);
    for (int i = 0; i < n; i++) {
      aswNum ai, dai, psi;
      powEval(&pc, z[i] + s[i], &ai, &dai, &psi);
      q1 -= psi;
    }
    const aswNum tcap = stepCap(y, d, nu0, k);
    if (tcap < 1 || !(q1 >= q0 + opt->armijo * rho)) {
      t = mind(lineSearchPow(&pc, z, s, dot(b, d, k), rho, n), tcap);
    }
    it++;
    aswNum yt[QP_MAXK];
    int moved = 0;
    for (int j = 0; j < k; j++) {
      yt[j] = y[j] + t * d[j];
      moved |= (yt[j] != y[j]);
    }
    if (!moved || !aswu_allFinite(yt, k)) {
      status = ASW_SOLVE_STALLED;
      break;
    }
    memcpy(y, yt, sizeof(aswNum) * (size_t)k);
  }

  memcpy(a, aa, sizeof(aswNum) * (size_t)n);
  memcpy(nu, y, sizeof(aswNum) * (size_t)k);
  fillInfo(info, status, it, res, scale, aa, c, n, has_ray ? ray : NULL, k);
  return ASW_OK;
}

//------------------------------------------------------------------------------------------------
// The paper's iterative scheme (S12).

aswStatus aswu_qpSolvePaper(aswNum* a, aswQpInfo* info, const aswNum* W, const aswNum* b,
                            const aswNum* a0, aswNum c, int n, int k, const aswQpOption* opt) {
  aswStatus st = checkProblem(W, b, c, n, k, opt);
  if (st != ASW_OK) return st;
  if (!a) return ASW_ERR_INVALID;
  if (a0 && !aswu_allFinite(a0, n)) return ASW_ERR_INVALID;
  aswQpOption defopt;
  if (!opt) {
    aswu_qpDefaultOption(&defopt);
    opt = &defopt;
  }
  // W W^T (k x k) and its Cholesky factor, with the Levenberg term for rank-deficient W.
  aswNum H[QP_MAXK * QP_MAXK], L[QP_MAXK * QP_MAXK], aa[QP_MAXN], r[QP_MAXK], z[QP_MAXN];
  aswNum tr = 0;
  for (int j = 0; j < k; j++) {
    for (int l = 0; l < k; l++)
      H[j * k + l] = dot(W + j * n, W + l * n, n);
    tr += H[j * k + j];
  }
  const aswNum scale = maxd(normInf(b, k), c * rowAbsMax(W, n, k));
  if (!(tr > 0) || cholShift(L, H, opt->reg * tr / k, k) != 0) {
    // W = 0: a = 0 is the only candidate.
    memset(aa, 0, sizeof(aswNum) * (size_t)n);
    aswNum res = normInf(b, k);
    memcpy(a, aa, sizeof(aswNum) * (size_t)n);
    fillInfo(info, res <= opt->tol * scale ? ASW_SOLVE_OPTIMAL : ASW_SOLVE_MAXITER, 0, res, scale,
             aa, c, n, NULL, k);
    return ASW_OK;
  }
  if (a0) {
    memcpy(aa, a0, sizeof(aswNum) * (size_t)n);
  } else {
    // Minimum-norm solution of W a = b, the first solution of Eq. 17.
    memcpy(r, b, sizeof(aswNum) * (size_t)k);
    cholSolveInPlace(L, r, k);
    mulWT(aa, W, r, n, k);
  }
  const aswNum eps = opt->paper_eps, bt = opt->paper_box_tol, tolr = opt->tol * scale;
  aswSolveStatus status = ASW_SOLVE_MAXITER;
  aswNum res = 0;
  int it = 0;
  for (;; it++) {
    residualWab(r, W, aa, b, n, k);
    res = normInf(r, k);
    int inside = 1;
    for (int i = 0; i < n; i++)
      inside &= (aa[i] >= -bt && aa[i] <= c + bt);
    if (inside && res <= tolr) {
      status = ASW_SOLVE_OPTIMAL;
      break;
    }
    if (it >= opt->paper_maxiter) break;
    // Eq. 18: shift the out-of-range activations by eps toward the range.
    for (int i = 0; i < n; i++) {
      if (aa[i] > c) {
        aa[i] -= eps;
      } else if (aa[i] < 0) {
        aa[i] += eps;
      }
    }
    // Eqs. 19-22: r = W a - b; a <- a - W^T (W W^T)^-1 r.
    residualWab(r, W, aa, b, n, k);
    cholSolveInPlace(L, r, k);
    mulWT(z, W, r, n, k);
    for (int i = 0; i < n; i++)
      aa[i] -= z[i];
  }
  memcpy(a, aa, sizeof(aswNum) * (size_t)n);
  fillInfo(info, status, it, res, scale, aa, c, n, NULL, k);
  return ASW_OK;
}

//------------------------------------------------------------------------------------------------
// Bounded-variable primal simplex (S7).

// State of a column: basic, or nonbasic at its lower or upper bound.
enum { LP_BASIC = 0, LP_AT_LO = 1, LP_AT_UP = 2 };

// Everything the simplex needs, on the caller's stack (about 4 kB). Columns 0..n-1 are the
// structural ones, n..n+m-1 the artificial ones of phase 1.
typedef struct lpWork_ {
  int m, n, nv;         // rows, structural columns, all columns (structural + artificial)
  const aswNum* A;      // m x n, row-major (borrowed)
  const aswNum* b;      // m
  aswNum sgn[LP_MAXM];  // artificial column i is sgn[i] e_i
  aswNum lo[LP_MAXV], up[LP_MAXV], cost[LP_MAXV], x[LP_MAXV];
  signed char stat[LP_MAXV];       // LP_BASIC, LP_AT_LO or LP_AT_UP
  aswNum dir[LP_MAXV];             // pricing sign: +1 at upper, -1 at lower, 0 basic or fixed
  int head[LP_MAXM];               // basic column of each row
  aswNum LU[LP_MAXM * LP_MAXM];    // P B = L U of the basis matrix (unit L below the diagonal)
  aswNum invd[LP_MAXM];            // 1 / U_ii (the solves multiply)
  int perm[LP_MAXM];               // row i of P B is row perm[i] of B
  aswNum y[LP_MAXM];               // duals of the current basis: B^T y = cost_B
  aswNum tol_p, tol_d, pivot_tol;  // absolute tolerances (scaled once in aswu_lpSolve)
  int bland_after;
} lpWork;

// Entry (i, j) of [A | diag(sgn)].
static aswNum lpCol(const lpWork* w, int j, int i) {
  if (j < w->n) return w->A[i * w->n + j];
  return (j - w->n == i) ? w->sgn[i] : 0.0;
}

// Set column j's state and its pricing sign (lo and up already final).
static void lpSetStat(lpWork* w, int j, int st) {
  w->stat[j] = (signed char)st;
  w->dir[j] = (w->up[j] > w->lo[j]) ? (aswNum)((st == LP_AT_UP) - (st == LP_AT_LO)) : 0.0;
}

// LU factorization with partial pivoting of the basis matrix B (B[i][r] = column head[r]).
static int lpFactor(lpWork* w) {
  const int m = w->m;
  aswNum* M = w->LU;
  aswNum amax = 0;
  for (int i = 0; i < m; i++) {
    w->perm[i] = i;
    for (int r = 0; r < m; r++) {
      M[i * m + r] = lpCol(w, w->head[r], i);
      amax = maxd(amax, fabs(M[i * m + r]));
    }
  }
  for (int kk = 0; kk < m; kk++) {
    int p = kk;
    aswNum best = fabs(M[kk * m + kk]);
    for (int i = kk + 1; i < m; i++) {
      if (fabs(M[i * m + kk]) > best) best = fabs(M[i * m + kk]), p = i;
    }
    if (!(best > LP_SINGULAR * amax)) return -1;
    if (p != kk) {
      for (int c = 0; c < m; c++) {
        aswNum tmp = M[kk * m + c];
        M[kk * m + c] = M[p * m + c], M[p * m + c] = tmp;
      }
      int tp = w->perm[kk];
      w->perm[kk] = w->perm[p], w->perm[p] = tp;
    }
    const aswNum ip = 1 / M[kk * m + kk];
    w->invd[kk] = ip;
    for (int i = kk + 1; i < m; i++) {
      aswNum f = M[i * m + kk] * ip;
      M[i * m + kk] = f;
      for (int c = kk + 1; c < m; c++)
        M[i * m + c] -= f * M[kk * m + c];
    }
  }
  return 0;
}

// Solve B x = v in place (P B = L U).
static void lpSolveB(const lpWork* w, aswNum* v) {
  const int m = w->m;
  const aswNum* M = w->LU;
  aswNum t[LP_MAXM] = {0};
  for (int i = 0; i < m; i++)
    t[i] = v[w->perm[i]];
  for (int i = 0; i < m; i++) {
    for (int l = 0; l < i; l++)
      t[i] -= M[i * m + l] * t[l];
  }
  for (int i = m - 1; i >= 0; i--) {
    for (int l = i + 1; l < m; l++)
      t[i] -= M[i * m + l] * t[l];
    t[i] *= w->invd[i];
  }
  memcpy(v, t, sizeof(aswNum) * (size_t)m);
}

// Solve B^T x = v in place (B^T = U^T L^T P).
static void lpSolveBT(const lpWork* w, aswNum* v) {
  const int m = w->m;
  const aswNum* M = w->LU;
  aswNum t[LP_MAXM];
  memcpy(t, v, sizeof(aswNum) * (size_t)m);
  for (int i = 0; i < m; i++) {
    for (int l = 0; l < i; l++)
      t[i] -= M[l * m + i] * t[l];
    t[i] *= w->invd[i];
  }
  for (int i = m - 1; i >= 0; i--) {
    for (int l = i + 1; l < m; l++)
      t[i] -= M[l * m + i] * t[l];
  }
  for (int i = 0; i < m; i++)
    v[w->perm[i]] = t[i];
}

// Values of the basic variables: B x_B = b - N x_N.
static void lpPrimal(lpWork* w) {
  aswNum v[LP_MAXM], xn[LP_MAXV];
  const int m = w->m, n = w->n;
  // Row by row over the nonbasic values (0 for the basic columns): contiguous loops.
  for (int j = 0; j < n; j++) {
    const aswNum xs[2] = {w->x[j], 0.0};
    xn[j] = xs[w->stat[j] == LP_BASIC];
  }
  for (int i = 0; i < m; i++) {
    aswNum s = w->b[i];
    for (int j = 0; j < n; j++)
      s -= w->A[i * n + j] * xn[j];
    v[i] = s;
  }
  for (int i = 0; i < m; i++) {
    const int j = n + i;  // artificial column i: sgn[i] e_i
    if (w->stat[j] != LP_BASIC && w->x[j] != 0) v[i] -= w->sgn[i] * w->x[j];
  }
  lpSolveB(w, v);
  for (int r = 0; r < w->m; r++)
    w->x[w->head[r]] = v[r];
}

// d_j = cost_j - y^T (column j).
static aswNum lpReducedCost(const lpWork* w, int j) {
  aswNum dj = w->cost[j];
  if (j >= w->n) return dj - w->y[j - w->n] * w->sgn[j - w->n];
  for (int i = 0; i < w->m; i++)
    dj -= w->y[i] * w->A[i * w->n + j];
  return dj;
}

// All reduced costs (those of the basic and the fixed columns are not used: dir is 0 there);
// the structural ones row by row.
static void lpReducedCosts(const lpWork* w, aswNum* d) {
  const int m = w->m, n = w->n;
  for (int j = 0; j < n; j++)
    d[j] = w->cost[j];
  for (int i = 0; i < m; i++) {
    const aswNum yi = w->y[i];
    for (int j = 0; j < n; j++)
      d[j] -= yi * w->A[i * n + j];
  }
  for (int i = 0; i < m; i++)
    d[n + i] = w->cost[n + i] - w->y[i] * w->sgn[i];
}

// Step at which basic row i reaches a bound when the entering column moves by +1 and the basic
// variable changes by -ai per unit (ai = sigma alpha_i); +inf when it does not limit the step.
// Clamped at 0 (a basic variable outside its bound by rounding gives a degenerate step).
static aswNum lpRowRatio(const lpWork* w, int i, aswNum ai, aswNum ptol) {
  if (fabs(ai) <= ptol) return HUGE_VAL;
  int j = w->head[i];
  if (ai > 0) return maxd((w->x[j] - w->lo[j]) / ai, 0.0);
  if (!isfinite(w->up[j])) return HUGE_VAL;
  return maxd((w->up[j] - w->x[j]) / (-ai), 0.0);
}

// Ratio test (S7). Returns the leaving row, -1 for a bound flip of the entering column, or -2
// when nothing limits the step (a ray). Writes the step length to *theta.
static int lpRatio(const lpWork* w, int q, aswNum sigma, const aswNum* alpha, int bland,
                   aswNum* theta) {
  const aswNum flip = w->up[q] - w->lo[q];  // +INFINITY when up is infinite
  aswNum amax = normInf(alpha, w->m), ptol = w->pivot_tol * amax;
  if (bland) {
    // Textbook minimum ratio, ties to the smallest column index (Bland).
    int r = -1;
    aswNum th = flip;
    for (int i = 0; i < w->m; i++) {
      aswNum lim = lpRowRatio(w, i, sigma * alpha[i], ptol);
      if (lim < th || (lim == th && r >= 0 && w->head[i] < w->head[r])) th = lim, r = i;
    }
    *theta = th;
    if (r < 0 && !isfinite(th)) return -2;
    return r;
  }
  // Pass 1: the exact minimum ratio. Pass 2: among the rows whose ratio ties with it (to a
  // relative 1e-12), the largest pivot, for stability (a Harris-type choice without Harris's
  // relaxed bounds, so the basic variables stay within their bounds up to rounding).
  aswNum tmin = flip;
  for (int i = 0; i < w->m; i++) {
    aswNum lim = lpRowRatio(w, i, sigma * alpha[i], ptol);
    tmin = mind(tmin, lim);
  }
  if (!isfinite(tmin)) return -2;
  const aswNum tie = tmin + LP_RATIO_TIE * maxd(1.0, tmin);
  if (flip <= tmin) {
    *theta = flip;
    return -1;
  }
  int r = -1;
  aswNum best = 0;
  for (int i = 0; i < w->m; i++) {
    aswNum ai = sigma * alpha[i];
    if (lpRowRatio(w, i, ai, ptol) <= tie && fabs(ai) > best) best = fabs(ai), r = i;
  }
  *theta = tmin;
  return r;
}

// Simplex iterations on the current phase's costs until optimal, unbounded or out of
// iterations. *iters counts pivots and bound flips. A bound flip leaves the basis, the duals and
// the reduced costs unchanged: then only x_B is updated, by -sigma theta alpha. Phase 1 stops as
// soon as every artificial variable is within tol_p of zero.
// factored: the factorization and x_B are already those of the current basis.
static aswSolveStatus lpIterate(lpWork* w, int* iters, int maxiter, int phase1, int factored) {
  int degen = 0, bland = 0, changed = 1;
  aswNum alpha[LP_MAXM], d[LP_MAXV];
  for (;;) {
    if (changed) {
      if (!factored) {
        if (lpFactor(w) != 0) return ASW_SOLVE_STALLED;
        lpPrimal(w);
      }
      factored = 0;
      for (int r = 0; r < w->m; r++)
        w->y[r] = w->cost[w->head[r]];
      lpSolveBT(w, w->y);
      lpReducedCosts(w, d);
    }
    if (phase1) {
      aswNum art = 0;
      for (int i = 0; i < w->m; i++)
        art = maxd(art, fabs(w->x[w->n + i]));
      if (art <= w->tol_p) break;
    }
    // Pricing: Dantzig's largest |d_j|, or Bland's first eligible column. A column at its
    // lower bound is eligible when d_j < -tol_d, one at its upper bound when d_j > tol_d: both
    // are v_j = dir_j d_j > tol_d (dir_j = 0 for the basic and the fixed columns), a test
    // without a data-dependent branch per column.
    int q = -1;
    aswNum best = w->tol_d;
    for (int j = 0; j < w->nv; j++) {
      const aswNum v = w->dir[j] * d[j];
      if (v > best) {
        q = j;
        if (bland) break;
        best = v;
      }
    }
    if (q < 0) break;
    if (*iters >= maxiter) return ASW_SOLVE_MAXITER;
    const aswNum sigma = (w->stat[q] == LP_AT_LO) ? 1.0 : -1.0;
    for (int i = 0; i < w->m; i++)
      alpha[i] = lpCol(w, q, i);
    lpSolveB(w, alpha);
    aswNum theta;
    int r = lpRatio(w, q, sigma, alpha, bland, &theta);
    if (r == -2) return phase1 ? ASW_SOLVE_STALLED : ASW_SOLVE_UNBOUNDED;
    (*iters)++;
    if (r == -1) {
      for (int i = 0; i < w->m; i++)
        w->x[w->head[i]] -= sigma * theta * alpha[i];
      lpSetStat(w, q, (sigma > 0) ? LP_AT_UP : LP_AT_LO);
      w->x[q] = (sigma > 0) ? w->up[q] : w->lo[q];
      changed = 0;
    } else {
      int jl = w->head[r];
      int to_lo = sigma * alpha[r] > 0;
      w->x[jl] = to_lo ? w->lo[jl] : w->up[jl];
      if (phase1 && jl >= w->n) w->up[jl] = w->lo[jl] = w->x[jl] = 0;  // never re-enters
      lpSetStat(w, jl, to_lo ? LP_AT_LO : LP_AT_UP);
      w->head[r] = q;
      lpSetStat(w, q, LP_BASIC);
      changed = 1;
    }
    // Anti-cycling: Bland's rule after a run of degenerate steps, until a step makes progress.
    if (theta * normInf(alpha, w->m) <= w->tol_p) {
      if (++degen >= w->bland_after) bland = 1;
    } else {
      degen = 0, bland = 0;
    }
  }
  // Optimal for this phase: recompute x_B from the factorization (no drift from the updates).
  if (!changed) lpPrimal(w);
  return ASW_SOLVE_OPTIMAL;
}

// After phase 1: pivot basic artificials out where a structural column gives a pivot of at
// least LP_DRIVE_PIVOT; the others (redundant rows) stay basic, fixed at zero.
static int lpDriveOut(lpWork* w) {
  for (int r = 0; r < w->m; r++) {
    if (w->head[r] < w->n) continue;
    aswNum rho[LP_MAXM] = {0};
    rho[r] = 1;
    lpSolveBT(w, rho);
    int best = -1;
    aswNum bv = LP_DRIVE_PIVOT;
    for (int j = 0; j < w->n; j++) {
      if (w->stat[j] == LP_BASIC) continue;
      aswNum v = 0;
      for (int i = 0; i < w->m; i++)
        v += rho[i] * lpCol(w, j, i);
      if (fabs(v) > bv) bv = fabs(v), best = j;
    }
    if (best < 0) continue;
    int ja = w->head[r];
    lpSetStat(w, ja, LP_AT_LO);
    w->x[ja] = 0;
    w->head[r] = best;
    lpSetStat(w, best, LP_BASIC);
    if (lpFactor(w) != 0) return -1;
  }
  return 0;
}

static aswStatus lpCheck(const aswNum* cost, const aswNum* A, const aswNum* b, const aswNum* l,
                         const aswNum* u, int m, int n) {
  if (!cost || !A || !b || !l || !u) return ASW_ERR_INVALID;
  if (m < 1 || m > LP_MAXM || n < 1 || n > ASW_LP_MAXN) return ASW_ERR_RANGE;
  if (!aswu_allFinite(cost, n) || !aswu_allFinite(A, m * n) || !aswu_allFinite(b, m) ||
      !aswu_allFinite(l, n)) {
    return ASW_ERR_INVALID;
  }
  for (int j = 0; j < n; j++) {
    if (isnan(u[j]) || u[j] == -HUGE_VAL || u[j] < l[j]) return ASW_ERR_INVALID;
  }
  return ASW_OK;
}

aswStatus aswu_lpSolve(aswNum* x, aswNum* y, aswNum* d, aswLpInfo* info, const aswNum* cost,
                       const aswNum* A, const aswNum* b, const aswNum* l, const aswNum* u, int m,
                       int n, const aswLpOption* opt) {
  return aswu_lpSolveWarm(x, y, d, info, NULL, cost, A, b, l, u, m, n, opt);
}

// Start phase 2 from a stored basis. 1 when the basis is usable here: same sizes, every head
// structural, the basis matrix regular, and the basic values within their bounds (to tol_p);
// 0 leaves w to be set up for a cold start.
static int lpWarmStart(lpWork* w, const aswLpBasis* bs, const aswNum* cost) {
  const int m = w->m, n = w->n;
  if (!bs || !bs->valid || bs->m != m || bs->n != n) return 0;
  int nbasic = 0, badup = 0;
  for (int j = 0; j < n; j++) {
    // Basic and lower-bound columns start at lo, upper-bound ones at up (which must be finite).
    const int st = bs->stat[j], atup = st == LP_AT_UP;
    const aswNum bnd[2] = {w->lo[j], w->up[j]};
    w->cost[j] = cost[j];
    lpSetStat(w, j, st);
    nbasic += st == LP_BASIC;
    badup |= atup & !(w->up[j] < HUGE_VAL);
    w->x[j] = bnd[atup];
  }
  if (nbasic != m || badup) return 0;
  for (int i = 0; i < m; i++) {
    int j = n + i;
    w->sgn[i] = 1, w->lo[j] = w->up[j] = w->x[j] = 0, w->cost[j] = 0;
    lpSetStat(w, j, LP_AT_LO);  // fixed: pricing sign 0
    int h = bs->head[i];
    if (h < 0 || h >= n || bs->stat[h] != LP_BASIC) return 0;
    w->head[i] = h;
  }
  if (lpFactor(w) != 0) return 0;
  lpPrimal(w);
  for (int r = 0; r < m; r++) {
    int j = w->head[r];
    if (!(w->x[j] >= w->lo[j] - w->tol_p && w->x[j] <= w->up[j] + w->tol_p)) return 0;
  }
  return 1;
}

// Tolerance scales (docs/solvers.md, "Tolerances"): *scale_p for the primal tolerance
// (max(1, |b|_inf, |A|_inf |x|_inf over the bounds)), *scale_d for the dual one.
static void lpScales(const aswNum* cost, const aswNum* A, const aswNum* b, const aswNum* l,
                     const aswNum* u, int m, int n, aswNum* scale_p, aswNum* scale_d) {
  aswNum amax = normInf(A, m * n), xmax = 1;
  for (int j = 0; j < n; j++) {
    xmax = maxd(xmax, fabs(l[j]));
    if (isfinite(u[j])) xmax = maxd(xmax, fabs(u[j]));
  }
  *scale_p = maxd(1.0, maxd(normInf(b, m), amax * xmax));
  *scale_d = maxd(1.0, normInf(cost, n));
}

// *info (nullable) of a solve ending at x; the infeasibility only when full.
static void lpInfo(aswLpInfo* info, aswSolveStatus status, int iters, int iters1, int warm,
                   const aswNum* cost, const aswNum* A, const aswNum* b, const aswNum* x, int m,
                   int n, int full) {
  if (!info) return;
  memset(info, 0, sizeof(*info));
  info->status = status;
  info->iterations = iters;
  info->iterations_phase1 = iters1;
  info->warm = warm;
  info->objective = dot(cost, x, n);
  for (int i = 0; full && i < m; i++) {
    info->infeasibility = maxd(info->infeasibility, fabs(dot(A + i * n, x, n) - b[i]));
  }
}

// Warm start in the common case, written out for m <= 3 rows: the stored basis is still
// optimal for the new A and b (so it was on 97 % of the frames of the default turn). The
// basic values come from the explicit inverse of the m x m basis matrix (adjugate over
// determinant), the duals from its transpose; the basis must be well conditioned
// (|det| >= 1e-8 times the product of its column norms), its values within their bounds and
// every reduced cost of the right sign, each to the tolerances of lpIterate. Anything else
// returns 0 and the caller runs the general simplex, which decides all cases itself. x and y
// (3 entries) are scratch either way; they hold the solution and its duals when it returns 1.
// About a tenth of the work of lpWarmStart + lpIterate, whose generic loops cost more than
// these products for so few rows.
static int lpWarmOptimal(aswNum* x, aswNum* y, const aswLpBasis* bs, const aswNum* cost,
                         const aswNum* A, const aswNum* b, const aswNum* l, const aswNum* u, int m,
                         int n, aswNum tol_p, aswNum tol_d) {
  if (!bs || !bs->valid || bs->m != m || bs->n != n || m > 3) return 0;
  const int* head = bs->head;
  for (int r = 0; r < m; r++) {
    if (head[r] < 0 || head[r] >= n || bs->stat[head[r]] != LP_BASIC) return 0;
  }
  // Rows 1 and 2 read row 0 again, with a zero factor, when m < 3: one pass over the columns.
  const aswNum* A0 = A;
  const aswNum* A1 = m > 1 ? A + n : A;
  const aswNum* A2 = m > 2 ? A + 2 * n : A;
  // Nonbasic values at their bounds (basic ones 0), and r = b - A x over them.
  int nbasic = 0;
  aswNum r0 = 0, r1 = 0, r2 = 0;
  for (int j = 0; j < n; j++) {
    const int st = bs->stat[j];
    if ((st != LP_BASIC && st != LP_AT_LO && st != LP_AT_UP) ||
        (st == LP_AT_UP && !(u[j] < HUGE_VAL)))
      return 0;
    nbasic += st == LP_BASIC;
    const aswNum xj = st == LP_AT_UP ? u[j] : (st == LP_AT_LO ? l[j] : 0.0);
    x[j] = xj;
    r0 += A0[j] * xj, r1 += A1[j] * xj, r2 += A2[j] * xj;
  }
  if (nbasic != m) return 0;
  aswNum r[3] = {b[0] - r0, m > 1 ? b[1] - r1 : 0, m > 2 ? b[2] - r2 : 0}, B[9], Bi[9], cb[3];
  for (int i = 0; i < m; i++) {
    for (int c = 0; c < m; c++)
      B[i * 3 + c] = A[i * n + head[c]];
  }
  for (int c = 0; c < m; c++)
    cb[c] = cost[head[c]];
  // Bi = B^-1 (row-major, 3 x 3 storage).
  aswNum det, cn = 1;
  for (int c = 0; c < m; c++) {
    aswNum s2 = 0;
    for (int i = 0; i < m; i++)
      s2 += B[i * 3 + c] * B[i * 3 + c];
    cn *= sqrt(s2);
  }
  if (m == 1) {
    det = B[0];
    Bi[0] = 1 / det;
  } else if (m == 2) {
    det = B[0] * B[4] - B[1] * B[3];
    const aswNum id = 1 / det;
    Bi[0] = B[4] * id, Bi[1] = -B[1] * id, Bi[3] = -B[3] * id, Bi[4] = B[0] * id;
  } else {
    const aswNum c00 = B[4] * B[8] - B[5] * B[7], c01 = B[5] * B[6] - B[3] * B[8],
                 c02 = B[3] * B[7] - B[4] * B[6];
    det = B[0] * c00 + B[1] * c01 + B[2] * c02;
    const aswNum id = 1 / det;
    Bi[0] = c00 * id, Bi[3] = c01 * id, Bi[6] = c02 * id;
    Bi[1] = (B[2] * B[7] - B[1] * B[8]) * id, Bi[4] = (B[0] * B[8] - B[2] * B[6]) * id;
    Bi[7] = (B[1] * B[6] - B[0] * B[7]) * id;
    Bi[2] = (B[1] * B[5] - B[2] * B[4]) * id, Bi[5] = (B[2] * B[3] - B[0] * B[5]) * id;
    Bi[8] = (B[0] * B[4] - B[1] * B[3]) * id;
  }
  if (!(fabs(det) >= 1e-8 * cn)) return 0;  // also NaN
  y[0] = y[1] = y[2] = 0;
  for (int c = 0; c < m; c++) {
    aswNum xb = 0, yc = 0;
    for (int i = 0; i < m; i++)
      xb += Bi[c * 3 + i] * r[i], yc += Bi[i * 3 + c] * cb[i];
    const int j = head[c];
    if (!(xb >= l[j] - tol_p && xb <= u[j] + tol_p)) return 0;
    x[j] = xb;
    y[c] = yc;
  }
  // Reduced costs d = cost - A^T y: at a lower bound d >= -tol_d, at an upper one d <= tol_d
  // (fixed columns may have either sign).
  for (int j = 0; j < n; j++) {
    const int st = bs->stat[j];
    if (st == LP_BASIC || !(u[j] > l[j])) continue;
    const aswNum d = cost[j] - (y[0] * A0[j] + y[1] * A1[j] + y[2] * A2[j]);
    if (st == LP_AT_LO ? d < -tol_d : d > tol_d) return 0;
  }
  return 1;
}

// The solve behind aswu_lpSolveWarm, for arguments already checked (lpCheck, x non-NULL, opt
// non-NULL) and the tolerance scales of lpScales. info->infeasibility is computed only when
// full is set.
static void lpSolveCore(aswNum* x, aswNum* y, aswNum* d, aswLpInfo* info, aswLpBasis* basis,
                        const aswNum* cost, const aswNum* A, const aswNum* b, const aswNum* l,
                        const aswNum* u, int m, int n, const aswLpOption* opt, aswNum scale_p,
                        aswNum scale_d, int full) {
  aswNum yw[3];
  if (lpWarmOptimal(x, yw, basis, cost, A, b, l, u, m, n, opt->feas_tol * scale_p,
                    opt->opt_tol * scale_d)) {
    // The basis stays as stored.
    if (y) memcpy(y, yw, sizeof(aswNum) * (size_t)m);
    if (d) {
      for (int j = 0; j < n; j++) {
        d[j] = cost[j];
        for (int i = 0; i < m; i++)
          d[j] -= yw[i] * A[i * n + j];
      }
    }
    lpInfo(info, ASW_SOLVE_OPTIMAL, 0, 0, 1, cost, A, b, x, m, n, full);
    return;
  }
  lpWork w;
  w.m = m, w.n = n, w.nv = n + m, w.A = A, w.b = b;
  w.tol_p = opt->feas_tol * scale_p;
  w.tol_d = opt->opt_tol * scale_d;
  w.pivot_tol = opt->pivot_tol;
  w.bland_after = opt->bland_after;

  for (int j = 0; j < n; j++)
    w.lo[j] = l[j], w.up[j] = u[j];
  int iters = 0, iters1 = 0, warm = lpWarmStart(&w, basis, cost);
  aswSolveStatus status;
  if (warm) {
    // The stored basis is primal feasible for this problem: phase 2 from it (after a small
    // change of A and b it is usually still optimal, or one or two pivots away).
    status = lpIterate(&w, &iters, opt->maxiter, 0, 1);
  } else {
    // Start: every structural column at its lower bound, artificials absorb the residual.
    for (int j = 0; j < n; j++)
      w.x[j] = l[j], w.cost[j] = 0, lpSetStat(&w, j, LP_AT_LO);
    for (int i = 0; i < m; i++) {
      aswNum ri = b[i] - dot(A + i * n, l, n);
      w.sgn[i] = (ri >= 0) ? 1.0 : -1.0;
      int j = n + i;
      w.lo[j] = 0, w.up[j] = HUGE_VAL, w.x[j] = fabs(ri), w.cost[j] = 1;
      lpSetStat(&w, j, LP_BASIC);
      w.head[i] = j;
    }
    // Phase 1: minimize the sum of the artificials.
    status = lpIterate(&w, &iters, opt->maxiter, 1, 0);
    iters1 = iters;
  }
  if (warm) {
    // Phase 2 already ran.
  } else if (status == ASW_SOLVE_OPTIMAL) {
    aswNum amaxart = 0;
    for (int i = 0; i < m; i++)
      amaxart = maxd(amaxart, fabs(w.x[n + i]));
    if (amaxart > w.tol_p) {
      status = ASW_SOLVE_INFEASIBLE;
    } else if (lpDriveOut(&w) != 0) {
      status = ASW_SOLVE_STALLED;
    } else {
      // Phase 2: the real costs, artificials fixed at zero.
      for (int j = 0; j < n; j++)
        w.cost[j] = cost[j];
      for (int i = 0; i < m; i++) {
        int j = n + i;
        w.cost[j] = 0, w.lo[j] = 0, w.up[j] = 0;
        if (w.stat[j] != LP_BASIC) w.x[j] = 0;
        lpSetStat(&w, j, w.stat[j] == LP_BASIC ? LP_BASIC : LP_AT_LO);  // fixed: sign 0
      }
      status = lpIterate(&w, &iters, opt->maxiter, 0, 0);
    }
  }

  if (basis) {
    // Keep the final basis for the next, nearby, problem when it is optimal and structural.
    basis->valid = status == ASW_SOLVE_OPTIMAL;
    basis->m = m, basis->n = n;
    for (int i = 0; i < m; i++) {
      basis->head[i] = w.head[i];
      if (w.head[i] >= n) basis->valid = 0;
    }
    for (int j = 0; j < n; j++)
      basis->stat[j] = w.stat[j];
  }
  memcpy(x, w.x, sizeof(aswNum) * (size_t)n);
  if (y) memcpy(y, w.y, sizeof(aswNum) * (size_t)m);
  if (d) {
    for (int j = 0; j < n; j++)
      d[j] = lpReducedCost(&w, j);
  }
  lpInfo(info, status, iters, iters1, warm, cost, A, b, x, m, n, full);
}

aswStatus aswu_lpSolveWarm(aswNum* x, aswNum* y, aswNum* d, aswLpInfo* info, aswLpBasis* basis,
                           const aswNum* cost, const aswNum* A, const aswNum* b, const aswNum* l,
                           const aswNum* u, int m, int n, const aswLpOption* opt) {
  aswStatus st = lpCheck(cost, A, b, l, u, m, n);
  if (st != ASW_OK) return st;
  if (!x) return ASW_ERR_INVALID;
  aswLpOption defopt;
  if (!opt) {
    aswu_lpDefaultOption(&defopt);
    opt = &defopt;
  }
  aswNum sp, sd;
  lpScales(cost, A, b, l, u, m, n, &sp, &sd);
  lpSolveCore(x, y, d, info, basis, cost, A, b, l, u, m, n, opt, sp, sd, 1);
  return ASW_OK;
}

//------------------------------------------------------------------------------------------------
// Muscle demand (S10, S11) and capacity (S8).

// Row scale of row j of [W | extra columns]: its largest |entry|, 1 for an all-zero row.
static aswNum rowScale(const aswNum* W, int j, int n, const aswNum* extra, int nextra) {
  aswNum s = normInf(W + j * n, n);
  for (int e = 0; e < nextra; e++)
    s = maxd(s, fabs(extra[e]));
  return s > 0 ? s : 1.0;
}

// dst = src / rs (n entries), by one reciprocal unless rs is so small that it overflows.
static void scaleRow(aswNum* dst, const aswNum* src, int n, aswNum rs) {
  const aswNum inv = 1 / rs;
  if (inv < HUGE_VAL) {
    for (int i = 0; i < n; i++)
      dst[i] = src[i] * inv;
  } else {
    for (int i = 0; i < n; i++)
      dst[i] = src[i] / rs;
  }
}

aswStatus aswu_demand(aswNum* a, aswNum* nu, aswDemandInfo* info, aswLpBasis* basis,
                      const aswNum* W, const aswNum* b, int n, int k, const aswQpOption* opt) {
  aswStatus st = checkProblem(W, b, 1.0, n, k, opt);
  if (st != ASW_OK) return st;
  if (!info) return ASW_ERR_INVALID;
  aswQpOption defopt;
  if (!opt) {
    aswu_qpDefaultOption(&defopt);
    opt = &defopt;
  }
  memset(info, 0, sizeof(*info));
  info->qp_status = ASW_SOLVE_OPTIMAL;
  const aswNum bmax = normInf(b, k), wscale = rowAbsMax(W, n, k);
  if (a) memset(a, 0, sizeof(aswNum) * (size_t)n);
  if (bmax == 0) {
    info->status = ASW_SOLVE_OPTIMAL;
    return ASW_OK;
  }
  if (wscale == 0) {
    info->status = ASW_SOLVE_UNBALANCEABLE;
    info->residual = bmax;
    return ASW_OK;
  }
  // (S10) LP in (u, t) with b normalized to |b|_inf = 1 and each row scaled to unit size.
  aswNum Alp[QP_MAXK * (QP_MAXN + 1)], cost[QP_MAXN + 1], l[QP_MAXN + 1], u[QP_MAXN + 1];
  aswNum rhs[QP_MAXK] = {0}, x[QP_MAXN + 1];
  const int nc = n + 1;
  for (int j = 0; j < k; j++) {
    aswNum bj = b[j] / bmax, rs = rowScale(W, j, n, &bj, 1);
    scaleRow(Alp + j * nc, W + j * n, n, rs);
    Alp[j * nc + n] = -bj / rs;
  }
  for (int i = 0; i < n; i++)
    cost[i] = 0, l[i] = 0, u[i] = 1;
  cost[n] = -1, l[n] = 0, u[n] = HUGE_VAL;
  aswLpInfo li;
  // W and b are checked and the scaled copy is finite: the LP needs no further checks. Its
  // tolerance scales are 1: entries and bounds within [-1, 1] but t's infinite bound, b = 0,
  // costs 0 and -1.
  lpSolveCore(x, NULL, NULL, &li, basis, cost, Alp, rhs, l, u, k, nc, &opt->lp, 1, 1, 0);
  info->lp_iterations = li.iterations;
  if (li.status != ASW_SOLVE_OPTIMAL) {
    // The LP is feasible (u = 0, t = 0) and bounded (b != 0): anything else is trouble.
    info->status = (li.status == ASW_SOLVE_MAXITER) ? ASW_SOLVE_MAXITER : ASW_SOLVE_STALLED;
    info->residual = bmax;
    return ASW_OK;
  }
  const aswNum t = x[n];
  if (!(t > opt->unbal_tol * wscale)) {
    info->status = ASW_SOLVE_UNBALANCEABLE;
    info->residual = bmax;
    return ASW_OK;
  }
  const aswNum sdem = bmax / t;
  info->status = ASW_SOLVE_OPTIMAL;
  info->demand = sdem;
  if (!a || !(sdem > opt->demand_qp_above)) return ASW_OK;  // the demand only
  info->have_act = 1;

  // (S11) secondary criterion: least sum of squares among the activations of demand s*.
  const aswNum cq = sdem * (1 + opt->demand_slack);
  aswNum nuloc[QP_MAXK] = {0};
  if (nu) memcpy(nuloc, nu, sizeof(aswNum) * (size_t)k);
  aswQpInfo qi;
  aswu_qpSolve(a, nuloc, &qi, W, b, cq, n, k, opt);
  info->qp_status = qi.status;
  info->qp_iterations = qi.iterations;
  aswNum athr = cq;
  if (qi.status == ASW_SOLVE_OPTIMAL) {
    if (nu) memcpy(nu, nuloc, sizeof(aswNum) * (size_t)k);
  } else {
    for (int i = 0; i < n; i++)
      a[i] = clip(x[i] * sdem, 0, sdem);
    athr = sdem * (1 - opt->demand_slack);
  }
  for (int i = 0; i < n; i++) {
    if (a[i] >= athr) info->ceiling |= (uint32_t)1 << i, info->nceiling++;
  }
  aswNum r[QP_MAXK];
  residualWab(r, W, a, b, n, k);
  info->residual = normInf(r, k);
  return ASW_OK;
}

// Outputs of aswu_capacity from the LP's solution x: a = x[0..n) clipped to [0, 1] and T =
// x[n] (- x[n + 1] when free) or, for the one-row LP (trow >= 0), T from row trow.
static void capacityResult(aswNum* T, aswNum* a, aswCapacityInfo* info, const aswLpInfo* li,
                           const aswNum* x, const aswNum* W, const aswNum* b, const aswNum* g,
                           int n, int k, int trow, int T_nonneg) {
  *T = 0;
  memset(a, 0, sizeof(aswNum) * (size_t)n);
  if (li->status == ASW_SOLVE_OPTIMAL) {
    for (int i = 0; i < n; i++)
      a[i] = clip(x[i], 0, 1);
    *T = trow >= 0 ? (b[trow] - dot(W + trow * n, a, n)) / g[trow]
                   : x[n] - (T_nonneg ? 0.0 : x[n + 1]);
  }
  if (!info) return;
  memset(info, 0, sizeof(*info));
  info->status = li->status;  // the one-row LP is never UNBOUNDED: the box bounds T
  info->unlimited = (li->status == ASW_SOLVE_UNBOUNDED);
  info->iterations = li->iterations;
  aswNum res = 0;
  for (int j = 0; j < k; j++) {
    // Row trow holds by the definition of T.
    if (j != trow) res = maxd(res, fabs(dot(W + j * n, a, n) + *T * g[j] - b[j]));
  }
  info->residual = res;
}

// aswu_capacity for a free T that enters row trow only (g_trow != 0, arguments checked).
static aswStatus capacityOneRow(aswNum* T, aswNum* a, aswCapacityInfo* info, aswLpBasis* basis,
                                const aswNum* W, const aswNum* b, const aswNum* g, int trow, int n,
                                int k, const aswQpOption* opt) {
  aswNum Alp[QP_MAXK * QP_MAXN], cost[QP_MAXN], l[QP_MAXN], u[QP_MAXN], rhs[QP_MAXK], x[QP_MAXN];
  int m = 0;
  for (int j = 0; j < k; j++) {
    if (j == trow) continue;
    aswNum rs = rowScale(W, j, n, &b[j], 1);
    scaleRow(Alp + m * n, W + j * n, n, rs);
    rhs[m++] = b[j] / rs;
  }
  // Costs w_t / g_t scaled to |cost|_inf = 1 (the dual tolerance's scale); all zero when the
  // activations do not move T.
  const aswNum* wt = W + trow * n;
  aswNum cmax = normInf(wt, n);
  scaleRow(cost, wt, n, cmax > 0 ? (g[trow] > 0 ? cmax : -cmax) : 1.0);
  for (int i = 0; i < n; i++)
    l[i] = 0, u[i] = 1;
  aswLpInfo li;
  lpSolveCore(x, NULL, NULL, &li, basis, cost, Alp, rhs, l, u, m, n, &opt->lp, 1, 1, 0);
  capacityResult(T, a, info, &li, x, W, b, g, n, k, trow, 0);
  return ASW_OK;
}

aswStatus aswu_capacity(aswNum* T, aswNum* a, aswCapacityInfo* info, aswLpBasis* basis,
                        const aswNum* W, const aswNum* b, const aswNum* g, int n, int k,
                        int T_nonneg, const aswQpOption* opt) {
  aswStatus st = checkProblem(W, b, 1.0, n, k, opt);
  if (st != ASW_OK) return st;
  if (!T || !a || !g) return ASW_ERR_INVALID;
  if (!aswu_allFinite(g, k)) return ASW_ERR_INVALID;
  aswQpOption defopt;
  if (!opt) {
    aswu_qpDefaultOption(&defopt);
    opt = &defopt;
  }
  // A free T on one row only (the steering row of the loads: g = +-e_2) is that row's slack:
  // T = (b_t - w_t . a) / g_t, so max T is min (w_t / g_t) . a over the other rows, an LP
  // with one row and two columns fewer.
  int trow = -1, nnz = 0;
  for (int j = 0; j < k; j++) {
    if (g[j] != 0) trow = j, nnz++;
  }
  if (!T_nonneg && nnz == 1 && k > 1)
    return capacityOneRow(T, a, info, basis, W, b, g, trow, n, k, opt);

  // (S8) columns a (n), T+ and, when T is free, T- (T = T+ - T-); rows scaled to unit size.
  const int nc = n + (T_nonneg ? 1 : 2);
  aswNum Alp[QP_MAXK * (QP_MAXN + 2)], cost[QP_MAXN + 2], l[QP_MAXN + 2], u[QP_MAXN + 2];
  aswNum rhs[QP_MAXK], x[QP_MAXN + 2];
  for (int j = 0; j < k; j++) {
    aswNum ex[2] = {g[j], b[j]}, rs = rowScale(W, j, n, ex, 2);
    scaleRow(Alp + j * nc, W + j * n, n, rs);
    Alp[j * nc + n] = g[j] / rs;
    if (!T_nonneg) Alp[j * nc + n + 1] = -g[j] / rs;
    rhs[j] = b[j] / rs;
  }
  for (int i = 0; i < n; i++)
    cost[i] = 0, l[i] = 0, u[i] = 1;
  cost[n] = -1, l[n] = 0, u[n] = HUGE_VAL;
  if (!T_nonneg) cost[n + 1] = 1, l[n + 1] = 0, u[n + 1] = HUGE_VAL;
  aswLpInfo li;
  // Tolerance scales 1 as in aswu_demand: every row, its T columns and b are scaled to at most
  // 1; costs 0, -1 and 1.
  lpSolveCore(x, NULL, NULL, &li, basis, cost, Alp, rhs, l, u, k, nc, &opt->lp, 1, 1, 0);
  capacityResult(T, a, info, &li, x, W, b, g, n, k, -1, T_nonneg);
  return ASW_OK;
}
