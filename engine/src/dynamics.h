// dynamics.h: the reduced activation problem of one frame (engine-internal; tests use it to
// check the solvers against independent ones).
#ifndef ASW_DYNAMICS_H
#define ASW_DYNAMICS_H

#include "armsweep.h"
#include "data.h"
#include "kinematics.h"
#include "muscle.h"
#include "nullspace.h"

typedef struct aswLoadProblem_ {
  int n;                             // muscles
  int nrow;                          // equations in use: 2 (knob free) or 3 (steering torque)
  aswNum W[3 * ASW_MAXMUS];          // rows: null-space equilibrium (2), knob torque (1) [N m]
  aswNum b[3];                       // right-hand sides; b[2] includes -torque_required
  aswNum yr;                         // b[2] + torque_required (the torque row without T)
  aswNum arm[ASW_MAXMUS][ASW_NDOF];  // moment arms r_j = -dl/dx_j [m per rad] (0 where a
                                     // coordinate moves both ends or neither)
  aswNum Fact[ASW_MAXMUS], Fpas[ASW_MAXMUS];  // F0 f1 f2 and F0 f3 [N]
  aswNum length[ASW_MAXMUS], vel[ASW_MAXMUS];
  aswNum F[ASW_NBODY][3], M[ASW_NBODY][3];  // m (a - g), I dw + w x I w per body
  aswMusPath paths[ASW_MAXMUS];
  aswKin k;
  aswGrip g;
  aswNum rhs[ASW_NDOF];  // tau_dyn - tau_pas (joint coordinates)
  aswNum bpas[3];        // the passive forces' part of b[0], b[1] and yr (the rows'
                         // projections of -tau_pas), for a scaled-strength capacity
  aswNullSpace ns;       // factorization of the grip Jacobian
} aswLoadProblem;

// Build the problem W a = b (0 <= a <= 1) of a solved frame: 0 when computed, 1 when the
// kinematics came from pc, -1 when the grip Jacobian is singular. pc (nullable): the posture
// solver's kinematics, used when they belong to this frame's pose, wheel angle and cockpit.
int aswd_buildProblem(const aswModel* m, const aswLoadOption* o, const aswCockpit* c,
                      const aswSteering* s, const aswFrame* f, const aswPostureCache* pc,
                      aswLoadProblem* P);

// Joint reactions of a solved frame into f's rforce/rmoment (reactions.c); each returns the
// relative residual of Eq. 12. By least squares on the 22 multipliers in body coordinates from
// the grip target g, kinematics k, body wrenches F, M and the muscle paths (the reference):
aswNum aswd_reactionsLstsq(const aswModel* m, const aswGrip* g, const aswKin* k,
                           aswNum F[ASW_NBODY][3], aswNum M[ASW_NBODY][3], const aswMusPath* paths,
                           aswFrame* f);
// Body by body from the hand, from the frame's problem P and its activations a:
aswNum aswd_reactionsFast(const aswModel* m, const aswLoadProblem* P, const aswNum* a, aswFrame* f);

#endif  // ASW_DYNAMICS_H
