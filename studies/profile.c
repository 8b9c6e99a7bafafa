// profile.c: strength factors from clinical scales (profile.h, docs/profiles.md).
#include "profile.h"

#include <math.h>

// Fraction of intact strength at each tabulated manual-muscle-test grade (docs/profiles.md,
// "Grades and strength"):
//   5    1       intact
//   4.5  0.79    Herbison et al. 1996: elbow flexors of tetraplegic people were 1.26 times
//                stronger (myometer) when their grade had risen from 4.5 to 5
//   4    0.52    the same study, 4 -> 5: 1.91 times
//   3.5  0.30    the same study, 3.5 -> 4: 2.05 times (0.26) and 3.5 -> 4.5: 2.32 times (0.34);
//                their mean
//   3    0.048   Sato, Miura, Andrew 1999: knee extensors at grade 3 ("fair", just against
//                gravity) produce 4.8 +- 1.2 % of normal torque (men)
//   2    0.024   assumed: half of grade 3 (movement with gravity eliminated only)
//   1    0       assumed: a visible contraction without joint torque
//   0    0
static const double kGrade[] = {0, 1, 2, 3, 3.5, 4, 4.5, 5};
static const double kFraction[] = {0, 0, 0.024, 0.048, 0.30, 0.52, 0.79, 1};

enum { kNGrade = 8 };

double asws_gradeFraction(double g) {
  if (!(g >= 0 && g <= 5)) return -1;
  for (int k = 1; k < kNGrade; k++) {
    if (g <= kGrade[k]) {
      const double t = (g - kGrade[k - 1]) / (kGrade[k] - kGrade[k - 1]);
      return kFraction[k - 1] + t * (kFraction[k] - kFraction[k - 1]);
    }
  }
  return 1;
}

void asws_isncsciDefaultGrades(double grades[ASWS_NKEY], int level, double level_grade) {
  const int lv = level - ASW_ROOT_C5;
  for (int k = 0; k < ASWS_NKEY; k++) {
    grades[k] = k < lv ? 5 : (k == lv ? level_grade : (k == lv + 1 ? 1 : 0));
  }
}

int asws_isncsciCheck(const double grades[ASWS_NKEY], int level) {
  const int lv = level - ASW_ROOT_C5;
  if (lv < 0 || lv >= ASWS_NKEY) return 1;
  for (int k = 0; k < lv; k++) {
    if (grades[k] != 5) return k + 1;
  }
  if (grades[lv] < 3) return lv + 1;
  if (lv + 1 < ASWS_NKEY && grades[lv + 1] >= 3) return lv + 2;
  return 0;
}

void asws_isncsciFactors(const aswModel* m, const double grades[ASWS_NKEY], double spared,
                         double* factor) {
  double frac[ASW_NROOT];
  frac[ASW_ROOT_C3] = frac[ASW_ROOT_C4] = 1;  // above every cervical level with a key muscle
  for (int k = 0; k < ASWS_NKEY; k++)
    frac[ASW_ROOT_C5 + k] = asws_gradeFraction(grades[k]);
  for (int i = 0; i < m->nmus; i++) {
    double share = 0, f = 0;
    for (int r = 0; r < ASW_NROOT; r++) {
      share += m->mus[i].root[r];
      f += m->mus[i].root[r] * frac[r];
    }
    factor[i] = share > 0 ? spared * f : -1;
  }
}
