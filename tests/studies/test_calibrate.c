// test_calibrate.c: the strength calibration of the corrected model (studies/calibrate.c,
// engine/models/calibration/healthy-male.yaml, docs/validation.md §4). Suite `calibrate`.
//
// The fit is checked against an independent optimizer (SUBPLEX against BOBYQA), by its
// optimality conditions (central differences of the objective: zero slope at interior factors,
// slope pointing out of the box at bounded ones), and the shipped model by what the calibration
// promises: its F0_scale are the fitted factors, and every fitted measurement lies within
// mean +- SD. The held-out measurements are printed, not asserted.
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "calibrate.h"

static aswsCalib* load(void) {
  static char path[2100], models[2100];
  const char* root = getenv("ASW_ROOT");
  snprintf(path, sizeof(path), "%s/engine/models/calibration/healthy-male.yaml", root ? root : ".");
  snprintf(models, sizeof(models), "%s/engine/models", root ? root : ".");
  aswsCalib* c = malloc(sizeof(*c));
  cr_assert(c);
  aswError err;
  cr_assert(asws_loadCalibration(c, path, models, &err) == ASW_OK, "%s", err.msg);
  return c;
}

// The objective of calibrate.c at log-factors x (the same formula, recomputed here).
static double objective(const aswsCalib* c, const double* x) {
  double s[ASWS_CAL_MAXGROUP], reg = 0;
  for (int g = 0; g < c->ngroups; g++)
    s[g] = exp(x[g]), reg += x[g] * x[g];
  aswModel m;
  asws_calibrationModel(c, s, &m);
  double tau[ASWS_CAL_MAXMEAS], chi2 = 0;
  cr_assert(asws_calibrationTorques(c, &m, tau) == ASW_OK);
  for (int k = 0; k < c->nmeas; k++) {
    if (c->meas[k].holdout) continue;
    const double z = (tau[k] - c->meas[k].mean) / c->meas[k].sd;
    chi2 += z * z;
  }
  return chi2 + c->reg * reg;
}

Test(calibrate, bobyqa_and_subplex_agree_and_the_optimum_is_stationary) {
  aswsCalib* c = load();
  aswsCalResult a, b;
  cr_assert(asws_calibrate(c, ASWS_CAL_BOBYQA, &a) == ASW_OK);
  cr_assert(asws_calibrate(c, ASWS_CAL_SUBPLEX, &b) == ASW_OK);
  printf("calibrate: BOBYQA %.8f (%d evaluations), SUBPLEX %.8f (%d)\n", a.objective, a.evaluations,
         b.objective, b.evaluations);
  cr_expect(fabs(a.objective - b.objective) <= 1e-4 * (1 + a.objective), "objectives %.8f and %.8f",
            a.objective, b.objective);
  for (int g = 0; g < c->ngroups; g++) {
    cr_expect(fabs(log(a.factor[g] / b.factor[g])) < 5e-3, "group %s: %.5f and %.5f",
              c->groups[g].name, a.factor[g], b.factor[g]);
  }
  // Optimality: central differences of the objective in each log-factor.
  double x[ASWS_CAL_MAXGROUP];
  for (int g = 0; g < c->ngroups; g++)
    x[g] = log(a.factor[g]);
  const double f0 = objective(c, x);
  cr_expect(fabs(f0 - a.objective) < 1e-9 * (1 + f0), "objective recomputed %.10f vs %.10f", f0,
            a.objective);
  for (int g = 0; g < c->ngroups; g++) {
    const double h = 1e-4, xg = x[g];
    x[g] = xg + h;
    const double fp = objective(c, x);
    x[g] = xg - h;
    const double fm = objective(c, x);
    x[g] = xg;
    if (a.at_bound[g] == 0) {
      // Interior: no first-order decrease either way (the objective is piecewise smooth, so
      // allow the kink of a switching LP vertex: both one-sided changes non-negative).
      cr_expect(fp - f0 > -1e-6 && fm - f0 > -1e-6,
                "group %s inside its bounds: f %.8f, +h "
                "%.8f, -h %.8f",
                c->groups[g].name, f0, fp, fm);
    } else {
      // At a bound: moving inward does not decrease the objective.
      const double inward = a.at_bound[g] > 0 ? fm : fp;
      cr_expect(inward - f0 > -1e-6, "group %s at its %s bound: inward %.8f < %.8f",
                c->groups[g].name, a.at_bound[g] > 0 ? "upper" : "lower", inward, f0);
    }
  }
  free(c);
}

Test(calibrate, shipped_model_is_the_fit_and_inside_mean_plus_minus_sd) {
  aswsCalib* c = load();
  aswsCalResult r;
  cr_assert(asws_calibrate(c, ASWS_CAL_BOBYQA, &r) == ASW_OK);
  for (int i = 0; i < c->model.nmus; i++) {
    const int g = c->group_of[i];
    const double want = g >= 0 ? r.factor[g] : 1;
    cr_expect(fabs(c->model.mus[i].F0_scale - want) <= 1e-3, "%s: F0_scale %.4f, fit %.4f",
              c->model.mus[i].name, c->model.mus[i].F0_scale, want);
  }
  // The shipped model as loaded (its own F0_scale) against every measurement.
  double tau[ASWS_CAL_MAXMEAS];
  cr_assert(asws_calibrationTorques(c, &c->model, tau) == ASW_OK);
  int nfit = 0, infit = 0, nout = 0, inout = 0;
  for (int k = 0; k < c->nmeas; k++) {
    const aswsCalMeas* M = &c->meas[k];
    const int in = fabs(tau[k] - M->mean) <= M->sd;
    printf("calibrate: %-28s %-8s model %6.1f N m, published %6.1f +- %5.1f%s %s\n", M->id,
           M->holdout ? "held out" : "fitted", tau[k], M->mean, M->sd, M->sd_assumed ? "*" : " ",
           in ? "inside" : "OUTSIDE");
    if (M->holdout) {
      nout++, inout += in;
    } else {
      nfit++, infit += in;
      cr_expect(in, "%s: %.1f N m outside %.1f +- %.1f", M->id, tau[k], M->mean, M->sd);
    }
  }
  printf("calibrate: %d of %d fitted and %d of %d held-out measurements inside mean +- SD\n", infit,
         nfit, inout, nout);
  cr_assert(nfit >= 13 && nout >= 4);
  free(c);
}

Test(calibrate, bad_files_are_refused_with_their_place) {
  const char* dir = getenv("ASW_ROOT") ? getenv("ASW_ROOT") : ".";
  char models[2100];
  snprintf(models, sizeof(models), "%s/engine/models", dir);

  const struct {
    const char* text;
    const char* msg;
  } bad[] = {
      {"calibration: x\nmodel: corrected\ngroups:\n  - {name: g, muscles: [deltiod], "
       "published_F0_N: [1, 2]}\nmeasurements:\n  - {id: a, action: elbow_flexion, mean_Nm: 1, "
       "sd_Nm: 1, source: s, use: fit}\n",
       "/x.yaml:4:25: error: '/groups/0/muscles/0': model 'corrected' has no muscle 'deltiod' "
       "(did you mean 'deltoid'?)"},
      {"calibration: x\nmodel: corrected\ngroups:\n  - {name: g, muscles: [deltoid], "
       "published_F0_N: [1, 2]}\nmeasurements:\n  - {id: a, action: elbow_flex, mean_Nm: 1, "
       "sd_Nm: 1, source: s, use: fit}\n",
       "/x.yaml:6:21: error: '/measurements/0/action' = 'elbow_flex' is not one of"},
      {"calibration: x\nmodel: corrected\ngroups:\n  - {name: g, muscles: [deltoid], "
       "published_F0_N: [1, 2]}\nmeasurements:\n  - {id: a, action: elbow_flexion, mean_Nm: 1, "
       "sd_Nm: 0, source: s, use: fit}\n",
       "sd_Nm"},
  };

  char tmpl[] = "/tmp/asw_cal_XXXXXX";
  const char* tdir = mkdtemp(tmpl);
  cr_assert(tdir);
  for (size_t k = 0; k < sizeof(bad) / sizeof(bad[0]); k++) {
    char path[256];
    snprintf(path, sizeof(path), "%s/x.yaml", tdir);
    FILE* f = fopen(path, "w");
    cr_assert(f);
    fputs(bad[k].text, f);
    fclose(f);
    aswsCalib* c = malloc(sizeof(*c));
    aswError err;
    cr_expect(asws_loadCalibration(c, path, models, &err) != ASW_OK, "file %zu accepted", k);
    cr_expect(strstr(err.msg, bad[k].msg) != NULL, "file %zu: '%s' lacks '%s'", k, err.msg,
              bad[k].msg);
    remove(path);
    free(c);
  }
  rmdir(tdir);
}
