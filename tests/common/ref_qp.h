// ref_qp.h: NLopt's SLSQP as the independent reference solver of the activation problems
// (engine/src/qp.c) for the tests and the QP benchmark:
//   min sum_i f(a_i)  s.t.  W a = b,  0 <= a_i <= c,   f(a) = a^2 / 2 (pexp 2) or a^pexp.
// This file and ref_qp.c do not use Criterion, so the benchmark can compile them in.
#ifndef ASW_TEST_REF_QP_H
#define ASW_TEST_REF_QP_H

typedef struct refQpOptions_ {
  double c;         // upper bound of every a_i
  double pexp;      // exponent of the objective (2: a^2 / 2)
  double ctol;      // tolerance of every equation
  double xtol_rel;  // NLopt xtol_rel
  double ftol_rel;  // NLopt ftol_rel
  int maxeval;      // objective evaluations
} refQpOptions;

// One SLSQP run from a_i = c / 2, set-up included; W is k x n, row-major (n <= ASW_QP_MAXN,
// k <= ASW_QP_MAXK). Returns the nlopt_result (> 0 success); *f (nullable) the objective at a.
int ref_qpSlsqp(double* a, double* f, const double* W, const double* b, int n, int k,
                const refQpOptions* opt);

#endif
