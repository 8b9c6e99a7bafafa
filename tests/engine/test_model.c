// test_model.c: the model loader, validator, checks and scaling (engine/io/model_io.c,
// engine/src/model.c, yschema.c, units.c, error.c). Suite `model`.
//
// The expected values are typed from the paper's tables (Pennestri et al. 2007) independently
// of engine/models/paper.yaml, so a transcription slip in either shows up here. Tests run from
// the repository root or with ASW_ROOT set to it.
#include <criterion/criterion.h>
#include <criterion/redirect.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armsweep.h"
#include "armsweep_units.h"
#include "armsweep_yaml.h"
#include "fixtures.h"

//------------------------------------------------------------------------------------------------
// Helpers

static void loadPaper(aswModel* m) {
  char path[512];
  fixture_path(path, sizeof(path), "engine/models/paper.yaml");
  aswError err;
  aswStatus st = asw_loadModel(m, path, &err);
  cr_assert_eq(st, ASW_OK, "loading %s: %s (%s)", path, asw_strerror(st), err.msg);
}

static bool near(double a, double b, double rtol, double atol) {
  return fabs(a - b) <= atol + rtol * fabs(b);
}

static const aswMuscle* findLabel(const aswModel* m, const char* label) {
  for (int i = 0; i < m->nmus; i++) {
    if (strcmp(m->mus[i].label, label) == 0) return &m->mus[i];
  }
  return NULL;
}

// Compare every number of two models; on the first difference beyond rtol describe it in why
// and return false. Names, labels, groups and body indices must be equal.
static bool sameModel(const aswModel* a, const aswModel* b, double rtol, char* why, size_t cap) {
#define NUM(expr, what)                                                     \
  do {                                                                      \
    if (!near((a)->expr, (b)->expr, rtol, 1e-300)) {                        \
      snprintf(why, cap, "%s: %.17g vs %.17g", what, (a)->expr, (b)->expr); \
      return false;                                                         \
    }                                                                       \
  } while (0)
  if (strcmp(a->name, b->name) != 0) return snprintf(why, cap, "name"), false;
  for (int i = 0; i < ASW_NBODY; i++) {
    NUM(mass[i], "mass");
    for (int k = 0; k < 3; k++)
      NUM(inertia[i][k], "inertia");
  }
  for (int k = 0; k < 3; k++) {
    NUM(pO_h[k], "pO_h");
    NUM(pA_h[k], "pA_h");
    NUM(pB_h[k], "pB_h");
    NUM(pB_u[k], "pB_u");
    NUM(pA_r[k], "pA_r");
    NUM(pC_r[k], "pC_r");
    NUM(pD_r[k], "pD_r");
    NUM(pD_p[k], "pD_p");
    NUM(pP_p[k], "pP_p");
    NUM(gravity[k], "gravity");
  }
  for (int i = 0; i < ASW_NANGLE; i++) {
    NUM(alpha_min[i], "alpha_min");
    NUM(alpha_max[i], "alpha_max");
    NUM(weight[i], "weight");
  }
  if (a->nmus != b->nmus) return snprintf(why, cap, "nmus"), false;
  for (int i = 0; i < a->nmus; i++) {
    const aswMuscle* u = &a->mus[i];
    const aswMuscle* v = &b->mus[i];
    if (strcmp(u->name, v->name) || strcmp(u->label, v->label) || strcmp(u->group, v->group) ||
        u->body[0] != v->body[0] || u->body[1] != v->body[1]) {
      return snprintf(why, cap, "muscle %d identity", i), false;
    }
    NUM(mus[i].l0, "l0");
    NUM(mus[i].F0, "F0");
    for (int e = 0; e < 2; e++) {
      for (int k = 0; k < 3; k++)
        NUM(mus[i].point[e][k], "muscle point");
    }
  }
  NUM(vel_scale, "vel_scale");
  NUM(stature, "stature");
  NUM(body_mass, "body_mass");
  return true;
#undef NUM
}

// A compact valid model (the base of tests/engine/bad_models/*.yaml), with the muscles section
// supplied by the caller.
static const char kBaseHead[] =
    "name: base\n"
    "subject: {stature_m: 1.741, body_mass_kg: 73.0}\n"
    "gravity_m_s2: [0, 0, -9.81]\n"
    "velocity_scale_m_s: 2.5\n"
    "muscle_point_origin: proximal_joint\n"
    "bodies:\n"
    "  humerus: {mass_kg: 1.89, inertia_kgmm2: [1890, 14592, 14592],\n"
    "            points_mm: {O: [-140, 0, 0], A: [140, -16, 0], B: [140, 16, 0]}}\n"
    "  ulna: {mass_kg: 0.752, inertia_kgmm2: [300, 4170, 4170], points_mm: {B: [-78, 0, 0]}}\n"
    "  radius: {mass_kg: 0.498, inertia_kgmm2: [540, 3122, 3122],\n"
    "           points_mm: {A: [-159, 0, 0], C: [71, 32, 0], D: [81, 0, 0]}}\n"
    "  hand: {mass_kg: 0.81, inertia_kgmm2: [2200, 3769, 3769],\n"
    "         points_mm: {D: [-51, 0, 0], P: [19, 0, 0]}}\n"
    "angles:\n"
    "  alpha1: {min_deg: -90, max_deg: 135, weight: 0.7}\n"
    "  alpha2: {min_deg: -80, max_deg: 45, weight: 0.8}\n"
    "  alpha3: {min_deg: -100, max_deg: 25, weight: 0.7}\n"
    "  alpha4: {min_deg: -140, max_deg: 0, weight: 0.7}\n"
    "  alpha5: {min_deg: -140, max_deg: 0, weight: 0.7}\n"
    "  alpha6: {min_deg: 0, max_deg: 15, weight: 0.8}\n"
    "  alpha7: {min_deg: -180, max_deg: 0, weight: 1.0}\n"
    "  alpha8: {min_deg: -80, max_deg: 80, weight: 1.0}\n"
    "  alpha9: {min_deg: -25, max_deg: 50, weight: 0.8}\n";

static aswStatus loadWithMuscles(aswModel* m, const char* muscles, aswError* err) {
  char text[8192];
  snprintf(text, sizeof(text), "%smuscles:\n%s", kBaseHead, muscles);
  return asw_loadModelString(m, text, strlen(text), "inline.yaml", err);
}

//------------------------------------------------------------------------------------------------
// The paper's model

// Table 4, in body order humerus, ulna, radius, hand (the table's columns are humerus, radius,
// ulna, hand).
static const double kMass[ASW_NBODY] = {1.89, 0.752, 0.498, 0.81};
static const double kInertiaKgmm2[ASW_NBODY][3] = {
    {1890, 14592, 14592}, {300, 4170, 4170}, {540, 3122, 3122}, {2200, 3769, 3769}};

// Table 1 and Section 2.2.
static const double kLimitDeg[ASW_NANGLE][2] = {{-90, 135}, {-80, 45}, {-100, 25},
                                                {-140, 0},  {-140, 0}, {0, 15},
                                                {-180, 0},  {-80, 80}, {-25, 50}};
static const double kWeight[ASW_NANGLE] = {0.7, 0.8, 0.7, 0.7, 0.7, 0.8, 1.0, 1.0, 0.8};

// Table 2 as printed: label, L0 [mm], F0 [N], bodies (-1 trunk, 0 humerus, 1 ulna, 2 radius,
// 3 hand), 1st and 2nd link points [mm] in the proximal-joint frames.
static const struct {
  const char* label;
  double l0, F0;
  int b0, b1;
  double p0[3], p1[3];
} kTable2[24] = {
    {"1", 200, 63, -1, 0, {20, 30, 35}, {174, 21, 0}},
    {"2", 170, 240, -1, 0, {-30, 40, 15}, {106, -24, -11}},
    {"3", 135, 360, -1, 0, {-35, 90, -125}, {0, 0, -13}},
    {"4", 190, 210, -1, 0, {45, 95, -125}, {17, -13, 0}},
    {"5", 90, 98, -1, 0, {-20, 90, 35}, {-14, 17, 27}},
    {"6", 105, 210, -1, 0, {-15, 80, -40}, {28, -19, 27}},
    {"7", 100, 240, -1, 0, {0, 80, 10}, {31, 0, 24}},
    {"8bis", 230, 47, -1, 0, {0, -15, 10}, {252, 21, 0}},
    {"10bis", 285, 135, -1, 2, {-25, 20, -20}, {38, 27, -20}},
    {"8", 270, 90, -1, 1, {0, -15, 10}, {38, 0, 10}},
    {"9", 75, 40, 0, 1, {265, 5, -19}, {42, 12, 29}},
    {"10", 210, 108, 0, 1, {78, 11, -10}, {38, -27, -15}},
    {"11", 105, 167, 0, 2, {176, -8, 16}, {33, 5, 10}},
    {"12", 220, 45, 0, 2, {246, -27, 0}, {238, -12, 0}},
    {"13", 70, 54, 0, 2, {220, 33, -5}, {55, -11, 24}},
    {"14", 255, 35, 0, 3, {149, 24, 5}, {6, 27, 7}},
    {"15", 255, 51, 0, 3, {249, 27, 0}, {5, 30, 7}},
    {"16", 210, 42, 0, 3, {249, 27, 0}, {5, 30, -7}},
    {"17", 225, 46, 0, 3, {242, 20, -20}, {38, 0, -10}},
    {"19", 220, 45, 0, 3, {227, 11, 21}, {5, -18, -6}},
    {"20", 235, 72, 0, 3, {249, 27, 0}, {3, 12, 5}},
    {"18", 45, 78, 1, 2, {200, 12, 9}, {236, -5, 12}},
    {"21", 50, 30, 1, 2, {-13, -27, -12}, {28, 10, -10}},
    {"22", 140, 36, 1, 3, {115, -15, -5}, {10, -18, -7}},
};

// Table 3: the proximal joint point of each body in its CoM frame [mm] (x only; y = z = 0).
static const double kProximalX[ASW_NBODY] = {-140, -78, -159, -51};

Test(model, paper_counts) {
  aswModel m;
  loadPaper(&m);
  cr_expect_str_eq(m.name, "pennestri2007");
  cr_expect_eq(m.nmus, 24, "24 muscles (1..22, 8bis, 10bis), got %d", m.nmus);
  // 4 bodies with mass and 9 angles with limits: every entry is filled in.
  int nbody = 0, nangle = 0;
  for (int b = 0; b < ASW_NBODY; b++)
    nbody += m.mass[b] > 0;
  for (int i = 0; i < ASW_NANGLE; i++)
    nangle += m.alpha_max[i] > m.alpha_min[i];
  cr_expect_eq(nbody, 4);
  cr_expect_eq(nangle, 9);
  cr_expect(strstr(m.source, "engine/models/paper.yaml") != NULL, "source = '%s'", m.source);
  aswError err;
  cr_expect_eq(asw_checkModel(&m, &err), ASW_OK, "%s", err.msg);
}

Test(model, paper_masses_inertias) {
  aswModel m;
  loadPaper(&m);
  cr_expect_float_eq(m.mass[ASW_HUMERUS], 1.89, 1e-15);
  cr_expect_float_eq(m.inertia[ASW_HUMERUS][0], 1.89e-3, 1e-18, "1890 kg*mm^2 = 1.89e-3 kg*m^2");
  for (int b = 0; b < ASW_NBODY; b++) {
    cr_expect(near(m.mass[b], kMass[b], 1e-15, 0), "%s mass %g", asw_bodyName(b), m.mass[b]);
    for (int k = 0; k < 3; k++) {
      cr_expect(near(m.inertia[b][k], kInertiaKgmm2[b][k] * 1e-6, 1e-14, 0), "%s I[%d] = %g",
                asw_bodyName(b), k, m.inertia[b][k]);
    }
  }
}

Test(model, paper_joint_points) {
  aswModel m;
  loadPaper(&m);

  const struct {
    const aswNum* p;
    double mm[3];
  } pts[] = {{m.pO_h, {-140, 0, 0}}, {m.pA_h, {140, -16, 0}}, {m.pB_h, {140, 16, 0}},
             {m.pB_u, {-78, 0, 0}},  {m.pA_r, {-159, 0, 0}},  {m.pC_r, {71, 32, 0}},
             {m.pD_r, {81, 0, 0}},   {m.pD_p, {-51, 0, 0}},   {m.pP_p, {19, 0, 0}}};

  for (size_t i = 0; i < sizeof(pts) / sizeof(pts[0]); i++) {
    for (int k = 0; k < 3; k++) {
      cr_expect(near(pts[i].p[k], pts[i].mm[k] / 1000.0, 1e-14, 1e-18), "point %zu[%d] = %g", i, k,
                pts[i].p[k]);
    }
  }
  cr_expect_float_eq(m.gravity[2], -9.81, 1e-15);
  cr_expect_float_eq(m.gravity[0], 0.0, 1e-15);
  cr_expect_float_eq(m.vel_scale, 2.5, 1e-15);
  cr_expect_float_eq(m.stature, 1.741, 1e-15);
  cr_expect_float_eq(m.body_mass, 73.0, 1e-15);
}

Test(model, paper_angles) {
  aswModel m;
  loadPaper(&m);
  const double pi = 3.14159265358979323846;
  cr_expect(near(m.alpha_min[0], -pi / 2, 1e-15, 0), "alpha1 min %.17g", m.alpha_min[0]);
  cr_expect(near(m.alpha_max[0], 3 * pi / 4, 1e-15, 0), "alpha1 max %.17g", m.alpha_max[0]);
  for (int i = 0; i < ASW_NANGLE; i++) {
    cr_expect(near(m.alpha_min[i], kLimitDeg[i][0] * pi / 180, 1e-14, 1e-300), "alpha%d min",
              i + 1);
    cr_expect(near(m.alpha_max[i], kLimitDeg[i][1] * pi / 180, 1e-14, 1e-300), "alpha%d max",
              i + 1);
    cr_expect_float_eq(m.weight[i], kWeight[i], 1e-15, "alpha%d weight %g", i + 1, m.weight[i]);
  }
}

Test(model, paper_muscles_table2) {
  aswModel m;
  loadPaper(&m);
  for (int i = 0; i < 24; i++) {
    const aswMuscle* u = findLabel(&m, kTable2[i].label);
    cr_assert(u != NULL, "muscle %s missing", kTable2[i].label);
    cr_expect(near(u->l0, kTable2[i].l0 / 1000, 1e-14, 0), "%s l0 %g", u->label, u->l0);
    cr_expect(near(u->F0, kTable2[i].F0, 1e-14, 0), "%s F0 %g", u->label, u->F0);
    cr_expect_eq(u->body[0], kTable2[i].b0, "%s origin body %d", u->label, u->body[0]);
    cr_expect_eq(u->body[1], kTable2[i].b1, "%s insertion body %d", u->label, u->body[1]);
    const double* tp[2] = {kTable2[i].p0, kTable2[i].p1};
    for (int e = 0; e < 2; e++) {
      int b = u->body[e];
      double shift = b >= 0 ? kProximalX[b] : 0;  // trunk: global frame at O, no shift
      for (int k = 0; k < 3; k++) {
        double want = (tp[e][k] + (k == 0 ? shift : 0)) / 1000;
        cr_expect(near(u->point[e][k], want, 1e-13, 1e-17), "%s point[%d][%d] = %.17g, want %g",
                  u->label, e, k, u->point[e][k], want);
      }
    }
    cr_expect(u->name[0] != '\0' && u->group[0] != '\0', "%s name/group", u->label);
  }
  // Labels are unique and in number order; the groups the strength factors refer to.
  cr_expect_str_eq(m.mus[0].label, "1");
  cr_expect_str_eq(m.mus[8].label, "8bis");
  cr_expect_str_eq(m.mus[23].label, "22");
  cr_expect_str_eq(findLabel(&m, "8")->group, "elbow_flexor");
  cr_expect_str_eq(findLabel(&m, "10bis")->group, "elbow_extensor");
  cr_expect_str_eq(findLabel(&m, "21")->group, "forearm_rotator");
}

Test(model, paper_8bis_insertion_in_com_frame) {
  aswModel m;
  loadPaper(&m);
  const aswMuscle* u = findLabel(&m, "8bis");
  cr_assert(u != NULL);
  cr_expect_eq(u->body[1], ASW_HUMERUS);
  cr_expect(near(u->point[1][0], (252 - 140) / 1000.0, 1e-14, 0), "x %.17g", u->point[1][0]);
  cr_expect(near(u->point[1][1], 0.021, 1e-14, 0), "y %.17g", u->point[1][1]);
  cr_expect_float_eq(u->point[1][2], 0.0, 1e-18);
  // The origin is a trunk point: global frame relative to O, unchanged.
  cr_expect_eq(u->body[0], -1);
  cr_expect(near(u->point[0][1], -0.015, 1e-14, 0));
}

// Reference posture (arm hanging, all frames parallel): body x = -Z, y = Y, z = X globally,
// humerus CoM at (0, 0, -140) mm. The shoulder muscles' lengths then match the values of the
// reading of Table 2's frames (docs/model-file.md): coracobrachialis 210, supraspinatus 89,
// infraspinatus 108, trapezius 93 mm.
Test(model, paper_reference_lengths) {
  aswModel m;
  loadPaper(&m);

  const struct {
    const char* label;
    double mm;
  } want[] = {{"1", 210.1}, {"5", 89.3}, {"6", 108.2}, {"7", 93.0}};

  for (size_t i = 0; i < sizeof(want) / sizeof(want[0]); i++) {
    const aswMuscle* u = findLabel(&m, want[i].label);
    cr_assert(u && u->body[0] == -1 && u->body[1] == ASW_HUMERUS);
    const double* p = u->point[1];
    double g[3] = {p[2], p[1], -p[0] - 0.140};
    double d2 = 0;
    for (int k = 0; k < 3; k++)
      d2 += (g[k] - u->point[0][k]) * (g[k] - u->point[0][k]);
    double len = 1000 * sqrt(d2);
    cr_expect(fabs(len - want[i].mm) < 0.15, "muscle %s: %.2f mm, want %.1f", u->label, len,
              want[i].mm);
  }
}

//------------------------------------------------------------------------------------------------
// Malformed files

// One malformed model file: refused with the expected message, the model left untouched, and
// the same through asw_loadModelString with the caller's name in the messages.
static void badModel(const char* path, const char* name, const char* want) {
  aswModel m, before;
  memset(&m, 0xA5, sizeof(m));
  memcpy(&before, &m, sizeof(m));
  aswError err;
  aswStatus st = asw_loadModel(&m, path, &err);
  cr_expect(st < 0, "%s: loaded without error", name);
  cr_expect_eq(err.code, st, "%s: err.code %d, status %d", name, err.code, st);
  cr_expect(strstr(err.msg, want) != NULL, "%s:\n  message: %s\n  expected: %s", name, err.msg,
            want);
  cr_expect(memcmp(&m, &before, sizeof(m)) == 0, "%s: model written on failure", name);
  fixture_expectWhere(err.where, path, want, name);
  size_t n;
  char* body = fixture_readAll(path, &n);
  cr_assert(body != NULL);
  aswError err2;
  st = asw_loadModelString(&m, body, n, name, &err2);
  cr_expect(st < 0 && strstr(err2.msg, want) != NULL, "%s (string): %s", name, err2.msg);
  cr_expect(strncmp(err2.where, name, strlen(name)) == 0, "%s (string): where %s", name,
            err2.where);
  free(body);
}

Test(model, bad_corpus) {
  fixture_corpus("tests/engine/bad_models", 15, badModel);
}

static void redirectBoth(void) {
  cr_redirect_stdout();
  cr_redirect_stderr();
}

// Library code never prints, also for syntax errors (libfyaml's own output is captured).
Test(model, loader_is_silent, .init = redirectBoth) {
  const char* files[] = {"syntax_unclosed_flow.yaml", "duplicate_key.yaml", "empty.yaml",
                         "tab_indent.yaml",           "negative_mass.yaml", "deep_nesting.yaml"};
  for (size_t i = 0; i < sizeof(files) / sizeof(files[0]); i++) {
    char rel[256], path[512];
    snprintf(rel, sizeof(rel), "tests/engine/bad_models/%s", files[i]);
    fixture_path(path, sizeof(path), rel);
    aswModel m;
    aswError err;
    cr_expect(asw_loadModel(&m, path, &err) < 0, "%s", files[i]);
  }
  fflush(stdout);
  fflush(stderr);
  cr_expect_stdout_eq_str("");
  cr_expect_stderr_eq_str("");
}

Test(model, io_and_argument_errors) {
  aswModel m;
  aswError err;
  aswStatus st = asw_loadModel(&m, "/nonexistent/dir/model.yaml", &err);
  cr_expect_eq(st, ASW_ERR_IO);
  cr_expect(strstr(err.msg, "No such file") != NULL, "%s", err.msg);
  cr_expect_str_eq(err.where, "/nonexistent/dir/model.yaml");
  cr_expect_eq(asw_loadModel(NULL, "x.yaml", &err), ASW_ERR_INVALID);
  cr_expect_eq(asw_loadModel(&m, NULL, &err), ASW_ERR_INVALID);
  cr_expect_eq(asw_loadModelString(&m, NULL, 5, "x", &err), ASW_ERR_INVALID);
  cr_expect_eq(asw_loadModel(&m, "/nonexistent", NULL), ASW_ERR_IO, "err may be NULL");
  // A directory is not a model file.
  char dir[512];
  fixture_path(dir, sizeof(dir), "engine/models");
  cr_expect(asw_loadModel(&m, dir, &err) < 0);
}

//------------------------------------------------------------------------------------------------
// Strings, round trip, Eq. 5

Test(model, string_equals_file) {
  aswModel a, b;
  loadPaper(&a);
  char path[512];
  fixture_path(path, sizeof(path), "engine/models/paper.yaml");
  size_t len;
  char* text = fixture_readAll(path, &len);
  cr_assert(text != NULL);
  aswError err;
  cr_assert_eq(asw_loadModelString(&b, text, len, "mem.yaml", &err), ASW_OK, "%s", err.msg);
  free(text);
  cr_expect_str_eq(b.source, "mem.yaml");
  memcpy(b.source, a.source, sizeof(a.source));
  cr_expect(memcmp(&a, &b, sizeof(a)) == 0, "string and file loads differ");
}

// Write a model as a YAML file with CoM-frame points (muscle_point_origin: com).
static void emitModel(char* buf, size_t cap, const aswModel* m) {
  size_t n = 0;
#define OUT(...) n += (size_t)snprintf(buf + n, n < cap ? cap - n : 0, __VA_ARGS__)
#define V3(p)    aswu_toMm((p)[0]), aswu_toMm((p)[1]), aswu_toMm((p)[2])
  OUT("name: %s\nsubject: {stature_m: %.17g, body_mass_kg: %.17g}\n", m->name, m->stature,
      m->body_mass);
  OUT("gravity_m_s2: [%.17g, %.17g, %.17g]\nvelocity_scale_m_s: %.17g\n", m->gravity[0],
      m->gravity[1], m->gravity[2], m->vel_scale);
  OUT("muscle_point_origin: com\nbodies:\n");
  const char* pts[ASW_NBODY];
  char pbuf[ASW_NBODY][256];
  snprintf(pbuf[0], 256,
           "O: [%.17g, %.17g, %.17g], A: [%.17g, %.17g, %.17g], "
           "B: [%.17g, %.17g, %.17g]",
           V3(m->pO_h), V3(m->pA_h), V3(m->pB_h));
  snprintf(pbuf[1], 256, "B: [%.17g, %.17g, %.17g]", V3(m->pB_u));
  snprintf(pbuf[2], 256,
           "A: [%.17g, %.17g, %.17g], C: [%.17g, %.17g, %.17g], "
           "D: [%.17g, %.17g, %.17g]",
           V3(m->pA_r), V3(m->pC_r), V3(m->pD_r));
  snprintf(pbuf[3], 256, "D: [%.17g, %.17g, %.17g], P: [%.17g, %.17g, %.17g]", V3(m->pD_p),
           V3(m->pP_p));
  for (int b = 0; b < ASW_NBODY; b++) {
    pts[b] = pbuf[b];
    OUT("  %s:\n    mass_kg: %.17g\n    inertia_kgmm2: [%.17g, %.17g, %.17g]\n"
        "    points_mm: {%s}\n",
        asw_bodyName(b), m->mass[b], aswu_toKgmm2(m->inertia[b][0]), aswu_toKgmm2(m->inertia[b][1]),
        aswu_toKgmm2(m->inertia[b][2]), pts[b]);
  }
  OUT("angles:\n");
  for (int i = 0; i < ASW_NANGLE; i++) {
    OUT("  alpha%d: {min_deg: %.17g, max_deg: %.17g, weight: %.17g}\n", i + 1,
        aswu_toDeg(m->alpha_min[i]), aswu_toDeg(m->alpha_max[i]), m->weight[i]);
  }
  OUT("muscles:\n");
  for (int i = 0; i < m->nmus; i++) {
    const aswMuscle* u = &m->mus[i];
    OUT("  - {name: %s, label: \"%s\", group: %s, l0_mm: %.17g, F0_N: %.17g,\n", u->name, u->label,
        u->group, aswu_toMm(u->l0), u->F0);
    OUT("     origin: {body: %s, point_mm: [%.17g, %.17g, %.17g]},\n", asw_bodyName(u->body[0]),
        V3(u->point[0]));
    OUT("     insertion: {body: %s, point_mm: [%.17g, %.17g, %.17g]}}\n", asw_bodyName(u->body[1]),
        V3(u->point[1]));
  }
#undef V3
#undef OUT
  cr_assert(n < cap, "emit buffer too small");
}

Test(model, string_round_trip_com_frame) {
  aswModel a, b;
  loadPaper(&a);
  static char text[32768];
  emitModel(text, sizeof(text), &a);
  aswError err;
  cr_assert_eq(asw_loadModelString(&b, text, strlen(text), "emitted.yaml", &err), ASW_OK, "%s\n%s",
               err.msg, text);
  char why[256] = "";
  cr_expect(sameModel(&a, &b, 1e-12, why, sizeof(why)), "round trip: %s", why);
}

Test(model, name_in_messages) {
  const char* text = "name: x\nsubject: {stature_m: abc, body_mass_kg: 73}\n";
  aswModel m;
  aswError err;
  cr_expect(asw_loadModelString(&m, text, strlen(text), "inline.yaml", &err) < 0);
  cr_expect_str_eq(err.where, "inline.yaml:2:22");
  cr_expect(strstr(err.msg,
                   "inline.yaml:2:22: error: '/subject/stature_m': expected a number, "
                   "got 'abc'") != NULL,
            "%s", err.msg);
  // Every problem is listed, not only the first.
  cr_expect(strstr(err.msg, "missing required key 'bodies'") != NULL, "%s", err.msg);
  cr_expect(strstr(err.msg, "missing required key 'muscles'") != NULL, "%s", err.msg);
  // A NULL name gets a placeholder.
  cr_expect(asw_loadModelString(&m, text, strlen(text), NULL, &err) < 0);
  cr_expect(strncmp(err.where, "<string>:2:22", 13) == 0, "%s", err.where);
}

Test(model, muscle_force_from_eq5) {
  const char* mus =
      "  - name: test_muscle\n    label: \"1\"\n    group: shoulder\n    l0_mm: 170\n"
      "    mass_g: 150\n    pennation_deg: 10\n    fibre_length_mm: 120\n"
      "    density_g_cm3: 1.06\n    stress_N_mm2: 0.3\n"
      "    origin: {body: trunk, point_mm: [-30, 40, 15]}\n"
      "    insertion: {body: humerus, point_mm: [106, -24, -11]}\n";
  aswModel m;
  aswError err;
  cr_assert_eq(loadWithMuscles(&m, mus, &err), ASW_OK, "%s", err.msg);
  // In mm: volume = 150 g / 1.06 g/cm^3 = 141509.4 mm^3; pCSA = V cos(10 deg) / 120 mm.
  double vol_mm3 = 150.0 / 1.06 * 1000.0;
  double pcsa_mm2 = vol_mm3 * cos(10.0 * 3.14159265358979323846 / 180.0) / 120.0;
  double f0 = 0.3 * pcsa_mm2;
  cr_expect(near(m.mus[0].F0, f0, 1e-12, 0), "F0 = %.17g N, want %.17g", m.mus[0].F0, f0);
  cr_expect(fabs(m.mus[0].F0 - 348.4) < 0.1, "F0 = %g N", m.mus[0].F0);
}

Test(model, zero_muscles_and_com_points) {
  aswModel m;
  aswError err;
  cr_assert_eq(loadWithMuscles(&m, "  []\n", &err), ASW_OK, "%s", err.msg);
  cr_expect_eq(m.nmus, 0);
  // muscle_point_origin: com keeps the points as given.
  char text[8192];
  snprintf(text, sizeof(text), "%smuscles:\n%s", kBaseHead,
           "  - {name: a, label: \"1\", group: hand, l0_mm: 50, F0_N: 10,\n"
           "     origin: {body: ulna, point_mm: [1, 2, 3]}, insertion: {body: hand, point_mm: "
           "[4, 5, 6]}}\n");
  char* at = strstr(text, "proximal_joint");
  cr_assert(at);
  memcpy(at, "com           ", 14);
  cr_assert_eq(asw_loadModelString(&m, text, strlen(text), "com.yaml", &err), ASW_OK, "%s",
               err.msg);
  cr_expect(near(m.mus[0].point[0][0], 0.001, 1e-14, 0), "%g", m.mus[0].point[0][0]);
  cr_expect(near(m.mus[0].point[1][2], 0.006, 1e-14, 0), "%g", m.mus[0].point[1][2]);
}

//------------------------------------------------------------------------------------------------
// asw_checkModel

typedef void (*breakFn)(aswModel* m);

static void brMass(aswModel* m) {
  m->mass[ASW_ULNA] = 0;
}

static void brInertia(aswModel* m) {
  m->inertia[ASW_RADIUS][1] = -1e-3;
}

static void brTriangle(aswModel* m) {
  m->inertia[ASW_HAND][0] = 1e-3;
  m->inertia[ASW_HAND][1] = 1e-3;
  m->inertia[ASW_HAND][2] = 5e-3;
}

static void brLimits(aswModel* m) {
  m->alpha_min[3] = m->alpha_max[3];
}

static void brLimitNan(aswModel* m) {
  m->alpha_max[0] = (double)NAN;
}

static void brWeight(aswModel* m) {
  m->weight[6] = -0.1;
}

static void brL0(aswModel* m) {
  m->mus[5].l0 = 0;
}

static void brF0(aswModel* m) {
  m->mus[0].F0 = -1;
}

static void brF0Inf(aswModel* m) {
  m->mus[0].F0 = (double)INFINITY;
}

static void brBodyHigh(aswModel* m) {
  m->mus[2].body[1] = ASW_NBODY;
}

static void brBodyLow(aswModel* m) {
  m->mus[2].body[0] = -2;
}

static void brSameBody(aswModel* m) {
  m->mus[9].body[1] = m->mus[9].body[0];
}

static void brPointNan(aswModel* m) {
  m->mus[3].point[1][2] = (double)NAN;
}

static void brJointInf(aswModel* m) {
  m->pC_r[1] = (double)INFINITY;
}

static void brNmusHigh(aswModel* m) {
  m->nmus = ASW_MAXMUS + 1;
}

static void brNmusLow(aswModel* m) {
  m->nmus = -1;
}

static void brDupName(aswModel* m) {
  memcpy(m->mus[1].name, m->mus[0].name, 48);
}

static void brEmptyName(aswModel* m) {
  m->mus[4].name[0] = '\0';
}

static void brUnterminated(aswModel* m) {
  memset(m->mus[7].label, 'x', sizeof(m->mus[7].label));
}

static void brVelScale(aswModel* m) {
  m->vel_scale = 0;
}

static void brGravity(aswModel* m) {
  m->gravity[1] = (double)NAN;
}

static void brStature(aswModel* m) {
  m->stature = 0;
}

static void brBodyMass(aswModel* m) {
  m->body_mass = -73;
}

Test(model, check_model_failures) {
  static const struct {
    breakFn fn;
    aswStatus code;
    const char* msg;
  } cases[] = {
      {brMass, ASW_ERR_RANGE, "ulna: mass = 0 kg"},
      {brInertia, ASW_ERR_RANGE, "radius: inertia[1] = -0.001"},
      {brTriangle, ASW_ERR_RANGE, "hand: inertia = [0.001, 0.001, 0.005] kg*m^2 (each principal"},
      {brLimits, ASW_ERR_RANGE, "alpha4: limits"},
      {brLimitNan, ASW_ERR_RANGE, "alpha1: limits"},
      {brWeight, ASW_ERR_RANGE, "alpha7: weight = -0.1"},
      {brL0, ASW_ERR_RANGE, "muscle 5 'infraspinatus': l0 = 0 m"},
      {brF0, ASW_ERR_RANGE, "muscle 0 'coracobrachialis': F0 = -1 N"},
      {brF0Inf, ASW_ERR_RANGE, "F0 = inf N"},
      {brBodyHigh, ASW_ERR_RANGE, "muscle 2 'latissimus_dorsi': body[1] = 4"},
      {brBodyLow, ASW_ERR_RANGE, "body[0] = -2"},
      {brSameBody, ASW_ERR_INVALID, "origin and insertion are both on body 0 (humerus)"},
      {brPointNan, ASW_ERR_INVALID, "muscle 3 'pectoralis_major': point[1] is not finite"},
      {brJointInf, ASW_ERR_INVALID, "joint point radius C"},
      {brNmusHigh, ASW_ERR_RANGE, "nmus = 33"},
      {brNmusLow, ASW_ERR_RANGE, "nmus = -1"},
      {brDupName, ASW_ERR_INVALID, "muscle 1 'coracobrachialis': duplicate name (also muscle 0)"},
      {brEmptyName, ASW_ERR_INVALID, "muscle 4: empty name"},
      {brUnterminated, ASW_ERR_INVALID, "muscle 7: name, label or group not terminated"},
      {brVelScale, ASW_ERR_RANGE, "vel_scale = 0"},
      {brGravity, ASW_ERR_INVALID, "gravity"},
      {brStature, ASW_ERR_RANGE, "stature = 0 m"},
      {brBodyMass, ASW_ERR_RANGE, "body_mass = -73 kg"},
  };

  aswModel good;
  loadPaper(&good);
  aswError err;
  cr_assert_eq(asw_checkModel(&good, &err), ASW_OK, "%s", err.msg);
  for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
    aswModel m;
    memcpy(&m, &good, sizeof(m));
    cases[i].fn(&m);
    aswStatus st = asw_checkModel(&m, &err);
    cr_expect_eq(st, cases[i].code, "case %zu (%s): status %d", i, cases[i].msg, st);
    cr_expect_eq(err.code, st);
    cr_expect(strstr(err.msg, cases[i].msg) != NULL, "case %zu: '%s' does not contain '%s'", i,
              err.msg, cases[i].msg);
  }
  cr_expect_eq(asw_checkModel(NULL, &err), ASW_ERR_INVALID);
  cr_expect_eq(asw_checkModel(&good, NULL), ASW_OK);
}

// A model built in code (no loader) is checked the same way.
Test(model, check_model_built_in_code) {
  aswModel m;
  memset(&m, 0, sizeof(m));
  aswError err;
  cr_expect_eq(asw_checkModel(&m, &err), ASW_ERR_RANGE, "all-zero model must fail");
  cr_expect(strstr(err.msg, "humerus: mass = 0") != NULL, "%s", err.msg);
  loadPaper(&m);
  m.source[0] = '\0';
  cr_expect_eq(asw_checkModel(&m, &err), ASW_OK, "%s", err.msg);
}

//------------------------------------------------------------------------------------------------
// asw_scaleModel

Test(model, scale_round_trip) {
  aswModel a, b, c;
  loadPaper(&a);
  cr_assert_eq(asw_scaleModel(&b, &a, 1.853, 91.7), ASW_OK);
  cr_expect_float_eq(b.stature, 1.853, 0);
  cr_expect_float_eq(b.body_mass, 91.7, 0);
  char why[256] = "";
  cr_expect(!sameModel(&a, &b, 1e-6, why, sizeof(why)), "scaling changed nothing");
  cr_assert_eq(asw_scaleModel(&c, &b, a.stature, a.body_mass), ASW_OK);
  cr_expect(sameModel(&a, &c, 1e-12, why, sizeof(why)), "scale and back: %s", why);
}

Test(model, scale_laws) {
  aswModel p, a, b;
  loadPaper(&p);
  cr_assert_eq(asw_scaleModel(&a, &p, 1.1, 73.0), ASW_OK);
  cr_assert_eq(asw_scaleModel(&b, &a, 2.2, 73.0), ASW_OK);
  // Doubling stature at equal mass: lengths x2, inertias x4, masses x1, F0 x1/2, l0 x2.
  for (int k = 0; k < 3; k++) {
    cr_expect(near(b.pO_h[k], 2 * a.pO_h[k], 1e-14, 1e-300));
    cr_expect(near(b.pC_r[k], 2 * a.pC_r[k], 1e-14, 1e-300));
    cr_expect(near(b.pP_p[k], 2 * a.pP_p[k], 1e-14, 1e-300));
  }
  for (int i = 0; i < ASW_NBODY; i++) {
    cr_expect(near(b.mass[i], a.mass[i], 1e-14, 0));
    for (int k = 0; k < 3; k++)
      cr_expect(near(b.inertia[i][k], 4 * a.inertia[i][k], 1e-14, 0));
  }
  for (int i = 0; i < a.nmus; i++) {
    cr_expect(near(b.mus[i].l0, 2 * a.mus[i].l0, 1e-14, 0));
    cr_expect(near(b.mus[i].F0, 0.5 * a.mus[i].F0, 1e-14, 0));
    for (int k = 0; k < 3; k++) {
      cr_expect(near(b.mus[i].point[0][k], 2 * a.mus[i].point[0][k], 1e-14, 1e-300));
      cr_expect(near(b.mus[i].point[1][k], 2 * a.mus[i].point[1][k], 1e-14, 1e-300));
    }
  }
  // Doubling mass at equal stature: masses, inertias and F0 x2, lengths unchanged.
  cr_assert_eq(asw_scaleModel(&b, &p, p.stature, 2 * p.body_mass), ASW_OK);
  cr_expect(near(b.mass[ASW_HAND], 2 * p.mass[ASW_HAND], 1e-14, 0));
  cr_expect(near(b.inertia[ASW_HUMERUS][1], 2 * p.inertia[ASW_HUMERUS][1], 1e-14, 0));
  cr_expect(near(b.mus[3].F0, 2 * p.mus[3].F0, 1e-14, 0));
  cr_expect(near(b.mus[3].l0, p.mus[3].l0, 1e-14, 0));
  // Unchanged by scaling: angles, weights, gravity, velocity scale.
  cr_expect(near(b.alpha_max[0], p.alpha_max[0], 0, 0) && near(b.weight[4], p.weight[4], 0, 0));
  cr_expect(near(b.gravity[2], p.gravity[2], 0, 0) && near(b.vel_scale, p.vel_scale, 0, 0));
}

Test(model, scale_in_place_and_rejects) {
  aswModel p, q;
  loadPaper(&p);
  memcpy(&q, &p, sizeof(q));
  cr_assert_eq(asw_scaleModel(&q, &q, 1.60, 60.0), ASW_OK, "dst may equal src");
  cr_expect(near(q.pO_h[0], p.pO_h[0] * 1.60 / 1.741, 1e-14, 0));
  cr_expect(near(q.mass[0], p.mass[0] * 60.0 / 73.0, 1e-14, 0));

  const double bad[][2] = {{0.99, 73},        {2.31, 73},
                           {0, 73},           {-1.7, 73},
                           {(double)NAN, 73}, {1.7, 24.9},
                           {1.7, 250.1},      {1.7, (double)INFINITY},
                           {1.7, -70},        {(double)INFINITY, 70},
                           {1.7, (double)NAN}};
  for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
    memcpy(&q, &p, sizeof(q));
    cr_expect_eq(asw_scaleModel(&q, &p, bad[i][0], bad[i][1]), ASW_ERR_RANGE, "%g m, %g kg",
                 bad[i][0], bad[i][1]);
    cr_expect(memcmp(&q, &p, sizeof(q)) == 0, "dst written on failure");
  }
  // Edges of the range are accepted.
  cr_expect_eq(asw_scaleModel(&q, &p, 1.0, 25.0), ASW_OK);
  cr_expect_eq(asw_scaleModel(&q, &p, 2.3, 250.0), ASW_OK);
  cr_expect_eq(asw_scaleModel(NULL, &p, 1.7, 70), ASW_ERR_INVALID);
  cr_expect_eq(asw_scaleModel(&q, NULL, 1.7, 70), ASW_ERR_INVALID);
  // An invalid source model is refused.
  memcpy(&q, &p, sizeof(q));
  q.stature = 0;
  cr_expect_eq(asw_scaleModel(&q, &q, 1.7, 70), ASW_ERR_INVALID);
}

//------------------------------------------------------------------------------------------------
// error.c and units.c

Test(model, names_and_strings) {
  cr_expect_str_eq(asw_bodyName(ASW_HUMERUS), "humerus");
  cr_expect_str_eq(asw_bodyName(ASW_ULNA), "ulna");
  cr_expect_str_eq(asw_bodyName(ASW_RADIUS), "radius");
  cr_expect_str_eq(asw_bodyName(ASW_HAND), "hand");
  cr_expect_str_eq(asw_bodyName(-1), "trunk");
  cr_expect_str_eq(asw_bodyName(4), "unknown body");
  const char* joints[] = {"O", "B", "A", "C", "D", "knob"};
  for (int j = 0; j < ASW_NJOINT; j++)
    cr_expect_str_eq(asw_jointName(j), joints[j]);
  cr_expect_str_eq(asw_jointName(ASW_JOINT_KNOB), "knob");
  cr_expect_str_eq(asw_jointName(-1), "unknown joint");
  cr_expect_str_eq(asw_strerror(ASW_OK), "success");
  cr_expect_str_eq(asw_strerror(ASW_ERR_PARSE), "malformed input file");
  cr_expect_str_eq(asw_strerror(ASW_ERR_RANGE), "value out of the allowed range");
  cr_expect_str_eq(asw_strerror((aswStatus)-99), "unknown status");
  cr_expect_str_eq(asw_frameStatusName(ASW_FRAME_OK), "converged");
  cr_expect_str_eq(asw_frameStatusName(ASW_FRAME_OUT_OF_REACH), "knob out of reach");
  cr_expect_str_eq(asw_frameStatusName((aswFrameStatus)42), "unknown frame status");
  int a, b, c;
  char tail;
  cr_expect_eq(sscanf(asw_version(), "%d.%d.%d%c", &a, &b, &c, &tail), 3, "version '%s'",
               asw_version());
  cr_expect(asw_gitrev() != NULL && asw_gitrev()[0] != '\0');
}

Test(model, units) {
  cr_expect_float_eq(aswu_mm(252), 0.252, 1e-17);
  cr_expect_eq(aswu_mm(1000), 1.0);
  cr_expect_float_eq(aswu_deg(180), 3.14159265358979323846, 1e-15);
  cr_expect_float_eq(aswu_toDeg(aswu_deg(-37.5)), -37.5, 1e-13);
  cr_expect_float_eq(aswu_kgmm2(14592), 0.014592, 1e-18);
  cr_expect_float_eq(aswu_toKgmm2(aswu_kgmm2(2200)), 2200, 1e-10);
  cr_expect_float_eq(aswu_toMm(aswu_mm(-159)), -159, 1e-12);
  cr_expect_float_eq(aswu_g(150), 0.15, 1e-17);
  cr_expect_float_eq(aswu_gcm3(1.06), 1060, 1e-12);
  cr_expect_float_eq(aswu_Nmm2(0.3), 3e5, 1e-9);
  cr_expect_float_eq(aswu_toNmm2(aswu_Nmm2(0.25)), 0.25, 1e-15);
  cr_expect_float_eq(aswu_toG(aswu_g(3)), 3, 1e-15);
  cr_expect_float_eq(aswu_toGcm3(aswu_gcm3(1.1)), 1.1, 1e-15);
  const char* names[] = {"mm",  "deg",   "kg", "kg*mm^2", "N",      "N*m",
                         "m/s", "m/s^2", "g",  "g/cm^3",  "N/mm^2", "-"};
  for (size_t i = 0; i < sizeof(names) / sizeof(names[0]); i++) {
    const aswuUnit* u = aswu_find(names[i]);
    cr_expect(u != NULL, "unit '%s' missing", names[i]);
    if (u) cr_expect_str_eq(u->name, names[i]);
  }
  cr_expect(aswu_find("furlong") == NULL);
  cr_expect(aswu_find(NULL) == NULL);
  const aswuUnit* u = aswu_find("kg*mm^2");
  cr_expect_float_eq(aswu_toSI(1e6, u), 1.0, 1e-15);
  cr_expect_str_eq(u->si, "kg*m^2");
  int n;
  const aswuUnit* t = aswu_table(&n);
  cr_expect(n >= 12 && t == aswu_find(t[0].name));
  for (int i = 0; i < n; i++) {
    cr_expect(t[i].mul > 0 && t[i].div > 0 && t[i].si && t[i].desc, "unit %d", i);
  }
}

//------------------------------------------------------------------------------------------------
// yschema on its own (a schema unlike the model's)

static const char* const kColours[] = {"red", "green", "blue", NULL};
static const ysKey kItemKeys[] = {{.name = "name", .type = YS_STRING, .flags = YS_REQUIRED},
                                  {.name = "count",
                                   .type = YS_INTEGER,
                                   .flags = YS_REQUIRED | YS_MIN | YS_MAX,
                                   .min = 1,
                                   .max = 10},
                                  {.name = "enabled", .type = YS_BOOL},
                                  {.name = "colour", .type = YS_ENUM, .values = kColours},
                                  {0}};
static const ysKey kItem = {.name = "item", .type = YS_MAP, .keys = kItemKeys};
static const ysKey kScore = {.name = "score",
                             .type = YS_NUMBER,
                             .flags = YS_MIN | YS_MAX_EXCL,
                             .min = 0,
                             .max = 1,
                             .unit = "-"};
static const ysKey kTestKeys[] = {
    {.name = "items", .type = YS_SEQ, .flags = YS_REQUIRED | YS_MIN, .min = 1, .item = &kItem},
    {.name = "scores", .type = YS_MAP, .flags = YS_ANYKEYS, .item = &kScore},
    {.name = "speed_m_s", .type = YS_NUMBER, .flags = YS_MIN_EXCL, .min = 0, .unit = "m/s"},
    {.name = "free", .type = YS_ANY},
    {0}};
static const ysKey kTestRoot = {.name = "test", .type = YS_MAP, .keys = kTestKeys};

static int validateText(const char* text, char* out, size_t cap, aswError* err) {
  ysCtx c;
  ys_init(&c, "t.yaml", out, cap, YS_OPT_SOURCE);
  if (ys_parseString(&c, text, strlen(text)) == ASW_OK) {
    ys_validate(&c, ys_root(&c), &kTestRoot, "");
  }
  int n = ys_errorCount(&c);
  ys_toError(&c, err);
  ys_close(&c);
  ys_close(&c);  // twice is harmless
  return n;
}

Test(model, yschema_reports_everything) {
  const char* text =
      "items:\n"
      "  - {name: a, count: 3, enabled: true, colour: red}\n"
      "  - {name: b, count: 1.5, enabled: yes, colour: gren}\n"
      "  - {name: c, count: 11, colours: blue}\n"
      "scores: {x: 0.5, y: 1, z: nope}\n"
      "speed_m_s: 0\n"
      "free: {anything: [1, 2, {x: y}]}\n";
  char out[4096];
  aswError err;
  int n = validateText(text, out, sizeof(out), &err);
  cr_expect_eq(n, 8, "errors: %d\n%s", n, out);
  const char* want[] = {
      "t.yaml:3:22: error: item 'b': '/items/1/count': expected an integer, got '1.5'",
      "t.yaml:3:36: error: item 'b': '/items/1/enabled': expected true or false, got 'yes'",
      "item 'b': '/items/1/colour' = 'gren' is not one of: red, green, blue",
      "blue (did you mean 'green'?)",
      "t.yaml:4:22: error: item 'c': '/items/2/count' = 11 out of range (must be >= 1 and <= 10)",
      "item 'c': '/items/2': unknown key 'colours' (did you mean 'colour'?)",
      "t.yaml:5:21: error: '/scores/y' = 1 out of range (must be >= 0 and < 1)",
      "'/scores/z': expected a number, got 'nope'",
  };
  for (size_t i = 0; i < sizeof(want) / sizeof(want[0]); i++) {
    cr_expect(strstr(out, want[i]) != NULL, "missing: %s\nreport:\n%s", want[i], out);
  }
  cr_expect(strstr(out, "'/speed_m_s' = 0 m/s out of range (must be > 0)") != NULL, "%s", out);
  // YS_OPT_SOURCE: the source line and a caret under the column.
  cr_expect(strstr(out, "  scores: {x: 0.5, y: 1, z: nope}\n                      ^\n") != NULL,
            "%s", out);
  cr_expect_eq(err.code, ASW_ERR_INVALID);
  cr_expect_str_eq(err.where, "t.yaml:3:22");
}

Test(model, yschema_message_limits) {
  // 40 bad items: the caller buffer keeps 30 messages, the error record what fits.
  char text[8192];
  size_t n = (size_t)snprintf(text, sizeof(text), "items:\n");
  for (int i = 0; i < 40; i++) {
    n += (size_t)snprintf(text + n, sizeof(text) - n, "  - {name: n%d, count: 0}\n", i);
  }
  char out[16384];
  aswError err;
  int ne = validateText(text, out, sizeof(out), &err);
  cr_expect_eq(ne, 40);
  cr_expect(strstr(out, "too many errors") != NULL);
  cr_expect(strstr(err.msg, "more errors)") != NULL, "%s", err.msg);
  cr_expect(strlen(err.msg) < sizeof(err.msg));
  cr_expect_eq(err.code, ASW_ERR_RANGE);
  // A tiny caller buffer is truncated, never overrun.
  char tiny[16];
  memset(tiny, 'Z', sizeof(tiny));
  validateText(text, tiny, 10, &err);
  cr_expect_eq(strlen(tiny), 9u);
  cr_expect_eq(tiny[10], 'Z');
  // No buffer at all.
  cr_expect_eq(validateText(text, NULL, 0, &err), 40);
}

Test(model, yschema_numbers_and_helpers) {
  double v;
  cr_expect_eq(ys_parseNumber("1e3", 3, &v), 1);
  cr_expect_float_eq(v, 1000.0, 0);
  cr_expect(ys_parseNumber(".5", 2, &v) == 1 && v == 0.5);
  cr_expect(ys_parseNumber("5.", 2, &v) == 1 && v == 5.0);
  cr_expect(ys_parseNumber("-2.385E-2", 9, &v) == 1 && v == -0.02385);
  cr_expect(ys_parseNumber("+7", 2, &v) == 1 && v == 7.0);
  cr_expect_eq(ys_parseNumber("1e", 2, &v), 0);
  cr_expect_eq(ys_parseNumber("0x10", 4, &v), 0);
  cr_expect_eq(ys_parseNumber("1_000", 5, &v), 0);
  cr_expect_eq(ys_parseNumber("nan", 3, &v), 0);
  cr_expect_eq(ys_parseNumber("inf", 3, &v), 0);
  cr_expect_eq(ys_parseNumber("", 0, &v), 0);
  cr_expect_eq(ys_parseNumber(".", 1, &v), 0);
  cr_expect_eq(ys_parseNumber(".nan", 4, &v), -1);
  cr_expect_eq(ys_parseNumber("-.inf", 5, &v), -1);
  cr_expect_eq(ys_parseNumber("1e400", 5, &v), -1);
  cr_expect_eq(ys_parseNumber("12abc", 2, &v), 1, "only n bytes are read");
  cr_expect_eq(v, 12.0);

  cr_expect_eq(ys_editDistance("kitten", "sitting"), 3);
  cr_expect_eq(ys_editDistance("", "abc"), 3);
  const char* names[] = {"mass_kg", "inertia_kgmm2", "points_mm"};
  cr_expect_str_eq(ys_suggest("mass", names, 3), "mass_kg");
  cr_expect_str_eq(ys_suggest("inertia", names, 3), "inertia_kgmm2");
  cr_expect_str_eq(ys_suggest("point_mm", names, 3), "points_mm");
  cr_expect(ys_suggest("colour", names, 3) == NULL);

  const char* text = "a: 3\nb: true\nc: hello\nd: [1, 2, 3]\ne: green\nf: ~\n";
  ysCtx c;
  ys_init(&c, NULL, NULL, 0, 0);
  cr_assert_eq(ys_parseString(&c, text, strlen(text)), ASW_OK);
  struct fy_node* r = ys_root(&c);
  cr_expect_eq(ys_integer(r, "a", -1), 3);
  cr_expect_eq(ys_integer(r, "c", -1), -1);
  cr_expect_eq(ys_bool(r, "b", false), true);
  char s[4];
  cr_expect_eq(ys_string(s, sizeof(s), r, "c"), 5);
  cr_expect_str_eq(s, "hel");
  cr_expect_eq(ys_string(s, sizeof(s), r, "zz"), -1);
  double d[3];
  cr_expect(ys_vec3(d, r, "d") && d[2] == 3.0);
  cr_expect(!ys_vec3(d, r, "c"));
  cr_expect_eq(ys_enum(r, "e", kColours, -1), 1);
  cr_expect_eq(ys_enum(r, "c", kColours, -1), -1);
  cr_expect(ys_has(r, "a") && !ys_has(r, "f") && !ys_has(r, "nothing"));
  cr_expect_eq(ys_count(ys_get(r, "d")), 3);
  cr_expect_eq(ys_count(ys_get(r, "a")), 0);
  cr_expect(ys_item(ys_get(r, "a"), 0) == NULL);
  cr_expect(ys_get(NULL, "a") == NULL);
  cr_expect_float_eq(ys_number(r, "a", 0), 3.0, 0);
  cr_expect_float_eq(ys_number(r, "c", -2.5), -2.5, 0);
  ys_close(&c);

  // One input per context.
  ys_init(&c, "twice", NULL, 0, 0);
  cr_expect_eq(ys_parseString(&c, text, strlen(text)), ASW_OK);
  cr_expect_eq(ys_parseString(&c, text, strlen(text)), ASW_ERR_INTERNAL);
  ys_close(&c);

  // Name placeholder, report without a node.
  aswError err;
  ys_init(&c, NULL, NULL, 0, 0);
  ys_reportAt(&c, ASW_ERR_RANGE, 0, 0, "plain %d", 7);
  ys_toError(&c, &err);
  ys_close(&c);
  cr_expect_str_eq(err.msg, "<input>: error: plain 7");
  cr_expect_str_eq(err.where, "<input>");
  cr_expect_eq(err.code, ASW_ERR_RANGE);
}

// Explicit keys are refused before libfyaml parses (yschema.c: libfyaml 0.7.12 frees a saved key
// twice on "? g:<TAB>:"), at the '?' and with the fix in the message; a '?' inside comments,
// quoted scalars, block-scalar bodies or plain scalars is not an indicator and passes.
Test(model, yschema_screens_explicit_keys) {
  static const struct {
    const char* text;
    const char* where;  // NULL: must parse
  } kCases[] = {
      {"? g:\t:", "t.yaml:1:1: error: explicit mapping keys ('? key') are not supported"},
      {"# Three cases\n? - n: a\nn: t\n", "t.yaml:2:1: error:"},
      {"a:\n  ? g:\t:\n", "t.yaml:2:3: error:"},
      {"a: [x, ? y]\n", "t.yaml:1:8: error:"},
      {"a: {p: 1, ? q}\n", "t.yaml:1:11: error:"},
      {"a: 1\n- ?\n", "t.yaml:2:3: error:"},
      {"a: &x ? b\n", "t.yaml:1:7: error:"},
      {"_ \"1:\n\n? -ss:\n", "t.yaml:3:1: error:"},  // the '"' is inside a plain scalar
      {"a: 'x ? y'\nb: \"p ? \\\" ? q\"\n? c\n", "t.yaml:3:1: error:"},
      {"a: is it ok ? yes\nc: it's ? so\nd:\n  - x ? y\ne: [p ? q, r]\n", NULL},
      {"a: 'x ? y'  # a comment ? here\nb: \"p ? \\\" ? q\"\nc: what? yes\nd: ok?\n", NULL},
      {"d: >-\n  line one ? two\n\n  ? three\ne: |2\n   ? four\nf:\n  - |\n    ? five\n  - x\n",
       NULL},
      {"g: 'it''s ? quoted'\nh: \"multi\n  line ? here\"\n", NULL},
  };

  for (size_t k = 0; k < sizeof(kCases) / sizeof(kCases[0]); k++) {
    char out[1024];
    ysCtx c;
    ys_init(&c, "t.yaml", out, sizeof(out), 0);
    aswStatus st = ys_parseString(&c, kCases[k].text, strlen(kCases[k].text));
    if (kCases[k].where) {
      cr_expect_eq(st, ASW_ERR_PARSE, "case %zu accepted", k);
      cr_expect(strstr(out, kCases[k].where) != NULL, "case %zu: '%s'", k, out);
    } else {
      cr_expect_eq(st, ASW_OK, "case %zu refused: '%s'", k, out);
    }
    ys_close(&c);
  }
}
