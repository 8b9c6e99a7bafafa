// reactions.c: the joint reactions of a solved frame (docs/model.md §13): by least squares on
// the 22 multipliers of Eq. 12 in body coordinates (the reference), and body by body from the
// hand to the humerus (what the pipeline runs, tens of flops per body).
#include <math.h>
#include <string.h>

#include "dynamics.h"
#include "kinematics.h"
#include "linalg.h"
#include "muscle.h"
#include "spatial.h"

// The six wrenches of the proximal body on the distal one (O, B, A, C, D, knob; the moment
// about the joint point), global and in the proximal segment's frame (the trunk's for O, the
// knob's for the knob: tangent, t2, axis), into f.
static void storeReactions(aswFrame* f, const aswKin* k, const aswGrip* g, const aswNum (*Fv)[3],
                           const aswNum (*Mv)[3]) {
  aswNum knobFrame[9];
  for (int i = 0; i < 3; i++) {
    knobFrame[3 * i] = g->tangent[i];
    knobFrame[3 * i + 1] = g->t2[i];
    knobFrame[3 * i + 2] = g->axis[i];
  }
  const aswNum* prox[ASW_NJOINT] = {
      NULL,     k->b.R[ASW_HUMERUS], k->b.R[ASW_HUMERUS], k->b.R[ASW_ULNA], k->b.R[ASW_RADIUS],
      knobFrame};
  for (int j = 0; j < ASW_NJOINT; j++) {
    aswv_copy3(f->rforce[j], Fv[j]);
    aswv_copy3(f->rmoment[j], Mv[j]);
    if (prox[j]) {
      aswv_mulMatTVec3(f->rforce_local[j], prox[j], Fv[j]);
      aswv_mulMatTVec3(f->rmoment_local[j], prox[j], Mv[j]);
    } else {
      aswv_copy3(f->rforce_local[j], Fv[j]);
      aswv_copy3(f->rmoment_local[j], Mv[j]);
    }
  }
}

// Reactions: lambda of Eq. 12 by least squares, then the wrench of each joint on its distal
// body, moved to the joint point. Returns the relative residual of Eq. 12.
aswNum aswd_reactionsLstsq(const aswModel* m, const aswGrip* g, const aswKin* k,
                           aswNum F[ASW_NBODY][3], aswNum M[ASW_NBODY][3], const aswMusPath* paths,
                           aswFrame* f) {
  aswNum phi[ASW_NEQ], phiq[ASW_NEQ * ASW_NQ], rhs[ASW_NQ];
  asw_constraints(m, &k->b, g, phi, phiq);
  // rhs = W a + F_pas + F_ext - M qdd (Eq. 12), body coordinates: force, moment about CoM.
  aswNum scale = 0;
  for (int b = 0; b < ASW_NBODY; b++) {
    for (int i = 0; i < 3; i++) {
      rhs[6 * b + i] = -F[b][i];
      rhs[6 * b + 3 + i] = -M[b][i];
      scale = aswv_max(fabs(F[b][i]), aswv_max(fabs(M[b][i]), scale));
    }
  }
  for (int i = 0; i < m->nmus; i++) {
    for (int end = 0; end < 2; end++) {
      int b = m->mus[i].body[end];
      if (b < 0) continue;
      // The muscle pulls its insertion towards its origin and the origin towards the insertion.
      aswNum fv[3], d[3], mv[3];
      aswv_scl3(fv, paths[i].e, end ? -f->mforce[i] : f->mforce[i]);
      aswv_sub3(d, paths[i].p[end], k->b.pos[b]);
      aswv_cross3(mv, d, fv);
      for (int c = 0; c < 3; c++) {
        rhs[6 * b + c] += fv[c];
        rhs[6 * b + 3 + c] += mv[c];
      }
    }
    scale = aswv_max(fabs(f->mforce[i]), scale);
  }
  aswNum PT[ASW_NQ * ASW_NEQ], Q[ASW_NQ * ASW_NQ], R[ASW_NEQ * ASW_NEQ], t[ASW_NQ], lam[ASW_NEQ];
  for (int r = 0; r < ASW_NEQ; r++) {
    for (int j = 0; j < ASW_NQ; j++)
      PT[j * ASW_NEQ + r] = phiq[r * ASW_NQ + j];
  }
  aswNum res = aswl_lstsq(lam, PT, rhs, ASW_NQ, ASW_NEQ, Q, R, t);

  // Joint rows, distal body, joint point, proximal frame.
  static const int row0[ASW_NJOINT] = {0, 3, 8, 11, 13, 17};
  static const int row1[ASW_NJOINT] = {3, 8, 11, 13, 17, 22};
  static const int distal[ASW_NJOINT] = {ASW_HUMERUS, ASW_ULNA, ASW_RADIUS,
                                         ASW_RADIUS,  ASW_HAND, ASW_HAND};
  const aswNum* pts[ASW_NJOINT] = {k->pO, k->pB, k->pA, k->pC, k->pD, k->pP};
  aswNum Fv[ASW_NJOINT][3], Mv[ASW_NJOINT][3];
  for (int j = 0; j < ASW_NJOINT; j++) {
    int b = distal[j];
    aswNum fv[3] = {0, 0, 0}, mc[3] = {0, 0, 0};
    for (int r = row0[j]; r < row1[j]; r++) {
      for (int c = 0; c < 3; c++) {
        fv[c] -= phiq[r * ASW_NQ + 6 * b + c] * lam[r];
        mc[c] -= phiq[r * ASW_NQ + 6 * b + 3 + c] * lam[r];
      }
    }
    // moment about the joint point: m_J = m_c - (p_J - r_b) x f
    aswNum d[3], dxf[3];
    aswv_sub3(d, pts[j], k->b.pos[b]);
    aswv_cross3(dxf, d, fv);
    aswv_sub3(mc, mc, dxf);
    aswv_copy3(Fv[j], fv);
    aswv_copy3(Mv[j], mc);
  }
  storeReactions(f, k, g, (const aswNum(*)[3])Fv, (const aswNum(*)[3])Mv);
  return res / aswv_max(scale, 1e-300);
}

// Reactions body by body, from the hand to the humerus (docs/model.md §13). The knob
// reaction comes from the basic rows of G^T mu = tau_dyn - tau_mus; then each body's
// Newton-Euler equations give the unknown reaction components of its proximal joint(s), and
// the components a joint cannot transmit must vanish: their norm, relative to the load scale,
// is the Eq. 12 residual (the 7 joint-coordinate equations, of which the grip multipliers
// satisfy 5 and the activations the remaining 2). Tens of flops per body instead of the
// 24 x 22 least squares of reactions(), which the tests keep as the reference.
aswNum aswd_reactionsFast(const aswModel* m, const aswLoadProblem* P, const aswNum* a,
                          aswFrame* f) {
  const aswKin* k = &P->k;
  const int n = m->nmus;
  // Knob: mu from G_B^T mu = (tau_dyn - tau_mus)_B.
  // All seven coordinates per muscle (the arms are 0 outside [j0, j0 + nj)): a fixed-length
  // loop keeps the seven sums in registers.
  aswNum res[ASW_NDOF], mu[ASW_NGRIP];
  for (int j = 0; j < ASW_NDOF; j++)
    res[j] = -P->rhs[j];
  for (int i = 0; i < n; i++) {
    const aswNum fa = P->Fact[i] * a[i];
    for (int j = 0; j < ASW_NDOF; j++)
      res[j] += P->arm[i][j] * fa;
  }
  aswn_multipliers(&P->ns, res, mu);
  aswNum fk[3] = {mu[0], mu[1], mu[2]}, mk[3], u[3], ut[3], ut2[3];
  aswv_mulMatVec3(u, k->b.R[ASW_HAND], P->g.hand_axis);
  aswv_cross3(ut, u, P->g.tangent);
  aswv_cross3(ut2, u, P->g.t2);
  for (int c = 0; c < 3; c++)
    mk[c] = mu[3] * ut[c] + mu[4] * ut2[c];

  // Muscle forces and their moments about a point, per body.
  aswNum fm[ASW_NBODY][3] = {{0}}, pm[ASW_NBODY][3] = {{0}};  // sum f, sum p x f (about O)
  aswNum scale = 0;
  for (int i = 0; i < n; i++) {
    for (int end = 0; end < 2; end++) {
      int b = m->mus[i].body[end];
      if (b < 0) continue;
      aswNum fv[3], px[3];
      aswv_scl3(fv, P->paths[i].e, end ? -f->mforce[i] : f->mforce[i]);
      aswv_cross3(px, P->paths[i].p[end], fv);
      aswv_add3(fm[b], fm[b], fv);
      aswv_add3(pm[b], pm[b], px);
    }
    scale = aswv_max(fabs(f->mforce[i]), scale);
  }
  // Required wrench of body b about O: (F, M + r x F).
  aswNum RF[ASW_NBODY][3], RM[ASW_NBODY][3];
  for (int b = 0; b < ASW_NBODY; b++) {
    aswNum rx[3];
    aswv_copy3(RF[b], P->F[b]);
    aswv_cross3(rx, k->b.pos[b], P->F[b]);
    aswv_add3(RM[b], P->M[b], rx);
    scale = aswv_max(aswv_norm3(P->F[b]), aswv_max(aswv_norm3(P->M[b]), scale));
  }
  // Moments below are about O: a force f at p has moment p x f; a moment about a joint point
  // J is converted with M_O = M_J + J x f.
  aswNum tmp[3], resid2 = 0;
  // Hand: F_D + f_knob + f_mus = F; M_D(about O) + P x f_knob + m_knob + pm = RM.
  aswNum FD[3], MDo[3];
  for (int c = 0; c < 3; c++)
    FD[c] = RF[ASW_HAND][c] - fk[c] - fm[ASW_HAND][c];
  aswv_cross3(tmp, k->pP, fk);
  for (int c = 0; c < 3; c++)
    MDo[c] = RM[ASW_HAND][c] - tmp[c] - mk[c] - pm[ASW_HAND][c];
  // about D: M_D = MDo - D x F_D; only the component along y_r x z_p can be transmitted.
  aswNum MD[3], w[3], yr[3], zp[3];
  aswv_cross3(tmp, k->pD, FD);
  aswv_sub3(MD, MDo, tmp);
  aswv_col3(yr, k->b.R[ASW_RADIUS], 1);
  aswv_col3(zp, k->b.R[ASW_HAND], 2);
  aswv_cross3(w, yr, zp);
  aswv_normalize3(w);
  aswNum md = aswv_dot3(MD, w);
  for (int c = 0; c < 3; c++) {
    aswNum r = MD[c] - md * w[c];
    resid2 += r * r;
    MD[c] = md * w[c];
  }
  // Radius: F_A + F_C - F_D + f_mus = F; moments about A fix F_C = c1 y_u + c2 z_u.
  aswNum yu[3], zu[3], ca[3], da[3], RA[3];
  aswv_col3(yu, k->b.R[ASW_ULNA], 1);
  aswv_col3(zu, k->b.R[ASW_ULNA], 2);
  aswv_sub3(ca, k->pC, k->pA);
  aswv_sub3(da, k->pD, k->pA);
  // RA = required moment about A minus the known ones: RM - A x RF - [(D-A) x (-F_D) - M_D
  //      + muscle moments about A]
  aswNum mA[3];
  aswv_cross3(tmp, k->pA, fm[ASW_RADIUS]);
  aswv_sub3(mA, pm[ASW_RADIUS], tmp);
  aswv_cross3(tmp, k->pA, RF[ASW_RADIUS]);
  for (int c = 0; c < 3; c++)
    RA[c] = RM[ASW_RADIUS][c] - tmp[c] - mA[c] + MD[c];
  aswv_cross3(tmp, da, FD);
  aswv_add3(RA, RA, tmp);
  aswNum e1[3], e2[3];
  aswv_cross3(e1, ca, yu);
  aswv_cross3(e2, ca, zu);
  aswNum a11 = aswv_dot3(e1, e1), a12 = aswv_dot3(e1, e2), a22 = aswv_dot3(e2, e2);
  aswNum b1 = aswv_dot3(e1, RA), b2 = aswv_dot3(e2, RA), det = a11 * a22 - a12 * a12;
  aswNum c1 = (a22 * b1 - a12 * b2) / det, c2 = (a11 * b2 - a12 * b1) / det;
  aswNum FC[3], FA[3];
  for (int c = 0; c < 3; c++) {
    FC[c] = c1 * yu[c] + c2 * zu[c];
    aswNum r = c1 * e1[c] + c2 * e2[c] - RA[c];
    resid2 += r * r;
    FA[c] = RF[ASW_RADIUS][c] - FC[c] + FD[c] - fm[ASW_RADIUS][c];
  }
  // Ulna: F_B - F_C + f_mus = F; M_B about B, only perpendicular to the humerus y axis.
  aswNum FB[3], MB[3], yh[3];
  for (int c = 0; c < 3; c++)
    FB[c] = RF[ASW_ULNA][c] + FC[c] - fm[ASW_ULNA][c];
  // about O: M_B,O + C x (-F_C) + pm = RM  ->  M_B,O = RM + C x F_C - pm; about B: - B x F_B
  aswv_cross3(tmp, k->pC, FC);
  for (int c = 0; c < 3; c++)
    MB[c] = RM[ASW_ULNA][c] + tmp[c] - pm[ASW_ULNA][c];
  aswv_cross3(tmp, k->pB, FB);
  aswv_sub3(MB, MB, tmp);
  aswv_col3(yh, k->b.R[ASW_HUMERUS], 1);
  aswNum my = aswv_dot3(MB, yh);
  resid2 += my * my;
  for (int c = 0; c < 3; c++)
    MB[c] -= my * yh[c];
  // Humerus: F_O - F_B - F_A + f_mus = F; moments about O must balance (3 residuals).
  aswNum FO[3], MOr[3];
  for (int c = 0; c < 3; c++)
    FO[c] = RF[ASW_HUMERUS][c] + FB[c] + FA[c] - fm[ASW_HUMERUS][c];
  // sum about O: B x (-F_B) - M_B + A x (-F_A) + pm = RM
  aswNum bx[3], ax[3];
  aswv_cross3(bx, k->pB, FB);
  aswv_cross3(ax, k->pA, FA);
  for (int c = 0; c < 3; c++) {
    MOr[c] = -bx[c] - MB[c] - ax[c] + pm[ASW_HUMERUS][c] - RM[ASW_HUMERUS][c];
    resid2 += MOr[c] * MOr[c];
  }

  // Store: wrench of the proximal body on the distal one, moment about the joint point.
  aswNum Fv[ASW_NJOINT][3], Mv[ASW_NJOINT][3];
  const aswNum* fsrc[ASW_NJOINT] = {FO, FB, FA, FC, FD, fk};
  const aswNum* msrc[ASW_NJOINT] = {NULL, MB, NULL, NULL, MD, mk};
  for (int j = 0; j < ASW_NJOINT; j++) {
    aswv_copy3(Fv[j], fsrc[j]);
    for (int c = 0; c < 3; c++)
      Mv[j][c] = msrc[j] ? msrc[j][c] : 0;
  }
  storeReactions(f, k, &P->g, (const aswNum(*)[3])Fv, (const aswNum(*)[3])Mv);
  return sqrt(resid2) / aswv_max(scale, 1e-300);
}
