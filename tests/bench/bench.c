// bench.c: see bench.h.
#include "bench.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

double bench_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmpDouble(const void* a, const void* b) {
  double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

void bench_sort(double* t, int n) {
  qsort(t, (size_t)n, sizeof(double), cmpDouble);
}

double bench_median(double* t, int n) {
  bench_sort(t, n);
  return t[n / 2];
}

void bench_row(const char* name, int width, double* t, int n) {
  bench_sort(t, n);
  printf("  %-*s median %7.2f us   p10 %7.2f   p90 %7.2f   p99 %7.2f\n", width, name,
         1e6 * t[n / 2], 1e6 * t[n / 10], 1e6 * t[(9 * n) / 10], 1e6 * t[(99 * n) / 100]);
}

void bench_defaultTurn(benchTurn* t, double torque) {
  memset(t, 0, sizeof(*t));
  asw_defaultCockpit(&t->cockpit);
  asw_defaultOption(&t->opt);
  asw_defaultLoadOption(&t->lo);
  t->steer.mode = ASW_KNOB_TORQUE;
  t->steer.torque = torque;
  asw_profileMinJerk(&t->profile, 0, M_PI, 8);
}

double bench_turnFrame(const benchTurn* t, int i, double* th, double* dth, double* ddth) {
  const double time = i * 0.01;
  asw_profileEval(&t->profile, time, th, dth, ddth);
  return time;
}
