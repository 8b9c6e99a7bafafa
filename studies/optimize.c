// optimize.c: the search of each problem's design variables (optimize.h, docs/optimize.md).
//
// A problem is searched in three stages, each a set of runs that are sequential inside and
// independent of each other: the global NLopt stage (one run), the local NLopt runs (one per
// start, from the best distinct points of the global stage), and on a grid the search of the
// neighbouring levels (one run). The stages' runs of all problems go on the OpenMP threads;
// nothing a run computes depends on another run of the same stage or on the thread it ran on,
// so the history and the optima are the same for any number of threads.
#include "optimize.h"

#include <math.h>
#include <nlopt.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "armsweep_units.h"
#include "optio.h"

//------------------------------------------------------------------------------------------------
// One evaluation

// The largest excess of a joint angle over the subject's range on any solved frame [rad] (the
// observer of the case's frames).
typedef struct {
  const aswModel* m;
  double excess;
} LimitWatch;

static int watchLimits(void* user, int i, const aswFrame* fr, const double* clear, int hit) {
  (void)i, (void)clear, (void)hit;
  LimitWatch* w = user;
  if (fr->status != ASW_FRAME_JOINT_LIMIT) return 0;
  for (int a = 0; a < ASW_NANGLE; a++) {
    const double lo = w->m->alpha_min[a] - fr->alpha[a], hi = fr->alpha[a] - w->m->alpha_max[a];
    w->excess = fmax(w->excess, fmax(lo, hi));
  }
  return 0;
}

// How far a case is from feasible (0 when feasible): the share of its frames that are not
// solved (or, with within_joint_ranges, not solved within the joint ranges, and then the
// largest excess over a joint range in rad), the share of its knob path outside the reach
// envelope, the margin missing (per N m) and the interference depth (per 10 mm). It grows with
// the distance from the feasible set, so a local algorithm that starts outside is led back in.
static double violation(const aswsOptSpec* o, const aswsOptEval* e, int nframes,
                        const aswsCaseResult* res, double excess) {
  double v = o->within_joint_ranges ? excess : 0;
  if (nframes > 0 && res) {
    const int good = res->fstatus[ASW_FRAME_OK] + res->fstatus[ASW_FRAME_OVER_CAPACITY] +
                     (o->within_joint_ranges ? 0 : res->fstatus[ASW_FRAME_JOINT_LIMIT]);
    v += (double)(nframes - good) / nframes;
  } else {
    v += 1;
  }
  if (!isnan(e->reach_share)) v += 1 - e->reach_share;
  if (o->has_min_margin) {
    v += isnan(e->margin) ? 1 : fmax(0, o->min_margin - e->margin);
  }
  if (!isnan(e->clearance) && e->clearance < 0) v += -e->clearance / 10;
  return v;
}

int asws_optEvaluate(const aswsStudy* s, aswData* d, const double p[ASWS_NPARAM], int subject,
                     const volatile sig_atomic_t* stop, aswsOptEval* e) {
  const aswsOptSpec* o = &s->opt;
  aswsCase c;
  aswProfile mj;
  asws_paramCase(s, p, subject, &c, &mj);
  aswsCaseResult res;
  LimitWatch w = {c.model, 0};
  aswStatus st = asws_solveCase(&c, d, &res, watchLimits, &w, stop, NULL);
  if (st == ASW_OK && res.stopped) return 1;
  if (st != ASW_OK) res.worst = -1;
  e->status = asws_resultStatus(c.nframes, &res);
  const double nan = (double)NAN;
  e->demand = res.nloaded > 0 ? res.demand_peak : nan;
  e->margin = res.nloaded > 0 && s->capacity ? res.margin_min : nan;
  e->reach_share = res.reach_share;
  e->clearance = s->clearance && !isnan(res.clearance_min) ? aswu_toMm(res.clearance_min) : nan;
  e->H_peak = res.nsolved > 0 ? res.H_peak : nan;
  // Constraints (docs/optimize.md): every frame solved (over capacity is a demand above 1,
  // which the objective weighs; beyond a joint range only with within_joint_ranges), the knob
  // path within reach, no interference, and the minimum margin when one is asked for.
  const double f = o->objective == ASWS_OBJ_MARGIN ? -e->margin : e->demand;
  int ok = (e->status == ASWS_CASE_OK || e->status == ASWS_CASE_OVER_CAPACITY ||
            (e->status == ASWS_CASE_JOINT_LIMIT && !o->within_joint_ranges)) &&
           isfinite(f);
  const double v =
      violation(o, e, st == ASW_OK ? c.nframes : 0, st == ASW_OK ? &res : NULL, w.excess);
  ok = ok && v == 0;
  e->feasible = ok;
  e->value = ok ? f : ASWS_OPT_PENALTY + fmin(v, ASWS_OPT_PENALTY);
  return 0;
}

//------------------------------------------------------------------------------------------------
// Problems

void asws_optProblem(const aswsStudy* s, int j, double p[ASWS_NPARAM], int* subject) {
  const aswsOptSpec* o = &s->opt;
  int subj = 0;
  if (s->method == ASWS_PRODUCT) {
    // Case index of the problem's levels with every design dimension at level 0: mixed radix
    // over the other dimensions, the last one fastest, as the product's own order.
    int64_t idx = 0, stride = 1, rest = j;
    for (int d = s->ndims - 1; d >= 0; d--) {
      const aswsDim* dm = &s->dims[d];
      int design = 0;
      for (int k = 0; k < dm->nf; k++) {
        for (int i = 0; i < o->nvar; i++)
          design |= s->factors[dm->factor[k]].param == o->var[i];
      }
      if (!design) {
        idx += (rest % dm->n) * stride;
        rest /= dm->n;
      }
      stride *= dm->n;
    }
    asws_caseParams(s, idx, p, &subj);
  } else {
    memcpy(p, s->fixed, sizeof(double) * ASWS_NPARAM);
    subj = j;
  }
  for (int i = 0; i < o->nvar; i++)
    p[o->var[i]] = o->start[i];
  *subject = subj;
}

//------------------------------------------------------------------------------------------------
// Runs

typedef struct Evals_ {
  aswsOptEval* v;
  int64_t n, cap;
} Evals;

static int evalsPush(Evals* h, const aswsOptEval* e) {
  if (h->n == h->cap) {
    int64_t cap = h->cap ? 2 * h->cap : 64;
    aswsOptEval* nv = realloc(h->v, (size_t)cap * sizeof(*nv));
    if (!nv) return -1;
    h->v = nv;
    h->cap = cap;
  }
  h->v[h->n++] = *e;
  return 0;
}

typedef struct Ctx_ {
  const aswsStudy* s;
  const aswsOptSpec* o;
  double* levels[ASWS_NPARAM];  // sorted distinct levels of each design variable (grid)
  int nlev[ASWS_NPARAM];
  aswsOptReplay* replay;  // the evaluations of an earlier session (NULL: none)
  aswsOptLog* log;        // where finished evaluations are appended (NULL: nowhere)
  const volatile sig_atomic_t* stop;
  int error;  // exit code of the first failure (0: none)
  char msg[1024];
  int64_t computed, replayed;
} Ctx;

typedef struct Run_ {
  Ctx* X;
  int problem, stage, start;
  int subject;
  double p[ASWS_NPARAM];
  aswData* d;
  nlopt_opt opt;
  Evals h;             // this run's evaluations, in call order
  const Evals* prior;  // evaluations of the problem's earlier stages (cache), nullable
  int budget;
  int halted;              // stopped by a signal or a failure
  double u0[ASWS_NPARAM];  // start (unit cube)
  aswsOptRun out;
} Run;

static void fail(Ctx* X, int code, const char* msg) {
#pragma omp critical(asws_opt_fail)
  {
    if (!X->error) {
      X->error = code;
      snprintf(X->msg, sizeof(X->msg), "%.1000s", msg);
    }
  }
}

// The design values of unit-cube point u: within the bounds, and on a grid the nearest level
// (the lower one of two as near).
static void designValues(const Ctx* X, const double* u, double* x) {
  const aswsOptSpec* o = X->o;
  for (int i = 0; i < o->nvar; i++) {
    const double t = fmin(1, fmax(0, u[i]));
    double v = o->lo[i] + t * (o->hi[i] - o->lo[i]);
    if (o->on_grid) {
      const double* L = X->levels[i];
      int lo = 0, hi = X->nlev[i] - 1;
      while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (L[mid] <= v)
          lo = mid;
        else
          hi = mid;
      }
      v = v - L[lo] <= L[hi] - v ? L[lo] : L[hi];
    }
    x[i] = v;
  }
}

static const aswsOptEval* findSame(const Evals* h, const double* x, int nvar) {
  if (!h) return NULL;
  for (int64_t k = 0; k < h->n; k++) {
    if (memcmp(h->v[k].x, x, sizeof(double) * (size_t)nvar) == 0) return &h->v[k];
  }
  return NULL;
}

// Evaluate unit-cube point u for run r (replayed, cached or computed) and keep it. Returns its
// value, or NaN when the run must end (signal, failure; the caller stops the algorithm).
static double evaluate(Run* r, const double* u) {
  Ctx* X = r->X;
  const aswsOptSpec* o = X->o;
  if (r->halted || X->error || (X->stop && *X->stop)) {
    r->halted = 1;
    return (double)NAN;
  }
  aswsOptEval e;
  memset(&e, 0, sizeof(e));
  e.problem = r->problem;
  e.stage = r->stage;
  e.start = r->start;
  e.seq = (int32_t)r->h.n;
  memcpy(e.u, u, sizeof(double) * (size_t)o->nvar);
  designValues(X, u, e.x);
  const aswsOptEval* old = X->replay ? asws_optReplayFind(X->replay, &e) : NULL;
  if (old) {
    if (memcmp(old->u, e.u, sizeof(double) * (size_t)o->nvar) != 0) {
      char m[400];
      snprintf(m, sizeof(m),
               "evaluation %d of run %d of stage %d of problem %d was recorded at another point: "
               "the evaluations were made by another study or another build; start in a new "
               "directory",
               e.seq, e.start, e.stage, e.problem);
      fail(X, 1, m);
      r->halted = 1;
      return (double)NAN;
    }
    e = *old;
#pragma omp atomic
    X->replayed++;
  } else {
    const aswsOptEval* same = findSame(&r->h, e.x, o->nvar);
    if (!same) same = findSame(r->prior, e.x, o->nvar);
    if (same) {
      aswsOptEval k = e;
      e = *same;
      memcpy(e.u, k.u, sizeof(e.u));
      e.problem = k.problem, e.stage = k.stage, e.start = k.start, e.seq = k.seq;
      e.cached = 1;
    } else {
      double p[ASWS_NPARAM];
      memcpy(p, r->p, sizeof(p));
      for (int i = 0; i < o->nvar; i++)
        p[o->var[i]] = e.x[i];
      if (asws_optEvaluate(X->s, r->d, p, r->subject, X->stop, &e) != 0) {
        r->halted = 1;
        return (double)NAN;
      }
#pragma omp atomic
      X->computed++;
    }
    if (X->log) {
      char m[1200];
      if (asws_optLogAppend(X->log, o->nvar, &e, m, sizeof(m)) != 0) {
        fail(X, 2, m);
        r->halted = 1;
        return (double)NAN;
      }
    }
  }
  if (evalsPush(&r->h, &e) != 0) {
    fail(X, 4, "out of memory");
    r->halted = 1;
    return (double)NAN;
  }
  return e.value;
}

static double nloptObjective(unsigned n, const double* u, double* grad, void* data) {
  (void)n;
  (void)grad;  // derivative-free algorithms only: never asked for
  Run* r = data;
  double v = evaluate(r, u);
  if (isnan(v)) {
    nlopt_force_stop(r->opt);
    return ASWS_OPT_PENALTY * 2;
  }
  return v;
}

static nlopt_algorithm algorithmOf(int stage, int alg) {
  if (stage == ASWS_STAGE_GLOBAL) {
    return alg == ASWS_GLOBAL_CRS2 ? NLOPT_GN_CRS2_LM : NLOPT_GN_DIRECT_L;
  }
  return alg == ASWS_LOCAL_COBYLA    ? NLOPT_LN_COBYLA
         : alg == ASWS_LOCAL_SUBPLEX ? NLOPT_LN_SBPLX
                                     : NLOPT_LN_BOBYQA;
}

// A seed per problem, so CRS2's numbers depend on the study's seed and the problem alone.
static unsigned long problemSeed(uint64_t seed, int problem) {
  return (unsigned long)(asws_hashUniform(seed, 0x6f7074u, (uint64_t)problem) * 4294967296.0);
}

static void runNlopt(Run* r, int alg) {
  const aswsOptSpec* o = r->X->o;
  const unsigned n = (unsigned)o->nvar;
  r->opt = nlopt_create(algorithmOf(r->stage, alg), n);
  if (!r->opt) {
    fail(r->X, 4, "out of memory (NLopt)");
    return;
  }
  nlopt_set_lower_bounds1(r->opt, 0);
  nlopt_set_upper_bounds1(r->opt, 1);
  nlopt_set_min_objective(r->opt, nloptObjective, r);
  nlopt_set_maxeval(r->opt, r->budget);
  if (r->stage == ASWS_STAGE_GLOBAL) {
    // NLopt's random numbers are per thread (thread-local in libnlopt): seeded here, before
    // the run, they depend on nothing but the seed and the problem.
    if (alg == ASWS_GLOBAL_CRS2) nlopt_srand(problemSeed(o->seed, r->problem));
  } else {
    nlopt_set_xtol_abs1(r->opt, o->xtol);
    nlopt_set_ftol_abs(r->opt, o->ftol);
    nlopt_set_initial_step1(r->opt, o->initial_step);
  }
  double u[ASWS_NPARAM], f = 0;
  memcpy(u, r->u0, sizeof(u));
  nlopt_result res = nlopt_optimize(r->opt, u, &f);
  r->out.nlopt_result = (int32_t)res;
  nlopt_destroy(r->opt);
  r->opt = NULL;
}

// The search of the neighbouring levels on a grid: from the best feasible point so far, every
// variable one level down and up, the first better one taken, until none is better or the
// budget is spent. A grid point is a step function to the NLopt algorithms; this settles the
// last level.
static void runGrid(Run* r, const aswsOptEval* from) {
  const Ctx* X = r->X;
  const aswsOptSpec* o = X->o;
  double best = from->value;
  int lev[ASWS_NPARAM];
  for (int i = 0; i < o->nvar; i++) {
    lev[i] = 0;
    while (lev[i] + 1 < X->nlev[i] && X->levels[i][lev[i]] < from->x[i])
      lev[i]++;
  }
  r->out.nlopt_result = 1;
  for (int moved = 1; moved;) {
    moved = 0;
    for (int i = 0; i < o->nvar && !moved; i++) {
      for (int dir = -1; dir <= 1 && !moved; dir += 2) {
        const int l = lev[i] + dir;
        if (l < 0 || l >= X->nlev[i]) continue;
        if (r->h.n >= r->budget) {
          r->out.nlopt_result = 5;
          return;
        }
        double u[ASWS_NPARAM];
        for (int k = 0; k < o->nvar; k++) {
          const double xv = k == i ? X->levels[k][l] : X->levels[k][lev[k]];
          u[k] = o->hi[k] > o->lo[k] ? (xv - o->lo[k]) / (o->hi[k] - o->lo[k]) : 0;
        }
        const double v = evaluate(r, u);
        if (isnan(v)) return;
        if (v < best) {
          best = v;
          lev[i] = l;
          moved = 1;
        }
      }
    }
  }
}

// The best feasible evaluation of a list (the first of equal values), NULL if none.
static const aswsOptEval* bestOf(const aswsOptEval* v, int64_t n, const aswsOptEval* best) {
  for (int64_t k = 0; k < n; k++) {
    if (v[k].feasible && (!best || v[k].value < best->value)) best = &v[k];
  }
  return best;
}

static int cmpValue(const void* a, const void* b) {
  const aswsOptEval* x = *(const aswsOptEval* const*)a;
  const aswsOptEval* y = *(const aswsOptEval* const*)b;
  if (x->value != y->value) return x->value < y->value ? -1 : 1;
  return (x->seq > y->seq) - (x->seq < y->seq);
}

// Starts of the local runs of a problem: the given start (or the middle of the box) when there
// is no global stage or a start was given, then the best points of the global stage that are at
// least a tenth of the range apart in some variable from every start chosen, then (no global
// stage) seeded points.
static int chooseStarts(const Ctx* X, int problem, const Evals* g, double u0[][ASWS_NPARAM]) {
  const aswsOptSpec* o = X->o;
  int ns = 0;
  if (o->has_start || !g || g->n == 0) {
    for (int i = 0; i < o->nvar; i++) {
      u0[ns][i] = o->hi[i] > o->lo[i] ? (o->start[i] - o->lo[i]) / (o->hi[i] - o->lo[i]) : 0;
    }
    ns++;
  }
  if (g && g->n > 0) {
    const aswsOptEval** order = malloc((size_t)g->n * sizeof(const aswsOptEval*));
    if (!order) return -1;
    for (int64_t k = 0; k < g->n; k++)
      order[k] = &g->v[k];
    qsort(order, (size_t)g->n, sizeof(const aswsOptEval*), cmpValue);
    for (int64_t k = 0; k < g->n && ns < o->starts; k++) {
      int apart = 1;
      for (int j = 0; j < ns && apart; j++) {
        double dmax = 0;
        for (int i = 0; i < o->nvar; i++)
          dmax = fmax(dmax, fabs(order[k]->u[i] - u0[j][i]));
        apart = dmax >= 0.1;
      }
      if (apart) memcpy(u0[ns++], order[k]->u, sizeof(double) * (size_t)o->nvar);
    }
    free(order);
  }
  for (; ns < o->starts; ns++) {
    for (int i = 0; i < o->nvar; i++) {
      u0[ns][i] = asws_hashUniform(o->seed, (uint64_t)problem,
                                   (uint64_t)ns * (uint64_t)o->nvar + (uint64_t)i);
    }
  }
  return ns;
}

//------------------------------------------------------------------------------------------------
// The optimization

static int cmpDouble(const void* a, const void* b) {
  const double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

static int gridLevels(Ctx* X) {
  const aswsStudy* s = X->s;
  for (int i = 0; i < X->o->nvar; i++) {
    const aswsFactor* f = &s->factors[s->swept[X->o->var[i]]];
    X->levels[i] = malloc(sizeof(double) * (size_t)(f->n > 0 ? f->n : 1));
    if (!X->levels[i]) return -1;
    memcpy(X->levels[i], f->values, sizeof(double) * (size_t)f->n);
    qsort(X->levels[i], (size_t)f->n, sizeof(double), cmpDouble);
    int n = 0;
    for (int k = 0; k < f->n; k++) {
      if (n == 0 || X->levels[i][k] != X->levels[i][n - 1]) X->levels[i][n++] = X->levels[i][k];
    }
    X->nlev[i] = n;
  }
  return 0;
}

static void runInit(Run* r, Ctx* X, int problem, int stage, int start) {
  memset(r, 0, sizeof(*r));
  r->X = X;
  r->problem = problem;
  r->stage = stage;
  r->start = start;
  asws_optProblem(X->s, problem, r->p, &r->subject);
  r->out.problem = problem;
  r->out.stage = stage;
  r->out.start = start;
}

static void runFinish(Run* r) {
  r->out.evaluations = (int32_t)r->h.n;
  const aswsOptEval* b = NULL;
  r->out.best = ASWS_OPT_PENALTY * 2;
  for (int64_t k = 0; k < r->h.n; k++) {
    if (!b || r->h.v[k].value < b->value) b = &r->h.v[k];
  }
  if (b) r->out.best = b->value;
}

// Run runs[0..n) on the threads (each with its own workspace); body(run) does the work.
static void runAll(Ctx* X, Run* runs, int n, int threads, void (*body)(Run*)) {
  const aswModel* m = &X->s->subjects[0].model;
#pragma omp parallel num_threads(threads)
  {
    aswData* d = asw_makeData(m);
    if (!d) fail(X, 4, "out of memory");
#pragma omp for schedule(dynamic, 1)
    for (int k = 0; k < n; k++) {
      if (!d || X->error) continue;
      runs[k].d = d;
      body(&runs[k]);
      runFinish(&runs[k]);
      runs[k].d = NULL;
    }
    asw_freeData(d);
  }
}

static void globalBody(Run* r) {
  runNlopt(r, r->X->o->global);
}

static void localBody(Run* r) {
  runNlopt(r, r->X->o->local);
}

// The grid run starts from the best feasible point of the problem's earlier stages (r->prior);
// without one there is nothing to settle.
static void gridBody(Run* r) {
  const aswsOptEval* b = r->prior ? bestOf(r->prior->v, r->prior->n, NULL) : NULL;
  if (b) runGrid(r, b);
}

// Append run k's evaluations to a problem's list (the cache of its later stages).
static int gather(Evals* dst, const Run* r) {
  for (int64_t k = 0; k < r->h.n; k++) {
    if (evalsPush(dst, &r->h.v[k]) != 0) return -1;
  }
  return 0;
}

static double nowS(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

// The result from the problems' lists (in key order already: stage by stage, run by run).
static int assemble(const Ctx* X, Evals* per, aswsOptResult* r) {
  const aswsOptSpec* o = X->o;
  int64_t total = 0;
  for (int j = 0; j < r->nproblems; j++)
    total += per[j].n;
  r->history = malloc(sizeof(aswsOptEval) * (size_t)(total > 0 ? total : 1));
  if (!r->history) return -1;
  r->neval = 0;
  for (int j = 0; j < r->nproblems; j++) {
    aswsOptProblem* pb = &r->problems[j];
    asws_optProblem(X->s, j, pb->p, &pb->subject);
    pb->best = -1;
    pb->evaluations = 0;
    const int64_t first = r->neval;
    for (int64_t k = 0; k < per[j].n; k++) {
      const aswsOptEval* e = &per[j].v[k];
      r->history[r->neval] = *e;
      if (!e->cached) pb->evaluations++;
      if (e->feasible && (pb->best < 0 || e->value < r->history[pb->best].value)) {
        pb->best = r->neval;
      }
      r->neval++;
    }
    (void)first;
    if (pb->best >= 0) {
      for (int i = 0; i < o->nvar; i++)
        pb->p[o->var[i]] = r->history[pb->best].x[i];
    }
  }
  return 0;
}

// Stage by stage: the runs of a stage for every problem, then their evaluations into the
// problems' lists (which the next stage's runs read, as the cache and for their starts).
static int searchAll(Ctx* X, int threads, aswsOptResult* res, Evals* per) {
  const aswsOptSpec* o = X->o;
  const int np = res->nproblems;
  const int maxruns = np * (o->starts > 1 ? o->starts : 1);
  Run* runs = calloc((size_t)maxruns, sizeof(Run));
  aswsOptRun* outs = calloc((size_t)np * (size_t)(o->starts + 2), sizeof(aswsOptRun));
  if (!runs || !outs) {
    free(runs);
    free(outs);
    return fail(X, 4, "out of memory"), -1;
  }
  res->runs = outs;
  res->nruns = 0;
  for (int stage = ASWS_STAGE_GLOBAL; stage <= ASWS_STAGE_GRID && !X->error; stage++) {
    int n = 0;
    if (stage == ASWS_STAGE_GLOBAL && o->global != ASWS_GLOBAL_NONE) {
      for (int j = 0; j < np; j++) {
        runInit(&runs[n], X, j, stage, 0);
        runs[n].budget = o->global_maxeval;
        for (int i = 0; i < o->nvar; i++)
          runs[n].u0[i] = 0.5;
        n++;
      }
    } else if (stage == ASWS_STAGE_LOCAL && o->local != ASWS_LOCAL_NONE) {
      for (int j = 0; j < np; j++) {
        double u0[ASWS_OPT_MAXSTARTS + 1][ASWS_NPARAM];
        int ns = chooseStarts(X, j, &per[j], u0);
        if (ns < 0) return free(runs), fail(X, 4, "out of memory"), -1;
        for (int k = 0; k < ns && k < o->starts; k++) {
          runInit(&runs[n], X, j, stage, k);
          runs[n].budget = o->local_maxeval;
          runs[n].prior = &per[j];
          memcpy(runs[n].u0, u0[k], sizeof(runs[n].u0));
          n++;
        }
      }
    } else if (stage == ASWS_STAGE_GRID && o->on_grid && o->grid_polish) {
      for (int j = 0; j < np; j++) {
        runInit(&runs[n], X, j, stage, 0);
        runs[n].budget = 2 * o->nvar * 64;
        runs[n].prior = &per[j];
        n++;
      }
    }
    if (n == 0) continue;
    runAll(X, runs, n, threads,
           stage == ASWS_STAGE_GLOBAL  ? globalBody
           : stage == ASWS_STAGE_LOCAL ? localBody
                                       : gridBody);
    // In run order (problem, then start): the lists stay in key order.
    for (int k = 0; k < n; k++) {
      if (!X->error && gather(&per[runs[k].problem], &runs[k]) != 0) fail(X, 4, "out of memory");
      if (runs[k].h.n > 0 || stage != ASWS_STAGE_GRID) outs[res->nruns++] = runs[k].out;
      free(runs[k].h.v);
      runs[k].h.v = NULL;
    }
  }
  free(runs);
  return X->error ? -1 : 0;
}

int asws_optimize(const aswsStudy* s, const aswsOptOptions* o, aswsOptResult* r) {
  memset(r, 0, sizeof(*r));
  const double t0 = nowS();
  if (!s->opt.enabled) {
    snprintf(r->msg, sizeof(r->msg), "%.900s: the study has no 'optimize' section", s->path);
    return 1;
  }
  Ctx X;
  memset(&X, 0, sizeof(X));
  X.s = s;
  X.o = &s->opt;
  X.stop = o->stop;
  const int threads = o->threads > 0 ? o->threads : omp_get_max_threads();
  r->nproblems = s->opt.nproblems;
  r->problems = calloc((size_t)r->nproblems, sizeof(aswsOptProblem));
  Evals* per = calloc((size_t)r->nproblems, sizeof(Evals));
  int rc = 0;
  if (!r->problems || !per || gridLevels(&X) != 0) {
    snprintf(r->msg, sizeof(r->msg), "out of memory");
    rc = 4;
  }
  if (rc == 0 && o->out_dir) {
    rc = asws_optOpenDir(s, o->out_dir, o->command_line, &X.replay, &X.log, r->msg, sizeof(r->msg));
  }
  if (rc == 0) {
    searchAll(&X, threads, r, per);
    if (X.error) {
      rc = X.error;
      snprintf(r->msg, sizeof(r->msg), "%s", X.msg);
    } else if (o->stop && *o->stop) {
      r->signal = (int)*o->stop;
      rc = 128 + r->signal;
    } else if (assemble(&X, per, r) != 0) {
      rc = 4;
      snprintf(r->msg, sizeof(r->msg), "out of memory");
    }
  }
  r->computed = X.computed;
  r->replayed = X.replayed;
  if (rc == 0 && o->out_dir) {
    char path[4200];
    snprintf(path, sizeof(path), "%s/optimize.h5", o->out_dir);
    if (asws_optWriteH5(s, r, path, o->command_line, r->msg, sizeof(r->msg)) != 0) rc = 2;
  }
  if (rc == 0) {
    for (int j = 0; j < r->nproblems; j++) {
      if (r->problems[j].best < 0) rc = 3;
    }
  }
  asws_optReplayFree(X.replay);
  asws_optLogClose(X.log);
  for (int j = 0; per && j < r->nproblems; j++)
    free(per[j].v);
  free(per);
  for (int i = 0; i < ASWS_NPARAM; i++)
    free(X.levels[i]);
  r->wall_s = nowS() - t0;
  return rc;
}

void asws_optResultFree(aswsOptResult* r) {
  if (!r) return;
  free(r->problems);
  free(r->history);
  free(r->runs);
  memset(r, 0, sizeof(*r));
}
