// test_optimize.c: `armsweep optimize` in the library (studies/optimize.c, optio.c, optspec.c):
// the grid optimum of a fine sweep reached with at least ten times fewer evaluations, the
// constraints at the optimum checked on the case itself, an infeasible start, the same result
// on one and two threads, and a resume from a log cut short. The command line, kills and the
// HDF5 file: tests/studies/e2e_optimize.sh.
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fixtures.h"
#include "optimize.h"
#include "study.h"

// A two-variable study whose grid is fine enough to stand for the continuous optimum: 31 knob
// positions x 17 knob heights (527 cases) on the corrected model, a short turn at 10 Hz.
#define FINE_STUDY                                      \
  "study: opt-fine\n"                                   \
  "model: corrected\n"                                  \
  "task:\n"                                             \
  "  turn: {from_deg: 0, to_deg: 120, duration_s: 4}\n" \
  "  rate_hz: 10\n"                                     \
  "  steering: {mode: torque, torque_Nm: 1.0}\n"        \
  "cockpit:\n"                                          \
  "  knob_angle_deg: {from: -150, to: 0, step: 5}\n"    \
  "  knob_height_mm: {from: 20, to: 100, step: 5}\n"

// The optimize section's head of the tests on FINE_STUDY: only cases within the joint ranges are
// feasible. The reference arm exceeds a joint range on four fifths of this grid; the feasible
// rest has a smooth optimum, the whole grid's lowest demand sits alone in a corner of it (see
// docs/optimize.md, "What the tests compare").
#define OPT_HEAD "optimize:\n  within_joint_ranges: true\n"

// The tolerance of the comparison with the grid optimum: half a percent of the capacity in the
// peak demand (the demand is a ratio to the activation ceiling).
#define DEMAND_TOL 0.005

static void load(aswsStudy* s, const char* text) {
  aswError err;
  aswStatus st = asws_loadStudyString(s, text, strlen(text), "opt.yaml", fixture_root(),
                                      fixture_modelsDir(), &err);
  cr_assert_eq(st, ASW_OK, "study did not load:\n%s", err.msg);
}

static char* withOptimize(const char* base, const char* section) {
  size_t n = strlen(base) + strlen(section) + 2;
  char* t = malloc(n);
  cr_assert_not_null(t);
  snprintf(t, n, "%s%s", base, section);
  return t;
}

// The grid optimum by the sweep itself: every case of the study, the feasible one of smallest
// demand (the same feasibility as the optimizer's, checked separately below).
typedef struct {
  double demand;
  int64_t idx;
  int64_t first_infeasible;
  int64_t cases;
} GridBest;

static GridBest gridBest(const aswsStudy* s) {
  GridBest g = {INFINITY, -1, -1, s->ncases};
  aswData* d = asw_makeData(&s->subjects[0].model);
  cr_assert_not_null(d);
  for (int64_t i = 0; i < s->ncases; i++) {
    double p[ASWS_NPARAM];
    int subj;
    asws_caseParams(s, i, p, &subj);
    aswsOptEval e;
    memset(&e, 0, sizeof(e));
    cr_assert_eq(asws_optEvaluate(s, d, p, subj, NULL, &e), 0);
    if (e.feasible && e.demand < g.demand) g.demand = e.demand, g.idx = i;
    if (!e.feasible && g.first_infeasible < 0) g.first_infeasible = i;
  }
  asw_freeData(d);
  return g;
}

// The constraints at a point, from the case itself (not from the optimizer's bookkeeping):
// every frame solved (within the joint ranges when the study asks for it), the case status
// accordingly, the demand as reported.
static void checkFeasibleCase(const aswsStudy* s, const aswsOptProblem* pb, double demand) {
  aswsCase c;
  aswProfile mj;
  asws_paramCase(s, pb->p, pb->subject, &c, &mj);
  aswData* d = asw_makeData(c.model);
  aswsCaseResult res;
  cr_assert_eq(asws_solveCase(&c, d, &res, NULL, NULL, NULL, NULL), ASW_OK);
  asw_freeData(d);
  const int limits = s->opt.within_joint_ranges;
  cr_expect_eq(res.fstatus[ASW_FRAME_OK] + res.fstatus[ASW_FRAME_OVER_CAPACITY] +
                   (limits ? 0 : res.fstatus[ASW_FRAME_JOINT_LIMIT]),
               c.nframes, "frames not solved at the optimum");
  const int st = asws_resultStatus(c.nframes, &res);
  cr_expect(st == ASWS_CASE_OK || st == ASWS_CASE_OVER_CAPACITY ||
                (!limits && st == ASWS_CASE_JOINT_LIMIT),
            "status %d at the optimum", st);
  cr_expect(res.demand_peak == demand, "demand %.17g at the optimum, %.17g reported",
            res.demand_peak, demand);
  if (s->opt.has_min_margin) {
    cr_expect(res.margin_min >= s->opt.min_margin, "margin %g below the minimum %g", res.margin_min,
              s->opt.min_margin);
  }
}

static int run(const aswsStudy* s, int threads, const char* dir, aswsOptResult* r) {
  aswsOptOptions o;
  memset(&o, 0, sizeof(o));
  o.threads = threads;
  o.out_dir = dir;
  o.command_line = "test_optimize";
  return asws_optimize(s, &o, r);
}

static const aswsOptEval* optimum(const aswsOptResult* r, int j) {
  cr_assert_geq(r->problems[j].best, 0, "problem %d has no feasible point", j);
  return &r->history[r->problems[j].best];
}

// Load FINE_STUDY with an optimize section, optimize it on `threads` threads (it must end with
// a feasible optimum) and return that optimum. Free with finish().
static const aswsOptEval* optimizeFine(aswsStudy* s, aswsOptResult* r, const char* section,
                                       int threads) {
  char* t = withOptimize(FINE_STUDY, section);
  load(s, t);
  free(t);
  int rc = run(s, threads, NULL, r);
  cr_assert_eq(rc, 0, "rc %d: %s", rc, r->msg);
  return optimum(r, 0);
}

static void finish(aswsStudy* s, aswsOptResult* r) {
  asws_optResultFree(r);
  asws_freeStudy(s);
}

// The fine sweep and the optimizer on the same grid (on_grid: its levels only) and in the
// continuous box: both within DEMAND_TOL of the grid optimum (the continuous one may be lower:
// it is not held to the levels), with at most a tenth of the sweep's evaluations.
Test(optimize, reaches_grid_optimum_with_tenfold_fewer_evaluations, .timeout = 300) {
  aswsStudy s;
  aswsOptResult r;
  const aswsOptEval* e = optimizeFine(&s, &r,
                                      OPT_HEAD
                                      "  on_grid: true\n"
                                      "  global: {algorithm: direct-l, max_evaluations: 30}\n"
                                      "  local: {algorithm: bobyqa, max_evaluations: 15, "
                                      "starts: 1}\n",
                                      2);
  GridBest g = gridBest(&s);
  cr_assert_geq(g.idx, 0, "no feasible case in the sweep");
  cr_log_info(
      "grid optimum %.6f (case %lld of %lld); optimizer on the grid %.6f in %lld "
      "evaluations",
      g.demand, (long long)g.idx, (long long)g.cases, e->demand,
      (long long)r.problems[0].evaluations);
  cr_expect_leq(e->demand, g.demand + DEMAND_TOL);
  cr_expect_geq(e->demand, g.demand, "below the grid optimum while on the grid");
  cr_expect_leq(r.problems[0].evaluations * 10, g.cases, "%lld evaluations for %lld cases",
                (long long)r.problems[0].evaluations, (long long)g.cases);
  cr_expect_eq(r.computed, r.problems[0].evaluations);
  checkFeasibleCase(&s, &r.problems[0], e->demand);
  finish(&s, &r);

  // The continuous box: the default algorithms and starts, budgets within a tenth of the grid.
  e = optimizeFine(&s, &r,
                   OPT_HEAD "  global: {max_evaluations: 30}\n  local: {max_evaluations: 10}\n", 2);
  cr_log_info("continuous optimum %.6f at %g deg, %g mm in %lld evaluations", e->demand, e->x[0],
              e->x[1], (long long)r.problems[0].evaluations);
  cr_expect_leq(e->demand, g.demand + DEMAND_TOL);
  cr_expect_leq(r.problems[0].evaluations * 10, g.cases);
  checkFeasibleCase(&s, &r.problems[0], e->demand);
  finish(&s, &r);
}

// A minimum margin the optimum must keep: it holds at the optimum found, and no evaluation that
// breaks it is counted feasible (joint ranges allowed, so that the margin alone decides).
Test(optimize, margin_constraint_holds, .timeout = 300) {
  aswsStudy s;
  aswsOptResult r;
  const aswsOptEval* e = optimizeFine(&s, &r,
                                      "optimize:\n"
                                      "  objective: margin\n"
                                      "  min_margin_Nm: 20\n"
                                      "  global: {max_evaluations: 25}\n"
                                      "  local: {max_evaluations: 12, starts: 1}\n",
                                      2);
  cr_expect_geq(e->margin, 20);
  cr_expect_eq(e->value, -e->margin, "the objective is minus the margin");
  int below = 0;
  for (int64_t k = 0; k < r.neval; k++) {
    const aswsOptEval* h = &r.history[k];
    cr_expect(isfinite(h->value), "evaluation %lld gave the optimizer %g", (long long)k, h->value);
    if (h->feasible) cr_expect_geq(h->margin, 20);
    if (!h->feasible) cr_expect_geq(h->value, ASWS_OPT_PENALTY);
    below += !isnan(h->margin) && h->margin < 20;
  }
  cr_expect_gt(below, 0, "the constraint was never active: the test shows nothing");
  checkFeasibleCase(&s, &r.problems[0], e->demand);
  finish(&s, &r);
}

// A local run from an infeasible start (the knob where the arm cannot follow it): the values
// it sees stay finite, it is led into the feasible set, and finds a feasible optimum.
Test(optimize, infeasible_start_is_handled, .timeout = 300) {
  aswsStudy s;
  load(&s, FINE_STUDY);
  aswData* d = asw_makeData(&s.subjects[0].model);
  double p[ASWS_NPARAM];
  int subj;
  asws_caseParams(&s, 0, p, &subj);
  p[ASWS_P_KNOB_ANGLE] = 0;
  p[ASWS_P_KNOB_HEIGHT] = 20;
  aswsOptEval e0;
  memset(&e0, 0, sizeof(e0));
  s.opt.within_joint_ranges = 1;
  cr_assert_eq(asws_optEvaluate(&s, d, p, subj, NULL, &e0), 0);
  asw_freeData(d);
  cr_assert(!e0.feasible, "the start is feasible (status %d): the test shows nothing", e0.status);
  asws_freeStudy(&s);
  aswsOptResult r;
  const aswsOptEval* e = optimizeFine(&s, &r,
                                      OPT_HEAD
                                      "  start: {knob_angle_deg: 0, knob_height_mm: 20}\n"
                                      "  global: {algorithm: none}\n"
                                      "  local: {algorithm: bobyqa, max_evaluations: 40, "
                                      "starts: 1}\n",
                                      1);
  cr_assert_gt(r.neval, 1);
  cr_expect(!r.history[0].feasible, "the first evaluation is the start");
  cr_expect_geq(r.history[0].value, ASWS_OPT_PENALTY);
  for (int64_t k = 0; k < r.neval; k++)
    cr_expect(isfinite(r.history[k].value));
  cr_log_info("from the infeasible start (status %d): feasible after %lld evaluations, demand %g",
              e0.status, (long long)(r.problems[0].best + 1), e->demand);
  checkFeasibleCase(&s, &r.problems[0], e->demand);
  finish(&s, &r);
}

// Two subjects (two problems), CRS2 (random) and two local starts: one thread and two give the
// same history bit for bit, and another seed gives another CRS2 sequence.
#define TWO_SUBJECTS                                    \
  "study: opt-threads\n"                                \
  "model: corrected\n"                                  \
  "task:\n"                                             \
  "  turn: {from_deg: 0, to_deg: 90, duration_s: 3}\n"  \
  "  rate_hz: 10\n"                                     \
  "  steering: {mode: torque, torque_Nm: [0.5, 1.5]}\n" \
  "cockpit:\n"                                          \
  "  knob_angle_deg: {from: -150, to: 0, step: 30}\n"   \
  "  knob_height_mm: [30, 90]\n"                        \
  "subjects:\n"                                         \
  "  - profile: reference\n"                            \
  "  - profile: c7_tetraplegia\n"

static void sameHistory(const aswsOptResult* a, const aswsOptResult* b) {
  cr_assert_eq(a->neval, b->neval);
  cr_assert_eq(a->nruns, b->nruns);
  for (int64_t k = 0; k < a->neval; k++) {
    cr_assert(memcmp(&a->history[k], &b->history[k], sizeof(aswsOptEval)) == 0,
              "evaluation %lld differs", (long long)k);
  }
  for (int j = 0; j < a->nproblems; j++) {
    cr_assert_eq(a->problems[j].best, b->problems[j].best);
    cr_assert(memcmp(a->problems[j].p, b->problems[j].p, sizeof(a->problems[j].p)) == 0);
  }
}

Test(optimize, same_result_for_any_thread_count, .timeout = 300) {
  static const char sec[] =
      "optimize:\n"
      "  global: {algorithm: crs2, max_evaluations: 20}\n"
      "  local: {algorithm: cobyla, max_evaluations: 8, starts: 2}\n"
      "  seed: %d\n";
  char opt[256];
  snprintf(opt, sizeof(opt), sec, 7);
  char* t = withOptimize(TWO_SUBJECTS, opt);
  aswsStudy s;
  load(&s, t);
  cr_assert_eq(s.opt.nproblems, 4, "2 subjects x 2 torques");
  aswsOptResult r1, r2;
  cr_assert_eq(run(&s, 1, NULL, &r1) & ~3, 0, "%s", r1.msg);
  cr_assert_eq(run(&s, 2, NULL, &r2) & ~3, 0, "%s", r2.msg);
  sameHistory(&r1, &r2);
  asws_optResultFree(&r2);
  asws_freeStudy(&s);
  free(t);
  // Another seed: another CRS2 population (the seed is not ignored).
  snprintf(opt, sizeof(opt), sec, 8);
  t = withOptimize(TWO_SUBJECTS, opt);
  load(&s, t);
  cr_assert_eq(run(&s, 2, NULL, &r2) & ~3, 0, "%s", r2.msg);
  cr_expect(memcmp(r1.history[1].u, r2.history[1].u, sizeof(double) * 2) != 0,
            "seeds 7 and 8 gave the same CRS2 points");
  asws_optResultFree(&r1);
  asws_optResultFree(&r2);
  asws_freeStudy(&s);
  free(t);
}

// A log cut short (half its lines and half a line, as a kill leaves it): the next session
// replays what is there, computes the rest, and ends with the same history as one session.
Test(optimize, resume_from_a_cut_log_gives_the_same_optimum, .timeout = 300) {
  char* t = withOptimize(TWO_SUBJECTS,
                         "optimize:\n"
                         "  global: {max_evaluations: 15}\n"
                         "  local: {max_evaluations: 8, starts: 2}\n");
  aswsStudy s;
  load(&s, t);
  char dir[] = "/tmp/armsweep-opt-XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  aswsOptResult whole, again;
  cr_assert_eq(run(&s, 2, NULL, &whole) & ~3, 0, "%s", whole.msg);
  cr_assert_eq(run(&s, 2, dir, &again) & ~3, 0, "%s", again.msg);
  sameHistory(&whole, &again);
  asws_optResultFree(&again);
  // Cut the log: its first half and half of the next line.
  char log[256];
  snprintf(log, sizeof(log), "%s/evaluations.jsonl", dir);
  size_t len;
  char* text = fixture_readAll(log, &len);
  cr_assert_not_null(text);
  size_t lines = 0, cut = 0;
  for (size_t k = 0; k < len; k++)
    lines += text[k] == '\n';
  for (size_t k = 0, seen = 0; k < len && !cut; k++) {
    if (text[k] == '\n' && ++seen == lines / 2) cut = k + 1 + 20;
  }
  FILE* f = fopen(log, "wb");
  cr_assert_not_null(f);
  fwrite(text, 1, cut, f);
  fclose(f);
  free(text);
  cr_assert_eq(run(&s, 1, dir, &again) & ~3, 0, "%s", again.msg);
  cr_expect_eq(again.replayed, (int64_t)(lines / 2));
  cr_expect_gt(again.computed, 0);
  sameHistory(&whole, &again);
  asws_optResultFree(&again);
  // Everything there now: nothing computed.
  cr_assert_eq(run(&s, 2, dir, &again) & ~3, 0, "%s", again.msg);
  cr_expect_eq(again.computed, 0);
  sameHistory(&whole, &again);
  asws_optResultFree(&again);
  asws_optResultFree(&whole);
  asws_freeStudy(&s);
  free(t);
  // Another study in the same directory is refused.
  t = withOptimize(TWO_SUBJECTS, "optimize:\n  global: {max_evaluations: 16}\n");
  load(&s, t);
  cr_expect_eq(run(&s, 1, dir, &again), 1);
  cr_expect(strstr(again.msg, "its optimize section") != NULL, "%s", again.msg);
  asws_optResultFree(&again);
  asws_freeStudy(&s);
  free(t);
  char cmd[300];
  snprintf(cmd, sizeof(cmd), "rm -rf '%s'", dir);
  cr_assert_eq(system(cmd), 0);
}

// The problems of a product study: the subject and every level of the swept parameters that
// are not design variables, in the product's order.
Test(optimize, problems_are_subjects_times_other_levels) {
  char* t = withOptimize(TWO_SUBJECTS, "optimize: {variables: [knob_angle_deg]}\n");
  aswsStudy s;
  load(&s, t);
  cr_assert_eq(s.opt.nvar, 1);
  cr_assert_eq(s.opt.nproblems, 8, "2 subjects x 2 torques x 2 heights");
  double p[ASWS_NPARAM];
  int subj;
  asws_optProblem(&s, 5, p, &subj);
  cr_expect_eq(subj, 1);
  cr_expect_eq(p[ASWS_P_TORQUE], 1.5);
  cr_expect_eq(p[ASWS_P_KNOB_HEIGHT], 30);
  cr_expect_eq(p[ASWS_P_KNOB_ANGLE], -75, "the start: the middle of the sweep");
  asws_freeStudy(&s);
  free(t);
}

// Reach and clearance: the wheel from 400 mm to 2000 mm forward of the shoulder (far beyond
// reach) with the reach filter and the default cockpit mesh. Filtered cases are infeasible, the
// optimum is within reach and clears the cockpit.
Test(optimize, reach_and_clearance_constraints_hold, .timeout = 300) {
  static const char text[] =
      "study: opt-reach\n"
      "model: paper\n"
      "task:\n"
      "  turn: {from_deg: 0, to_deg: 60, duration_s: 1}\n"
      "  rate_hz: 10\n"
      "cockpit:\n"
      "  center_x_mm: {from: 400, to: 2000, count: 9}\n"
      "  knob_angle_deg: {from: -120, to: -60, step: 15}\n"
      "geometry:\n"
      "  reach_filter: true\n"
      "  reach_kind: hull\n"
      "  reach_samples: 20000\n"
      "  cockpit_mesh: geometry/cockpit-default.off\n"
      "optimize:\n"
      "  global: {max_evaluations: 20}\n"
      "  local: {max_evaluations: 10, starts: 1}\n";
  aswsStudy s;
  load(&s, text);
  aswsOptResult r;
  int rc = run(&s, 2, NULL, &r);
  cr_assert_eq(rc, 0, "rc %d: %s", rc, r.msg);
  const aswsOptEval* e = optimum(&r, 0);
  cr_expect_eq(e->reach_share, 1);
  cr_expect(e->clearance >= 0, "clearance %g mm at the optimum", e->clearance);
  int out = 0;
  for (int64_t k = 0; k < r.neval; k++) {
    const aswsOptEval* h = &r.history[k];
    if (h->status == ASWS_CASE_OUT_OF_REACH) {
      out++;
      cr_expect(!h->feasible);
      cr_expect_gt(h->value, ASWS_OPT_PENALTY, "the share outside is in the violation");
    }
  }
  cr_expect_gt(out, 0, "no evaluation out of reach: the test shows nothing");
  checkFeasibleCase(&s, &r.problems[0], e->demand);
  finish(&s, &r);
}
