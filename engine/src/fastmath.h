// fastmath.h: sin/cos, atan2, asin and exp for the engine's inner loops (engine-internal).
//
// Why by hand: one posture evaluation takes 7 atan2, 2 asin and 4 to 5 sincos, and a frame
// takes six evaluations. glibc's correctly rounded versions spend 100 to 140 instructions a
// call on argument classification, huge-argument reduction and slow exact paths that these
// arguments (matrix entries in [-1, 1], joint angles of a few radians) never need; the
// versions below are the classic fdlibm kernels behind a short reduction and agree with glibc
// to a couple of units in the last place (tests/engine/test_fastmath.c). Arguments outside
// the range they are written for (non-finite, |x| > 1e5 for sincos, both atan2 arguments
// zero, |x| > 700 for exp) go to libm. exp serves the muscle curves (two a muscle, 48 a
// frame), where glibc's call with its error-handling wrapper costs about 50 instructions and
// spills the caller's floating-point registers.
//
// The polynomial coefficients and the splitting constants of pi/2 and ln 2 are those of
// fdlibm (k_sin.c, k_cos.c, s_atan.c, e_rem_pio2.c, e_exp.c):
//   Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
//   Developed at SunPro, a Sun Microsystems, Inc. business.
//   Permission to use, copy, modify, and distribute this software is freely granted,
//   provided that this notice is preserved.
#ifndef ASW_FASTMATH_H
#define ASW_FASTMATH_H

#include <math.h>
#include <stdint.h>
#include <string.h>

// sin and cos of r + rt, |r + rt| <= pi/4 (rt: the tail of a reduced argument).
static inline double aswf_kernelSin(double r, double rt) {
  const double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
               S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
               S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  double z = r * r, w = z * z, v = z * r;
  double p = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
  return r - ((z * (0.5 * rt - v * p) - rt) - v * S1);
}

static inline double aswf_kernelCos(double r, double rt) {
  const double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
               C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
               C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  double z = r * r, w = z * z;
  double p = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
  double hz = 0.5 * z, u = 1.0 - hz;
  return u + (((1.0 - u) - hz) + (z * p - r * rt));
}

// *s = sin(x), *c = cos(x).
static inline void aswf_sincos(double x, double* s, double* c) {
  if (!(fabs(x) <= 1e5)) {  // also NaN and infinities
    *s = sin(x);
    *c = cos(x);
    return;
  }
  // x = n pi/2 + (r + rt), pi/2 split in three parts of 33, 33 and 53 bits (n pi2_1 and
  // n pi2_2 exact for |n| < 2^20).
  const double invpio2 = 6.36619772367581382433e-01, toint = 6755399441055744.0;
  const double pio2_1 = 1.57079632673412561417e+00, pio2_2 = 6.07710050630396597660e-11,
               pio2_2t = 2.02226624879595063154e-21;
  double fn = (x * invpio2 + toint) - toint;
  int n = (int)fn;
  double t = x - fn * pio2_1, w = fn * pio2_2;
  double r = t - w;
  w = fn * pio2_2t - ((t - r) - w);
  double r0 = r - w, r1 = (r - r0) - w;
  double ks = aswf_kernelSin(r0, r1), kc = aswf_kernelCos(r0, r1);
  switch (n & 3) {
    case 0:
      *s = ks, *c = kc;
      break;
    case 1:
      *s = kc, *c = -ks;
      break;
    case 2:
      *s = -ks, *c = -kc;
      break;
    default:
      *s = -kc, *c = ks;
      break;
  }
}

// atan(t) for 0 <= t <= 1.
static inline double aswf_atanUnit(double t) {
  const double aT[11] = {
      3.33333333333329318027e-01,  -1.99999999998764832476e-01, 1.42857142725034663711e-01,
      -1.11111104054623557880e-01, 9.09088713343650656196e-02,  -7.69187620504482999495e-02,
      6.66107313738753120669e-02,  -5.83357013379057348645e-02, 4.97687799461593236017e-02,
      -3.65315727442169155270e-02, 1.62858201153657823623e-02};
  double hi = 0, lo = 0;
  int id = -1;
  if (t >= 0.4375) {
    if (t < 0.6875) {  // atan(t) = atan(1/2) + atan((2t - 1) / (2 + t))
      id = 0, hi = 4.63647609000806093515e-01, lo = 2.26987774529616870924e-17;
      t = (2.0 * t - 1.0) / (2.0 + t);
    } else {  // atan(t) = pi/4 + atan((t - 1) / (t + 1))
      id = 1, hi = 7.85398163397448278999e-01, lo = 3.06161699786838301793e-17;
      t = (t - 1.0) / (t + 1.0);
    }
  }
  double z = t * t, w = z * z;
  double s1 = z * (aT[0] + w * (aT[2] + w * (aT[4] + w * (aT[6] + w * (aT[8] + w * aT[10])))));
  double s2 = w * (aT[1] + w * (aT[3] + w * (aT[5] + w * (aT[7] + w * aT[9]))));
  if (id < 0) return t - t * (s1 + s2);
  return hi - ((t * (s1 + s2) - lo) - t);
}

// atan2(y, x).
static inline double aswf_atan2(double y, double x) {
  const double ax = fabs(x), ay = fabs(y);
  if (!(ax < HUGE_VAL && ay < HUGE_VAL) || (ax == 0 && ay == 0)) return atan2(y, x);
  const double pio2_hi = 1.57079632679489655800e+00, pio2_lo = 6.12323399573676603587e-17;
  const double pi_hi = 3.1415926535897931160e+00, pi_lo = 1.2246467991473531772e-16;
  double z;
  if (ay <= ax) {
    z = aswf_atanUnit(ay / ax);
  } else {
    z = pio2_hi - (aswf_atanUnit(ax / ay) - pio2_lo);
  }
  if (signbit(x)) z = pi_hi - (z - pi_lo);  // x < 0, or x = -0 (then z = pi/2)
  return copysign(z, y);
}

// asin(x), |x| <= 1 (NaN outside).
static inline double aswf_asin(double x) {
  if (!(fabs(x) <= 1)) return asin(x);
  return aswf_atan2(x, sqrt((1 - x) * (1 + x)));
}

// exp(x) = 2^k y: x = k ln2 + r with |r| <= ln2 / 2 (ln2 in two parts, k ln2hi exact), y =
// exp(r) from fdlibm's rational form 1 + r + r c / (2 - c). Returns y, k in *kn (integral),
// for |x| <= 709.
static inline double aswf_expReduce(double x, double* kn) {
  const double invln2 = 1.44269504088896338700e+00, toint = 6755399441055744.0;
  const double ln2hi = 6.93147180369123816490e-01, ln2lo = 1.90821492927058770002e-10;
  const double P1 = 1.66666666666666019037e-01, P2 = -2.77777777770155933842e-03,
               P3 = 6.61375632143793436117e-05, P4 = -1.65339022054652515390e-06,
               P5 = 4.13813679705723846039e-08;
  const double k = (x * invln2 + toint) - toint;
  const double hi = x - k * ln2hi, lo = k * ln2lo, r = hi - lo;
  const double t = r * r, c = r - t * (P1 + t * (P2 + t * (P3 + t * (P4 + t * P5))));
  *kn = k;
  return 1 - ((lo - (r * c) / (2 - c)) - hi);
}

// exp(x): aswf_expReduce, then times 2^k built from its bits (for |x| <= 700 the result and
// 2^k are normal numbers); libm outside.
static inline double aswf_exp(double x) {
  if (!(fabs(x) <= 700)) return exp(x);  // also NaN and infinities
  double kn;
  const double y = aswf_expReduce(x, &kn);
  uint64_t bits = (uint64_t)((int64_t)kn + 1023) << 52;
  double scale;
  memcpy(&scale, &bits, sizeof(scale));
  return y * scale;
}

// exp(x) for x <= 700 by the same kernel but without a branch, for loops that the compiler
// vectorizes (the muscle curves): x below -708 gives 0 (libm: below 3.3e-308, the subnormal
// range), NaN gives NaN; above 700 the result is exp(700). 2^k comes from the bits of
// k + 1023 + 1.5 2^52, whose low bits hold k + 1023 (no conversion to an integer, which the
// vector units lack for doubles).
static inline double aswf_expFlat(double x) {
  const double xc = x < -708 ? -708 : (x > 700 ? 700 : x);  // NaN passes (both tests false)
  double kn;
  const double y = aswf_expReduce(xc, &kn);
  const double sh = kn + (6755399441055744.0 + 1023);
  uint64_t bits;
  memcpy(&bits, &sh, sizeof(bits));
  bits <<= 52;
  double scale;
  memcpy(&scale, &bits, sizeof(scale));
  const double v = y * scale;
  return x < -708 ? 0.0 : v;
}

#endif  // ASW_FASTMATH_H
