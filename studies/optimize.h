// optimize.h: the cockpit that suits each subject best (`armsweep optimize`, docs/optimize.md).
//
// For each problem of a study with an `optimize:` section (optspec.h: a subject, and a level of
// every swept parameter that is not a design variable) the design variables are searched, in
// the unit cube of their bounds, by a global NLopt stage (DIRECT-L or CRS2) and local NLopt runs
// (BOBYQA, COBYLA or Subplex) from the best points it found, then, on the grid, a search of the
// neighbouring levels. Each evaluation is one case of the study (asws_paramCase: the case the
// runner would solve for those parameter values) through asws_solveCase.
//
// The algorithms see one finite number per evaluation: the objective (the peak demand, or minus
// the smallest margin) when the case is feasible, else ASWS_OPT_PENALTY plus a measure of how far
// it is from feasible; so infeasible and unsolved cases never stop an algorithm and never make
// it read a NaN. Problems, and the local runs of each problem, run on the OpenMP threads; each
// run is sequential and depends only on the study, so the results are the same for any number
// of threads. With a run directory every finished evaluation is appended (fsynced) to
// OUT/evaluations.jsonl; a resumed optimization replays them (same points, same values) and
// computes only what is missing; OUT/optimize.h5 is written at the end (tmp, fsync, rename).
//
// Prefix asws_ (the studies layer). Library code: nothing printed, nothing exits.
#ifndef ASWS_OPTIMIZE_H
#define ASWS_OPTIMIZE_H

#include <signal.h>
#include <stdint.h>

#include "study.h"

// What an infeasible or unsolved evaluation is worth to the algorithms: more than any feasible
// objective (a peak demand of 10^4 is beyond any arm), plus its violation (optimize.c).
#define ASWS_OPT_PENALTY 1e4

// Stages of a problem (history, evaluations.jsonl).
enum { ASWS_STAGE_GLOBAL = 0, ASWS_STAGE_LOCAL = 1, ASWS_STAGE_GRID = 2 };

// One evaluation: where the algorithm asked, what was computed there, what it was told.
typedef struct aswsOptEval_ {
  int32_t problem, stage, start, seq;  // key: problem, stage, run of the stage, call of the run
  double u[ASWS_NPARAM];               // the point in the unit cube of the bounds [nvar]
  double x[ASWS_NPARAM];  // the design values evaluated, study units [nvar] (levels on a grid)
  double value;           // what the algorithm was given (finite)
  int32_t status;         // case status (ASWS_CASE_*)
  int32_t feasible;       // every constraint holds (docs/optimize.md, "Constraints")
  int32_t cached;         // the same design values were evaluated before in this problem
  double demand;          // peak demand over the turn (NaN: no solved frame with loads)
  double margin;          // smallest capacity margin [N m] (NaN: none)
  double reach_share;     // share of the knob path in the reach envelope (NaN: not checked)
  double clearance;       // smallest arm-cockpit clearance [mm] (NaN: no cockpit mesh)
  double H_peak;          // peak ergonomic index
} aswsOptEval;

// One run of an algorithm (a global stage, a local run, a grid search) and how it ended.
typedef struct aswsOptRun_ {
  int32_t problem, stage, start;
  int32_t nlopt_result;  // nlopt_result of the run (grid search: 1 done, 5 budget spent)
  int32_t evaluations;
  double best;  // smallest value of the run
} aswsOptRun;

typedef struct aswsOptProblem_ {
  int subject;
  double p[ASWS_NPARAM];  // every parameter; the design variables at the optimum
  int64_t best;           // index into the history of the optimum (-1: no feasible point)
  int64_t evaluations;    // evaluations computed for the problem (cache hits not counted)
} aswsOptProblem;

typedef struct aswsOptResult_ {
  int nproblems;
  aswsOptProblem* problems;  // [nproblems]
  int64_t neval;
  aswsOptEval* history;  // in key order: problem, stage, start, seq
  int nruns;
  aswsOptRun* runs;
  int64_t computed;  // evaluations computed in this session
  int64_t replayed;  // evaluations taken from OUT/evaluations.jsonl
  double wall_s;
  int signal;      // the signal that stopped it (0: none)
  char msg[1024];  // the error (exit code != 0, 3)
} aswsOptResult;

typedef struct aswsOptOptions_ {
  const char* out_dir;  // run directory (NULL: nothing is written, nothing replayed)
  int threads;          // <= 0: all cores
  // Nullable: set by the caller's signal handler; evaluations in flight are dropped (the
  // appended ones stay), nothing else is written, exit 128 + signal.
  const volatile sig_atomic_t* stop;
  const char* command_line;
} aswsOptOptions;

// Optimize every problem of s (s->opt.enabled). Returns an exit code (docs/cli.md): 0 every
// problem has a feasible optimum, 3 some have none, 1 the run directory belongs to another
// study or its evaluations do not replay, 2 I/O, 4 out of memory, 128 + signal when stopped.
// r is filled in every case (free it with asws_optResultFree).
int asws_optimize(const aswsStudy* s, const aswsOptOptions* o, aswsOptResult* r);
void asws_optResultFree(aswsOptResult* r);

// The parameters and subject of problem j (the design variables at their start values).
void asws_optProblem(const aswsStudy* s, int j, double p[ASWS_NPARAM], int* subject);

// Evaluate the case of parameters p and subject on workspace d: e's metrics, status, feasibility
// and value (e's key, u and x are left as they are). Returns 0, or 1 when stop ended the case
// (e is then not an evaluation).
int asws_optEvaluate(const aswsStudy* s, aswData* d, const double p[ASWS_NPARAM], int subject,
                     const volatile sig_atomic_t* stop, aswsOptEval* e);

// Write the result as an HDF5 file (docs/hdf5.md, "optimize.h5") through path.tmp and rename.
// 0, or -1 with msg.
int asws_optWriteH5(const aswsStudy* s, const aswsOptResult* r, const char* path,
                    const char* command_line, char* msg, size_t cap);

#endif  // ASWS_OPTIMIZE_H
