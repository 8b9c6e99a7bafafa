// dsp.c: Butterworth sections, zero-phase filtering and signal tools (dsp.h, docs/emg.md §3).
#include "dsp.h"

#include <complex.h>
#include <math.h>
#include <string.h>

// C11's CMPLX; glibc defines it through a GCC builtin that clang 14 lacks. The values here are
// finite, so re + im * I gives the same number.
#ifndef CMPLX
#  define CMPLX(re, im) ((double)(re) + (double)(im) * (double complex)I)
#endif

// The prewarped analog cut-off of the design: tan(pi fc / fs), moved for a forward-backward
// run so that the squared response is 1/sqrt(2) at fc: (w / wd)^(2n) = sqrt(2) - 1 for a
// low-pass, (wd / w)^(2n) for a high-pass.
static double designOmega(aswsBand band, int order, double fc, double fs, int zero_phase) {
  double w = tan(M_PI * fc / fs);
  if (zero_phase) {
    const double c = pow(M_SQRT2 - 1, 1.0 / (2.0 * order));
    w = band == ASWS_LOWPASS ? w / c : w * c;
  }
  return w;
}

aswStatus asws_butter(aswsSos* s, aswsBand band, int order, double fc, double fs, int zero_phase) {
  if (order < 1 || order > ASWS_BUTTER_MAXORDER || !(fs > 0) || !isfinite(fs) || !(fc > 0) ||
      !(fc < fs / 2)) {
    return ASW_ERR_RANGE;
  }
  const int nsec = (order + 1) / 2;
  if (s->n < 0 || s->n + nsec > ASWS_SOS_MAX) return ASW_ERR_UNSUPPORTED;
  const double wd = designOmega(band, order, fc, fs, zero_phase);
  const double sign = band == ASWS_LOWPASS ? 1 : -1;  // zeros at z = -1 (low) or z = +1 (high)
  for (int k = 0; k < order / 2; k++) {
    // Analog pole of the normalized Butterworth filter, upper half of a conjugate pair:
    // s_k = exp(i pi (2k + n + 1) / (2n)); low-pass p = wd s_k, high-pass p = wd / s_k.
    const double th = M_PI * (2.0 * k + order + 1) / (2.0 * order);
    const double complex sk = CMPLX(cos(th), sin(th));
    const double complex p = band == ASWS_LOWPASS ? wd * sk : wd / sk;
    // Bilinear transform z = (1 + p) / (1 - p); the section's gain is 1 at z = 1 (low-pass) or
    // z = -1 (high-pass): |1 - z|^2 = 4 |p|^2 / |1 - p|^2 and |1 + z|^2 = 4 / |1 - p|^2, formed
    // from p rather than from 1 + a1 + a2, which cancels when the poles are near z = 1.
    const double complex z = (1 + p) / (1 - p);
    const double m1p = creal((1 - p) * conj(1 - p));
    const double g = band == ASWS_LOWPASS ? creal(p * conj(p)) / m1p : 1 / m1p;
    double* b = s->b[s->n];
    double* a = s->a[s->n];
    b[0] = g;
    b[1] = 2 * sign * g;
    b[2] = g;
    a[0] = 1;
    a[1] = -2 * creal(z);
    a[2] = creal(z * conj(z));
    s->n++;
  }
  if (order % 2) {
    // The real pole s = -1: p = -wd for both bands; z = (1 - wd) / (1 + wd).
    double* b = s->b[s->n];
    double* a = s->a[s->n];
    const double g = band == ASWS_LOWPASS ? wd / (1 + wd) : 1 / (1 + wd);
    b[0] = g;
    b[1] = sign * g;
    b[2] = 0;
    a[0] = 1;
    a[1] = -(1 - wd) / (1 + wd);
    a[2] = 0;
    s->n++;
  }
  return ASW_OK;
}

double asws_butterGain(aswsBand band, int order, double fc, double fs, int zero_phase, double f) {
  const double wd = designOmega(band, order, fc, fs, zero_phase);
  const double w = tan(M_PI * f / fs);
  const double r = band == ASWS_LOWPASS ? w / wd : wd / w;
  return 1 / sqrt(1 + pow(r, 2.0 * order));
}

double asws_sosGain(const aswsSos* s, double f, double fs) {
  const double w = 2 * M_PI * f / fs;
  const double complex z1 = CMPLX(cos(w), -sin(w));  // z^-1
  double complex h = 1;
  for (int k = 0; k < s->n; k++) {
    const double* b = s->b[k];
    const double* a = s->a[k];
    h *= (b[0] + b[1] * z1 + b[2] * z1 * z1) / (a[0] + a[1] * z1 + a[2] * z1 * z1);
  }
  return cabs(h);
}

// Largest pole radius of the cascade.
static double poleRadius(const aswsSos* s) {
  double r = 0;
  for (int k = 0; k < s->n; k++) {
    const double a1 = s->a[k][1], a2 = s->a[k][2];
    const double disc = a1 * a1 - 4 * a2;
    double rk;
    if (disc < 0) {
      rk = sqrt(a2);  // complex pair: |z|^2 = a2
    } else {
      const double q = sqrt(disc);
      rk = fmax(fabs(-a1 + q), fabs(-a1 - q)) / 2;
    }
    if (rk > r) r = rk;
  }
  return r;
}

size_t asws_filtfiltPad(const aswsSos* s, size_t n) {
  if (n < 2) return 0;
  // At least what scipy pads (3 (2 sections + 1)), and the transient of the slowest pole down
  // to 1e-3 (the ends also start from the steady state, so what is left is smaller still).
  double pad = 3.0 * (2 * s->n + 1);
  const double r = poleRadius(s);
  if (r > 0 && r < 1) pad = fmax(pad, ceil(log(1e-3) / log(r)));
  if (!(pad < (double)(n - 1))) return n - 1;
  return (size_t)pad;
}

// Run the cascade over w[0..n) in direction dir (+1 forward, -1 backward), starting from the
// steady state of the first value met: each section's direct-form-II-transposed state for a
// constant input u with output G u, G its DC gain.
static void sosRun(const aswsSos* s, double* w, size_t n, int dir) {
  double z1[ASWS_SOS_MAX], z2[ASWS_SOS_MAX];
  double u = dir > 0 ? w[0] : w[n - 1];
  for (int k = 0; k < s->n; k++) {
    const double* b = s->b[k];
    const double* a = s->a[k];
    const double den = 1 + a[1] + a[2];
    const double G = den != 0 ? (b[0] + b[1] + b[2]) / den : 0;
    const double y = G * u;
    z2[k] = b[2] * u - a[2] * y;
    z1[k] = b[1] * u - a[1] * y + z2[k];
    u = y;
  }
  for (size_t j = 0; j < n; j++) {
    const size_t i = dir > 0 ? j : n - 1 - j;
    double v = w[i];
    for (int k = 0; k < s->n; k++) {
      const double* b = s->b[k];
      const double* a = s->a[k];
      const double y = b[0] * v + z1[k];
      z1[k] = b[1] * v - a[1] * y + z2[k];
      z2[k] = b[2] * v - a[2] * y;
      v = y;
    }
    w[i] = v;
  }
}

void asws_filtfilt(const aswsSos* s, double* x, size_t n, double* work) {
  if (n < 2 || s->n == 0) return;
  const size_t pad = asws_filtfiltPad(s, n);
  double* w = work;
  // Odd reflection about the end values keeps the signal and its slope continuous there.
  for (size_t i = 0; i < pad; i++)
    w[i] = 2 * x[0] - x[pad - i];
  memcpy(w + pad, x, n * sizeof(double));
  for (size_t i = 0; i < pad; i++)
    w[pad + n + i] = 2 * x[n - 1] - x[n - 2 - i];
  const size_t N = n + 2 * pad;
  sosRun(s, w, N, +1);
  sosRun(s, w, N, -1);
  memcpy(x, w + pad, n * sizeof(double));
}

double asws_movingPeak(const double* x, size_t n, size_t w) {
  if (w < 1 || w > n) return (double)NAN;
  // A running sum, re-formed every 65536 samples so rounding cannot build up over hours.
  double sum = 0;
  for (size_t i = 0; i < w; i++)
    sum += x[i];
  double best = sum;
  for (size_t i = w; i < n; i++) {
    if ((i & 0xffff) == 0) {
      sum = 0;
      for (size_t j = i - w + 1; j <= i; j++)
        sum += x[j];
    } else {
      sum += x[i] - x[i - w];
    }
    if (sum > best) best = sum;
  }
  return best / (double)w;
}

double asws_interp(const double* t, const double* y, size_t n, double u) {
  if (n == 0 || !(u >= t[0]) || !(u <= t[n - 1])) return (double)NAN;
  if (n == 1) return y[0];
  size_t lo = 0, hi = n - 1;  // t[lo] <= u <= t[hi]
  while (hi - lo > 1) {
    const size_t mid = lo + (hi - lo) / 2;
    if (t[mid] <= u) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  const double f = (u - t[lo]) / (t[hi] - t[lo]);
  return y[lo] + f * (y[hi] - y[lo]);
}

// Normalized correlation of x[k] and y[k + L] over the pairs where both are numbers; NaN when
// fewer than 3 pairs or one side does not vary.
static double corrAt(const double* x, const double* y, size_t n, long L) {
  const long lo = L < 0 ? -L : 0, hi = L < 0 ? (long)n : (long)n - L;
  double sx = 0, sy = 0;
  long m = 0;
  for (long k = lo; k < hi; k++) {
    if (isnan(x[k]) || isnan(y[k + L])) continue;
    sx += x[k];
    sy += y[k + L];
    m++;
  }
  if (m < 3) return (double)NAN;
  const double mx = sx / (double)m, my = sy / (double)m;
  double sxy = 0, sxx = 0, syy = 0;
  for (long k = lo; k < hi; k++) {
    if (isnan(x[k]) || isnan(y[k + L])) continue;
    const double dx = x[k] - mx, dy = y[k + L] - my;
    sxy += dx * dy;
    sxx += dx * dx;
    syy += dy * dy;
  }
  if (!(sxx > 0) || !(syy > 0)) return (double)NAN;
  return sxy / sqrt(sxx * syy);
}

double asws_xcorrLag(const double* x, const double* y, size_t n, int maxlag, double* rmax) {
  if (maxlag < 0) maxlag = 0;
  if ((size_t)maxlag >= n) maxlag = n > 0 ? (int)n - 1 : 0;
  double best = (double)NAN;
  long bestL = 0;
  for (long L = -maxlag; L <= maxlag; L++) {
    const double r = corrAt(x, y, n, L);
    if (!isnan(r) && (isnan(best) || r > best)) {
      best = r;
      bestL = L;
    }
  }
  if (rmax) *rmax = best;
  if (isnan(best)) return (double)NAN;
  double lag = (double)bestL;
  if (bestL > -maxlag && bestL < maxlag) {
    const double rm = corrAt(x, y, n, bestL - 1), rp = corrAt(x, y, n, bestL + 1);
    const double den = rm - 2 * best + rp;
    if (!isnan(rm) && !isnan(rp) && den < 0) {
      const double d = 0.5 * (rm - rp) / den;
      if (fabs(d) <= 1) lag += d;
    }
  }
  return lag;
}
