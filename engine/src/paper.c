// paper.c: the iterative scheme of Pennestri et al. 2007, Eqs. 17-22 (docs/solvers.md, S12;
// interface in qp.h).
#include <math.h>
#include <string.h>

#include "qp.h"
#include "qp_util.h"

//------------------------------------------------------------------------------------------------
// The paper's iterative scheme (S12).

aswStatus aswq_qpSolvePaper(aswNum* a, aswQpInfo* info, const aswNum* W, const aswNum* b,
                            const aswNum* a0, aswNum c, int n, int k, const aswQpOption* opt) {
  aswStatus st = checkProblem(W, b, c, n, k, opt);
  if (st != ASW_OK) return st;
  if (!a) return ASW_ERR_INVALID;
  if (a0 && !aswq_allFinite(a0, n)) return ASW_ERR_INVALID;
  aswQpOption defopt;
  if (!opt) {
    aswq_qpDefaultOption(&defopt);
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
