// test_geom.c: tests of geometry/aswg.h (envelopes, meshes, clearance), calling only the C API.
//
// Reference values are independent of CGAL: hand-computed distances to a box, brute-force
// half-space and ray-parity tests written here, and sampled bounds on segment distances.
#include <criterion/criterion.h>
#include <dirent.h>
#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "aswg.h"
#include "rng.h"

//------------------------------------------------------------------------------------------------
// Helpers: random numbers, vectors, temporary directory

static const double kPi = 3.14159265358979323846;
#define NAN_D ((double)NAN)  // NAN is a float constant

// n points uniform in the ball of the given centre and radius (n x 3).
static double* ballPoints(Rng* r, size_t n, const double c[3], double radius) {
  double* p = malloc(3 * n * sizeof(double));
  cr_assert_not_null(p);
  for (size_t i = 0; i < n;) {
    double x = rngRange(r, -1, 1), y = rngRange(r, -1, 1), z = rngRange(r, -1, 1);
    if (x * x + y * y + z * z > 1) continue;
    p[3 * i] = c[0] + radius * x;
    p[3 * i + 1] = c[1] + radius * y;
    p[3 * i + 2] = c[2] + radius * z;
    i++;
  }
  return p;
}

static void sub3(double r[3], const double a[3], const double b[3]) {
  r[0] = a[0] - b[0];
  r[1] = a[1] - b[1];
  r[2] = a[2] - b[2];
}

static double dot3(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(double r[3], const double a[3], const double b[3]) {
  r[0] = a[1] * b[2] - a[2] * b[1];
  r[1] = a[2] * b[0] - a[0] * b[2];
  r[2] = a[0] * b[1] - a[1] * b[0];
}

static double dist3(const double a[3], const double b[3]) {
  double d[3];
  sub3(d, a, b);
  return sqrt(dot3(d, d));
}

// Distance from p to segment a-b.
static double pointSegment(const double p[3], const double a[3], const double b[3]) {
  double ab[3], ap[3], q[3];
  sub3(ab, b, a);
  sub3(ap, p, a);
  double l2 = dot3(ab, ab), t = l2 > 0 ? dot3(ap, ab) / l2 : 0;
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  for (int k = 0; k < 3; k++)
    q[k] = a[k] + t * ab[k];
  return dist3(p, q);
}

// Distance from p to triangle abc: projection onto the plane when it falls inside (barycentric
// coordinates), else the nearest edge. (A formulation different from the library's.)
static double pointTriangle(const double p[3], const double a[3], const double b[3],
                            const double c[3]) {
  double e1[3], e2[3], n[3], ap[3];
  sub3(e1, b, a);
  sub3(e2, c, a);
  cross3(n, e1, e2);
  sub3(ap, p, a);
  double nn = dot3(n, n), h = dot3(ap, n) / nn;
  double q[3] = {p[0] - h * n[0], p[1] - h * n[1], p[2] - h * n[2]};
  double aq[3], t1[3], t2[3];
  sub3(aq, q, a);
  cross3(t1, aq, e2);
  cross3(t2, e1, aq);
  double u = dot3(t1, n) / nn, v = dot3(t2, n) / nn;
  if (u >= 0 && v >= 0 && u + v <= 1) return fabs(h) * sqrt(nn);
  double d = pointSegment(p, a, b), d2 = pointSegment(p, b, c), d3 = pointSegment(p, c, a);
  return fmin(d, fmin(d2, d3));
}

// Temporary directory per test (each Criterion test runs in its own process).
static char g_dir[64];

static void tmpSetup(void) {
  snprintf(g_dir, sizeof(g_dir), "/tmp/aswg_test_XXXXXX");
  cr_assert_not_null(mkdtemp(g_dir));
}

static void tmpTeardown(void) {
  DIR* d = opendir(g_dir);
  if (!d) return;
  struct dirent* de;
  char path[512];
  while ((de = readdir(d)) != NULL) {
    if (strcmp(de->d_name, ".") == 0 || strcmp(de->d_name, "..") == 0) continue;
    snprintf(path, sizeof(path), "%s/%s", g_dir, de->d_name);
    unlink(path);
  }
  closedir(d);
  rmdir(g_dir);
}

static void tmpPath(char* out, size_t size, const char* name) {
  snprintf(out, size, "%s/%s", g_dir, name);
}

static void writeText(const char* path, const char* text) {
  FILE* f = fopen(path, "wb");
  cr_assert_not_null(f, "cannot create %s", path);
  fputs(text, f);
  cr_assert_eq(fclose(f), 0);
}

static int fileExists(const char* path) {
  return access(path, F_OK) == 0;
}

//------------------------------------------------------------------------------------------------
// Helpers: the test box (dyadic coordinates, so contact cases are exact in double)

static const double kLo[3] = {0.125, -0.25, 0.0625}, kHi[3] = {0.5, 0.125, 0.25};

// Box corner i: bit 0 selects x, bit 1 y, bit 2 z (0 = lo, 1 = hi).
static void boxCorner(double p[3], int i, const double lo[3], const double hi[3]) {
  for (int k = 0; k < 3; k++)
    p[k] = (i >> k) & 1 ? hi[k] : lo[k];
}

// The six faces as corner quads, counterclockwise seen from outside.
static const int kBoxQuads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                    {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};

static void boxTriangles(int tris[36]) {
  for (int f = 0; f < 6; f++) {
    const int* q = kBoxQuads[f];
    int t[6] = {q[0], q[1], q[2], q[0], q[2], q[3]};
    memcpy(tris + 6 * f, t, sizeof(t));
  }
}

static aswgMesh* makeBox(const double lo[3], const double hi[3]) {
  double v[24];
  int t[36];
  for (int i = 0; i < 8; i++)
    boxCorner(v + 3 * i, i, lo, hi);
  boxTriangles(t);
  aswgMesh* m = NULL;
  aswError err;
  cr_assert_eq(aswg_meshFromTriangles(&m, v, 8, t, 12, &err), ASW_OK, "%s", err.msg);
  return m;
}

// Capsule cases against the box [kLo, kHi]: segment, radius, distance computed by hand.
typedef struct {
  const char* what;
  double a[3], b[3], r, expect;
} CapsuleCase;

static const CapsuleCase kCases[] = {
    {"parallel above the top face", {0.2, -0.1, 0.35}, {0.4, 0.0, 0.35}, 0.01, 0.1 - 0.01},
    {"oblique above the top face (end point nearest)",
     {0.2, -0.1, 0.30},
     {0.4, 0.05, 0.45},
     0.01,
     0.05 - 0.01},
    {"over the top face, end points far beyond the box",
     {-0.4, -0.05, 0.32},
     {1.0, -0.05, 0.32},
     0.02,
     0.07 - 0.02},
    {"beside the +y+z edge, parallel to it", {0.2, 0.155, 0.29}, {0.4, 0.155, 0.29}, 0.0, 0.05},
    {"oblique past the +y+z edge (interior point nearest)",
     {0.2, 0.175, 0.45},
     {0.3, 0.325, 0.30},
     0.015,
     0.25 / 1.4142135623730951 - 0.015},
    {"near the +x+y+z corner",
     {0.5 + 0.08, 0.125 - 0.02, 0.25 + 0.03},
     {0.5 - 0.02, 0.125 + 0.08, 0.25 + 0.03},
     0.005,
     0.03 * 1.7320508075688772 - 0.005},
    {"beside the +x face, oblique", {0.6, -0.1, 0.1}, {0.6, 0.0, 0.2}, 0.03, 0.1 - 0.03},
    {"a ball above the top face", {0.3, -0.05, 0.4}, {0.3, -0.05, 0.4}, 0.05, 0.15 - 0.05},
    {"crossing the top face", {0.3, -0.05, 0.4}, {0.3, -0.05, 0.1}, 0.02, -0.02},
    {"inside the box wall region, within radius",
     {0.3, -0.05, 0.27},
     {0.35, -0.05, 0.27},
     0.05,
     0.02 - 0.05},
};

static const size_t kNumCases = sizeof(kCases) / sizeof(kCases[0]);

//------------------------------------------------------------------------------------------------
// Provenance

Test(geom, cgal_version) {
  const char* v = aswg_cgalVersion();
  cr_assert_not_null(v);
  cr_assert(v[0] >= '4' && v[0] <= '9' && v[1] == '.', "CGAL version '%s'", v);
}

//------------------------------------------------------------------------------------------------
// Convex hull

Test(geom, hull_cube_volume) {
  double unit[24], box[24 + 30];
  const double lo[3] = {0.1, -0.2, 0.05}, hi[3] = {0.4, 0.1, 0.35};
  for (int i = 0; i < 8; i++) {
    const double z[3] = {0, 0, 0}, one[3] = {1, 1, 1};
    boxCorner(unit + 3 * i, i, z, one);
    boxCorner(box + 3 * i, i, lo, hi);
  }
  // Interior points do not change a hull.
  Rng r = {11};
  for (int i = 8; i < 18; i++) {
    for (int k = 0; k < 3; k++)
      box[3 * i + k] = rngRange(&r, lo[k], hi[k]);
  }
  aswgEnvelope* e = NULL;
  aswError err;
  cr_assert_eq(aswg_envelopeBuild(&e, unit, 8, ASWG_HULL, 0, &err), ASW_OK, "%s", err.msg);
  cr_assert_float_eq(aswg_envelopeVolume(e), 1.0, 1e-12);
  cr_assert_eq(aswg_envelopeVertexCount(e), 8);
  cr_assert_eq(aswg_envelopeFaceCount(e), 12);
  cr_assert_eq(aswg_envelopeKind(e), ASWG_HULL);
  cr_assert_eq(aswg_envelopeIsManifold(e), 1);
  // Signed distance: -0.5 at the centre, +1 at 1 m beyond a face.
  const double c[3] = {0.5, 0.5, 0.5}, out[3] = {2.0, 0.5, 0.5};
  cr_assert_float_eq(aswg_envelopeDistance(e, c, NULL), -0.5, 1e-12);
  cr_assert_float_eq(aswg_envelopeDistance(e, out, NULL), 1.0, 1e-12);
  aswg_envelopeFree(e);

  cr_assert_eq(aswg_envelopeBuild(&e, box, 18, ASWG_HULL, 0, &err), ASW_OK, "%s", err.msg);
  cr_assert_float_eq(aswg_envelopeVolume(e), 0.027, 1e-12);
  cr_assert_eq(aswg_envelopeVertexCount(e), 8);
  double blo[3], bhi[3];
  aswg_envelopeBounds(e, blo, bhi);
  for (int k = 0; k < 3; k++) {
    cr_assert_eq(blo[k], lo[k]);
    cr_assert_eq(bhi[k], hi[k]);
  }
  // Corners and face points are on the boundary, hence inside; a point just beyond is not.
  cr_assert_eq(aswg_envelopeInside(e, box), 1);
  const double face[3] = {0.4, 0.0, 0.2}, beyond[3] = {0.4 + 1e-12, 0.0, 0.2};
  cr_assert_eq(aswg_envelopeInside(e, face), 1);
  cr_assert_eq(aswg_envelopeInside(e, beyond), 0);
  aswg_envelopeFree(e);
}

// Hull faces as explicit planes (outward normal n, point o), from the copied surface.
typedef struct {
  double n[3], o[3];
} PlaneT;

// The largest signed distance of x to the n planes (> 0: in front of one); *nearest the smallest
// distance to any of them.
static double planeSide(const PlaneT* pl, size_t n, const double x[3], double* nearest) {
  double maxs = -HUGE_VAL, mins = HUGE_VAL;
  for (size_t k = 0; k < n; k++) {
    double d[3];
    sub3(d, x, pl[k].o);
    double s = dot3(pl[k].n, d);
    maxs = fmax(maxs, s);
    mins = fmin(mins, fabs(s));
  }
  *nearest = mins;
  return maxs;
}

Test(geom, hull_inside_matches_halfspaces) {
  enum { N = 2000, NQ = 10000 };

  Rng r = {20240917};
  const double c[3] = {0.31, -0.12, 0.05};
  double* p = ballPoints(&r, N, c, 0.45);
  aswgEnvelope* e = NULL;
  aswError err;
  cr_assert_eq(aswg_envelopeBuild(&e, p, N, ASWG_HULL, 0, &err), ASW_OK, "%s", err.msg);
  for (size_t i = 0; i < N; i++) {
    cr_assert_eq(aswg_envelopeInside(e, p + 3 * i), 1, "sample %zu outside its own hull", i);
  }
  // The faces must be supporting planes of the sample: every point behind every face.
  size_t nv = aswg_envelopeVertexCount(e), nf = aswg_envelopeFaceCount(e);
  double* v = malloc(3 * nv * sizeof(double));
  int* f = malloc(3 * nf * sizeof(int));
  PlaneT* pl = malloc(nf * sizeof(PlaneT));
  aswg_envelopeVertices(e, v);
  aswg_envelopeFaces(e, f);
  cr_assert_eq(nf, 2 * nv - 4, "a triangulated convex polyhedron has 2V - 4 faces");
  for (size_t k = 0; k < nf; k++) {
    const double *a = v + 3 * f[3 * k], *b = v + 3 * f[3 * k + 1], *cc = v + 3 * f[3 * k + 2];
    double e1[3], e2[3];
    sub3(e1, b, a);
    sub3(e2, cc, a);
    cross3(pl[k].n, e1, e2);
    double ln = sqrt(dot3(pl[k].n, pl[k].n));
    for (int j = 0; j < 3; j++) {
      pl[k].n[j] /= ln;
      pl[k].o[j] = a[j];
    }
  }
  for (size_t i = 0; i < N; i++) {
    for (size_t k = 0; k < nf; k++) {
      double d[3];
      sub3(d, p + 3 * i, pl[k].o);
      cr_assert_leq(dot3(pl[k].n, d), 1e-12, "point %zu in front of face %zu", i, k);
    }
  }
  // 10000 random points in the bounding cube: the library agrees with the plane test.
  size_t tested = 0, inside = 0;
  for (int q = 0; q < NQ; q++) {
    double x[3];
    for (int k = 0; k < 3; k++)
      x[k] = c[k] + rngRange(&r, -0.5, 0.5);
    double mins, maxs = planeSide(pl, nf, x, &mins);
    if (mins < 1e-9) continue;  // too close to a plane for a double test
    int expect = maxs < 0;
    cr_assert_eq(aswg_envelopeInside(e, x), expect, "query %d", q);
    tested++;
    inside += (size_t)expect;
  }
  cr_assert_gt(tested, NQ * 0.99);
  cr_assert_gt(inside, 1000);
  cr_assert_lt(inside, tested - 1000);
  free(pl);
  free(f);
  free(v);
  free(p);
  aswg_envelopeFree(e);
}

Test(geom, hull_matches_bruteforce_triples) {
  // Hull facets found without CGAL: planes through three sample points with every sample on
  // one side. 100 points in a ball are in general position.
  enum { N = 100, NQ = 10000 };

  Rng r = {7};
  const double c[3] = {0, 0, 0};
  double* p = ballPoints(&r, N, c, 1.0);
  size_t cap = 4096, np = 0;
  PlaneT* pl = malloc(cap * sizeof(PlaneT));
  for (int i = 0; i < N; i++) {
    for (int j = i + 1; j < N; j++) {
      for (int k = j + 1; k < N; k++) {
        double e1[3], e2[3], n[3];
        sub3(e1, p + 3 * j, p + 3 * i);
        sub3(e2, p + 3 * k, p + 3 * i);
        cross3(n, e1, e2);
        double ln = sqrt(dot3(n, n));
        int pos = 0, neg = 0;
        for (int m = 0; m < N && !(pos && neg); m++) {
          double d[3];
          sub3(d, p + 3 * m, p + 3 * i);
          double s = dot3(n, d) / ln;
          pos += s > 1e-12;
          neg += s < -1e-12;
        }
        if (pos && neg) continue;
        cr_assert_lt(np, cap);
        for (int t = 0; t < 3; t++) {
          pl[np].n[t] = (pos ? -n[t] : n[t]) / ln;
          pl[np].o[t] = p[3 * i + t];
        }
        np++;
      }
    }
  }
  aswgEnvelope* e = NULL;
  aswError err;
  cr_assert_eq(aswg_envelopeBuild(&e, p, N, ASWG_HULL, 0, &err), ASW_OK, "%s", err.msg);
  cr_assert_eq(aswg_envelopeFaceCount(e), np, "CGAL faces %zu, brute-force facets %zu",
               aswg_envelopeFaceCount(e), np);
  int tested = 0;
  for (int q = 0; q < NQ; q++) {
    double x[3] = {rngRange(&r, -1.1, 1.1), rngRange(&r, -1.1, 1.1), rngRange(&r, -1.1, 1.1)};
    double mins, maxs = planeSide(pl, np, x, &mins);
    if (mins < 1e-9) continue;
    cr_assert_eq(aswg_envelopeInside(e, x), maxs < 0, "query %d (%g %g %g)", q, x[0], x[1], x[2]);
    tested++;
  }
  cr_assert_gt(tested, NQ * 0.99);
  free(pl);
  free(p);
  aswg_envelopeFree(e);
}

//------------------------------------------------------------------------------------------------
// Alpha shapes

// Minimal reader for the OFF files aswg_envelopeWrite produces (mm): vertices in metres.
typedef struct {
  size_t nv, nf;
  double* v;
  int* f;
} Soup;

static Soup readOffMm(const char* path) {
  Soup s = {0, 0, NULL, NULL};
  FILE* in = fopen(path, "r");
  cr_assert_not_null(in, "cannot open %s", path);
  char line[512];
  int state = 0;  // 0 header, 1 counts, 2 vertices, 3 faces
  size_t iv = 0, jf = 0;
  while (fgets(line, sizeof(line), in)) {
    if (line[0] == '#' || line[0] == '\n') continue;
    if (state == 0) {
      cr_assert(strncmp(line, "OFF", 3) == 0, "no OFF header in %s", path);
      state = 1;
    } else if (state == 1) {
      size_t ne;
      cr_assert_eq(sscanf(line, "%zu %zu %zu", &s.nv, &s.nf, &ne), 3);
      s.v = malloc(3 * s.nv * sizeof(double));
      s.f = malloc(3 * s.nf * sizeof(int));
      state = 2;
    } else if (state == 2) {
      double x, y, z;
      cr_assert_eq(sscanf(line, "%lf %lf %lf", &x, &y, &z), 3);
      s.v[3 * iv] = 0.001 * x;
      s.v[3 * iv + 1] = 0.001 * y;
      s.v[3 * iv + 2] = 0.001 * z;
      if (++iv == s.nv) state = 3;
    } else {
      int k;
      cr_assert_eq(
          sscanf(line, "%d %d %d %d", &k, s.f + 3 * jf, s.f + 3 * jf + 1, s.f + 3 * jf + 2), 4);
      cr_assert_eq(k, 3);
      jf++;
    }
  }
  fclose(in);
  cr_assert_eq(iv, s.nv);
  cr_assert_eq(jf, s.nf);
  return s;
}

// Parity of the crossings of a ray from p along dir with the soup's triangles (Moller-Trumbore).
// Returns -1 when the ray passes too close to an edge or a vertex to decide.
static int rayParity(const Soup* s, const double p[3], const double dir[3]) {
  int hits = 0;
  for (size_t k = 0; k < s->nf; k++) {
    const double *a = s->v + 3 * s->f[3 * k], *b = s->v + 3 * s->f[3 * k + 1],
                 *c = s->v + 3 * s->f[3 * k + 2];
    double e1[3], e2[3], h[3], q[3], t[3];
    sub3(e1, b, a);
    sub3(e2, c, a);
    cross3(h, dir, e2);
    double det = dot3(e1, h);
    if (fabs(det) < 1e-18) continue;  // parallel: no proper crossing
    sub3(t, p, a);
    double u = dot3(t, h) / det;
    cross3(q, t, e1);
    double v = dot3(dir, q) / det;
    double w = dot3(e2, q) / det;
    const double tol = 1e-9;
    if (u < -tol || v < -tol || u + v > 1 + tol || w < -tol) continue;
    if (u < tol || v < tol || u + v > 1 - tol || w < tol) return -1;
    hits++;
  }
  return hits & 1;
}

static double soupDistance(const Soup* s, const double p[3]) {
  double d = HUGE_VAL;
  for (size_t k = 0; k < s->nf; k++) {
    d = fmin(d, pointTriangle(p, s->v + 3 * s->f[3 * k], s->v + 3 * s->f[3 * k + 1],
                              s->v + 3 * s->f[3 * k + 2]));
  }
  return d;
}

// Volume enclosed by an outward-oriented soup (divergence theorem).
static double soupVolume(const Soup* s) {
  double vol = 0;
  for (size_t k = 0; k < s->nf; k++) {
    double c[3];
    cross3(c, s->v + 3 * s->f[3 * k + 1], s->v + 3 * s->f[3 * k + 2]);
    vol += dot3(s->v + 3 * s->f[3 * k], c);
  }
  return vol / 6;
}

Test(geom, alpha_ball_contains_samples_and_matches_parity, .init = tmpSetup, .fini = tmpTeardown) {
  enum { N = 2000, NQ = 3000 };

  Rng r = {20240917};
  const double c[3] = {0.31, -0.12, 0.05};
  double* p = ballPoints(&r, N, c, 0.45);
  aswgEnvelope *ea = NULL, *eh = NULL;
  aswError err;
  cr_assert_eq(aswg_envelopeBuild(&ea, p, N, ASWG_ALPHA, 0, &err), ASW_OK, "%s", err.msg);
  cr_assert_eq(aswg_envelopeBuild(&eh, p, N, ASWG_HULL, 0, &err), ASW_OK, "%s", err.msg);
  cr_assert_eq(aswg_envelopeKind(ea), ASWG_ALPHA);
  cr_assert_gt(aswg_envelopeAlpha(ea), 0);
  for (size_t i = 0; i < N; i++) {
    cr_assert_eq(aswg_envelopeInside(ea, p + 3 * i), 1, "sample %zu outside its alpha shape", i);
  }
  double va = aswg_envelopeVolume(ea), vh = aswg_envelopeVolume(eh);
  cr_assert_lt(va, vh);
  cr_assert_gt(va, 0.8 * vh);

  // The written surface encloses the same volume and agrees with ray parity.
  char path[128];
  tmpPath(path, sizeof(path), "alpha.off");
  cr_assert_eq(aswg_envelopeWrite(ea, path, &err), ASW_OK, "%s", err.msg);
  Soup s = readOffMm(path);
  cr_assert_eq(s.nf, aswg_envelopeFaceCount(ea));
  cr_assert_float_eq(soupVolume(&s), va, 1e-9 * va);
  const double dirs[4][3] = {{0.5773, 0.6123, 0.5407},
                             {-0.3129, 0.8812, -0.3541},
                             {0.7071, -0.1234, 0.6963},
                             {-0.2213, -0.4411, 0.8697}};
  int tested = 0, inside = 0;
  for (int q = 0; q < NQ; q++) {
    double x[3];
    for (int k = 0; k < 3; k++)
      x[k] = c[k] + rngRange(&r, -0.5, 0.5);
    double dref = soupDistance(&s, x);
    if (dref < 1e-6) continue;  // near the boundary: parity is not a reliable reference
    int par = -1;
    for (int t = 0; t < 4 && par < 0; t++)
      par = rayParity(&s, x, dirs[t]);
    cr_assert_geq(par, 0, "no clean ray from query %d", q);
    int in = aswg_envelopeInside(ea, x);
    cr_assert_eq(in, par, "query %d (%g %g %g): library %d, ray parity %d", q, x[0], x[1], x[2], in,
                 par);
    // Signed distance: magnitude from the brute-force distance, sign from inside.
    double sd = aswg_envelopeDistance(ea, x, NULL);
    cr_assert_float_eq(fabs(sd), dref, 1e-9);
    cr_assert_eq(sd < 0, in == 1);
    tested++;
    inside += in;
  }
  cr_assert_gt(tested, NQ * 0.99);
  cr_assert_gt(inside, 500);
  free(s.v);
  free(s.f);
  free(p);
  aswg_envelopeFree(ea);
  aswg_envelopeFree(eh);
}

// Points filling an L-shaped solid: [0,2]x[0,1]x[0,1] plus [0,1]x[1,2]x[0,1] [m] (volume 3,
// hull volume 3.5), on a jittered 0.1 m grid.
static double* lShapePoints(size_t* n) {
  Rng r = {99};
  double* p = malloc(3 * 21 * 21 * 11 * sizeof(double));
  size_t k = 0;
  for (int i = 0; i <= 20; i++) {
    for (int j = 0; j <= 20; j++) {
      for (int l = 0; l <= 10; l++) {
        if (i > 10 && j > 10) continue;  // the notch
        p[3 * k] = 0.1 * i + rngRange(&r, -0.01, 0.01);
        p[3 * k + 1] = 0.1 * j + rngRange(&r, -0.01, 0.01);
        p[3 * k + 2] = 0.1 * l + rngRange(&r, -0.01, 0.01);
        k++;
      }
    }
  }
  *n = k;
  return p;
}

Test(geom, alpha_follows_concavity) {
  size_t n;
  double* p = lShapePoints(&n);
  aswgEnvelope *ea = NULL, *eh = NULL;
  aswError err;
  cr_assert_eq(aswg_envelopeBuild(&ea, p, n, ASWG_ALPHA, 0, &err), ASW_OK, "%s", err.msg);
  cr_assert_eq(aswg_envelopeBuild(&eh, p, n, ASWG_HULL, 0, &err), ASW_OK, "%s", err.msg);
  double va = aswg_envelopeVolume(ea), vh = aswg_envelopeVolume(eh);
  // The jitter pushes the hull faces out by up to 0.01 m over ~15 m^2.
  cr_assert(vh > 3.5 && vh < 3.5 + 0.16, "hull volume %.6g", vh);
  cr_assert_float_eq(va, 3.0, 0.05, "alpha volume %.6g", va);
  cr_assert_lt(va, vh - 0.3);
  const double notch[3] = {1.5, 1.5, 0.5}, solid[3] = {0.5, 1.5, 0.5};
  cr_assert_eq(aswg_envelopeInside(eh, notch), 1, "the hull covers the notch");
  cr_assert_eq(aswg_envelopeInside(ea, notch), 0, "the alpha shape leaves the notch out");
  cr_assert_eq(aswg_envelopeInside(ea, solid), 1);
  cr_assert_float_eq(aswg_envelopeDistance(ea, notch, NULL), 0.5, 0.03);
  cr_assert_lt(aswg_envelopeDistance(eh, notch, NULL), 0);
  // A user alpha larger than the optimal one also works and gives a larger volume.
  aswgEnvelope* eb = NULL;
  cr_assert_eq(aswg_envelopeBuild(&eb, p, n, ASWG_ALPHA, 4 * aswg_envelopeAlpha(ea), &err), ASW_OK,
               "%s", err.msg);
  cr_assert_float_eq(aswg_envelopeAlpha(eb), 4 * aswg_envelopeAlpha(ea), 0);
  cr_assert_geq(aswg_envelopeVolume(eb), va);
  aswg_envelopeFree(eb);
  free(p);
  aswg_envelopeFree(ea);
  aswg_envelopeFree(eh);
}

//------------------------------------------------------------------------------------------------
// Capsule and point clearance

Test(geom, capsule_box_analytic) {
  aswgMesh* m = makeBox(kLo, kHi);
  cr_assert_eq(aswg_meshTriangleCount(m), 12);
  cr_assert_eq(aswg_meshVertexCount(m), 8);
  cr_assert_eq(aswg_meshIsClosed(m), 1);
  for (size_t i = 0; i < kNumCases; i++) {
    const CapsuleCase* k = &kCases[i];
    double d = NAN_D, cp[3];
    cr_assert_eq(aswg_meshCapsuleDistance(m, k->a, k->b, k->r, &d, cp), ASW_OK);
    cr_assert_float_eq(d, k->expect, 1e-12, "%s: distance %.17g, expected %.17g", k->what, d,
                       k->expect);
    // The closest point is on the box surface, at distance d + r from the segment.
    for (int j = 0; j < 3; j++) {
      cr_assert(cp[j] >= kLo[j] - 1e-15 && cp[j] <= kHi[j] + 1e-15, "%s", k->what);
    }
    cr_assert_float_eq(pointSegment(cp, k->a, k->b), fmax(d + k->r, 0), 1e-12, "%s", k->what);
  }
  // Closest points named by hand.
  double d, cp[3];
  cr_assert_eq(aswg_meshCapsuleDistance(m, kCases[4].a, kCases[4].b, 0, &d, cp), ASW_OK);
  cr_assert_float_eq(cp[0], 0.25, 1e-12);
  cr_assert_float_eq(cp[1], 0.125, 1e-12);
  cr_assert_float_eq(cp[2], 0.25, 1e-12);
  cr_assert_eq(aswg_meshCapsuleDistance(m, kCases[5].a, kCases[5].b, 0, &d, cp), ASW_OK);
  for (int j = 0; j < 3; j++)
    cr_assert_float_eq(cp[j], kHi[j], 1e-12);
  // Point distance.
  const double p[3] = {0.3, -0.05, 0.4}, corner_out[3] = {0.5 + 0.03, 0.125 + 0.04, 0.25};
  cr_assert_eq(aswg_meshPointDistance(m, p, &d, cp), ASW_OK);
  cr_assert_float_eq(d, 0.15, 1e-12);
  cr_assert_float_eq(cp[2], 0.25, 1e-15);
  cr_assert_eq(aswg_meshPointDistance(m, corner_out, &d, NULL), ASW_OK);
  cr_assert_float_eq(d, 0.05, 1e-12);
  double lo[3], hi[3];
  aswg_meshBounds(m, lo, hi);
  for (int j = 0; j < 3; j++) {
    cr_assert_eq(lo[j], kLo[j]);
    cr_assert_eq(hi[j], kHi[j]);
  }
  aswg_meshFree(m);
}

Test(geom, capsule_contact_is_exact) {
  aswgMesh* m = makeBox(kLo, kHi);
  // Segments that touch the box at one point (dyadic, so exactly): a face, the interior of
  // an edge, a corner; and one crossing a face.
  const double touch[4][2][3] = {
      {{0.25, -0.125, 0.25}, {0.25, -0.125, 0.5}},           // end point on the top face
      {{0.25, 0.0625, 0.3125}, {0.25, 0.1875, 0.1875}},      // interior point on the +y+z edge
      {{0.5625, 0.1875, 0.1875}, {0.4375, 0.0625, 0.3125}},  // interior point on the corner
      {{0.25, -0.125, 0.5}, {0.25, -0.125, 0.125}},          // crosses the top face
  };
  for (int i = 0; i < 4; i++) {
    double d = NAN_D, cp[3];
    cr_assert_eq(aswg_meshCapsuleDistance(m, touch[i][0], touch[i][1], 0, &d, cp), ASW_OK);
    cr_assert(d == 0.0, "case %d: distance %.17g, expected exactly 0", i, d);
    cr_assert_lt(pointSegment(cp, touch[i][0], touch[i][1]), 1e-12, "case %d", i);
    cr_assert_eq(aswg_meshCapsuleDistance(m, touch[i][0], touch[i][1], 0.0125, &d, NULL), ASW_OK);
    cr_assert(d == -0.0125, "case %d: with radius: %.17g", i, d);
  }
  // Just clear of the face by 2^-40 m: positive, and close to it.
  const double a[3] = {0.25, -0.125, 0.25 + 0x1p-40}, b[3] = {0.25, -0.125, 0.5};
  double d;
  cr_assert_eq(aswg_meshCapsuleDistance(m, a, b, 0, &d, NULL), ASW_OK);
  cr_assert_gt(d, 0);
  cr_assert_float_eq(d, 0x1p-40, 1e-16);
  aswg_meshFree(m);
}

Test(geom, capsule_matches_sampled_bounds) {
  // Against a torus rim: the exact segment distance lies between the minimum of the point
  // distances of 2001 samples along the segment (an upper bound) and that minus half the
  // sample spacing (the distance is 1-Lipschitz along the segment).
  aswgMesh* m = NULL;
  aswError err;
  const double c[3] = {0.4, 0.18, -0.15}, ax[3] = {-0.42, 0, 0.91};
  cr_assert_eq(aswg_meshTorus(&m, c, ax, 0.19, 0.016, 96, 12, &err), ASW_OK, "%s", err.msg);
  cr_assert_eq(aswg_meshTriangleCount(m), 2 * 96 * 12);
  cr_assert_eq(aswg_meshIsClosed(m), 1);
  Rng r = {5};
  for (int q = 0; q < 200; q++) {
    double a[3], b[3];
    for (int k = 0; k < 3; k++) {
      a[k] = c[k] + rngRange(&r, -0.3, 0.3);
      b[k] = a[k] + rngRange(&r, -0.2, 0.2);
    }
    double d;
    cr_assert_eq(aswg_meshCapsuleDistance(m, a, b, 0, &d, NULL), ASW_OK);
    double best = HUGE_VAL;

    enum { NS = 2001 };

    for (int s = 0; s < NS; s++) {
      double t = (double)s / (NS - 1), x[3], dp;
      for (int k = 0; k < 3; k++)
        x[k] = a[k] + t * (b[k] - a[k]);
      cr_assert_eq(aswg_meshPointDistance(m, x, &dp, NULL), ASW_OK);
      best = fmin(best, dp);
    }
    double half = 0.5 * dist3(a, b) / (NS - 1);
    cr_assert_leq(d, best + 1e-12, "query %d: %.17g > sampled %.17g", q, d, best);
    cr_assert_geq(d, best - half - 1e-12, "query %d: %.17g < sampled %.17g - %g", q, d, best, half);
  }
  aswg_meshFree(m);
}

Test(geom, torus_and_merge) {
  const double c[3] = {0.4, 0.18, -0.15}, ax[3] = {0, 0, 2.0};
  const double R = 0.19, rt = 0.016;
  aswgMesh *t = NULL, *box = makeBox(kLo, kHi), *all = NULL;
  aswError err;
  cr_assert_eq(aswg_meshTorus(&t, c, ax, R, rt, 120, 16, &err), ASW_OK, "%s", err.msg);
  cr_assert_eq(aswg_meshVertexCount(t), 120 * 16);
  // The facets depart from the exact torus by at most the sag (chords of the circles).
  double sag = R * (1 - cos(kPi / 120)) + rt * (1 - cos(kPi / 16));
  double d;
  cr_assert_eq(aswg_meshPointDistance(t, c, &d, NULL), ASW_OK);  // centre: R - r away
  cr_assert(d >= R - rt - sag && d <= R - rt + sag, "centre distance %.17g", d);
  const double on_line[3] = {c[0] + R, c[1], c[2]};  // on the tube's centre line
  cr_assert_eq(aswg_meshPointDistance(t, on_line, &d, NULL), ASW_OK);
  cr_assert(d <= rt + 1e-12 && d >= rt - sag, "tube-centre distance %.17g", d);
  // Extent: vertices at u = 0, pi (x) and v = +-pi/2 (axis) are on the exact torus.
  double lo[3], hi[3];
  aswg_meshBounds(t, lo, hi);
  cr_assert_float_eq(hi[2] - lo[2], 2 * rt, 1e-12);
  cr_assert_float_eq(hi[0] - lo[0], 2 * (R + rt), 1e-12);
  // Merge: sizes add up; distances are the minimum over the parts.
  const aswgMesh* parts[2] = {t, box};
  cr_assert_eq(aswg_meshMerge(&all, parts, 2, &err), ASW_OK, "%s", err.msg);
  cr_assert_eq(aswg_meshTriangleCount(all), aswg_meshTriangleCount(t) + 12);
  cr_assert_eq(aswg_meshVertexCount(all), aswg_meshVertexCount(t) + 8);
  cr_assert_eq(aswg_meshIsClosed(all), 1);
  Rng r = {3};
  for (int q = 0; q < 100; q++) {
    double a[3], b[3], d1, d2, d3;
    for (int k = 0; k < 3; k++) {
      a[k] = rngRange(&r, -0.2, 0.8);
      b[k] = rngRange(&r, -0.2, 0.8);
    }
    cr_assert_eq(aswg_meshCapsuleDistance(t, a, b, 0.01, &d1, NULL), ASW_OK);
    cr_assert_eq(aswg_meshCapsuleDistance(box, a, b, 0.01, &d2, NULL), ASW_OK);
    cr_assert_eq(aswg_meshCapsuleDistance(all, a, b, 0.01, &d3, NULL), ASW_OK);
    cr_assert_float_eq(d3, fmin(d1, d2), 1e-15, "query %d", q);
  }
  aswg_meshFree(all);
  aswg_meshFree(box);
  aswg_meshFree(t);
}

//------------------------------------------------------------------------------------------------
// Parallel queries on one shared handle

Test(geom, parallel_queries_bitwise_identical) {
  enum { N = 1500, NQ = 4000, NT = 4 };

  Rng r = {4242};
  const double c[3] = {0.2, 0.1, -0.1};
  double* p = ballPoints(&r, N, c, 0.3);
  aswgEnvelope *eh = NULL, *ea = NULL;
  aswgMesh *t = NULL, *box = makeBox(kLo, kHi), *cockpit = NULL;
  aswError err;
  cr_assert_eq(aswg_envelopeBuild(&eh, p, N, ASWG_HULL, 0, &err), ASW_OK, "%s", err.msg);
  cr_assert_eq(aswg_envelopeBuild(&ea, p, N, ASWG_ALPHA, 0, &err), ASW_OK, "%s", err.msg);
  const double tc[3] = {0.4, 0.18, -0.15}, ax[3] = {-0.42, 0, 0.91};
  cr_assert_eq(aswg_meshTorus(&t, tc, ax, 0.19, 0.016, 64, 12, &err), ASW_OK, "%s", err.msg);
  const aswgMesh* parts[2] = {t, box};
  cr_assert_eq(aswg_meshMerge(&cockpit, parts, 2, &err), ASW_OK, "%s", err.msg);

  double* q = malloc(6 * NQ * sizeof(double));
  for (int i = 0; i < 6 * NQ; i++)
    q[i] = rngRange(&r, -0.4, 0.8);
  // Five results per query: hull inside, alpha inside, alpha distance, capsule, point.
  double* ser = malloc(5 * NQ * sizeof(double));
  double* par = malloc(5 * NQ * sizeof(double));
  for (int i = 0; i < NQ; i++) {
    const double* x = q + 6 * i;
    ser[5 * i] = aswg_envelopeInside(eh, x);
    ser[5 * i + 1] = aswg_envelopeInside(ea, x);
    ser[5 * i + 2] = aswg_envelopeDistance(ea, x, NULL);
    cr_assert_eq(aswg_meshCapsuleDistance(cockpit, x, x + 3, 0.02, ser + 5 * i + 3, NULL), ASW_OK);
    cr_assert_eq(aswg_meshPointDistance(cockpit, x, ser + 5 * i + 4, NULL), ASW_OK);
  }
  int team = 0, bad = 0;
#pragma omp parallel for num_threads(NT) schedule(dynamic, 13) reduction(+ : bad)
  for (int i = 0; i < NQ; i++) {
    if (i == 0) {
#pragma omp atomic write
      team = omp_get_num_threads();
    }
    const double* x = q + 6 * i;
    par[5 * i] = aswg_envelopeInside(eh, x);
    par[5 * i + 1] = aswg_envelopeInside(ea, x);
    par[5 * i + 2] = aswg_envelopeDistance(ea, x, NULL);
    bad += aswg_meshCapsuleDistance(cockpit, x, x + 3, 0.02, par + 5 * i + 3, NULL) != ASW_OK;
    bad += aswg_meshPointDistance(cockpit, x, par + 5 * i + 4, NULL) != ASW_OK;
  }
  cr_assert_eq(team, NT);
  cr_assert_eq(bad, 0);
  cr_assert_eq(memcmp(ser, par, 5 * NQ * sizeof(double)), 0, "parallel results differ");
  free(par);
  free(ser);
  free(q);
  free(p);
  aswg_meshFree(cockpit);
  aswg_meshFree(box);
  aswg_meshFree(t);
  aswg_envelopeFree(ea);
  aswg_envelopeFree(eh);
}

//------------------------------------------------------------------------------------------------
// Mesh files: the same box in every format

static const double kLoMm[3] = {125, -250, 62.5}, kHiMm[3] = {500, 125, 250};

// A text box file opened for writing, with its header and the 8 corners [mm] written, one a line
// after `prefix`.
static FILE* boxVertices(const char* path, const char* header, const char* prefix) {
  FILE* f = fopen(path, "w");
  cr_assert_not_null(f);
  fputs(header, f);
  for (int i = 0; i < 8; i++) {
    double p[3];
    boxCorner(p, i, kLoMm, kHiMm);
    fprintf(f, "%s%.17g %.17g %.17g\n", prefix, p[0], p[1], p[2]);
  }
  return f;
}

static void writeBoxOff(const char* path) {
  FILE* f = boxVertices(path, "OFF\n# box in mm\n8 12 0\n", "");
  int t[36];
  boxTriangles(t);
  for (int k = 0; k < 12; k++)
    fprintf(f, "3 %d %d %d\n", t[3 * k], t[3 * k + 1], t[3 * k + 2]);
  cr_assert_eq(fclose(f), 0);
}

static void writeBoxObj(const char* path) {  // quads, 1-based indices
  FILE* f = boxVertices(path, "# box in mm\no box\n", "v ");
  for (int k = 0; k < 6; k++) {
    const int* q = kBoxQuads[k];
    fprintf(f, "f %d %d %d %d\n", q[0] + 1, q[1] + 1, q[2] + 1, q[3] + 1);
  }
  cr_assert_eq(fclose(f), 0);
}

static void writeBoxStlAscii(const char* path) {  // repeated vertices per facet
  FILE* f = fopen(path, "w");
  cr_assert_not_null(f);
  int t[36];
  boxTriangles(t);
  fprintf(f, "solid box\n");
  for (int k = 0; k < 12; k++) {
    fprintf(f, "  facet normal 0 0 0\n    outer loop\n");
    for (int j = 0; j < 3; j++) {
      double p[3];
      boxCorner(p, t[3 * k + j], kLoMm, kHiMm);
      fprintf(f, "      vertex %.17g %.17g %.17g\n", p[0], p[1], p[2]);
    }
    fprintf(f, "    endloop\n  endfacet\n");
  }
  fprintf(f, "endsolid box\n");
  cr_assert_eq(fclose(f), 0);
}

// Binary STL (little-endian, as on every machine this runs on). bad_facet >= 0 puts a NaN in
// that facet.
static void writeBoxStlBinary(const char* path, int bad_facet) {
  FILE* f = fopen(path, "wb");
  cr_assert_not_null(f);
  char header[80];
  memset(header, ' ', sizeof(header));
  memcpy(header, "binary box", 10);
  fwrite(header, 1, 80, f);
  uint32_t n = 12;
  fwrite(&n, 4, 1, f);
  int t[36];
  boxTriangles(t);
  for (int k = 0; k < 12; k++) {
    float rec[12] = {0};
    for (int j = 0; j < 3; j++) {
      double p[3];
      boxCorner(p, t[3 * k + j], kLoMm, kHiMm);
      for (int l = 0; l < 3; l++)
        rec[3 + 3 * j + l] = (float)p[l];
    }
    if (k == bad_facet) rec[4] = NAN;
    fwrite(rec, sizeof(float), 12, f);
    uint16_t attr = 0;
    fwrite(&attr, 2, 1, f);
  }
  cr_assert_eq(fclose(f), 0);
}

static void writeBoxPly(const char* path, int binary, int nan_vertex) {  // quads
  FILE* f = fopen(path, "wb");
  cr_assert_not_null(f);
  fprintf(f,
          "ply\nformat %s 1.0\ncomment box in mm\nelement vertex 8\nproperty float x\n"
          "property float y\nproperty float z\nelement face 6\n"
          "property list uchar int vertex_indices\nend_header\n",
          binary ? "binary_little_endian" : "ascii");
  for (int i = 0; i < 8; i++) {
    double p[3];
    boxCorner(p, i, kLoMm, kHiMm);
    float v[3] = {(float)p[0], (float)p[1], (float)p[2]};
    if (i == nan_vertex) v[1] = NAN;
    if (binary) {
      fwrite(v, sizeof(float), 3, f);
    } else {
      fprintf(f, "%.9g %.9g %.9g\n", (double)v[0], (double)v[1], (double)v[2]);
    }
  }
  for (int k = 0; k < 6; k++) {
    const int* q = kBoxQuads[k];
    if (binary) {
      unsigned char cnt = 4;
      fwrite(&cnt, 1, 1, f);
      fwrite(q, sizeof(int), 4, f);
    } else {
      fprintf(f, "4 %d %d %d %d\n", q[0], q[1], q[2], q[3]);
    }
  }
  cr_assert_eq(fclose(f), 0);
}

Test(geom, load_all_formats_same_distances, .init = tmpSetup, .fini = tmpTeardown) {
  char paths[6][128];
  tmpPath(paths[0], 128, "box.off");
  tmpPath(paths[1], 128, "box.OBJ");  // extension case does not matter
  tmpPath(paths[2], 128, "box_ascii.stl");
  tmpPath(paths[3], 128, "box_binary.stl");
  tmpPath(paths[4], 128, "box_ascii.ply");
  tmpPath(paths[5], 128, "box_binary.ply");
  writeBoxOff(paths[0]);
  writeBoxObj(paths[1]);
  writeBoxStlAscii(paths[2]);
  writeBoxStlBinary(paths[3], -1);
  writeBoxPly(paths[4], 0, -1);
  writeBoxPly(paths[5], 1, -1);
  aswgMesh* ref = makeBox(kLo, kHi);
  for (int i = 0; i < 6; i++) {
    aswgMesh* m = NULL;
    aswError err;
    cr_assert_eq(aswg_meshLoad(&m, paths[i], 0.001, &err), ASW_OK, "%s", err.msg);
    cr_assert_eq(aswg_meshTriangleCount(m), 12, "%s", paths[i]);
    cr_assert_eq(aswg_meshVertexCount(m), 8, "%s: vertices merged", paths[i]);
    cr_assert_eq(aswg_meshIsClosed(m), 1, "%s", paths[i]);
    for (size_t k = 0; k < kNumCases; k++) {
      double d, dref;
      cr_assert_eq(aswg_meshCapsuleDistance(m, kCases[k].a, kCases[k].b, kCases[k].r, &d, NULL),
                   ASW_OK);
      cr_assert_eq(
          aswg_meshCapsuleDistance(ref, kCases[k].a, kCases[k].b, kCases[k].r, &dref, NULL),
          ASW_OK);
      cr_assert_float_eq(d, dref, 1e-12, "%s: %s", paths[i], kCases[k].what);
      cr_assert_float_eq(d, kCases[k].expect, 1e-12, "%s: %s", paths[i], kCases[k].what);
    }
    aswg_meshFree(m);
  }
  aswg_meshFree(ref);
}

//------------------------------------------------------------------------------------------------
// Bad input

// Expect status < 0, *out NULL, a message, and (when given) name in the message and in `where`
// and text in the message.
static void checkFailure(const char* call, aswStatus st, const void* out, const aswError* err,
                         const char* name, const char* text) {
  cr_assert_lt((int)st, 0, "%s: status %d", call, (int)st);
  cr_assert_eq((int)err->code, (int)st, "%s", call);
  cr_assert_null(out, "%s: *out not cleared", call);
  cr_assert_gt(strlen(err->msg), 10, "%s: no message", call);
  if (name) {
    cr_assert_not_null(strstr(err->msg, name), "%s: message '%s' lacks '%s'", call, err->msg, name);
    cr_assert_str_eq(err->where, name, "%s", call);
  }
  if (text) {
    cr_assert_not_null(strstr(err->msg, text), "%s: message '%s' lacks '%s'", call, err->msg, text);
  }
}

// Run call (which writes the error record err_ and *out) and check the failure.
#define EXPECT_FAIL(call, out, name, text)                  \
  do {                                                      \
    aswError err_;                                          \
    memset(&err_, 0, sizeof(err_));                         \
    (out) = (void*)1;                                       \
    aswStatus st_ = (call);                                 \
    checkFailure(#call, st_, (out), &err_, (name), (text)); \
  } while (0)

Test(geom, bad_mesh_files, .init = tmpSetup, .fini = tmpTeardown) {
  static const char kGarbage[] = "this is not a mesh\n\x01\x02\x03 nor is this 1 2 3\n";

  // Text files: the name, the contents, a part of the message (NULL: any message).
  static const struct {
    const char* file;
    const char* text;
    const char* msg;
  } kBad[] = {
      // Empty files.
      {"empty.off", "", NULL},
      {"empty.stl", "", "no triangle"},
      // Garbage in each format.
      {"g.off", kGarbage, NULL},
      {"g.obj", kGarbage, NULL},
      {"g.stl", kGarbage, NULL},
      {"g.ply", kGarbage, NULL},
      {"truncated.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n", NULL},
      // NaN coordinates: text readers refuse "nan" (binary formats carry it to validation).
      {"nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", NULL},
      // Non-manifold: three triangles on the edge 0-1.
      {"fin.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n",
       "non-manifold edge between vertices 0 and 1"},
      // The same with the fin edge between file vertices 3 and 4 (messages use file indices).
      {"fin2.off", "OFF\n5 3 0\n0 0 1\n0 -1 0\n0 1 0\n0 0 0\n1 0 0\n3 3 4 2\n3 4 3 1\n3 3 4 0\n",
       "non-manifold edge between vertices 3 and 4"},
      // Degenerate face (collinear) and index out of range.
      {"degenerate.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n3 0 1 3\n3 0 1 2\n",
       "polygon 1 is degenerate"},
      {"range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", NULL},
      // Non-convex polygon (an L-shaped hexagon).
      {"concave.obj", "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 1 2 3 4 5 6\n",
       "not convex"},
      // Unknown extension.
      {"box.xyz", "0 0 0\n", "unknown mesh format"},
  };

  aswgMesh* m;
  char p[128];
  // Missing file.
  tmpPath(p, sizeof(p), "missing.off");
  EXPECT_FAIL(aswg_meshLoad(&m, p, 1, &err_), m, p, "cannot open");
  for (size_t i = 0; i < sizeof(kBad) / sizeof(kBad[0]); i++) {
    tmpPath(p, sizeof(p), kBad[i].file);
    writeText(p, kBad[i].text);
    EXPECT_FAIL(aswg_meshLoad(&m, p, 1, &err_), m, p, kBad[i].msg);
  }
  // NaN coordinates in the binary formats.
  tmpPath(p, sizeof(p), "nan.stl");
  writeBoxStlBinary(p, 5);
  EXPECT_FAIL(aswg_meshLoad(&m, p, 1, &err_), m, p, "facet 5");
  tmpPath(p, sizeof(p), "nan.ply");
  writeBoxPly(p, 1, 3);
  EXPECT_FAIL(aswg_meshLoad(&m, p, 1, &err_), m, p, "non-finite");
  // Bad scale, a directory.
  tmpPath(p, sizeof(p), "box.off");
  writeBoxOff(p);
  EXPECT_FAIL(aswg_meshLoad(&m, p, 0, &err_), m, p, "unit_scale");
  EXPECT_FAIL(aswg_meshLoad(&m, p, NAN_D, &err_), m, p, "unit_scale");
  EXPECT_FAIL(aswg_meshLoad(&m, g_dir, 1, &err_), m, g_dir, "not a regular file");
  // The good file still loads, with a NULL error record.
  cr_assert_eq(aswg_meshLoad(&m, p, 0.001, NULL), ASW_OK);
  aswg_meshFree(m);
  aswg_meshFree(NULL);
}

Test(geom, bad_mesh_arrays) {
  aswgMesh* m;
  const double v[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const int t[3] = {0, 1, 2}, bad[3] = {0, 1, 4}, rep[3] = {0, 1, 1};
  double vn[12];
  memcpy(vn, v, sizeof(v));
  vn[4] = NAN_D;
  EXPECT_FAIL(aswg_meshFromTriangles(&m, vn, 4, t, 1, &err_), m, NULL, "vertex 1 has a non-finite");
  EXPECT_FAIL(aswg_meshFromTriangles(&m, v, 4, bad, 1, &err_), m, NULL, "out of range");
  EXPECT_FAIL(aswg_meshFromTriangles(&m, v, 4, rep, 1, &err_), m, NULL, "degenerate");
  EXPECT_FAIL(aswg_meshFromTriangles(&m, v, 4, t, 0, &err_), m, NULL, "no triangle");
  EXPECT_FAIL(aswg_meshFromTriangles(&m, NULL, 4, t, 1, &err_), m, NULL, "NULL");
  // An open sheet is fine and reported as open.
  cr_assert_eq(aswg_meshFromTriangles(&m, v, 4, t, 1, NULL), ASW_OK);
  cr_assert_eq(aswg_meshIsClosed(m), 0);
  double d = 0;
  const double nanp[3] = {NAN_D, 0, 0}, zero[3] = {0, 0, 0};
  cr_assert_eq(aswg_meshPointDistance(m, nanp, &d, NULL), ASW_ERR_INVALID);
  cr_assert_eq(aswg_meshCapsuleDistance(m, zero, nanp, 0.1, &d, NULL), ASW_ERR_INVALID);
  cr_assert_eq(aswg_meshCapsuleDistance(m, zero, zero, -0.1, &d, NULL), ASW_ERR_INVALID);
  cr_assert_eq(aswg_meshCapsuleDistance(NULL, zero, zero, 0.1, &d, NULL), ASW_ERR_INVALID);
  cr_assert_eq(aswg_meshCapsuleDistance(m, zero, zero, 0.1, NULL, NULL), ASW_ERR_INVALID);
  aswg_meshFree(m);
  // Torus parameters.
  const double c[3] = {0, 0, 0}, ax[3] = {0, 0, 1}, zax[3] = {0, 0, 0};
  EXPECT_FAIL(aswg_meshTorus(&m, c, ax, 0.1, 0.2, 16, 8, &err_), m, NULL, "0 < r < R");
  EXPECT_FAIL(aswg_meshTorus(&m, c, zax, 0.2, 0.1, 16, 8, &err_), m, NULL, "zero axis");
  EXPECT_FAIL(aswg_meshTorus(&m, c, ax, 0.2, 0.1, 2, 8, &err_), m, NULL, "nu = 2");
  EXPECT_FAIL(aswg_meshMerge(&m, NULL, 0, &err_), m, NULL, "no mesh");
}

Test(geom, bad_point_sets) {
  aswgEnvelope* e;
  const double three[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  double plane[150], line[60], nanp[30], same[24];
  Rng r = {1};
  for (int i = 0; i < 50; i++) {
    plane[3 * i] = rngRange(&r, -1, 1);
    plane[3 * i + 1] = rngRange(&r, -1, 1);
    plane[3 * i + 2] = 0.1;
  }
  for (int i = 0; i < 20; i++) {
    double t = rngRange(&r, -1, 1);
    line[3 * i] = 0.5 * t;
    line[3 * i + 1] = 0.25 * t;
    line[3 * i + 2] = -0.125 * t;
  }
  for (int i = 0; i < 10; i++) {
    for (int k = 0; k < 3; k++)
      nanp[3 * i + k] = rngRange(&r, -1, 1);
  }
  nanp[3 * 7 + 2] = NAN_D;
  for (int i = 0; i < 24; i++)
    same[i] = 0.3;
  for (int kind = ASWG_HULL; kind <= ASWG_ALPHA; kind++) {
    EXPECT_FAIL(aswg_envelopeBuild(&e, three, 3, kind, 0, &err_), e, NULL, "3 points");
    EXPECT_FAIL(aswg_envelopeBuild(&e, NULL, 0, kind, 0, &err_), e, NULL, "0 points");
    EXPECT_FAIL(aswg_envelopeBuild(&e, plane, 50, kind, 0, &err_), e, NULL, "coplanar");
    EXPECT_FAIL(aswg_envelopeBuild(&e, line, 20, kind, 0, &err_), e, NULL, "collinear");
    EXPECT_FAIL(aswg_envelopeBuild(&e, same, 8, kind, 0, &err_), e, NULL, "coincide");
    EXPECT_FAIL(aswg_envelopeBuild(&e, nanp, 10, kind, 0, &err_), e, NULL, "point 7");
  }
  EXPECT_FAIL(aswg_envelopeBuild(&e, nanp, 7, 5, 0, &err_), e, NULL, "unknown kind");
  // An alpha so small that no tetrahedron qualifies.
  EXPECT_FAIL(aswg_envelopeBuild(&e, nanp, 7, ASWG_ALPHA, 1e-12, &err_), e, NULL, "empty");
  // Queries on a valid envelope with invalid arguments.
  cr_assert_eq(aswg_envelopeBuild(&e, nanp, 7, ASWG_HULL, 0, NULL), ASW_OK);
  const double bad[3] = {0, HUGE_VAL, 0};
  cr_assert_eq(aswg_envelopeInside(e, bad), -1);
  cr_assert_eq(aswg_envelopeInside(NULL, bad), -1);
  cr_assert(isnan(aswg_envelopeDistance(e, bad, NULL)));
  cr_assert(isnan(aswg_envelopeVolume(NULL)));
  aswg_envelopeFree(e);
  aswg_envelopeFree(NULL);
}

//------------------------------------------------------------------------------------------------
// Writing envelopes

// Write e to OFF and PLY, check the unit line, load both back and compare.
static void writeAndReadBack(const aswgEnvelope* e, const double c[3], Rng* r) {
  const char* names[2] = {"env.off", "env.PLY"};
  for (int f = 0; f < 2; f++) {
    char path[128], tmp[140];
    aswError err;
    tmpPath(path, sizeof(path), names[f]);
    snprintf(tmp, sizeof(tmp), "%s.tmp", path);
    cr_assert_eq(aswg_envelopeWrite(e, path, &err), ASW_OK, "%s", err.msg);
    cr_assert(!fileExists(tmp), "%s left behind", tmp);
    // The unit is stated in the file.
    FILE* in = fopen(path, "r");
    cr_assert_not_null(in);
    char head[2048];
    size_t nr = fread(head, 1, sizeof(head) - 1, in);
    head[nr] = '\0';
    fclose(in);
    cr_assert_not_null(strstr(head, "units: millimetres"), "%s", path);
    aswgMesh* m = NULL;
    cr_assert_eq(aswg_meshLoad(&m, path, 0.001, &err), ASW_OK, "%s", err.msg);
    cr_assert_eq(aswg_meshVertexCount(m), aswg_envelopeVertexCount(e), "%s", path);
    cr_assert_eq(aswg_meshTriangleCount(m), aswg_envelopeFaceCount(e), "%s", path);
    cr_assert_eq(aswg_meshIsClosed(m), 1, "%s", path);
    for (int q = 0; q < 200; q++) {
      double x[3], d;
      for (int k = 0; k < 3; k++)
        x[k] = c[k] + rngRange(r, -0.6, 0.6);
      cr_assert_eq(aswg_meshPointDistance(m, x, &d, NULL), ASW_OK);
      cr_assert_float_eq(d, fabs(aswg_envelopeDistance(e, x, NULL)), 1e-12, "%s", path);
    }
    aswg_meshFree(m);
  }
}

Test(geom, write_and_read_back, .init = tmpSetup, .fini = tmpTeardown) {
  enum { N = 2000 };

  Rng r = {20240917};
  const double c[3] = {0.31, -0.12, 0.05};
  double* p = ballPoints(&r, N, c, 0.45);
  aswgEnvelope *eh = NULL, *ea = NULL, *eb = NULL;
  aswError err;
  cr_assert_eq(aswg_envelopeBuild(&eh, p, N, ASWG_HULL, 0, &err), ASW_OK, "%s", err.msg);
  cr_assert_eq(aswg_envelopeIsManifold(eh), 1);
  writeAndReadBack(eh, c, &r);
  // At the optimal alpha this sample's boundary pinches (non-manifold): it is written, but the
  // mesh loader refuses it, naming the file. Twice that alpha gives a manifold boundary.
  cr_assert_eq(aswg_envelopeBuild(&ea, p, N, ASWG_ALPHA, 0, &err), ASW_OK, "%s", err.msg);
  cr_assert_eq(aswg_envelopeIsManifold(ea), 0);
  char path[128];
  tmpPath(path, sizeof(path), "pinched.off");
  cr_assert_eq(aswg_envelopeWrite(ea, path, &err), ASW_OK, "%s", err.msg);
  aswgMesh* m;
  EXPECT_FAIL(aswg_meshLoad(&m, path, 0.001, &err_), m, path, "non-manifold");
  cr_assert_eq(aswg_envelopeBuild(&eb, p, N, ASWG_ALPHA, 2 * aswg_envelopeAlpha(ea), &err), ASW_OK,
               "%s", err.msg);
  cr_assert_eq(aswg_envelopeIsManifold(eb), 1);
  writeAndReadBack(eb, c, &r);
  aswg_envelopeFree(eb);
  aswg_envelopeFree(ea);
  aswg_envelopeFree(eh);
  free(p);
}

Test(geom, write_failures_leave_nothing, .init = tmpSetup, .fini = tmpTeardown) {
  const double cube[24] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1, 1, 1, 1};
  aswgEnvelope* e = NULL;
  cr_assert_eq(aswg_envelopeBuild(&e, cube, 8, ASWG_HULL, 0, NULL), ASW_OK);
  char path[160], tmp[170];
  aswError err;
  snprintf(path, sizeof(path), "%s/no/such/dir/env.off", g_dir);
  snprintf(tmp, sizeof(tmp), "%s.tmp", path);
  cr_assert_eq(aswg_envelopeWrite(e, path, &err), ASW_ERR_IO);
  cr_assert_not_null(strstr(err.msg, path), "%s", err.msg);
  cr_assert(!fileExists(path) && !fileExists(tmp));
  tmpPath(path, sizeof(path), "env.stl");
  cr_assert_eq(aswg_envelopeWrite(e, path, &err), ASW_ERR_UNSUPPORTED);
  cr_assert_not_null(strstr(err.msg, path), "%s", err.msg);
  cr_assert(!fileExists(path));
  // A file in the way of the rename target is replaced only by a complete file.
  tmpPath(path, sizeof(path), "env.off");
  writeText(path, "old\n");
  cr_assert_eq(aswg_envelopeWrite(e, path, &err), ASW_OK, "%s", err.msg);
  aswgMesh* m = NULL;
  cr_assert_eq(aswg_meshLoad(&m, path, 0.001, &err), ASW_OK, "%s", err.msg);
  cr_assert_eq(aswg_meshTriangleCount(m), 12);
  double d;
  const double x[3] = {0.5, 0.5, 3};
  cr_assert_eq(aswg_meshPointDistance(m, x, &d, NULL), ASW_OK);
  cr_assert_float_eq(d, 2, 1e-12);
  aswg_meshFree(m);
  aswg_envelopeFree(e);
}
