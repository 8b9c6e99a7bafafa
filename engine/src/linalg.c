// linalg.c: small dense QR and Cholesky (see linalg.h for why these are hand-written).
#include "linalg.h"

#include <math.h>
#include <string.h>

aswNum aswl_qr(aswNum* Q, aswNum* R, const aswNum* A, int n, int m) {
  // Work on a copy W = A (n x m); accumulate Q = H_1 H_2 ... H_m.
  aswNum W[24 * 24], v[24];
  memcpy(W, A, sizeof(aswNum) * (size_t)(n * m));
  for (int i = 0; i < n; i++) {
    for (int j = 0; j < n; j++)
      Q[i * n + j] = (i == j);
  }
  for (int k = 0; k < m; k++) {
    aswNum norm = 0;
    for (int i = k; i < n; i++)
      norm += W[i * m + k] * W[i * m + k];
    norm = sqrt(norm);
    if (norm == 0) continue;
    aswNum alpha = W[k * m + k] > 0 ? -norm : norm;
    for (int i = 0; i < n; i++)
      v[i] = 0;
    for (int i = k; i < n; i++)
      v[i] = W[i * m + k];
    v[k] -= alpha;  // NOLINT(clang-analyzer-core.uninitialized.Assign): v[0..n) set just above
    aswNum vv = 0;
    for (int i = k; i < n; i++)
      vv += v[i] * v[i];
    if (vv == 0) continue;
    // W <- (I - 2 v v^T / vv) W
    for (int j = k; j < m; j++) {
      aswNum s = 0;
      for (int i = k; i < n; i++)
        s += v[i] * W[i * m + j];
      s *= 2 / vv;
      for (int i = k; i < n; i++)
        W[i * m + j] -= s * v[i];
    }
    // Q <- Q (I - 2 v v^T / vv)
    for (int i = 0; i < n; i++) {
      aswNum s = 0;
      for (int j = k; j < n; j++)
        s += Q[i * n + j] * v[j];
      s *= 2 / vv;
      for (int j = k; j < n; j++)
        Q[i * n + j] -= s * v[j];
    }
  }
  aswNum dmax = 0, dmin = (aswNum)INFINITY;
  for (int i = 0; i < m; i++) {
    for (int j = 0; j < m; j++)
      R[i * m + j] = (j >= i) ? W[i * m + j] : 0;
    aswNum d = fabs(R[i * m + i]);
    if (d > dmax) dmax = d;
    if (d < dmin) dmin = d;
  }
  return dmax > 0 ? dmin / dmax : 0;
}

void aswl_solveUpper(const aswNum* R, aswNum* b, int m) {
  for (int i = m - 1; i >= 0; i--) {
    aswNum s = b[i];
    for (int j = i + 1; j < m; j++)
      s -= R[i * m + j] * b[j];
    b[i] = s / R[i * m + i];
  }
}

void aswl_solveUpperT(const aswNum* R, aswNum* b, int m) {
  for (int i = 0; i < m; i++) {
    aswNum s = b[i];
    for (int j = 0; j < i; j++)
      s -= R[j * m + i] * b[j];
    b[i] = s / R[i * m + i];
  }
}

int aswl_cholesky(aswNum* A, int n) {
  for (int j = 0; j < n; j++) {
    aswNum s = A[j * n + j];
    for (int k = 0; k < j; k++)
      s -= A[j * n + k] * A[j * n + k];
    if (!(s > 0)) return -1;
    aswNum d = sqrt(s);
    A[j * n + j] = d;
    for (int i = j + 1; i < n; i++) {
      aswNum t = A[i * n + j];
      for (int k = 0; k < j; k++)
        t -= A[i * n + k] * A[j * n + k];
      A[i * n + j] = t / d;
    }
  }
  return 0;
}

void aswl_cholSolve(const aswNum* L, aswNum* b, int n) {
  for (int i = 0; i < n; i++) {
    aswNum s = b[i];
    for (int k = 0; k < i; k++)
      s -= L[i * n + k] * b[k];
    b[i] = s / L[i * n + i];
  }
  for (int i = n - 1; i >= 0; i--) {
    aswNum s = b[i];
    for (int k = i + 1; k < n; k++)
      s -= L[k * n + i] * b[k];
    b[i] = s / L[i * n + i];
  }
}

aswNum aswl_lstsq(aswNum* x, const aswNum* A, const aswNum* b, int n, int m, aswNum* Q, aswNum* R,
                  aswNum* t) {
  aswl_qr(Q, R, A, n, m);
  // t = Q^T b
  for (int j = 0; j < n; j++) {
    aswNum s = 0;
    for (int i = 0; i < n; i++)
      s += Q[i * n + j] * b[i];
    t[j] = s;
  }
  for (int j = 0; j < m; j++)
    x[j] = t[j];
  aswl_solveUpper(R, x, m);
  aswNum r = 0;
  for (int j = m; j < n; j++)
    r += t[j] * t[j];
  return sqrt(r);
}
