// model_io.c: the model-file reader (asw_loadModel): parse, validate, convert to SI.
//
// A model file (docs/model-file.md) is YAML in file units (mm, deg, kg, kg*mm^2, N). Loading
// is: parse (yschema), validate every key against the schema tables below, run the
// cross-field checks that a schema cannot express (limits min < max, a muscle between two
// different bodies, F0 or the Eq. 5 data, unique names), convert to SI into a local model
// (units.c), check it with asw_checkModel, and only then copy it to the caller.
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "armsweep.h"
#include "armsweep_units.h"
#include "armsweep_yaml.h"
#include "model_limits.h"

//------------------------------------------------------------------------------------------------
// Schema

// Body names in files; index = body id + 1 (trunk = -1).
static const char* const kBodyValues[] = {"trunk", "humerus", "ulna", "radius", "hand", NULL};
static const char* const kGroupValues[] = {
    "shoulder",     "elbow_flexor",   "elbow_extensor", "forearm_rotator",
    "wrist_flexor", "wrist_extensor", "hand",           NULL};

enum { kOriginProximal = 0, kOriginCom = 1 };

static const char* const kOriginValues[] = {"proximal_joint", "com", NULL};

// The Eq. 5 fields that may replace F0_N.
static const char* const kPcsaKeys[] = {"mass_g", "pennation_deg", "fibre_length_mm",
                                        "density_g_cm3", "stress_N_mm2"};

enum { kNPcsa = 5 };

#define POINT_KEY(n)                                                                         \
  {                                                                                          \
    .name = (n), .type = YS_VEC3, .flags = YS_REQUIRED | YS_MIN | YS_MAX, .min = -POINT_MAX, \
    .max = POINT_MAX, .unit = "mm", .help = "joint point, CoM frame"                         \
  }

static const ysKey kHumerusPoints[] = {POINT_KEY("O"), POINT_KEY("A"), POINT_KEY("B"), {0}};
static const ysKey kUlnaPoints[] = {POINT_KEY("B"), {0}};
static const ysKey kRadiusPoints[] = {POINT_KEY("A"), POINT_KEY("C"), POINT_KEY("D"), {0}};
static const ysKey kHandPoints[] = {POINT_KEY("D"), POINT_KEY("P"), {0}};

#define MASS_KEY                                                                                 \
  {                                                                                              \
    .name = "mass_kg", .type = YS_NUMBER, .flags = YS_REQUIRED | YS_MIN_EXCL | YS_MAX, .min = 0, \
    .max = MASS_MAX, .unit = "kg", .help = "segment mass"                                        \
  }

#define INERTIA_KEY                                                                        \
  {                                                                                        \
    .name = "inertia_kgmm2", .type = YS_VEC3, .flags = YS_REQUIRED | YS_MIN_EXCL | YS_MAX, \
    .min = 0, .max = INERTIA_MAX, .unit = "kg*mm^2",                                       \
    .help = "principal moments about the CoM, body axes x, y, z"                           \
  }

#define POINTS_KEY(points) \
  { .name = "points_mm", .type = YS_MAP, .flags = YS_REQUIRED, .keys = (points) }

static const ysKey kHumerusKeys[] = {MASS_KEY, INERTIA_KEY, POINTS_KEY(kHumerusPoints), {0}};
static const ysKey kUlnaKeys[] = {MASS_KEY, INERTIA_KEY, POINTS_KEY(kUlnaPoints), {0}};
static const ysKey kRadiusKeys[] = {MASS_KEY, INERTIA_KEY, POINTS_KEY(kRadiusPoints), {0}};
static const ysKey kHandKeys[] = {MASS_KEY, INERTIA_KEY, POINTS_KEY(kHandPoints), {0}};

// Order = body ids.
static const ysKey kBodiesKeys[] = {
    {.name = "humerus", .type = YS_MAP, .flags = YS_REQUIRED, .keys = kHumerusKeys},
    {.name = "ulna", .type = YS_MAP, .flags = YS_REQUIRED, .keys = kUlnaKeys},
    {.name = "radius", .type = YS_MAP, .flags = YS_REQUIRED, .keys = kRadiusKeys},
    {.name = "hand", .type = YS_MAP, .flags = YS_REQUIRED, .keys = kHandKeys},
    {0}};

static const ysKey kAngleKeys[] = {{.name = "min_deg",
                                    .type = YS_NUMBER,
                                    .flags = YS_REQUIRED | YS_MIN | YS_MAX,
                                    .min = -ANGLE_MAX,
                                    .max = ANGLE_MAX,
                                    .unit = "deg"},
                                   {.name = "max_deg",
                                    .type = YS_NUMBER,
                                    .flags = YS_REQUIRED | YS_MIN | YS_MAX,
                                    .min = -ANGLE_MAX,
                                    .max = ANGLE_MAX,
                                    .unit = "deg"},
                                   {.name = "weight",
                                    .type = YS_NUMBER,
                                    .flags = YS_REQUIRED | YS_MIN | YS_MAX,
                                    .min = 0,
                                    .max = WEIGHT_MAX,
                                    .unit = "-"},
                                   {0}};

#define ANGLE_KEY(n) \
  { .name = (n), .type = YS_MAP, .flags = YS_REQUIRED, .keys = kAngleKeys }

static const ysKey kAnglesKeys[] = {ANGLE_KEY("alpha1"), ANGLE_KEY("alpha2"),
                                    ANGLE_KEY("alpha3"), ANGLE_KEY("alpha4"),
                                    ANGLE_KEY("alpha5"), ANGLE_KEY("alpha6"),
                                    ANGLE_KEY("alpha7"), ANGLE_KEY("alpha8"),
                                    ANGLE_KEY("alpha9"), {0}};

static const ysKey kAttachKeys[] = {
    {.name = "body", .type = YS_ENUM, .flags = YS_REQUIRED, .values = kBodyValues},
    {.name = "point_mm",
     .type = YS_VEC3,
     .flags = YS_REQUIRED | YS_MIN | YS_MAX,
     .min = -POINT_MAX,
     .max = POINT_MAX,
     .unit = "mm"},
    {0}};

#define ROOT_KEY(n) \
  { .name = (n), .type = YS_NUMBER, .flags = YS_MIN | YS_MAX, .min = 0, .max = 100, .unit = "-" }
static const ysKey kSpinalRootKeys[] = {
    ROOT_KEY("C3"), ROOT_KEY("C4"), ROOT_KEY("C5"), ROOT_KEY("C6"),
    ROOT_KEY("C7"), ROOT_KEY("C8"), ROOT_KEY("T1"), {0}};


static const ysKey kMuscleKeys[] = {
    {.name = "name",
     .type = YS_STRING,
     .flags = YS_REQUIRED | YS_MIN | YS_MAX,
     .min = 1,
     .max = sizeof(((aswMuscle*)0)->name) - 1},
    {.name = "label",
     .type = YS_STRING,
     .flags = YS_REQUIRED | YS_MIN | YS_MAX,
     .min = 1,
     .max = sizeof(((aswMuscle*)0)->label) - 1},
    {.name = "group", .type = YS_ENUM, .flags = YS_REQUIRED, .values = kGroupValues},
    {.name = "l0_mm",
     .type = YS_NUMBER,
     .flags = YS_REQUIRED | YS_MIN_EXCL | YS_MAX,
     .min = 0,
     .max = LENGTH_MAX,
     .unit = "mm"},
    {.name = "F0_N",
     .type = YS_NUMBER,
     .flags = YS_MIN | YS_MAX,
     .min = 0,
     .max = FORCE_MAX,
     .unit = "N"},
    {.name = "mass_g",
     .type = YS_NUMBER,
     .flags = YS_MIN_EXCL | YS_MAX,
     .min = 0,
     .max = MUSCLE_MASS_MAX,
     .unit = "g"},
    {.name = "pennation_deg",
     .type = YS_NUMBER,
     .flags = YS_MIN | YS_MAX_EXCL,
     .min = 0,
     .max = 90,
     .unit = "deg"},
    {.name = "fibre_length_mm",
     .type = YS_NUMBER,
     .flags = YS_MIN_EXCL | YS_MAX,
     .min = 0,
     .max = LENGTH_MAX,
     .unit = "mm"},
    {.name = "density_g_cm3",
     .type = YS_NUMBER,
     .flags = YS_MIN_EXCL | YS_MAX,
     .min = 0,
     .max = DENSITY_MAX,
     .unit = "g/cm^3"},
    {.name = "stress_N_mm2",
     .type = YS_NUMBER,
     .flags = YS_MIN_EXCL | YS_MAX,
     .min = 0,
     .max = STRESS_MAX,
     .unit = "N/mm^2"},
    {.name = "origin", .type = YS_MAP, .flags = YS_REQUIRED, .keys = kAttachKeys},
    {.name = "insertion", .type = YS_MAP, .flags = YS_REQUIRED, .keys = kAttachKeys},
    {.name = "F0_scale",
     .type = YS_NUMBER,
     .flags = YS_MIN_EXCL | YS_MAX,
     .min = 0,
     .max = 100,
     .unit = "-",
     .help = "calibration factor on F0 (docs/validation.md, healthy calibration)"},
    {.name = "roots",
     .type = YS_MAP,
     .keys = kSpinalRootKeys,
     .help = "relative shares of the motor innervation per spinal root (normalized to 1)"},
    {0}};

static const ysKey kMuscleItem = {.name = "muscle", .type = YS_MAP, .keys = kMuscleKeys};

static const ysKey kSubjectKeys[] = {{.name = "stature_m",
                                      .type = YS_NUMBER,
                                      .flags = YS_REQUIRED | YS_MIN | YS_MAX,
                                      .min = STATURE_MIN,
                                      .max = STATURE_MAX,
                                      .unit = "m"},
                                     {.name = "body_mass_kg",
                                      .type = YS_NUMBER,
                                      .flags = YS_REQUIRED | YS_MIN | YS_MAX,
                                      .min = BODY_MASS_MIN,
                                      .max = BODY_MASS_MAX,
                                      .unit = "kg"},
                                     {0}};

static const ysKey kRootKeys[] = {
    {.name = "name",
     .type = YS_STRING,
     .flags = YS_REQUIRED | YS_MIN | YS_MAX,
     .min = 1,
     .max = sizeof(((aswModel*)0)->name) - 1},
    {.name = "description", .type = YS_STRING},
    {.name = "subject", .type = YS_MAP, .flags = YS_REQUIRED, .keys = kSubjectKeys},
    {.name = "gravity_m_s2",
     .type = YS_VEC3,
     .flags = YS_REQUIRED | YS_MIN | YS_MAX,
     .min = -GRAVITY_MAX,
     .max = GRAVITY_MAX,
     .unit = "m/s^2"},
    {.name = "velocity_scale_m_s",
     .type = YS_NUMBER,
     .flags = YS_REQUIRED | YS_MIN_EXCL | YS_MAX,
     .min = 0,
     .max = VEL_SCALE_MAX,
     .unit = "m/s"},
    {.name = "muscle_point_origin", .type = YS_ENUM, .flags = YS_REQUIRED, .values = kOriginValues},
    {.name = "bodies", .type = YS_MAP, .flags = YS_REQUIRED, .keys = kBodiesKeys},
    {.name = "angles", .type = YS_MAP, .flags = YS_REQUIRED, .keys = kAnglesKeys},
    {.name = "muscles",
     .type = YS_SEQ,
     .flags = YS_REQUIRED | YS_MAX,
     .max = ASW_MAXMUS,
     .item = &kMuscleItem},
    {0}};

static const ysKey kRootSchema = {.name = "model", .type = YS_MAP, .keys = kRootKeys};

//------------------------------------------------------------------------------------------------
// Cross-field checks (positions via ys_report)

static bool isNumber(struct fy_node* map, const char* key, double* v) {
  return ys_nodeNumber(ys_get(map, key), v) == 1;
}

// Angle limits: min < max.
static void checkAngles(ysCtx* c, struct fy_node* angles) {
  for (int i = 0; i < ASW_NANGLE; i++) {
    struct fy_node* a = ys_get(angles, asw_angleName(i));
    double lo, hi;
    if (!isNumber(a, "min_deg", &lo) || !isNumber(a, "max_deg", &hi)) continue;
    if (!(lo < hi)) {
      ys_report(c, ASW_ERR_RANGE, ys_get(a, "min_deg"),
                "'/angles/%s': min_deg = %g deg must be less than max_deg = %g deg",
                asw_angleName(i), lo, hi);
    }
  }
}

static void checkInertias(ysCtx* c, struct fy_node* bodies) {
  for (int b = 0; b < ASW_NBODY; b++) {
    struct fy_node* bn = ys_get(bodies, kBodiesKeys[b].name);
    double I[3];
    if (!ys_vec3(I, bn, "inertia_kgmm2") || !(I[0] > 0 && I[1] > 0 && I[2] > 0)) continue;
    if (!aswm_triangleOk(I)) {
      ys_report(c, ASW_ERR_RANGE, ys_get(bn, "inertia_kgmm2"),
                "'/bodies/%s/inertia_kgmm2' = [%g, %g, %g] kg*mm^2 is not a rigid body's: each "
                "principal moment must be at most the sum of the other two",
                kBodiesKeys[b].name, I[0], I[1], I[2]);
    }
  }
}

static bool nameCharsOk(const char* s) {
  for (; *s; s++) {
    char ch = *s;
    bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
              ch == '_';
    if (!ok) return false;
  }
  return true;
}

// One muscle: two different bodies, F0_N or all the Eq. 5 fields, a name usable as an
// identifier in study files and result files.
static void checkMuscle(ysCtx* c, struct fy_node* mu, int i) {
  char name[64];
  ys_string(name, sizeof(name), mu, "name");
  char pre[96];
  snprintf(pre, sizeof(pre), "muscle '%s': ", name);

  if (name[0] && !nameCharsOk(name)) {
    ys_report(c, ASW_ERR_INVALID, ys_get(mu, "name"),
              "%s'/muscles/%d/name' may contain only letters, digits and '_'", pre, i);
  }

  struct fy_node* org = ys_get(mu, "origin");
  struct fy_node* ins = ys_get(mu, "insertion");
  int b0 = ys_enum(org, "body", kBodyValues, -2);
  int b1 = ys_enum(ins, "body", kBodyValues, -2);
  if (b0 >= 0 && b0 == b1) {
    ys_report(c, ASW_ERR_INVALID, ys_get(ins, "body"),
              "%s'/muscles/%d/insertion/body' = '%s' is the origin's body too (a muscle "
              "connects two different bodies)",
              pre, i, kBodyValues[b1]);
  }

  int npcsa = 0;
  const char* missing = NULL;
  for (int k = 0; k < kNPcsa; k++) {
    if (ys_has(mu, kPcsaKeys[k])) {
      npcsa++;
    } else if (!missing) {
      missing = kPcsaKeys[k];
    }
  }
  struct fy_node* roots = ys_get(mu, "roots");
  if (roots) {
    double sum = 0;
    for (int r = 0; r < ASW_NROOT; r++)
      sum += ys_number(roots, asw_rootName(r), 0);
    if (!(sum > 0)) {
      ys_report(c, ASW_ERR_INVALID, roots,
                "%s'/muscles/%d/roots': give a positive share to at least one root (C3..T1)", pre,
                i);
    }
  }
  bool f0 = ys_has(mu, "F0_N");
  if (f0 && npcsa > 0) {
    ys_report(c, ASW_ERR_INVALID, ys_get(mu, "F0_N"),
              "%s'/muscles/%d': give either F0_N or the Eq. 5 fields (mass_g, pennation_deg, "
              "fibre_length_mm, density_g_cm3, stress_N_mm2), not both",
              pre, i);
  } else if (!f0 && npcsa == 0) {
    ys_report(c, ASW_ERR_INVALID, mu,
              "%s'/muscles/%d': missing required key 'F0_N' (or the Eq. 5 fields mass_g, "
              "pennation_deg, fibre_length_mm, density_g_cm3, stress_N_mm2)",
              pre, i);
  } else if (!f0 && npcsa < kNPcsa) {
    ys_report(c, ASW_ERR_INVALID, mu,
              "%s'/muscles/%d': missing key '%s' (F0 from Eq. 5 needs all of mass_g, "
              "pennation_deg, fibre_length_mm, density_g_cm3, stress_N_mm2)",
              pre, i, missing);
  }
}

// Unique muscle names and labels.
static void checkUnique(ysCtx* c, struct fy_node* muscles, const char* key) {
  int n = ys_count(muscles);
  for (int i = 1; i < n; i++) {
    struct fy_node* mi = ys_item(muscles, i);
    char a[64];
    if (ys_string(a, sizeof(a), mi, key) <= 0) continue;
    for (int j = 0; j < i; j++) {
      char b[64];
      struct fy_node* mj = ys_item(muscles, j);
      if (ys_string(b, sizeof(b), mj, key) > 0 && strcmp(a, b) == 0) {
        ys_report(c, ASW_ERR_INVALID, ys_get(mi, key),
                  "'/muscles/%d/%s' = '%s': duplicate muscle %s (also '/muscles/%d/%s')", i, key, a,
                  key, j, key);
        break;
      }
    }
  }
}

static void crossCheck(ysCtx* c, struct fy_node* root) {
  struct fy_node* angles = ys_get(root, "angles");
  if (angles) checkAngles(c, angles);
  struct fy_node* bodies = ys_get(root, "bodies");
  if (bodies) checkInertias(c, bodies);
  struct fy_node* muscles = ys_get(root, "muscles");
  if (muscles && ys_isSeq(muscles)) {
    int n = ys_count(muscles);
    for (int i = 0; i < n; i++) {
      struct fy_node* mu = ys_item(muscles, i);
      if (mu && ys_isMap(mu)) checkMuscle(c, mu, i);
    }
    checkUnique(c, muscles, "name");
    checkUnique(c, muscles, "label");
  }
}

//------------------------------------------------------------------------------------------------
// Conversion to SI (after validation: every value is present and well formed)

static void pointMm(aswNum out[3], struct fy_node* map, const char* key) {
  double p[3] = {0, 0, 0};
  ys_vec3(p, map, key);
  for (int k = 0; k < 3; k++)
    out[k] = aswu_mm(p[k]);
}

// Peak isometric force of Eq. 5: F0 = sigma * pCSA, pCSA = M cos(beta) / (L rho) [N].
static aswNum forceEq5(struct fy_node* mu) {
  aswNum M = aswu_g(ys_number(mu, "mass_g", 0));
  aswNum beta = aswu_deg(ys_number(mu, "pennation_deg", 0));
  aswNum L = aswu_mm(ys_number(mu, "fibre_length_mm", 0));
  aswNum rho = aswu_gcm3(ys_number(mu, "density_g_cm3", 0));
  aswNum sigma = aswu_Nmm2(ys_number(mu, "stress_N_mm2", 0));
  aswNum pcsa = M * cos(beta) / (L * rho);
  return sigma * pcsa;
}

// Proximal joint point of a body in its CoM frame [mm] (Table 2's origin for that body).
static const aswNum* proximalPoint(const aswModel* m, int body) {
  switch (body) {
    case ASW_HUMERUS:
      return m->pO_h;
    case ASW_ULNA:
      return m->pB_u;
    case ASW_RADIUS:
      return m->pA_r;
    case ASW_HAND:
      return m->pD_p;
    default:
      return NULL;
  }
}

static void readMuscle(aswMuscle* mus, const aswModel* m, struct fy_node* mu, int origin_mode) {
  memset(mus, 0, sizeof(*mus));
  ys_string(mus->name, sizeof(mus->name), mu, "name");
  ys_string(mus->label, sizeof(mus->label), mu, "label");
  ys_string(mus->group, sizeof(mus->group), mu, "group");
  mus->l0 = aswu_mm(ys_number(mu, "l0_mm", 0));
  mus->F0_scale = ys_number(mu, "F0_scale", 1);
  mus->F0 = (ys_has(mu, "F0_N") ? ys_number(mu, "F0_N", 0) : forceEq5(mu)) * mus->F0_scale;
  struct fy_node* roots = ys_get(mu, "roots");
  double sum = 0;
  for (int r = 0; r < ASW_NROOT; r++)
    sum += ys_number(roots, asw_rootName(r), 0);
  for (int r = 0; r < ASW_NROOT && sum > 0; r++) {
    mus->root[r] = ys_number(roots, asw_rootName(r), 0) / sum;
  }
  const char* ends[2] = {"origin", "insertion"};
  for (int e = 0; e < 2; e++) {
    struct fy_node* at = ys_get(mu, ends[e]);
    mus->body[e] = ys_enum(at, "body", kBodyValues, 0) - 1;
    pointMm(mus->point[e], at, "point_mm");
    // Table 2 frames: shift from the proximal joint point to the CoM. Trunk points are in the
    // global frame relative to O either way.
    const aswNum* base = proximalPoint(m, mus->body[e]);
    if (origin_mode == kOriginProximal && base) {
      for (int k = 0; k < 3; k++)
        mus->point[e][k] += base[k];
    }
  }
}

static void readModel(aswModel* m, struct fy_node* root, const char* source) {
  memset(m, 0, sizeof(*m));
  ys_string(m->name, sizeof(m->name), root, "name");
  snprintf(m->source, sizeof(m->source), "%s", source);

  struct fy_node* subj = ys_get(root, "subject");
  m->stature = ys_number(subj, "stature_m", 0);
  m->body_mass = aswu_kg(ys_number(subj, "body_mass_kg", 0));
  double g[3] = {0, 0, 0};
  ys_vec3(g, root, "gravity_m_s2");
  for (int k = 0; k < 3; k++)
    m->gravity[k] = g[k];
  m->vel_scale = ys_number(root, "velocity_scale_m_s", 0);

  struct fy_node* bodies = ys_get(root, "bodies");
  for (int b = 0; b < ASW_NBODY; b++) {
    struct fy_node* bn = ys_get(bodies, kBodiesKeys[b].name);
    m->mass[b] = aswu_kg(ys_number(bn, "mass_kg", 0));
    double I[3] = {0, 0, 0};
    ys_vec3(I, bn, "inertia_kgmm2");
    for (int k = 0; k < 3; k++)
      m->inertia[b][k] = aswu_kgmm2(I[k]);
  }
  struct fy_node* ph = ys_get(ys_get(bodies, "humerus"), "points_mm");
  struct fy_node* pu = ys_get(ys_get(bodies, "ulna"), "points_mm");
  struct fy_node* pr = ys_get(ys_get(bodies, "radius"), "points_mm");
  struct fy_node* pp = ys_get(ys_get(bodies, "hand"), "points_mm");
  pointMm(m->pO_h, ph, "O");
  pointMm(m->pA_h, ph, "A");
  pointMm(m->pB_h, ph, "B");
  pointMm(m->pB_u, pu, "B");
  pointMm(m->pA_r, pr, "A");
  pointMm(m->pC_r, pr, "C");
  pointMm(m->pD_r, pr, "D");
  pointMm(m->pD_p, pp, "D");
  pointMm(m->pP_p, pp, "P");

  struct fy_node* angles = ys_get(root, "angles");
  for (int i = 0; i < ASW_NANGLE; i++) {
    struct fy_node* a = ys_get(angles, asw_angleName(i));
    m->alpha_min[i] = aswu_deg(ys_number(a, "min_deg", 0));
    m->alpha_max[i] = aswu_deg(ys_number(a, "max_deg", 0));
    m->weight[i] = ys_number(a, "weight", 0);
  }

  int origin_mode = ys_enum(root, "muscle_point_origin", kOriginValues, kOriginProximal);
  struct fy_node* muscles = ys_get(root, "muscles");
  int n = ys_count(muscles);
  m->nmus = n;
  for (int i = 0; i < n && i < ASW_MAXMUS; i++) {
    readMuscle(&m->mus[i], m, ys_item(muscles, i), origin_mode);
  }
}

// Validate the parsed document in c and convert it into *m (written only on success).
static aswStatus loadParsed(ysCtx* c, aswModel* m, const char* source) {
  struct fy_node* root = ys_root(c);
  ys_validate(c, root, &kRootSchema, "");
  if (root && ys_isMap(root)) crossCheck(c, root);
  if (ys_errorCount(c) > 0) return c->code;

  aswModel local;
  readModel(&local, root, source);
  aswError cerr;
  aswStatus st = asw_checkModel(&local, &cerr);
  if (st != ASW_OK) {
    // asw_checkModel's message starts with "error: ", which ys_reportAt adds itself.
    const char* msg = cerr.msg;
    if (strncmp(msg, "error: ", 7) == 0) msg += 7;
    ys_reportAt(c, st, 0, 0, "%s", msg);
    return st;
  }
  memcpy(m, &local, sizeof(local));
  return ASW_OK;
}

static aswStatus finish(ysCtx* c, aswStatus st, aswError* err) {
  if (err) {
    if (st == ASW_OK) {
      memset(err, 0, sizeof(*err));
    } else {
      ys_toError(c, err);
      if (err->code == ASW_OK) err->code = st;
    }
  }
  ys_close(c);
  return st;
}

static aswStatus argError(aswError* err, const char* what) {
  if (err) {
    memset(err, 0, sizeof(*err));
    err->code = ASW_ERR_INVALID;
    snprintf(err->msg, sizeof(err->msg), "error: %s", what);
  }
  return ASW_ERR_INVALID;
}

aswStatus asw_loadModel(aswModel* m, const char* path, aswError* err) {
  if (!m || !path) return argError(err, "asw_loadModel: model and path must not be NULL");
  ysCtx c;
  ys_init(&c, path, NULL, 0, 0);
  aswStatus st = ys_parseFile(&c, path);
  if (st == ASW_OK) st = loadParsed(&c, m, path);
  return finish(&c, st, err);
}

aswStatus asw_loadModelString(aswModel* m, const char* text, size_t len, const char* name,
                              aswError* err) {
  if (!m || (!text && len > 0)) {
    return argError(err, "asw_loadModelString: model and text must not be NULL");
  }
  if (!name) name = "<string>";
  ysCtx c;
  ys_init(&c, name, NULL, 0, 0);
  aswStatus st = ys_parseString(&c, text, len);
  if (st == ASW_OK) st = loadParsed(&c, m, name);
  return finish(&c, st, err);
}
