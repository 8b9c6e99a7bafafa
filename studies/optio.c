// optio.c: an optimization's run directory (optio.h): its manifest, its evaluations log and
// their replay, and optimize.h5.
//
// Crash safety as for a sweep (docs/hdf5.md): each evaluation line is appended and fsynced
// before the optimizer goes on, so a kill loses at most the evaluations in flight (and may cut
// the last line short, which the next session drops); optimize.h5 is written to a .tmp file,
// fsynced and renamed, so it is either the previous complete file or the new one.
#include "optio.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <fcntl.h>
#include <hdf5.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "armsweep_io.h"
#include "h5attr.h"

#define MANIFEST_FORMAT "armsweep-optimize-1"
// Bytes of an evaluations log, at most (about 300 bytes a line for the largest budget).
#define MAX_LOG_BYTES (4ll << 30)

struct aswsOptReplay_ {
  aswsOptEval* v;  // sorted by key
  int64_t n;
};

struct aswsOptLog_ {
  char path[4200];
  int lockfd;
};

//------------------------------------------------------------------------------------------------
// Keys

static int cmpKey(const void* a, const void* b) {
  const aswsOptEval* x = a;
  const aswsOptEval* y = b;
  if (x->problem != y->problem) return x->problem < y->problem ? -1 : 1;
  if (x->stage != y->stage) return x->stage < y->stage ? -1 : 1;
  if (x->start != y->start) return x->start < y->start ? -1 : 1;
  return (x->seq > y->seq) - (x->seq < y->seq);
}

const aswsOptEval* asws_optReplayFind(const aswsOptReplay* r, const aswsOptEval* e) {
  if (!r || r->n == 0) return NULL;
  return bsearch(e, r->v, (size_t)r->n, sizeof(*r->v), cmpKey);
}

void asws_optReplayFree(aswsOptReplay* r) {
  if (!r) return;
  free(r->v);
  free(r);
}

//------------------------------------------------------------------------------------------------
// The log

// A number as JSON: %.17g gives the same double back (strtod), NaN and infinities are null.
static size_t jsonNum(char* out, size_t cap, double v) {
  int w = isfinite(v) ? snprintf(out, cap, "%.17g", v) : snprintf(out, cap, "null");
  return w > 0 && (size_t)w < cap ? (size_t)w : 0;
}

static size_t jsonVec(char* out, size_t cap, const double* v, int n) {
  size_t k = 0;
  out[k++] = '[';
  for (int i = 0; i < n && k + 32 < cap; i++) {
    if (i) out[k++] = ',';
    k += jsonNum(out + k, cap - k, v[i]);
  }
  out[k++] = ']';
  out[k] = '\0';
  return k;
}

int asws_optLogAppend(aswsOptLog* l, int nvar, const aswsOptEval* e, char* msg, size_t cap) {
  char line[2048], u[700], x[700], num[5][40];
  jsonVec(u, sizeof(u), e->u, nvar);
  jsonVec(x, sizeof(x), e->x, nvar);
  jsonNum(num[0], sizeof(num[0]), e->demand);
  jsonNum(num[1], sizeof(num[1]), e->margin);
  jsonNum(num[2], sizeof(num[2]), e->reach_share);
  jsonNum(num[3], sizeof(num[3]), e->clearance);
  jsonNum(num[4], sizeof(num[4]), e->H_peak);
  snprintf(line, sizeof(line),
           "{\"p\":%d,\"s\":%d,\"k\":%d,\"n\":%d,\"u\":%s,\"x\":%s,\"v\":%.17g,\"st\":%d,"
           "\"fe\":%d,\"c\":%d,\"d\":%s,\"m\":%s,\"r\":%s,\"cl\":%s,\"h\":%s}",
           e->problem, e->stage, e->start, e->seq, u, x, e->value, e->status, e->feasible,
           e->cached, num[0], num[1], num[2], num[3], num[4]);
  int rc;
#pragma omp critical(asws_opt_log)
  rc = aswio_appendLine(l->path, line, msg, cap);
  return rc == ASWIO_OK ? 0 : -1;
}

void asws_optLogClose(aswsOptLog* l) {
  if (!l) return;
  if (l->lockfd >= 0) close(l->lockfd);  // releases the flock
  free(l);
}

//------------------------------------------------------------------------------------------------
// Reading the log back

static int intField(const cJSON* j, const char* key, int lo, int hi, int32_t* out) {
  const cJSON* v = cJSON_GetObjectItemCaseSensitive(j, key);
  if (!cJSON_IsNumber(v) || v->valuedouble != floor(v->valuedouble) || v->valuedouble < lo ||
      v->valuedouble > hi) {
    return -1;
  }
  *out = (int32_t)v->valuedouble;
  return 0;
}

// A number or null (NaN); -1 for anything else.
static int numField(const cJSON* j, const char* key, double* out) {
  const cJSON* v = cJSON_GetObjectItemCaseSensitive(j, key);
  if (cJSON_IsNull(v)) {
    *out = (double)NAN;
    return 0;
  }
  if (!cJSON_IsNumber(v) || !isfinite(v->valuedouble)) return -1;
  *out = v->valuedouble;
  return 0;
}

static int vecField(const cJSON* j, const char* key, int n, double* out) {
  const cJSON* a = cJSON_GetObjectItemCaseSensitive(j, key);
  if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) != n) return -1;
  int i = 0;
  const cJSON* it;
  cJSON_ArrayForEach(it, a) {
    if (!cJSON_IsNumber(it) || !isfinite(it->valuedouble)) return -1;
    out[i++] = it->valuedouble;
  }
  return 0;
}

// One line into e; the name of the field at fault, or NULL.
static const char* parseLine(const aswsStudy* s, const char* t, size_t n, aswsOptEval* e) {
  const aswsOptSpec* o = &s->opt;
  cJSON* j = cJSON_ParseWithLength(t, n);
  if (!j || !cJSON_IsObject(j)) {
    cJSON_Delete(j);
    return "the line (not a JSON object)";
  }
  memset(e, 0, sizeof(*e));
  const char* bad = NULL;
  int32_t v32 = 0;
  if (intField(j, "p", 0, o->nproblems - 1, &e->problem))
    bad = "p";
  else if (intField(j, "s", 0, ASWS_STAGE_GRID, &e->stage))
    bad = "s";
  else if (intField(j, "k", 0, ASWS_OPT_MAXSTARTS, &e->start))
    bad = "k";
  else if (intField(j, "n", 0, ASWS_OPT_MAXEVAL, &e->seq))
    bad = "n";
  else if (vecField(j, "u", o->nvar, e->u))
    bad = "u";
  else if (vecField(j, "x", o->nvar, e->x))
    bad = "x";
  else if (numField(j, "v", &e->value) || isnan(e->value))
    bad = "v";
  else if (intField(j, "st", 0, ASWS_NCASE_STATUS - 1, &e->status))
    bad = "st";
  else if (intField(j, "fe", 0, 1, &e->feasible))
    bad = "fe";
  else if (intField(j, "c", 0, 1, &v32))
    bad = "c";
  else if (numField(j, "d", &e->demand))
    bad = "d";
  else if (numField(j, "m", &e->margin))
    bad = "m";
  else if (numField(j, "r", &e->reach_share))
    bad = "r";
  else if (numField(j, "cl", &e->clearance))
    bad = "cl";
  else if (numField(j, "h", &e->H_peak))
    bad = "h";
  e->cached = v32;
  cJSON_Delete(j);
  return bad;
}

// Cut a last line that a kill left without its newline (so the next append starts a line).
static int cutTail(const char* path, size_t keep, char* msg, size_t cap) {
  int fd = open(path, O_WRONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0 || ftruncate(fd, (off_t)keep) != 0 || fsync(fd) != 0) {
    snprintf(msg, cap, "%s: cannot cut its unfinished last line: %s", path, strerror(errno));
    if (fd >= 0) close(fd);
    return -1;
  }
  close(fd);
  return 0;
}

static int readLog(const aswsStudy* s, const char* path, aswsOptReplay* r, char* msg, size_t cap) {
  struct stat st;
  if (lstat(path, &st) != 0 && errno == ENOENT) return 0;
  char* buf = NULL;
  size_t len = 0;
  if (aswio_readInput(&buf, &len, path, MAX_LOG_BYTES, "evaluations file", msg, cap) != ASWIO_OK) {
    return 2;
  }
  size_t end = len;
  while (end > 0 && buf[end - 1] != '\n')
    end--;
  if (end < len && cutTail(path, end, msg, cap) != 0) {
    free(buf);
    return 2;
  }
  int64_t lines = 0;
  for (size_t k = 0; k < end; k++)
    lines += buf[k] == '\n';
  if (lines > ASWS_OPT_MAXTOTAL) {
    snprintf(msg, cap, "%s: %lld lines, more than this study's evaluations can be", path,
             (long long)lines);
    free(buf);
    return 1;
  }
  r->v = malloc(sizeof(aswsOptEval) * (size_t)(lines > 0 ? lines : 1));
  if (!r->v) {
    free(buf);
    snprintf(msg, cap, "out of memory");
    return 4;
  }
  int rc = 0;
  size_t at = 0;
  for (int64_t ln = 1; at < end && rc == 0; ln++) {
    const char* nl = memchr(buf + at, '\n', end - at);
    const size_t n = (size_t)(nl - (buf + at));
    const char* bad = parseLine(s, buf + at, n, &r->v[r->n]);
    if (bad) {
      snprintf(msg, cap,
               "%s:%lld: error: field '%s' is missing or out of range (a damaged file, or one "
               "of another study: start in a new directory)",
               path, (long long)ln, bad);
      rc = 1;
    } else {
      r->n++;
    }
    at += n + 1;
  }
  free(buf);
  if (rc == 0) {
    qsort(r->v, (size_t)r->n, sizeof(*r->v), cmpKey);
    for (int64_t k = 1; k < r->n && rc == 0; k++) {
      if (cmpKey(&r->v[k - 1], &r->v[k]) == 0) {
        snprintf(msg, cap, "%s: evaluation %d of run %d of stage %d of problem %d is there twice",
                 path, r->v[k].seq, r->v[k].start, r->v[k].stage, r->v[k].problem);
        rc = 1;
      }
    }
  }
  return rc;
}

//------------------------------------------------------------------------------------------------
// The manifest and the lock

static int lockDir(const char* dir, int* fd, char* msg, size_t cap) {
  char path[4200];
  snprintf(path, sizeof(path), "%s/.optimize.lock", dir);
  *fd = aswio_openLock(path, msg, cap);
  if (*fd < 0) return 2;
  if (flock(*fd, LOCK_EX | LOCK_NB) != 0) {
    snprintf(msg, cap, "'%s' is in use by another armsweep optimize", dir);
    close(*fd);
    *fd = -1;
    return 2;
  }
  return 0;
}

static const char* const kManifestKeys[][2] = {{"study_canonical_sha256", "the study"},
                                               {"optimize_sha256", "its optimize section"},
                                               {"inputs_sha256", "its model or input files"},
                                               {"build_arith", "the build's arithmetic"}};

static void manifestValues(const aswsStudy* s, const char* v[4]) {
  v[0] = s->canon_sha256;
  v[1] = s->opt.sha256;
  v[2] = s->inputs_sha256;
  v[3] = asw_buildArith();
}

static int checkManifest(const aswsStudy* s, const char* path, char* msg, size_t cap) {
  char* buf = NULL;
  size_t len = 0;
  if (aswio_readInput(&buf, &len, path, 1 << 20, "optimization manifest", msg, cap) != ASWIO_OK) {
    return 2;
  }
  cJSON* j = cJSON_ParseWithLength(buf, len);
  free(buf);
  const cJSON* fmt = cJSON_GetObjectItemCaseSensitive(j, "format");
  if (!cJSON_IsString(fmt) || strcmp(fmt->valuestring, MANIFEST_FORMAT) != 0) {
    snprintf(msg, cap, "%s: not the manifest of an armsweep optimization", path);
    cJSON_Delete(j);
    return 1;
  }
  const char* want[4];
  manifestValues(s, want);
  char changed[300] = "";
  for (int k = 0; k < 4; k++) {
    const cJSON* v = cJSON_GetObjectItemCaseSensitive(j, kManifestKeys[k][0]);
    if (!cJSON_IsString(v) || strcmp(v->valuestring, want[k]) != 0) {
      size_t l = strlen(changed);
      snprintf(changed + l, sizeof(changed) - l, "%s%s", l ? ", " : "", kManifestKeys[k][1]);
    }
  }
  cJSON_Delete(j);
  if (changed[0]) {
    snprintf(msg, cap,
             "%s: the evaluations there were made for another study (changed: %s); start in a "
             "new directory",
             path, changed);
    return 1;
  }
  return 0;
}

static int writeManifest(const aswsStudy* s, const char* path, const char* cmd, char* msg,
                         size_t cap) {
  cJSON* j = cJSON_CreateObject();
  const char* v[4];
  manifestValues(s, v);
  char now[40];
  asws_utcNow(now, sizeof(now));
  int ok = j && cJSON_AddStringToObject(j, "format", MANIFEST_FORMAT) &&
           cJSON_AddStringToObject(j, "study", s->name) &&
           cJSON_AddStringToObject(j, "study_sha256", s->sha256) &&
           cJSON_AddStringToObject(j, "armsweep_version", asw_version()) &&
           cJSON_AddStringToObject(j, "git", asw_gitrev()) &&
           cJSON_AddStringToObject(j, "created_utc", now) &&
           cJSON_AddStringToObject(j, "command_line", cmd ? cmd : "");
  for (int k = 0; k < 4 && ok; k++)
    ok = cJSON_AddStringToObject(j, kManifestKeys[k][0], v[k]) != NULL;
  char* text = ok ? cJSON_Print(j) : NULL;
  cJSON_Delete(j);
  if (!text) {
    snprintf(msg, cap, "out of memory");
    return 4;
  }
  size_t n = strlen(text);
  char* t2 = realloc(text, n + 2);
  if (t2) {
    text = t2;
    text[n++] = '\n';
    text[n] = '\0';
  }
  int rc = aswio_writeFile(path, text, n, msg, cap) == ASWIO_OK ? 0 : 2;
  free(text);
  return rc;
}

int asws_optOpenDir(const aswsStudy* s, const char* dir, const char* command_line,
                    aswsOptReplay** replay, aswsOptLog** log, char* msg, size_t cap) {
  *replay = NULL;
  *log = NULL;
  if (mkdir(dir, 0755) != 0 && errno != EEXIST) {
    snprintf(msg, cap, "cannot create '%s': %s", dir, strerror(errno));
    return 2;
  }
  struct stat st;
  if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
    snprintf(msg, cap, "'%s' is not a directory", dir);
    return 2;
  }
  aswsOptLog* l = calloc(1, sizeof(*l));
  aswsOptReplay* r = calloc(1, sizeof(*r));
  if (!l || !r) {
    free(l);
    free(r);
    snprintf(msg, cap, "out of memory");
    return 4;
  }
  l->lockfd = -1;
  snprintf(l->path, sizeof(l->path), "%s/evaluations.jsonl", dir);
  char man[4200];
  snprintf(man, sizeof(man), "%s/optimize.json", dir);
  int rc = lockDir(dir, &l->lockfd, msg, cap);
  // The log is appended to without following links (aswio_appendLine): refuse one at once,
  // before anything is computed, rather than at the first append.
  if (rc == 0 && lstat(l->path, &st) == 0 && !S_ISREG(st.st_mode)) {
    snprintf(msg, cap, "%s: not a regular file (a symbolic link?); refused", l->path);
    rc = 2;
  }
  if (rc == 0) {
    if (lstat(man, &st) == 0) {
      rc = checkManifest(s, man, msg, cap);
    } else if (lstat(l->path, &st) == 0) {
      snprintf(msg, cap, "%s: evaluations without the manifest optimize.json beside them", dir);
      rc = 1;
    } else {
      rc = writeManifest(s, man, command_line, msg, cap);
    }
  }
  if (rc == 0) rc = readLog(s, l->path, r, msg, cap);
  if (rc != 0) {
    asws_optLogClose(l);
    asws_optReplayFree(r);
    return rc;
  }
  *replay = r;
  *log = l;
  return 0;
}

//------------------------------------------------------------------------------------------------
// optimize.h5

static int writeStrings(hid_t loc, const char* name, const char* const* v, hsize_t n,
                        const char* long_name) {
  hid_t t = asws_h5StrType(), sp = H5Screate_simple(1, &n, NULL);
  hid_t d = H5Dcreate2(loc, name, t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  int rc = d >= 0 && (n == 0 || H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0) ? 0 : -1;
  if (d >= 0) {
    if (asws_h5AttrStr(d, "long_name", long_name) != 0) rc = -1;
    H5Dclose(d);
  }
  H5Sclose(sp);
  H5Tclose(t);
  return rc;
}

static int f64(hid_t g, const char* name, const double* v, int64_t n, const char* units,
               const char* long_name) {
  return asws_h5WriteNumbers1(g, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, (hsize_t)n, v, units,
                              long_name);
}

static int i32(hid_t g, const char* name, const int32_t* v, int64_t n, const char* long_name) {
  return asws_h5WriteNumbers1(g, name, H5T_STD_I32LE, H5T_NATIVE_INT32, (hsize_t)n, v, "1",
                              long_name);
}

// A column of a table of records: the field at byte offset `off` of each record, a double or a
// 32-bit integer, stored as a 1-D dataset.
typedef struct Col_ {
  const char* name;
  size_t off;
  int f64;  // 1: double, 0: int32_t
  const char* units;
  const char* long_name;
} Col;

static int writeColumns(hid_t g, const void* recs, size_t stride, int64_t n, const Col* cols,
                        int ncol) {
  double* v = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
  int32_t* iv = malloc(sizeof(int32_t) * (size_t)(n > 0 ? n : 1));
  int rc = v && iv ? 0 : -1;
  for (int c = 0; c < ncol && rc == 0; c++) {
    const unsigned char* p = (const unsigned char*)recs + cols[c].off;
    for (int64_t k = 0; k < n; k++, p += stride) {
      if (cols[c].f64) {
        memcpy(&v[k], p, sizeof(double));
      } else {
        memcpy(&iv[k], p, sizeof(int32_t));
      }
    }
    rc = cols[c].f64 ? f64(g, cols[c].name, v, n, cols[c].units, cols[c].long_name)
                     : i32(g, cols[c].name, iv, n, cols[c].long_name);
  }
  free(v);
  free(iv);
  return rc;
}

static int writeDesign(hid_t f, const aswsStudy* s) {
  const aswsOptSpec* o = &s->opt;
  hid_t g = H5Gcreate2(f, "design", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) return -1;
  const char* names[ASWS_NPARAM];
  const char* units[ASWS_NPARAM];
  int32_t grid[ASWS_NPARAM];
  for (int i = 0; i < o->nvar; i++) {
    names[i] = asws_paramDef(o->var[i])->name;
    units[i] = asws_paramDef(o->var[i])->unit;
    grid[i] = o->on_grid;
  }
  int rc = writeStrings(g, "name", names, (hsize_t)o->nvar, "design variable (parameter name)");
  rc |= writeStrings(g, "unit", units, (hsize_t)o->nvar, "unit of the design variable");
  rc |= f64(g, "lower", o->lo, o->nvar, "", "lower bound (the sweep's smallest value)");
  rc |= f64(g, "upper", o->hi, o->nvar, "", "upper bound (the sweep's largest value)");
  rc |= i32(g, "on_grid", grid, o->nvar, "1: only the sweep's levels are evaluated");
  H5Gclose(g);
  return rc;
}

static int writeOptimum(hid_t f, const aswsStudy* s, const aswsOptResult* r) {
  const int np = r->nproblems;
  hid_t g = H5Gcreate2(f, "optimum", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  double* v = malloc(sizeof(double) * (size_t)(np > 0 ? np : 1));
  int32_t* iv = malloc(sizeof(int32_t) * (size_t)(np > 0 ? np : 1));
  int64_t* lv = malloc(sizeof(int64_t) * (size_t)(np > 0 ? np : 1));
  int rc = g >= 0 && v && iv && lv ? 0 : -1;
  for (int j = 0; j < np && rc == 0; j++)
    iv[j] = r->problems[j].subject;
  if (rc == 0) rc |= i32(g, "subject", iv, np, "subject profile (index into /subjects/name)");
  for (int p = 0; p < ASWS_NPARAM && rc == 0; p++) {
    const aswsParamDef* d = asws_paramDef(p);
    for (int j = 0; j < np; j++)
      v[j] = r->problems[j].p[p];
    rc |= f64(g, d->name, v, np, d->unit, d->desc);
  }

  // The metrics of each problem's optimum (NaN and status 0 where none was feasible).
  static const struct {
    const char* name;
    const char* units;
    const char* long_name;
  } kM[] = {{"demand_peak", "1", "peak demand over the turn at the optimum"},
            {"margin_min_Nm", "N*m", "smallest steering-capacity margin at the optimum"},
            {"reach_share", "1", "share of the knob path within reach at the optimum"},
            {"clearance_min_mm", "mm", "smallest arm-cockpit clearance at the optimum"},
            {"H_peak", "1", "peak ergonomic index at the optimum"},
            {"objective", "1", "the objective at the optimum (demand, or minus the margin)"}};

  const double nan = (double)NAN;
  for (int m = 0; m < 6 && rc == 0; m++) {
    for (int j = 0; j < np; j++) {
      const int64_t b = r->problems[j].best;
      const aswsOptEval* e = b >= 0 ? &r->history[b] : NULL;
      const double vals[6] = {e ? e->demand : nan,    e ? e->margin : nan, e ? e->reach_share : nan,
                              e ? e->clearance : nan, e ? e->H_peak : nan, e ? e->value : nan};
      v[j] = vals[m];
    }
    rc |= f64(g, kM[m].name, v, np, kM[m].units, kM[m].long_name);
  }
  for (int j = 0; j < np && rc == 0; j++) {
    iv[j] = r->problems[j].best >= 0 ? r->history[r->problems[j].best].status : 0;
  }
  if (rc == 0) rc |= i32(g, "status", iv, np, "case status at the optimum (0: none feasible)");
  for (int j = 0; j < np && rc == 0; j++)
    lv[j] = r->problems[j].best;
  if (rc == 0) {
    rc |= asws_h5WriteNumbers1(g, "history_index", H5T_STD_I64LE, H5T_NATIVE_INT64, (hsize_t)np, lv,
                               "1", "row of the optimum in /history (-1: none feasible)");
  }
  for (int j = 0; j < np && rc == 0; j++)
    lv[j] = r->problems[j].evaluations;
  if (rc == 0) {
    rc |= asws_h5WriteNumbers1(g, "evaluations", H5T_STD_I64LE, H5T_NATIVE_INT64, (hsize_t)np, lv,
                               "1", "cases computed for the problem (repeats not counted)");
  }
  (void)s;
  free(v);
  free(iv);
  free(lv);
  if (g >= 0) H5Gclose(g);
  return rc;
}

#define EV(f) offsetof(aswsOptEval, f)
static const char kStageNote[] = "stage: 0 global, 1 local, 2 neighbouring grid levels";

static int writeHistory(hid_t f, const aswsStudy* s, const aswsOptResult* r) {
  const aswsOptSpec* o = &s->opt;
  const int64_t n = r->neval;
  const aswsOptEval* h = r->history;
  Col cols[16 + ASWS_NPARAM] = {
      {"problem", EV(problem), 0, "1", "problem (index into /optimum)"},
      {"stage", EV(stage), 0, "1", kStageNote},
      {"start", EV(start), 0, "1", "run of the stage (local start)"},
      {"status", EV(status), 0, "1", "case status (as /cases/status)"},
      {"feasible", EV(feasible), 0, "1", "1: every constraint holds"},
      {"repeat", EV(cached), 0, "1",
       "1: the same design values were evaluated before (not computed)"},
      {"value", EV(value), 1, "1",
       "what the algorithm was given: the objective, or the penalty "
       "1e4 plus the violation for an infeasible case"},
      {"demand_peak", EV(demand), 1, "1", "peak demand over the turn"},
      {"margin_min_Nm", EV(margin), 1, "N*m", "smallest steering-capacity margin"},
      {"reach_share", EV(reach_share), 1, "1", "share of the knob path within reach"},
      {"clearance_min_mm", EV(clearance), 1, "mm", "smallest arm-cockpit clearance"},
      {"H_peak", EV(H_peak), 1, "1", "peak ergonomic index"}};
  int nc = 12;
  for (int i = 0; i < o->nvar; i++) {
    const aswsParamDef* d = asws_paramDef(o->var[i]);
    cols[nc++] = (Col){d->name, EV(x) + sizeof(double) * (size_t)i, 1, d->unit, d->desc};
  }
  hid_t g = H5Gcreate2(f, "history", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  int rc = g >= 0 ? writeColumns(g, h, sizeof(*h), n, cols, nc) : -1;
  // The best feasible objective of the problem so far (the convergence curve).
  double* v = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
  if (!v) rc = -1;
  if (rc == 0) {
    double best = (double)NAN;
    for (int64_t k = 0; k < n; k++) {
      if (k == 0 || h[k].problem != h[k - 1].problem) best = (double)NAN;
      if (h[k].feasible && !(h[k].value >= best)) best = h[k].value;
      v[k] = best;
    }
    rc = f64(g, "best_so_far", v, n, "1",
             "the best feasible objective of the problem up to this evaluation (NaN: none yet)");
  }
  free(v);
  if (g >= 0) H5Gclose(g);
  return rc;
}

#define RUN(f) offsetof(aswsOptRun, f)

static int writeRuns(hid_t f, const aswsOptResult* r) {
  static const Col cols[] = {{"problem", RUN(problem), 0, "1", "problem"},
                             {"stage", RUN(stage), 0, "1", kStageNote},
                             {"start", RUN(start), 0, "1", "run of the stage"},
                             {"result", RUN(nlopt_result), 0, "1",
                              "how the run ended: nlopt_result (grid: 1 done, 5 budget spent)"},
                             {"evaluations", RUN(evaluations), 0, "1", "calls of the objective"},
                             {"best_value", RUN(best), 1, "1", "smallest value the run saw"}};
  hid_t g = H5Gcreate2(f, "runs", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  int rc = g >= 0 ? writeColumns(g, r->runs, sizeof(*r->runs), r->nruns, cols, 6) : -1;
  if (g >= 0) H5Gclose(g);
  return rc;
}

static int writeRoot(hid_t f, const aswsStudy* s, const aswsOptResult* r, const char* cmd) {
  const aswsOptSpec* o = &s->opt;
  char now[40];
  asws_utcNow(now, sizeof(now));
  int rc = asws_h5AttrStr(f, "format", MANIFEST_FORMAT);
  rc |= asws_h5AttrStr(f, "study", s->name);
  rc |= asws_h5AttrStr(f, "study_sha256", s->sha256);
  rc |= asws_h5AttrStr(f, "study_canonical_sha256", s->canon_sha256);
  rc |= asws_h5AttrStr(f, "optimize_sha256", o->sha256);
  rc |= asws_h5AttrStr(f, "inputs_sha256", s->inputs_sha256);
  rc |= asws_h5AttrStr(f, "armsweep_version", asw_version());
  rc |= asws_h5AttrStr(f, "git", asw_gitrev());
  rc |= asws_h5AttrStr(f, "build_arith", asw_buildArith());
  rc |= asws_h5AttrStr(f, "objective", asws_optObjectiveName(o->objective));
  rc |= asws_h5AttrStr(f, "global_algorithm", asws_optGlobalName(o->global));
  rc |= asws_h5AttrStr(f, "local_algorithm", asws_optLocalName(o->local));
  rc |= asws_h5AttrI64(f, "seed", (int64_t)o->seed);
  rc |= asws_h5AttrI64(f, "evaluations", r->neval);
  rc |= asws_h5AttrStr(f, "command_line", cmd ? cmd : "");
  rc |= asws_h5AttrStr(f, "written_utc", now);
  const char* names[ASWS_MAXSUBJECT];
  for (int i = 0; i < s->nsubjects; i++)
    names[i] = s->subjects[i].name;
  hid_t g = H5Gcreate2(f, "subjects", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  rc |= g >= 0 ? writeStrings(g, "name", names, (hsize_t)s->nsubjects, "subject profile") : -1;
  if (g >= 0) H5Gclose(g);
  return rc;
}

int asws_optWriteH5(const aswsStudy* s, const aswsOptResult* r, const char* path,
                    const char* command_line, char* msg, size_t cap) {
  char tmp[4200];
  snprintf(tmp, sizeof(tmp), "%s.tmp", path);
  if (aswio_tmpPrepare(tmp, msg, cap) != ASWIO_OK) return -1;
  hid_t f = -1;
  H5E_BEGIN_TRY {
    f = H5Fcreate(tmp, H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT);
  }
  H5E_END_TRY;
  if (f < 0) {
    snprintf(msg, cap, "cannot create '%s'", tmp);
    return -1;
  }
  int rc = 0;
  H5E_BEGIN_TRY {
    rc |= writeRoot(f, s, r, command_line);
    rc |= writeDesign(f, s);
    rc |= writeOptimum(f, s, r);
    rc |= writeHistory(f, s, r);
    rc |= writeRuns(f, r);
  }
  H5E_END_TRY;
  if (H5Fclose(f) < 0) rc = -1;
  if (rc != 0) {
    snprintf(msg, cap, "cannot write '%s' (disk full?)", tmp);
    unlink(tmp);
    return -1;
  }
  return aswio_publish(tmp, path, msg, cap) == ASWIO_OK ? 0 : -1;
}
