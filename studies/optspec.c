// optspec.c: the `optimize:` section of a study file (optspec.h, docs/optimize.md).
//
// The table checks each key's type and range (engine/io/yschema.c); the rules between keys
// and the rest of the study (a design variable must be a swept cockpit parameter, not zipped,
// the margin needs the capacity, ...) are checked here with the position of the key at fault.
#include "optspec.h"

#include <libfyaml.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "study.h"

// The parameters' names, sections and units from schema.h (the loader's own table is in
// study.c, which calls this file: reading them here keeps the files free of a call cycle).
typedef struct ParamRow_ {
  const char* name;
  int section;
  const char* unit;
} ParamRow;

#define OPT_PARAM_ROW_(id, nm, ky, sec, un, lo, hi, desc, plain, punit, dec) {nm, sec, un},
static const ParamRow kParam[ASWS_NPARAM] = {ASWS_PARAM_LIST(OPT_PARAM_ROW_)};
#undef OPT_PARAM_ROW_

static int paramIndex(const char* name) {
  for (int p = 0; p < ASWS_NPARAM; p++) {
    if (strcmp(kParam[p].name, name) == 0) return p;
  }
  return -1;
}

static const char* const kObjectiveValues[] = {"demand", "margin", NULL};
static const char* const kGlobalValues[] = {"none", "direct-l", "crs2", NULL};
static const char* const kLocalValues[] = {"none", "bobyqa", "cobyla", "subplex", NULL};

static const ysKey kVarName = {
    .name = "design variable", .type = YS_STRING, .flags = YS_MIN | YS_MAX, .min = 1, .max = 63};
static const ysKey kStartItem = {.name = "start value", .type = YS_NUMBER};
static const ysKey kGlobalKeys[] = {{.name = "algorithm", .type = YS_ENUM, .values = kGlobalValues},
                                    {.name = "max_evaluations",
                                     .type = YS_INTEGER,
                                     .flags = YS_MIN | YS_MAX,
                                     .min = 1,
                                     .max = ASWS_OPT_MAXEVAL},
                                    {0}};
static const ysKey kLocalKeys[] = {
    {.name = "algorithm", .type = YS_ENUM, .values = kLocalValues},
    {.name = "max_evaluations",
     .type = YS_INTEGER,
     .flags = YS_MIN | YS_MAX,
     .min = 1,
     .max = ASWS_OPT_MAXEVAL},
    {.name = "starts",
     .type = YS_INTEGER,
     .flags = YS_MIN | YS_MAX,
     .min = 1,
     .max = ASWS_OPT_MAXSTARTS},
    {.name = "xtol",
     .type = YS_NUMBER,
     .flags = YS_MIN_EXCL | YS_MAX,
     .min = 0,
     .max = 1,
     .unit = "-"},
    {.name = "ftol", .type = YS_NUMBER, .flags = YS_MIN | YS_MAX, .min = 0, .max = 1000},
    {.name = "initial_step",
     .type = YS_NUMBER,
     .flags = YS_MIN_EXCL | YS_MAX,
     .min = 0,
     .max = 1,
     .unit = "-"},
    {.name = "grid_polish", .type = YS_BOOL},
    {0}};
const ysKey asws_optKeys[] = {
    {.name = "objective", .type = YS_ENUM, .values = kObjectiveValues},
    {.name = "min_margin_Nm",
     .type = YS_NUMBER,
     .flags = YS_MIN | YS_MAX,
     .min = -200,
     .max = 200,
     .unit = "N*m"},
    {.name = "variables",
     .type = YS_SEQ,
     .flags = YS_MIN | YS_MAX,
     .min = 1,
     .max = ASWS_NPARAM,
     .item = &kVarName},
    {.name = "on_grid", .type = YS_BOOL},
    {.name = "within_joint_ranges", .type = YS_BOOL},
    {.name = "start", .type = YS_MAP, .flags = YS_ANYKEYS, .item = &kStartItem},
    {.name = "global", .type = YS_MAP, .keys = kGlobalKeys},
    {.name = "local", .type = YS_MAP, .keys = kLocalKeys},
    {.name = "seed", .type = YS_INTEGER, .flags = YS_MIN, .min = 0},
    {0}};

const char* asws_optGlobalName(int g) {
  return g >= 0 && g <= ASWS_GLOBAL_CRS2 ? kGlobalValues[g] : "?";
}

const char* asws_optLocalName(int l) {
  return l >= 0 && l <= ASWS_LOCAL_SUBPLEX ? kLocalValues[l] : "?";
}

const char* asws_optObjectiveName(int o) {
  return o == ASWS_OBJ_MARGIN ? "margin" : "demand";
}

// Defaults (docs/optimize.md, "Choosing the algorithms": measured on the shipped studies).
static void specDefaults(aswsOptSpec* o) {
  memset(o, 0, sizeof(*o));
  o->objective = ASWS_OBJ_DEMAND;
  o->global = ASWS_GLOBAL_DIRECT_L;
  o->local = ASWS_LOCAL_BOBYQA;
  o->global_maxeval = 40;
  o->local_maxeval = 30;
  o->starts = 2;
  o->xtol = 1e-3;
  o->ftol = 1e-4;
  o->initial_step = 0.1;
  o->grid_polish = 1;
}

// The parameter named by a scalar node, or -1 after a message (unknown: with a suggestion).
static int paramOf(ysCtx* c, struct fy_node* n, const char* where) {
  size_t len = 0;
  const char* t = n && fy_node_is_scalar(n) ? fy_node_get_scalar(n, &len) : NULL;
  char name[64];
  if (!t || len >= sizeof(name)) return -1;
  memcpy(name, t, len);
  name[len] = '\0';
  int p = paramIndex(name);
  if (p < 0) {
    const char* all[ASWS_NPARAM];
    for (int i = 0; i < ASWS_NPARAM; i++)
      all[i] = kParam[i].name;
    const char* sug = ys_suggest(name, all, ASWS_NPARAM);
    ys_report(c, ASW_ERR_INVALID, n, "'%s': unknown parameter '%s'%s%s%s", where, name,
              sug ? " (did you mean '" : "", sug ? sug : "", sug ? "'?)" : "");
  }
  return p;
}

// The dimension of the case set that sweeps parameter p (-1: fixed).
static int dimOf(const aswsStudy* s, int p) {
  for (int d = 0; d < s->ndims; d++) {
    for (int k = 0; k < s->dims[d].nf; k++) {
      if (s->factors[s->dims[d].factor[k]].param == p) return d;
    }
  }
  return -1;
}

// Whether design variable p can be one, with the message at node n if not.
static int checkVariable(ysCtx* c, const aswsStudy* s, int p, struct fy_node* n,
                         const char* where) {
  const ParamRow* d = &kParam[p];
  if (d->section != 0) {
    ys_report(c, ASW_ERR_INVALID, n,
              "'%s': '%s' is not a cockpit parameter (design variables are parameters of the "
              "'cockpit' section)",
              where, d->name);
    return 0;
  }
  if (s->swept[p] < 0) {
    ys_report(c, ASW_ERR_INVALID, n,
              "'%s': '%s' is not swept (a design variable's bounds are those of its sweep)", where,
              d->name);
    return 0;
  }
  const aswsFactor* f = &s->factors[s->swept[p]];
  if (!(f->hi > f->lo)) {
    ys_report(c, ASW_ERR_INVALID, n,
              "'%s': '%s' has one value (%g %s); a design variable needs a range to search", where,
              d->name, f->lo, d->unit);
    return 0;
  }
  const int dim = dimOf(s, p);
  if (dim >= 0 && s->dims[dim].nf > 1) {
    ys_report(c, ASW_ERR_INVALID, n,
              "'%s': '%s' is zipped with other parameters (sampling/zip); a design variable "
              "varies alone",
              where, d->name);
    return 0;
  }
  return 1;
}

// The design variables: those listed, else every swept cockpit parameter.
static void readVariables(ysCtx* c, aswsStudy* s, struct fy_node* on) {
  aswsOptSpec* o = &s->opt;
  struct fy_node* vars = ys_get(on, "variables");
  int chosen[ASWS_NPARAM] = {0};
  if (vars) {
    for (int i = 0; i < ys_count(vars); i++) {
      char where[64];
      snprintf(where, sizeof(where), "/optimize/variables/%d", i);
      struct fy_node* it = ys_item(vars, i);
      int p = paramOf(c, it, where);
      if (p < 0) continue;
      if (chosen[p]) {
        ys_report(c, ASW_ERR_INVALID, it, "'%s': '%s' is listed twice", where, kParam[p].name);
        continue;
      }
      if (checkVariable(c, s, p, it, where)) chosen[p] = 1;
    }
  } else {
    for (int p = 0; p < ASWS_NPARAM; p++) {
      const int dim = dimOf(s, p);
      chosen[p] = kParam[p].section == 0 && s->swept[p] >= 0 && dim >= 0 && s->dims[dim].nf == 1;
    }
    int any = 0;
    for (int p = 0; p < ASWS_NPARAM; p++)
      any |= chosen[p];
    if (!any) {
      ys_report(c, ASW_ERR_INVALID, on,
                "'/optimize': the study sweeps no cockpit parameter on its own (the design "
                "variables are the swept cockpit parameters, or those of 'variables')");
    }
  }
  o->nvar = 0;
  for (int p = 0; p < ASWS_NPARAM; p++) {
    if (!chosen[p]) continue;
    const aswsFactor* f = &s->factors[s->swept[p]];
    o->var[o->nvar] = p;
    o->lo[o->nvar] = f->lo;
    o->hi[o->nvar] = f->hi;
    o->nvar++;
  }
}

// start: {parameter: value}: design variables only, within their bounds.
static void readStart(ysCtx* c, aswsStudy* s, struct fy_node* on) {
  aswsOptSpec* o = &s->opt;
  for (int i = 0; i < o->nvar; i++)
    o->start[i] = 0.5 * (o->lo[i] + o->hi[i]);
  struct fy_node* st = ys_get(on, "start");
  if (!st || !ys_isMap(st)) return;
  o->has_start = 1;
  void* it = NULL;
  struct fy_node_pair* pr;
  while ((pr = fy_node_mapping_iterate(st, &it)) != NULL) {
    struct fy_node* kn = fy_node_pair_key(pr);
    int p = paramOf(c, kn, "/optimize/start");
    if (p < 0) continue;
    int i = 0;
    while (i < o->nvar && o->var[i] != p)
      i++;
    if (i == o->nvar) {
      ys_report(c, ASW_ERR_INVALID, kn, "'/optimize/start': '%s' is not a design variable",
                kParam[p].name);
      continue;
    }
    double v = 0;
    ys_nodeNumber(fy_node_pair_value(pr), &v);
    if (!(v >= o->lo[i] && v <= o->hi[i])) {
      ys_report(c, ASW_ERR_RANGE, fy_node_pair_value(pr),
                "'/optimize/start/%s' = %g %s is outside the variable's sweep (must be >= %g and "
                "<= %g)",
                kParam[p].name, v, kParam[p].unit, o->lo[i], o->hi[i]);
      continue;
    }
    o->start[i] = v;
  }
}

// The problems: every subject times every level of the swept dimensions without a design
// variable (product studies); an LHS study's samples have no levels to hold fixed, so there
// every swept parameter must be a design variable.
static void countProblems(ysCtx* c, aswsStudy* s, struct fy_node* on) {
  aswsOptSpec* o = &s->opt;
  int64_t n = s->nsubjects;
  for (int d = 0; d < s->ndims; d++) {
    const aswsDim* dm = &s->dims[d];
    int design = 0, subject = 0;
    for (int k = 0; k < dm->nf; k++) {
      const int p = s->factors[dm->factor[k]].param;
      if (p < 0) subject = 1;
      for (int i = 0; i < o->nvar; i++)
        design |= o->var[i] == p;
    }
    if (design || subject) continue;
    if (s->method == ASWS_LHS) {
      const int p = s->factors[dm->factor[0]].param;
      ys_report(c, ASW_ERR_INVALID, on,
                "'/optimize': '%s' is swept but not a design variable; in a study sampled by "
                "'lhs' every swept parameter must be one",
                kParam[p].name);
      return;
    }
    n *= dm->n;
    if (n > ASWS_OPT_MAXPROBLEMS) break;
  }
  if (n > ASWS_OPT_MAXPROBLEMS) {
    ys_report(c, ASW_ERR_RANGE, on,
              "'/optimize': more than %d problems (subjects x the levels of the swept parameters "
              "that are not design variables)",
              ASWS_OPT_MAXPROBLEMS);
    return;
  }
  o->nproblems = (int)n;
  const double per = (double)o->global_maxeval * (o->global != ASWS_GLOBAL_NONE) +
                     (double)o->starts * o->local_maxeval * (o->local != ASWS_LOCAL_NONE) +
                     (o->on_grid && o->grid_polish ? 2.0 * o->nvar * 64 : 0);
  if (per * (double)n > ASWS_OPT_MAXTOTAL) {
    ys_report(c, ASW_ERR_RANGE, on,
              "'/optimize': %d problems x %.0f evaluations exceed the limit of %d evaluations",
              o->nproblems, per, ASWS_OPT_MAXTOTAL);
  }
}

static void sectionHash(struct fy_node* on, char out[65]) {
  const enum fy_emitter_cfg_flags fl =
      FYECF_MODE_JSON_ONELINE | FYECF_WIDTH_INF | FYECF_NO_ENDING_NEWLINE;
  char* v = fy_emit_node_to_string(on, fl);
  asws_sha256Hex(out, v ? v : "", v ? strlen(v) : 0);
  free(v);
}

void asws_optRead(ysCtx* c, aswsStudy* s, struct fy_node* root, struct fy_node* const* param_node) {
  (void)param_node;
  aswsOptSpec* o = &s->opt;
  specDefaults(o);
  struct fy_node* on = ys_get(root, "optimize");
  if (!on || !ys_isMap(on)) return;
  o->enabled = 1;
  sectionHash(on, o->sha256);
  o->objective = ys_enum(on, "objective", kObjectiveValues, ASWS_OBJ_DEMAND);
  o->has_min_margin = ys_has(on, "min_margin_Nm");
  o->min_margin = ys_number(on, "min_margin_Nm", 0);
  o->on_grid = ys_bool(on, "on_grid", false);
  o->within_joint_ranges = ys_bool(on, "within_joint_ranges", false);
  o->seed = (uint64_t)ys_integer(on, "seed", 0);
  struct fy_node* g = ys_get(on, "global");
  struct fy_node* l = ys_get(on, "local");
  o->global = ys_enum(g, "algorithm", kGlobalValues, o->global);
  o->global_maxeval = ys_integer(g, "max_evaluations", o->global_maxeval);
  o->local = ys_enum(l, "algorithm", kLocalValues, o->local);
  o->local_maxeval = ys_integer(l, "max_evaluations", o->local_maxeval);
  o->starts = ys_integer(l, "starts", o->starts);
  o->xtol = ys_number(l, "xtol", o->xtol);
  o->ftol = ys_number(l, "ftol", o->ftol);
  o->initial_step = ys_number(l, "initial_step", o->initial_step);
  o->grid_polish = ys_bool(l, "grid_polish", o->grid_polish != 0);
  if (o->global == ASWS_GLOBAL_NONE && o->local == ASWS_LOCAL_NONE) {
    ys_report(c, ASW_ERR_INVALID, g ? g : on,
              "'/optimize': global and local algorithms are both 'none' (nothing would be "
              "searched)");
  }
  if ((o->objective == ASWS_OBJ_MARGIN || o->has_min_margin) && !s->capacity) {
    ys_report(c, ASW_ERR_INVALID,
              ys_has(on, "min_margin_Nm") ? ys_get(on, "min_margin_Nm") : ys_get(on, "objective"),
              "'/optimize': the capacity margin needs the steering capacity (task: capacity: "
              "true)");
  }
  readVariables(c, s, on);
  if (ys_errorCount(c) > 0) return;
  if (o->on_grid) {
    for (int i = 0; i < o->nvar; i++) {
      if (s->factors[s->swept[o->var[i]]].kind == ASWS_INTERVAL) {
        ys_report(c, ASW_ERR_INVALID, ys_get(on, "on_grid"),
                  "'/optimize/on_grid': '%s' is an interval (it has no levels to keep to)",
                  kParam[o->var[i]].name);
      }
    }
  }
  readStart(c, s, on);
  if (ys_errorCount(c) == 0) countProblems(c, s, on);
}
