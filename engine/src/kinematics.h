// kinematics.h: joint-coordinate kinematics shared by the posture solver, the dynamics and
// the geometry code (engine-internal).
//
// The seven joint coordinates (docs/model.md, "Coordinates") are velocities about axes:
//   0..2  shoulder: rotation of the humerus about the global X, Y, Z axes through O
//   3     elbow:    rotation of the ulna (and forearm) about the humerus y axis through B
//   4     pronation: rotation of the radius (and hand) about the line A -> C
//   5     wrist alpha_8: rotation of the hand about the radius y axis through D
//   6     wrist alpha_9: rotation of the hand about the hand z axis through D
// Each coordinate i moves bodies first_body[i] .. ASW_HAND. The body twist per unit rate is
// (omega = axis[i], v = axis[i] x (r_body - org[i])).
#ifndef ASW_KINEMATICS_H
#define ASW_KINEMATICS_H

#include "armsweep.h"

typedef struct aswKin_ {
  aswBodies b;
  aswNum axis[ASW_NDOF][3];                         // unit axis of each joint coordinate, global
  aswNum org[ASW_NDOF][3];                          // a point on the axis, global [m]
  aswNum pO[3], pA[3], pB[3], pC[3], pD[3], pP[3];  // joint points, global [m]
} aswKin;

extern const int aswk_firstBody[ASW_NDOF];

// The reference orientation R0 of every segment (x distal = -Z, y medial = +Y, z = +X).
extern const aswNum aswk_R0[9];

// Forward kinematics with the joint axes.
void aswk_forward(const aswModel* m, const aswPose* p, aswKin* k);

// Apply a joint-coordinate step dx (7) to a pose (the shoulder part as a global rotation vector).
void aswk_step(aswPose* p, const aswNum dx[ASW_NDOF]);

// Joint-coordinate difference b - a (shoulder part as the rotation vector of Rb Ra^T).
void aswk_diff(aswNum dx[ASW_NDOF], const aswPose* b, const aswPose* a);

// Angles alpha and their derivatives with respect to the joint coordinates (9 x 7, row-major;
// NULL to skip).
void aswk_angles(const aswModel* m, const aswKin* k, aswNum alpha[ASW_NANGLE], aswNum* dalpha);

// Angles, the ergonomic index H (returned) and its gradient dH/dx (7) in one pass; wout
// (nullable, 9 x 3): the angles' gradients with respect to their distal bodies' rotations.
aswNum aswk_ergonomicGrad(const aswModel* m, const aswKin* k, aswNum alpha[ASW_NANGLE],
                          aswNum grad[ASW_NDOF], aswNum (*wout)[3]);

// Rates K z = d/ds F(x (+) s z) of F = dH/dx + G^T lam (the gradient of the Lagrangian, lam and
// the grip target fixed) along nd joint-coordinate directions z, in closed form: the second
// derivatives that differencing aswk_ergonomicGrad and aswk_grip would approximate.
// alpha0, w0 (nullable, both or neither): the angles and the gradients aswk_ergonomicGrad
// returned at k, which saves computing them again.
void aswk_lagrangianRate(const aswModel* m, const aswKin* k, const aswGrip* grip,
                         const aswNum lam[ASW_NGRIP], const aswNum* alpha0, const aswNum (*w0)[3],
                         const aswNum z[][ASW_NDOF], int nd, aswNum Kz[][ASW_NDOF]);

// Angle derivatives with respect to the global rotation increments of each body:
// dphi[i][body][3] (9 x 4 x 3). Shared by the body- and joint-coordinate versions.
void aswk_angleRotGrad(const aswBodies* b, aswNum alpha[ASW_NANGLE],
                       aswNum dphi[ASW_NANGLE][ASW_NBODY][3]);

// Grip constraints g (5) and their Jacobian G (5 x 7, row-major; NULL to skip).
// Rows 0-2: P - knob point; rows 3, 4: u . tangent and u . t2 with u the hand axis in global
// coordinates (parallel to the knob axis at a solution).
void aswk_grip(const aswKin* k, const aswGrip* grip, aswNum g[ASW_NGRIP], aswNum* G);

// Body twists (omega, v) of every body for unit rate of each joint coordinate:
// J[24][7] with rows (body k: v 3, omega 3) = q-order of asw_constraints.
// (The engine itself uses aswk_bodyRates; this explicit form is the tests' reference.)
void aswk_jacobian(const aswKin* k, aswNum J[ASW_NQ * ASW_NDOF]);

// Moments mu_j = org_j x axis_j of the joint axes about the origin [m]: the velocity of a
// point p moved by coordinate j at unit rate is axis_j x p + mu_j.
void aswk_jointMoments(const aswKin* k, aswNum mu[ASW_NDOF][3]);

// Angular velocity om and CoM velocity v of every body for joint rates z: the body twists J z
// without forming J.
void aswk_bodyRates(const aswKin* k, const aswNum z[ASW_NDOF], aswNum om[ASW_NBODY][3],
                    aswNum v[ASW_NBODY][3]);

// Upper bound on the distance from O to the grip point P over all postures [m].
aswNum aswk_maxReach(const aswModel* m);


#endif  // ASW_KINEMATICS_H
