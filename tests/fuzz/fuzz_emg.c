// fuzz_emg.c: libFuzzer target for the text readers of the EMG comparison (reports/emgio.c):
// the first byte chooses the reader, the rest is the file: even, a recording CSV
// (asws_emgRead: header, separators, comments, time units, every value a finite number); odd,
// the case CSV of a prediction (asws_emgReadCase: time_s, theta_deg, act_<muscle> columns).
// The readers take a path, so the bytes go through one temporary file per process. EDF and the
// other biosig formats are read by libbiosig and are not fuzzed here.
#define _DEFAULT_SOURCE  // mkstemps
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "emg.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

static char g_path[64];

static const char* tmpPath(void) {
  if (!g_path[0]) {
    snprintf(g_path, sizeof(g_path), "/tmp/asw-fuzz-emg-XXXXXX.csv");
    int fd = mkstemps(g_path, 4);
    if (fd < 0) abort();
    close(fd);
  }
  return g_path;
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const char* path = tmpPath();
  FILE* f = fopen(path, "wb");
  if (!f) abort();
  if (size > 1 && fwrite(data + 1, 1, size - 1, f) != size - 1) abort();
  fclose(f);
  aswError err;
  if (data[0] % 2 == 0) {
    aswsEmgRec r;
    if (asws_emgRead(&r, path, &err) == ASW_OK) asws_emgFree(&r);
  } else {
    aswsEmgCase c;
    if (asws_emgReadCase(&c, path, &err) == ASW_OK) {
      aswsEmgPred p;
      asws_emgCasePred(&c, &p);
      asws_emgFreeCase(&c);
    }
  }
  return 0;
}
