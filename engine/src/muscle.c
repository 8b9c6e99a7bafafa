// muscle.c: muscle-tendon curves (Eqs. 6-7) and straight-line muscle paths (Section 3.2).
//
// A muscle is a straight line from its origin (body[0], point[0]) to its insertion (body[1],
// point[1]); body -1 is the trunk, whose points are global. Its length l, the unit vector e
// from origin to insertion, and its moment arms r_j = -dl/dx_j (positive when shortening
// the muscle increases joint coordinate x_j) follow from the joint-coordinate kinematics.
#include "muscle.h"

#include <math.h>
#include <string.h>

#include "spatial.h"

aswNum asw_f1(aswNum x) {
  return aswm_f1(x);
}

aswNum asw_f2(aswNum v) {
  return aswm_f2(v);
}

aswNum asw_f3(aswNum x) {
  return aswm_f3(x);
}

void asw_muscleGeometry(const aswModel* m, const aswPose* p, aswNum* length, aswNum* arm) {
  aswKin k;
  aswNum mu[ASW_NDOF][3];
  aswk_forward(m, p, &k);
  aswk_jointMoments(&k, mu);
  for (int i = 0; i < m->nmus; i++) {
    aswMusPath mp;
    aswm_path(m, &k.b, i, &mp);
    if (length) length[i] = mp.l;
    if (arm) aswm_arms(m, &k, (const aswNum(*)[3])mu, i, &mp, arm + i * ASW_NDOF);
  }
}
