// bench.h: the timing harness the benchmarks share (bench.c). Times are in seconds from
// clock_gettime(CLOCK_MONOTONIC); the tables print microseconds.
#ifndef ASW_BENCH_H
#define ASW_BENCH_H

#include "armsweep.h"

// Seconds on the monotonic clock.
double bench_now(void);

// Sort t[0..n) ascending.
void bench_sort(double* t, int n);

// Sorts t and returns t[n / 2] (the upper median when n is even).
double bench_median(double* t, int n);

// Sorts t and prints one table row: "  NAME  median .. us   p10 ..   p90 ..   p99 ..", the name
// left-aligned in `width` columns.
void bench_row(const char* name, int width, double* t, int n);

// The default turn of the benchmarks: the default cockpit, the engine's default options, a knob
// torque of `torque` [N m] and the min-jerk turn 0 -> pi in 8 s (801 frames at 100 Hz).
typedef struct {
  aswCockpit cockpit;
  aswOption opt;
  aswLoadOption lo;
  aswSteering steer;
  aswProfile profile;
} benchTurn;

void bench_defaultTurn(benchTurn* t, double torque);

// Frame i of the turn at 100 Hz: returns its time [s]; th, dth, ddth the wheel angle and rates.
double bench_turnFrame(const benchTurn* t, int i, double* th, double* dth, double* ddth);

#endif
