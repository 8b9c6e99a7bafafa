// test_muscles.c: the muscle curves and muscle geometry of engine/src/muscle.c (Eqs. 6-7,
// Section 3.2) and the corrected model engine/models/corrected.yaml. Suite `muscles`.
//
// Known answers are computed from Eq. 7 by hand (values in the comments); moment arms are
// checked against central differences of the lengths, and the corrected model's elbow moment
// arms against the published ranges of docs/muscles.md §5. Tests run from the repository
// root or with ASW_ROOT set to it.
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "armsweep.h"
#include "fixtures.h"
#include "kinematics.h"

static const double DEG = M_PI / 180;

//------------------------------------------------------------------------------------------------
// Helpers

static int findLabel(const aswModel* m, const char* label) {
  for (int i = 0; i < m->nmus; i++) {
    if (strcmp(m->mus[i].label, label) == 0) return i;
  }
  cr_assert_fail("model '%s' has no muscle labelled '%s'", m->name, label);
  return -1;
}

// Base posture of docs/muscles.md §4: arm hanging (R_h = R0), mid-pronation, wrist neutral,
// elbow flexed by `flex_deg`.
static void basePose(aswPose* p, double flex_deg) {
  asw_referencePose(p);
  p->elbow = -flex_deg * DEG;
  p->pronation = -90 * DEG;
}

// Moment arm about elbow flexion [mm], positive for a flexor: r = -dl/d(flexion) = +arm[3].
// (The engine's coordinate is alpha4 = -flexion, and its arms are r_j = -dl/dx_j.)
static double elbowFlexArm(const aswModel* m, int mus, double flex_deg) {
  aswPose p;
  basePose(&p, flex_deg);
  double arm[ASW_MAXMUS * ASW_NDOF];
  asw_muscleGeometry(m, &p, NULL, arm);
  return -arm[mus * ASW_NDOF + 3] * 1e3;
}

// Every muscle's moment arms at pose p against central differences of its length along each
// joint coordinate (aswk_step, the same coordinates asw_muscleGeometry differentiates).
static void checkArmsFD(const aswModel* m, const aswPose* p, const char* where) {
  const double h = 1e-6;
  double arm[ASW_MAXMUS * ASW_NDOF], lp[ASW_MAXMUS], lm[ASW_MAXMUS];
  asw_muscleGeometry(m, p, NULL, arm);
  for (int j = 0; j < ASW_NDOF; j++) {
    aswNum dx[ASW_NDOF] = {0};
    aswPose pp = *p, pm = *p;
    dx[j] = h;
    aswk_step(&pp, dx);
    dx[j] = -h;
    aswk_step(&pm, dx);
    asw_muscleGeometry(m, &pp, lp, NULL);
    asw_muscleGeometry(m, &pm, lm, NULL);
    for (int i = 0; i < m->nmus; i++) {
      double fd = -(lp[i] - lm[i]) / (2 * h);
      double an = arm[i * ASW_NDOF + j];
      // Truncation error h^2 |l'''| ~ 1e-13 m; rounding ~ 1e-16 m / 1e-6 = 1e-10 m.
      cr_expect(fabs(an - fd) <= 1e-9 + 1e-6 * fabs(fd),
                "%s: %s muscle %s coordinate %d: arm %.10g m vs central difference %.10g m", where,
                m->name, m->mus[i].name, j, an, fd);
    }
  }
}

static void checkModelFD(const char* file, unsigned long long seed) {
  aswModel m;
  fixture_loadModel(&m, file);
  unsigned long long rng = seed;
  for (int k = 0; k < 40; k++) {
    aswPose p;
    fixture_randomPose(&p, &rng);
    char where[64];
    snprintf(where, sizeof(where), "%s pose %d", file, k);
    checkArmsFD(&m, &p, where);
  }
  // The base posture too: a straight elbow and the arm hanging are edge cases of no kind, but
  // they are the postures the validation tables use.
  aswPose p;
  basePose(&p, 0);
  checkArmsFD(&m, &p, "base pose, elbow straight");
}

//------------------------------------------------------------------------------------------------
// Moment arms = -dl/dq

Test(muscles, arms_match_central_differences_paper) {
  checkModelFD("paper.yaml", 0x9E3779B97F4A7C15ULL);
}

Test(muscles, arms_match_central_differences_corrected) {
  checkModelFD("corrected.yaml", 0xD1B54A32D192ED03ULL);
}

// A muscle that no coordinate moves (both ends on the trunk side of joint j) has zero arm, and
// a rigid-body rotation of the whole arm about O changes no forearm muscle's length.
Test(muscles, arms_zero_for_uncrossed_joints) {
  aswModel m;
  fixture_loadModel(&m, "corrected.yaml");
  aswPose p;
  basePose(&p, 60);
  double arm[ASW_MAXMUS * ASW_NDOF];
  asw_muscleGeometry(&m, &p, NULL, arm);
  for (int i = 0; i < m.nmus; i++) {
    int b0 = m.mus[i].body[0], b1 = m.mus[i].body[1];
    int lo = b0 < b1 ? b0 : b1, hi = b0 < b1 ? b1 : b0;
    for (int j = 0; j < ASW_NDOF; j++) {
      // Coordinate j moves bodies aswk_firstBody[j]..hand: crossed iff lo < first <= hi.
      int first = aswk_firstBody[j];
      int crosses = lo < first && first <= hi;
      if (!crosses) {
        cr_expect(fabs(arm[i * ASW_NDOF + j]) < 1e-15, "%s coordinate %d: %g m, expected 0",
                  m.mus[i].name, j, arm[i * ASW_NDOF + j]);
      }
    }
  }
}

//------------------------------------------------------------------------------------------------
// Eq. 7 curves (docs/muscles.md §2)

Test(muscles, f1_known_values) {
  // f1 = exp(-40 (x - 0.95)^4 + (x - 0.95)^2): 1 at x = 0.95; at 1.3: exp(0.1225 - 0.60025)
  // = 0.620195; at 0.6: exp(0.1225 - 0.60025) as well (even in x - 0.95).
  cr_expect_float_eq(asw_f1(0.95), 1.0, 1e-15);
  cr_expect_float_eq(asw_f1(1.3), exp(0.1225 - 0.60025), 1e-12);
  cr_expect_float_eq(asw_f1(0.6), asw_f1(1.3), 1e-12);
  // The curve's maximum is exp(1/160) = 1.00627 at x - 0.95 = +-1/sqrt(80), not 1.
  double xm = 0.95 + 1 / sqrt(80.0);
  cr_expect_float_eq(asw_f1(xm), exp(1.0 / 160), 1e-12);
  for (double x = 0; x <= 3; x += 1e-3) {
    cr_expect(asw_f1(x) <= exp(1.0 / 160) + 1e-12 && asw_f1(x) > 0, "f1(%g) = %g", x, asw_f1(x));
  }
}

Test(muscles, f2_known_values) {
  // f2(0) = 1.6 - 1.6 exp(-1.1 + 0.1) = 1.6 (1 - 1/e) = 1.011394.
  cr_expect_float_eq(asw_f2(0), 1.6 * (1 - exp(-1.0)), 1e-12);
  cr_expect(fabs(asw_f2(0) - 1.011) < 5e-4, "f2(0) = %.6f", asw_f2(0));
  // Fast shortening v = -1: 1.6 - 1.6 exp(-1.1/16 + 0.1/4) = 0.068569.
  cr_expect_float_eq(asw_f2(-1), 1.6 - 1.6 * exp(-1.1 / 16 + 0.1 / 4), 1e-12);
  // The singular point and beyond: the limit from below, 1.6.
  cr_expect_eq(asw_f2(1.0), 1.6);
  cr_expect_eq(asw_f2(1.5), 1.6);
  cr_expect_eq(asw_f2(100), 1.6);
  cr_expect(asw_f2(1 - 1e-9) > 1.6 - 1e-12, "f2(1-) = %.15g", asw_f2(1 - 1e-9));
}

Test(muscles, f2_finite_bounded_monotone) {
  // v from -100 to 100 in steps of 1e-3, plus exactly 1 and the neighbours of 1.
  double prev = -1;
  int n = 0;
  for (long k = -100000; k <= 100000; k++) {
    double v = k * 1e-3;
    double f = asw_f2(v);
    cr_assert(isfinite(f), "f2(%g) = %g", v, f);
    cr_assert(f >= 0 && f <= 1.6, "f2(%g) = %.17g out of [0, 1.6]", v, f);
    cr_assert(f >= prev, "f2 decreases at v = %g: %.17g after %.17g", v, f, prev);
    // Strictly increasing on the working range -1 <= v < 1, as far as doubles resolve it:
    // beyond v = 0.58, exp(-1.1 / (1 - v)^4) < 2e-16 and f2 rounds to 1.6.
    if (v > -1 + 1e-12 && v < 0.55) {
      cr_assert(f > prev, "f2 not increasing at v = %g (%.17g, %.17g)", v, f, prev);
    }
    prev = f;
    n++;
  }
  cr_assert_eq(n, 200001);
  cr_expect(1.6 - asw_f2(0.6) < 1e-15 && 1.6 - asw_f2(0.5) > 1e-12,
            "f2(0.5) = %.17g, f2(0.6) = %.17g", asw_f2(0.5), asw_f2(0.6));
  const double edge[] = {1.0, nextafter(1.0, 0), nextafter(1.0, 2), -3.7, -3.69, -1e300, 1e300};
  for (size_t i = 0; i < sizeof(edge) / sizeof(edge[0]); i++) {
    double f = asw_f2(edge[i]);
    cr_assert(isfinite(f) && f >= 0 && f <= 1.6, "f2(%.17g) = %g", edge[i], f);
  }
}

Test(muscles, f3_known_values_and_shape) {
  // f3 = 1.3 atan(0.1 (x - 0.22)^10): f3(1) = 1.3 atan(0.1 * 0.78^10) = 0.010839.
  double d = 0.78, d10 = pow(d, 10);
  cr_expect_float_eq(asw_f3(1.0), 1.3 * atan(0.1 * d10), 1e-14);
  cr_expect(fabs(asw_f3(1.0) - 0.011) < 5e-4, "f3(1) = %.6f", asw_f3(1.0));
  // Zero for a slack muscle (x <= 0.22), where the even power would pull again.
  cr_expect_eq(asw_f3(0.22), 0.0);
  cr_expect_eq(asw_f3(0.1), 0.0);
  cr_expect_eq(asw_f3(-5), 0.0);
  // Negligible below 1.2: under 4 % of F0 up to 1.1, 11 % at 1.2 (0.1063).
  for (double x = 0; x <= 1.1; x += 1e-3) {
    cr_expect(asw_f3(x) < 0.04, "f3(%g) = %g", x, asw_f3(x));
  }
  cr_expect(asw_f3(1.2) < 0.11, "f3(1.2) = %g", asw_f3(1.2));
  // Steep past 1.4: 0.63 at 1.4, 1.13 at 1.5, slope above 4 F0 per unit length at 1.45.
  cr_expect(asw_f3(1.4) > 0.6 && asw_f3(1.5) > 1.1, "f3(1.4) = %g, f3(1.5) = %g", asw_f3(1.4),
            asw_f3(1.5));
  double slope = (asw_f3(1.46) - asw_f3(1.44)) / 0.02;
  cr_expect(slope > 4, "f3'(1.45) = %g", slope);
  // Monotone and bounded by 1.3 pi / 2.
  double prev = 0;
  for (double x = 0.22; x <= 10; x += 1e-3) {
    double f = asw_f3(x);
    cr_expect(f >= prev && f <= 1.3 * M_PI / 2, "f3(%g) = %g after %g", x, f, prev);
    prev = f;
  }
}

//------------------------------------------------------------------------------------------------
// The corrected model

Test(muscles, corrected_loads_and_keeps_the_paper_skeleton) {
  aswModel c, p;
  fixture_loadModel(&c, "corrected.yaml");
  fixture_loadModel(&p, "paper.yaml");
  aswError err;
  memset(&err, 0, sizeof(err));
  cr_assert_eq(asw_checkModel(&c, &err), ASW_OK, "asw_checkModel: %s", err.msg);
  cr_assert_eq(c.nmus, 24);
  cr_assert_eq(c.nmus, p.nmus);
  // Bodies, joint points, Table 1 limits and weights, gravity, subject: the paper's exactly.
  cr_expect(memcmp(c.mass, p.mass, sizeof(c.mass)) == 0, "masses differ");
  cr_expect(memcmp(c.inertia, p.inertia, sizeof(c.inertia)) == 0, "inertias differ");
  const aswNum* pc[] = {c.pO_h, c.pA_h, c.pB_h, c.pB_u, c.pA_r, c.pC_r, c.pD_r, c.pD_p, c.pP_p};
  const aswNum* pp[] = {p.pO_h, p.pA_h, p.pB_h, p.pB_u, p.pA_r, p.pC_r, p.pD_r, p.pD_p, p.pP_p};
  for (int k = 0; k < 9; k++) {
    cr_expect(memcmp(pc[k], pp[k], 3 * sizeof(aswNum)) == 0, "joint point %d differs", k);
  }
  cr_expect(memcmp(c.alpha_min, p.alpha_min, sizeof(c.alpha_min)) == 0, "alpha_min differ");
  cr_expect(memcmp(c.alpha_max, p.alpha_max, sizeof(c.alpha_max)) == 0, "alpha_max differ");
  cr_expect(memcmp(c.weight, p.weight, sizeof(c.weight)) == 0, "weights differ");
  cr_expect(memcmp(c.gravity, p.gravity, sizeof(c.gravity)) == 0, "gravity differs");
  cr_expect(c.vel_scale == p.vel_scale && c.stature == p.stature && c.body_mass == p.body_mass);
  // The same 24 muscles in the same order (by the paper's labels) and groups, but for 14: the
  // paper's second flexor carpi ulnaris stands for the radial wrist extensors in version 2.
  for (int i = 0; i < c.nmus; i++) {
    cr_expect_str_eq(c.mus[i].label, p.mus[i].label, "muscle %d", i);
    const char* want = strcmp(c.mus[i].label, "14") == 0 ? "wrist_extensor" : p.mus[i].group;
    cr_expect_str_eq(c.mus[i].group, want, "muscle %d", i);
  }
  // Holzbaur et al. (2005) forces where the file says so (docs/muscles.md §6): the published
  // value is F0 / F0_scale (the calibration factor, docs/validation.md §4); version 1 has them
  // unscaled.
  aswModel v1;
  fixture_loadModel(&v1, "corrected-v1.yaml");

  const struct {
    const char* label;
    double F0;
  } pub[] = {
      {"10", 624.3 + 624.3}, {"10bis", 798.52}, {"11", 987.26}, {"8", 624.3}, {"8bis", 435.56}};

  for (size_t k = 0; k < sizeof(pub) / sizeof(pub[0]); k++) {
    const aswMuscle* u = &c.mus[findLabel(&c, pub[k].label)];
    cr_expect_float_eq(u->F0 / u->F0_scale, pub[k].F0, 1e-9, "%s", u->name);
    cr_expect(u->F0_scale != 1, "%s: not calibrated", u->name);
    const aswMuscle* w = &v1.mus[findLabel(&v1, pub[k].label)];
    cr_expect(w->F0 == pub[k].F0 && w->F0_scale == 1, "corrected-v1 %s: %g N", w->name, w->F0);
  }
}

// Triceps (10, 10bis) and anconeus (9) insert on the olecranon and extend the elbow at 0, 30,
// 60, 90 and 120 deg of flexion. Published (docs/muscles.md §5): triceps 23.9 +- 1.4 mm at 30
// and 17.4 +- 1.3 mm at 110 deg (Sugisaki et al. 2010), 25.0, 22.3, 19.2 mm at 30, 60, 90 deg
// ([PR]), peak 23 mm (Murray et al. 2000); anconeus 5.3-10.3 mm over 0-120 deg ([PR]).
Test(muscles, corrected_extensors_extend_over_the_range) {
  aswModel m;
  fixture_loadModel(&m, "corrected.yaml");
  const double flex[] = {0, 30, 60, 90, 120};
  const char* tri[] = {"10", "10bis"};
  for (int t = 0; t < 2; t++) {
    int i = findLabel(&m, tri[t]);
    cr_expect_eq(m.mus[i].body[1], ASW_ULNA, "triceps %s must insert on the ulna", tri[t]);
    for (int k = 0; k < 5; k++) {
      double r = -elbowFlexArm(&m, i, flex[k]);  // extensor moment arm, mm
      cr_expect(r > 0, "triceps %s at %g deg: %g mm, not an extensor", tri[t], flex[k], r);
      if (flex[k] >= 30 && flex[k] <= 90) {
        cr_expect(r >= 17 && r <= 27, "triceps %s at %g deg: %.1f mm, published 17-27 mm", tri[t],
                  flex[k], r);
      } else {
        // Straight line without the elbow wrap: smaller near full extension and flexion.
        cr_expect(r >= 10, "triceps %s at %g deg: %.1f mm (at least 10 mm expected)", tri[t],
                  flex[k], r);
      }
    }
  }
  int a = findLabel(&m, "9");
  for (int k = 0; k < 5; k++) {
    double r = -elbowFlexArm(&m, a, flex[k]);
    cr_expect(r >= 2 && r <= 12, "anconeus at %g deg: %.1f mm, published 5-10 mm", flex[k], r);
  }
  // The insertion is proximal and posterior of the elbow axis (ulna frame: origin B on the axis).
  for (int t = 0; t < 3; t++) {
    int i = findLabel(&m, t < 2 ? tri[t] : "9");
    double x = m.mus[i].point[1][0] - m.pB_u[0], z = m.mus[i].point[1][2] - m.pB_u[2];
    cr_expect(x < 0 && z < 0, "%s inserts at x %g mm, z %g mm from B: not proximal-posterior",
              m.mus[i].name, x * 1e3, z * 1e3);
  }
}

// Elbow flexors at 90 deg: biceps 47 mm (Murray et al. 2000, peak of the long head; [PR] 47 mm
// at 90 deg), brachialis 27.8 mm ([PR]), brachioradialis 54 mm ([PR]) to 77 mm (Murray et al.
// 2000, average peak).
Test(muscles, corrected_flexors_at_90_degrees) {
  aswModel m;
  fixture_loadModel(&m, "corrected.yaml");

  struct {
    const char* label;
    double lo, hi;
  } f[] = {{"8", 40, 52}, {"8bis", 40, 52}, {"11", 20, 32}, {"12", 54, 80}};

  for (size_t k = 0; k < sizeof(f) / sizeof(f[0]); k++) {
    int i = findLabel(&m, f[k].label);
    double r = elbowFlexArm(&m, i, 90);
    cr_expect(r >= f[k].lo && r <= f[k].hi, "%s at 90 deg: %.1f mm, published %g-%g mm",
              m.mus[i].name, r, f[k].lo, f[k].hi);
  }
  // Biceps and brachialis stay flexors over the whole range.
  const char* fl[] = {"8", "8bis", "11", "12"};
  for (int k = 0; k < 4; k++) {
    int i = findLabel(&m, fl[k]);
    for (double a = 0; a <= 140; a += 10) {
      cr_expect(elbowFlexArm(&m, i, a) > 0, "%s at %g deg is not a flexor", m.mus[i].name, a);
    }
  }
}

// The documented slip of the reference model: its triceps and anconeus insert distal of the
// elbow axis and turn flexor beyond ~30 deg (reading guide §1: triceps 10 +14 mm extensor at
// 0 deg, -34 mm at 90 deg; 10bis -37 mm; anconeus -18 mm, extensor-positive). At 90 deg no
// muscle of the paper's model extends the elbow.
Test(muscles, paper_triceps_turns_flexor) {
  aswModel m;
  fixture_loadModel(&m, "paper.yaml");
  int t10 = findLabel(&m, "10"), t10b = findLabel(&m, "10bis"), a9 = findLabel(&m, "9");
  cr_expect(fabs(-elbowFlexArm(&m, t10, 0) - 14.1) < 1.0, "10 at 0: %.2f mm extensor",
            -elbowFlexArm(&m, t10, 0));
  cr_expect(fabs(elbowFlexArm(&m, t10, 90) - 33.7) < 1.0, "10 at 90: %.2f mm flexor",
            elbowFlexArm(&m, t10, 90));
  cr_expect(fabs(elbowFlexArm(&m, t10b, 90) - 36.8) < 1.0, "10bis at 90: %.2f mm flexor",
            elbowFlexArm(&m, t10b, 90));
  cr_expect(fabs(elbowFlexArm(&m, a9, 90) - 17.7) < 1.0, "9 at 90: %.2f mm flexor",
            elbowFlexArm(&m, a9, 90));
  // Triceps 10 changes sign between 15 and 30 deg (at 24 deg); 3.3 mm flexor at 30 deg.
  cr_expect(elbowFlexArm(&m, t10, 15) < 0 && elbowFlexArm(&m, t10, 30) > 0,
            "10 at 15 deg %.2f mm, at 30 deg %.2f mm", elbowFlexArm(&m, t10, 15),
            elbowFlexArm(&m, t10, 30));
  cr_expect(fabs(elbowFlexArm(&m, t10, 30) - 3.3) < 1.0, "10 at 30: %.2f mm flexor",
            elbowFlexArm(&m, t10, 30));
  int extensors = 0;
  for (int i = 0; i < m.nmus; i++)
    extensors += elbowFlexArm(&m, i, 90) < -1e-9;
  cr_expect_eq(extensors, 0, "%d muscles of the paper's model extend the elbow at 90 deg",
               extensors);
}
