// spatial.h: small 3-vector and 3x3 rotation utilities (inline; engine-internal).
//
// Matrices are row-major double[9]. Rotations map body coordinates to global ones.
// Hand-written instead of calling BLAS: every operand is 3x3, where a library call costs more
// than the arithmetic.
#ifndef ASW_SPATIAL_H
#define ASW_SPATIAL_H

#include <math.h>
#include <string.h>

#include "armsweep.h"
#include "fastmath.h"

// max(x, lo) for lo not NaN, and lo when x is NaN: fmax(lo, x) without its library call (GCC
// calls fmax unless NaNs are ruled out, and a call spills every live floating-point register).
static inline aswNum aswv_max(aswNum x, aswNum lo) {
  return x > lo ? x : lo;
}

static inline void aswv_copy3(aswNum r[3], const aswNum a[3]) {
  r[0] = a[0];
  r[1] = a[1];
  r[2] = a[2];
}

static inline aswNum aswv_dot3(const aswNum a[3], const aswNum b[3]) {
  // Callers pass arrays, never NULL (the analyzer assumes a member array may be).
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];  // NOLINT(clang-analyzer-core.NullDereference)
}

static inline void aswv_cross3(aswNum r[3], const aswNum a[3], const aswNum b[3]) {
  aswNum t0 = a[1] * b[2] - a[2] * b[1];
  aswNum t1 = a[2] * b[0] - a[0] * b[2];
  aswNum t2 = a[0] * b[1] - a[1] * b[0];
  r[0] = t0;
  r[1] = t1;
  r[2] = t2;
}

static inline void aswv_add3(aswNum r[3], const aswNum a[3], const aswNum b[3]) {
  r[0] = a[0] + b[0];
  r[1] = a[1] + b[1];
  r[2] = a[2] + b[2];
}

static inline void aswv_sub3(aswNum r[3], const aswNum a[3], const aswNum b[3]) {
  r[0] = a[0] - b[0];
  r[1] = a[1] - b[1];
  r[2] = a[2] - b[2];
}

static inline void aswv_scl3(aswNum r[3], const aswNum a[3], aswNum s) {
  r[0] = a[0] * s;
  r[1] = a[1] * s;
  r[2] = a[2] * s;
}

// r += s * a
static inline void aswv_addScl3(aswNum r[3], const aswNum a[3], aswNum s) {
  r[0] += a[0] * s;
  r[1] += a[1] * s;
  r[2] += a[2] * s;
}

static inline aswNum aswv_norm3(const aswNum a[3]) {
  return sqrt(aswv_dot3(a, a));
}

// Normalize in place; returns the norm (a zero vector is left unchanged).
static inline aswNum aswv_normalize3(aswNum a[3]) {
  aswNum n = aswv_norm3(a);
  if (n > 0) aswv_scl3(a, a, 1 / n);
  return n;
}

// r = M a for the 3x3 matrix M[i][j] = R[i * rs + j * cs]: R (rs 3, cs 1) or R^T (rs 1, cs 3).
// r may alias a. The constant strides fold away when inlined.
static inline void aswv_mulStrided3(aswNum r[3], const aswNum R[9], const aswNum a[3], int rs,
                                    int cs) {
  aswNum t[3];
  for (int i = 0; i < 3; i++)
    t[i] = R[i * rs] * a[0] + R[i * rs + cs] * a[1] + R[i * rs + 2 * cs] * a[2];
  r[0] = t[0];
  r[1] = t[1];
  r[2] = t[2];
}

// r = R a
static inline void aswv_mulMatVec3(aswNum r[3], const aswNum R[9], const aswNum a[3]) {
  aswv_mulStrided3(r, R, a, 3, 1);
}

// r = R^T a
static inline void aswv_mulMatTVec3(aswNum r[3], const aswNum R[9], const aswNum a[3]) {
  aswv_mulStrided3(r, R, a, 1, 3);
}

// r = A B (r may alias neither A nor B)
static inline void aswv_mulMat3(aswNum r[9], const aswNum A[9], const aswNum B[9]) {
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) {
      r[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
    }
  }
}

// r = A^T B (r may alias neither)
static inline void aswv_mulMatTMat3(aswNum r[9], const aswNum A[9], const aswNum B[9]) {
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) {
      r[3 * i + j] = A[i] * B[j] + A[3 + i] * B[3 + j] + A[6 + i] * B[6 + j];
    }
  }
}

// r = A B^T (r may alias neither)
static inline void aswv_mulMatMatT3(aswNum r[9], const aswNum A[9], const aswNum B[9]) {
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) {
      r[3 * i + j] =
          A[3 * i] * B[3 * j] + A[3 * i + 1] * B[3 * j + 1] + A[3 * i + 2] * B[3 * j + 2];
    }
  }
}

static inline void aswv_eye3(aswNum R[9]) {
  static const aswNum I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  memcpy(R, I, sizeof(I));
}

// Column j of R.
static inline void aswv_col3(aswNum r[3], const aswNum R[9], int j) {
  r[0] = R[j];
  r[1] = R[3 + j];
  r[2] = R[6 + j];
}

// Rotation by angle about a unit axis (Rodrigues).
static inline void aswv_axisAngle(aswNum R[9], const aswNum u[3], aswNum ang) {
  aswNum c, s;
  aswf_sincos(ang, &s, &c);
  aswNum v = 1 - c;
  R[0] = c + u[0] * u[0] * v;
  R[1] = u[0] * u[1] * v - u[2] * s;
  R[2] = u[0] * u[2] * v + u[1] * s;
  R[3] = u[1] * u[0] * v + u[2] * s;
  R[4] = c + u[1] * u[1] * v;
  R[5] = u[1] * u[2] * v - u[0] * s;
  R[6] = u[2] * u[0] * v - u[1] * s;
  R[7] = u[2] * u[1] * v + u[0] * s;
  R[8] = c + u[2] * u[2] * v;
}

// Rotation exp([w]x) for a rotation vector w.
static inline void aswv_expRot(aswNum R[9], const aswNum w[3]) {
  const aswNum t2 = aswv_dot3(w, w);
  if (t2 < 1e-3) {
    // R = I + a [w]x + b [w]x^2 with a = sin t / t, b = (1 - cos t) / t^2 by their series to
    // t^6: below |t| = 0.0316 (1.8 deg) the next terms (t^8 / 362880, t^8 / 3628800) are
    // under 3e-18, and the solvers' steps need neither a square root nor a sine.
    const aswNum a = 1 - t2 / 6 * (1 - t2 / 20 * (1 - t2 / 42));
    const aswNum b = 0.5 - t2 / 24 * (1 - t2 / 30 * (1 - t2 / 56));
    const aswNum x = w[0], y = w[1], z = w[2];
    R[0] = 1 - b * (y * y + z * z), R[1] = -a * z + b * x * y, R[2] = a * y + b * x * z;
    R[3] = a * z + b * x * y, R[4] = 1 - b * (x * x + z * z), R[5] = -a * x + b * y * z;
    R[6] = -a * y + b * x * z, R[7] = a * x + b * y * z, R[8] = 1 - b * (x * x + y * y);
    return;
  }
  aswNum th = sqrt(t2), it = 1 / th;
  aswNum u[3] = {w[0] * it, w[1] * it, w[2] * it};
  aswv_axisAngle(R, u, th);
}

// Rotation vector w with exp([w]x) = R (angle in [0, pi]).
static inline void aswv_logRot(aswNum w[3], const aswNum R[9]) {
  // cos th from the trace, sin th = |v| / 2 from the skew part (v = 2 sin th axis): th by atan2
  // is accurate at every angle (acos of the trace loses half the digits near 0).
  aswNum c = 0.5 * (R[0] + R[4] + R[8] - 1);
  if (c > 1) c = 1;
  if (c < -1) c = -1;
  aswNum v[3] = {R[7] - R[5], R[2] - R[6], R[3] - R[1]};
  const aswNum s2 = 0.25 * aswv_dot3(v, v);  // sin^2 th
  if (c > 0 && s2 < 1e-3) {
    // Small angles (below 1.8 deg: the path derivatives' neighbours, most steps): w = v/2 times
    // th / sin th = asin(x) / x, x^2 = s2, by its series to x^10 (the next term is below 2e-20).
    const aswNum f =
        1 + s2 * (1.0 / 6 +
                  s2 * (3.0 / 40 + s2 * (5.0 / 112 + s2 * (35.0 / 1152 + s2 * (63.0 / 2816)))));
    aswv_scl3(w, v, 0.5 * f);
    return;
  }
  const aswNum sn = sqrt(s2);  // sin th
  aswNum th = aswf_atan2(sn, c);
  if (th > 3.1415) {
    // Near pi: axis from the symmetric part.
    aswNum d[3] = {R[0], R[4], R[8]};
    int k = (d[0] >= d[1] && d[0] >= d[2]) ? 0 : (d[1] >= d[2] ? 1 : 2);
    aswNum u[3];
    u[k] = sqrt(fmax(0, (d[k] - c) / (1 - c)));
    for (int j = 0; j < 3; j++) {
      if (j != k) u[j] = (R[3 * k + j] + R[3 * j + k]) / (2 * (1 - c) * u[k]);
    }
    if (aswv_dot3(u, v) < 0) aswv_scl3(u, u, -1);
    aswv_normalize3(u);
    aswv_scl3(w, u, th);
    return;
  }
  aswv_scl3(w, v, th / (2 * sn));
}

// Re-orthonormalize a rotation (Gram-Schmidt on the columns).
static inline void aswv_orthonormalize(aswNum R[9]) {
  aswNum x[3], y[3], z[3];
  aswv_col3(x, R, 0);
  aswv_col3(y, R, 1);
  aswv_normalize3(x);
  aswv_addScl3(y, x, -aswv_dot3(x, y));
  aswv_normalize3(y);
  aswv_cross3(z, x, y);
  for (int i = 0; i < 3; i++) {
    R[3 * i] = x[i];
    R[3 * i + 1] = y[i];
    R[3 * i + 2] = z[i];
  }
}

// Elementary rotations.
static inline void aswv_rotX(aswNum R[9], aswNum a) {
  aswNum c, s;
  aswf_sincos(a, &s, &c);
  aswNum M[9] = {1, 0, 0, 0, c, -s, 0, s, c};
  memcpy(R, M, sizeof(M));
}

static inline void aswv_rotY(aswNum R[9], aswNum a) {
  aswNum c, s;
  aswf_sincos(a, &s, &c);
  aswNum M[9] = {c, 0, s, 0, 1, 0, -s, 0, c};
  memcpy(R, M, sizeof(M));
}

static inline void aswv_rotZ(aswNum R[9], aswNum a) {
  aswNum c, s;
  aswf_sincos(a, &s, &c);
  aswNum M[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
  memcpy(R, M, sizeof(M));
}

#endif  // ASW_SPATIAL_H
