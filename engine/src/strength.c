// strength.c: anatomical joint angles and maximal isometric joint strength (docs/strength.md).
//
// The anatomical angles u (flexion, pronation, abduction, ... positive in the sense their name
// gives) are the clinician's coordinates of the arm; asw_poseFromAnatomical builds the model's
// pose from them and gives the joint-coordinate direction dx/du of each, so that the moment of
// a set of muscle forces about an anatomical angle is the virtual work tau . dx/du of their
// generalized forces tau_j = sum_i r_ij F_i (r = -dl/dx, asw_muscleGeometry).
//
// The strength of a joint action is the largest such moment with every activation in [0, 1],
// gravity off, at zero velocity (an isometric contraction): a linear programme in the 24
// activations. The joints a fixture holds take any generalized force; the joints listed as
// balanced must be held by the muscles themselves (generalized force 0 there), which makes the
// muscles that cross several joints pay for their side effects (docs/strength.md, S1-S3).
#include <math.h>
#include <string.h>

#include "armsweep.h"
#include "qp.h"

//------------------------------------------------------------------------------------------------
// Joint actions (X-macro of armsweep.h: id, name, anatomical angle, sense).

static const char* const kActionNames[ASW_NACTION] = {
#define ASW_X_NAME(id, name, angle, sense) name,
    ASW_ACTION_LIST(ASW_X_NAME)
#undef ASW_X_NAME
};
static const int kActionAngle[ASW_NACTION] = {
#define ASW_X_ANGLE(id, name, angle, sense) angle,
    ASW_ACTION_LIST(ASW_X_ANGLE)
#undef ASW_X_ANGLE
};
static const int kActionSense[ASW_NACTION] = {
#define ASW_X_SENSE(id, name, angle, sense) sense,
    ASW_ACTION_LIST(ASW_X_SENSE)
#undef ASW_X_SENSE
};

const char* asw_actionName(int action) {
  return action >= 0 && action < ASW_NACTION ? kActionNames[action] : "unknown";
}

int asw_actionIndex(const char* name) {
  for (int a = 0; a < ASW_NACTION; a++) {
    if (name && strcmp(name, kActionNames[a]) == 0) return a;
  }
  return -1;
}

int asw_actionAngle(int action, int* sense) {
  if (action < 0 || action >= ASW_NACTION) return -1;
  if (sense) *sense = kActionSense[action];
  return kActionAngle[action];
}

static const char* const kAnatNames[ASW_NANAT] = {
    "elbow_flexion",    "pronation",          "wrist_flexion",    "ulnar_deviation",
    "shoulder_flexion", "shoulder_abduction", "external_rotation"};

const char* asw_anatomicalName(int angle) {
  return angle >= 0 && angle < ASW_NANAT ? kAnatNames[angle] : "unknown";
}

//------------------------------------------------------------------------------------------------
// Anatomical angles -> pose (docs/model.md §5; docs/strength.md S1).

void asw_poseFromAnatomical(aswPose* p, aswNum (*dxdu)[ASW_NDOF], const aswNum u[ASW_NANAT]) {
  // a1 = flexion, a2 = internal rotation = -external rotation, a3 = -abduction; the model's
  // elbow, pronation and wrist flexion count the other way too (docs/model.md §5).
  const aswNum q[ASW_NDOF] = {u[ASW_ANAT_SHOULDER_FLEXION],    -u[ASW_ANAT_EXTERNAL_ROTATION],
                              -u[ASW_ANAT_SHOULDER_ABDUCTION], -u[ASW_ANAT_ELBOW_FLEXION],
                              -u[ASW_ANAT_PRONATION],          -u[ASW_ANAT_WRIST_FLEXION],
                              u[ASW_ANAT_ULNAR_DEVIATION]};
  aswNum Ry[9], T[9];
  asw_poseFromAngles(p, q, Ry, T);
  if (!dxdu) return;
  // dQ/da Q^T of each factor is the humerus' angular velocity (global) per unit rate: a1 turns
  // about -Y, a3 about Ry(-a1) X, a2 about Ry(-a1) Rx(a3) Z; the anatomical angle carries
  // the sign of its definition (u = -a3 for abduction, u = -a2 for external rotation).
  memset(dxdu, 0, sizeof(aswNum) * ASW_NANAT * ASW_NDOF);
  dxdu[ASW_ANAT_ELBOW_FLEXION][3] = -1;
  dxdu[ASW_ANAT_PRONATION][4] = -1;
  dxdu[ASW_ANAT_WRIST_FLEXION][5] = -1;
  dxdu[ASW_ANAT_ULNAR_DEVIATION][6] = 1;
  dxdu[ASW_ANAT_SHOULDER_FLEXION][1] = -1;
  for (int j = 0; j < 3; j++) {
    dxdu[ASW_ANAT_SHOULDER_ABDUCTION][j] = -Ry[3 * j];    // -(Ry e_x), u = -a3
    dxdu[ASW_ANAT_EXTERNAL_ROTATION][j] = -T[3 * j + 2];  // -(Ry Rx e_z), u = -a2
  }
}

//------------------------------------------------------------------------------------------------
// Strength LP (docs/strength.md S2-S3).

// Reduced costs below this share of the largest cost count as zero (the LP's opt_tol).
static const aswNum kGainTol = 1e-9;

// The joint-coordinate blocks of the balance mask, in coordinate order.
static const int kBlockFirst[4] = {0, 3, 4, 5}, kBlockCount[4] = {3, 1, 1, 2};

// Rows of the balance equations: for each balanced block, an orthonormal basis (in coordinate
// space) of the block's directions orthogonal to the tested direction w. Returns the count.
static int balanceRows(aswNum rows[ASW_NDOF][ASW_NDOF], unsigned balance,
                       const aswNum w[ASW_NDOF]) {
  int nr = 0;
  for (int b = 0; b < 4; b++) {
    if (!(balance & (1u << b))) continue;
    const int j0 = kBlockFirst[b], j1 = kBlockFirst[b] + kBlockCount[b];
    // The tested direction's part in this block, unit (zero when it does not move the block).
    aswNum wb[ASW_NDOF] = {0}, ww = 0;
    for (int j = j0; j < j1; j++)
      wb[j] = w[j], ww += w[j] * w[j];
    for (int j = j0; j < j1 && ww > 0; j++)
      wb[j] /= sqrt(ww);
    for (int c = j0; c < j1; c++) {
      // e_c minus its part along wb and along the rows taken so far (Gram-Schmidt).
      aswNum z[ASW_NDOF] = {0};
      z[c] = 1;
      for (int j = 0; j < ASW_NDOF; j++)
        z[j] -= wb[c] * wb[j];
      for (int r = 0; r < nr; r++) {
        aswNum d = 0;
        for (int j = 0; j < ASW_NDOF; j++)
          d += z[j] * rows[r][j];
        for (int j = 0; j < ASW_NDOF; j++)
          z[j] -= d * rows[r][j];
      }
      aswNum n2 = 0;
      for (int j = 0; j < ASW_NDOF; j++)
        n2 += z[j] * z[j];
      if (n2 < 1e-12) continue;  // the tested direction itself, or dependent on the rows taken
      const aswNum inv = 1 / sqrt(n2);
      for (int j = 0; j < ASW_NDOF; j++)
        rows[nr][j] = z[j] * inv;
      nr++;
    }
  }
  return nr;
}

aswStatus asw_jointStrength(const aswModel* m, const aswNum u[ASW_NANAT], int action,
                            unsigned balance, aswStrength* s) {
  if (!m || !u || !s || action < 0 || action >= ASW_NACTION || (balance & ~15u) != 0) {
    return ASW_ERR_INVALID;
  }
  if (m->nmus <= 0 || m->nmus > ASW_MAXMUS) return ASW_ERR_INVALID;
  for (int k = 0; k < ASW_NANAT; k++) {
    if (!isfinite(u[k])) return ASW_ERR_INVALID;
  }
  memset(s, 0, sizeof(*s));
  const int n = m->nmus;
  aswPose p;
  aswNum dxdu[ASW_NANAT][ASW_NDOF];
  asw_poseFromAnatomical(&p, dxdu, u);
  aswNum w[ASW_NDOF];
  const int sense = kActionSense[action];
  for (int j = 0; j < ASW_NDOF; j++)
    w[j] = sense * dxdu[kActionAngle[action]][j];

  aswNum len[ASW_MAXMUS], arm[ASW_MAXMUS * ASW_NDOF];
  asw_muscleGeometry(m, &p, len, arm);
  aswNum rows[ASW_NDOF][ASW_NDOF];
  const int nr = balanceRows(rows, balance, w);

  // Per muscle: active force at full activation (isometric: f2(0)) and passive force [N]; the
  // moment of the active part about w (the objective) and about each balance row.
  const aswNum f2 = asw_f2(0);
  aswNum cost[ASW_MAXMUS], A[ASW_NDOF * ASW_MAXMUS], b[ASW_NDOF] = {0};
  aswNum passive = 0;
  for (int i = 0; i < n; i++) {
    const aswNum x = len[i] / m->mus[i].l0;
    const aswNum fa = m->mus[i].F0 * asw_f1(x) * f2, fp = m->mus[i].F0 * asw_f3(x);
    const aswNum* r = arm + i * ASW_NDOF;
    aswNum rw = 0;
    for (int j = 0; j < ASW_NDOF; j++)
      rw += r[j] * w[j];
    cost[i] = -fa * rw;  // the LP minimizes
    passive += fp * rw;
    s->moment_full[i] = fa * rw;
    for (int k = 0; k < nr; k++) {
      aswNum rk = 0;
      for (int j = 0; j < ASW_NDOF; j++)
        rk += r[j] * rows[k][j];
      A[k * n + i] = fa * rk;
      b[k] -= fp * rk;
    }
  }
  s->passive = passive;
  s->nbalance = nr;

  // a: the optimum; dcost: the reduced costs d = cost - A^T y (d_i < 0 at a_i = 1: raising
  // muscle i's ceiling raises the optimum by -d_i per unit).
  aswNum a[ASW_MAXMUS], dcost[ASW_MAXMUS];
  if (nr == 0) {
    // No balance equation: each muscle at 1 when it adds to the moment, else 0 (the LP's
    // optimum in closed form; the reduced costs are the costs).
    for (int i = 0; i < n; i++)
      a[i] = cost[i] < 0 ? 1 : 0, dcost[i] = cost[i];
    s->status = ASW_SOLVE_OPTIMAL;
  } else {
    aswNum lo[ASW_MAXMUS], hi[ASW_MAXMUS];
    for (int i = 0; i < n; i++)
      lo[i] = 0, hi[i] = 1;
    aswLpInfo info;
    aswStatus st = aswq_lpSolve(a, NULL, dcost, &info, cost, A, b, lo, hi, nr, n, NULL);
    if (st != ASW_OK) return st;
    s->status = (int)info.status;
    s->iterations = info.iterations;
    if (info.status != ASW_SOLVE_OPTIMAL) {
      // No activations in [0, 1] hold the balanced joints at this posture: no strength.
      for (int i = 0; i < n; i++)
        a[i] = 0;
      s->torque = 0;
      return ASW_OK;
    }
  }
  aswNum tau = passive, cmax = 1;
  for (int i = 0; i < n; i++)
    cmax = fmax(cmax, fabs(cost[i]));
  for (int i = 0; i < n; i++) {
    a[i] = a[i] < 0 ? 0 : (a[i] > 1 ? 1 : a[i]);
    s->act[i] = a[i];
    s->moment[i] = -cost[i] * a[i];
    tau += s->moment[i];
    // Limiting: at the ceiling with a negative reduced cost, i.e. its ceiling binds: more of
    // its force would raise the optimum (docs/strength.md S3). The tolerance is the LP's
    // reduced-cost test, relative to the largest cost.
    s->gain[i] = a[i] >= 1 - 1e-9 && dcost[i] < 0 ? -dcost[i] : 0;
    if (s->gain[i] > kGainTol * cmax) s->limiting |= 1u << i;
  }
  aswNum res = 0;
  for (int k = 0; k < nr; k++) {
    aswNum e = -b[k];
    for (int i = 0; i < n; i++)
      e += A[k * n + i] * a[i];
    if (fabs(e) > res) res = fabs(e);
  }
  s->residual = res;
  s->torque = tau;
  return ASW_OK;
}
