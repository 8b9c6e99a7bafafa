// reach.c: reach envelope of the grip point from a deterministic sample of the joint space.
//
// docs/geometry.md ("Reach envelope"): a Halton sequence over the 7 sampled joint coordinates
// (reach.h), the grip point P of each sample by forward kinematics, the envelope of the points by
// the CGAL shim. No state; every function is a pure function of its arguments.
#include "reach.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armsweep_units.h"

// Halton bases per sampled coordinate: the smallest primes go to the coordinates that move P the
// most (shoulder flexion, adduction, elbow), where the low-discrepancy projections are best.
static const unsigned kBase[ASWG_REACH_NCOORD] = {2, 7, 3, 5, 17, 11, 13};

// Smallest envelope volume that counts as a reach set [m^3] (1 mm^3), and smallest thickness of
// the point set [m] (0.1 um, far above rounding, far below any arm's reach): below either the
// grip points lie on a surface or a line.
static const double kMinVolume = 1e-9;
static const double kMinThickness = 1e-7;

// Index into aswModel.alpha_min/alpha_max of each sampled coordinate.
static const int kAngle[ASWG_REACH_NCOORD] = {0, 1, 2, 3, 6, 7, 8};

// Radical inverse of i in base b: the i-th Halton coordinate, in [0, 1).
static double radicalInverse(uint64_t i, unsigned base) {
  const uint64_t b = base > 1 ? base : 2;
  const double inv = 1.0 / (double)b;
  double f = inv, r = 0;
  for (uint64_t k = i; k > 0; k /= b) {
    r += f * (double)(k % b);
    f *= inv;
  }
  return r;
}

void aswg_reachLimits(double* lo, double* hi, const aswModel* m, int k) {
  const int a = kAngle[(k >= 0 && k < ASWG_REACH_NCOORD) ? k : 0];
  if (lo) *lo = m->alpha_min[a];
  if (hi) *hi = m->alpha_max[a];
}

void aswg_reachCoords(double q[ASWG_REACH_NCOORD], const aswModel* m, size_t i) {
  // Point i + 1: the point of index 0 is the corner (every coordinate at its minimum).
  for (int k = 0; k < ASWG_REACH_NCOORD; k++) {
    const double lo = m->alpha_min[kAngle[k]], hi = m->alpha_max[kAngle[k]];
    const double u = radicalInverse((uint64_t)i + 1, kBase[k]);
    // Arcsine mapping for the shoulder and the elbow, uniform for the pronation and the wrist
    // (docs/geometry.md, "Reach envelope").
    q[k] = lo + (hi - lo) * (k < 4 ? 0.5 * (1 - cos(M_PI * u)) : u);
  }
}

void aswg_reachPose(aswPose* p, const double q[ASWG_REACH_NCOORD]) {
  asw_poseFromAngles(p, q, NULL, NULL);  // docs/model.md §5
}

// Grip point P of sample i (arm frame) [m].
static void samplePoint(double P[3], const aswModel* m, size_t i) {
  double q[ASWG_REACH_NCOORD];
  aswPose pose;
  aswBodies b;
  aswg_reachCoords(q, m, i);
  aswg_reachPose(&pose, q);
  asw_bodiesFromPose(m, &pose, &b);
  const double* R = b.R[ASW_HAND];
  const double* s = m->pP_p;
  for (int r = 0; r < 3; r++) {
    P[r] = b.pos[ASW_HAND][r] + R[3 * r] * s[0] + R[3 * r + 1] * s[1] + R[3 * r + 2] * s[2];
  }
}

aswStatus aswg_reachSample(double* pts, const aswModel* m, size_t n) {
  if (!pts || !m || n == 0) return ASW_ERR_INVALID;
  for (size_t i = 0; i < n; i++)
    samplePoint(pts + 3 * i, m, i);
  return ASW_OK;
}

// Number of distinct points among pts (n x 3), counting at most `cap` (exact comparison).
static int distinctPoints(const double* pts, size_t n, int cap) {
  int nd = 0;
  const double* rep[8] = {NULL};
  for (size_t i = 0; i < n && nd < cap && nd < 8; i++) {
    const double* p = pts + 3 * i;
    int seen = 0;
    for (int k = 0; k < nd && !seen; k++) {
      seen = rep[k][0] == p[0] && rep[k][1] == p[1] && rep[k][2] == p[2];
    }
    if (!seen) rep[nd++] = p;
  }
  return nd;
}

// Smallest eigenvalue of the symmetric 3x3 matrix A (row-major), closed form (trigonometric
// solution of the characteristic cubic).
static double minEigenSym3(const double A[9]) {
  const double p1 = A[1] * A[1] + A[2] * A[2] + A[5] * A[5];
  const double q = (A[0] + A[4] + A[8]) / 3;
  if (p1 == 0) return fmin(A[0], fmin(A[4], A[8]));
  const double p2 =
      (A[0] - q) * (A[0] - q) + (A[4] - q) * (A[4] - q) + (A[8] - q) * (A[8] - q) + 2 * p1;
  const double p = sqrt(p2 / 6);
  double B[9];
  for (int i = 0; i < 9; i++)
    B[i] = (A[i] - (i % 4 == 0 ? q : 0)) / p;
  const double detB = B[0] * (B[4] * B[8] - B[5] * B[7]) - B[1] * (B[3] * B[8] - B[5] * B[6]) +
                      B[2] * (B[3] * B[7] - B[4] * B[6]);
  const double r = fmax(-1.0, fmin(1.0, detB / 2));
  const double phi = acos(r) / 3;
  return q + 2 * p * cos(phi + 2 * M_PI / 3);  // the smallest of the three roots
}

// Thickness of the point set (n x 3) [m]: the standard deviation along its thinnest principal
// direction. Rounding-level thickness means the points lie on a plane or a line.
static double thickness(const double* pts, size_t n) {
  double c[3] = {0, 0, 0}, S[9] = {0};
  for (size_t i = 0; i < n; i++)
    for (int k = 0; k < 3; k++)
      c[k] += pts[3 * i + k] / (double)n;
  for (size_t i = 0; i < n; i++) {
    const double d[3] = {pts[3 * i] - c[0], pts[3 * i + 1] - c[1], pts[3 * i + 2] - c[2]};
    for (int r = 0; r < 3; r++)
      for (int k = 0; k < 3; k++)
        S[3 * r + k] += d[r] * d[k] / (double)n;
  }
  return sqrt(fmax(0.0, minEigenSym3(S)));
}

aswStatus aswg_reachEnvelope(aswgEnvelope** out, const aswModel* m, size_t n, int kind,
                             double alpha, aswError* err) {
  return aswg_reachEnvelopeSide(out, m, n, kind, alpha, ASW_RIGHT, err);
}

aswStatus aswg_reachEnvelopeSide(aswgEnvelope** out, const aswModel* m, size_t n, int kind,
                                 double alpha, aswSide side, aswError* err) {
  if (out) *out = NULL;
  if (!out || !m) {
    return asw_setError(err, ASW_ERR_INVALID, "aswg_reachEnvelope: error: NULL argument");
  }
  const char* name = m->name[0] ? m->name : "(unnamed)";
  if (kind != ASWG_HULL && kind != ASWG_ALPHA) {
    return asw_setError(
        err, ASW_ERR_INVALID,
        "aswg_reachEnvelope: error: model '%s': unknown envelope kind %d (ASWG_HULL or "
        "ASWG_ALPHA)",
        name, kind);
  }
  if (n < ASWG_REACH_MIN_SAMPLES || n > ASWG_REACH_MAX_SAMPLES) {
    return asw_setError(err, ASW_ERR_INVALID,
                        "aswg_reachEnvelope: error: model '%s': %zu samples (must be %d..%d)", name,
                        n, ASWG_REACH_MIN_SAMPLES, ASWG_REACH_MAX_SAMPLES);
  }
  // Limits: finite, min <= max (asw_checkModel requires min < max; equal is a zero range here).
  for (int k = 0; k < ASWG_REACH_NCOORD; k++) {
    const int a = kAngle[k];
    const double lo = m->alpha_min[a], hi = m->alpha_max[a];
    if (!isfinite(lo) || !isfinite(hi) || lo > hi) {
      return asw_setError(
          err, ASW_ERR_INVALID,
          "aswg_reachEnvelope: error: model '%s': alpha%d limits %.6g..%.6g deg (must be "
          "finite, min <= max)",
          name, a + 1, aswu_toDeg(lo), aswu_toDeg(hi));
    }
  }

  double* pts = malloc(sizeof(double) * 3 * n);
  if (!pts) return asw_setError(err, ASW_ERR_NOMEM, "aswg_reachEnvelope: error: out of memory");
  aswg_reachSample(pts, m, n);
  if (side == ASW_LEFT) {
    for (size_t i = 0; i < n; i++)
      asw_mirrorPoint(pts + 3 * i, pts + 3 * i);
  }

  // Fewer than 4 distinct grip points: the limits leave nothing with a volume.
  const int nd = distinctPoints(pts, n, 4);
  if (nd < 4) {
    free(pts);
    return asw_setError(
        err, ASW_ERR_RANGE,
        "aswg_reachEnvelope: error: model '%s': the joint limits leave %d distinct grip "
        "point%s in %zu samples: the reach envelope is empty (the ranges of alpha1-4 and "
        "alpha7-9 are zero)",
        name, nd, nd == 1 ? "" : "s", n);
  }

  // Points on a plane or a line up to rounding (e.g. only the elbow moves): no volume, and
  // input that CGAL's exact predicates see as barely non-degenerate, which its constructions do
  // not always survive.
  const double th = thickness(pts, n);
  if (th < kMinThickness) {
    free(pts);
    return asw_setError(
        err, ASW_ERR_RANGE,
        "aswg_reachEnvelope: error: model '%s': the joint limits leave a reach set "
        "without volume (the %zu grip points lie on a plane or a line, thickness %.2g m: "
        "give more joint coordinates a range)",
        name, n, th);
  }

  aswError e2;
  memset(&e2, 0, sizeof(e2));
  aswStatus st = aswg_envelopeBuild(out, pts, n, kind, alpha, &e2);
  free(pts);
  if (st == ASW_OK) {
    // Points on one plane or line up to rounding (e.g. only the elbow moves) pass the exact
    // coplanarity test but enclose nothing: below kMinVolume there is no reach set to speak of.
    const double v = aswg_envelopeVolume(*out);
    if (v >= kMinVolume) return ASW_OK;
    aswg_envelopeFree(*out);
    *out = NULL;
    return asw_setError(
        err, ASW_ERR_RANGE,
        "aswg_reachEnvelope: error: model '%s': the joint limits leave a reach set "
        "without volume (%.3g mm^3: the grip points lie on a surface or a line; give "
        "more joint coordinates a range)",
        name, v * 1e9);
  }
  if (st == ASW_ERR_INVALID) {
    // The points are finite and at least 4 distinct: the shim refused them for lying on one
    // plane or line. Too few coordinates have a range for the reach set to have a volume.
    return asw_setError(err, ASW_ERR_RANGE,
                        "aswg_reachEnvelope: error: model '%s': the joint limits leave a reach set "
                        "without volume (%s)",
                        name, e2.msg);
  }
  if (st == ASW_ERR_NUMERIC) {
    return asw_setError(
        err, st, "aswg_reachEnvelope: error: model '%s': %s; use a larger alpha, or more samples",
        name, e2.msg);
  }
  if (err) *err = e2;
  return st;
}

int aswg_profileFrameCount(const aswProfile* p, double rate) {
  if (!p || !(rate > 0) || !isfinite(rate) || !(p->duration >= 0) || !isfinite(p->duration)) {
    return 0;
  }
  const double nf = floor(p->duration * rate + 1e-9) + 1;
  return nf > 1e8 ? 0 : (int)nf;
}

double aswg_reachDefaultMargin(const aswModel* m) {
  if (!m) return 0;
  double len = 0;
  const double* seg[3][2] = {{m->pO_h, m->pA_h}, {m->pA_r, m->pD_r}, {m->pD_p, m->pP_p}};
  for (int k = 0; k < 3; k++) {
    double s2 = 0;
    for (int i = 0; i < 3; i++) {
      const double d = seg[k][1][i] - seg[k][0][i];
      s2 += d * d;
    }
    len += sqrt(s2);
  }
  return ASWG_REACH_DEFAULT_MARGIN * len;
}

aswStatus aswg_knobPathShare(double* share, int* first_out_frame, const aswgEnvelope* e,
                             const aswCockpit* c, const aswProfile* p, double rate, double margin) {
  if (share) *share = 0;
  if (first_out_frame) *first_out_frame = -1;
  const int nf = aswg_profileFrameCount(p, rate);
  if (!e || !c || nf <= 0 || !(margin >= 0) || !isfinite(margin)) return ASW_ERR_INVALID;
  int inside = 0, first = -1;
  for (int i = 0; i < nf; i++) {
    double th, dth, ddth, P[3];
    asw_profileEval(p, p->t_start + i / rate, &th, &dth, &ddth);
    asw_knobPose(c, th, P, NULL, NULL, NULL, NULL);
    const int in = aswg_envelopeInside(e, P) == 1 ||
                   (margin > 0 && aswg_envelopeDistance(e, P, NULL) <= margin);
    if (in) {
      inside++;
    } else if (first < 0) {
      first = i;
    }
  }
  if (share) *share = (double)inside / nf;
  if (first_out_frame) *first_out_frame = first;
  return ASW_OK;
}
