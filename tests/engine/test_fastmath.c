// test_fastmath.c: engine/src/fastmath.h against glibc's libm, in units in the last place
// (ulp) of libm's result: random arguments over the ranges the kinematics use and beyond, the
// points where the reductions switch, arguments near multiples of pi/2, and the special values
// that go to libm.
#include <criterion/criterion.h>
#include <criterion/logging.h>
#include <float.h>
#include <math.h>

#include "fastmath.h"
#include "fixtures.h"

// |a - b| in units of the last place of b (0 when both are equal, including equal zeros and
// NaNs).
static double ulps(double a, double b) {
  if (a == b || (isnan(a) && isnan(b))) return 0;
  if (!isfinite(a) || !isfinite(b)) return INFINITY;
  double ub = nextafter(fabs(b), INFINITY) - fabs(b);
  if (ub < DBL_MIN * DBL_EPSILON) ub = DBL_MIN * DBL_EPSILON;
  return fabs(a - b) / ub;
}

static double uniform(unsigned long long* rng, double lo, double hi) {
  return lo + (hi - lo) * fixture_rand(rng);
}

Test(fastmath, sincos_against_libm) {
  unsigned long long rng = 0x5eedf001u;
  double worst = 0, at = 0;
  int n = 0;
  for (int i = 0; i < 400000; i++) {
    double x;
    if (i < 200000) {
      x = uniform(&rng, -8, 8);  // joint angles and rotation-vector norms
    } else if (i < 300000) {
      x = uniform(&rng, -1e5, 1e5);
    } else {
      // Next to multiples of pi/2, where the reduction cancels most digits.
      int k = (int)uniform(&rng, -2000, 2000);
      x = k * (M_PI / 2) + uniform(&rng, -1e-6, 1e-6) * pow(10, -uniform(&rng, 0, 9));
    }
    double s, c;
    aswf_sincos(x, &s, &c);
    double e = fmax(ulps(s, sin(x)), ulps(c, cos(x)));
    if (e > worst) worst = e, at = x;
    n++;
  }
  // Exactly representable neighbours of pi/2 and pi, and the switch to libm.
  const double xs[] = {0.0, -0.0,    M_PI_2,   M_PI,  -M_PI, 2 * M_PI, M_PI_4, nextafter(M_PI_4, 1),
                       1e5, 1e5 + 1, -1e5 - 1, 1e-300};
  for (unsigned i = 0; i < sizeof(xs) / sizeof(xs[0]); i++) {
    double s, c;
    aswf_sincos(xs[i], &s, &c);
    double e = fmax(ulps(s, sin(xs[i])), ulps(c, cos(xs[i])));
    if (e > worst) worst = e, at = xs[i];
    n++;
  }
  double s, c;
  aswf_sincos(NAN, &s, &c);
  cr_assert(isnan(s) && isnan(c));
  aswf_sincos(INFINITY, &s, &c);
  cr_assert(isnan(s) && isnan(c));
  cr_log_info("aswf_sincos: %d arguments, largest difference from libm %.2f ulp (x = %.17g)", n,
              worst, at);
  cr_assert(worst <= 2, "sincos off by %.2f ulp at %.17g", worst, at);
}

Test(fastmath, atan2_against_libm) {
  unsigned long long rng = 0x5eedf002u;
  double worst = 0, aty = 0, atx = 0;
  int n = 0;
  for (int i = 0; i < 400000; i++) {
    double y, x;
    if (i < 200000) {
      y = uniform(&rng, -1, 1), x = uniform(&rng, -1, 1);  // rotation-matrix entries
    } else if (i < 300000) {
      // Ratios across the switch points 7/16, 11/16 and 1 of the reduction.
      x = uniform(&rng, -1, 1);
      y = x * uniform(&rng, 0.3, 1.4) * (uniform(&rng, 0, 1) < 0.5 ? -1 : 1);
    } else {
      // Wide magnitudes: tiny and huge ratios.
      y = uniform(&rng, -1, 1) * pow(10, uniform(&rng, -300, 300));
      x = uniform(&rng, -1, 1) * pow(10, uniform(&rng, -300, 300));
    }
    double e = ulps(aswf_atan2(y, x), atan2(y, x));
    if (e > worst) worst = e, aty = y, atx = x;
    n++;
  }
  const double sp[][2] = {{0, 1},        {-0.0, 1},      {0, -1},    {-0.0, -1},  {1, 0},
                          {1, -0.0},     {-1, 0},        {-1, -0.0}, {0, 0},      {-0.0, -0.0},
                          {0, -0.0},     {1, 1},         {-1, -1},   {1e-310, 1}, {1, 1e-310},
                          {INFINITY, 1}, {1, -INFINITY}, {NAN, 1},   {0.4375, 1}, {0.6875, 1}};
  for (unsigned i = 0; i < sizeof(sp) / sizeof(sp[0]); i++) {
    double a = aswf_atan2(sp[i][0], sp[i][1]), b = atan2(sp[i][0], sp[i][1]);
    cr_assert(signbit(a) == signbit(b) || isnan(b), "atan2(%g, %g): sign of %g vs %g", sp[i][0],
              sp[i][1], a, b);
    double e = ulps(a, b);
    if (e > worst) worst = e, aty = sp[i][0], atx = sp[i][1];
    n++;
  }
  cr_log_info(
      "aswf_atan2: %d argument pairs, largest difference from libm %.2f ulp "
      "(y = %.17g, x = %.17g)",
      n, worst, aty, atx);
  cr_assert(worst <= 2.5, "atan2 off by %.2f ulp at (%.17g, %.17g)", worst, aty, atx);
}

Test(fastmath, asin_against_libm) {
  unsigned long long rng = 0x5eedf003u;
  double worst = 0, at = 0;
  int n = 0;
  for (int i = 0; i < 200000; i++) {
    double x = i < 100000 ? uniform(&rng, -1, 1)
                          : copysign(1 - pow(10, -uniform(&rng, 0, 16)), uniform(&rng, -1, 1));
    double e = ulps(aswf_asin(x), asin(x));
    if (e > worst) worst = e, at = x;
    n++;
  }
  const double sp[] = {0.0, -0.0, 1, -1, 0.5, -0.5, 1e-300, nextafter(1, 0)};
  for (unsigned i = 0; i < sizeof(sp) / sizeof(sp[0]); i++) {
    double e = ulps(aswf_asin(sp[i]), asin(sp[i]));
    if (e > worst) worst = e, at = sp[i];
    n++;
  }
  cr_assert(isnan(aswf_asin(1.5)) && isnan(aswf_asin(NAN)));
  cr_log_info("aswf_asin: %d arguments, largest difference from libm %.2f ulp (x = %.17g)", n,
              worst, at);
  cr_assert(worst <= 2.5, "asin off by %.2f ulp at %.17g", worst, at);
}

Test(fastmath, exp_against_libm) {
  unsigned long long rng = 0x5eedf004u;
  double worst = 0, at = 0;
  int n = 0;
  for (int i = 0; i < 400000; i++) {
    // The muscle curves' arguments (about -3 to 0.01, and far below 0 near v = 1), then the
    // whole range the fast path takes, and its edges.
    double x = i < 200000   ? uniform(&rng, -4, 0.1)
               : i < 300000 ? uniform(&rng, -700, 700)
                            : copysign(700 - pow(10, -uniform(&rng, -2, 12)), uniform(&rng, -1, 1));
    double e = ulps(aswf_exp(x), exp(x));
    if (e > worst) worst = e, at = x;
    n++;
  }
  const double sp[] = {0.0, -0.0, 1,     -1,     1e-300, -1e-300, 0.5 * M_LN2, -0.5 * M_LN2,
                       700, -700, 709.7, -745.2, -1e8,   1e8,     HUGE_VAL,    -HUGE_VAL};
  for (unsigned i = 0; i < sizeof(sp) / sizeof(sp[0]); i++) {
    double e = ulps(aswf_exp(sp[i]), exp(sp[i]));
    if (e > worst) worst = e, at = sp[i];
    n++;
  }
  cr_assert(isnan(aswf_exp(NAN)));
  cr_expect(aswf_exp(-1e8) == 0 && aswf_exp(-HUGE_VAL) == 0 && aswf_exp(HUGE_VAL) == HUGE_VAL);
  cr_log_info("aswf_exp: %d arguments, largest difference from libm %.2f ulp (x = %.17g)", n, worst,
              at);
  cr_assert(worst <= 1.0, "exp off by %.2f ulp at %.17g", worst, at);
}

// The branch-free exp of the muscle curves, evaluated the way the engine does (a loop over an
// array, which the kernel flags vectorize): libm to 1 ulp on [-708, 700], 0 below, NaN kept.
Test(fastmath, exp_flat_against_libm) {
  enum { N = 4096 };

  static double x[N], y[N];
  unsigned long long rng = 0x5eedf00au;
  double worst = 0, at = 0;
  int n = 0;
  for (int rep = 0; rep < 100; rep++) {
    for (int i = 0; i < N; i++) {
      x[i] = rep < 50   ? uniform(&rng, -4, 0.1)
             : rep < 90 ? uniform(&rng, -700, 700)
                        : copysign(700 - pow(10, -uniform(&rng, -2, 12)), uniform(&rng, -1, 1));
    }
    for (int i = 0; i < N; i++)
      y[i] = aswf_expFlat(x[i]);
    for (int i = 0; i < N; i++, n++) {
      double e = ulps(y[i], exp(x[i]));
      if (e > worst) worst = e, at = x[i];
    }
  }
  const double sp[] = {0.0,         -0.0,         1,   -1,   1e-300, -1e-300,
                       0.5 * M_LN2, -0.5 * M_LN2, 700, -700, -705,   -708};
  for (unsigned i = 0; i < sizeof(sp) / sizeof(sp[0]); i++, n++) {
    double e = ulps(aswf_expFlat(sp[i]), exp(sp[i]));
    if (e > worst) worst = e, at = sp[i];
  }
  const double below[] = {-708.01, -745.2, -1e8, -HUGE_VAL};
  for (unsigned i = 0; i < sizeof(below) / sizeof(below[0]); i++) {
    cr_assert(aswf_expFlat(below[i]) == 0, "expFlat(%g) = %g, not 0", below[i],
              aswf_expFlat(below[i]));
  }
  cr_assert(isnan(aswf_expFlat(NAN)));
  cr_assert(aswf_expFlat(1e8) == aswf_expFlat(700) && aswf_expFlat(700) == exp(700));
  cr_log_info("aswf_expFlat: %d arguments, largest difference from libm %.2f ulp (x = %.17g)", n,
              worst, at);
  cr_assert(worst <= 1.0, "expFlat off by %.2f ulp at %.17g", worst, at);
}
