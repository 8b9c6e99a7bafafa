// muscle.h: muscle paths for the dynamics (engine-internal). Curves and the public geometry
// function are in armsweep.h.
#ifndef ASW_MUSCLE_H
#define ASW_MUSCLE_H

#include "armsweep.h"
#include "kinematics.h"

typedef struct aswMusPath_ {
  aswNum p[2][3];  // origin and insertion, global [m]
  aswNum e[3];     // unit vector origin -> insertion
  aswNum l;        // length [m]
} aswMusPath;

// Path of muscle i at body poses b.
void aswm_path(const aswModel* m, const aswBodies* b, int i, aswMusPath* mp);

// Moments mu_j = org_j x axis_j of the joint axes about the origin [m], once per posture: the
// velocity of a point p moved by coordinate j at unit rate is axis_j x p + mu_j.
void aswm_jointMoments(const aswKin* k, aswNum mu[ASW_NDOF][3]);

// The joint coordinates that move exactly one end of muscle i: [*j0, *j0 + count), count
// returned (the moment arms of all the others are 0).
int aswm_armRange(const aswModel* m, int i, int* j0);

// Moment arms r_j = -dl/dx_j of muscle i (7 joint coordinates) [m per rad]; mu from
// aswm_jointMoments of the same kinematics.
void aswm_arms(const aswModel* m, const aswKin* k, const aswNum mu[ASW_NDOF][3], int i,
               const aswMusPath* mp, aswNum arm[ASW_NDOF]);

#endif  // ASW_MUSCLE_H
