// model.c: the checks every model passes (asw_checkModel) and subject scaling
// (asw_scaleModel). The reader of model files is engine/io/model_io.c.
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "armsweep.h"
#include "armsweep_units.h"
#include "model_limits.h"

//------------------------------------------------------------------------------------------------
// asw_checkModel

// A failed check: the message starts "error: " like the reader's (fmt is a literal).
#define checkFail(err, code, ...) asw_setError(err, code, "error: " __VA_ARGS__)

static bool finite3(const aswNum v[3]) {
  return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

static bool terminated(const char* s, size_t cap) {
  return memchr(s, '\0', cap) != NULL;
}

static aswStatus checkBodies(const aswModel* m, aswError* err) {
  for (int b = 0; b < ASW_NBODY; b++) {
    const char* bn = asw_bodyName(b);
    if (!isfinite(m->mass[b]) || !(m->mass[b] > 0)) {
      return checkFail(err, ASW_ERR_RANGE, "%s: mass = %g kg (must be finite and > 0)", bn,
                       m->mass[b]);
    }
    for (int k = 0; k < 3; k++) {
      if (!isfinite(m->inertia[b][k]) || !(m->inertia[b][k] > 0)) {
        return checkFail(err, ASW_ERR_RANGE, "%s: inertia[%d] = %g kg*m^2 (must be finite and > 0)",
                         bn, k, m->inertia[b][k]);
      }
    }
    if (!aswm_triangleOk(m->inertia[b])) {
      return checkFail(err, ASW_ERR_RANGE,
                       "%s: inertia = [%g, %g, %g] kg*m^2 (each principal moment must be at "
                       "most the sum of the other two)",
                       bn, m->inertia[b][0], m->inertia[b][1], m->inertia[b][2]);
    }
  }

  const struct {
    const char* name;
    const aswNum* p;
  } pts[] = {{"humerus O", m->pO_h}, {"humerus A", m->pA_h}, {"humerus B", m->pB_h},
             {"ulna B", m->pB_u},    {"radius A", m->pA_r},  {"radius C", m->pC_r},
             {"radius D", m->pD_r},  {"hand D", m->pD_p},    {"hand P", m->pP_p}};

  for (size_t i = 0; i < sizeof(pts) / sizeof(pts[0]); i++) {
    if (!finite3(pts[i].p)) {
      return checkFail(err, ASW_ERR_INVALID, "joint point %s = [%g, %g, %g] m is not finite",
                       pts[i].name, pts[i].p[0], pts[i].p[1], pts[i].p[2]);
    }
  }
  return ASW_OK;
}

static aswStatus checkMuscles(const aswModel* m, aswError* err) {
  if (m->nmus < 0 || m->nmus > ASW_MAXMUS) {
    return checkFail(err, ASW_ERR_RANGE, "nmus = %d (must be >= 0 and <= %d)", m->nmus, ASW_MAXMUS);
  }
  for (int i = 0; i < m->nmus; i++) {
    const aswMuscle* u = &m->mus[i];
    if (!terminated(u->name, sizeof(u->name)) || !terminated(u->label, sizeof(u->label)) ||
        !terminated(u->group, sizeof(u->group))) {
      return checkFail(err, ASW_ERR_INVALID, "muscle %d: name, label or group not terminated", i);
    }
    if (!u->name[0]) return checkFail(err, ASW_ERR_INVALID, "muscle %d: empty name", i);
    if (!isfinite(u->l0) || !(u->l0 > 0)) {
      return checkFail(err, ASW_ERR_RANGE, "muscle %d '%s': l0 = %g m (must be finite and > 0)", i,
                       u->name, u->l0);
    }
    if (!isfinite(u->F0_scale) || !(u->F0_scale > 0)) {
      return checkFail(err, ASW_ERR_RANGE, "muscle %d '%s': F0_scale = %g (must be finite and > 0)",
                       i, u->name, u->F0_scale);
    }
    if (!isfinite(u->F0) || !(u->F0 >= 0)) {
      return checkFail(err, ASW_ERR_RANGE, "muscle %d '%s': F0 = %g N (must be finite and >= 0)", i,
                       u->name, u->F0);
    }
    for (int e = 0; e < 2; e++) {
      if (u->body[e] < -1 || u->body[e] >= ASW_NBODY) {
        return checkFail(err, ASW_ERR_RANGE,
                         "muscle %d '%s': body[%d] = %d (must be -1 (trunk) .. %d)", i, u->name, e,
                         u->body[e], ASW_NBODY - 1);
      }
      if (!finite3(u->point[e])) {
        return checkFail(err, ASW_ERR_INVALID, "muscle %d '%s': point[%d] is not finite", i,
                         u->name, e);
      }
    }
    if (u->body[0] == u->body[1]) {
      return checkFail(err, ASW_ERR_INVALID,
                       "muscle %d '%s': origin and insertion are both on body %d (%s)", i, u->name,
                       u->body[0], asw_bodyName(u->body[0]));
    }
    // Root shares: each in [0, 1] and summing to 1, or all 0 (none given).
    double rsum = 0;
    for (int r = 0; r < ASW_NROOT; r++) {
      if (!isfinite(u->root[r]) || u->root[r] < 0 || u->root[r] > 1) {
        return checkFail(err, ASW_ERR_RANGE, "muscle %d '%s': root %s share = %g (must be 0..1)", i,
                         u->name, asw_rootName(r), u->root[r]);
      }
      rsum += u->root[r];
    }
    if (rsum != 0 && fabs(rsum - 1) > 1e-9) {
      return checkFail(err, ASW_ERR_RANGE,
                       "muscle %d '%s': root shares sum to %g (must be 1, or all 0)", i, u->name,
                       rsum);
    }
    for (int j = 0; j < i; j++) {
      if (strcmp(m->mus[j].name, u->name) == 0) {
        return checkFail(err, ASW_ERR_INVALID, "muscle %d '%s': duplicate name (also muscle %d)", i,
                         u->name, j);
      }
    }
  }
  return ASW_OK;
}

aswStatus asw_checkModel(const aswModel* m, aswError* err) {
  if (!m) return checkFail(err, ASW_ERR_INVALID, "model is NULL");
  if (!terminated(m->name, sizeof(m->name)) || !terminated(m->source, sizeof(m->source))) {
    return checkFail(err, ASW_ERR_INVALID, "model name or source not terminated");
  }
  aswStatus st = checkBodies(m, err);
  if (st != ASW_OK) return st;
  for (int i = 0; i < ASW_NANGLE; i++) {
    if (!isfinite(m->alpha_min[i]) || !isfinite(m->alpha_max[i]) ||
        !(m->alpha_min[i] < m->alpha_max[i])) {
      return checkFail(err, ASW_ERR_RANGE,
                       "%s: limits [%g, %g] rad (must be finite with min < max)", asw_angleName(i),
                       m->alpha_min[i], m->alpha_max[i]);
    }
    if (!isfinite(m->weight[i]) || !(m->weight[i] >= 0)) {
      return checkFail(err, ASW_ERR_RANGE, "%s: weight = %g (must be finite and >= 0)",
                       asw_angleName(i), m->weight[i]);
    }
  }
  st = checkMuscles(m, err);
  if (st != ASW_OK) return st;
  // Joint geometry the kinematics relies on (docs/model.md §4): A lies on the elbow axis, the
  // humerus y axis through B; and in the reference posture (all segment frames parallel) the
  // radius point C lies on the ulna's x axis. 1 micrometre tolerance.
  {
    const aswNum tol = 1e-6;
    aswNum ab[3] = {m->pA_h[0] - m->pB_h[0], m->pA_h[1] - m->pB_h[1], m->pA_h[2] - m->pB_h[2]};
    if (fabs(ab[0]) > tol || fabs(ab[2]) > tol || fabs(ab[1]) < tol) {
      return checkFail(err, ASW_ERR_INVALID,
                       "humerus points A and B must differ only in y (the elbow axis is the "
                       "humerus y axis): A - B = [%g, %g, %g] mm",
                       aswu_toMm(ab[0]), aswu_toMm(ab[1]), aswu_toMm(ab[2]));
    }
    aswNum dc[3];
    for (int i = 0; i < 3; i++) {
      dc[i] = (m->pA_h[i] + m->pC_r[i] - m->pA_r[i]) - (m->pB_h[i] - m->pB_u[i]);
    }
    if (fabs(dc[1]) > tol || fabs(dc[2]) > tol) {
      return checkFail(err, ASW_ERR_INVALID,
                       "radius point C must lie on the ulna axis in the reference posture: it is "
                       "%g mm (y) and %g mm (z) off it",
                       aswu_toMm(dc[1]), aswu_toMm(dc[2]));
    }
  }
  if (!isfinite(m->vel_scale) || !(m->vel_scale > 0)) {
    return checkFail(err, ASW_ERR_RANGE, "vel_scale = %g m/s (must be finite and > 0)",
                     m->vel_scale);
  }
  if (!finite3(m->gravity)) {
    return checkFail(err, ASW_ERR_INVALID, "gravity = [%g, %g, %g] m/s^2 is not finite",
                     m->gravity[0], m->gravity[1], m->gravity[2]);
  }
  if (!isfinite(m->stature) || !(m->stature > 0)) {
    return checkFail(err, ASW_ERR_RANGE, "stature = %g m (must be finite and > 0)", m->stature);
  }
  if (!isfinite(m->body_mass) || !(m->body_mass > 0)) {
    return checkFail(err, ASW_ERR_RANGE, "body_mass = %g kg (must be finite and > 0)",
                     m->body_mass);
  }
  if (err) memset(err, 0, sizeof(*err));
  return ASW_OK;
}

//------------------------------------------------------------------------------------------------
// asw_scaleModel (docs/model-file.md, "Scaling")

static void scale3(aswNum v[3], aswNum s) {
  for (int k = 0; k < 3; k++)
    v[k] *= s;
}

aswStatus asw_scaleModel(aswModel* dst, const aswModel* src, aswNum stature, aswNum body_mass) {
  if (!dst || !src) return ASW_ERR_INVALID;
  if (!isfinite(stature) || stature < STATURE_MIN || stature > STATURE_MAX) return ASW_ERR_RANGE;
  if (!isfinite(body_mass) || body_mass < BODY_MASS_MIN || body_mass > BODY_MASS_MAX) {
    return ASW_ERR_RANGE;
  }
  if (asw_checkModel(src, NULL) != ASW_OK) return ASW_ERR_INVALID;

  aswNum s = stature / src->stature;      // lengths
  aswNum r = body_mass / src->body_mass;  // masses
  aswModel t;
  memcpy(&t, src, sizeof(t));
  for (int b = 0; b < ASW_NBODY; b++) {
    t.mass[b] *= r;
    scale3(t.inertia[b], r * s * s);
  }
  aswNum* pts[] = {t.pO_h, t.pA_h, t.pB_h, t.pB_u, t.pA_r, t.pC_r, t.pD_r, t.pD_p, t.pP_p};
  for (size_t i = 0; i < sizeof(pts) / sizeof(pts[0]); i++)
    scale3(pts[i], s);
  for (int i = 0; i < t.nmus; i++) {
    t.mus[i].l0 *= s;
    t.mus[i].F0 *= r / s;  // PCSA = volume / fibre length ~ mass / stature
    scale3(t.mus[i].point[0], s);
    scale3(t.mus[i].point[1], s);
  }
  t.stature = stature;
  t.body_mass = body_mass;
  memcpy(dst, &t, sizeof(t));
  return ASW_OK;
}
