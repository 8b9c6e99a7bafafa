// clearance.h: clearance between the arm's segments, as capsules, and the cockpit surfaces.
//
// The arm is four capsules (docs/geometry.md, "Arm clearance"), indexed like the bodies
// (ASW_HUMERUS, ASW_ULNA, ASW_RADIUS, ASW_HAND):
//   humerus  O -> elbow midpoint (A + B) / 2
//   ulna     B -> C
//   radius   A -> D              (the two forearm capsules together make the forearm)
//   hand     D -> P, continued beyond P by hand_extension along D -> P
// with radii from segment girths of a reference subject of stature ASWG_ARM_REF_STATURE, scaled
// by the model's stature ratio (aswg_armShapeDefault).
//
// The cockpit is a set of parts, each a mesh with a role: FIXED parts (dashboard, door trim,
// console) are checked against every capsule; GRIPPED parts (the steering-wheel rim, which the
// hand holds through the knob) are never checked against the hand, and against the forearm
// capsules only outside the wrist zone, the ball of the hand's capsule radius around the wrist
// centre D (holding a knob on the rim puts the wrist next to the rim); the humerus is checked
// against every part. The clearance handle merges the parts into one mesh per rule at creation,
// so it is immutable afterwards and may be queried from any number of threads at once.
//
// Frames: the meshes are in the COCKPIT frame (docs/cockpit.md); body poses are in the ARM frame
// of the model; for a left arm the capsule end points are mirrored (asw_mirrorPoint) before the
// query. SI units.
#ifndef ASWG_CLEARANCE_H
#define ASWG_CLEARANCE_H

#include <stddef.h>

#include "armsweep.h"
#include "aswg.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { ASWG_NSEGMENT = ASW_NBODY };  // one capsule per body; index = body index

// Stature of the subject the default capsule dimensions describe [m] (the paper model's
// reference subject, engine/models/paper.yaml).
#define ASWG_ARM_REF_STATURE 1.741

// Default capsule dimensions of the reference subject [m] (docs/geometry.md gives the sources).
#define ASWG_ARM_RADIUS_HUMERUS 0.0530  // upper-arm girth 333.2 mm / 2 pi
#define ASWG_ARM_RADIUS_FOREARM 0.0254  // ulna and radius: (mean forearm girth - 2 |AB|) / 2 pi
#define ASWG_ARM_RADIUS_HAND    0.0425  // half the hand breadth (85 mm)
#define ASWG_ARM_HAND_EXTENSION 0.015   // capsule tip 0.66 hand lengths from the wrist

// Default steering-wheel rim tube radius [m] and tessellation (aswg_rimMesh).
#define ASWG_RIM_TUBE 0.015

enum { ASWG_RIM_NU = 96, ASWG_RIM_NV = 12 };

typedef struct aswgArmShape_ {
  double radius[ASWG_NSEGMENT];  // capsule radius per segment (body index) [m], >= 0
  double hand_extension;         // the hand capsule's axis continues beyond P by this [m], >= 0
} aswgArmShape;

// The default capsules for model m: the reference dimensions above times m->stature /
// ASWG_ARM_REF_STATURE.
ASWG_API void aswg_armShapeDefault(aswgArmShape* s, const aswModel* m);

// Capsule axes of the four segments at body poses b (arm frame, as aswFrame.bodies): end points
// a[k] -> e[k] [m] in the cockpit frame (mirrored in Y when side is ASW_LEFT).
ASWG_API void aswg_armCapsules(double a[ASWG_NSEGMENT][3], double e[ASWG_NSEGMENT][3],
                               const aswModel* m, const aswgArmShape* s, const aswBodies* b,
                               aswSide side);

typedef enum aswgPartRole_ {
  ASWG_PART_FIXED = 0,   // checked against every segment
  ASWG_PART_GRIPPED = 1  // held by the hand (the rim): not checked against the hand nor the
                         // wrist zone of the forearm
} aswgPartRole;

// One cockpit part. The mesh is borrowed during aswg_clearanceCreate only (it is copied).
typedef struct aswgPart_ {
  const aswgMesh* mesh;  // cockpit frame [m]
  const char* name;      // for messages (nullable), e.g. the file name or "rim"
  int role;              // aswgPartRole
} aswgPart;

typedef struct aswgClearance_ aswgClearance;

// Build a clearance handle from nparts >= 1 parts. Fails with ASW_ERR_INVALID on NULL arguments,
// a part without a mesh or an unknown role (the message names the part); ASW_ERR_NOMEM /
// ASW_ERR_INTERNAL otherwise. *out is NULL on failure. Free with aswg_clearanceFree.
ASWG_API aswStatus aswg_clearanceCreate(aswgClearance** out, const aswgPart* parts, size_t nparts,
                                        aswError* err);

// Free a clearance handle (NULL is a no-op).
ASWG_API void aswg_clearanceFree(aswgClearance* c);

// Triangles checked against segment k (0..3): every part for humerus, ulna and radius (the
// GRIPPED ones outside the wrist zone), the FIXED parts for the hand.
ASWG_API size_t aswg_clearanceTriangleCount(const aswgClearance* c, int segment);

// Clearance of every segment at body poses b: dist[k] = the smallest aswg_meshCapsuleDistance
// of capsule k against the parts that apply to it [m] (> 0 clear, < 0 interference; +INFINITY
// when no part applies, e.g. the hand with only GRIPPED parts). *interference (nullable) = 1
// when some dist[k] < 0, else 0. Thread-safe on a shared handle. ASW_ERR_INVALID on NULL
// arguments or non-finite poses (dist is then NaN).
ASWG_API aswStatus aswg_clearanceEval(double dist[ASWG_NSEGMENT], int* interference,
                                      const aswgClearance* c, const aswModel* m,
                                      const aswgArmShape* s, const aswBodies* b, aswSide side);

// The steering-wheel rim of cockpit c as a torus in the cockpit frame: centre c->center, axis
// the wheel axis (-cos tilt, 0, sin tilt), major radius c->radius, tube radius `tube` [m],
// ASWG_RIM_NU x ASWG_RIM_NV vertices. Errors as aswg_meshTorus (e.g. tube >= radius).
ASWG_API aswStatus aswg_rimMesh(aswgMesh** out, const aswCockpit* c, double tube, aswError* err);

//------------------------------------------------------------------------------------------------
// The rim as an exact torus (no mesh)
//
// The rim of a case's wheel is a torus known in closed form, so its clearance needs neither a
// tessellation (whose facets depart from the torus by up to 0.6 mm at 96 x 12) nor a search
// structure built per case: the distance from a segment to the tube's core circle is a 1-D
// minimization (aswg_torusCapsuleClearance). A study runs this on every frame of every case.

typedef struct aswgTorus_ {
  double center[3];  // [m], cockpit frame
  double axis[3];    // unit axis
  double R;          // major radius, centre to the tube's core circle [m]
  double r;          // tube radius [m], 0 < r < R
} aswgTorus;

// The rim of cockpit c as a torus: the same centre, axis and radii as aswg_rimMesh.
// ASW_ERR_INVALID (message in err, nullable) on NULL arguments, non-finite values, or a tube
// outside 0 < tube < c->radius.
ASWG_API aswStatus aswg_rimTorus(aswgTorus* t, const aswCockpit* c, double tube, aswError* err);

// Signed clearance of the capsule a-b [m] of radius [m] to the solid torus t: the distance from
// the segment to the core circle, minus r, minus radius. > 0 clear; < 0 the capsule overlaps
// the rim by that much (for a ball, exactly its penetration depth). Accurate to rounding
// (about 1e-15 m relative to the sizes); NaN for non-finite input.
ASWG_API double aswg_torusCapsuleClearance(const aswgTorus* t, const double a[3], const double b[3],
                                           double radius);

// The rim's clearance of every segment at body poses b, with the rule of a GRIPPED part: the
// humerus whole, the forearm capsules outside the wrist zone, the hand not checked (+INFINITY).
// Same outputs and errors as aswg_clearanceEval; a pure function (thread-safe).
ASWG_API aswStatus aswg_rimClearanceEval(double dist[ASWG_NSEGMENT], int* interference,
                                         const aswgTorus* t, const aswModel* m,
                                         const aswgArmShape* s, const aswBodies* b, aswSide side);

#ifdef __cplusplus
}
#endif
#endif  // ASWG_CLEARANCE_H
