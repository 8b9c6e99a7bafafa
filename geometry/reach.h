// reach.h: the reach envelope of a subject's grip point, and the share of a knob path inside it.
//
// The envelope is the set of grip points P the arm can place within its joint limits, whatever
// the hand's orientation: the joint space is sampled deterministically (a Halton sequence over
// the 7 sampled joint coordinates below), P is computed for every sample, and the envelope of
// those points is built by the CGAL shim (aswg.h): an alpha shape by default, the convex hull
// on request. docs/geometry.md ("Reach envelope") gives the choices and their reasons.
//
// The sampled coordinates, in this order (docs/model.md §4-5):
//   0 alpha1  shoulder flexion       } the humerus orientation R_h = Q R0,
//   1 alpha2  shoulder int. rotation } Q = R_y(-alpha1) R_x(alpha3) R_z(alpha2)
//   2 alpha3  shoulder adduction     }
//   3 alpha4  elbow (aswPose.elbow), negative = flexion
//   4 pronation (aswPose.pronation), over the range of alpha7
//   5 alpha8  wrist (aswPose.wrist[0])
//   6 alpha9  wrist (aswPose.wrist[1])
// alpha5 and alpha6 are not sampled and their limits are not applied: they are functions of
// alpha4 and the pronation through the guide joint (at full pronation alpha6 reaches 15.8 deg,
// just beyond Table 1's 15 deg, so applying it would cut the pronation range short).
//
// Everything is in the ARM frame of the model (docs/model.md §1; for a left arm the cockpit frame
// mirrored in Y), SI units. Pure functions of their inputs: no state, thread-safe.
#ifndef ASWG_REACH_H
#define ASWG_REACH_H

#include <stddef.h>

#include "armsweep.h"
#include "aswg.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
  ASWG_REACH_NCOORD = 7,              // sampled joint coordinates
  ASWG_REACH_MIN_SAMPLES = 4,         // fewest samples accepted
  ASWG_REACH_MAX_SAMPLES = 4000000,   // most samples accepted (96 MB of points)
  ASWG_REACH_DEFAULT_SAMPLES = 50000  // docs/geometry.md, "Sampling and convergence"
};

// Default envelope kind and alpha (docs/geometry.md, "Reach envelope"):
// an alpha shape with alpha = (0.1 m)^2, a Delaunay tetrahedron belongs to the envelope when its
// circumscribed sphere has a radius <= 0.1 m.
#define ASWG_REACH_DEFAULT_KIND  ASWG_ALPHA
#define ASWG_REACH_DEFAULT_ALPHA 0.01  // [m^2]

// Limits of the sampled coordinate k (0..6, order above) for model m [rad]: the model's limits of
// alpha1, alpha2, alpha3, alpha4, alpha7, alpha8, alpha9.
ASWG_API void aswg_reachLimits(double* lo, double* hi, const aswModel* m, int k);

// Joint coordinates q (7, order above) [rad] of sample i (0-based) for model m: point i + 1 of
// the Halton sequence (bases 2, 7, 3, 5, 17, 11, 13 in the order above), each u in [0, 1) mapped
// onto the limits: lo + (hi - lo) (1 - cos(pi u)) / 2 for the shoulder angles and the elbow
// (more samples near their limits, where the envelope's boundary is), lo + (hi - lo) u for the
// pronation and the wrist.
ASWG_API void aswg_reachCoords(double q[ASWG_REACH_NCOORD], const aswModel* m, size_t i);

// The pose of the coordinates q (the humerus from the Cardan angles, docs/model.md §5).
ASWG_API void aswg_reachPose(aswPose* p, const double q[ASWG_REACH_NCOORD]);

// Grip points P of samples 0..n-1 into pts (n x 3) [m], arm frame. ASW_ERR_INVALID on NULL
// arguments or n = 0.
ASWG_API aswStatus aswg_reachSample(double* pts, const aswModel* m, size_t n);

// Build the reach envelope of model m from n samples (ASWG_REACH_MIN_SAMPLES ..
// ASWG_REACH_MAX_SAMPLES). kind: ASWG_HULL or ASWG_ALPHA; alpha [m^2] as for aswg_envelopeBuild
// (ASWG_ALPHA only; <= 0 selects CGAL's optimal alpha). The caller frees *out with
// aswg_envelopeFree. Errors (err nullable; *out is NULL on failure):
//   ASW_ERR_INVALID  NULL arguments, unknown kind, n out of range, limits with min > max or
//                    not finite (the message names the angle)
//   ASW_ERR_RANGE    the limits leave no volume: fewer than 4 distinct grip points (every range
//                    zero) or all of them on one plane or line (the message says which)
//   ASW_ERR_NUMERIC  alpha so small that no tetrahedron qualifies
//   ASW_ERR_NOMEM, ASW_ERR_INTERNAL
ASWG_API aswStatus aswg_reachEnvelope(aswgEnvelope** out, const aswModel* m, size_t n, int kind,
                                      double alpha, aswError* err);

// The same in the cockpit frame of a steering arm on `side`: for ASW_LEFT the grip points are
// mirrored in Y before the envelope is built (docs/cockpit.md). ASW_RIGHT gives the arm-frame
// envelope of aswg_reachEnvelope, the one aswg_knobPathShare expects for either side.
ASWG_API aswStatus aswg_reachEnvelopeSide(aswgEnvelope** out, const aswModel* m, size_t n, int kind,
                                          double alpha, aswSide side, aswError* err);

// Number of frames of profile p at `rate` frames per second, as `armsweep case` runs them:
// floor(duration * rate) + 1, frame i at t = t_start + i / rate. 0 for a bad rate or duration.
ASWG_API int aswg_profileFrameCount(const aswProfile* p, double rate);

// A sampled envelope lies inside the true reach set: reachable grip points outside it by up to
// about 4.5 % (hull) and 8 % (alpha shape) of the arm's length were measured with the default
// sample count (docs/geometry.md, "Sampling and convergence"). The knob path test therefore
// accepts points within a margin of the envelope; by default ASWG_REACH_DEFAULT_MARGIN times
// the arm's length |OA| + |AD| + |DP| of the model (aswg_reachDefaultMargin).
#define ASWG_REACH_DEFAULT_MARGIN 0.10
ASWG_API double aswg_reachDefaultMargin(const aswModel* m);

// The share of the knob path inside envelope e: the knob grip points (asw_knobPose, arm frame)
// at the frames of profile p at `rate` frames per second, each inside when aswg_envelopeInside
// says so or it lies within `margin` [m] >= 0 of the envelope (aswg_envelopeDistance).
//  share            nullable; receives the fraction of frames inside, 0..1
//  first_out_frame  nullable; receives the first frame outside, or -1 if none is
// ASW_ERR_INVALID on NULL e, c or p, a profile without frames, or a margin < 0 or not finite.
ASWG_API aswStatus aswg_knobPathShare(double* share, int* first_out_frame, const aswgEnvelope* e,
                                      const aswCockpit* c, const aswProfile* p, double rate,
                                      double margin);

#ifdef __cplusplus
}
#endif
#endif  // ASWG_REACH_H
