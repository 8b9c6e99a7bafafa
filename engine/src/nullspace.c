// nullspace.c: see nullspace.h.
#include "nullspace.h"

#include <math.h>
#include <string.h>

#define NullSpace aswNullSpace
// Solve G_B y = b (b indexed by G's rows); y[k] belongs to coordinate cols[k].
void aswn_solveB(const NullSpace* ns, const aswNum b[ASW_NGRIP], aswNum y[ASW_NGRIP]) {
  for (int i = 0; i < ASW_NGRIP; i++) {
    aswNum s = b[ns->rows[i]];
    for (int j = 0; j < i; j++) s -= ns->W[i][j] * y[j];
    y[i] = s;
  }
  for (int i = ASW_NGRIP - 1; i >= 0; i--) {
    aswNum s = y[i];
    for (int j = i + 1; j < ASW_NGRIP; j++) s -= ns->W[i][j] * y[j];
    y[i] = s * ns->invd[i];
  }
}

aswNum aswn_factor(NullSpace* ns, const aswNum G[ASW_NGRIP * ASW_NDOF]) {
  memcpy(ns->W, G, sizeof(ns->W));
  for (int i = 0; i < ASW_NGRIP; i++) ns->rows[i] = i;
  for (int j = 0; j < ASW_NDOF; j++) ns->cols[j] = j;
  aswNum umax = 0, umin = INFINITY;
  for (int k = 0; k < ASW_NGRIP; k++) {
    // Column pivoting within row k (rows keep their order): 25 comparisons instead of 85.
    int bj = k;
    aswNum best = -1;
    for (int j = k; j < ASW_NDOF; j++) {
      aswNum v = fabs(ns->W[k][j]);
      if (v > best) best = v, bj = j;
    }
    if (bj != k) {
      for (int i = 0; i < ASW_NGRIP; i++) {
        aswNum t = ns->W[i][k];
        ns->W[i][k] = ns->W[i][bj];
        ns->W[i][bj] = t;
      }
      int t = ns->cols[k];
      ns->cols[k] = ns->cols[bj];
      ns->cols[bj] = t;
    }
    aswNum piv = ns->W[k][k];
    if (best > umax) umax = best;
    if (best < umin) umin = best;
    if (piv == 0) return 0;
    const aswNum ip = 1 / piv;
    ns->invd[k] = ip;
    for (int i = k + 1; i < ASW_NGRIP; i++) {
      aswNum f = ns->W[i][k] * ip;
      ns->W[i][k] = f;
      for (int j = k + 1; j < ASW_NDOF; j++) ns->W[i][j] -= f * ns->W[k][j];
    }
  }
  // Null-space basis: free coordinate = 1, basic ones from U_B y = -U_free (the elimination
  // has already been applied to the free columns); then orthonormalize.
  for (int c = 0; c < 2; c++) {
    aswNum y[ASW_NGRIP];
    for (int i = ASW_NGRIP - 1; i >= 0; i--) {
      aswNum s = -ns->W[i][ASW_NGRIP + c];
      for (int j = i + 1; j < ASW_NGRIP; j++) s -= ns->W[i][j] * y[j];
      y[i] = s * ns->invd[i];
    }
    for (int i = 0; i < ASW_NDOF; i++) ASWN_Z(ns, i, c) = 0;
    for (int k = 0; k < ASW_NGRIP; k++) ASWN_Z(ns, ns->cols[k], c) = y[k];
    ASWN_Z(ns, ns->cols[ASW_NGRIP + c], c) = 1;
  }
  aswNum n0 = 0, d01 = 0, n1 = 0;
  for (int i = 0; i < ASW_NDOF; i++) n0 += ASWN_Z(ns, i, 0) * ASWN_Z(ns, i, 0);
  n0 = 1 / sqrt(n0);
  for (int i = 0; i < ASW_NDOF; i++) {
    ASWN_Z(ns, i, 0) *= n0;
    d01 += ASWN_Z(ns, i, 0) * ASWN_Z(ns, i, 1);
  }
  for (int i = 0; i < ASW_NDOF; i++) {
    ASWN_Z(ns, i, 1) -= d01 * ASWN_Z(ns, i, 0);
    n1 += ASWN_Z(ns, i, 1) * ASWN_Z(ns, i, 1);
  }
  n1 = 1 / sqrt(n1);
  for (int i = 0; i < ASW_NDOF; i++) ASWN_Z(ns, i, 1) *= n1;
  return umax > 0 ? umin / umax : 0;
}

// Multipliers from the basic rows: G_B^T lambda = -grad_B.
void aswn_multipliers(const NullSpace* ns, const aswNum grad[ASW_NDOF], aswNum lam[ASW_NGRIP]) {
  aswNum w[ASW_NGRIP];
  // U^T w = -grad_B (forward), then L^T v = w (backward); lambda[rows[i]] = v[i].
  for (int i = 0; i < ASW_NGRIP; i++) {
    aswNum s = -grad[ns->cols[i]];
    for (int j = 0; j < i; j++) s -= ASWN_LU(ns, j, i) * w[j];
    w[i] = s * ns->invd[i];
  }
  for (int i = ASW_NGRIP - 1; i >= 0; i--) {
    aswNum s = w[i];
    for (int j = i + 1; j < ASW_NGRIP; j++) s -= ASWN_LU(ns, j, i) * w[j];
    w[i] = s;
  }
  for (int i = 0; i < ASW_NGRIP; i++) lam[ns->rows[i]] = w[i];
}

// A step with G p = -g that moves only the basic coordinates.
void aswn_rangeStep(const NullSpace* ns, const aswNum g[ASW_NGRIP], aswNum p[ASW_NDOF]) {
  aswNum b[ASW_NGRIP], y[ASW_NGRIP];
  for (int i = 0; i < ASW_NGRIP; i++) b[i] = -g[i];
  aswn_solveB(ns, b, y);
  for (int i = 0; i < ASW_NDOF; i++) p[i] = 0;
  for (int k = 0; k < ASW_NGRIP; k++) p[ns->cols[k]] = y[k];
}

