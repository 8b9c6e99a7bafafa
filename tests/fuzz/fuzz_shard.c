// fuzz_shard.c: libFuzzer target for the shard readers. The bytes are a shard of the seed study
// (tests/fuzz/seed/study.yaml, three cases in shards of two) without a record: the path a shard
// takes when its SHA-256 cannot vouch for it (a resume taking over an unrecorded shard, a
// manifest rebuilt, info --verify). They go through the checks and bounded reads of every
// reader: asws_h5CheckShard (the metadata check and the full one), asws_h5ShardAttrs, and for
// what passes the full check asws_h5ReadShard (a resume merging a partial shard) and the
// reports' shard-by-shard reading (aswr_openRun, a report built in memory) with the seed
// results.h5 beside them. Tried as shard 0 (two cases) and shard 1
// (one case). The checks run in the screen's child first, as the product runs them on bytes no
// record vouches for (fuzz_common.h). Seeds: tests/fuzz/seed/shard_*.h5, shards of a real run
// (complete and partial).
#include "fuzz_common.h"
#include "report.h"
#include "results.h"

typedef struct Try_ {
  int64_t sh, count;
} Try;

// Everything the readers do with a shard no record vouches for: run by the screen's child
// first, then here (the same reads, so that the child's survival says this process survives).
static int readShard(const char* path, const void* arg, char* err, size_t ecap) {
  (void)err;
  (void)ecap;
  const Try* t = arg;
  int64_t sh = t->sh, count = t->count;
  char msg[1000];
  aswsShardInfo info;
  asws_h5CheckShard(path, &g.cols, sh, sh * 2, count, g.study.canon_sha256, g.study.sha256,
                    ASWS_CHECK_SHAPES, &info, msg, sizeof(msg));
  const int ok = asws_h5CheckShard(path, &g.cols, sh, sh * 2, count, g.study.canon_sha256,
                                   g.study.sha256, ASWS_CHECK_CRC, &info, msg, sizeof(msg)) == 0;
  int64_t a[3];
  char inputs[80];
  asws_h5ShardAttrs(path, a, inputs, sizeof(inputs));
  // What passed the full check is what a resume merges and the reports read (asws_checkRun
  // lists an unrecorded shard as readable only then).
  if (!ok || info.crc_bad) return 0;
  unsigned char* recs = malloc(g.rec.bytes * (size_t)count);
  if (recs) {
    asws_h5ReadShard(&g.study, &g.rec, path, sh, sh * 2, (int)count, recs, msg, sizeof(msg));
    free(recs);
  }
  aswrShards list = {1, &sh, &count, 2, 3};
  aswrResults r;
  if (aswr_openRun(&r, g.dir, &list, "", msg, sizeof(msg)) == ASWR_OK) {
    aswrReportOpt opt;
    aswr_defaultReportOpt(&opt);
    aswrDoc d;
    memset(&d, 0, sizeof(d));
    d.format = ASWR_FMT_MD;
    aswr_buildReport(&d, &r, &opt);
    aswr_bufFree(&d.out);
    aswr_close(&r);
  }
  return 0;
}

static void readAsShard(int64_t sh, int64_t count) {
  char path[256];
  snprintf(path, sizeof(path), "%s/shards/shard_%06lld.h5", g.dir, (long long)sh);
  const Try t = {sh, count};
  char msg[100];
  if (fuzzScreen(path, readShard, &t, sizeof(t))) readShard(path, &t, msg, sizeof(msg));
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // As shard 0 (two cases) or shard 1 (one case): the size's parity chooses, so that an input
  // always takes the same path.
  if (size % 2 == 0) {
    if (fuzzWrite(&g, "shards/shard_000000.h5", data, size) == 0) readAsShard(0, 2);
  } else if (fuzzWrite(&g, "shards/shard_000001.h5", data, size) == 0) {
    readAsShard(1, 1);
  }
  return 0;
}
