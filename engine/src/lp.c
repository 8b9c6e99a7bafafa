// lp.c: the bounded-variable primal simplex (docs/solvers.md, S7; interface in qp.h) that the
// demand, the capacity and the joint strength solve.
#include <math.h>
#include <string.h>

#include "qp.h"
#include "qp_util.h"


// Smallest |v| accepted when an artificial variable is pivoted out of the basis after phase 1
// (docs/solvers.md, S7 "Phase 1 to phase 2"). A smaller pivot would move the entering
// variable by (artificial value) / |v| and could undo the feasibility phase 1 reached.
#define LP_DRIVE_PIVOT 1e-5

// Relative width of a tie in the ratio test.
#define LP_RATIO_TIE 1e-12

// Relative size under which an LU pivot of the basis matrix counts as zero.
#define LP_SINGULAR 1e-13

void aswq_lpDefaultOption(aswLpOption* opt) {
  opt->feas_tol = 1e-9;
  opt->opt_tol = 1e-9;
  opt->pivot_tol = 1e-9;
  opt->maxiter = 1000;
  opt->bland_after = 8;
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
  aswNum tol_p, tol_d, pivot_tol;  // absolute tolerances (scaled once in aswq_lpSolve)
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
  // y is the basis solve's, set for i < m before any reduced cost is asked for.
  if (j >= w->n) return dj - w->y[j - w->n] * w->sgn[j - w->n];
  for (int i = 0; i < w->m; i++)
    dj -=
        w->y[i] * w->A[i * w->n + j];  // NOLINT(clang-analyzer-core.UndefinedBinaryOperatorResult)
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
  if (!aswq_allFinite(cost, n) || !aswq_allFinite(A, m * n) || !aswq_allFinite(b, m) ||
      !aswq_allFinite(l, n)) {
    return ASW_ERR_INVALID;
  }
  for (int j = 0; j < n; j++) {
    if (isnan(u[j]) || u[j] == -HUGE_VAL || u[j] < l[j]) return ASW_ERR_INVALID;
  }
  return ASW_OK;
}

aswStatus aswq_lpSolve(aswNum* x, aswNum* y, aswNum* d, aswLpInfo* info, const aswNum* cost,
                       const aswNum* A, const aswNum* b, const aswNum* l, const aswNum* u, int m,
                       int n, const aswLpOption* opt) {
  return aswq_lpSolveWarm(x, y, d, info, NULL, cost, A, b, l, u, m, n, opt);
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
    // cppcheck-suppress uninitvar ; B is filled for i, c < m above, and here m == 3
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

// The solve behind aswq_lpSolveWarm (declared in qp_util.h).
void aswq_lpSolveCore(aswNum* x, aswNum* y, aswNum* d, aswLpInfo* info, aswLpBasis* basis,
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

aswStatus aswq_lpSolveWarm(aswNum* x, aswNum* y, aswNum* d, aswLpInfo* info, aswLpBasis* basis,
                           const aswNum* cost, const aswNum* A, const aswNum* b, const aswNum* l,
                           const aswNum* u, int m, int n, const aswLpOption* opt) {
  aswStatus st = lpCheck(cost, A, b, l, u, m, n);
  if (st != ASW_OK) return st;
  if (!x) return ASW_ERR_INVALID;
  aswLpOption defopt;
  if (!opt) {
    aswq_lpDefaultOption(&defopt);
    opt = &defopt;
  }
  aswNum sp, sd;
  lpScales(cost, A, b, l, u, m, n, &sp, &sd);
  aswq_lpSolveCore(x, y, d, info, basis, cost, A, b, l, u, m, n, opt, sp, sd, 1);
  return ASW_OK;
}
