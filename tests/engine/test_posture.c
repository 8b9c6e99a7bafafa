// test_posture.c: engine/src/posture.c (Eq. 4) along the shipped default turn, against an
// independent NLopt SLSQP solution in body coordinates (tests/common/ref_posture.c); reach,
// NaN input, the mirrored left arm, velocities and accelerations, branch jumps, and the
// steering-angle profiles of engine/src/cockpit.c that drive the posture sequence.
//
// Model: fixture_paperKinematics() (Tables 1, 3, 4 typed in), not the model-file loader.
#include <criterion/criterion.h>
#include <criterion/logging.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "armsweep.h"
#include "fixtures.h"
#include "kinematics.h"
#include "ref_posture.h"

static const double DEG = M_PI / 180;

// Workspaces are tracked so that a failed assertion (which ends the test early) leaks nothing.
enum { MAXDATA = 8 };

static aswData* live[MAXDATA];

static aswData* newData(const aswModel* m) {
  aswData* d = asw_makeData(m);
  cr_assert(d, "asw_makeData failed");
  for (int i = 0; i < MAXDATA; i++) {
    if (!live[i]) {
      live[i] = d;
      return d;
    }
  }
  cr_assert_fail("more than %d workspaces", MAXDATA);
  return NULL;
}

static void dropData(aswData* d) {
  for (int i = 0; i < MAXDATA; i++) {
    if (live[i] == d) live[i] = NULL;
  }
  asw_freeData(d);
}

static char tmpdir[64];  // temporary directory of the CSV tests ("" if none)

static void cleanup(void) {
  for (int i = 0; i < MAXDATA; i++) {
    if (live[i]) asw_freeData(live[i]);
    live[i] = NULL;
  }
  if (tmpdir[0]) rmdir(tmpdir);
  tmpdir[0] = '\0';
}

TestSuite(posture, .fini = cleanup);

// The shipped default turn: default cockpit, min-jerk 0 -> pi over 8 s, sampled at 100 Hz.
enum { TURN_FRAMES = 801 };

static const double TURN_RATE = 100;  // [Hz]

static double turnTheta(int i, double* dtheta, double* ddtheta) {
  aswProfile p;
  double th;
  asw_profileMinJerk(&p, 0, M_PI, 8);
  asw_profileEval(&p, i / TURN_RATE, &th, dtheta, ddtheta);
  return th;
}

static void transpose3(double out[9], const double in[9]) {
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++)
      out[3 * j + i] = in[3 * i + j];
  }
}

static void cross3(double r[3], const double a[3], const double b[3]) {
  double t[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  memcpy(r, t, sizeof(t));
}

static double norm(const double* v, int n) {
  double s = 0;
  for (int i = 0; i < n; i++)
    s += v[i] * v[i];
  return sqrt(s);
}

static double maxJointDiff(const aswPose* a, const aswPose* b) {
  double dx[ASW_NDOF], mx = 0;
  aswk_diff(dx, a, b);
  for (int i = 0; i < ASW_NDOF; i++)
    mx = fmax(mx, fabs(dx[i]));
  return mx;
}

static double maxBodyDiff(const aswBodies* a, const aswBodies* b) {
  double mx = 0;
  for (int k = 0; k < ASW_NBODY; k++) {
    for (int c = 0; c < 3; c++)
      mx = fmax(mx, fabs(a->pos[k][c] - b->pos[k][c]));
    for (int c = 0; c < 9; c++)
      mx = fmax(mx, fabs(a->R[k][c] - b->R[k][c]));
  }
  return mx;
}

// Largest excursion of the angles beyond the Table 1 limits [rad] (negative: inside).
static double limitViolation(const aswModel* m, const double alpha[ASW_NANGLE]) {
  double v = -INFINITY;
  for (int i = 0; i < ASW_NANGLE; i++) {
    v = fmax(v, m->alpha_min[i] - alpha[i]);
    v = fmax(v, alpha[i] - m->alpha_max[i]);
  }
  return v;
}

// Every computed number of a frame is finite (theta, dtheta, ddtheta are inputs).
static int frameFinite(const aswFrame* f) {
  const double* groups[] = {
      f->pose.Rh,           &f->pose.elbow,     &f->pose.pronation, f->pose.wrist,
      &f->bodies.pos[0][0], &f->bodies.R[0][0], f->alpha,           &f->H,
      &f->vel[0][0],        &f->omega[0][0],    &f->acc[0][0],      &f->domega[0][0],
      &f->grip_residual,    &f->stationarity};
  const int sizes[] = {9, 1, 1, 2, 12, 36, 9, 1, 12, 12, 12, 12, 1, 1};
  for (size_t g = 0; g < sizeof(sizes) / sizeof(sizes[0]); g++) {
    for (int i = 0; i < sizes[g]; i++) {
      if (!isfinite(groups[g][i])) return 0;
    }
  }
  return 1;
}

//------------------------------------------------------------------------------------------------
// 4. The default turn, frame by frame, against SLSQP in body coordinates

Test(posture, default_turn_against_slsqp) {
  aswModel m;
  fixture_paperKinematics(&m);
  aswCockpit c;
  asw_defaultCockpit(&c);
  aswOption opt;
  asw_defaultOption(&opt);
  aswData* d = newData(&m);
  cr_assert(d);
  // Every one of the 801 frames (about 1 s at -O2, a few s under ASan).
  double maxres = 0, maxstat = 0, maxdH = 0, maxda = 0, maxref = 0, maxrefstat = 0;
  int nlimit = 0, nok = 0, nflagchk = 0, maxevals = 0, refbad = 0;
  aswFrame f, prev;
  for (int i = 0; i < TURN_FRAMES; i++) {
    const double th = turnTheta(i, NULL, NULL);
    cr_assert_eq(asw_solvePosture(&m, d, &opt, &c, th, &f), ASW_OK);
    cr_assert(f.status == ASW_FRAME_OK || f.status == ASW_FRAME_JOINT_LIMIT, "frame %d: status %s",
              i, asw_frameStatusName(f.status));
    cr_assert(!(f.flags & ASW_WARN_BRANCH_JUMP), "frame %d: branch jump on the smooth turn", i);
    double stat = 0, res = 0;
    cr_assert_eq(asw_checkStationarity(&m, &c, th, &f.bodies, &stat, &res, NULL), ASW_OK);
    maxres = fmax(maxres, res);
    maxstat = fmax(maxstat, stat);
    cr_assert(res < 1e-10, "frame %d: constraint residual %.3e m", i, res);
    cr_assert(stat < 1e-8, "frame %d: Eq. 4 stationarity %.3e", i, stat);
    cr_assert(f.grip_residual < 1e-10, "frame %d: grip residual %.3e", i, f.grip_residual);

    // Joint-limit flagging both ways (the engine allows 1e-9 rad of rounding at a limit).
    double viol = limitViolation(&m, f.alpha);
    if (viol > 2e-9) {
      cr_assert_eq(f.status, ASW_FRAME_JOINT_LIMIT, "frame %d: %.3e rad beyond a limit", i, viol);
      nflagchk++;
    } else if (viol < 0) {
      cr_assert_eq(f.status, ASW_FRAME_OK, "frame %d: inside the limits but flagged", i);
      nflagchk++;
    }
    nlimit += f.status == ASW_FRAME_JOINT_LIMIT;
    nok += f.status == ASW_FRAME_OK;

    // Independent solution from the engine's own warm start: the previous frame's posture
    // (frame 0: the frame-0 posture moved by 0.03 rad in every joint coordinate).
    aswGrip g;
    asw_grip(&c, th, &g);
    aswBodies start, ref;
    if (i > 0) {
      start = prev.bodies;
    } else {
      aswPose p0 = f.pose;
      const double dx[ASW_NDOF] = {0.03, -0.03, 0.03, 0.03, -0.03, 0.03, -0.03};
      aswk_step(&p0, dx);
      asw_bodiesFromPose(&m, &p0, &start);
    }
    refInfo info;
    ref_solveBodies(&m, &g, &start, NULL, &ref, &info);
    double aref[ASW_NANGLE], rstat = 0, rres = 0;
    asw_angles(&m, &ref, aref, NULL);
    asw_checkStationarity(&m, &c, th, &ref, &rstat, &rres, NULL);
    // SLSQP stops on its step size with a first-order residual of up to a few 1e-6 where
    // the wheel barely moves (its H is then within 1e-10 of the engine's): a loose sanity
    // bound, the comparison itself is on H and alpha.
    if (!(rres < 1e-10 && rstat < 1e-5)) refbad++;
    maxref = fmax(maxref, rres);
    maxrefstat = fmax(maxrefstat, rstat);
    maxevals = info.evals > maxevals ? info.evals : maxevals;
    double dH = fabs(info.H - f.H), da = 0;
    for (int k = 0; k < ASW_NANGLE; k++)
      da = fmax(da, fabs(aref[k] - f.alpha[k]));
    maxdH = fmax(maxdH, dH);
    maxda = fmax(maxda, da);
    cr_assert(dH < 1e-6, "frame %d: H %.15g vs SLSQP %.15g", i, f.H, info.H);
    cr_assert(da < 1e-4, "frame %d: alpha differs from SLSQP by %.3e rad", i, da);
    prev = f;
  }
  dropData(d);
  cr_log_info(
      "default turn, %d frames: %d converged, %d joint-limit (flagging checked on %d); "
      "max |Phi| %.3e m, max Eq. 4 residual %.3e",
      TURN_FRAMES, nok, nlimit, nflagchk, maxres, maxstat);
  cr_log_info(
      "SLSQP (24 body coordinates): max |dH| %.3e, max |d alpha| %.3e rad, its |Phi| "
      "<= %.3e, its Eq. 4 residual <= %.3e, <= %d evaluations per frame",
      maxdH, maxda, maxref, maxrefstat, maxevals);
  cr_assert_eq(refbad, 0, "the reference solver did not converge on %d frames", refbad);
  cr_assert_eq(nok + nlimit, TURN_FRAMES);
}

Test(posture, slsqp_joint_coordinates_agree) {
  // The benchmark's SLSQP in the 7 joint coordinates solves the same problem: every 10th frame
  // of the default turn from the engine's previous-frame posture.
  aswModel m;
  fixture_paperKinematics(&m);
  aswCockpit c;
  asw_defaultCockpit(&c);
  aswData* d = newData(&m);
  aswFrame f, prev;
  double maxdH = 0, maxda = 0, maxres = 0;
  int nframe = 0;
  for (int i = 0; i < TURN_FRAMES; i++) {
    const double th = turnTheta(i, NULL, NULL);
    asw_solvePosture(&m, d, NULL, &c, th, &f);
    if (i % 10 == 1) {
      aswGrip g;
      aswPose out;
      refInfo info;
      asw_grip(&c, th, &g);
      ref_solveJoints(&m, &g, &prev.pose, NULL, &out, &info);
      aswBodies b;
      double al[ASW_NANGLE];
      asw_bodiesFromPose(&m, &out, &b);
      asw_angles(&m, &b, al, NULL);
      maxdH = fmax(maxdH, fabs(info.H - f.H));
      for (int k = 0; k < ASW_NANGLE; k++)
        maxda = fmax(maxda, fabs(al[k] - f.alpha[k]));
      maxres = fmax(maxres, info.residual);
      nframe++;
    }
    prev = f;
  }
  dropData(d);
  cr_log_info(
      "SLSQP (7 joint coordinates), %d frames: max |dH| %.3e, max |d alpha| %.3e rad, "
      "max |g| %.3e",
      nframe, maxdH, maxda, maxres);
  cr_assert(maxdH < 1e-6 && maxda < 1e-4, "SLSQP in joint coordinates disagrees: %.3e %.3e", maxdH,
            maxda);
  cr_assert(maxres < 1e-10, "SLSQP grip residual %.3e", maxres);
}

Test(posture, frame_reports_stationarity) {
  // With check_stationarity set, aswFrame.stationarity is the Eq. 4 residual in body
  // coordinates: it must be the value asw_checkStationarity gives for the frame's bodies.
  aswModel m;
  fixture_paperKinematics(&m);
  aswCockpit c;
  asw_defaultCockpit(&c);
  aswData* d = newData(&m);
  aswOption opt;
  asw_defaultOption(&opt);
  opt.check_stationarity = 1;
  double maxdiff = 0, maxrel = 0;
  for (int i = 0; i < TURN_FRAMES; i += 100) {
    aswFrame f;
    const double th = turnTheta(i, NULL, NULL);
    asw_solvePosture(&m, d, &opt, &c, th, &f);
    double stat = 0;
    asw_checkStationarity(&m, &c, th, &f.bodies, &stat, NULL, NULL);
    maxdiff = fmax(maxdiff, fabs(f.stationarity - stat));
    maxrel = fmax(maxrel, fabs(f.stationarity - stat) / fmax(stat, 1e-300));
    cr_assert(fabs(f.stationarity - stat) <= 1e-3 * stat + 1e-16,
              "frame %d: aswFrame.stationarity = %.3e, asw_checkStationarity = %.3e", i,
              f.stationarity, stat);
  }
  dropData(d);
  cr_log_info("aswFrame.stationarity vs asw_checkStationarity: max difference %.3e", maxdiff);
}

// asw_solveFrame warm-starts from what its path derivatives leave behind (the exact reduced
// Hessian and K Z, from which the next frame's first cross term comes): along the whole default
// turn it must reach the same postures as the plain asw_solvePosture march, with Eq. 4 (body
// coordinates) satisfied on every frame.
Test(posture, solve_frame_reaches_the_same_postures) {
  aswModel m;
  fixture_paperKinematics(&m);
  aswCockpit c;
  asw_defaultCockpit(&c);
  aswData *d1 = newData(&m), *d2 = newData(&m);
  aswOption opt;
  asw_defaultOption(&opt);
  opt.check_stationarity = 1;
  double dH = 0, da = 0, st = 0;
  long it1 = 0, it2 = 0;
  for (int i = 0; i < TURN_FRAMES; i++) {
    double dth, ddth;
    const double th = turnTheta(i, &dth, &ddth);
    aswFrame f1, f2;
    cr_assert_eq(asw_solveFrame(&m, d1, &opt, &c, th, dth, ddth, &f1), ASW_OK);
    cr_assert_eq(asw_solvePosture(&m, d2, &opt, &c, th, &f2), ASW_OK);
    cr_assert_eq(f1.status, f2.status, "frame %d: %s vs %s", i, asw_frameStatusName(f1.status),
                 asw_frameStatusName(f2.status));
    dH = fmax(dH, fabs(f1.H - f2.H));
    for (int k = 0; k < ASW_NANGLE; k++)
      da = fmax(da, fabs(f1.alpha[k] - f2.alpha[k]));
    st = fmax(st, f1.stationarity);
    if (i > 0) it1 += f1.iterations, it2 += f2.iterations;
  }
  dropData(d1);
  dropData(d2);
  cr_log_info(
      "asw_solveFrame vs asw_solvePosture, %d frames: max |dH| %.2e, max |d alpha| %.2e "
      "rad, max Eq. 4 residual %.2e; iterations %ld vs %ld",
      TURN_FRAMES, dH, da, st, it1, it2);
  // Both marches stop within the tolerances (asw_solveFrame mostly at its predicted posture):
  // H may differ by the knob reaction times the grip tolerance, about 1e-9 here.
  cr_assert(dH < 1e-9 && da < 1e-8, "postures differ: |dH| %.3e, |d alpha| %.3e", dH, da);
  cr_assert(st < 1e-8, "Eq. 4 residual %.3e", st);
  // The carried curvature and cross term are what make the warm steps cheaper: a wrong cross
  // term still converges, but in more iterations than the plain march.
  cr_assert(it1 < it2, "asw_solveFrame needed %ld iterations, asw_solvePosture %ld", it1, it2);
  // With the path derivatives in the predictor and the polished anchor (the last Newton step
  // taken without an evaluation), the predicted posture is within the tolerances on nearly
  // every frame: without the polish about half of them need a step, without the derivatives
  // all but a few.
  cr_assert(it1 <= TURN_FRAMES / 20, "asw_solveFrame took %ld Newton steps on %d frames", it1,
            TURN_FRAMES);
}

//------------------------------------------------------------------------------------------------
// 5. Out of reach and bad input

static void assertUnreachable(const aswModel* m, const aswCockpit* c, double theta,
                              const char* what) {
  aswData* d = newData(m);
  aswFrame f;
  // A reachable frame first, so that a warm start is in place.
  aswCockpit ok;
  asw_defaultCockpit(&ok);
  cr_assert_eq(asw_solvePosture(m, d, NULL, &ok, 0, &f), ASW_OK);
  cr_assert(f.status == ASW_FRAME_OK || f.status == ASW_FRAME_JOINT_LIMIT);
  for (int pass = 0; pass < 2; pass++) {
    aswStatus st = pass == 0 ? asw_solvePosture(m, d, NULL, c, theta, &f)
                             : asw_solveFrame(m, d, NULL, c, theta, 0.5, 0.1, &f);
    cr_assert_eq(st, ASW_OK, "%s: an unreachable knob is not an API error", what);
    cr_assert_eq(f.status, ASW_FRAME_OUT_OF_REACH, "%s (%s): status %s", what,
                 pass ? "solveFrame" : "solvePosture", asw_frameStatusName(f.status));
    cr_assert(frameFinite(&f), "%s: NaN or Inf in the frame", what);
  }
  // The workspace recovers on the next reachable frame.
  cr_assert_eq(asw_solvePosture(m, d, NULL, &ok, 0.1, &f), ASW_OK);
  cr_assert(f.status == ASW_FRAME_OK || f.status == ASW_FRAME_JOINT_LIMIT,
            "%s: no recovery, status %s", what, asw_frameStatusName(f.status));
  cr_assert(f.grip_residual < 1e-10);
  dropData(d);
}

Test(posture, out_of_reach) {
  aswModel m;
  fixture_paperKinematics(&m);
  const double reach = aswk_maxReach(&m);
  cr_assert(fabs(reach - 0.5905) < 1e-3, "max reach %.4f m", reach);

  // Wheel centre 2 m ahead.
  aswCockpit c;
  asw_defaultCockpit(&c);
  c.center[0] = 2.0;
  assertUnreachable(&m, &c, 0.3, "centre at 2 m");

  // Knob just beyond reach: the default layout moved so that the grip point is 0.60 m from O.
  asw_defaultCockpit(&c);
  double P[3];
  asw_knobPose(&c, 0.3, P, NULL, NULL, NULL, NULL);
  const double s = 0.60 / norm(P, 3);
  for (int i = 0; i < 3; i++)
    c.center[i] += (s - 1) * P[i];
  asw_knobPose(&c, 0.3, P, NULL, NULL, NULL, NULL);
  cr_assert(fabs(norm(P, 3) - 0.60) < 1e-12);
  assertUnreachable(&m, &c, 0.3, "knob at 0.60 m");

  // NaN and infinite wheel angles on the default cockpit.
  asw_defaultCockpit(&c);
  aswData* d = newData(&m);
  const double bad[3] = {NAN, INFINITY, -INFINITY};
  for (int i = 0; i < 3; i++) {
    aswFrame f;
    cr_assert_eq(asw_solveFrame(&m, d, NULL, &c, bad[i], 0, 0, &f), ASW_OK);
    cr_assert(f.status != ASW_FRAME_OK && f.status != ASW_FRAME_JOINT_LIMIT,
              "theta = %g accepted as a posture", bad[i]);
    cr_assert(frameFinite(&f), "theta = %g: NaN or Inf in the frame", bad[i]);
  }
  dropData(d);
  cr_log_info("unreachable: centre at 2 m, knob at 0.60 m (reach %.4f m), theta NaN/Inf", reach);
}

//------------------------------------------------------------------------------------------------
// 6. The left arm on the mirrored cockpit

Test(posture, left_arm_mirror) {
  aswModel m;
  fixture_paperKinematics(&m);
  aswCockpit cr, cl;
  asw_defaultCockpit(&cr);
  cl = cr;
  cl.side = ASW_LEFT;
  cl.center[1] = -cr.center[1];
  cl.knob_angle = -cr.knob_angle;
  aswData* dr = newData(&m);
  aswData* dl = newData(&m);
  double maxb = 0, maxH = 0, maxknob = 0, maxcock = 0;
  for (int i = 0; i < TURN_FRAMES; i += 20) {
    const double th = turnTheta(i, NULL, NULL);
    aswFrame fr, fl;
    cr_assert_eq(asw_solvePosture(&m, dr, NULL, &cr, th, &fr), ASW_OK);
    cr_assert_eq(asw_solvePosture(&m, dl, NULL, &cl, -th, &fl), ASW_OK);
    cr_assert_eq(fl.status, fr.status);
    maxb = fmax(maxb, maxBodyDiff(&fr.bodies, &fl.bodies));
    maxH = fmax(maxH, fabs(fr.H - fl.H));

    // Knob: same point in the arm frame; in the cockpit frame, the mirror image of the right
    // arm's knob, which is also what the left cockpit's geometry gives directly.
    double pr[3], pl[3], ar[3], al[3], pc[3], ac[3];
    asw_knobPose(&cr, th, pr, ar, NULL, NULL, NULL);
    asw_knobPose(&cl, -th, pl, al, NULL, NULL, NULL);
    const double st = sin(cl.tilt), ct = cos(cl.tilt), psi = cl.knob_angle - th;
    const double n[3] = {-ct, 0, st}, up[3] = {st, 0, ct}, left[3] = {0, 1, 0};
    const double rr = cl.radius + cl.knob_offset;
    for (int k = 0; k < 3; k++) {
      double direct =
          cl.center[k] + rr * (cos(psi) * up[k] + sin(psi) * left[k]) + cl.knob_height * n[k];
      double mp[3];
      asw_mirrorPoint(mp, pl);
      maxknob = fmax(maxknob, fabs(pl[k] - pr[k]) + fabs(al[k] - ar[k]));
      maxknob = fmax(maxknob, fabs(mp[k] - direct));
    }

    // Cockpit-frame outputs of the left arm: points by asw_mirrorPoint, rotations by
    // asw_mirrorRotation; the mirrored hand still holds the cockpit-frame knob.
    double Rc[9], Pb[3], sP[3], RsP[3];
    asw_mirrorPoint(pc, fl.bodies.pos[ASW_HAND]);
    asw_mirrorRotation(Rc, fl.bodies.R[ASW_HAND]);
    asw_mirrorPoint(sP, m.pP_p);
    ref_mulMatVec3(RsP, Rc, sP);
    for (int k = 0; k < 3; k++)
      Pb[k] = pc[k] + RsP[k];
    asw_mirrorPoint(ac, pl);  // cockpit-frame knob point
    for (int k = 0; k < 3; k++)
      maxcock = fmax(maxcock, fabs(Pb[k] - ac[k]));
    // S R S is a proper rotation.
    double RtR[9], Rt[9];
    transpose3(Rt, Rc);
    ref_mulMat3(RtR, Rt, Rc);
    double det = Rc[0] * (Rc[4] * Rc[8] - Rc[5] * Rc[7]) - Rc[1] * (Rc[3] * Rc[8] - Rc[5] * Rc[6]) +
                 Rc[2] * (Rc[3] * Rc[7] - Rc[4] * Rc[6]);
    cr_assert(fabs(det - 1) < 1e-14, "mirrored rotation det %.17g", det);
    for (int k = 0; k < 9; k++)
      cr_assert(fabs(RtR[k] - (k % 4 == 0)) < 1e-14);
    // Mirroring twice is the identity.
    double back[9], pb2[3];
    asw_mirrorRotation(back, Rc);
    asw_mirrorPoint(pb2, pc);
    for (int k = 0; k < 9; k++)
      cr_assert_eq(back[k], fl.bodies.R[ASW_HAND][k]);
    for (int k = 0; k < 3; k++)
      cr_assert_eq(pb2[k], fl.bodies.pos[ASW_HAND][k]);
  }
  dropData(dr);
  dropData(dl);
  cr_log_info(
      "left arm, mirrored cockpit, 41 frames: max body difference %.3e, max |dH| %.3e, "
      "knob mirror error %.3e, cockpit-frame grip error %.3e",
      maxb, maxH, maxknob, maxcock);
  cr_assert(maxb < 1e-12, "arm-frame bodies differ by %.3e", maxb);
  cr_assert(maxH < 1e-12, "H differs by %.3e", maxH);
  cr_assert(maxknob < 1e-15, "knob pose does not mirror: %.3e", maxknob);
  // The grip residual is the solver's to choose up to its tolerance.
  aswOption dopt;
  asw_defaultOption(&dopt);
  cr_assert(maxcock <= dopt.constraint_tol, "cockpit-frame grip point off the knob by %.3e m",
            maxcock);
}

//------------------------------------------------------------------------------------------------
// 7. Velocities and accelerations against time differences

// Bodies at time t of the default turn, from a tightly converged warm-started march.
static void tightSolve(const aswModel* m, const aswCockpit* c, double t, aswBodies* b) {
  aswOption o;
  asw_defaultOption(&o);
  o.posture_tol = 1e-13;
  o.constraint_tol = 1e-14;
  aswData* d = newData(m);
  aswProfile p;
  asw_profileMinJerk(&p, 0, M_PI, 8);
  aswFrame f;
  for (int i = 10; i >= 0; i--) {
    double th;
    asw_profileEval(&p, t - i * 0.01, &th, NULL, NULL);
    asw_solvePosture(m, d, &o, c, th, &f);
    cr_assert(f.status == ASW_FRAME_OK || f.status == ASW_FRAME_JOINT_LIMIT);
  }
  *b = f.bodies;
  dropData(d);
}

// Velocities q' (24: per body v, omega) and accelerations by 7-point central stencils
// (sixth order) of step h [s] on positions and on log(R(t + j h) R(t)^T).
static void stencil(const aswModel* m, const aswCockpit* c, double t, double h, double v[24],
                    double a[24]) {
  static const double c1[7] = {-1, 9, -45, 0, 45, -9, 1}, c2[7] = {2, -27, 270, -490, 270, -27, 2};
  aswBodies b[7];
  for (int j = 0; j < 7; j++)
    tightSolve(m, c, t + (j - 3) * h, &b[j]);
  for (int k = 0; k < ASW_NBODY; k++) {
    double phi[7][3], Rt[9];
    transpose3(Rt, b[3].R[k]);
    for (int j = 0; j < 7; j++) {
      double Rr[9];
      ref_mulMat3(Rr, b[j].R[k], Rt);
      ref_logRot(phi[j], Rr);
    }
    for (int i = 0; i < 3; i++) {
      double s1 = 0, s2 = 0, r1 = 0, r2 = 0;
      for (int j = 0; j < 7; j++) {
        s1 += c1[j] * b[j].pos[k][i];
        s2 += c2[j] * b[j].pos[k][i];
        r1 += c1[j] * phi[j][i];
        r2 += c2[j] * phi[j][i];
      }
      v[6 * k + i] = s1 / (60 * h);
      a[6 * k + i] = s2 / (180 * h * h);
      v[6 * k + 3 + i] = r1 / (60 * h);       // omega = d phi / dt at phi = 0
      a[6 * k + 3 + i] = r2 / (180 * h * h);  // domega = d2 phi / dt2 at phi = 0
    }
  }
}

// max_i |x_i - y_i| over one quantity (v, omega, acc or domega: every third triple of 24)
// relative to |y| of that quantity (floor 1e-3).
static double relErr(const double x[24], const double y[24], int part) {
  double e = 0, n = 0;
  for (int k = 0; k < ASW_NBODY; k++) {
    for (int i = 0; i < 3; i++) {
      int q = 6 * k + 3 * part + i;
      e = fmax(e, fabs(x[q] - y[q]));
      n += y[q] * y[q];
    }
  }
  return e / fmax(sqrt(n), 1e-3);
}

// Running maximum *mx of e and the time *at where it occurred.
static void track(double e, double t, double* mx, double* at) {
  if (e > *mx) {
    *mx = e;
    *at = t;
  }
}

Test(posture, velocities_against_time_differences) {
  aswModel m;
  fixture_paperKinematics(&m);
  aswCockpit c;
  asw_defaultCockpit(&c);
  aswProfile p;
  asw_profileMinJerk(&p, 0, M_PI, 8);
  double ev = 0, ew = 0, ea = 0, edw = 0, self = 0, egrip = 0, ecv = 0;
  double tev = 0, tew = 0, tea = 0, tedw = 0;
  for (int it = 0; it <= 12; it++) {
    const double t = 1.0 + 0.5 * it;
    double th, dth, ddth;
    asw_profileEval(&p, t, &th, &dth, &ddth);
    // Engine: warm-started march to t, then the frame with rates.
    aswData* d = newData(&m);
    aswFrame f;
    for (int i = 10; i >= 1; i--) {
      double th1;
      asw_profileEval(&p, t - i * 0.01, &th1, NULL, NULL);
      asw_solvePosture(&m, d, NULL, &c, th1, &f);
    }
    cr_assert_eq(asw_solveFrame(&m, d, NULL, &c, th, dth, ddth, &f), ASW_OK);
    dropData(d);
    cr_assert(f.status == ASW_FRAME_OK || f.status == ASW_FRAME_JOINT_LIMIT);
    double qd[24], qdd[24];
    for (int k = 0; k < ASW_NBODY; k++) {
      for (int i = 0; i < 3; i++) {
        qd[6 * k + i] = f.vel[k][i];
        qd[6 * k + 3 + i] = f.omega[k][i];
        qdd[6 * k + i] = f.acc[k][i];
        qdd[6 * k + 3 + i] = f.domega[k][i];
      }
    }
    // Reference: sixth-order stencils at h = 0.02 s, checked against h = 0.01 s.
    double v1[24], a1[24], v2[24], a2[24];
    stencil(&m, &c, t, 0.02, v1, a1);
    stencil(&m, &c, t, 0.01, v2, a2);
    for (int part = 0; part < 2; part++) {
      self = fmax(self, fmax(relErr(v1, v2, part), relErr(a1, a2, part)));
    }
    track(relErr(qd, v1, 0), t, &ev, &tev);
    track(relErr(qd, v1, 1), t, &ew, &tew);
    track(relErr(qdd, a1, 0), t, &ea, &tea);
    track(relErr(qdd, a1, 1), t, &edw, &tedw);

    // The grip point moves with the knob: v_P = v_hand + omega_hand x R_hand s_P.
    double dP[3], RsP[3], wx[3], vP[3];
    asw_knobPose(&c, th, NULL, NULL, NULL, dP, NULL);
    ref_mulMatVec3(RsP, f.bodies.R[ASW_HAND], m.pP_p);
    cross3(wx, f.omega[ASW_HAND], RsP);
    for (int i = 0; i < 3; i++) {
      vP[i] = f.vel[ASW_HAND][i] + wx[i] - dP[i] * dth;
      dP[i] *= dth;
    }
    egrip = fmax(egrip, norm(vP, 3) / norm(dP, 3));

    // Velocity equation Phi_q q' + Phi_t = 0 with Phi_t zero in the joint rows, minus the knob
    // velocity in the grip point rows and u . (d t_i / d theta) theta' in the grip axis rows.
    aswGrip g, gp, gm;
    asw_grip(&c, th, &g);
    const double hth = 1e-5;
    asw_grip(&c, th + hth, &gp);
    asw_grip(&c, th - hth, &gm);
    double phi[ASW_NEQ], phiq[ASW_NEQ * ASW_NQ], phit[ASW_NEQ], u[3];
    asw_constraints(&m, &f.bodies, &g, phi, phiq);
    ref_mulMatVec3(u, f.bodies.R[ASW_HAND], g.hand_axis);
    memset(phit, 0, sizeof(phit));
    for (int i = 0; i < 3; i++) {
      phit[17 + i] = -(gp.point[i] - gm.point[i]) / (2 * hth) * dth;
      phit[20] += u[i] * (gp.tangent[i] - gm.tangent[i]) / (2 * hth) * dth;
      phit[21] += u[i] * (gp.t2[i] - gm.t2[i]) / (2 * hth) * dth;
    }
    double r[ASW_NEQ], scale = norm(qd, 24);
    for (int i = 0; i < ASW_NEQ; i++) {
      double s = phit[i];
      for (int j = 0; j < ASW_NQ; j++)
        s += phiq[i * ASW_NQ + j] * qd[j];
      r[i] = s;
    }
    ecv = fmax(ecv, norm(r, ASW_NEQ) / scale);
  }
  cr_log_info("time-difference reference self-check (h = 0.02 s vs 0.01 s): %.3e", self);
  cr_log_info(
      "asw_solveFrame vs time differences, t = 1..7 s: vel %.3e (t = %.1f), omega %.3e "
      "(t = %.1f), acc %.3e (t = %.1f), domega %.3e (t = %.1f) relative",
      ev, tev, ew, tew, ea, tea, edw, tedw);
  cr_log_info(
      "grip point velocity vs knob velocity %.3e relative; |Phi_q q' + Phi_t| / |q'| "
      "= %.3e",
      egrip, ecv);
  cr_assert(self < 1e-7, "the reference itself is not converged: %.3e", self);
  // Each check reported on its own (cr_expect), as they can fail for different reasons.
  cr_expect(ev < 1e-6, "velocities: %.3e relative at t = %.1f s", ev, tev);
  cr_expect(ew < 1e-6, "angular velocities: %.3e relative at t = %.1f s", ew, tew);
  cr_expect(ea < 1e-6, "accelerations: %.3e relative at t = %.1f s", ea, tea);
  cr_expect(edw < 1e-6, "angular accelerations: %.3e relative at t = %.1f s", edw, tedw);
  cr_expect(egrip < 1e-7, "grip point velocity off the knob velocity by %.3e", egrip);
  cr_expect(ecv < 1e-7, "velocity equation residual %.3e", ecv);
}

//------------------------------------------------------------------------------------------------
// 8. Branch jumps

Test(posture, branch_jump_flagged) {
  aswModel m;
  fixture_paperKinematics(&m);
  aswCockpit c;
  asw_defaultCockpit(&c);
  c.knob_angle = 0;
  aswData* d = newData(&m);
  aswFrame f, prev, first;
  int njump = 0, jumpdeg = -1, nflag = 0;
  double maxsmooth = 0;
  // A jump is what the solver's rule flags (docs/model.md §7): a change of more than
  // max(jump_tol, 5 |dtheta|), 0.436 rad at these 5 deg steps. Not jump_tol (0.2 rad) alone:
  // just before the fold near 257 deg the posture turns steeply but continuously (1 deg steps:
  // 0.126 rad at 256 deg, then the 0.617 rad fold at 257 deg), and the 5 deg step to 255 deg
  // moves 0.209 rad of that.
  const double jumpTol = fmax(0.2, 5 * (5 * DEG));
  for (int i = 0; i <= 72; i++) {
    const double th = i * 5 * DEG;
    cr_assert_eq(asw_solvePosture(&m, d, NULL, &c, th, &f), ASW_OK);
    cr_assert(f.status == ASW_FRAME_OK || f.status == ASW_FRAME_JOINT_LIMIT, "%d deg: %s", 5 * i,
              asw_frameStatusName(f.status));
    if (i == 0) first = f;
    if (i > 0) {
      double jump = maxJointDiff(&f.pose, &prev.pose);
      if (jump > jumpTol) {
        njump++;
        jumpdeg = 5 * i;
        cr_assert(f.flags & ASW_WARN_BRANCH_JUMP,
                  "%d deg: joint coordinates jump by %.3f rad "
                  "without ASW_WARN_BRANCH_JUMP",
                  5 * i, jump);
      } else {
        maxsmooth = fmax(maxsmooth, jump);
      }
    }
    nflag += (f.flags & ASW_WARN_BRANCH_JUMP) != 0;
    prev = f;
  }
  dropData(d);
  double back = maxJointDiff(&f.pose, &first.pose);
  cr_log_info(
      "knob circle in 5 deg steps: %d jump(s) > %.3f rad (last at %d deg), %d flagged "
      "frame(s), largest smooth step %.3f rad; pose at 360 deg vs 0 deg: %.3e",
      njump, jumpTol, jumpdeg, nflag, maxsmooth, back);
  cr_assert(njump >= 1 && jumpdeg >= 250 && jumpdeg <= 265,
            "the known jump near 255-260 deg was not seen (%d jumps, last at %d deg)", njump,
            jumpdeg);
  cr_assert_eq(nflag, njump, "frames flagged without a jump");
}

//------------------------------------------------------------------------------------------------
// 9. Steering-angle profiles

Test(posture, profile_minjerk) {
  aswProfile p;
  asw_profileMinJerk(&p, 0.2385, 0.2385 + M_PI, 8);
  double maxd1 = 0, maxd2 = 0;
  for (int i = 1; i < 80; i++) {
    const double t = 0.1 * i + 0.0123, h = 1e-5;
    double th, d1, d2, tp, tm, d1p, d1m;
    asw_profileEval(&p, t, &th, &d1, &d2);
    asw_profileEval(&p, t + h, &tp, &d1p, NULL);
    asw_profileEval(&p, t - h, &tm, &d1m, NULL);
    maxd1 = fmax(maxd1, fabs(d1 - (tp - tm) / (2 * h)) / fmax(1, fabs(d1)));
    maxd2 = fmax(maxd2, fabs(d2 - (d1p - d1m) / (2 * h)) / fmax(1, fabs(d2)));
    // Quintic s(u) = 10u^3 - 15u^4 + 6u^5 from theta0 to theta1.
    const double u = t / 8, s = u * u * u * (10 - 15 * u + 6 * u * u);
    cr_assert(fabs(th - (0.2385 + M_PI * s)) < 1e-14, "theta(%g) = %.17g", t, th);
  }
  double th, d1, d2;
  asw_profileEval(&p, 4, &th, &d1, &d2);
  cr_assert(fabs(th - (0.2385 + M_PI / 2)) < 1e-14, "theta(T/2) = %.17g", th);
  cr_assert(fabs(d1 - 1.875 * M_PI / 8) < 1e-14, "peak rate %.17g", d1);
  cr_assert(fabs(d2) < 1e-14);
  asw_profileEval(&p, -1, &th, &d1, &d2);
  cr_assert(th == 0.2385 && d1 == 0 && d2 == 0, "before the start: %g %g %g", th, d1, d2);
  asw_profileEval(&p, 9, &th, &d1, &d2);
  cr_assert(th == 0.2385 + M_PI && d1 == 0 && d2 == 0, "after the end: %g %g %g", th, d1, d2);
  cr_log_info("min-jerk profile: derivative errors vs central differences %.3e, %.3e", maxd1,
              maxd2);
  cr_assert(maxd1 < 1e-8 && maxd2 < 1e-8, "profile derivatives off: %.3e %.3e", maxd1, maxd2);
}

// Write text to a fresh file in a temporary directory; returns its path in buf.
static void writeTemp(char* buf, size_t n, const char* dir, const char* name, const char* text) {
  snprintf(buf, n, "%s/%s", dir, name);
  FILE* fp = fopen(buf, "w");
  cr_assert(fp, "cannot write %s", buf);
  fputs(text, fp);
  fclose(fp);
}

static char* makeTempDir(void) {
  snprintf(tmpdir, sizeof(tmpdir), "/tmp/asw-profile-XXXXXX");
  char* dir = mkdtemp(tmpdir);
  if (!dir) tmpdir[0] = '\0';
  cr_assert(dir, "mkdtemp failed");
  return dir;
}

Test(posture, profile_csv_good) {
  char* dir = makeTempDir();
  // 30 deg sin(2 pi 0.25 t) at 100 Hz for 4 s, with a header.
  size_t cap = 1 << 16, len = 0;
  char* text = malloc(cap);
  cr_assert(text);
  len += (size_t)snprintf(text + len, cap - len, "time_s,angle_deg\n");
  for (int i = 0; i <= 400; i++) {
    double t = i * 0.01;
    len += (size_t)snprintf(text + len, cap - len, "%.6f,%.12f\n", t, 30 * sin(0.5 * M_PI * t));
  }
  char path[256];
  writeTemp(path, sizeof(path), dir, "sine.csv", text);
  free(text);
  aswProfile p;
  aswError err;
  memset(&err, 0, sizeof(err));
  aswStatus st = asw_profileLoadCSV(&p, path, 0, &err);
  unlink(path);
  cr_assert_eq(st, ASW_OK, "%s", err.msg);
  cr_assert_eq(p.n, 401);
  cr_assert_eq(p.kind, ASW_PROFILE_TABLE);
  const double A = 30 * DEG, w = 0.5 * M_PI;
  double e0 = 0, e1 = 0, e2 = 0;
  for (int i = 0; i <= 60; i++) {
    const double t = 0.5 + 0.05 * i;  // interior, away from the ends
    double th, d1, d2;
    asw_profileEval(&p, t, &th, &d1, &d2);
    e0 = fmax(e0, fabs(th - A * sin(w * t)) / A);
    e1 = fmax(e1, fabs(d1 - A * w * cos(w * t)) / (A * w));
    e2 = fmax(e2, fabs(d2 + A * w * w * sin(w * t)) / (A * w * w));
  }
  asw_profileFree(&p);
  cr_log_info(
      "CSV sine profile: errors relative to the amplitudes: theta %.3e, dtheta %.3e, "
      "ddtheta %.3e",
      e0, e1, e2);
  cr_assert(e0 < 1e-6 && e1 < 1e-5 && e2 < 1e-3, "smoothed profile off: %.3e %.3e %.3e", e0, e1,
            e2);
}

// Load a bad CSV and check status and message.
static void badCsv(const char* dir, const char* name, const char* text, aswStatus want,
                   const char* where) {
  char path[256], expect[300];
  if (text) {
    writeTemp(path, sizeof(path), dir, name, text);
  } else {
    snprintf(path, sizeof(path), "%s/%s", dir, name);
  }
  aswProfile p;
  memset(&p, 0, sizeof(p));
  aswError err;
  memset(&err, 0, sizeof(err));
  aswStatus st = asw_profileLoadCSV(&p, path, 0, &err);
  if (text) unlink(path);
  cr_log_info("%s: status %d, \"%s\"", name, (int)st, err.msg);
  cr_assert(st < 0, "%s: accepted", name);
  cr_assert_eq(st, want, "%s: status %d, want %d", name, (int)st, (int)want);
  cr_assert_eq(err.code, st);
  // where: ":N" for that line, ":" for some line number, "" for the file name alone.
  snprintf(expect, sizeof(expect), "%s%s", path, where);
  const char* at = strstr(err.msg, expect);
  cr_assert(at, "%s: message \"%s\" does not contain \"%s\"", name, err.msg, expect);
  if (strcmp(where, ":") == 0) {
    cr_assert(at[strlen(expect)] >= '1' && at[strlen(expect)] <= '9',
              "%s: message \"%s\" has no line number after the file name", name, err.msg);
  }
  cr_assert(p.t == NULL && p.n == 0, "%s: the profile was written on failure", name);
}

Test(posture, profile_csv_bad) {
  char* dir = makeTempDir();
  badCsv(dir, "missing.csv", NULL, ASW_ERR_IO, "");  // no line to give
  badCsv(dir, "cell.csv", "time_s,angle_deg\n0,1\n0.1,abc\n0.2,3\n0.3,4\n", ASW_ERR_PARSE, ":3");
  badCsv(dir, "order.csv", "0,1\n0.1,2\n0.2,3\n0.2,4\n0.3,5\n", ASW_ERR_RANGE, ":4");
  badCsv(dir, "few.csv", "time_s,angle_deg\n0,1\n0.1,2\n0.2,3\n", ASW_ERR_PARSE, ":");
}

// A message as a terminal would receive it: no byte below 0x20 except a line break, no DEL.
static int printableMessage(const char* s) {
  for (const unsigned char* p = (const unsigned char*)s; *p; p++) {
    if ((*p < 0x20 && *p != '\n') || *p == 0x7f) return 0;
  }
  return 1;
}

// Write n bytes to dir/name; returns the path in buf.
static void writeBytes(char* buf, size_t cap, const char* dir, const char* name, const char* b,
                       size_t n) {
  snprintf(buf, cap, "%s/%s", dir, name);
  FILE* fp = fopen(buf, "wb");
  cr_assert(fp && fwrite(b, 1, n, fp) == n, "cannot write %s", buf);
  fclose(fp);
}

// Binary input, control characters, a FIFO and an oversized file: refused with a message that
// names the file and line and quotes no raw byte; the FIFO at once (the timeout would catch a
// wait on it).
Test(posture, profile_csv_not_text, .timeout = 10) {
  char* dir = makeTempDir();

  static const struct {
    const char* name;
    const char bytes[48];
    size_t n;
    aswStatus want;
    const char* where;  // ":LINE" and the text the message must hold
    const char* text;
  } kCases[] = {
      {"nul.csv", "0,1\n0.1,2\n0.2,\0\n0.3,4\n", 19, ASW_ERR_PARSE, ":3", "byte 0x00 is not text"},
      {"latin1.csv", "0,1\n0.1,2\xe9\n0.2,3\n0.3,4\n", 20, ASW_ERR_PARSE, ":2", "0xe9"},
      {"escape.csv", "0,1\n0.1,\x1b[2J\n0.2,3\n0.3,4\n", 22, ASW_ERR_PARSE, ":2", "\\x1b[2J"},
  };

  for (size_t i = 0; i < sizeof(kCases) / sizeof(kCases[0]); i++) {
    char path[256], want[320];
    writeBytes(path, sizeof(path), dir, kCases[i].name, kCases[i].bytes, kCases[i].n);
    aswProfile p;
    memset(&p, 0, sizeof(p));
    aswError err;
    memset(&err, 0, sizeof(err));
    aswStatus st = asw_profileLoadCSV(&p, path, 0, &err);
    unlink(path);
    cr_log_info("%s: \"%s\"", kCases[i].name, err.msg);
    snprintf(want, sizeof(want), "%s%s:", path, kCases[i].where);
    cr_expect_eq(st, kCases[i].want, "%s: status %d", kCases[i].name, (int)st);
    cr_expect(strstr(err.msg, want) && strstr(err.msg, kCases[i].text), "%s: \"%s\"",
              kCases[i].name, err.msg);
    cr_expect(printableMessage(err.msg), "%s: raw bytes in the message", kCases[i].name);
  }
  char fifo[256];
  snprintf(fifo, sizeof(fifo), "%s/fifo.csv", dir);
  cr_assert_eq(mkfifo(fifo, 0600), 0);
  aswProfile p;
  aswError err;
  aswStatus st = asw_profileLoadCSV(&p, fifo, 0, &err);
  unlink(fifo);
  cr_expect_eq(st, ASW_ERR_INVALID, "FIFO: status %d: %s", (int)st, err.msg);
  cr_expect(strstr(err.msg, "is a FIFO (named pipe), not a regular file"), "%s", err.msg);
  // 300 MiB, sparse: refused by its size before a byte is read.
  char big[256];
  snprintf(big, sizeof(big), "%s/big.csv", dir);
  FILE* fp = fopen(big, "w");
  cr_assert(fp && ftruncate(fileno(fp), 300ll << 20) == 0);
  fclose(fp);
  st = asw_profileLoadCSV(&p, big, 0, &err);
  unlink(big);
  cr_expect_eq(st, ASW_ERR_INVALID, "300 MiB: status %d", (int)st);
  cr_expect(strstr(err.msg, "larger than the 256 MiB allowed"), "%s", err.msg);
  rmdir(dir);
}

// A table profile of n samples of a smooth, noisy angle over 8 s.
static void tableProfile(aswProfile* p, int n) {
  memset(p, 0, sizeof(*p));
  p->kind = ASW_PROFILE_TABLE;
  p->n = n;
  p->t = malloc(sizeof(double) * (size_t)n);
  p->theta = malloc(sizeof(double) * (size_t)n);
  cr_assert(p->t && p->theta);
  for (int i = 0; i < n; i++) {
    p->t[i] = 8.0 * i / (n - 1);
    p->theta[i] = sin(0.7 * p->t[i]) + 1e-3 * sin(2385.0 * i);
  }
  p->duration = 8;
  p->smooth = 2.5 * 8.0 / (n - 1);
}

// The table evaluation finds its window by a binary search: the result must be the one of a
// fit over exactly the samples within 4 smoothing widths, in their order, to the bit. The
// reference is the library itself on a profile cut down to those samples (found here by a
// scan, with the same expression).
Test(posture, profile_table_window) {
  aswProfile p;
  tableProfile(&p, 20000);
  int checked = 0;
  for (int q = 0; q < 400; q++) {
    const double t = 0.05 + 7.9 * q / 399 + 1e-7 * q, h = p.smooth;
    int i0 = -1, i1 = -1;
    for (int i = 0; i < p.n; i++) {
      if (fabs((p.t[i] - t) / h) <= 4) {
        if (i0 < 0) i0 = i;
        i1 = i;
      }
    }
    cr_assert(i0 >= 0 && i1 - i0 >= 6, "window at t = %g", t);
    aswProfile sub = p;
    sub.t = p.t + i0;
    sub.theta = p.theta + i0;
    sub.n = i1 - i0 + 1;
    double a[3], b[3];
    asw_profileEval(&p, t, &a[0], &a[1], &a[2]);
    asw_profileEval(&sub, t, &b[0], &b[1], &b[2]);
    cr_assert(memcmp(a, b, sizeof(a)) == 0, "t = %.9g: %.17g %.17g %.17g vs %.17g %.17g %.17g", t,
              a[0], a[1], a[2], b[0], b[1], b[2]);
    checked++;
  }
  // Beyond the ends the value is held.
  double th, d1, d2;
  asw_profileEval(&p, -5, &th, &d1, &d2);
  cr_assert(th == p.theta[0] && d1 == 0 && d2 == 0);
  asw_profileEval(&p, 20, &th, &d1, &d2);
  cr_assert(th == p.theta[p.n - 1] && d1 == 0 && d2 == 0);
  cr_log_info("table profile: %d queries identical to the fit over their window", checked);
  asw_profileFree(&p);
}

static double secondsNow(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

// Seconds per evaluation of a table profile of n samples (the median of 5 rounds).
static double evalCost(int n) {
  aswProfile p;
  tableProfile(&p, n);
  double t[5], sink = 0;
  for (int r = 0; r < 5; r++) {
    double t0 = secondsNow();
    for (int q = 0; q < 200; q++) {
      double th;
      asw_profileEval(&p, 0.5 + 7.0 * q / 199, &th, NULL, NULL);
      sink += th;
    }
    t[r] = (secondsNow() - t0) / 200;
  }
  asw_profileFree(&p);
  cr_assert(isfinite(sink));
  for (int i = 0; i < 5; i++) {
    for (int j = i + 1; j < 5; j++) {
      if (t[j] < t[i]) {
        double x = t[i];
        t[i] = t[j];
        t[j] = x;
      }
    }
  }
  return t[2];
}

// A measured steering series of 3 million samples costs per frame about what one of a
// thousand does (a scan of the whole series, 3000 times the samples, cost ~3000 times more).
Test(posture, profile_table_cost, .timeout = 120) {
  const double small = evalCost(1000), large = evalCost(3000000);
  cr_log_info("table profile evaluation: %.3f us at 1e3 samples, %.3f us at 3e6", small * 1e6,
              large * 1e6);
  cr_assert(large < 20 * small + 2e-6, "3e6 samples: %.3g s per frame, 1e3: %.3g s", large, small);
}
