// test_reach.c: the reach envelope (geometry/reach.h) and the arm clearance
// (geometry/clearance.h), calling only the geometry headers and armsweep.h.
//
// Reference values are independent of the code under test: the Cardan angles of the sampled
// postures come back through the engine's own angle extraction (asw_angles), knob points are
// tested one by one against the envelope, the clearance rules are checked with boxes placed by
// hand around joint points, and the shipped rim file is compared with the torus built in code.
#include <criterion/criterion.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armsweep.h"
#include "aswg.h"
#include "clearance.h"
#include "fixtures.h"
#include "kinematics.h"
#include "reach.h"

static const double kPi = 3.14159265358979323846;
static const double kDeg = 3.14159265358979323846 / 180;

//------------------------------------------------------------------------------------------------
// Helpers

static void loadPaper(aswModel* m) {
  char path[1024];
  aswError err;
  fixture_path(path, sizeof(path), "engine/models/paper.yaml");
  cr_assert_eq(asw_loadModel(m, path, &err), ASW_OK, "%s", err.msg);
}

static double norm3(const double v[3]) {
  return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

// The bodies of every frame of the default turn (0 -> 180 deg in 8 s, 100 frames/s), solved
// with the engine's posture solver. Returns the frame count; *out is malloc'd.
static int solveDefaultTurn(aswBodies** out, const aswModel* m, const aswCockpit* c) {
  aswProfile p;
  asw_profileMinJerk(&p, 0, kPi, 8);
  const int nf = aswg_profileFrameCount(&p, 100);
  cr_assert_eq(nf, 801);
  aswBodies* b = malloc(sizeof(aswBodies) * (size_t)nf);
  cr_assert_not_null(b);
  aswOption opt;
  asw_defaultOption(&opt);
  aswData* d = asw_makeData(m);
  cr_assert_not_null(d);
  for (int i = 0; i < nf; i++) {
    double th, dth, ddth;
    asw_profileEval(&p, i / 100.0, &th, &dth, &ddth);
    aswFrame f;
    cr_assert_eq(asw_solvePosture(m, d, &opt, c, th, &f), ASW_OK);
    cr_assert(f.status == ASW_FRAME_OK || f.status == ASW_FRAME_JOINT_LIMIT, "frame %d: %s", i,
              asw_frameStatusName(f.status));
    b[i] = f.bodies;
  }
  asw_freeData(d);
  *out = b;
  return nf;
}

// A closed axis-aligned box [m] centred at c with half-size h.
static aswgMesh* boxMesh(const double c[3], double h) {
  double v[8][3];
  for (int i = 0; i < 8; i++) {
    v[i][0] = c[0] + ((i & 1) ? h : -h);
    v[i][1] = c[1] + ((i & 2) ? h : -h);
    v[i][2] = c[2] + ((i & 4) ? h : -h);
  }
  // Faces of the cube with vertices indexed by bits (x, y, z), outward.
  static const int t[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                               {2, 6, 7}, {2, 7, 3}, {1, 3, 7}, {1, 7, 5}, {0, 4, 6}, {0, 6, 2}};
  aswgMesh* m = NULL;
  aswError err;
  cr_assert_eq(aswg_meshFromTriangles(&m, &v[0][0], 8, &t[0][0], 12, &err), ASW_OK, "%s", err.msg);
  cr_assert(aswg_meshIsClosed(m));
  return m;
}

// The bodies at the reference posture with the elbow at `elbow` [rad].
static void referenceBodies(aswBodies* b, const aswModel* m, double elbow) {
  aswPose p;
  asw_referencePose(&p);
  p.elbow = elbow;
  asw_bodiesFromPose(m, &p, b);
}

// Joint point s of body k in the arm frame.
static void jointPoint(double out[3], const aswBodies* b, int k, const double s[3]) {
  const double* R = b->R[k];
  for (int r = 0; r < 3; r++)
    out[r] = b->pos[k][r] + R[3 * r] * s[0] + R[3 * r + 1] * s[1] + R[3 * r + 2] * s[2];
}

// The default cockpit parts: the shipped mesh (FIXED) and the default rim (GRIPPED).
static aswgClearance* defaultClearance(const aswCockpit* c, aswgMesh** fixed, aswgMesh** rim) {
  char path[1024];
  aswError err;
  fixture_path(path, sizeof(path), "geometry/cockpit-default.off");
  cr_assert_eq(aswg_meshLoad(fixed, path, 0.001, &err), ASW_OK, "%s", err.msg);
  cr_assert_eq(aswg_rimMesh(rim, c, ASWG_RIM_TUBE, &err), ASW_OK, "%s", err.msg);
  const aswgPart parts[2] = {{*fixed, "cockpit-default.off", ASWG_PART_FIXED},
                             {*rim, "rim", ASWG_PART_GRIPPED}};
  aswgClearance* cl = NULL;
  cr_assert_eq(aswg_clearanceCreate(&cl, parts, 2, &err), ASW_OK, "%s", err.msg);
  return cl;
}

// The default turn against the default cockpit: the paper model's postures frame by frame
// (solveDefaultTurn), the clearance handle of the shipped mesh and the rim (defaultClearance),
// the default arm shape.
typedef struct {
  aswModel m;
  aswCockpit c;
  aswBodies* b;
  int nf;
  aswgMesh *fixed, *rim;
  aswgClearance* cl;
  aswgArmShape s;
} DefaultTurn;

static void defaultTurn(DefaultTurn* t) {
  loadPaper(&t->m);
  asw_defaultCockpit(&t->c);
  t->b = NULL;
  t->nf = solveDefaultTurn(&t->b, &t->m, &t->c);
  t->fixed = t->rim = NULL;
  t->cl = defaultClearance(&t->c, &t->fixed, &t->rim);
  aswg_armShapeDefault(&t->s, &t->m);
}

static void defaultTurnFree(DefaultTurn* t) {
  aswg_clearanceFree(t->cl);
  aswg_meshFree(t->fixed);
  aswg_meshFree(t->rim);
  free(t->b);
}

//------------------------------------------------------------------------------------------------
// Sampling

// The sampled coordinates lie within the limits and come back as the angles alpha1-4, 8, 9
// through the engine's angle extraction (docs/model.md §5): the Cardan construction is the
// engine's.
Test(reach, coords_are_the_models_angles) {
  aswModel m;
  loadPaper(&m);
  int nchecked = 0, nbeyond = 0;
  for (size_t i = 0; i < 500; i += 7) {
    double q[ASWG_REACH_NCOORD];
    aswg_reachCoords(q, &m, i);
    for (int k = 0; k < ASWG_REACH_NCOORD; k++) {
      double lo, hi;
      aswg_reachLimits(&lo, &hi, &m, k);
      cr_assert(q[k] >= lo && q[k] <= hi, "sample %zu coordinate %d = %g outside %g..%g", i, k,
                q[k], lo, hi);
    }
    aswPose p;
    aswBodies b;
    double a[ASW_NANGLE];
    aswg_reachPose(&p, q);
    asw_bodiesFromPose(&m, &p, &b);
    asw_angles(&m, &b, a, NULL);
    const int ang[6] = {0, 1, 2, 3, 7, 8}, crd[6] = {0, 1, 2, 3, 5, 6};
    if (fabs(q[2]) < 89 * kDeg) {
      for (int j = 0; j < 6; j++) {
        cr_assert(fabs(a[ang[j]] - q[crd[j]]) < 1e-9, "sample %zu: alpha%d = %.12g, sampled %.12g",
                  i, ang[j] + 1, a[ang[j]], q[crd[j]]);
      }
      nchecked++;
    } else {
      // Abduction beyond 90 deg (alpha3 < -90): the extraction returns the equivalent Cardan
      // triple with |alpha3| <= 90 deg; it must give the same humerus orientation.
      double q2[ASWG_REACH_NCOORD] = {a[0], a[1], a[2], q[3], q[4], q[5], q[6]};
      aswPose p2;
      aswg_reachPose(&p2, q2);
      for (int r = 0; r < 9; r++)
        cr_assert(fabs(p2.Rh[r] - p.Rh[r]) < 1e-12, "sample %zu", i);
      nbeyond++;
    }
  }
  cr_assert(nchecked > 40 && nbeyond > 0, "%d checked, %d beyond 90 deg", nchecked, nbeyond);
}

// The sample is deterministic and the grip points stay within the arm's length.
Test(reach, sample_is_deterministic_and_within_arm_length) {
  aswModel m;
  loadPaper(&m);

  enum { N = 3000 };

  double* p1 = malloc(sizeof(double) * 3 * N);
  double* p2 = malloc(sizeof(double) * 3 * N);
  cr_assert_eq(aswg_reachSample(p1, &m, N), ASW_OK);
  cr_assert_eq(aswg_reachSample(p2, &m, N), ASW_OK);
  cr_assert_eq(memcmp(p1, p2, sizeof(double) * 3 * N), 0);
  // |OP| <= |OA| + |AD| + |DP| (docs/model.md §7), 0.5902 m for the paper model.
  double rmax = 0;
  for (int i = 0; i < N; i++)
    rmax = fmax(rmax, norm3(p1 + 3 * i));
  cr_assert(rmax <= 0.5903 && rmax > 0.57, "largest |OP| = %.4f m", rmax);
  cr_assert_eq(aswg_reachSample(NULL, &m, N), ASW_ERR_INVALID);
  cr_assert_eq(aswg_reachSample(p1, &m, 0), ASW_ERR_INVALID);
  free(p1);
  free(p2);
}

//------------------------------------------------------------------------------------------------
// Envelopes

// Every sampled grip point is inside its own envelope, hull and default alpha shape. And the
// default margin covers the envelope's erosion: the grip points of 200 000 further postures
// within the limits (the Halton samples after the envelope's own, all truly reachable) lie
// within aswg_reachDefaultMargin of it, so a sweep that filters with the margin never drops a
// reachable knob position.
Test(reach, samples_inside_own_envelope, .timeout = 300) {
  aswModel m;
  loadPaper(&m);
  const size_t n = ASWG_REACH_DEFAULT_SAMPLES, M = 200000;
  const double margin = aswg_reachDefaultMargin(&m);
  cr_assert(fabs(margin - 0.1 * aswk_maxReach(&m)) < 1e-15);
  double* p = malloc(sizeof(double) * 3 * (n + M));
  cr_assert_not_null(p);
  cr_assert_eq(aswg_reachSample(p, &m, n + M), ASW_OK);
  const int kinds[2] = {ASWG_HULL, ASWG_ALPHA};
  for (int k = 0; k < 2; k++) {
    aswgEnvelope* e = NULL;
    aswError err;
    cr_assert_eq(aswg_reachEnvelope(&e, &m, n, kinds[k], ASWG_REACH_DEFAULT_ALPHA, &err), ASW_OK,
                 "%s", err.msg);
    size_t out = 0;
    for (size_t i = 0; i < n; i++)
      out += aswg_envelopeInside(e, p + 3 * i) != 1;
    cr_assert_eq(out, 0, "kind %d: %zu of %zu sampled grip points outside", kinds[k], out, n);
    double worst = 0;
    for (size_t i = n; i < n + M; i++) {
      if (aswg_envelopeInside(e, p + 3 * i) == 1) continue;
      out++;
      worst = fmax(worst, aswg_envelopeDistance(e, p + 3 * i, NULL));
    }
    cr_log_info(
        "%s, %zu samples: %zu of %zu further reachable points outside, by up to %.1f mm "
        "(default margin %.1f mm)",
        kinds[k] == ASWG_HULL ? "hull" : "alpha shape", n, out, M, 1e3 * worst, 1e3 * margin);
    cr_assert(out > 0, "a sampled envelope is expected to miss some reachable points");
    cr_assert(worst < margin, "a reachable point lies %.1f mm outside (margin %.1f mm)",
              1e3 * worst, 1e3 * margin);
    aswg_envelopeFree(e);
  }
  free(p);
}

// docs/geometry.md: the paper model's envelope is smaller than the ball of its arm length
// (0.5902 m, 0.861 m^3) and larger than half of it; the alpha shape is inside the hull.
Test(reach, paper_volume_plausible, .timeout = 120) {
  aswModel m;
  loadPaper(&m);
  const double ball = 4.0 / 3.0 * kPi * pow(0.5902, 3);
  aswgEnvelope *h = NULL, *a = NULL;
  aswError err;
  cr_assert_eq(aswg_reachEnvelope(&h, &m, ASWG_REACH_DEFAULT_SAMPLES, ASWG_HULL, 0, &err), ASW_OK,
               "%s", err.msg);
  cr_assert_eq(aswg_reachEnvelope(&a, &m, ASWG_REACH_DEFAULT_SAMPLES, ASWG_ALPHA,
                                  ASWG_REACH_DEFAULT_ALPHA, &err),
               ASW_OK, "%s", err.msg);
  const double vh = aswg_envelopeVolume(h), va = aswg_envelopeVolume(a);
  cr_assert(vh < ball && vh > 0.5 * ball, "hull %.4f m^3, ball %.4f m^3", vh, ball);
  cr_assert(va < vh && va > 0.5 * ball, "alpha %.4f m^3, hull %.4f m^3", va, vh);
  cr_assert_float_eq(aswg_envelopeAlpha(a), ASWG_REACH_DEFAULT_ALPHA, 1e-15);
  // The shoulder centre is not reachable (no grip point comes within 0.098 m of O: elbow
  // flexion is limited): the alpha shape leaves it out, the hull does not.
  const double O[3] = {0, 0, 0};
  cr_assert_eq(aswg_envelopeInside(h, O), 1);
  cr_assert_eq(aswg_envelopeInside(a, O), 0);
  aswg_envelopeFree(h);
  aswg_envelopeFree(a);
}

// Tighter limits give a smaller envelope (both kinds).
Test(reach, tightened_limits_shrink_volume, .timeout = 120) {
  aswModel m, t;
  loadPaper(&m);
  t = m;
  t.alpha_min[0] = -30 * kDeg;  // flexion -30..60 instead of -90..135
  t.alpha_max[0] = 60 * kDeg;
  t.alpha_min[3] = -100 * kDeg;  // elbow -100..-30 instead of -140..0
  t.alpha_max[3] = -30 * kDeg;
  const int kinds[2] = {ASWG_HULL, ASWG_ALPHA};
  for (int k = 0; k < 2; k++) {
    aswgEnvelope *e = NULL, *f = NULL;
    aswError err;
    cr_assert_eq(aswg_reachEnvelope(&e, &m, 20000, kinds[k], ASWG_REACH_DEFAULT_ALPHA, &err),
                 ASW_OK, "%s", err.msg);
    cr_assert_eq(aswg_reachEnvelope(&f, &t, 20000, kinds[k], ASWG_REACH_DEFAULT_ALPHA, &err),
                 ASW_OK, "%s", err.msg);
    const double ve = aswg_envelopeVolume(e), vf = aswg_envelopeVolume(f);
    cr_assert(vf < 0.8 * ve, "kind %d: tightened %.4f m^3, full %.4f m^3", kinds[k], vf, ve);
    aswg_envelopeFree(e);
    aswg_envelopeFree(f);
  }
}

// Limits that leave no volume are an error with a message, never a crash.
Test(reach, empty_envelope_is_an_error) {
  aswModel m, z;
  loadPaper(&m);
  static int dummy;
  aswgEnvelope* e = (aswgEnvelope*)(void*)&dummy;  // must be reset to NULL on failure
  aswError err;

  // Every sampled range zero: one grip point.
  z = m;
  for (int i = 0; i < ASW_NANGLE; i++)
    z.alpha_max[i] = z.alpha_min[i];
  cr_assert_eq(aswg_reachEnvelope(&e, &z, 1000, ASWG_HULL, 0, &err), ASW_ERR_RANGE);
  cr_assert_null(e);
  cr_assert(strstr(err.msg, "1 distinct grip point") && strstr(err.msg, "empty"), "%s", err.msg);

  // Only the elbow moves: the grip points lie on a circle arc (one plane), no volume.
  z.alpha_min[3] = -140 * kDeg;
  z.alpha_max[3] = 0;
  cr_assert_eq(aswg_reachEnvelope(&e, &z, 1000, ASWG_ALPHA, 0, &err), ASW_ERR_RANGE);
  cr_assert_null(e);
  cr_assert(strstr(err.msg, "without volume") && strstr(err.msg, "pennestri2007"), "%s", err.msg);

  // Bad arguments.
  z = m;
  z.alpha_min[3] = 0.1;  // min > max
  cr_assert_eq(aswg_reachEnvelope(&e, &z, 1000, ASWG_HULL, 0, &err), ASW_ERR_INVALID);
  cr_assert(strstr(err.msg, "alpha4"), "%s", err.msg);
  cr_assert_eq(aswg_reachEnvelope(&e, &m, 3, ASWG_HULL, 0, &err), ASW_ERR_INVALID);
  cr_assert_eq(aswg_reachEnvelope(&e, &m, 1000, 7, 0, &err), ASW_ERR_INVALID);
  cr_assert_eq(aswg_reachEnvelope(&e, NULL, 1000, ASWG_HULL, 0, &err), ASW_ERR_INVALID);
  cr_assert_eq(aswg_reachEnvelope(NULL, &m, 1000, ASWG_HULL, 0, NULL), ASW_ERR_INVALID);
  // An alpha too small for any tetrahedron.
  cr_assert_eq(aswg_reachEnvelope(&e, &m, 1000, ASWG_ALPHA, 1e-12, &err), ASW_ERR_NUMERIC);
  cr_assert_null(e);
}

//------------------------------------------------------------------------------------------------
// Knob path share

// The default cockpit's knob path is inside the default envelope within the default margin; a
// cockpit 2 m away is not.
Test(reach, knob_path_share_default_and_far, .timeout = 120) {
  aswModel m;
  loadPaper(&m);
  aswgEnvelope* e = NULL;
  aswError err;
  cr_assert_eq(aswg_reachEnvelope(&e, &m, ASWG_REACH_DEFAULT_SAMPLES, ASWG_REACH_DEFAULT_KIND,
                                  ASWG_REACH_DEFAULT_ALPHA, &err),
               ASW_OK, "%s", err.msg);
  aswCockpit c;
  asw_defaultCockpit(&c);
  aswProfile p;
  asw_profileMinJerk(&p, 0, kPi, 8);
  double share = -1;
  int first = 99;
  // Towards 9 o'clock (the arm adducted and turned in, with internal rotation limited to
  // Table 1's 45 deg, docs/model.md §5) the path runs along the boundary of the reach set: from
  // frame 596 on it is up to 12.7 mm outside the bare envelope of 50 000 samples, which more
  // samples close (200 000: 2.4 mm; docs/geometry.md). That is the sampled envelope's erosion,
  // which the default margin (10 % of the arm, 59 mm) covers; without a margin the share is
  // below 1 (it was 1 when alpha2 was read as external rotation).
  cr_assert_eq(aswg_knobPathShare(&share, &first, e, &c, &p, 100, 0), ASW_OK);
  cr_log_info("default knob path, no margin: share %.4f, first frame out %d", share, first);
  cr_assert(share > 0.5 && share < 1 && first > 400, "share %.6f, first out %d", share, first);
  cr_assert_eq(aswg_knobPathShare(&share, &first, e, &c, &p, 100, aswg_reachDefaultMargin(&m)),
               ASW_OK);
  cr_assert_float_eq(share, 1.0, 1e-15, "share %.6f, first out %d", share, first);
  cr_assert_eq(first, -1);

  aswCockpit far = c;
  far.center[0] += 2.0;
  cr_assert_eq(aswg_knobPathShare(&share, &first, e, &far, &p, 100, 0), ASW_OK);
  cr_assert_float_eq(share, 0.0, 1e-15);
  cr_assert_eq(first, 0);
  cr_assert_eq(aswg_knobPathShare(&share, &first, NULL, &c, &p, 100, 0), ASW_ERR_INVALID);
  cr_assert_eq(aswg_knobPathShare(&share, &first, e, &c, &p, 0, 0), ASW_ERR_INVALID);
  aswg_envelopeFree(e);
}

// A path that leaves the envelope part of the way: the share and the first frame outside agree
// with a frame-by-frame test, and a left arm on the mirrored cockpit gives the same answer.
Test(reach, knob_path_share_partial_and_mirrored) {
  aswModel m;
  loadPaper(&m);
  aswgEnvelope *e = NULL, *el = NULL;
  aswError err;
  cr_assert_eq(aswg_reachEnvelope(&e, &m, 20000, ASWG_HULL, 0, &err), ASW_OK, "%s", err.msg);
  aswCockpit c;
  asw_defaultCockpit(&c);
  c.center[0] = 0.50;  // a wheel 100 mm farther: the top of the rim goes out of reach
  c.center[2] = 0.05;
  aswProfile p;
  asw_profileMinJerk(&p, 0, kPi, 2);
  double share;
  int first;
  cr_assert_eq(aswg_knobPathShare(&share, &first, e, &c, &p, 50, 0), ASW_OK);
  int in = 0, f0 = -1;
  const int nf = aswg_profileFrameCount(&p, 50);
  cr_assert_eq(nf, 101);
  for (int i = 0; i < nf; i++) {
    double th, d1, d2, P[3];
    asw_profileEval(&p, i / 50.0, &th, &d1, &d2);
    asw_knobPose(&c, th, P, NULL, NULL, NULL, NULL);
    if (aswg_envelopeInside(e, P) == 1) {
      in++;
    } else if (f0 < 0) {
      f0 = i;
    }
  }
  cr_assert(in > 0 && in < nf, "inside %d of %d: the case must be partial", in, nf);
  cr_assert_float_eq(share, (double)in / nf, 1e-15);
  cr_assert_eq(first, f0);

  // Left arm: the envelope is the same (arm frame), the cockpit is the mirror image.
  aswCockpit left = c;
  left.side = ASW_LEFT;
  left.center[1] = -c.center[1];
  left.knob_angle = -c.knob_angle;
  aswProfile pl;
  asw_profileMinJerk(&pl, 0, -kPi, 2);
  double sl;
  int fl;
  cr_assert_eq(aswg_reachEnvelope(&el, &m, 20000, ASWG_HULL, 0, &err), ASW_OK, "%s", err.msg);
  cr_assert_eq(aswg_knobPathShare(&sl, &fl, el, &left, &pl, 50, 0), ASW_OK);
  cr_assert_float_eq(sl, share, 1e-15);
  cr_assert_eq(fl, first);

  // With a margin, a frame outside counts as inside when it lies within the margin of the
  // envelope: the same share as a frame-by-frame test with aswg_envelopeDistance.
  const double margins[3] = {0.01, 0.03, 1.0};
  for (int k = 0; k < 3; k++) {
    cr_assert_eq(aswg_knobPathShare(&share, &first, e, &c, &p, 50, margins[k]), ASW_OK);
    int inm = 0, fm = -1;
    for (int i = 0; i < nf; i++) {
      double th, d1, d2, P[3];
      asw_profileEval(&p, i / 50.0, &th, &d1, &d2);
      asw_knobPose(&c, th, P, NULL, NULL, NULL, NULL);
      if (aswg_envelopeInside(e, P) == 1 || aswg_envelopeDistance(e, P, NULL) <= margins[k]) {
        inm++;
      } else if (fm < 0) {
        fm = i;
      }
    }
    cr_assert(inm >= in);
    cr_assert_float_eq(share, (double)inm / nf, 1e-15, "margin %g m", margins[k]);
    cr_assert_eq(first, fm);
  }
  cr_assert_eq(share, 1.0, "a 1 m margin takes in the whole path");
  cr_assert_eq(aswg_knobPathShare(&share, &first, e, &c, &p, 50, -1e-3), ASW_ERR_INVALID);
  cr_assert_eq(aswg_knobPathShare(&share, &first, e, &c, &p, 50, (double)NAN), ASW_ERR_INVALID);
  aswg_envelopeFree(e);
  aswg_envelopeFree(el);
}

//------------------------------------------------------------------------------------------------
// Clearance

// Default capsules scale with the model's stature.
Test(reach, arm_shape_scales_with_stature) {
  aswModel m, s;
  loadPaper(&m);
  cr_assert_eq(asw_scaleModel(&s, &m, 1.9, 90), ASW_OK);
  aswgArmShape a, b;
  aswg_armShapeDefault(&a, &m);
  aswg_armShapeDefault(&b, &s);
  cr_assert_float_eq(a.radius[ASW_HUMERUS], ASWG_ARM_RADIUS_HUMERUS, 1e-15);
  cr_assert_float_eq(a.radius[ASW_HAND], ASWG_ARM_RADIUS_HAND, 1e-15);
  for (int k = 0; k < ASWG_NSEGMENT; k++) {
    cr_assert_float_eq(b.radius[k], a.radius[k] * 1.9 / 1.741, 1e-14);
  }
  cr_assert_float_eq(b.hand_extension, a.hand_extension * 1.9 / 1.741, 1e-14);
}

// The capsule axes: humerus O -> elbow midpoint, ulna B -> C, radius A -> D, hand D -> beyond P.
Test(reach, capsule_axes_at_reference_posture) {
  aswModel m;
  loadPaper(&m);
  aswBodies b;
  referenceBodies(&b, &m, 0);
  aswgArmShape s;
  aswg_armShapeDefault(&s, &m);
  double a[4][3], e[4][3];
  aswg_armCapsules(a, e, &m, &s, &b, ASW_RIGHT);
  // Table 3 in the reference posture (docs/model.md §1): O at 0, the elbow at z = -280 mm,
  // D at z = -520 mm, P at (0, -16, -590) mm; the hand tip 15 mm below P.
  cr_assert(norm3(a[ASW_HUMERUS]) < 1e-12);
  cr_assert_float_eq(e[ASW_HUMERUS][2], -0.280, 1e-12);
  cr_assert_float_eq(e[ASW_HUMERUS][1], 0.0, 1e-12);
  cr_assert_float_eq(a[ASW_RADIUS][1], -0.016, 1e-12);  // A, lateral
  cr_assert_float_eq(a[ASW_ULNA][1], 0.016, 1e-12);     // B, medial
  cr_assert_float_eq(e[ASW_RADIUS][2], -0.520, 1e-12);
  cr_assert_float_eq(e[ASW_HAND][2], -0.605, 1e-12);
  cr_assert_float_eq(e[ASW_HAND][1], -0.016, 1e-12);
  // Left arm: the mirror image.
  double al[4][3], el[4][3];
  aswg_armCapsules(al, el, &m, &s, &b, ASW_LEFT);
  for (int k = 0; k < 4; k++) {
    cr_assert_float_eq(al[k][1], -a[k][1], 1e-15);
    cr_assert_float_eq(el[k][0], e[k][0], 1e-15);
  }
}

// The default turn against the default cockpit (shipped mesh + rim) clears every segment.
Test(reach, default_turn_clears_default_cockpit, .timeout = 120) {
  DefaultTurn T;
  defaultTurn(&T);
  cr_assert_eq(aswg_clearanceTriangleCount(T.cl, ASW_HAND), 24);  // two boxes, no rim
  cr_assert_eq(aswg_clearanceTriangleCount(T.cl, ASW_HUMERUS), 24 + 2 * ASWG_RIM_NU * ASWG_RIM_NV);
  double mn[4] = {(double)INFINITY, (double)INFINITY, (double)INFINITY, (double)INFINITY};
  for (int i = 0; i < T.nf; i++) {
    double d[4];
    int hit = -1;
    cr_assert_eq(aswg_clearanceEval(d, &hit, T.cl, &T.m, &T.s, &T.b[i], ASW_RIGHT), ASW_OK);
    cr_assert_eq(hit, 0, "frame %d: interference (%.1f %.1f %.1f %.1f mm)", i, 1e3 * d[0],
                 1e3 * d[1], 1e3 * d[2], 1e3 * d[3]);
    for (int k = 0; k < 4; k++)
      mn[k] = fmin(mn[k], d[k]);
  }
  for (int k = 0; k < 4; k++) {
    cr_assert(mn[k] > 0 && isfinite(mn[k]), "%s: min clearance %.2f mm", asw_bodyName(k),
              1e3 * mn[k]);
  }
  defaultTurnFree(&T);
}

// The shipped rim file is the torus aswg_rimMesh builds (same vertices to file precision).
Test(reach, rim_file_matches_rim_mesh) {
  aswCockpit c;
  asw_defaultCockpit(&c);
  char path[1024];
  aswError err;
  aswgMesh *file = NULL, *code = NULL;
  fixture_path(path, sizeof(path), "geometry/cockpit-default-rim.off");
  cr_assert_eq(aswg_meshLoad(&file, path, 0.001, &err), ASW_OK, "%s", err.msg);
  cr_assert_eq(aswg_rimMesh(&code, &c, ASWG_RIM_TUBE, &err), ASW_OK, "%s", err.msg);
  cr_assert_eq(aswg_meshTriangleCount(file), aswg_meshTriangleCount(code));
  cr_assert_eq(aswg_meshVertexCount(file), aswg_meshVertexCount(code));
  for (int i = 0; i < 50; i++) {
    const double p[3] = {0.3 + 0.004 * i, 0.1 + 0.003 * i, -0.3 + 0.006 * i};
    double d1, d2;
    cr_assert_eq(aswg_meshPointDistance(file, p, &d1, NULL), ASW_OK);
    cr_assert_eq(aswg_meshPointDistance(code, p, &d2, NULL), ASW_OK);
    cr_assert(fabs(d1 - d2) < 1e-9, "point %d: %.12g vs %.12g m", i, d1, d2);
  }
  aswg_meshFree(file);
  aswg_meshFree(code);
}

// A box through the elbow at the reference posture interferes with the humerus and the forearm;
// the same box mirrored interferes the same way with a left arm.
Test(reach, box_through_elbow_interferes) {
  aswModel m;
  loadPaper(&m);
  aswBodies b;
  referenceBodies(&b, &m, 0);
  double A[3], B[3], mid[3];
  jointPoint(A, &b, ASW_HUMERUS, m.pA_h);
  jointPoint(B, &b, ASW_HUMERUS, m.pB_h);
  for (int i = 0; i < 3; i++)
    mid[i] = 0.5 * (A[i] + B[i]);
  aswgMesh* box = boxMesh(mid, 0.02);
  const aswgPart part = {box, "elbow box", ASWG_PART_FIXED};
  aswgClearance* cl = NULL;
  aswError err;
  cr_assert_eq(aswg_clearanceCreate(&cl, &part, 1, &err), ASW_OK, "%s", err.msg);
  aswgArmShape s;
  aswg_armShapeDefault(&s, &m);
  double d[4];
  int hit = 0;
  cr_assert_eq(aswg_clearanceEval(d, &hit, cl, &m, &s, &b, ASW_RIGHT), ASW_OK);
  cr_assert_eq(hit, 1);
  // Every arm axis near the elbow crosses the box surface (the humerus ends at the box centre,
  // ulna and radius start inside it): clearance -radius exactly (contact decided exactly).
  cr_assert_float_eq(d[ASW_HUMERUS], -s.radius[ASW_HUMERUS], 1e-12);
  cr_assert_float_eq(d[ASW_ULNA], -s.radius[ASW_ULNA], 1e-12);
  cr_assert_float_eq(d[ASW_RADIUS], -s.radius[ASW_RADIUS], 1e-12);
  cr_assert(d[ASW_HAND] > 0.1, "hand %.4f m", d[ASW_HAND]);

  // An abducted arm (elbow 0.2 m lateral), a box around its elbow: a left arm meets the
  // mirrored box exactly as the right arm meets the box, and misses the unmirrored one.
  const double q[ASWG_REACH_NCOORD] = {20 * kDeg, 0, -45 * kDeg, -60 * kDeg, -90 * kDeg, 0, 0};
  aswPose pa;
  aswBodies ba;
  aswg_reachPose(&pa, q);
  asw_bodiesFromPose(&m, &pa, &ba);
  jointPoint(A, &ba, ASW_HUMERUS, m.pA_h);
  jointPoint(B, &ba, ASW_HUMERUS, m.pB_h);
  for (int i = 0; i < 3; i++)
    mid[i] = 0.5 * (A[i] + B[i]);
  cr_assert(mid[1] < -0.15, "elbow y = %.3f m", mid[1]);
  const double mm[3] = {mid[0], -mid[1], mid[2]};
  aswgMesh *boxr = boxMesh(mid, 0.03), *boxl = boxMesh(mm, 0.03);
  const aswgPart partr = {boxr, "elbow box", ASWG_PART_FIXED};
  const aswgPart partl = {boxl, "mirrored elbow box", ASWG_PART_FIXED};
  aswgClearance *clr = NULL, *cll = NULL;
  cr_assert_eq(aswg_clearanceCreate(&clr, &partr, 1, &err), ASW_OK, "%s", err.msg);
  cr_assert_eq(aswg_clearanceCreate(&cll, &partl, 1, &err), ASW_OK, "%s", err.msg);
  double dr[4], dl[4], dx[4];
  cr_assert_eq(aswg_clearanceEval(dr, &hit, clr, &m, &s, &ba, ASW_RIGHT), ASW_OK);
  cr_assert_eq(hit, 1);
  cr_assert_eq(aswg_clearanceEval(dl, &hit, cll, &m, &s, &ba, ASW_LEFT), ASW_OK);
  cr_assert_eq(hit, 1);
  for (int k = 0; k < 4; k++)
    cr_assert(fabs(dl[k] - dr[k]) < 1e-12, "%s", asw_bodyName(k));
  cr_assert_eq(aswg_clearanceEval(dx, &hit, clr, &m, &s, &ba, ASW_LEFT), ASW_OK);
  cr_assert_eq(hit, 0, "a left arm reaches the right arm's box");
  aswg_clearanceFree(cl);
  aswg_clearanceFree(clr);
  aswg_clearanceFree(cll);
  aswg_meshFree(box);
  aswg_meshFree(boxr);
  aswg_meshFree(boxl);
}

// The grip rule: a part around the wrist counts against the hand and the forearm when FIXED,
// and against neither when GRIPPED (the hand holds it; the forearm only outside the wrist zone).
Test(reach, gripped_part_excludes_hand_and_wrist) {
  aswModel m;
  loadPaper(&m);
  aswBodies b;
  referenceBodies(&b, &m, -80 * kDeg);
  double D[3];
  jointPoint(D, &b, ASW_RADIUS, m.pD_r);
  aswgMesh* box = boxMesh(D, 0.005);
  aswgArmShape s;
  aswg_armShapeDefault(&s, &m);
  aswError err;
  double d[4];
  int hit;
  aswgClearance* cl = NULL;
  const aswgPart fixed = {box, "wrist box", ASWG_PART_FIXED};
  cr_assert_eq(aswg_clearanceCreate(&cl, &fixed, 1, &err), ASW_OK, "%s", err.msg);
  cr_assert_eq(aswg_clearanceEval(d, &hit, cl, &m, &s, &b, ASW_RIGHT), ASW_OK);
  cr_assert_eq(hit, 1);
  cr_assert(d[ASW_HAND] < 0 && d[ASW_RADIUS] < 0, "hand %.4f radius %.4f", d[ASW_HAND],
            d[ASW_RADIUS]);
  aswg_clearanceFree(cl);

  const aswgPart gripped = {box, "wrist box", ASWG_PART_GRIPPED};
  cr_assert_eq(aswg_clearanceCreate(&cl, &gripped, 1, &err), ASW_OK, "%s", err.msg);
  cr_assert_eq(aswg_clearanceEval(d, &hit, cl, &m, &s, &b, ASW_RIGHT), ASW_OK);
  cr_assert_eq(hit, 0, "%.4f %.4f %.4f %.4f", d[0], d[1], d[2], d[3]);
  cr_assert(isinf(d[ASW_HAND]) && d[ASW_HAND] > 0);
  cr_assert_eq(aswg_clearanceTriangleCount(cl, ASW_HAND), 0);
  // The radius axis stops 42.5 mm before D: the box (corners 8.7 mm from D) is then at least
  // 42.5 - 8.7 - 25.4 = 8.4 mm away.
  cr_assert(d[ASW_RADIUS] > 0.0084 - 1e-9 && d[ASW_RADIUS] < 0.0175, "radius %.4f m",
            d[ASW_RADIUS]);
  aswg_clearanceFree(cl);
  aswg_meshFree(box);

  // Bad arguments.
  cr_assert_eq(aswg_clearanceCreate(&cl, NULL, 0, &err), ASW_ERR_INVALID);
  const aswgPart none = {NULL, "door", ASWG_PART_FIXED};
  cr_assert_eq(aswg_clearanceCreate(&cl, &none, 1, &err), ASW_ERR_INVALID);
  cr_assert_null(cl);
  cr_assert(strstr(err.msg, "'door'"), "%s", err.msg);
  cr_assert_eq(aswg_clearanceEval(d, &hit, NULL, &m, &s, &b, ASW_RIGHT), ASW_ERR_INVALID);
}

// Per-frame queries from several OpenMP threads on one shared handle equal the serial ones.
Test(reach, parallel_clearance_equals_serial, .timeout = 120) {
  enum { NT = 4 };

  DefaultTurn T;
  defaultTurn(&T);
  double* ser = malloc(sizeof(double) * 5 * (size_t)T.nf);
  double* par = malloc(sizeof(double) * 5 * (size_t)T.nf);
  for (int i = 0; i < T.nf; i++) {
    int hit;
    cr_assert_eq(aswg_clearanceEval(ser + 5 * i, &hit, T.cl, &T.m, &T.s, &T.b[i], ASW_RIGHT),
                 ASW_OK);
    ser[5 * i + 4] = hit;
  }
  int team = 0, bad = 0;
#pragma omp parallel for num_threads(NT) schedule(dynamic, 7) reduction(+ : bad)
  for (int i = T.nf - 1; i >= 0; i--) {  // reverse order, interleaved across threads
    if (i == T.nf - 1) {
#pragma omp atomic write
      team = omp_get_num_threads();
    }
    int hit;
    bad += aswg_clearanceEval(par + 5 * i, &hit, T.cl, &T.m, &T.s, &T.b[i], ASW_RIGHT) != ASW_OK;
    par[5 * i + 4] = hit;
  }
  cr_assert_eq(team, NT);
  cr_assert_eq(bad, 0);
  cr_assert_eq(memcmp(ser, par, sizeof(double) * 5 * (size_t)T.nf), 0, "parallel results differ");
  free(ser);
  free(par);
  defaultTurnFree(&T);
}
