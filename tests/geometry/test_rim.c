// test_rim.c: the rim as an exact torus (aswg_rimTorus, aswg_torusCapsuleClearance,
// aswg_rimClearanceEval), checked against closed-form cases, a brute-force minimization along
// the segment, and a finely tessellated torus through the CGAL mesh query.
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armsweep.h"
#include "aswg.h"
#include "clearance.h"

static const double kPi = 3.14159265358979323846;

// Deterministic uniform numbers in [0, 1) (64-bit LCG, top 53 bits).
static double urand(unsigned long long* s) {
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*s >> 11) / 9007199254740992.0;
}

// The default wheel's rim (docs/cockpit.md).
static aswgTorus defaultRim(void) {
  aswCockpit c;
  asw_defaultCockpit(&c);
  aswgTorus t;
  aswError err;
  cr_assert_eq(aswg_rimTorus(&t, &c, ASWG_RIM_TUBE, &err), ASW_OK, "%s", err.msg);
  return t;
}

// Distance from p to the core circle of t, directly from the definition.
static double coreDistance(const aswgTorus* t, const double p[3]) {
  double w[3], z = 0;
  for (int i = 0; i < 3; i++) {
    w[i] = p[i] - t->center[i];
    z += w[i] * t->axis[i];
  }
  double rho2 = 0;
  for (int i = 0; i < 3; i++) {
    double c = w[i] - z * t->axis[i];
    rho2 += c * c;
  }
  double e = sqrt(rho2) - t->R;
  return sqrt(e * e + z * z);
}

// A point at height z along the axis and distance rho from it, towards unit u (u . axis = 0).
static void torusPoint(double p[3], const aswgTorus* t, const double u[3], double rho, double z) {
  for (int i = 0; i < 3; i++)
    p[i] = t->center[i] + rho * u[i] + z * t->axis[i];
}

// A unit vector perpendicular to the axis, at angle phi about it.
static void radial(double u[3], const aswgTorus* t, double phi) {
  // e1 = axis x Y (the axis has no Y component), e2 = axis x e1.
  const double* n = t->axis;
  double e1[3] = {-n[2], 0, n[0]}, e2[3];
  double l = sqrt(e1[0] * e1[0] + e1[2] * e1[2]);
  for (int i = 0; i < 3; i++)
    e1[i] /= l;
  e2[0] = n[1] * e1[2] - n[2] * e1[1];
  e2[1] = n[2] * e1[0] - n[0] * e1[2];
  e2[2] = n[0] * e1[1] - n[1] * e1[0];
  for (int i = 0; i < 3; i++)
    u[i] = cos(phi) * e1[i] + sin(phi) * e2[i];
}

Test(rim, closed_form_cases) {
  const aswgTorus t = defaultRim();
  const double R = t.R, r = t.r, rad = 0.02;
  double u[3], v[3], a[3], b[3];
  radial(u, &t, 0.3);
  radial(v, &t, 0.3 + kPi / 2);
  // Along the axis from -0.5 to +0.5 m: nearest at the centre, sqrt(R^2) away from the circle.
  torusPoint(a, &t, u, 0, -0.5);
  torusPoint(b, &t, u, 0, 0.5);
  double d = aswg_torusCapsuleClearance(&t, a, b, rad);
  cr_assert(fabs(d - (R - r - rad)) < 1e-15, "axis segment: %.17g", d);
  // A ball 5 cm above the core circle: 5 cm - r - radius.
  torusPoint(a, &t, u, R, 0.05);
  d = aswg_torusCapsuleClearance(&t, a, a, rad);
  cr_assert(fabs(d - (0.05 - r - rad)) < 1e-15, "ball: %.17g", d);
  // A segment through the core circle: -r - radius exactly (to rounding).
  torusPoint(a, &t, u, R - 0.1, -0.02);
  torusPoint(b, &t, u, R + 0.1, 0.02);
  d = aswg_torusCapsuleClearance(&t, a, b, rad);
  cr_assert(fabs(d + r + rad) < 1e-15, "through the core: %.17g", d);
  // A chord of the wheel plane, parallel to v, at distance R + 0.04 from the axis: it touches
  // the circle's neighbourhood once, 0.04 m from it.
  for (int i = 0; i < 3; i++) {
    a[i] = t.center[i] + (R + 0.04) * u[i] - 0.3 * v[i];
    b[i] = t.center[i] + (R + 0.04) * u[i] + 0.3 * v[i];
  }
  d = aswg_torusCapsuleClearance(&t, a, b, rad);
  cr_assert(fabs(d - (0.04 - r - rad)) < 1e-15, "tangent chord: %.17g", d);
  // A chord across the wheel 3 cm above its plane, through the axis: two minima (one at each
  // side of the rim), both 3 cm from the circle.
  for (int i = 0; i < 3; i++) {
    a[i] = t.center[i] - 0.4 * u[i] + 0.03 * t.axis[i];
    b[i] = t.center[i] + 0.3 * u[i] + 0.03 * t.axis[i];
  }
  d = aswg_torusCapsuleClearance(&t, a, b, 0);
  cr_assert(fabs(d - (0.03 - r)) < 1e-15, "chord across the wheel: %.17g", d);
  // The same chord stopping short of the rim on the far side: only the near minimum counts.
  for (int i = 0; i < 3; i++)
    b[i] = t.center[i] + 0.1 * u[i] + 0.03 * t.axis[i];
  d = aswg_torusCapsuleClearance(&t, a, b, 0);
  cr_assert(fabs(d - (0.03 - r)) < 1e-15, "chord to the centre: %.17g", d);
  // Non-finite input: NaN, never a number.
  a[0] = (double)NAN;
  cr_assert(isnan(aswg_torusCapsuleClearance(&t, a, b, rad)));
  cr_assert(isnan(aswg_torusCapsuleClearance(NULL, b, b, rad)));
}

// Against a brute-force minimum over 20 001 points of each segment, for 2000 random segments
// around the rim (lengths up to 0.4 m, some across the wheel, some through the tube).
Test(rim, brute_force_minimum) {
  const aswgTorus t = defaultRim();
  unsigned long long seed = 12345;
  double worst = 0, below = 0;
  for (int it = 0; it < 2000; it++) {
    double a[3], b[3];
    for (int i = 0; i < 3; i++) {
      a[i] = t.center[i] + 0.6 * (urand(&seed) - 0.5);
      b[i] = a[i] + 0.4 * (urand(&seed) - 0.5);
    }
    const double d = aswg_torusCapsuleClearance(&t, a, b, 0) + t.r;
    double bf = INFINITY;

    enum { M = 20000 };

    for (int j = 0; j <= M; j++) {
      double p[3], s = (double)j / M;
      for (int i = 0; i < 3; i++)
        p[i] = a[i] + s * (b[i] - a[i]);
      bf = fmin(bf, coreDistance(&t, p));
    }
    // The brute force is an upper bound; between its samples (at most 0.4 * sqrt(3) / M apart)
    // the distance can dip below it by at most half a sample spacing.
    worst = fmax(worst, d - bf);
    below = fmax(below, bf - d);
  }
  cr_log_info("torus vs brute force on 2000 segments: at most %.2e above, %.2e below", worst,
              below);
  cr_assert(worst < 1e-14, "above the brute-force minimum by %.3e m", worst);
  cr_assert(below < 0.4 * sqrt(3.0) / 20000, "below it by %.3e m", below);
}

// Against the CGAL distance to a fine tessellation (720 x 90): for segments clear of the rim the
// two agree to within the facets' departure from the torus, (R + r)(1 - cos(pi / nu)) +
// r (1 - cos(pi / nv)) = 1.1e-5 m (either way: on the inner, saddle-shaped side of the tube a
// facet bulges out of the solid).
Test(rim, fine_mesh_agrees, .timeout = 120) {
  const aswgTorus t = defaultRim();
  aswgMesh* mesh = NULL;
  aswError err;

  enum { NU = 720, NV = 90 };

  cr_assert_eq(aswg_meshTorus(&mesh, t.center, t.axis, t.R, t.r, NU, NV, &err), ASW_OK, "%s",
               err.msg);
  const double dev = (t.R + t.r) * (1 - cos(kPi / NU)) + t.r * (1 - cos(kPi / NV));
  unsigned long long seed = 777;
  double lo = INFINITY, hi = -INFINITY;
  int n = 0;
  while (n < 300) {
    double a[3], b[3];
    for (int i = 0; i < 3; i++) {
      a[i] = t.center[i] + 0.6 * (urand(&seed) - 0.5);
      b[i] = a[i] + 0.3 * (urand(&seed) - 0.5);
    }
    const double d = aswg_torusCapsuleClearance(&t, a, b, 0.01);
    if (!(d > 1e-3)) continue;  // crossing or touching the rim: the mesh query is unsigned
    double dm;
    cr_assert_eq(aswg_meshCapsuleDistance(mesh, a, b, 0.01, &dm, NULL), ASW_OK);
    lo = fmin(lo, dm - d);
    hi = fmax(hi, dm - d);
    n++;
  }
  aswg_meshFree(mesh);
  cr_log_info(
      "mesh (720 x 90) minus exact torus clearance on 300 segments: %.2e .. %.2e m "
      "(facet deviation %.2e)",
      lo, hi, dev);
  cr_assert(lo > -dev * (1 + 1e-9), "the mesh is nearer than the torus by %.3e m", -lo);
  cr_assert(hi < dev * (1 + 1e-9), "the mesh is farther by %.3e m (deviation %.3e)", hi, dev);
}

// The per-segment rule of a gripped part, on the default turn: the same as the shipped 96 x 12
// rim mesh as a GRIPPED part, to within that mesh's facet deviation (0.6 mm), hand excluded.
Test(rim, default_turn_matches_rim_mesh, .timeout = 120) {
  aswModel m;
  aswError err;
  const char* root = getenv("ASW_ROOT");
  char path[1024];
  snprintf(path, sizeof(path), "%s/engine/models/paper.yaml", root && *root ? root : ".");
  cr_assert_eq(asw_loadModel(&m, path, &err), ASW_OK, "%s", err.msg);
  aswCockpit c;
  asw_defaultCockpit(&c);
  aswgTorus t;
  cr_assert_eq(aswg_rimTorus(&t, &c, ASWG_RIM_TUBE, &err), ASW_OK);
  aswgMesh* rm = NULL;
  cr_assert_eq(aswg_rimMesh(&rm, &c, ASWG_RIM_TUBE, &err), ASW_OK, "%s", err.msg);
  aswgPart part = {rm, "rim", ASWG_PART_GRIPPED};
  aswgClearance* cl = NULL;
  cr_assert_eq(aswg_clearanceCreate(&cl, &part, 1, &err), ASW_OK, "%s", err.msg);
  const double dev =
      (t.R + t.r) * (1 - cos(kPi / ASWG_RIM_NU)) + t.r * (1 - cos(kPi / ASWG_RIM_NV));
  aswgArmShape s;
  aswg_armShapeDefault(&s, &m);
  aswProfile p;
  asw_profileMinJerk(&p, 0, kPi, 8);
  aswData* d = asw_makeData(&m);
  double worst = 0, mn[4] = {INFINITY, INFINITY, INFINITY, INFINITY};
  for (int i = 0; i <= 800; i += 4) {
    double th;
    asw_profileEval(&p, i / 100.0, &th, NULL, NULL);
    aswFrame f;
    cr_assert_eq(asw_solvePosture(&m, d, NULL, &c, th, &f), ASW_OK);
    double de[4], dm[4];
    int he = -1, hm = -1;
    cr_assert_eq(aswg_rimClearanceEval(de, &he, &t, &m, &s, &f.bodies, ASW_RIGHT), ASW_OK);
    cr_assert_eq(aswg_clearanceEval(dm, &hm, cl, &m, &s, &f.bodies, ASW_RIGHT), ASW_OK);
    cr_assert(isinf(de[ASW_HAND]) && isinf(dm[ASW_HAND]), "the hand is not checked");
    for (int k = 0; k < 3; k++) {
      worst = fmax(worst, fabs(de[k] - dm[k]));
      mn[k] = fmin(mn[k], de[k]);
    }
    cr_assert_eq(he, 0, "frame %d: the exact rim interferes", i);
  }
  asw_freeData(d);
  aswg_clearanceFree(cl);
  aswg_meshFree(rm);
  cr_log_info(
      "default turn, exact rim vs 96 x 12 mesh: max difference %.3e m (facet deviation "
      "%.3e m); min clearance humerus %.1f, ulna %.1f, radius %.1f mm",
      worst, dev, 1e3 * mn[0], 1e3 * mn[1], 1e3 * mn[2]);
  cr_assert(worst <= dev * (1 + 1e-9), "exact and mesh rim differ by %.3e m", worst);
  // Bad input: a tube as wide as the rim, NULL, non-finite poses.
  cr_assert_eq(aswg_rimTorus(&t, &c, c.radius, &err), ASW_ERR_INVALID);
  cr_assert(strstr(err.msg, "tube") != NULL, "%s", err.msg);
  cr_assert_eq(aswg_rimTorus(&t, &c, 0, NULL), ASW_ERR_INVALID);
  cr_assert_eq(aswg_rimTorus(&t, &c, ASWG_RIM_TUBE, NULL), ASW_OK);
  aswBodies bad;
  memset(&bad, 0, sizeof(bad));
  bad.pos[ASW_HUMERUS][0] = (double)NAN;
  double dd[4];
  cr_assert_eq(aswg_rimClearanceEval(dd, NULL, &t, &m, &s, &bad, ASW_RIGHT), ASW_ERR_INVALID);
  for (int k = 0; k < 4; k++)
    cr_assert(isnan(dd[k]));
  cr_assert_eq(aswg_rimClearanceEval(dd, NULL, NULL, &m, &s, &bad, ASW_RIGHT), ASW_ERR_INVALID);
}
