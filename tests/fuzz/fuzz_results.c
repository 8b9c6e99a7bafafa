// fuzz_results.c: libFuzzer target for the results-file reader (reports/results.c) on the bytes
// of results.h5 or of a results file standing alone. The input is written as results.h5 of a
// scratch run directory whose shards are the seed run's (so that virtual datasets mapping them
// resolve) and read as rank and report read it: aswr_open (a file standing alone), the
// rankings by every key it holds, a report built in memory (rows and envelopes of the best
// cases), after the screen's child read it first as the command line does (fuzz_common.h); then
// aswr_openRun (names and tables from it, cases from the seed shards), which the product runs
// only on a results.h5 whose SHA-256 matches its record. Seeds:
// tests/fuzz/seed/results.h5, packed.h5 (armsweep pack of the same run) and hand.h5
// (tests/reports/mk_results.py).
#include "fuzz_common.h"
#include "rank.h"
#include "report.h"
#include "results.h"

// The rankings by every key; with report, a report too (Markdown: the same reads as the HTML
// one, its rows and envelopes, without drawing the plots).
static void useResults(aswrResults* r, int report) {
  char msg[600];
  for (int k = 0; k < ASWR_NKEY; k++) {
    if (!aswr_keyAvailable(r, (aswrKey)k, msg, sizeof(msg))) continue;
    aswrRanking rk;
    if (aswr_rank(&rk, r, (aswrKey)k, msg, sizeof(msg)) == 0) aswr_freeRanking(&rk);
  }
  if (!report) return;
  aswrReportOpt opt;
  aswr_defaultReportOpt(&opt);
  aswrDoc d;
  memset(&d, 0, sizeof(d));
  d.format = ASWR_FMT_MD;
  aswr_buildReport(&d, r, &opt);
  aswr_bufFree(&d.out);
}

// What rank and report do with a results file standing alone, in the screen's child first (as
// studies/cli/cmd_report.c does, fuzz_common.h).
// Both readings: the file standing alone, and as the run directory's index.
static void readBoth(const char* path) {
  aswrResults r;
  char msg[5000];
  if (aswr_open(&r, path, msg, sizeof(msg)) == ASWR_OK) {
    useResults(&r, 1);
    aswr_close(&r);
  }
  const int64_t ix[2] = {0, 1}, cnt[2] = {2, 1};
  aswrShards list = {2, ix, cnt, 2, 3};
  if (aswr_openRun(&r, g.dir, &list, "", msg, sizeof(msg)) == ASWR_OK) {
    useResults(&r, 0);
    aswr_close(&r);
  }
}

static int childRead(const char* path, const void* arg, char* msg, size_t cap) {
  (void)arg;
  (void)msg;
  (void)cap;
  readBoth(path);
  return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (fuzzWrite(&g, "results.h5", data, size) != 0) return 0;
  char path[256];
  snprintf(path, sizeof(path), "%s/results.h5", g.dir);
  if (fuzzScreen(path, childRead, NULL, 0)) readBoth(path);
  return 0;
}
