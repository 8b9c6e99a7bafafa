// qp_util.h: helpers shared by the activation solvers of qp.c, paper.c, lp.c and demand.c
// (engine-internal). Small dense operations over the muscles and the k equilibrium rows, the
// problem checks and the common outcome record; static inline so that each solver compiles
// them as it did when they shared one file.
#ifndef ASW_QP_UTIL_H
#define ASW_QP_UTIL_H

#include <math.h>
#include <string.h>

#include "qp.h"

#define QP_MAXN ASW_QP_MAXN
#define QP_MAXK ASW_QP_MAXK
#define LP_MAXM ASW_LP_MAXM
#define LP_MAXV (ASW_LP_MAXN + ASW_LP_MAXM)  // structural + artificial columns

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

static inline aswNum normInf(const aswNum* v, int n) {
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

static inline aswNum dot(const aswNum* x, const aswNum* y, int n) {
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

static inline aswNum absSum(const aswNum* v, int n) {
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
static inline aswNum rowAbsMax(const aswNum* W, int n, int k) {
  aswNum m = 0;
  for (int j = 0; j < k; j++)
    m = maxd(m, absSum(W + j * n, n));
  return m;
}

// z = W^T y (z has n entries).
static inline void mulWT(aswNum* z, const aswNum* W, const aswNum* y, int n, int k) {
  for (int i = 0; i < n; i++)
    z[i] = W[i] * y[0];
  for (int j = 1; j < k; j++) {
    for (int i = 0; i < n; i++)
      z[i] += W[j * n + i] * y[j];
  }
}

// r = W a - b (r has k entries).
static inline void residualWab(aswNum* r, const aswNum* W, const aswNum* a, const aswNum* b, int n,
                               int k) {
  for (int j = 0; j < k; j++)
    r[j] = dot(W + j * n, a, n) - b[j];
}

static inline aswNum clip(aswNum x, aswNum lo, aswNum hi) {
  return x < lo ? lo : (x > hi ? hi : x);
}

// Cholesky factor L (lower, k x k, row-major) of H + mu I. Returns 0, or -1 when a pivot is not
// positive and finite.
static inline int cholShift(aswNum* L, const aswNum* H, aswNum mu, int k) {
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
static inline void cholSolveInPlace(const aswNum* L, aswNum* x, int k) {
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
static inline int certifies(aswNum* ray, const aswNum* y, const aswNum* s, const aswNum* W,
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
static inline aswStatus checkProblem(const aswNum* W, const aswNum* b, aswNum c, int n, int k,
                                     const aswQpOption* opt) {
  if (!W || !b) return ASW_ERR_INVALID;
  if (n < 1 || n > QP_MAXN || k < 1 || k > QP_MAXK) return ASW_ERR_RANGE;
  if (!(c > 0) || !isfinite(c)) return ASW_ERR_RANGE;
  if (opt && opt->input_finite) return ASW_OK;
  if (!aswq_allFinite(W, n * k) || !aswq_allFinite(b, k)) return ASW_ERR_INVALID;
  return ASW_OK;
}

static inline void fillInfo(aswQpInfo* info, aswSolveStatus status, int iters, aswNum res,
                            aswNum scale, const aswNum* a, aswNum c, int n, const aswNum* ray,
                            int k) {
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
static inline void weightedGram(aswNum* H, const aswNum* W, const aswNum* wt, int n, int k) {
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
static inline void newtonDirection(aswNum* d, const aswNum* H, const aswNum* g, aswNum reg, int k) {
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
  if (!(dot(d, g, k) > 0) || !aswq_allFinite(d, k)) memcpy(d, g, sizeof(aswNum) * (size_t)k);
}

// Largest step length t allowed along d (S6): |t d|_inf <= 4 max(|y|_inf, nu0), where
// nu0 = c n / max_j sum_i |W_ji| is the size of a dual vector giving activations of order c.
// Along directions where the dual is nearly flat the exact maximizer can lie very far away;
// capping the step keeps the iterates where W^T y is computed without cancellation, and a
// growing |y| still lets the iterates travel far in a few steps when they must.
static inline aswNum stepCap(const aswNum* y, const aswNum* d, aswNum nu0, int k) {
  aswNum dn = normInf(d, k);
  if (!(dn > 0)) return HUGE_VAL;
  return 4 * maxd(normInf(y, k), nu0) / dn;
}

// The simplex behind aswq_lpSolveWarm (lp.c), for arguments already checked (finite, sizes
// in range, x and opt non-NULL) and the tolerance scales of the primal and dual tests; the
// demand and capacity LPs (demand.c) call it on problems they have scaled themselves.
// info->infeasibility is computed only when full is set.
void aswq_lpSolveCore(aswNum* x, aswNum* y, aswNum* d, aswLpInfo* info, aswLpBasis* basis,
                      const aswNum* cost, const aswNum* A, const aswNum* b, const aswNum* l,
                      const aswNum* u, int m, int n, const aswLpOption* opt, aswNum scale_p,
                      aswNum scale_d, int full);

#endif  // ASW_QP_UTIL_H
