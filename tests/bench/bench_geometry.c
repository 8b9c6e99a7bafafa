// bench_geometry.c: the reach envelope and the arm clearance (geometry/reach.h, clearance.h).
//  - the wheel angle of a measured steering CSV per frame at 10^3, 10^5 and 3 10^6 rows;
//  - envelope build per subject (sampling + CGAL), hull and the default alpha shape;
//  - per-frame queries along the default turn: the inside test of the knob point, and the
//    4-capsule clearance against the default cockpit as a study runs it (the fixed parts of
//    geometry/cockpit-default.off through CGAL's AABB tree, the rim as the exact torus),
//    compared with the rest of the pipeline per frame (posture, velocities, loads); for
//    reference the same rim as a 96 x 12 mesh through CGAL, and the per-case set-up of each.
// One thread; medians over repeated passes. Not a test: nothing here fails on a slow machine.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armsweep.h"
#include "aswg.h"
#include "bench.h"
#include "clearance.h"
#include "reach.h"

void bench_geometry(void);

// The table row of one query: median and percentiles of its time per frame.
static void report(const char* name, double* t, int n) {
  bench_row(name, 48, t, n);
}

// Envelope build times for one subject: sampling alone, hull, alpha (each includes sampling).
static void buildTimes(const char* label, const aswModel* m) {
  enum { REPS = 3 };

  static const struct {
    int kind;
    double alpha;
  } kKinds[2] = {{ASWG_HULL, 0}, {ASWG_ALPHA, ASWG_REACH_DEFAULT_ALPHA}};

  const size_t n = ASWG_REACH_DEFAULT_SAMPLES;
  double ts[REPS], tk[2][REPS], vol[2] = {0, 0};
  double* pts = malloc(sizeof(double) * 3 * n);
  if (!pts) return;
  for (int r = 0; r < REPS; r++) {
    double t0 = bench_now();
    aswg_reachSample(pts, m, n);
    ts[r] = bench_now() - t0;
    for (int k = 0; k < 2; k++) {
      aswgEnvelope* e = NULL;
      aswError err;
      double t1 = bench_now();
      if (aswg_reachEnvelope(&e, m, n, kKinds[k].kind, kKinds[k].alpha, &err) != ASW_OK) {
        printf("  %s: %s\n", label, err.msg);
        free(pts);
        return;
      }
      tk[k][r] = bench_now() - t1;
      vol[k] = aswg_envelopeVolume(e);
      aswg_envelopeFree(e);
    }
  }
  free(pts);
  printf("  %-28s sampling %6.1f ms   hull %6.1f ms (%5.1f L)   alpha %7.1f ms (%5.1f L)\n", label,
         1e3 * bench_median(ts, REPS), 1e3 * bench_median(tk[0], REPS), 1e3 * vol[0],
         1e3 * bench_median(tk[1], REPS), 1e3 * vol[1]);
}

// The wheel angle of a measured steering CSV per frame (asw_profileEval of a table profile):
// the smoothing window is found by a binary search, so the cost hardly depends on the length
// of the series (a scan of the whole series cost 1.5 us, 116 us and 3.5 ms at these sizes).
static void csvProfileTimes(void) {
  static const int kRows[] = {1000, 100000, 3000000};
  printf("Measured steering CSV (8 s, default smoothing), wheel angle and rates per frame:\n");
  for (int k = 0; k < 3; k++) {
    const int n = kRows[k];
    aswProfile p;
    memset(&p, 0, sizeof(p));
    p.kind = ASW_PROFILE_TABLE;
    p.n = n;
    p.t = malloc(sizeof(double) * (size_t)n);
    p.theta = malloc(sizeof(double) * (size_t)n);
    if (!p.t || !p.theta) {
      asw_profileFree(&p);
      return;
    }
    for (int i = 0; i < n; i++) {
      p.t[i] = 8.0 * i / (n - 1);
      p.theta[i] = sin(p.t[i]);
    }
    p.duration = 8;
    p.smooth = 2.5 * 8.0 / (n - 1);

    enum { NF = 801, REPS = 11 };

    double t[REPS], sink = 0;
    for (int r = 0; r < REPS; r++) {
      double t0 = bench_now();
      for (int f = 0; f < NF; f++) {
        double th, d1, d2;
        asw_profileEval(&p, 8.0 * f / (NF - 1), &th, &d1, &d2);
        sink += th + d1 + d2;
      }
      t[r] = (bench_now() - t0) / NF;
    }
    printf("  %8d rows: %8.3f us per frame (checksum %.6f)\n", n, 1e6 * bench_median(t, REPS),
           sink / REPS);
    asw_profileFree(&p);
  }
  printf("\n");
}

// The per-frame queries timed along the turn, on the postures and knob points of its frames.
typedef struct {
  const aswModel* m;
  const aswgArmShape* shape;
  const aswBodies* bodies;      // per frame
  const double* knob;           // per frame (x 3)
  const aswgEnvelope* env[2];   // hull, alpha shape
  const aswgClearance* fixed;   // the fixed parts of the cockpit (no rim)
  const aswgClearance* meshed;  // the fixed parts and the rim as a mesh
  const aswgTorus* torus;       // the exact rim
  int nframe, reps;
} Queries;

enum { Q_INSIDE_HULL, Q_INSIDE_ALPHA, Q_STUDY, Q_RIM, Q_MESHED };

// Query `kind` at frame i; returns what it found (hits), for the sink.
static int query(const Queries* q, int kind, int i) {
  double dist[ASWG_NSEGMENT], dr[ASWG_NSEGMENT];
  int hit = 0, hr = 0;
  switch (kind) {
    case Q_INSIDE_HULL:
    case Q_INSIDE_ALPHA:
      return aswg_envelopeInside(q->env[kind - Q_INSIDE_HULL], q->knob + 3 * i);
    case Q_STUDY:  // what a study does per frame: the fixed parts (CGAL) and the exact rim
      aswg_clearanceEval(dist, &hit, q->fixed, q->m, q->shape, &q->bodies[i], ASW_RIGHT);
      aswg_rimClearanceEval(dr, &hr, q->torus, q->m, q->shape, &q->bodies[i], ASW_RIGHT);
      return hit + hr;
    case Q_RIM:
      aswg_rimClearanceEval(dr, &hr, q->torus, q->m, q->shape, &q->bodies[i], ASW_RIGHT);
      return hr;
    default:
      aswg_clearanceEval(dist, &hit, q->meshed, q->m, q->shape, &q->bodies[i], ASW_RIGHT);
      return hit;
  }
}

// Times query `kind` at every frame, `reps` passes; returns the number of times in t.
static int timeQuery(double* t, const Queries* q, int kind, volatile int* sink) {
  int n = 0;
  for (int r = 0; r < q->reps; r++) {
    for (int i = 0; i < q->nframe; i++) {
      double t0 = bench_now();
      *sink += query(q, kind, i);
      t[n++] = bench_now() - t0;
    }
  }
  return n;
}

void bench_geometry(void) {
  csvProfileTimes();
  aswModel m;
  aswError err;
  if (asw_loadModel(&m, "engine/models/paper.yaml", &err) != ASW_OK) {
    printf("bench_geometry: %s\n", err.msg);
    return;
  }
  printf(
      "Reach envelope build per subject, %d samples, one core (hull and alpha include the\n"
      "sampling; alpha = %.3g m^2):\n",
      ASWG_REACH_DEFAULT_SAMPLES, ASWG_REACH_DEFAULT_ALPHA);
  buildTimes("paper model (1.741 m)", &m);
  aswModel s;
  if (asw_scaleModel(&s, &m, 1.60, 60) == ASW_OK) buildTimes("scaled to 1.60 m, 60 kg", &s);
  if (asw_scaleModel(&s, &m, 1.90, 95) == ASW_OK) buildTimes("scaled to 1.90 m, 95 kg", &s);
  s = m;
  s.alpha_min[3] = -100 * M_PI / 180;  // a stiff elbow and shoulder
  s.alpha_max[3] = -40 * M_PI / 180;
  s.alpha_max[0] = 60 * M_PI / 180;
  buildTimes("elbow -100..-40, flex <= 60", &s);

  // Postures of the default turn, and the pipeline cost per frame for comparison.
  benchTurn tn;
  bench_defaultTurn(&tn, 0.5);

  enum { NF = 801, REPS = 10 };

  aswBodies* bodies = malloc(sizeof(aswBodies) * NF);
  double* knob = malloc(sizeof(double) * 3 * NF);
  double* tpipe = malloc(sizeof(double) * NF);
  aswData* d = asw_makeData(&m);
  if (!bodies || !knob || !tpipe || !d) {
    free(bodies);
    free(knob);
    free(tpipe);
    asw_freeData(d);
    return;
  }
  int np = 0;
  for (int i = 0; i < NF; i++) {
    double th, dth, ddth;
    bench_turnFrame(&tn, i, &th, &dth, &ddth);
    aswFrame f;
    double t0 = bench_now();
    asw_solveFrame(&m, d, &tn.opt, &tn.cockpit, th, dth, ddth, &f);
    asw_solveLoads(&m, d, &tn.lo, &tn.cockpit, &tn.steer, &f);
    double t1 = bench_now();
    if (i > 0) tpipe[np++] = t1 - t0;  // the cold start is not a per-frame cost
    bodies[i] = f.bodies;
    asw_knobPose(&tn.cockpit, th, knob + 3 * i, NULL, NULL, NULL, NULL);
  }
  asw_freeData(d);
  const double pipe = bench_median(tpipe, np);

  // The envelopes and the clearance handles of the queries.
  aswgEnvelope *eh = NULL, *ea = NULL;
  aswgMesh *fixed = NULL, *rim = NULL;
  aswgClearance *cl = NULL, *clf = NULL;
  double* tq = malloc(sizeof(double) * NF * REPS);
  if (!tq || aswg_reachEnvelope(&eh, &m, ASWG_REACH_DEFAULT_SAMPLES, ASWG_HULL, 0, &err) ||
      aswg_reachEnvelope(&ea, &m, ASWG_REACH_DEFAULT_SAMPLES, ASWG_ALPHA, ASWG_REACH_DEFAULT_ALPHA,
                         &err) ||
      aswg_meshLoad(&fixed, "geometry/cockpit-default.off", 0.001, &err) ||
      aswg_rimMesh(&rim, &tn.cockpit, ASWG_RIM_TUBE, &err)) {
    printf("bench_geometry: %s\n", err.msg);
    goto done;
  }
  const aswgPart parts[2] = {{fixed, "cockpit-default.off", ASWG_PART_FIXED},
                             {rim, "rim", ASWG_PART_GRIPPED}};
  if (aswg_clearanceCreate(&cl, parts, 2, &err) != ASW_OK) {
    printf("bench_geometry: %s\n", err.msg);
    goto done;
  }
  aswgArmShape shape;
  aswg_armShapeDefault(&shape, &m);
  aswgTorus torus;
  if (aswg_clearanceCreate(&clf, parts, 1, &err) != ASW_OK ||
      aswg_rimTorus(&torus, &tn.cockpit, ASWG_RIM_TUBE, &err) != ASW_OK) {
    printf("bench_geometry: %s\n", err.msg);
    goto done;
  }
  printf("\nPer-frame queries along the default turn (801 frames x %d), one core:\n", REPS);
  volatile int sink = 0;
  const Queries q = {&m, &shape, bodies, knob, {eh, ea}, clf, cl, &torus, NF, REPS};
  int n = timeQuery(tq, &q, Q_INSIDE_HULL, &sink);
  report("knob point inside test, hull", tq, n);
  n = timeQuery(tq, &q, Q_INSIDE_ALPHA, &sink);
  report("knob point inside test, alpha shape", tq, n);
  n = timeQuery(tq, &q, Q_STUDY, &sink);
  const double clear = bench_median(tq, n);
  report("4-capsule clearance: dashboard, door + exact rim", tq, n);
  n = timeQuery(tq, &q, Q_RIM, &sink);
  report("  of which the exact rim (3 capsules)", tq, n);
  n = timeQuery(tq, &q, Q_MESHED, &sink);
  report("reference: the same with the rim as a 96 x 12 mesh", tq, n);
  for (int i = 0; i < np; i++)
    tq[i] = tpipe[i];
  report("pipeline without geometry (frame + loads)", tq, np);
  printf("  clearance / pipeline per frame: %.2f (%zu fixed triangles + the torus)\n", clear / pipe,
         aswg_clearanceTriangleCount(clf, ASW_HUMERUS));
  // Per-case set-up of the rim: the torus, or a mesh and its search structure.
  {
    enum { NS = 20 };

    double ts[NS], tm[NS];
    for (int k = 0; k < NS; k++) {
      aswgTorus tt;
      double t0 = bench_now();
      aswg_rimTorus(&tt, &tn.cockpit, ASWG_RIM_TUBE, NULL);
      double t1 = bench_now();
      aswgMesh* rm = NULL;
      aswgClearance* rc = NULL;
      if (aswg_rimMesh(&rm, &tn.cockpit, ASWG_RIM_TUBE, &err) == ASW_OK) {
        aswgPart pt = {rm, "rim", ASWG_PART_GRIPPED};
        if (aswg_clearanceCreate(&rc, &pt, 1, &err) != ASW_OK) rc = NULL;
      }
      double t2 = bench_now();
      aswg_clearanceFree(rc);
      aswg_meshFree(rm);
      sink += (int)tt.R;
      ts[k] = t1 - t0;
      tm[k] = t2 - t1;
    }
    printf("  per-case rim set-up: exact torus %.3f us, 96 x 12 mesh + AABB tree %.2f ms\n",
           1e6 * bench_median(ts, NS), 1e3 * bench_median(tm, NS));
  }
  (void)sink;
done:
  aswg_clearanceFree(cl);
  aswg_clearanceFree(clf);
  aswg_meshFree(fixed);
  aswg_meshFree(rim);
  aswg_envelopeFree(eh);
  aswg_envelopeFree(ea);
  free(tq);
  free(bodies);
  free(knob);
  free(tpipe);
}
