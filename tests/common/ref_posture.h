// ref_posture.h: an independent reference solver for the ergonomic posture (Eq. 4), built on
// NLopt's SLSQP, for the posture tests and the posture benchmark.
//
// Two formulations of the same problem, min H(alpha(q)) subject to Phi(q) = 0:
//  - ref_solveBodies: the paper's 24 body coordinates with all 22 constraints. Per body k the
//    variables are the CoM position and a rotation vector phi_k with R_k = exp([phi_k]x) R_k^0,
//    R_k^0 the start orientation. The engine's derivatives are for a left increment at the
//    current point (R <- exp([e]x) R); the chain rule d/dphi = d/de J_l(phi) with the SO(3)
//    left Jacobian makes the gradients handed to SLSQP exact.
//  - ref_solveJoints: the 7 joint coordinates of engine/src/kinematics.h with the 5 grip
//    equations, in a fixed chart at the start pose (pose = aswk_step(start, x)), with the same
//    exact chain rule on the shoulder rotation vector.
// Each solve runs SLSQP to its tolerances, then restarts it in a chart at the point it reached
// (a fresh quasi-Newton matrix) until H stops decreasing or `maxpass` passes have run.
//
// This file and ref_posture.c do not use Criterion, so the benchmark can compile them in.
#ifndef ASW_TEST_REF_POSTURE_H
#define ASW_TEST_REF_POSTURE_H

#include "armsweep.h"

typedef struct refOptions_ {
  double xtol_rel;  // NLopt xtol_rel
  double ftol_rel;  // NLopt ftol_rel
  double ctol;      // tolerance of every equality constraint [m or -]
  int maxeval;      // objective evaluations per pass
  int maxpass;      // SLSQP passes (each restarted at the previous pass's point)
} refOptions;

typedef struct refInfo_ {
  int result;       // nlopt_result of the last pass
  int evals;        // objective evaluations over all passes
  int passes;       // passes run
  double H;         // ergonomic index at the solution
  double residual;  // |Phi| (22 equations) or |g| (5 grip equations) at the solution
} refInfo;

// Tight tolerances: xtol_rel 1e-14, ftol_rel 1e-15, constraint tolerance 1e-13,
// maxeval 20000, maxpass 3.
void ref_defaultOptions(refOptions* o);

// Posture in body coordinates from `start` (any bodies; need not satisfy Phi = 0).
// Returns the nlopt_result of the last pass (> 0 success, NLOPT_ROUNDOFF_LIMITED possible at a
// converged point; check info->residual). opt may be NULL for ref_defaultOptions; out may be
// start.
int ref_solveBodies(const aswModel* m, const aswGrip* g, const aswBodies* start,
                    const refOptions* opt, aswBodies* out, refInfo* info);

// Posture in joint coordinates from `start`. Same return convention.
int ref_solveJoints(const aswModel* m, const aswGrip* g, const aswPose* start,
                    const refOptions* opt, aswPose* out, refInfo* info);

// Small SO(3) helpers (written here, independent of the engine's spatial.h).
void ref_mulMat3(double r[9], const double a[9], const double b[9]);
void ref_mulMatVec3(double r[3], const double a[9], const double v[3]);
void ref_expRot(double R[9], const double w[3]);
void ref_logRot(double w[3], const double R[9]);  // angle in [0, pi]
// Left Jacobian: exp([w + dw]x) = exp([J_l(w) dw]x) exp([w]x) + O(dw^2).
void ref_leftJacobian(double J[9], const double w[3]);

#endif
