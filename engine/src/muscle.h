// muscle.h: muscle paths for the dynamics (engine-internal). Curves and the public geometry
// function are in armsweep.h.
#ifndef ASW_MUSCLE_H
#define ASW_MUSCLE_H

#include <math.h>

#include "armsweep.h"
#include "fastmath.h"
#include "kinematics.h"
#include "spatial.h"

typedef struct aswMusPath_ {
  aswNum p[2][3];  // origin and insertion, global [m]
  aswNum e[3];     // unit vector origin -> insertion
  aswNum l;        // length [m]
} aswMusPath;

// The curves of Eq. 7 (asw_f1..3 of armsweep.h), inline for the per-frame muscle loop. f1 and
// f2 have no branch (aswf_expFlat, selects), so that the loop over the muscles is vectorized.
static inline aswNum aswm_f1(aswNum x) {
  // exp(-40 (x - 0.95)^4 + (x - 0.95)^2); peak 1 at x = 0.95.
  aswNum d = x - 0.95, d2 = d * d;
  return aswf_expFlat(-40 * d2 * d2 + d2);
}

static inline aswNum aswm_f2(aswNum v) {
  // 1.6 - 1.6 exp(-1.1 / (1 - v)^4 + 0.1 / (1 - v)^2), v > 0 lengthening. The raw formula is
  // singular at v = 1 (its limit from below is 1.6) and, being even in (1 - v), falls again
  // beyond it; it also dips below 0 for v < -3.7. Kept: 1.6 for v >= 1 (and NaN) and
  // max(0, raw) below, continuous and non-decreasing everywhere (docs/model.md).
  aswNum u = 1 - v, r = 1 / (u * u);  // one division for both powers; inf at v = 1, unused
  aswNum f = 1.6 - 1.6 * aswf_expFlat((-1.1 * r + 0.1) * r);
  f = f > 0 ? f : 0;
  return v < 1 ? f : 1.6;
}

static inline aswNum aswm_f3(aswNum x) {
  // 1.3 atan(0.1 (x - 0.22)^10). The even power would make a slack muscle (x < 0.22) pull
  // again: zero there.
  if (!(x > 0.22)) return 0;
  aswNum d = x - 0.22, d2 = d * d, d4 = d2 * d2, d8 = d4 * d4;
  return 1.3 * aswf_atan2(0.1 * d8 * d2, 1.0);
}

// End `end` of muscle i at body poses b, into three scalars.
static inline void aswm_end(const aswModel* m, const aswBodies* b, int i, int end, aswNum* x,
                            aswNum* y, aswNum* z) {
  const aswNum* pt = m->mus[i].point[end];
  const int body = m->mus[i].body[end];
  if (body < 0) {
    *x = pt[0], *y = pt[1], *z = pt[2];
  } else {
    const aswNum* R = b->R[body];
    const aswNum* o = b->pos[body];
    *x = R[0] * pt[0] + R[1] * pt[1] + R[2] * pt[2] + o[0];
    *y = R[3] * pt[0] + R[4] * pt[1] + R[5] * pt[2] + o[1];
    *z = R[6] * pt[0] + R[7] * pt[1] + R[8] * pt[2] + o[2];
  }
}

// End points of muscle i at body poses b, and mp->e = p1 - p0 not yet normalized (mp->l is
// not set). In scalars, each stored once: reading just-stored parts of mp->p back as wider
// loads (as the vectorized subtraction did) stalls on store forwarding.
static inline void aswm_ends(const aswModel* m, const aswBodies* b, int i, aswMusPath* mp) {
  aswNum x0, y0, z0, x1, y1, z1;
  aswm_end(m, b, i, 0, &x0, &y0, &z0);
  aswm_end(m, b, i, 1, &x1, &y1, &z1);
  mp->p[0][0] = x0, mp->p[0][1] = y0, mp->p[0][2] = z0;
  mp->p[1][0] = x1, mp->p[1][1] = y1, mp->p[1][2] = z1;
  mp->e[0] = x1 - x0, mp->e[1] = y1 - y0, mp->e[2] = z1 - z0;
}

// Path of muscle i at body poses b.
static inline void aswm_path(const aswModel* m, const aswBodies* b, int i, aswMusPath* mp) {
  aswm_ends(m, b, i, mp);
  mp->l = aswv_normalize3(mp->e);
}

// The joint coordinates that move exactly one end of muscle i: [*j0, *j0 + count), count
// returned (the moment arms of all the others are 0). The coordinates are ordered by the first
// body they move (aswk_firstBody), so the ones that move body b but not body a < b (a = -1: the
// trunk) are the contiguous range [firstCoord[a + 1], firstCoord[b + 1]), firstCoord[b] being
// the first coordinate that moves body b (b = 4: past the hand).
static inline int aswm_armRange(const aswModel* m, int i, int* j0) {
  static const int firstCoord[ASW_NBODY + 1] = {0, 3, 4, 5, 7};
  const int b0 = m->mus[i].body[0], b1 = m->mus[i].body[1];
  const int lo = b0 < b1 ? b0 : b1, hi = b0 < b1 ? b1 : b0;
  *j0 = firstCoord[lo + 1];
  return firstCoord[hi + 1] - *j0;
}

// Moment arms r_j = -dl/dx_j of muscle i (7 joint coordinates) [m per rad]; mu from
// aswk_jointMoments of the same kinematics.
static inline void aswm_arms(const aswModel* m, const aswKin* k, const aswNum mu[ASW_NDOF][3],
                             int i, const aswMusPath* mp, aswNum arm[ASW_NDOF]) {
  // dl/dx_j = e . (v1_j - v0_j), v_j = axis_j x p + mu_j the velocity of an end point that
  // coordinate j moves (bodies aswk_firstBody[j] .. hand), zero otherwise. e . (axis x p) =
  // axis . (p x e). A coordinate that moves both ends moves the muscle rigidly: it adds
  // axis . ((p1 - p0) x e) = 0, so only the coordinates that move exactly the distal end count
  // (aswm_armRange); the others get 0.
  int j0;
  const int nj = aswm_armRange(m, i, &j0);
  const int end = m->mus[i].body[1] > m->mus[i].body[0] ? 1 : 0;  // the distal end
  aswNum c[3];
  aswv_cross3(c, mp->p[end], mp->e);
  for (int j = 0; j < ASW_NDOF; j++)
    arm[j] = 0;
  for (int j = j0; j < j0 + nj; j++) {
    const aswNum dl = aswv_dot3(k->axis[j], c) + aswv_dot3(mu[j], mp->e);
    arm[j] = end ? -dl : dl;  // r = -dl/dx; an origin on the distal body lengthens as it moves
  }
}

#endif  // ASW_MUSCLE_H
