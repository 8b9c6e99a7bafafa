// fixtures_core.c: the fixtures that do not use Criterion (fixtures.h); the benchmark compiles
// this file in (tests/bench/bench_common.c).
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fixtures.h"

static void set3(aswNum v[3], double x, double y, double z) {
  v[0] = x * 1e-3;
  v[1] = y * 1e-3;
  v[2] = z * 1e-3;
}

void fixture_paperKinematics(aswModel* m) {
  memset(m, 0, sizeof(*m));
  snprintf(m->name, sizeof(m->name), "paper-fixture");
  // Table 4: humerus, ulna, radius, hand (body order of the engine).
  const double mass[4] = {1.89, 0.752, 0.498, 0.81};
  const double I[4][3] = {
      {1890, 14592, 14592}, {300, 4170, 4170}, {540, 3122, 3122}, {2200, 3769, 3769}};
  for (int k = 0; k < 4; k++) {
    m->mass[k] = mass[k];
    for (int i = 0; i < 3; i++)
      m->inertia[k][i] = I[k][i] * 1e-6;
  }
  // Table 3 (mm, CoM frames).
  set3(m->pO_h, -140, 0, 0);
  set3(m->pA_h, 140, -16, 0);
  set3(m->pB_h, 140, 16, 0);
  set3(m->pB_u, -78, 0, 0);
  set3(m->pA_r, -159, 0, 0);
  set3(m->pC_r, 71, 32, 0);
  set3(m->pD_r, 81, 0, 0);
  set3(m->pD_p, -51, 0, 0);
  set3(m->pP_p, 19, 0, 0);
  // Table 1 (deg) and the weights of Section 2.2.
  const double lo[9] = {-90, -80, -100, -140, -140, 0, -180, -80, -25};
  const double hi[9] = {135, 45, 25, 0, 0, 15, 0, 80, 50};
  const double w[9] = {0.7, 0.8, 0.7, 0.7, 0.7, 0.8, 1.0, 1.0, 0.8};
  for (int i = 0; i < 9; i++) {
    m->alpha_min[i] = lo[i] * M_PI / 180;
    m->alpha_max[i] = hi[i] * M_PI / 180;
    m->weight[i] = w[i];
  }
  m->gravity[2] = -9.81;
  m->vel_scale = 2.5;
  m->stature = 1.741;
  m->body_mass = 73.0;
}

double fixture_rand(unsigned long long* s) {
  unsigned long long x = *s;
  x ^= x >> 12;
  x ^= x << 25;
  x ^= x >> 27;
  *s = x;
  return (double)((x * 2685821657736338717ULL) >> 11) * (1.0 / 9007199254740992.0);
}

void fixture_randomPose(aswPose* p, unsigned long long* s) {
  // R_h = Ry(-a1) Rx(a3) Rz(a2) R0 with the angles of docs/model.md §5 (a2: internal rotation).
  const double d = M_PI / 180;
  double a1 = (-20 + 100 * fixture_rand(s)) * d, a2 = (-60 + 90 * fixture_rand(s)) * d;
  double a3 = (-60 + 70 * fixture_rand(s)) * d;
  double c1 = cos(-a1), s1 = sin(-a1), c3 = cos(a3), s3 = sin(a3), c2 = cos(a2), s2 = sin(a2);
  double Ry[9] = {c1, 0, s1, 0, 1, 0, -s1, 0, c1};
  double Rx[9] = {1, 0, 0, 0, c3, -s3, 0, s3, c3};
  double Rz[9] = {c2, -s2, 0, s2, c2, 0, 0, 0, 1};
  double T[9], Q[9];
  const double R0[9] = {0, 0, 1, 0, 1, 0, -1, 0, 0};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      T[3 * i + j] = 0;
      for (int k = 0; k < 3; k++)
        T[3 * i + j] += Ry[3 * i + k] * Rx[3 * k + j];
    }
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      Q[3 * i + j] = 0;
      for (int k = 0; k < 3; k++)
        Q[3 * i + j] += T[3 * i + k] * Rz[3 * k + j];
    }
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      p->Rh[3 * i + j] = 0;
      for (int k = 0; k < 3; k++)
        p->Rh[3 * i + j] += Q[3 * i + k] * R0[3 * k + j];
    }
  p->elbow = (-130 + 120 * fixture_rand(s)) * d;
  p->pronation = (-170 + 160 * fixture_rand(s)) * d;
  p->wrist[0] = (-60 + 120 * fixture_rand(s)) * d;
  p->wrist[1] = (-20 + 60 * fixture_rand(s)) * d;
}

const char* fixture_root(void) {
  const char* r = getenv("ASW_ROOT");
  return r && *r ? r : ".";
}

void fixture_path(char* out, size_t cap, const char* rel) {
  snprintf(out, cap, "%s/%s", fixture_root(), rel);
}

const char* fixture_modelsDir(void) {
  static char dir[2048];
  fixture_path(dir, sizeof(dir), "engine/models");
  return dir;
}

char* fixture_readAll(const char* path, size_t* len) {
  FILE* f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 1 << 16, n = 0;
  char* buf = malloc(cap);
  size_t got;
  while (buf && (got = fread(buf + n, 1, cap - n, f)) > 0) {
    n += got;
    if (n == cap) {
      char* nb = realloc(buf, cap *= 2);
      if (!nb) free(buf);
      buf = nb;
    }
  }
  fclose(f);
  if (buf) buf[n] = '\0';  // n < cap: the buffer grows when full
  *len = n;
  return buf;
}
