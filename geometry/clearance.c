// clearance.c: the arm's segments as capsules and their clearance to the cockpit parts.
//
// docs/geometry.md ("Arm clearance"). The handle holds three merged meshes built at creation:
// every part (humerus), the FIXED parts (every segment) and the GRIPPED parts (humerus, and the
// forearm outside the wrist zone). Queries only read them.
#include "clearance.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armsweep_units.h"

struct aswgClearance_ {
  aswgMesh* all;      // every part: humerus
  aswgMesh* fixed;    // FIXED parts: ulna, radius, hand (NULL when there is none)
  aswgMesh* gripped;  // GRIPPED parts: ulna and radius clipped at the wrist zone (NULL if none)
};

void aswg_armShapeDefault(aswgArmShape* s, const aswModel* m) {
  // docs/geometry.md, "Capsule radii": reference-subject values scaled by the stature ratio.
  const double k = (m && m->stature > 0) ? m->stature / ASWG_ARM_REF_STATURE : 1.0;
  s->radius[ASW_HUMERUS] = ASWG_ARM_RADIUS_HUMERUS * k;
  s->radius[ASW_ULNA] = ASWG_ARM_RADIUS_FOREARM * k;
  s->radius[ASW_RADIUS] = ASWG_ARM_RADIUS_FOREARM * k;
  s->radius[ASW_HAND] = ASWG_ARM_RADIUS_HAND * k;
  s->hand_extension = ASWG_ARM_HAND_EXTENSION * k;
}

// point = pos + R s (body point to the arm frame)
static void bodyPoint(double out[3], const aswBodies* b, int body, const double s[3]) {
  const double* R = b->R[body];
  for (int r = 0; r < 3; r++) {
    out[r] = b->pos[body][r] + R[3 * r] * s[0] + R[3 * r + 1] * s[1] + R[3 * r + 2] * s[2];
  }
}

void aswg_armCapsules(double a[ASWG_NSEGMENT][3], double e[ASWG_NSEGMENT][3], const aswModel* m,
                      const aswgArmShape* s, const aswBodies* b, aswSide side) {
  double O[3], A[3], B[3], C[3], D[3], P[3];
  bodyPoint(O, b, ASW_HUMERUS, m->pO_h);
  bodyPoint(A, b, ASW_HUMERUS, m->pA_h);
  bodyPoint(B, b, ASW_HUMERUS, m->pB_h);
  bodyPoint(C, b, ASW_RADIUS, m->pC_r);
  bodyPoint(D, b, ASW_RADIUS, m->pD_r);
  bodyPoint(P, b, ASW_HAND, m->pP_p);

  // Hand tip: P continued along D -> P by the extension.
  double dp[3] = {P[0] - D[0], P[1] - D[1], P[2] - D[2]};
  const double len = sqrt(dp[0] * dp[0] + dp[1] * dp[1] + dp[2] * dp[2]);
  const double f = len > 0 ? s->hand_extension / len : 0;
  for (int i = 0; i < 3; i++) {
    a[ASW_HUMERUS][i] = O[i];
    e[ASW_HUMERUS][i] = 0.5 * (A[i] + B[i]);
    a[ASW_ULNA][i] = B[i];
    e[ASW_ULNA][i] = C[i];
    a[ASW_RADIUS][i] = A[i];
    e[ASW_RADIUS][i] = D[i];
    a[ASW_HAND][i] = D[i];
    e[ASW_HAND][i] = P[i] + f * dp[i];
  }
  if (side == ASW_LEFT) {
    for (int k = 0; k < ASWG_NSEGMENT; k++) {
      asw_mirrorPoint(a[k], a[k]);
      asw_mirrorPoint(e[k], e[k]);
    }
  }
}

aswStatus aswg_clearanceCreate(aswgClearance** out, const aswgPart* parts, size_t nparts,
                               aswError* err) {
  if (out) *out = NULL;
  if (!out || !parts || nparts == 0) {
    return asw_setError(err, ASW_ERR_INVALID,
                        "aswg_clearanceCreate: error: no cockpit parts given");
  }
  size_t nfixed = 0, ngripped = 0;
  for (size_t i = 0; i < nparts; i++) {
    const char* nm = parts[i].name ? parts[i].name : "";
    if (!parts[i].mesh) {
      return asw_setError(err, ASW_ERR_INVALID,
                          "aswg_clearanceCreate: error: part %zu '%s' has no mesh", i, nm);
    }
    if (parts[i].role != ASWG_PART_FIXED && parts[i].role != ASWG_PART_GRIPPED) {
      return asw_setError(
          err, ASW_ERR_INVALID,
          "aswg_clearanceCreate: error: part %zu '%s': unknown role %d (ASWG_PART_FIXED "
          "or ASWG_PART_GRIPPED)",
          i, nm, parts[i].role);
    }
    if (parts[i].role == ASWG_PART_FIXED) nfixed++;
    if (parts[i].role == ASWG_PART_GRIPPED) ngripped++;
  }

  aswgClearance* c = calloc(1, sizeof(*c));
  const aswgMesh** list = malloc(sizeof(const aswgMesh*) * nparts);
  if (!c || !list) {
    free(c);
    free(list);
    return asw_setError(err, ASW_ERR_NOMEM, "aswg_clearanceCreate: error: out of memory");
  }
  for (size_t i = 0; i < nparts; i++)
    list[i] = parts[i].mesh;
  aswStatus st = aswg_meshMerge(&c->all, list, nparts, err);
  for (int role = ASWG_PART_FIXED; role <= ASWG_PART_GRIPPED && st == ASW_OK; role++) {
    const size_t want = role == ASWG_PART_FIXED ? nfixed : ngripped;
    if (want == 0) continue;
    size_t k = 0;
    for (size_t i = 0; i < nparts; i++) {
      if (parts[i].role == role) list[k++] = parts[i].mesh;
    }
    st = aswg_meshMerge(role == ASWG_PART_FIXED ? &c->fixed : &c->gripped, list, want, err);
  }
  free(list);
  if (st != ASW_OK) {
    aswg_clearanceFree(c);
    return st;
  }
  *out = c;
  return ASW_OK;
}

void aswg_clearanceFree(aswgClearance* c) {
  if (!c) return;
  aswg_meshFree(c->all);
  aswg_meshFree(c->fixed);
  aswg_meshFree(c->gripped);
  free(c);
}

size_t aswg_clearanceTriangleCount(const aswgClearance* c, int segment) {
  if (!c || segment < 0 || segment >= ASWG_NSEGMENT) return 0;
  if (segment == ASW_HUMERUS) return aswg_meshTriangleCount(c->all);
  size_t n = c->fixed ? aswg_meshTriangleCount(c->fixed) : 0;
  if (segment != ASW_HAND && c->gripped) n += aswg_meshTriangleCount(c->gripped);
  return n;
}

// The end of the axis a -> e clipped at the wrist zone, the ball of radius r around the wrist
// centre D: the last point of the axis before it enters the ball (a itself when a is inside).
static void clipAtWrist(double out[3], const double a[3], const double e[3], const double D[3],
                        double r) {
  double u[3], w[3];
  for (int i = 0; i < 3; i++) {
    u[i] = e[i] - a[i];
    w[i] = a[i] - D[i];
  }
  const double A = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
  const double B = 2 * (u[0] * w[0] + u[1] * w[1] + u[2] * w[2]);
  const double C = w[0] * w[0] + w[1] * w[1] + w[2] * w[2] - r * r;
  double t = 1;  // the axis never enters the ball: keep it whole
  const double disc = B * B - 4 * A * C;
  if (C <= 0) {
    t = 0;  // a is in the ball already
  } else if (A > 0 && disc > 0) {
    const double t1 = (-B - sqrt(disc)) / (2 * A);  // first crossing of the sphere
    if (t1 >= 0 && t1 < 1) t = t1;
  }
  for (int i = 0; i < 3; i++)
    out[i] = a[i] + t * u[i];
}

// Capsule clearance against mesh (NULL: +INFINITY, nothing to check), kept as a running minimum.
static aswStatus minCapsule(double* d, const aswgMesh* mesh, const double a[3], const double e[3],
                            double r) {
  if (!mesh) return ASW_OK;
  double x;
  aswStatus st = aswg_meshCapsuleDistance(mesh, a, e, r, &x, NULL);
  if (st == ASW_OK && x < *d) *d = x;
  return st;
}

aswStatus aswg_clearanceEval(double dist[ASWG_NSEGMENT], int* interference, const aswgClearance* c,
                             const aswModel* m, const aswgArmShape* s, const aswBodies* b,
                             aswSide side) {
  if (interference) *interference = 0;
  if (!dist || !c || !m || !s || !b) return ASW_ERR_INVALID;
  double a[ASWG_NSEGMENT][3], e[ASWG_NSEGMENT][3];
  aswg_armCapsules(a, e, m, s, b, side);
  for (int k = 0; k < ASWG_NSEGMENT; k++)
    dist[k] = (double)INFINITY;

  // Humerus: every part. Hand: FIXED parts only (it holds the rim).
  aswStatus st = minCapsule(&dist[ASW_HUMERUS], c->all, a[ASW_HUMERUS], e[ASW_HUMERUS],
                            s->radius[ASW_HUMERUS]);
  if (st == ASW_OK) {
    st = minCapsule(&dist[ASW_HAND], c->fixed, a[ASW_HAND], e[ASW_HAND], s->radius[ASW_HAND]);
  }
  // Forearm: the whole capsule against FIXED parts; against GRIPPED parts only the part of the
  // axis outside the wrist zone (the hand capsule's ball around D, which belongs to the grip).
  const double* D = a[ASW_HAND];
  const int fore[2] = {ASW_ULNA, ASW_RADIUS};
  for (int j = 0; j < 2 && st == ASW_OK; j++) {
    const int k = fore[j];
    st = minCapsule(&dist[k], c->fixed, a[k], e[k], s->radius[k]);
    if (st == ASW_OK && c->gripped) {
      double end[3];
      clipAtWrist(end, a[k], e[k], D, s->radius[ASW_HAND]);
      st = minCapsule(&dist[k], c->gripped, a[k], end, s->radius[k]);
    }
  }
  if (st != ASW_OK) {
    for (int k = 0; k < ASWG_NSEGMENT; k++)
      dist[k] = (double)NAN;
    return st;  // non-finite pose or negative radius
  }
  int hit = 0;
  for (int k = 0; k < ASWG_NSEGMENT; k++)
    hit |= dist[k] < 0;
  if (interference) *interference = hit;
  return ASW_OK;
}

aswStatus aswg_rimMesh(aswgMesh** out, const aswCockpit* c, double tube, aswError* err) {
  if (out) *out = NULL;
  if (!out || !c) return asw_setError(err, ASW_ERR_INVALID, "aswg_rimMesh: error: NULL argument");
  // docs/cockpit.md: the wheel axis n = (-cos tilt, 0, sin tilt), cockpit frame.
  const double axis[3] = {-cos(c->tilt), 0, sin(c->tilt)};
  return aswg_meshTorus(out, c->center, axis, c->radius, tube, ASWG_RIM_NU, ASWG_RIM_NV, err);
}

//------------------------------------------------------------------------------------------------
// The rim as an exact torus.

aswStatus aswg_rimTorus(aswgTorus* t, const aswCockpit* c, double tube, aswError* err) {
  if (!t || !c) return asw_setError(err, ASW_ERR_INVALID, "aswg_rimTorus: error: NULL argument");
  if (!isfinite(c->radius) || !isfinite(c->tilt) || !isfinite(tube) || !isfinite(c->center[0]) ||
      !isfinite(c->center[1]) || !isfinite(c->center[2])) {
    return asw_setError(err, ASW_ERR_INVALID, "aswg_rimTorus: error: non-finite wheel geometry");
  }
  if (!(tube > 0 && tube < c->radius)) {
    return asw_setError(err, ASW_ERR_INVALID,
                        "aswg_rimTorus: error: rim tube radius %g mm must be > 0 and below the rim "
                        "radius %g mm",
                        aswu_toMm(tube), aswu_toMm(c->radius));
  }
  for (int i = 0; i < 3; i++)
    t->center[i] = c->center[i];
  // docs/cockpit.md: the wheel axis n = (-cos tilt, 0, sin tilt), as aswg_rimMesh.
  t->axis[0] = -cos(c->tilt);
  t->axis[1] = 0;
  t->axis[2] = sin(c->tilt);
  t->R = c->radius;
  t->r = tube;
  return ASW_OK;
}

// The point a + s d against the torus's core circle: with w = a - centre, the squared distance
// from the axis is q(s) = q0 + q1 s + q2 s^2 and the height along it z(s) = z0 + z1 s, so the
// squared distance to the circle is g(s) = (sqrt(q) - R)^2 + z^2.
typedef struct {
  double q0, q1, q2, z0, z1, R;
} CoreLine;

// g(s) and, when g1 is not NULL, g'(s) and g''(s).
static double coreDist2(const CoreLine* L, double s, double* g1, double* g2) {
  double q = (L->q2 * s + L->q1) * s + L->q0;
  if (q < 0) q = 0;  // rounding
  const double rho = sqrt(q), z = L->z0 + L->z1 * s, e = rho - L->R;
  if (g1) {
    // rho' = q' / (2 rho), rho'' = q'' / (2 rho) - q'^2 / (4 rho^3); on the axis itself (rho = 0,
    // where g has a ridge, never a minimum for R > 0) the rho terms are dropped.
    const double dq = 2 * L->q2 * s + L->q1;
    double r1 = 0, r2 = 0;
    if (rho > 1e-12 * L->R) {
      r1 = dq / (2 * rho);
      r2 = (2 * L->q2 - 2 * r1 * r1) / (2 * rho);
    }
    *g1 = 2 * e * r1 + 2 * z * L->z1;
    *g2 = 2 * r1 * r1 + 2 * e * r2 + 2 * L->z1 * L->z1;
  }
  return e * e + z * z;
}

// Minimum of g over [lo, hi] near s0: Newton on g' = 0, kept inside a bracket that shrinks with
// the sign of g' (bisection when a Newton step leaves it or the curvature is not positive).
static double refineMin(const CoreLine* L, double s0, double lo, double hi, double* gmin) {
  double s = s0;
  for (int it = 0; it < 60; it++) {
    double g1, g2;
    coreDist2(L, s, &g1, &g2);
    if (g1 == 0) break;
    if (g1 > 0) {
      hi = s;
    } else {
      lo = s;
    }
    double sn = g2 > 0 ? s - g1 / g2 : 0.5 * (lo + hi);
    if (!(sn > lo && sn < hi)) sn = 0.5 * (lo + hi);
    if (fabs(sn - s) <= 1e-15) {
      s = sn;
      break;
    }
    s = sn;
  }
  *gmin = coreDist2(L, s, NULL, NULL);
  return s;
}

double aswg_torusCapsuleClearance(const aswgTorus* t, const double a[3], const double b[3],
                                  double radius) {
  if (!t || !a || !b) return (double)NAN;
  const double* n = t->axis;
  double u0[3], d[3];
  for (int i = 0; i < 3; i++) {
    u0[i] = a[i] - t->center[i];
    d[i] = b[i] - a[i];
  }
  CoreLine L;
  L.z0 = u0[0] * n[0] + u0[1] * n[1] + u0[2] * n[2];
  L.z1 = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
  double up[3], dp[3];
  for (int i = 0; i < 3; i++) {
    up[i] = u0[i] - L.z0 * n[i];
    dp[i] = d[i] - L.z1 * n[i];
  }
  L.q0 = up[0] * up[0] + up[1] * up[1] + up[2] * up[2];
  L.q1 = 2 * (up[0] * dp[0] + up[1] * dp[1] + up[2] * dp[2]);
  L.q2 = dp[0] * dp[0] + dp[1] * dp[1] + dp[2] * dp[2];
  L.R = t->R;
  if (!isfinite(L.q0 + L.q1 + L.q2 + L.z0 + L.z1 + radius)) return (double)NAN;

  // Why a grid and then Newton: g = |w|^2 + R^2 - 2 R |w_perp| is a convex quadratic minus a
  // convex function, so it can have two separate minima (a segment across the wheel passes
  // the rim twice) but its curvature never exceeds that of the quadratic, 2 |d|^2: between
  // grid points 1/N apart no basin can hide below the grid by more than |d|^2 / (4 N^2), and
  // each grid minimum is refined to rounding within its two neighbouring cells.
  enum { N = 32 };

  double g[N + 1];
  for (int i = 0; i <= N; i++)
    g[i] = coreDist2(&L, (double)i / N, NULL, NULL);
  double best = g[0];
  for (int i = 0; i <= N; i++) {
    if (g[i] < best) best = g[i];
    const int left = i == 0 || g[i] < g[i - 1], right = i == N || g[i] <= g[i + 1];
    if (!(left && right) || L.q2 + L.z1 * L.z1 == 0) continue;  // not a grid minimum, or a ball
    double gm;
    refineMin(&L, (double)i / N, i > 0 ? (double)(i - 1) / N : 0, i < N ? (double)(i + 1) / N : 1,
              &gm);
    if (gm < best) best = gm;
  }
  return sqrt(best) - t->r - radius;
}

aswStatus aswg_rimClearanceEval(double dist[ASWG_NSEGMENT], int* interference, const aswgTorus* t,
                                const aswModel* m, const aswgArmShape* s, const aswBodies* b,
                                aswSide side) {
  if (interference) *interference = 0;
  if (!dist || !t || !m || !s || !b) return ASW_ERR_INVALID;
  double a[ASWG_NSEGMENT][3], e[ASWG_NSEGMENT][3];
  aswg_armCapsules(a, e, m, s, b, side);
  dist[ASW_HAND] = (double)INFINITY;  // the hand holds the rim
  dist[ASW_HUMERUS] =
      aswg_torusCapsuleClearance(t, a[ASW_HUMERUS], e[ASW_HUMERUS], s->radius[ASW_HUMERUS]);
  const double* D = a[ASW_HAND];
  const int fore[2] = {ASW_ULNA, ASW_RADIUS};
  for (int j = 0; j < 2; j++) {
    const int k = fore[j];
    double end[3];
    clipAtWrist(end, a[k], e[k], D, s->radius[ASW_HAND]);
    dist[k] = aswg_torusCapsuleClearance(t, a[k], end, s->radius[k]);
  }
  int hit = 0, bad = 0;
  for (int k = 0; k < ASWG_NSEGMENT; k++) {
    hit |= dist[k] < 0;
    bad |= isnan(dist[k]) || s->radius[k] < 0;
  }
  if (bad) {
    for (int k = 0; k < ASWG_NSEGMENT; k++)
      dist[k] = (double)NAN;
    return ASW_ERR_INVALID;  // non-finite pose or negative radius
  }
  if (interference) *interference = hit;
  return ASW_OK;
}
