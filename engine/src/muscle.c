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
  // Eq. 7: exp(-40 (x - 0.95)^4 + (x - 0.95)^2); peak 1 at x = 0.95.
  aswNum d = x - 0.95, d2 = d * d;
  return exp(-40 * d2 * d2 + d2);
}

aswNum asw_f2(aswNum v) {
  // Eq. 7: 1.6 - 1.6 exp(-1.1 / (1 - v)^4 + 0.1 / (1 - v)^2), v > 0 lengthening. The raw
  // formula is singular at v = 1 (its limit from below is 1.6) and, being even in (1 - v),
  // falls again beyond it; it also dips below 0 for v < -3.7. Kept: 1.6 for v >= 1 and
  // max(0, raw) below, continuous and non-decreasing everywhere (docs/model.md).
  if (!(v < 1)) return 1.6;
  aswNum u = 1 - v, u2 = u * u;
  aswNum f = 1.6 - 1.6 * exp(-1.1 / (u2 * u2) + 0.1 / u2);
  return f > 0 ? f : 0;
}

aswNum asw_f3(aswNum x) {
  // Eq. 7: 1.3 atan(0.1 (x - 0.22)^10). The even power would make a slack muscle
  // (x < 0.22) pull again: zero there.
  if (!(x > 0.22)) return 0;
  aswNum d = x - 0.22, d2 = d * d, d4 = d2 * d2, d8 = d4 * d4;
  return 1.3 * atan(0.1 * d8 * d2);
}

// Global attachment point of muscle end `end`.
static void attachPoint(const aswModel* m, const aswBodies* b, int i, int end, aswNum p[3]) {
  int body = m->mus[i].body[end];
  if (body < 0) {
    aswu_copy3(p, m->mus[i].point[end]);
  } else {
    aswu_mulMatVec3(p, b->R[body], m->mus[i].point[end]);
    aswu_add3(p, p, b->pos[body]);
  }
}

void aswm_path(const aswModel* m, const aswBodies* b, int i, aswMusPath* mp) {
  attachPoint(m, b, i, 0, mp->p[0]);
  attachPoint(m, b, i, 1, mp->p[1]);
  aswu_sub3(mp->e, mp->p[1], mp->p[0]);
  mp->l = aswu_normalize3(mp->e);
}

void aswm_jointMoments(const aswKin* k, aswNum mu[ASW_NDOF][3]) {
  for (int j = 0; j < ASW_NDOF; j++) aswu_cross3(mu[j], k->org[j], k->axis[j]);
}

// firstCoord[b]: the first joint coordinate j with aswk_firstBody[j] >= b (b = 0 humerus ..
// 4 = past the hand). The coordinates are ordered by the first body they move, so the ones
// that move body b but not body a < b (a = -1: the trunk) are the contiguous range
// [firstCoord[a + 1], firstCoord[b + 1]).
static const int firstCoord[ASW_NBODY + 1] = {0, 3, 4, 5, 7};

int aswm_armRange(const aswModel* m, int i, int* j0) {
  const int b0 = m->mus[i].body[0], b1 = m->mus[i].body[1];
  const int lo = b0 < b1 ? b0 : b1, hi = b0 < b1 ? b1 : b0;
  *j0 = firstCoord[lo + 1];
  return firstCoord[hi + 1] - *j0;
}

void aswm_arms(const aswModel* m, const aswKin* k, const aswNum mu[ASW_NDOF][3], int i,
               const aswMusPath* mp, aswNum arm[ASW_NDOF]) {
  // dl/dx_j = e . (v1_j - v0_j), v_j = axis_j x p + mu_j the velocity of an end point that
  // coordinate j moves (bodies aswk_firstBody[j] .. hand), zero otherwise. e . (axis x p) =
  // axis . (p x e). A coordinate that moves both ends moves the muscle rigidly: it adds
  // axis . ((p1 - p0) x e) = 0, so only the coordinates that move exactly the distal end count
  // (aswm_armRange); the others get 0.
  int j0;
  const int nj = aswm_armRange(m, i, &j0);
  const int end = m->mus[i].body[1] > m->mus[i].body[0] ? 1 : 0;  // the distal end
  aswNum c[3];
  aswu_cross3(c, mp->p[end], mp->e);
  for (int j = 0; j < ASW_NDOF; j++) arm[j] = 0;
  for (int j = j0; j < j0 + nj; j++) {
    const aswNum dl = aswu_dot3(k->axis[j], c) + aswu_dot3(mu[j], mp->e);
    arm[j] = end ? -dl : dl;  // r = -dl/dx; an origin on the distal body lengthens as it moves
  }
}

void asw_muscleGeometry(const aswModel* m, const aswPose* p, aswNum* length, aswNum* arm) {
  aswKin k;
  aswNum mu[ASW_NDOF][3];
  aswk_forward(m, p, &k);
  aswm_jointMoments(&k, mu);
  for (int i = 0; i < m->nmus; i++) {
    aswMusPath mp;
    aswm_path(m, &k.b, i, &mp);
    if (length) length[i] = mp.l;
    if (arm) aswm_arms(m, &k, (const aswNum(*)[3])mu, i, &mp, arm + i * ASW_NDOF);
  }
}
