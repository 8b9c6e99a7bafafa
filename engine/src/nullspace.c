// nullspace.c: see nullspace.h.
#include "nullspace.h"

#include <math.h>
#include <string.h>

#define NullSpace aswNullSpace
_Static_assert(ASW_NGRIP == 5, "the null-space solves are written out for five grip equations");

// u = U^-1 t for the factor's upper triangle (its inverse diagonal in id), written out in
// scalars for the 5 x 5 basis: with loops, the vectorizer read each just-stored entry back
// from memory as part of a wider load, which stalls on store forwarding at every step of the
// chain.
static inline void upperSolve(const aswNum (*W)[ASW_NDOF], const aswNum* id, aswNum t0, aswNum t1,
                              aswNum t2, aswNum t3, aswNum t4, aswNum u[ASW_NGRIP]) {
  const aswNum u4 = t4 * id[4];
  const aswNum u3 = (t3 - W[3][4] * u4) * id[3];
  const aswNum u2 = (t2 - W[2][3] * u3 - W[2][4] * u4) * id[2];
  const aswNum u1 = (t1 - W[1][2] * u2 - W[1][3] * u3 - W[1][4] * u4) * id[1];
  const aswNum u0 = (t0 - W[0][1] * u1 - W[0][2] * u2 - W[0][3] * u3 - W[0][4] * u4) * id[0];
  u[0] = u0, u[1] = u1, u[2] = u2, u[3] = u3, u[4] = u4;
}

// Solve G_B y = b (b indexed by G's rows); y[k] belongs to coordinate cols[k]. Written out like
// upperSolve, for the same reason (the loops cost 4 % of the frame time).
void aswn_solveB(const NullSpace* ns, const aswNum b[ASW_NGRIP], aswNum y[ASW_NGRIP]) {
  const aswNum(*W)[ASW_NDOF] = ns->W;
  const int* r = ns->rows;
  // L y = b (unit lower triangle), then U y = y.
  const aswNum t0 = b[r[0]];
  const aswNum t1 = b[r[1]] - W[1][0] * t0;
  const aswNum t2 = b[r[2]] - W[2][0] * t0 - W[2][1] * t1;
  const aswNum t3 = b[r[3]] - W[3][0] * t0 - W[3][1] * t1 - W[3][2] * t2;
  const aswNum t4 = b[r[4]] - W[4][0] * t0 - W[4][1] * t1 - W[4][2] * t2 - W[4][3] * t3;
  upperSolve(W, ns->invd, t0, t1, t2, t3, t4, y);
}

aswNum aswn_factor(NullSpace* ns, const aswNum G[ASW_NGRIP * ASW_NDOF]) {
  memcpy(ns->W, G, sizeof(ns->W));
  for (int i = 0; i < ASW_NGRIP; i++)
    ns->rows[i] = i;
  for (int j = 0; j < ASW_NDOF; j++)
    ns->cols[j] = j;
  aswNum umax = 0, umin = (aswNum)INFINITY;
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
      for (int j = k + 1; j < ASW_NDOF; j++)
        ns->W[i][j] -= f * ns->W[k][j];
    }
  }
  // Null-space basis: free coordinate = 1, basic ones from U_B y = -U_free (the elimination
  // has already been applied to the free columns); then Gram-Schmidt. In scalars, each entry
  // of Z stored once (scattered through cols) and never read back: the loops over Z stalled
  // on store forwarding.
  const aswNum(*W)[ASW_NDOF] = (const aswNum(*)[ASW_NDOF])ns->W;
  aswNum a[ASW_NGRIP], b[ASW_NGRIP];  // the two columns' basic parts
  const int f0 = ASW_NGRIP, f1 = ASW_NGRIP + 1;
  upperSolve(W, ns->invd, -W[0][f0], -W[1][f0], -W[2][f0], -W[3][f0], -W[4][f0], a);
  upperSolve(W, ns->invd, -W[0][f1], -W[1][f1], -W[2][f1], -W[3][f1], -W[4][f1], b);
  // z0 = (a, 1, 0) / |(a, 1, 0)|; z1 = w / |w|, w = (b, 0, 1) - (z0 . (b, 0, 1)) z0 (entries in
  // the order of cols).
  aswNum saa = 1, sab = 0;
  for (int k = 0; k < ASW_NGRIP; k++)
    saa += a[k] * a[k], sab += a[k] * b[k];
  const aswNum n0 = 1 / sqrt(saa), d = sab * n0 * n0;  // w = (b, 0, 1) - d (a, 1, 0)
  aswNum sww = 1 + d * d;
  for (int k = 0; k < ASW_NGRIP; k++) {
    b[k] -= d * a[k];
    sww += b[k] * b[k];
  }
  const aswNum n1 = 1 / sqrt(sww);
  for (int k = 0; k < ASW_NGRIP; k++) {
    ASWN_Z(ns, ns->cols[k], 0) = a[k] * n0;
    ASWN_Z(ns, ns->cols[k], 1) = b[k] * n1;
  }
  ASWN_Z(ns, ns->cols[ASW_NGRIP], 0) = n0;
  ASWN_Z(ns, ns->cols[ASW_NGRIP], 1) = -d * n1;
  ASWN_Z(ns, ns->cols[ASW_NGRIP + 1], 0) = 0;
  ASWN_Z(ns, ns->cols[ASW_NGRIP + 1], 1) = n1;
  return umax > 0 ? umin / umax : 0;
}

// Multipliers from the basic rows: G_B^T lambda = -grad_B.
void aswn_multipliers(const NullSpace* ns, const aswNum grad[ASW_NDOF], aswNum lam[ASW_NGRIP]) {
  // U^T w = -grad_B (forward), then L^T v = w (backward); lambda[rows[i]] = v[i]. Written out
  // like aswn_solveB, for the same reason.
  const aswNum(*W)[ASW_NDOF] = ns->W;
  const int* c = ns->cols;
  const aswNum* id = ns->invd;
  const aswNum w0 = -grad[c[0]] * id[0];
  const aswNum w1 = (-grad[c[1]] - W[0][1] * w0) * id[1];
  const aswNum w2 = (-grad[c[2]] - W[0][2] * w0 - W[1][2] * w1) * id[2];
  const aswNum w3 = (-grad[c[3]] - W[0][3] * w0 - W[1][3] * w1 - W[2][3] * w2) * id[3];
  const aswNum w4 =
      (-grad[c[4]] - W[0][4] * w0 - W[1][4] * w1 - W[2][4] * w2 - W[3][4] * w3) * id[4];
  const aswNum v4 = w4;
  const aswNum v3 = w3 - W[4][3] * v4;
  const aswNum v2 = w2 - W[3][2] * v3 - W[4][2] * v4;
  const aswNum v1 = w1 - W[2][1] * v2 - W[3][1] * v3 - W[4][1] * v4;
  const aswNum v0 = w0 - W[1][0] * v1 - W[2][0] * v2 - W[3][0] * v3 - W[4][0] * v4;
  const int* r = ns->rows;
  lam[r[0]] = v0, lam[r[1]] = v1, lam[r[2]] = v2, lam[r[3]] = v3, lam[r[4]] = v4;
}

// A step with G p = -g that moves only the basic coordinates.
void aswn_rangeStep(const NullSpace* ns, const aswNum g[ASW_NGRIP], aswNum p[ASW_NDOF]) {
  aswNum b[ASW_NGRIP], y[ASW_NGRIP];
  for (int i = 0; i < ASW_NGRIP; i++)
    b[i] = -g[i];
  aswn_solveB(ns, b, y);
  for (int i = 0; i < ASW_NDOF; i++)
    p[i] = 0;
  for (int k = 0; k < ASW_NGRIP; k++)
    p[ns->cols[k]] = y[k];
}
