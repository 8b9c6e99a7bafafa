// optspec.h: the `optimize:` section of a study file (docs/optimize.md, docs/study-format.md).
//
// What `armsweep optimize` searches for each problem (a subject, and a level of each swept
// parameter that is not a design variable): the design variables (swept cockpit parameters,
// within the bounds of their sweep, continuous or on its levels), the objective (the peak
// muscle demand over the turn, or the smallest steering-capacity margin), the constraints
// (reach, clearance, an optional minimum margin), the algorithms of its two stages, their
// evaluation budgets and tolerances, and the seed. Read by asws_optRead (studies/optspec.c)
// while the study loads, validated with file:line:col messages like every other key.
//
// Prefix asws_ (the studies layer). Values in study units (mm, deg, N*m), as the parameters.
#ifndef ASWS_OPTSPEC_H
#define ASWS_OPTSPEC_H

#include <stdint.h>

#include "armsweep_yaml.h"
#include "schema.h"

enum { ASWS_OBJ_DEMAND = 0, ASWS_OBJ_MARGIN = 1 };

// Global stage (NLopt): none, DIRECT-L (NLOPT_GN_DIRECT_L), CRS2 with local mutation
// (NLOPT_GN_CRS2_LM, seeded).
enum { ASWS_GLOBAL_NONE = 0, ASWS_GLOBAL_DIRECT_L = 1, ASWS_GLOBAL_CRS2 = 2 };

// Local stage (NLopt): none, BOBYQA, COBYLA, Subplex.
enum { ASWS_LOCAL_NONE = 0, ASWS_LOCAL_BOBYQA = 1, ASWS_LOCAL_COBYLA = 2, ASWS_LOCAL_SUBPLEX = 3 };

enum {
  ASWS_OPT_MAXEVAL = 100000,  // evaluations of one stage run, at most
  ASWS_OPT_MAXSTARTS = 16,    // local starts per problem, at most
  ASWS_OPT_MAXPROBLEMS = 100000,
  ASWS_OPT_MAXTOTAL = 10000000  // evaluations of a whole optimization, at most (memory bound)
};

typedef struct aswsOptSpec_ {
  int enabled;             // the study has an `optimize:` section
  int objective;           // ASWS_OBJ_*
  int has_min_margin;      // constraint margin_min >= min_margin
  double min_margin;       // [N m]
  int nvar;                // design variables
  int var[ASWS_NPARAM];    // their parameter indices, in parameter-table order [nvar]
  double lo[ASWS_NPARAM];  // bounds in study units [nvar] (the sweep's smallest and largest)
  double hi[ASWS_NPARAM];
  int within_joint_ranges;    // a frame beyond the subject's joint ranges makes a case infeasible
                              // (default: allowed, as the report grades it: AMBER, not RED)
  int on_grid;                // evaluate only the sweep's levels (the nearest to each point)
  int has_start;              // start of the local stage given
  double start[ASWS_NPARAM];  // [nvar], study units
  int global, local;          // ASWS_GLOBAL_*, ASWS_LOCAL_*
  int global_maxeval;         // evaluations of the global stage per problem
  int local_maxeval;          // evaluations of each local run
  int starts;                 // local runs per problem
  double xtol;                // local stage: stop when a step moves every variable by less than
                              // xtol of its range
  double ftol;                // ... or improves the objective by less than ftol (its unit)
  double initial_step;        // local stage: first step, as a share of each variable's range
  int grid_polish;            // on_grid: search the neighbouring levels after the local stage
  uint64_t seed;              // CRS2's random numbers (with the problem index)
  int nproblems;              // subjects x the levels of the swept parameters not designed
  char sha256[65];            // SHA-256 of the section as one-line JSON (the resume checks it)
} aswsOptSpec;

// The key table of the section (the study's root table names it).
extern const ysKey asws_optKeys[];

struct aswsStudy_;
struct fy_node;

// Read and check the section `optimize` of root (after the sweeps and the sampling are read):
// fills s->opt, reports problems into c at their nodes. param_node[p] is where parameter p was
// given (NULL: not given).
void asws_optRead(ysCtx* c, struct aswsStudy_* s, struct fy_node* root,
                  struct fy_node* const* param_node);

// Names of the algorithms and the objective as the study file spells them.
const char* asws_optGlobalName(int g);
const char* asws_optLocalName(int l);
const char* asws_optObjectiveName(int o);

#endif  // ASWS_OPTSPEC_H
