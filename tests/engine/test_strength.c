// test_strength.c: anatomical angles and the joint-strength LP of engine/src/strength.c
// (docs/strength.md). Suite `strength`.
//
// The strength LP's optimum is checked three independent ways: against the virtual work of its
// own muscle forces along the anatomical angle, with the muscle lengths differenced by central
// differences (no moment arm of asw_muscleGeometry is used); against GLPK's optimum of the same
// LP built from those differenced arms; and by its optimality conditions (the muscles it calls
// limiting are at their ceiling and add to the torque; without balance equations every muscle
// that adds to the torque is at 1 and every other at 0).
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "armsweep.h"
#include "fixtures.h"
#include "kinematics.h"
#include "ref_lp.h"

static const double DEG = M_PI / 180;

// Random anatomical angles within a broad working range [rad].
static void randomAngles(double u[ASW_NANAT], unsigned long long* st) {
  static const double lo[ASW_NANAT] = {5, 5, -60, -20, -30, -10, -40};
  static const double hi[ASW_NANAT] = {140, 175, 60, 40, 120, 80, 60};
  for (int k = 0; k < ASW_NANAT; k++)
    u[k] = (lo[k] + (hi[k] - lo[k]) * fixture_rand(st)) * DEG;
}

// The poses at the anatomical angles u with angle k moved by +h and by -h.
static void posesAround(aswPose* pp, aswPose* pm, const double u[ASW_NANAT], int k, double h) {
  double up[ASW_NANAT], um[ASW_NANAT];
  memcpy(up, u, sizeof(up));
  memcpy(um, u, sizeof(um));
  up[k] += h;
  um[k] -= h;
  asw_poseFromAnatomical(pp, NULL, up);
  asw_poseFromAnatomical(pm, NULL, um);
}

// Moment arms about anatomical angle k by central differences of the lengths [m/rad]:
// r = -dl/du, the pose rebuilt from u +- h. h = 1e-5 rad: the truncation error (h^2) is below
// 1e-11 relative, and the lengths' rounding (about 1e-14 m through the kinematics' fast
// trigonometry) costs 1e-9; h = 1e-6 and 1e-7 give 6e-7 and 8e-7 from rounding.
static void armsFD(const aswModel* m, const double u[ASW_NANAT], int k, double r[ASW_MAXMUS]) {
  const double h = 1e-5;
  double lp[ASW_MAXMUS], lm[ASW_MAXMUS];
  aswPose pp, pm;
  posesAround(&pp, &pm, u, k, h);
  asw_muscleGeometry(m, &pp, lp, NULL);
  asw_muscleGeometry(m, &pm, lm, NULL);
  for (int i = 0; i < m->nmus; i++)
    r[i] = -(lp[i] - lm[i]) / (2 * h);
}

// Forces at activation 1 (active part, isometric) and passive forces [N] at u.
static void forces(const aswModel* m, const double u[ASW_NANAT], double fa[ASW_MAXMUS],
                   double fp[ASW_MAXMUS]) {
  aswPose p;
  asw_poseFromAnatomical(&p, NULL, u);
  double len[ASW_MAXMUS];
  asw_muscleGeometry(m, &p, len, NULL);
  for (int i = 0; i < m->nmus; i++) {
    const double x = len[i] / m->mus[i].l0;
    fa[i] = m->mus[i].F0 * asw_f1(x) * asw_f2(0);
    fp[i] = m->mus[i].F0 * asw_f3(x);
  }
}

//------------------------------------------------------------------------------------------------

Test(strength, anatomical_directions_match_central_differences) {
  aswModel m;
  fixture_loadModel(&m, "corrected.yaml");
  unsigned long long st = 0x5eed1234ULL;
  double worst = 0;
  for (int trial = 0; trial < 50; trial++) {
    double u[ASW_NANAT], dxdu[ASW_NANAT][ASW_NDOF];
    randomAngles(u, &st);
    aswPose p;
    asw_poseFromAnatomical(&p, dxdu, u);
    for (int k = 0; k < ASW_NANAT; k++) {
      const double h = 1e-6;
      double dx[ASW_NDOF];
      aswPose pp, pm;
      posesAround(&pp, &pm, u, k, h);
      aswk_diff(dx, &pp, &pm);
      for (int j = 0; j < ASW_NDOF; j++) {
        const double e = fabs(dx[j] / (2 * h) - dxdu[k][j]);
        if (e > worst) worst = e;
        cr_assert(e < 1e-7, "trial %d angle %s coordinate %d: dx/du %.9g, differences %.9g", trial,
                  asw_anatomicalName(k), j, dxdu[k][j], dx[j] / (2 * h));
      }
    }
  }
  printf("strength: anatomical directions against central differences, worst %.2e\n", worst);
}

Test(strength, anatomical_senses) {
  // Known anatomical meanings, from the reference posture: shoulder flexion 90 deg points the
  // humerus forward (+X), abduction 90 deg sideways (-Y, lateral), and with the elbow flexed
  // 90 deg and the forearm forward, external rotation swings the hand out (-Y), internal
  // rotation towards the belly (+Y).
  aswModel m;
  fixture_loadModel(&m, "corrected.yaml");
  double u[ASW_NANAT] = {0};
  aswPose p;
  aswBodies b;
  u[ASW_ANAT_SHOULDER_FLEXION] = 90 * DEG;
  asw_poseFromAnatomical(&p, NULL, u);
  cr_assert_float_eq(p.Rh[0], 1, 1e-12, "flexed humerus x axis (distal) along +X: %g", p.Rh[0]);
  memset(u, 0, sizeof(u));
  u[ASW_ANAT_SHOULDER_ABDUCTION] = 90 * DEG;
  asw_poseFromAnatomical(&p, NULL, u);
  cr_assert_float_eq(p.Rh[3], -1, 1e-12, "abducted humerus along -Y (lateral): %g", p.Rh[3]);
  for (int sgn = -1; sgn <= 1; sgn += 2) {
    memset(u, 0, sizeof(u));
    u[ASW_ANAT_ELBOW_FLEXION] = 90 * DEG;
    u[ASW_ANAT_PRONATION] = 90 * DEG;
    u[ASW_ANAT_EXTERNAL_ROTATION] = sgn * 30 * DEG;
    asw_poseFromAnatomical(&p, NULL, u);
    asw_bodiesFromPose(&m, &p, &b);
    const double y = b.pos[ASW_HAND][1];
    cr_assert(sgn > 0 ? y < -0.05 : y > 0.05, "rotation %+d x 30 deg: hand y %.3f m", sgn, y);
  }
}

Test(strength, optimum_is_the_virtual_work_of_its_forces) {
  aswModel m;
  fixture_loadModel(&m, "corrected.yaml");
  unsigned long long st = 0xabcdef01ULL;
  double worst = 0;
  int n = 0;
  for (int trial = 0; trial < 30; trial++) {
    double u[ASW_NANAT], fa[ASW_MAXMUS], fp[ASW_MAXMUS], r[ASW_MAXMUS];
    randomAngles(u, &st);
    forces(&m, u, fa, fp);
    for (int act = 0; act < ASW_NACTION; act++) {
      const unsigned bal = (unsigned)(trial % 16);
      aswStrength s;
      cr_assert(asw_jointStrength(&m, u, act, bal, &s) == ASW_OK);
      if (s.status != 0) continue;
      int sense;
      const int k = asw_actionAngle(act, &sense);
      armsFD(&m, u, k, r);
      double tau = 0;
      for (int i = 0; i < m.nmus; i++)
        tau += sense * (fa[i] * s.act[i] + fp[i]) * r[i];
      const double e = fabs(tau - s.torque) / fmax(1, fabs(tau));
      if (e > worst) worst = e;
      n++;
      cr_assert(e < 1e-6, "trial %d %s balance %u: LP %.9g N m, virtual work %.9g N m", trial,
                asw_actionName(act), bal, s.torque, tau);
    }
  }
  printf("strength: %d optima against virtual work with differenced lengths, worst %.2e\n", n,
         worst);
}

Test(strength, optimum_matches_glpk) {
  // The same LP built independently (arms by differences, GLPK's simplex): max sum c_i a_i with
  // the balance equations of every joint in the mask except the tested direction.
  aswModel m;
  fixture_loadModel(&m, "corrected.yaml");
  unsigned long long st = 0x13572468ULL;
  double worst = 0;
  int n = 0, infeasible = 0, ngain = 0;
  for (int trial = 0; trial < 40; trial++) {
    double u[ASW_NANAT], fa[ASW_MAXMUS], fp[ASW_MAXMUS];
    randomAngles(u, &st);
    forces(&m, u, fa, fp);
    // Arms about every joint coordinate direction by differences along the anatomical angles:
    // elbow, pronation and the wrist angles are single coordinates; the shoulder's three
    // anatomical angles span its three coordinates.
    double r[ASW_NANAT][ASW_MAXMUS];
    for (int k = 0; k < ASW_NANAT; k++)
      armsFD(&m, u, k, r[k]);
    for (int act = 0; act < ASW_NACTION; act++) {
      const unsigned bal = 1u + (unsigned)(trial % 15);
      int sense;
      const int k = asw_actionAngle(act, &sense);
      // Rows: for a balanced joint, its directions orthogonal to the tested one (the moment
      // about any axis the fixture does not hold is zero). Elbow, forearm and wrist angles are
      // single coordinates; the shoulder's are rotations about the axes dxdu[k], whose
      // arms combine linearly: r.z = sum_q c_q r.d_q for z = sum_q c_q d_q.
      double A[8 * ASW_MAXMUS], b[8], cost[ASW_MAXMUS], l[ASW_MAXMUS], hi[ASW_MAXMUS];
      double rows[8][ASW_MAXMUS];
      int mr = 0;
      static const int single[4][2] = {{ASW_BALANCE_ELBOW, ASW_ANAT_ELBOW_FLEXION},
                                       {ASW_BALANCE_FOREARM, ASW_ANAT_PRONATION},
                                       {ASW_BALANCE_WRIST, ASW_ANAT_WRIST_FLEXION},
                                       {ASW_BALANCE_WRIST, ASW_ANAT_ULNAR_DEVIATION}};
      for (int q = 0; q < 4; q++) {
        if (!(bal & (unsigned)single[q][0]) || single[q][1] == k) continue;
        memcpy(rows[mr++], r[single[q][1]], sizeof(rows[0]));
      }
      if (bal & ASW_BALANCE_SHOULDER) {
        double dxdu[ASW_NANAT][ASW_NDOF];
        aswPose pz;
        asw_poseFromAnatomical(&pz, dxdu, u);
        const int sh[3] = {ASW_ANAT_SHOULDER_FLEXION, ASW_ANAT_SHOULDER_ABDUCTION,
                           ASW_ANAT_EXTERNAL_ROTATION};
        // D: the three axes as columns; z: an orthonormal basis of the complement of the
        // tested axis (all three axes when the test is not at the shoulder).
        double D[9], zs[3][3];
        for (int q = 0; q < 3; q++)
          for (int j = 0; j < 3; j++)
            D[3 * j + q] = dxdu[sh[q]][j];
        int nz = 0;
        const bool tested = k == sh[0] || k == sh[1] || k == sh[2];
        const double* w = dxdu[k];
        for (int e = 0; e < 3; e++) {
          double z[3] = {0};
          z[e] = 1;
          if (tested) {
            const double ww = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
            const double zw = z[0] * w[0] + z[1] * w[1] + z[2] * w[2];
            for (int j = 0; j < 3; j++)
              z[j] -= zw / ww * w[j];
          }
          for (int t = 0; t < nz; t++) {
            const double d = z[0] * zs[t][0] + z[1] * zs[t][1] + z[2] * zs[t][2];
            for (int j = 0; j < 3; j++)
              z[j] -= d * zs[t][j];
          }
          const double nn = sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
          if (nn < 1e-6) continue;
          for (int j = 0; j < 3; j++)
            zs[nz][j] = z[j] / nn;
          nz++;
        }
        for (int t = 0; t < nz; t++) {
          // Solve D c = z by Cramer's rule.
          const double det = D[0] * (D[4] * D[8] - D[5] * D[7]) -
                             D[1] * (D[3] * D[8] - D[5] * D[6]) +
                             D[2] * (D[3] * D[7] - D[4] * D[6]);
          double c[3];
          for (int q = 0; q < 3; q++) {
            double M[9];
            memcpy(M, D, sizeof(M));
            for (int j = 0; j < 3; j++)
              M[3 * j + q] = zs[t][j];
            c[q] = (M[0] * (M[4] * M[8] - M[5] * M[7]) - M[1] * (M[3] * M[8] - M[5] * M[6]) +
                    M[2] * (M[3] * M[7] - M[4] * M[6])) /
                   det;
          }
          for (int i = 0; i < m.nmus; i++) {
            rows[mr][i] = c[0] * r[sh[0]][i] + c[1] * r[sh[1]][i] + c[2] * r[sh[2]][i];
          }
          mr++;
        }
      }
      if (mr == 0) {  // GLPK needs a row: 0 = 0
        memset(rows[0], 0, sizeof(rows[0]));
        mr = 1;
      }
      for (int q = 0; q < mr; q++) {
        b[q] = 0;
        for (int i = 0; i < m.nmus; i++) {
          A[q * m.nmus + i] = fa[i] * rows[q][i];
          b[q] -= fp[i] * rows[q][i];
        }
      }
      double pas = 0;
      for (int i = 0; i < m.nmus; i++) {
        cost[i] = -sense * fa[i] * r[k][i];
        pas += sense * fp[i] * r[k][i];
        l[i] = 0, hi[i] = 1;
      }
      double obj, x[ASW_MAXMUS];
      int g = ref_glpkLp(&obj, x, cost, A, b, NULL, l, hi, mr, m.nmus);
      aswStrength s;
      cr_assert(asw_jointStrength(&m, u, act, bal, &s) == ASW_OK);
      if (g == 1) {
        cr_assert(s.status != 0, "GLPK: infeasible; armsweep: %.6g N m", s.torque);
        infeasible++;
        continue;
      }
      cr_assert(g == 0, "GLPK failed (%d)", g);
      cr_assert(s.status == 0, "trial %d %s: armsweep status %d, GLPK optimum %.6g", trial,
                asw_actionName(act), s.status, pas - obj);
      const double ref = pas - obj, e = fabs(ref - s.torque) / fmax(1, fabs(ref));
      if (e > worst) worst = e;
      n++;
      cr_assert(e < 1e-6, "trial %d %s balance %u: armsweep %.9g N m, GLPK %.9g N m", trial,
                asw_actionName(act), bal, s.torque, ref);
      cr_assert(s.residual < 1e-6 * fmax(1, fabs(s.torque)), "balance residual %.3g N m",
                s.residual);
      // The limiting muscles' gains against finite differences of the optimum in their
      // ceiling: the optimum is concave and piecewise linear in it, so the gain (a reduced
      // cost) lies between the one-sided differences.
      for (int i = 0; i < m.nmus; i++) {
        if (!(s.limiting & (1u << i))) continue;
        const double eps = 1e-6;
        double op, om, xx[ASW_MAXMUS];
        hi[i] = 1 + eps;
        int gp = ref_glpkLp(&op, xx, cost, A, b, NULL, l, hi, mr, m.nmus);
        hi[i] = 1 - eps;
        int gm = ref_glpkLp(&om, xx, cost, A, b, NULL, l, hi, mr, m.nmus);
        hi[i] = 1;
        cr_assert(gp == 0 && gm == 0);
        const double right = (obj - op) / eps, left = (om - obj) / eps;
        const double tol = 1e-5 * fmax(1, s.gain[i]);
        cr_assert(right - tol <= s.gain[i] && s.gain[i] <= left + tol,
                  "%s: %s gain %.9g outside the one-sided differences [%.9g, %.9g]",
                  asw_actionName(act), m.mus[i].name, s.gain[i], right, left);
        ngain++;
      }
    }
  }
  printf("strength: %d limiting muscles' gains within the optimum's one-sided differences\n",
         ngain);
  printf("strength: %d optima against GLPK (%d infeasible in both), worst %.2e\n", n, infeasible,
         worst);
  cr_assert(n > 300, "too few comparisons: %d", n);
}

Test(strength, limiting_muscles_are_at_their_bound) {
  aswModel m;
  fixture_loadModel(&m, "corrected.yaml");
  unsigned long long st = 0x24682468ULL;
  int checked = 0, nlim = 0;
  for (int trial = 0; trial < 30; trial++) {
    double u[ASW_NANAT];
    randomAngles(u, &st);
    for (int act = 0; act < ASW_NACTION; act++) {
      for (unsigned bal = 0; bal < 16; bal += 5) {
        aswStrength s;
        cr_assert(asw_jointStrength(&m, u, act, bal, &s) == ASW_OK);
        if (s.status != 0) continue;
        double sum = s.passive;
        for (int i = 0; i < m.nmus; i++) {
          sum += s.moment[i];
          cr_assert(s.act[i] >= 0 && s.act[i] <= 1);
          if (s.limiting & (1u << i)) {
            cr_assert(s.act[i] == 1 && s.gain[i] > 0, "%s: limiting %s at a = %.17g, gain %.3g",
                      asw_actionName(act), m.mus[i].name, s.act[i], s.gain[i]);
            nlim++;
          }
          if (bal == 0) {
            // Without balance equations: each muscle at 1 exactly when it adds to the moment.
            const double expect = s.moment_full[i] > 0 ? 1 : 0;
            cr_assert(s.act[i] == expect, "%s: %s at %.3g, full moment %.3g", asw_actionName(act),
                      m.mus[i].name, s.act[i], s.moment_full[i]);
          }
        }
        cr_assert(fabs(sum - s.torque) <= 1e-12 * fmax(1, fabs(sum)));
        checked++;
      }
    }
  }
  printf("strength: %d optima checked, %d limiting muscles at their bound\n", checked, nlim);
  cr_assert(nlim > checked, "too few limiting muscles: %d in %d optima", nlim, checked);
}

Test(strength, balance_never_adds_strength) {
  // Each balance equation restricts the LP: the torque with more joints balanced is never larger.
  aswModel m;
  fixture_loadModel(&m, "corrected.yaml");
  unsigned long long st = 0x99887766ULL;
  for (int trial = 0; trial < 20; trial++) {
    double u[ASW_NANAT];
    randomAngles(u, &st);
    for (int act = 0; act < ASW_NACTION; act++) {
      aswStrength free_, all;
      cr_assert(asw_jointStrength(&m, u, act, 0, &free_) == ASW_OK);
      cr_assert(asw_jointStrength(&m, u, act, 15, &all) == ASW_OK);
      if (all.status == 0) {
        cr_assert(all.torque <= free_.torque + 1e-9 * fmax(1, fabs(free_.torque)),
                  "%s: balanced %.6g > held %.6g", asw_actionName(act), all.torque, free_.torque);
      }
    }
  }
}

Test(strength, bad_arguments) {
  aswModel m;
  fixture_loadModel(&m, "corrected.yaml");
  double u[ASW_NANAT] = {0};
  aswStrength s;
  cr_assert(asw_jointStrength(NULL, u, 0, 0, &s) == ASW_ERR_INVALID);
  cr_assert(asw_jointStrength(&m, u, ASW_NACTION, 0, &s) == ASW_ERR_INVALID);
  cr_assert(asw_jointStrength(&m, u, -1, 0, &s) == ASW_ERR_INVALID);
  cr_assert(asw_jointStrength(&m, u, 0, 16, &s) == ASW_ERR_INVALID);
  u[2] = NAN;
  cr_assert(asw_jointStrength(&m, u, 0, 0, &s) == ASW_ERR_INVALID);
  cr_assert_str_eq(asw_actionName(ASW_ACT_ELBOW_FLEXION), "elbow_flexion");
  cr_assert(asw_actionIndex("wrist_ulnar_deviation") == ASW_ACT_ULNAR_DEVIATION);
  cr_assert(asw_actionIndex("elbow") == -1);
}
