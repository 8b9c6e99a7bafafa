// ref_qp.c: see ref_qp.h.
#include "ref_qp.h"

#include <math.h>
#include <nlopt.h>

#include "qp.h"

typedef struct {
  const double* W;
  const double* b;
  double pexp;
} QpData;

static double qpObjective(unsigned n, const double* x, double* grad, void* data) {
  const QpData* d = data;
  double f = 0;
  for (unsigned i = 0; i < n; i++) {
    double xi = fmax(x[i], 0);
    if (d->pexp == 2) {
      f += 0.5 * xi * xi;
      if (grad) grad[i] = xi;
    } else {
      f += pow(xi, d->pexp);
      if (grad) grad[i] = d->pexp * pow(xi, d->pexp - 1);
    }
  }
  return f;
}

static void qpEquality(unsigned m, double* result, unsigned n, const double* x, double* grad,
                       void* data) {
  const QpData* d = data;
  for (unsigned j = 0; j < m; j++) {
    double s = 0;
    for (unsigned i = 0; i < n; i++) {
      s += d->W[j * n + i] * x[i];
      if (grad) grad[j * n + i] = d->W[j * n + i];
    }
    result[j] = s - d->b[j];
  }
}

int ref_qpSlsqp(double* a, double* f, const double* W, const double* b, int n, int k,
                const refQpOptions* opt) {
  nlopt_opt o = nlopt_create(NLOPT_LD_SLSQP, (unsigned)n);
  if (!o) return NLOPT_OUT_OF_MEMORY;
  double lb[ASW_QP_MAXN], ub[ASW_QP_MAXN], tol[ASW_QP_MAXK], fv = 0;
  for (int i = 0; i < n; i++)
    lb[i] = 0, ub[i] = opt->c, a[i] = 0.5 * opt->c;
  for (int j = 0; j < k; j++)
    tol[j] = opt->ctol;
  QpData d = {W, b, opt->pexp};
  nlopt_set_lower_bounds(o, lb);
  nlopt_set_upper_bounds(o, ub);
  nlopt_set_min_objective(o, qpObjective, &d);
  nlopt_add_equality_mconstraint(o, (unsigned)k, qpEquality, &d, tol);
  nlopt_set_xtol_rel(o, opt->xtol_rel);
  nlopt_set_ftol_rel(o, opt->ftol_rel);
  nlopt_set_maxeval(o, opt->maxeval);
  nlopt_result res = nlopt_optimize(o, a, &fv);
  nlopt_destroy(o);
  if (f) *f = fv;
  return res;
}
