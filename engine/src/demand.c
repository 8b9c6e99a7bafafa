// demand.c: the muscle demand (the min/max criterion, docs/solvers.md S10-S11) and the
// steering capacity LP (S8); interface in qp.h.
#include <math.h>
#include <string.h>

#include "qp.h"
#include "qp_util.h"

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

aswStatus aswq_demand(aswNum* a, aswNum* nu, aswDemandInfo* info, aswLpBasis* basis,
                      const aswNum* W, const aswNum* b, int n, int k, const aswQpOption* opt) {
  aswStatus st = checkProblem(W, b, 1.0, n, k, opt);
  if (st != ASW_OK) return st;
  if (!info) return ASW_ERR_INVALID;
  aswQpOption defopt;
  if (!opt) {
    aswq_qpDefaultOption(&defopt);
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
  aswq_lpSolveCore(x, NULL, NULL, &li, basis, cost, Alp, rhs, l, u, k, nc, &opt->lp, 1, 1, 0);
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
  aswq_qpSolve(a, nuloc, &qi, W, b, cq, n, k, opt);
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

// Outputs of aswq_capacity from the LP's solution x: a = x[0..n) clipped to [0, 1] and T =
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

// aswq_capacity for a free T that enters row trow only (g_trow != 0, arguments checked).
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
  aswq_lpSolveCore(x, NULL, NULL, &li, basis, cost, Alp, rhs, l, u, m, n, &opt->lp, 1, 1, 0);
  capacityResult(T, a, info, &li, x, W, b, g, n, k, trow, 0);
  return ASW_OK;
}

aswStatus aswq_capacity(aswNum* T, aswNum* a, aswCapacityInfo* info, aswLpBasis* basis,
                        const aswNum* W, const aswNum* b, const aswNum* g, int n, int k,
                        int T_nonneg, const aswQpOption* opt) {
  aswStatus st = checkProblem(W, b, 1.0, n, k, opt);
  if (st != ASW_OK) return st;
  if (!T || !a || !g) return ASW_ERR_INVALID;
  if (!aswq_allFinite(g, k)) return ASW_ERR_INVALID;
  aswQpOption defopt;
  if (!opt) {
    aswq_qpDefaultOption(&defopt);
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
  // Tolerance scales 1 as in aswq_demand: every row, its T columns and b are scaled to at most
  // 1; costs 0, -1 and 1.
  aswq_lpSolveCore(x, NULL, NULL, &li, basis, cost, Alp, rhs, l, u, k, nc, &opt->lp, 1, 1, 0);
  capacityResult(T, a, info, &li, x, W, b, g, n, k, -1, T_nonneg);
  return ASW_OK;
}
