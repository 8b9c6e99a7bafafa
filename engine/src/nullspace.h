// nullspace.h: null-space factorization of the 5 x 7 grip Jacobian (engine-internal), shared
// by the posture solver and the inverse dynamics.
#ifndef ASW_NULLSPACE_H
#define ASW_NULLSPACE_H

#include "armsweep.h"

// Null-space decomposition of the grip Jacobian G (5 x 7) by Gaussian elimination with
// column pivoting: 5 basic coordinates (a well-conditioned 5 x 5 block G_B) and 2 free ones.
// Z (7 x 2, orthonormalized) spans the null space; a particular step uses only the basic
// coordinates; the multipliers solve G_B^T lambda = -grad_B (exact at a stationary point,
// where grad + G^T lambda = 0 holds in every row). Cheaper than a Householder QR with an
// explicit Q, which this replaced (4x fewer flops at 7 x 5).
typedef struct aswNullSpace_ {
  aswNum W[ASW_NGRIP][ASW_NDOF];  // L and U factors, rows and columns physically permuted
  int rows[ASW_NGRIP], cols[ASW_NDOF];
  aswNum Z[ASW_NDOF * 2];
  aswNum invd[ASW_NGRIP];  // 1 / U_ii: the solves multiply (a division's latency is ten times
                           // a multiplication's, and these solves run several times a frame)
} aswNullSpace;

#define ASWN_LU(ns, i, j) ((ns)->W[i][j])
#define ASWN_Z(ns, i, j)  ((ns)->Z[(i)*2 + (j)])  // null-space basis entry (7 x 2)


// Factor G; returns min |U_ii| / max |U_ii| (0 when singular).
aswNum aswn_factor(aswNullSpace* ns, const aswNum G[ASW_NGRIP * ASW_NDOF]);

// Solve G_B y = b (b indexed by G's rows); y[k] belongs to coordinate cols[k].
void aswn_solveB(const aswNullSpace* ns, const aswNum b[ASW_NGRIP], aswNum y[ASW_NGRIP]);

// Multipliers from the basic rows: G_B^T lambda = -grad_B.
void aswn_multipliers(const aswNullSpace* ns, const aswNum grad[ASW_NDOF], aswNum lam[ASW_NGRIP]);

// A step with G p = -g that moves only the basic coordinates.
void aswn_rangeStep(const aswNullSpace* ns, const aswNum g[ASW_NGRIP], aswNum p[ASW_NDOF]);

#endif  // ASW_NULLSPACE_H
