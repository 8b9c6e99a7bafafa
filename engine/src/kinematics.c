// kinematics.c: forward kinematics, the joint and grip constraints (Section 2.1), the nine
// angles of Table 1 and the ergonomic index (Eq. 1), with analytic derivatives.
//
// Conventions are in docs/model.md; the body coordinates q are, per body k (humerus, ulna,
// radius, hand), the CoM position q[6k..6k+2] and a global rotation increment q[6k+3..6k+5]
// applied as R <- exp([dphi]x) R.
#include "kinematics.h"

#include <math.h>
#include <string.h>

#include "fastmath.h"
#include "spatial.h"

const int aswk_firstBody[ASW_NDOF] = {ASW_HUMERUS, ASW_HUMERUS, ASW_HUMERUS, ASW_ULNA,
                                      ASW_RADIUS,  ASW_HAND,    ASW_HAND};

// Reference posture (Fig. 1): segment x = -Z (distal), y = +Y (medial), z = +X (anterior).
const aswNum aswk_R0[9] = {0, 0, 1, 0, 1, 0, -1, 0, 0};

void asw_referencePose(aswPose* p) {
  memset(p, 0, sizeof(*p));
  memcpy(p->Rh, aswk_R0, sizeof(aswk_R0));
}

void asw_quatFromRotation(aswNum q[4], const aswNum R[9]) {
  // Shepperd's method: the largest of the four pivots, for accuracy near every angle.
  aswNum tr = R[0] + R[4] + R[8];
  if (tr > 0) {
    aswNum s = sqrt(tr + 1) * 2;
    q[0] = 0.25 * s;
    q[1] = (R[7] - R[5]) / s;
    q[2] = (R[2] - R[6]) / s;
    q[3] = (R[3] - R[1]) / s;
  } else if (R[0] > R[4] && R[0] > R[8]) {
    aswNum s = sqrt(1 + R[0] - R[4] - R[8]) * 2;
    q[0] = (R[7] - R[5]) / s;
    q[1] = 0.25 * s;
    q[2] = (R[1] + R[3]) / s;
    q[3] = (R[2] + R[6]) / s;
  } else if (R[4] > R[8]) {
    aswNum s = sqrt(1 + R[4] - R[0] - R[8]) * 2;
    q[0] = (R[2] - R[6]) / s;
    q[1] = (R[1] + R[3]) / s;
    q[2] = 0.25 * s;
    q[3] = (R[5] + R[7]) / s;
  } else {
    aswNum s = sqrt(1 + R[8] - R[0] - R[4]) * 2;
    q[0] = (R[3] - R[1]) / s;
    q[1] = (R[2] + R[6]) / s;
    q[2] = (R[5] + R[7]) / s;
    q[3] = 0.25 * s;
  }
  if (q[0] < 0) {
    for (int i = 0; i < 4; i++)
      q[i] = -q[i];
  }
}

void asw_poseFromAngles(aswPose* p, const aswNum q[ASW_NDOF], aswNum Ry[9], aswNum RyRx[9]) {
  aswNum Y[9], X[9], Z[9], T[9], Q[9];
  aswv_rotY(Y, -q[0]);
  aswv_rotX(X, q[2]);
  aswv_rotZ(Z, q[1]);
  aswv_mulMat3(T, Y, X);
  aswv_mulMat3(Q, T, Z);
  aswv_mulMat3(p->Rh, Q, aswk_R0);
  p->elbow = q[3];
  p->pronation = q[4];
  p->wrist[0] = q[5];
  p->wrist[1] = q[6];
  if (Ry) memcpy(Ry, Y, sizeof(Y));
  if (RyRx) memcpy(RyRx, T, sizeof(T));
}

// point = r + R s
static void bodyPoint(aswNum out[3], const aswNum r[3], const aswNum R[9], const aswNum s[3]) {
  aswv_mulMatVec3(out, R, s);
  aswv_add3(out, out, r);
}

void aswk_forward(const aswModel* m, const aswPose* p, aswKin* k) {
  aswBodies* b = &k->b;
  aswNum tmp[3], E[9], c, s;
  const aswNum* Rh = p->Rh;

  // Humerus: O fixed at the origin.
  memcpy(b->R[ASW_HUMERUS], Rh, sizeof(p->Rh));
  aswv_mulMatVec3(tmp, Rh, m->pO_h);
  aswv_scl3(b->pos[ASW_HUMERUS], tmp, -1);
  memset(k->pO, 0, sizeof(k->pO));
  bodyPoint(k->pA, b->pos[ASW_HUMERUS], Rh, m->pA_h);
  bodyPoint(k->pB, b->pos[ASW_HUMERUS], Rh, m->pB_h);

  // Ulna: revolute about the humerus y axis through B. R_u = R_h Ry(elbow) mixes columns 0, 2.
  aswNum* Ru = b->R[ASW_ULNA];
  aswf_sincos(p->elbow, &s, &c);
  for (int i = 0; i < 3; i++) {
    const aswNum h0 = Rh[3 * i], h2 = Rh[3 * i + 2];
    Ru[3 * i] = c * h0 - s * h2;
    Ru[3 * i + 1] = Rh[3 * i + 1];
    Ru[3 * i + 2] = s * h0 + c * h2;
  }
  aswv_mulMatVec3(tmp, Ru, m->pB_u);
  aswv_sub3(b->pos[ASW_ULNA], k->pB, tmp);

  // Radius: at zero pronation parallel to the ulna; pronation turns it about A -> C, which is
  // fixed in the ulna (A on the elbow axis, C on the ulna axis). The turn about the global axis
  // R_u ac is R_u Rot(ac) R_u^T, so R_r = R_u Rot(ac, pronation) with ac in body coordinates.
  aswNum ac[3];
  aswv_sub3(ac, m->pC_r, m->pA_r);
  aswv_normalize3(ac);
  aswv_axisAngle(E, ac, p->pronation);
  aswv_mulMat3(b->R[ASW_RADIUS], Ru, E);
  aswv_mulMatVec3(tmp, b->R[ASW_RADIUS], m->pA_r);
  aswv_sub3(b->pos[ASW_RADIUS], k->pA, tmp);
  bodyPoint(k->pC, b->pos[ASW_RADIUS], b->R[ASW_RADIUS], m->pC_r);
  bodyPoint(k->pD, b->pos[ASW_RADIUS], b->R[ASW_RADIUS], m->pD_r);

  // Hand: universal joint at D, first about the radius y axis, then about the hand z axis:
  // R_p = R_r Ry(w0) Rz(w1).
  aswNum c0, s0, c1, s1;
  aswf_sincos(p->wrist[0], &s0, &c0);
  aswf_sincos(p->wrist[1], &s1, &c1);
  const aswNum YZ[9] = {c0 * c1, -c0 * s1, s0, s1, c1, 0, -s0 * c1, s0 * s1, c0};
  aswv_mulMat3(b->R[ASW_HAND], b->R[ASW_RADIUS], YZ);
  aswv_mulMatVec3(tmp, b->R[ASW_HAND], m->pD_p);
  aswv_sub3(b->pos[ASW_HAND], k->pD, tmp);
  bodyPoint(k->pP, b->pos[ASW_HAND], b->R[ASW_HAND], m->pP_p);

  // Joint axes and points on them.
  static const aswNum ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0}, ez[3] = {0, 0, 1};
  aswv_copy3(k->axis[0], ex);
  aswv_copy3(k->axis[1], ey);
  aswv_copy3(k->axis[2], ez);
  for (int i = 0; i < 3; i++)
    aswv_copy3(k->org[i], k->pO);
  aswv_col3(k->axis[3], Rh, 1);
  aswv_copy3(k->org[3], k->pB);
  aswv_mulMatVec3(k->axis[4], Ru, ac);
  aswv_copy3(k->org[4], k->pA);
  aswv_col3(k->axis[5], b->R[ASW_RADIUS], 1);
  aswv_copy3(k->org[5], k->pD);
  aswv_col3(k->axis[6], b->R[ASW_HAND], 2);
  aswv_copy3(k->org[6], k->pD);
}

void asw_bodiesFromPose(const aswModel* m, const aswPose* p, aswBodies* b) {
  aswKin k;
  aswk_forward(m, p, &k);
  *b = k.b;
}

void aswk_step(aswPose* p, const aswNum dx[ASW_NDOF]) {
  aswNum E[9], R[9];
  aswv_expRot(E, dx);
  aswv_mulMat3(R, E, p->Rh);
  // Re-orthonormalize only when R^T R has drifted measurably from the identity (the product of
  // two rotations is one to rounding; the test is eighteen multiplications, the Gram-Schmidt
  // two square roots and two divisions).
  aswNum drift = 0;
  for (int a = 0; a < 3; a++) {
    for (int b = a; b < 3; b++) {
      const aswNum g = R[a] * R[b] + R[3 + a] * R[3 + b] + R[6 + a] * R[6 + b] - (a == b);
      drift += fabs(g);
    }
  }
  if (!(drift < 8e-15)) aswv_orthonormalize(R);
  memcpy(p->Rh, R, sizeof(R));
  p->elbow += dx[3];
  p->pronation += dx[4];
  p->wrist[0] += dx[5];
  p->wrist[1] += dx[6];
}

void aswk_diff(aswNum dx[ASW_NDOF], const aswPose* b, const aswPose* a) {
  aswNum R[9];
  aswv_mulMatMatT3(R, b->Rh, a->Rh);
  aswv_logRot(dx, R);
  dx[3] = b->elbow - a->elbow;
  dx[4] = b->pronation - a->pronation;
  dx[5] = b->wrist[0] - a->wrist[0];
  dx[6] = b->wrist[1] - a->wrist[1];
}

void aswk_jacobian(const aswKin* k, aswNum J[ASW_NQ * ASW_NDOF]) {
  memset(J, 0, sizeof(aswNum) * ASW_NQ * ASW_NDOF);
  for (int i = 0; i < ASW_NDOF; i++) {
    for (int body = aswk_firstBody[i]; body < ASW_NBODY; body++) {
      aswNum d[3], v[3];
      aswv_sub3(d, k->b.pos[body], k->org[i]);
      aswv_cross3(v, k->axis[i], d);
      for (int c = 0; c < 3; c++) {
        J[(6 * body + c) * ASW_NDOF + i] = v[c];
        J[(6 * body + 3 + c) * ASW_NDOF + i] = k->axis[i][c];
      }
    }
  }
}

//------------------------------------------------------------------------------------------------
// Angles (Table 1) and their derivatives.

// Every angle is atan2 or asin of entries of a relative rotation A^T B (A, B: global
// orientations of the proximal and distal bodies). The entry a_i . b_j (columns of A and B)
// changes under a global rotation increment phi of B by phi . (b_j x a_i), and under the same
// increment of A by minus that: the gradients are cross products of global columns, with no
// matrix product and no change of frame.

// Column c of R (NULL: the identity) into v.
static inline void column(const aswNum* R, int c, aswNum v[3]) {
  if (R) {
    v[0] = R[c], v[1] = R[3 + c], v[2] = R[6 + c];
  } else {
    v[0] = v[1] = v[2] = 0;
    v[c] = 1;
  }
}

// s a_i . b_j and its gradient s b_j x a_i for increments of B (A = NULL: the identity).
static inline aswNum entryG(const aswNum* A, int i, const aswNum* B, int j, aswNum s, aswNum g[3]) {
  aswNum a[3], bj[3];
  column(A, i, a);
  column(B, j, bj);
  aswv_cross3(g, bj, a);
  aswv_scl3(g, g, s);
  return s * aswv_dot3(a, bj);
}

// atan2(y, x) and its gradient from those of y and x.
static inline aswNum atan2G(aswNum y, const aswNum gy[3], aswNum x, const aswNum gx[3],
                            aswNum w[3]) {
  const aswNum inv = 1 / (x * x + y * y);
  for (int c = 0; c < 3; c++)
    w[c] = (x * gy[c] - y * gx[c]) * inv;
  return aswf_atan2(y, x);
}

// asin(x) and its gradient from that of x (x clamped to [-1, 1]).
static inline aswNum asinG(aswNum x, const aswNum gx[3], aswNum w[3]) {
  if (x > 1) x = 1;
  if (x < -1) x = -1;
  const aswNum inv = 1 / sqrt(aswv_max((1 - x) * (1 + x), 1e-300));
  for (int c = 0; c < 3; c++)
    w[c] = gx[c] * inv;
  return aswf_asin(x);
}

// Proximal and distal body of each angle (alpha_1..3: the trunk and the humerus).
static const int angleBodies[ASW_NANGLE][2] = {
    {-1, ASW_HUMERUS},         {-1, ASW_HUMERUS},         {-1, ASW_HUMERUS},
    {ASW_HUMERUS, ASW_ULNA},   {ASW_HUMERUS, ASW_RADIUS}, {ASW_HUMERUS, ASW_RADIUS},
    {ASW_HUMERUS, ASW_RADIUS}, {ASW_RADIUS, ASW_HAND},    {ASW_RADIUS, ASW_HAND}};

// Angles and w[i] = d alpha_i / d phi_distal (global rotation increment of the distal body;
// the proximal body gets -w[i]).
static void angleW(const aswBodies* b, aswNum alpha[ASW_NANGLE], aswNum w[ASW_NANGLE][3]) {
  aswNum gy[3], gx[3];
  const aswNum *Rh = b->R[ASW_HUMERUS], *Ru = b->R[ASW_ULNA], *Rr = b->R[ASW_RADIUS],
               *Rp = b->R[ASW_HAND];
  // Shoulder: Q = R_h R0^T = Ry(-a1) Rx(a3) Rz(a2) (flexion, adduction, internal rotation:
  // the right-hand turn about the humerus axis pointing up, docs/model.md §5), whose columns
  // are (h_2, h_1, -h_0) (h_j: columns of R_h): Q_ij = e_i . (column of R_h).
  aswNum y = entryG(NULL, 0, Rh, 0, 1, gy), x = entryG(NULL, 2, Rh, 0, -1, gx);
  alpha[0] = atan2G(y, gy, x, gx, w[0]);  // a1 = atan2(-Q02, Q22)
  y = entryG(NULL, 1, Rh, 2, 1, gy), x = entryG(NULL, 1, Rh, 1, 1, gx);
  alpha[1] = atan2G(y, gy, x, gx, w[1]);  // a2 = atan2(Q10, Q11)
  x = entryG(NULL, 1, Rh, 0, 1, gx);
  alpha[2] = asinG(x, gx, w[2]);  // a3 = asin(-Q12)

  // Elbow: M = R_h^T R_u = Ry(a4).
  y = entryG(Rh, 2, Ru, 0, -1, gy), x = entryG(Rh, 0, Ru, 0, 1, gx);
  alpha[3] = atan2G(y, gy, x, gx, w[3]);  // a4 = atan2(-M20, M00)

  // Radius relative to the humerus: M = R_h^T R_r = Ry(a5) Rz(a6) Rx(a7).
  y = entryG(Rh, 2, Rr, 0, -1, gy), x = entryG(Rh, 0, Rr, 0, 1, gx);
  alpha[4] = atan2G(y, gy, x, gx, w[4]);  // a5 = atan2(-M20, M00)
  x = entryG(Rh, 1, Rr, 0, 1, gx);
  alpha[5] = asinG(x, gx, w[5]);  // a6 = asin(M10)
  y = entryG(Rh, 1, Rr, 2, -1, gy), x = entryG(Rh, 1, Rr, 1, 1, gx);
  alpha[6] = atan2G(y, gy, x, gx, w[6]);  // a7 = atan2(-M12, M11)
  // Pronation runs to -180 deg: put the branch cut at +90 deg (never reached) instead of 180.
  if (alpha[6] > 0.5 * M_PI) alpha[6] -= 2 * M_PI;

  // Wrist: M = R_r^T R_p = Ry(a8) Rz(a9).
  y = entryG(Rr, 0, Rp, 2, 1, gy), x = entryG(Rr, 2, Rp, 2, 1, gx);
  alpha[7] = atan2G(y, gy, x, gx, w[7]);  // a8 = atan2(M02, M22)
  y = entryG(Rr, 1, Rp, 0, 1, gy), x = entryG(Rr, 1, Rp, 1, 1, gx);
  alpha[8] = atan2G(y, gy, x, gx, w[8]);  // a9 = atan2(M10, M11)
}

void aswk_angleRotGrad(const aswBodies* b, aswNum alpha[ASW_NANGLE],
                       aswNum dphi[ASW_NANGLE][ASW_NBODY][3]) {
  aswNum w[ASW_NANGLE][3];
  angleW(b, alpha, w);
  memset(dphi, 0, sizeof(aswNum) * ASW_NANGLE * ASW_NBODY * 3);
  for (int i = 0; i < ASW_NANGLE; i++) {
    for (int c = 0; c < 3; c++) {
      dphi[i][angleBodies[i][1]][c] = w[i][c];
      if (angleBodies[i][0] >= 0) dphi[i][angleBodies[i][0]][c] = -w[i][c];
    }
  }
}

void asw_angles(const aswModel* m, const aswBodies* b, aswNum alpha[ASW_NANGLE], aswNum* dalpha) {
  (void)m;
  aswNum dphi[ASW_NANGLE][ASW_NBODY][3];
  aswk_angleRotGrad(b, alpha, dphi);
  if (!dalpha) return;
  memset(dalpha, 0, sizeof(aswNum) * ASW_NANGLE * ASW_NQ);
  for (int i = 0; i < ASW_NANGLE; i++) {
    for (int k = 0; k < ASW_NBODY; k++) {
      for (int c = 0; c < 3; c++)
        dalpha[i * ASW_NQ + 6 * k + 3 + c] = dphi[i][k][c];
    }
  }
}

void aswk_angles(const aswModel* m, const aswKin* k, aswNum alpha[ASW_NANGLE], aswNum* dalpha) {
  (void)m;
  aswNum w[ASW_NANGLE][3];
  angleW(&k->b, alpha, w);
  if (!dalpha) return;
  // A coordinate that moves both bodies of a relative angle does not change it; one that moves
  // only the distal body contributes w . axis.
  memset(dalpha, 0, sizeof(aswNum) * ASW_NANGLE * ASW_NDOF);
  for (int i = 0; i < ASW_NANGLE; i++) {
    int lo = angleBodies[i][0], hi = angleBodies[i][1];
    for (int j = 0; j < ASW_NDOF; j++) {
      int fb = aswk_firstBody[j];
      // coordinate j moves bodies fb..hand; it moves the distal body but not the proximal one
      if (fb <= hi && fb > lo) dalpha[i * ASW_NDOF + j] = aswv_dot3(w[i], k->axis[j]);
    }
  }
}

aswNum aswk_ergonomicGrad(const aswModel* m, const aswKin* k, aswNum alpha[ASW_NANGLE],
                          aswNum grad[ASW_NDOF], aswNum (*wout)[3]) {
  // dH/dx_j = sum_i dH/dalpha_i (w_i . axis_j) = axis_j . (sum_i dH/dalpha_i w_i) over the
  // angles coordinate j changes (the rule of aswk_angles: it moves the distal body of the
  // angle but not the proximal one): the shoulder coordinates alpha_1..3, the elbow
  // alpha_4..7, pronation alpha_5..7, the two wrist coordinates alpha_8, alpha_9. Four sums of
  // 3-vectors instead of the 9 x 7 matrix.
  aswNum wloc[ASW_NANGLE][3], dH[ASW_NANGLE];
  aswNum(*w)[3] = wout ? wout : wloc;
  angleW(&k->b, alpha, w);
  aswNum H = asw_ergonomic(m, alpha, dH);
  aswNum sh[3], el[3], fa[3], wr[3];
  for (int c = 0; c < 3; c++) {
    sh[c] = dH[0] * w[0][c] + dH[1] * w[1][c] + dH[2] * w[2][c];
    fa[c] = dH[4] * w[4][c] + dH[5] * w[5][c] + dH[6] * w[6][c];
    el[c] = dH[3] * w[3][c] + fa[c];
    wr[c] = dH[7] * w[7][c] + dH[8] * w[8][c];
  }
  for (int j = 0; j < 3; j++)
    grad[j] = aswv_dot3(sh, k->axis[j]);
  grad[3] = aswv_dot3(el, k->axis[3]);
  grad[4] = aswv_dot3(fa, k->axis[4]);
  grad[5] = aswv_dot3(wr, k->axis[5]);
  grad[6] = aswv_dot3(wr, k->axis[6]);
  return H;
}

//------------------------------------------------------------------------------------------------
// Directional second derivatives of the Lagrangian (docs/model.md §8).

// The entries behind each angle, as written out in angleW: alpha = atan2(y, x) or asin(x) with
// y = sy a_iy . b_jy and x = sx a_ix . b_jx, a_* columns of the proximal body's orientation
// (the identity for the trunk, -1) and b_* of the distal one's.
typedef struct {
  int prox, dist, isAsin;
  int yi, yj, xi, xj;
  aswNum sy, sx;
} AngleDef;

static const AngleDef angleDefs[ASW_NANGLE] = {
    {-1, ASW_HUMERUS, 0, 0, 0, 2, 0, 1, -1},         {-1, ASW_HUMERUS, 0, 1, 2, 1, 1, 1, 1},
    {-1, ASW_HUMERUS, 1, 0, 0, 1, 0, 0, 1},          {ASW_HUMERUS, ASW_ULNA, 0, 2, 0, 0, 0, -1, 1},
    {ASW_HUMERUS, ASW_RADIUS, 0, 2, 0, 0, 0, -1, 1}, {ASW_HUMERUS, ASW_RADIUS, 1, 0, 0, 1, 0, 0, 1},
    {ASW_HUMERUS, ASW_RADIUS, 0, 1, 2, 1, 1, -1, 1}, {ASW_RADIUS, ASW_HAND, 0, 0, 2, 2, 2, 1, 1},
    {ASW_RADIUS, ASW_HAND, 0, 1, 0, 1, 1, 1, 1}};

// An entry E = s a . b of a relative rotation with its gradient g = s b x a.
typedef struct {
  aswNum a[3], b[3], ab, s;
} Entry;

static inline void entrySet(Entry* e, const aswNum* A, int i, const aswNum* B, int j, aswNum s) {
  column(A, i, e->a);
  column(B, j, e->b);
  e->ab = aswv_dot3(e->a, e->b);
  e->s = s;
}

// Rates of E and g under angular velocities wa (proximal body) and wb (distal): dE = (wb - wa)
// . g and, from (wb x b) x a + b x (wa x a) = b (wb . a) - a (wa . b) + (wa - wb) (a . b),
// dg = s (b (wb . a) - a (wa . b) - rel (a . b)) with rel = wb - wa.
static inline void entryRate(const Entry* e, const aswNum g[3], const aswNum wa[3],
                             const aswNum wb[3], const aswNum rel[3], aswNum* dE, aswNum dg[3]) {
  const aswNum wba = aswv_dot3(wb, e->a), wab = aswv_dot3(wa, e->b);
  *dE = aswv_dot3(rel, g);
  for (int c = 0; c < 3; c++)
    dg[c] = e->s * (e->b[c] * wba - e->a[c] * wab - rel[c] * e->ab);
}

// Angular velocity Om_b and moment M_b of every body for joint rates z (point velocities
// Om_b x p + M_b; mu_j = org_j x axis_j).
static void bodyRates(const aswKin* k, const aswNum mu[ASW_NDOF][3], const aswNum z[ASW_NDOF],
                      aswNum Om[ASW_NBODY][3], aswNum Mb[ASW_NBODY][3]) {
  for (int c = 0; c < 3; c++) {
    aswNum o = 0, mm = 0;
    for (int j = 0; j < 3; j++)
      o += k->axis[j][c] * z[j], mm += mu[j][c] * z[j];
    Om[ASW_HUMERUS][c] = o, Mb[ASW_HUMERUS][c] = mm;
    o += k->axis[3][c] * z[3], mm += mu[3][c] * z[3];
    Om[ASW_ULNA][c] = o, Mb[ASW_ULNA][c] = mm;
    o += k->axis[4][c] * z[4], mm += mu[4][c] * z[4];
    Om[ASW_RADIUS][c] = o, Mb[ASW_RADIUS][c] = mm;
    o += k->axis[5][c] * z[5] + k->axis[6][c] * z[6];
    mm += mu[5][c] * z[5] + mu[6][c] * z[6];
    Om[ASW_HAND][c] = o, Mb[ASW_HAND][c] = mm;
  }
}

void aswk_jointMoments(const aswKin* k, aswNum mu[ASW_NDOF][3]) {
  for (int j = 0; j < ASW_NDOF; j++)
    aswv_cross3(mu[j], k->org[j], k->axis[j]);
}

void aswk_bodyRates(const aswKin* k, const aswNum z[ASW_NDOF], aswNum om[ASW_NBODY][3],
                    aswNum v[ASW_NBODY][3]) {
  aswNum mu[ASW_NDOF][3], Mb[ASW_NBODY][3];
  aswk_jointMoments(k, mu);
  bodyRates(k, (const aswNum(*)[3])mu, z, om, Mb);
  for (int b = 0; b < ASW_NBODY; b++) {
    aswv_cross3(v[b], om[b], k->b.pos[b]);
    aswv_add3(v[b], v[b], Mb[b]);
  }
}

#define ASWK_MAXDIR 8

void aswk_lagrangianRate(const aswModel* m, const aswKin* k, const aswGrip* grip,
                         const aswNum lam[ASW_NGRIP], const aswNum* alpha0, const aswNum (*w0)[3],
                         const aswNum z[][ASW_NDOF], int nd, aswNum Kz[][ASW_NDOF]) {
  const aswBodies* bd = &k->b;
  aswNum alpha[ASW_NANGLE], w[ASW_NANGLE][3], dH[ASW_NANGLE], d2H[ASW_NANGLE];
  if (alpha0 && w0) {
    memcpy(alpha, alpha0, sizeof(alpha));
    memcpy(w, w0, sizeof(w));
  } else {
    angleW(bd, alpha, w);
  }
  asw_ergonomic(m, alpha, dH);
  for (int i = 0; i < ASW_NANGLE; i++) {
    // Eq. 1: H_i = w (a - aM)^4 / da^4, so H_i'' = 12 w (a - aM)^2 / da^4.
    const aswNum mid = 0.5 * (m->alpha_max[i] + m->alpha_min[i]);
    const aswNum ih = 2 / (m->alpha_max[i] - m->alpha_min[i]);
    const aswNum u = (alpha[i] - mid) * ih;
    d2H[i] = 12 * m->weight[i] * u * u * (ih * ih);
  }
  aswNum mu[ASW_NDOF][3];
  aswk_jointMoments(k, mu);
  for (int q0 = 0; q0 < nd; q0 += ASWK_MAXDIR) {
    const int nq = nd - q0 < ASWK_MAXDIR ? nd - q0 : ASWK_MAXDIR;
    aswNum Om[ASWK_MAXDIR][ASW_NBODY][3], Mb[ASWK_MAXDIR][ASW_NBODY][3];
    for (int q = 0; q < nq; q++)
      bodyRates(k, (const aswNum(*)[3])mu, z[q0 + q], Om[q], Mb[q]);

    // Rates of the group sums of aswk_ergonomicGrad (shoulder, elbow, forearm, wrist):
    // d(dH_i w_i) = H_i'' dalpha_i w_i + dH_i dw_i, dalpha_i = w_i . (Om_distal - Om_proximal).
    static const int angleGroup[ASW_NANGLE] = {0, 0, 0, 1, 2, 2, 2, 3, 3};
    const aswNum zero[3] = {0, 0, 0};
    aswNum dS[ASWK_MAXDIR][4][3];
    memset(dS, 0, sizeof(dS[0]) * (size_t)nq);
    for (int i = 0; i < ASW_NANGLE; i++) {
      const AngleDef* ad = &angleDefs[i];
      const aswNum* RA = ad->prox >= 0 ? bd->R[ad->prox] : NULL;
      const aswNum* RB = bd->R[ad->dist];
      Entry ex, ey;
      aswNum gx[3], gy[3] = {0, 0, 0}, x, y = 0;
      entrySet(&ex, RA, ad->xi, RB, ad->xj, ad->sx);
      aswv_cross3(gx, ex.b, ex.a);
      aswv_scl3(gx, gx, ad->sx);
      x = ad->sx * ex.ab;
      if (!ad->isAsin) {
        entrySet(&ey, RA, ad->yi, RB, ad->yj, ad->sy);
        aswv_cross3(gy, ey.b, ey.a);
        aswv_scl3(gy, gy, ad->sy);
        y = ad->sy * ey.ab;
      }
      const int gi = angleGroup[i];
      // The factors that do not depend on the direction, divided once: 1 / r2 (atan2), and
      // 1 / (1 - x^2) and its square root (asin).
      aswNum ir2 = 0, ic = 0, ic2 = 0;
      if (ad->isAsin) {
        const aswNum c2 = aswv_max((1 - x) * (1 + x), 1e-300);
        ic2 = 1 / c2, ic = 1 / sqrt(c2);
      } else {
        ir2 = 1 / (x * x + y * y);
      }
      for (int q = 0; q < nq; q++) {
        const aswNum* wa = ad->prox >= 0 ? Om[q][ad->prox] : zero;
        const aswNum* wb = Om[q][ad->dist];
        aswNum rel[3], dx, dgx[3], dw[3];
        aswv_sub3(rel, wb, wa);
        entryRate(&ex, gx, wa, wb, rel, &dx, dgx);
        if (ad->isAsin) {
          // w = g / sqrt(1 - x^2): dw = dg / sqrt(1 - x^2) + g x dx / (1 - x^2)^(3/2).
          const aswNum xdx = x * dx * ic2;
          for (int c = 0; c < 3; c++)
            dw[c] = (dgx[c] + gx[c] * xdx) * ic;
        } else {
          // w = (x gy - y gx) / r2: dw = (dx gy + x dgy - dy gx - y dgx - 2 w (x dx + y dy)) / r2.
          aswNum dy, dgy[3];
          entryRate(&ey, gy, wa, wb, rel, &dy, dgy);
          const aswNum dr = 2 * (x * dx + y * dy);
          for (int c = 0; c < 3; c++) {
            dw[c] = (dx * gy[c] + x * dgy[c] - dy * gx[c] - y * dgx[c] - dr * w[i][c]) * ir2;
          }
        }
        const aswNum da = d2H[i] * aswv_dot3(w[i], rel);
        for (int c = 0; c < 3; c++)
          dS[q][gi][c] += da * w[i][c] + dH[i] * dw[c];
      }
    }

    // F_j = axis_j . T_j, T_j = S_group(j) + Q_j, with the grip part of (G^T lam)_j = axis_j .
    // Q_j, Q_j = (P - org_j) x lam_P + u x tau (tau = lam_3 t1 + lam_4 t2). Rates: d axis_j =
    // Om x axis_j for the body the axis is fixed in, dQ_j = (V_hand(P) - V(org_j)) x lam_P +
    // (Om_hand x u) x tau.
    static const int group[ASW_NDOF] = {0, 0, 0, 1, 2, 3, 3};
    static const int axisBody[ASW_NDOF] = {-1, -1, -1, ASW_HUMERUS, ASW_ULNA, ASW_RADIUS, ASW_HAND};
    static const int orgBody[ASW_NDOF] = {
        -1,          -1,         -1,        ASW_HUMERUS,
        ASW_HUMERUS, ASW_RADIUS, ASW_RADIUS};  // the shoulder axes pass through O = 0
    aswNum S[4][3], u[3], tau[3], uxt[3], T[ASW_NDOF][3];
    for (int c = 0; c < 3; c++) {
      S[0][c] = dH[0] * w[0][c] + dH[1] * w[1][c] + dH[2] * w[2][c];
      S[2][c] = dH[4] * w[4][c] + dH[5] * w[5][c] + dH[6] * w[6][c];
      S[1][c] = dH[3] * w[3][c] + S[2][c];
      S[3][c] = dH[7] * w[7][c] + dH[8] * w[8][c];
      tau[c] = lam[3] * grip->tangent[c] + lam[4] * grip->t2[c];
    }
    const aswNum lp[3] = {lam[0], lam[1], lam[2]};
    aswv_mulMatVec3(u, bd->R[ASW_HAND], grip->hand_axis);
    aswv_cross3(uxt, u, tau);
    for (int j = 0; j < ASW_NDOF; j++) {
      aswNum d[3], Q[3];
      aswv_sub3(d, k->pP, k->org[j]);
      aswv_cross3(Q, d, lp);
      for (int c = 0; c < 3; c++)
        T[j][c] = S[group[j]][c] + Q[c] + uxt[c];
    }
    for (int q = 0; q < nq; q++) {
      aswNum vP[3], du[3], duxt[3];
      for (int c = 0; c < 3; c++)
        dS[q][1][c] += dS[q][2][c];  // the elbow group holds the forearm's
      aswv_cross3(vP, Om[q][ASW_HAND], k->pP);
      aswv_add3(vP, vP, Mb[q][ASW_HAND]);
      aswv_cross3(du, Om[q][ASW_HAND], u);
      aswv_cross3(duxt, du, tau);
      for (int j = 0; j < ASW_NDOF; j++) {
        aswNum d[3], dQ[3], dax[3];
        aswv_copy3(d, vP);
        if (orgBody[j] >= 0) {
          aswNum vo[3];
          aswv_cross3(vo, Om[q][orgBody[j]], k->org[j]);
          aswv_add3(vo, vo, Mb[q][orgBody[j]]);
          aswv_sub3(d, d, vo);
        }
        aswv_cross3(dQ, d, lp);
        aswNum r = 0;
        for (int c = 0; c < 3; c++)
          r += k->axis[j][c] * (dS[q][group[j]][c] + dQ[c] + duxt[c]);
        if (axisBody[j] >= 0) {
          aswv_cross3(dax, Om[q][axisBody[j]], k->axis[j]);
          r += aswv_dot3(dax, T[j]);
        }
        Kz[q0 + q][j] = r;
      }
    }
  }
}

aswNum asw_ergonomic(const aswModel* m, const aswNum alpha[ASW_NANGLE], aswNum* dH) {
  aswNum H = 0;
  for (int i = 0; i < ASW_NANGLE; i++) {
    // Eq. 1: w (a - aM)^4 / da^4, aM = (max + min)/2, da = (max - min)/2
    const aswNum mid = 0.5 * (m->alpha_max[i] + m->alpha_min[i]);
    const aswNum ih = 2 / (m->alpha_max[i] - m->alpha_min[i]);  // 1 / da: one division
    const aswNum u = (alpha[i] - mid) * ih, u2 = u * u;
    H += m->weight[i] * u2 * u2;
    if (dH) dH[i] = 4 * m->weight[i] * u2 * u * ih;
  }
  return H;
}

//------------------------------------------------------------------------------------------------
// Constraints in body coordinates (17 joint + 5 grip equations).

// Row helpers: add d(point)/dq for point = r_k + R_k s with sign into row (length 24).
static void rowPoint(aswNum* row, int body, const aswNum Rs[3], const aswNum e[3], aswNum sign) {
  // d(e . (r + R s)) = e . dr + dphi . (Rs x e)
  aswNum c[3];
  aswv_cross3(c, Rs, e);
  for (int i = 0; i < 3; i++) {
    row[6 * body + i] += sign * e[i];
    row[6 * body + 3 + i] += sign * c[i];
  }
}

// d(a . b)/d phi with a fixed in body ia, b fixed in body ib (global vectors).
static void rowDot(aswNum* row, int ia, const aswNum a[3], int ib, const aswNum b[3]) {
  aswNum c[3];
  aswv_cross3(c, a, b);
  for (int i = 0; i < 3; i++) {
    row[6 * ia + 3 + i] += c[i];
    row[6 * ib + 3 + i] -= c[i];
  }
}

void asw_constraints(const aswModel* m, const aswBodies* b, const aswGrip* grip,
                     aswNum phi[ASW_NEQ], aswNum* phiq) {
  static const aswNum E[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  aswNum Rs1[3], Rs2[3], p1[3], p2[3], d[3], tmp[3];
  aswNum phiv[ASW_NEQ];
  if (!phi) phi = phiv;
  if (phiq) memset(phiq, 0, sizeof(aswNum) * ASW_NEQ * ASW_NQ);
// Row r of the Jacobian (every use is inside an if (phiq)).
#define ROW(r) (phiq + (r)*ASW_NQ)
  const aswNum *Rh = b->R[ASW_HUMERUS], *Ru = b->R[ASW_ULNA], *Rr = b->R[ASW_RADIUS],
               *Rp = b->R[ASW_HAND];

  // Spherical-type point coincidences: (body1, s1) == (body2, s2); body2 < 0 is the origin.
  struct {
    int b1;
    const aswNum* s1;
    int b2;
    const aswNum* s2;
  } pts[4] = {{ASW_HUMERUS, m->pO_h, -1, NULL},
              {ASW_HUMERUS, m->pB_h, ASW_ULNA, m->pB_u},
              {ASW_HUMERUS, m->pA_h, ASW_RADIUS, m->pA_r},
              {ASW_RADIUS, m->pD_r, ASW_HAND, m->pD_p}};

  const int rowOf[4] = {0, 3, 8, 13};
  for (int j = 0; j < 4; j++) {
    aswv_mulMatVec3(Rs1, b->R[pts[j].b1], pts[j].s1);
    aswv_add3(p1, Rs1, b->pos[pts[j].b1]);
    if (pts[j].b2 >= 0) {
      aswv_mulMatVec3(Rs2, b->R[pts[j].b2], pts[j].s2);
      aswv_add3(p2, Rs2, b->pos[pts[j].b2]);
    } else {
      memset(p2, 0, sizeof(p2));
    }
    for (int c = 0; c < 3; c++) {
      int r = rowOf[j] + c;
      phi[r] = p1[c] - p2[c];
      if (phiq) {
        rowPoint(ROW(r), pts[j].b1, Rs1, E[c], 1);
        if (pts[j].b2 >= 0) rowPoint(ROW(r), pts[j].b2, Rs2, E[c], -1);
      }
    }
  }

  // Revolute B: ulna x and z perpendicular to the humerus y axis (rows 6, 7).
  aswNum yh[3], xu[3], zu[3];
  aswv_col3(yh, Rh, 1);
  aswv_col3(xu, Ru, 0);
  aswv_col3(zu, Ru, 2);
  phi[6] = aswv_dot3(yh, xu);
  phi[7] = aswv_dot3(yh, zu);
  if (phiq) {
    rowDot(ROW(6), ASW_HUMERUS, yh, ASW_ULNA, xu);
    rowDot(ROW(7), ASW_HUMERUS, yh, ASW_ULNA, zu);
  }

  // Guide C: radius point C on the ulna x axis (rows 11, 12): (C - r_u) . y_u = (C - r_u) . z_u = 0
  aswNum yu[3];
  aswv_col3(yu, Ru, 1);
  aswv_mulMatVec3(Rs1, Rr, m->pC_r);
  aswv_add3(p1, Rs1, b->pos[ASW_RADIUS]);
  aswv_sub3(d, p1, b->pos[ASW_ULNA]);
  const aswNum* ev[2] = {yu, zu};
  for (int j = 0; j < 2; j++) {
    int r = 11 + j;
    phi[r] = aswv_dot3(d, ev[j]);
    if (phiq) {
      aswNum* row = ROW(r);
      rowPoint(row, ASW_RADIUS, Rs1, ev[j], 1);
      for (int i = 0; i < 3; i++)
        row[6 * ASW_ULNA + i] -= ev[j][i];
      // d(d . e)/dphi_u = e x d  (e rotates with the ulna)
      aswv_cross3(tmp, ev[j], d);
      for (int i = 0; i < 3; i++)
        row[6 * ASW_ULNA + 3 + i] += tmp[i];
    }
  }

  // Universal D: radius y perpendicular to hand z (row 16).
  aswNum yr[3], zp[3];
  aswv_col3(yr, Rr, 1);
  aswv_col3(zp, Rp, 2);
  phi[16] = aswv_dot3(yr, zp);
  if (phiq) rowDot(ROW(16), ASW_RADIUS, yr, ASW_HAND, zp);

  // Grip: P on the knob point (rows 17-19), grip axis u perpendicular to t1, t2 (rows 20, 21).
  aswv_mulMatVec3(Rs1, Rp, m->pP_p);
  aswv_add3(p1, Rs1, b->pos[ASW_HAND]);
  for (int c = 0; c < 3; c++) {
    phi[17 + c] = p1[c] - grip->point[c];
    if (phiq) rowPoint(ROW(17 + c), ASW_HAND, Rs1, E[c], 1);
  }
  aswNum u[3];
  const aswNum *t1 = grip->tangent, *t2 = grip->t2;
  aswv_mulMatVec3(u, Rp, grip->hand_axis);
  phi[20] = aswv_dot3(u, t1);
  phi[21] = aswv_dot3(u, t2);
  if (phiq) {
    // d(u . t)/dphi_p = u x t
    aswv_cross3(tmp, u, t1);
    for (int i = 0; i < 3; i++)
      ROW(20)[6 * ASW_HAND + 3 + i] = tmp[i];
    aswv_cross3(tmp, u, t2);
    for (int i = 0; i < 3; i++)
      ROW(21)[6 * ASW_HAND + 3 + i] = tmp[i];
  }
#undef ROW
}

//------------------------------------------------------------------------------------------------
// Grip constraints in joint coordinates.

void aswk_grip(const aswKin* k, const aswGrip* grip, aswNum g[ASW_NGRIP], aswNum* G) {
  aswNum u[3];
  const aswNum *t1 = grip->tangent, *t2 = grip->t2;
  aswv_mulMatVec3(u, k->b.R[ASW_HAND], grip->hand_axis);
  for (int c = 0; c < 3; c++)
    g[c] = k->pP[c] - grip->point[c];
  g[3] = aswv_dot3(u, t1);
  g[4] = aswv_dot3(u, t2);
  if (!G) return;
  aswNum ut1[3], ut2[3];
  aswv_cross3(ut1, u, t1);
  aswv_cross3(ut2, u, t2);
  for (int j = 0; j < ASW_NDOF; j++) {
    // Every coordinate moves the hand; dP = axis x (P - org), d(u . t) = axis . (u x t).
    aswNum d[3], v[3];
    aswv_sub3(d, k->pP, k->org[j]);
    aswv_cross3(v, k->axis[j], d);
    for (int c = 0; c < 3; c++)
      G[c * ASW_NDOF + j] = v[c];
    G[3 * ASW_NDOF + j] = aswv_dot3(k->axis[j], ut1);
    G[4 * ASW_NDOF + j] = aswv_dot3(k->axis[j], ut2);
  }
}

aswNum aswk_maxReach(const aswModel* m) {
  // O -> A on the humerus, A -> D on the radius, D -> P on the hand: the triangle inequality
  // bounds |P| by the sum of the three rigid distances.
  aswNum d1[3], d2[3], d3[3];
  aswv_sub3(d1, m->pA_h, m->pO_h);
  aswv_sub3(d2, m->pD_r, m->pA_r);
  aswv_sub3(d3, m->pP_p, m->pD_p);
  return aswv_norm3(d1) + aswv_norm3(d2) + aswv_norm3(d3);
}

void asw_mirrorPoint(aswNum out[3], const aswNum in[3]) {
  out[0] = in[0];
  out[1] = -in[1];
  out[2] = in[2];
}

void asw_mirrorRotation(aswNum out[9], const aswNum in[9]) {
  // S R S with S = diag(1, -1, 1): a proper rotation again.
  static const aswNum s[3] = {1, -1, 1};
  aswNum tmp[9];
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++)
      tmp[3 * i + j] = s[i] * in[3 * i + j] * s[j];
  }
  memcpy(out, tmp, sizeof(tmp));
}
