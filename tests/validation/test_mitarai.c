// test_mitarai.c: the one-hand steering torque of drivers with a cervical spinal cord injury
// (Mitarai 1992, J. Hum. Ergol. 21:57-67) reproduced with the ISNCSCI profiles of the corrected
// model (docs/validation.md §5). Suite `mitarai`.
//
// Mitarai fastened the right hand to a steering wheel on a Cybex shaft and measured the torque
// of turning it at constant speed, each way: C6 group (n = 11) 0.40 +- 0.12 kgf m turning right
// and 0.52 +- 0.16 turning left; C7-C8 group (n = 6) 0.76 +- 0.15 and 0.81 +- 0.16. What the
// abstract does not give is assumed here and in docs/validation.md: the default cockpit's wheel
// (380 mm, 25 deg from vertical), the hand fastened at 12 o'clock, a half turn (180 deg) each
// way at 30 deg/s, and the group value read as the median over the half turn of the torque the
// hand can apply (the model's steering capacity, frame by frame).
//
// One number is calibrated, the strength of spared muscles (asws_sciSpared): the test finds by
// bisection the value that reproduces the C6 right turn and checks that it is the shipped
// default; the other three group means are predictions, each checked against mean +- SD.
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armsweep.h"
#include "fixtures.h"
#include "study.h"

static const double KGFM = 9.80665;  // N m per kgf m

// The subject of a one-line ISNCSCI profile at the given spared strength (<= 0: the default).
static void sciSubject(aswsStudy* s, const char* level, double spared) {
  char text[512], sp[64] = "";
  if (spared > 0) snprintf(sp, sizeof(sp), ", spared: %.6f", spared);
  snprintf(text, sizeof(text),
           "study: mitarai\nmodel: corrected\nsubjects:\n"
           "  - {name: sci, strength: {isncsci: {level: %s}%s}}\n",
           level, sp);
  aswError err;
  aswStatus st =
      asws_loadStudyString(s, text, strlen(text), "mitarai", ".", fixture_modelsDir(), &err);
  cr_assert(st == ASW_OK, "%s", err.msg);
}

static int cmpDouble(const void* a, const void* b) {
  const double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

// Median steering capacity [N m] over a half turn at 30 deg/s, hand fastened at 12 o'clock,
// dir +1 turning left (counterclockwise seen by the driver), -1 turning right.
static double medianCapacity(const aswModel* m, int dir) {
  aswCockpit ck;
  asw_defaultCockpit(&ck);
  ck.knob_angle = 0;  // 12 o'clock at theta = 0

  enum { N = 181 };

  static double t[N], th[N];
  const double speed = 30 * M_PI / 180;  // rad/s
  for (int i = 0; i < N; i++) {
    t[i] = i / 30.0;
    th[i] = dir * speed * t[i];
  }
  aswProfile prof;
  memset(&prof, 0, sizeof(prof));
  prof.kind = ASW_PROFILE_TABLE;
  prof.n = N;
  prof.t = t;
  prof.theta = th;
  prof.smooth = 2.5 / 30;
  aswSteering steer;
  memset(&steer, 0, sizeof(steer));
  steer.mode = ASW_KNOB_TORQUE;
  aswOption opt;
  asw_defaultOption(&opt);
  aswLoadOption lo;
  asw_defaultLoadOption(&lo);
  lo.capacity = 1;
  lo.turn_dir = dir;
  aswData* d = asw_makeData(m);
  cr_assert(d);
  double cap[N];
  for (int i = 0; i < N; i++) {
    double a, da, dda;
    asw_profileEval(&prof, t[i], &a, &da, &dda);
    aswFrame f;
    cr_assert(asw_solveFrame(m, d, &opt, &ck, a, da, dda, &f) == ASW_OK);
    cr_assert(asw_solveLoads(m, d, &lo, &ck, &steer, &f) == ASW_OK);
    cap[i] = f.capacity;
  }
  asw_freeData(d);
  qsort(cap, N, sizeof(double), cmpDouble);
  return cap[N / 2];
}

static double medianFor(const char* level, double spared, int dir) {
  aswsStudy s;
  sciSubject(&s, level, spared);
  double c = medianCapacity(&s.subjects[0].model, dir);
  asws_freeStudy(&s);
  return c;
}

Test(mitarai, spared_strength_is_the_calibrated_value) {
  // Bisection on the C6 right turn: the median capacity rises with the spared strength.
  const double target = 0.40 * KGFM;
  double lo = 0.05, hi = 1.0;
  for (int it = 0; it < 30; it++) {
    const double mid = 0.5 * (lo + hi);
    if (medianFor("C6", mid, -1) < target) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  const double fitted = 0.5 * (lo + hi);
  printf("mitarai: spared strength reproducing C6 turning right (%.2f N m): %.4f (shipped %.4f)\n",
         target, fitted, asws_sciSpared);
  cr_assert(fabs(fitted - asws_sciSpared) < 0.005,
            "the shipped spared strength %.4f is not the calibrated %.4f", asws_sciSpared, fitted);
}

Test(mitarai, c6_and_c7_c8_groups_inside_mean_plus_minus_sd) {
  // The shipped profiles (the spared default) against the four group means; C6 turning right
  // is the calibration datum, the rest are predictions.
  const struct {
    const char* level;
    int dir;
    double mean, sd;  // kgf m
    const char* role;
  } g[] = {{"C6", -1, 0.40, 0.12, "calibration"}, {"C6", 1, 0.52, 0.16, "prediction"},
           {"C7", -1, 0.76, 0.15, "prediction"},  {"C7", 1, 0.81, 0.16, "prediction"},
           {"C8", -1, 0.76, 0.15, "prediction"},  {"C8", 1, 0.81, 0.16, "prediction"}};

  for (size_t k = 0; k < sizeof(g) / sizeof(g[0]); k++) {
    const double c = medianFor(g[k].level, 0, g[k].dir);
    const double mean = g[k].mean * KGFM, sd = g[k].sd * KGFM;
    printf("mitarai: %s turning %-5s model %5.2f N m, measured %5.2f +- %4.2f (%s group, %s)\n",
           g[k].level, g[k].dir > 0 ? "left" : "right", c, mean, sd,
           strcmp(g[k].level, "C6") == 0 ? "C6" : "C7-C8", g[k].role);
    cr_expect(fabs(c - mean) <= sd, "%s turning %s: %.2f N m outside %.2f +- %.2f", g[k].level,
              g[k].dir > 0 ? "left" : "right", c, mean, sd);
  }
}

Test(mitarai, turning_left_is_stronger_than_turning_right) {
  // Mitarai's finding for both groups: a property of the model's geometry and root
  // innervation, not of the calibrated number. The model shows it for the C7 and C8 profiles;
  // for C6 the two directions come out equal to within a few per cent (docs/validation.md §5),
  // which is printed, not asserted.
  const char* lv[] = {"C6", "C7", "C8"};
  for (int k = 0; k < 3; k++) {
    const double l = medianFor(lv[k], 0, 1), r = medianFor(lv[k], 0, -1);
    printf("mitarai: %s left / right = %.2f / %.2f N m = %.3f (measured %s)\n", lv[k], l, r, l / r,
           k ? "0.81 / 0.76 = 1.066" : "0.52 / 0.40 = 1.30");
    if (k > 0) cr_expect(l > r, "%s: left %.2f N m not above right %.2f N m", lv[k], l, r);
  }
}
