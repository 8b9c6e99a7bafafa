// replay.c: one case of a run again, from the run's own study, compared with what is stored
// (study.h, asws_replayOpen; armsweep case --run OUT --case N, docs/cli.md).
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "h5io.h"
#include "study.h"
#include "verify.h"

aswStatus asws_replayOpen(aswsReplay* r, const char* dir, int64_t idx, const char* models_dir,
                          aswError* err) {
  memset(r, 0, sizeof(*r));
  r->idx = idx;
  aswsRunCheck rc;
  char msg[1200];
  if (asws_checkRun(dir, -1, &rc, msg, sizeof(msg)) != 0) {
    return asw_setError(err, ASW_ERR_IO, "%s", msg);
  }
  const int64_t n = rc.m.ncases, K = rc.m.shard_cases;
  if (idx < 0 || idx >= n) {
    asws_freeRunCheck(&rc);
    return asw_setError(err, ASW_ERR_RANGE, "'%s' holds cases 0 to %lld: there is no case %lld",
                        dir, (long long)(n - 1), (long long)idx);
  }
  // The shard of the case, as the run's checks found it: recorded and unchanged (complete or
  // partial); anything else is not read.
  const int64_t sh = idx / K;
  const aswsShardState* st = NULL;
  for (int64_t i = 0; i < rc.n; i++) {
    if (rc.st[i].index == sh) st = &rc.st[i];
  }
  char name[64];
  asws_shardName(name, sizeof(name), sh);
  snprintf(r->shard, sizeof(r->shard), "%s/%s", dir, name);
  aswStatus bad = ASW_OK;
  if (!st) {
    bad = asw_setError(err, ASW_ERR_INVALID, "case %lld of '%s' is not run yet (%s not written)",
                       (long long)idx, dir, name);
  } else if (st->state != ASWS_SH_COMPLETE && st->state != ASWS_SH_PARTIAL) {
    bad = asw_setError(err, ASW_ERR_IO, "%s of '%s' cannot be used: %s", name, dir,
                       st->why[0] ? st->why : "not recorded");
  }
  const int count = st ? (int)st->count : 0;
  asws_freeRunCheck(&rc);
  if (bad != ASW_OK) return bad;

  aswStatus ls = asws_loadRunStudy(&r->s, dir, models_dir, err);
  if (ls != ASW_OK) return ls;
  if (r->s.ncases != n || asws_recordInit(&r->stored, &r->s) != ASW_OK) {
    asws_freeStudy(&r->s);
    return asw_setError(err, ASW_ERR_INVALID,
                        "'%s/study.yaml' does not describe the run's %lld cases", dir,
                        (long long)n);
  }
  unsigned char* recs = malloc(r->stored.bytes * (size_t)(count > 0 ? count : 1));
  int rd = recs ? asws_h5ReadShard(&r->s, &r->stored, r->shard, sh, sh * K, count, recs, msg,
                                   sizeof(msg))
                : -1;
  if (rd != 0) {
    free(recs);
    asws_replayClose(r);
    return asw_setError(err, recs ? ASW_ERR_IO : ASW_ERR_NOMEM, "%s", recs ? msg : "out of memory");
  }
  memcpy(r->stored.buf, recs + (size_t)(idx - sh * K) * r->stored.bytes, r->stored.bytes);
  free(recs);
  const int ist = asws_outputIndex(&r->s, ASWS_PATH(STATUS));
  r->status = r->stored.buf[r->stored.off[ist]];
  if (r->status == 0) {
    asws_replayClose(r);
    return asw_setError(err, ASW_ERR_INVALID,
                        "case %lld of '%s' is not run yet (its shard is partial): resume the run",
                        (long long)idx, dir);
  }
  asws_studyCase(&r->s, idx, &r->c, &r->mj, r->p, &r->subject);
  return ASW_OK;
}

// The value of element k of output o in a record, as a double (for the size of a difference).
static double valueAt(const aswsOutput* o, const unsigned char* at, size_t k) {
  const size_t w = asws_typeSize(o->type);

  union {
    double f64;
    float f32;
    int64_t i64;
    int32_t i32;
    uint32_t u32;
    uint8_t u8;
  } v;

  memcpy(&v, at + w * k, w);
  switch (o->type) {
    case ASWS_F64:
      return v.f64;
    case ASWS_F32:
      return (double)v.f32;
    case ASWS_I64:
      return (double)v.i64;
    case ASWS_I32:
      return (double)v.i32;
    case ASWS_U32:
      return (double)v.u32;
    case ASWS_U8:
      return (double)v.u8;
  }
  return 0;
}

int asws_replayCompare(aswsReplay* r, aswData* d, char* diff, size_t cap, double* max_rel) {
  if (cap) diff[0] = '\0';
  *max_rel = 0;
  aswsRecord now;
  if (asws_recordInit(&now, &r->s) != ASW_OK) return -1;
  asws_runCase(&r->s, d, r->idx, &now);
  const aswsOutput* outs;
  const int nout = asws_outputs(&r->s, &outs);
  int ndiff = 0;
  for (int i = 0; i < nout; i++) {
    const size_t inner = asws_outputInner(&r->s, &outs[i]);
    const size_t bytes = inner * asws_typeSize(outs[i].type);
    const unsigned char* a = now.buf + now.off[i];
    const unsigned char* b = r->stored.buf + r->stored.off[i];
    if (memcmp(a, b, bytes) == 0) continue;
    if (ndiff < 8 && cap) {
      size_t len = strlen(diff);
      snprintf(diff + len, cap - len, "%s%s", len ? ", " : "", outs[i].path);
    }
    ndiff++;
    for (size_t k = 0; k < inner; k++) {
      const double x = valueAt(&outs[i], a, k), y = valueAt(&outs[i], b, k);
      if (isnan(x) && isnan(y)) continue;
      const double rel = fabs(x - y) / fmax(fabs(y), 1e-300);
      if (!(rel <= *max_rel)) *max_rel = isnan(rel) ? HUGE_VAL : rel;
    }
  }
  asws_recordFree(&now);
  return ndiff;
}

void asws_replayClose(aswsReplay* r) {
  asws_recordFree(&r->stored);
  asws_freeStudy(&r->s);
  memset(r, 0, sizeof(*r));
}
