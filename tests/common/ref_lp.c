// ref_lp.c: GLPK as the independent reference LP solver of the tests (ref_lp.h).
#include "ref_lp.h"

#include <glpk.h>
#include <math.h>
#include <stdlib.h>

#include "qp.h"

//------------------------------------------------------------------------------------------------
// Vertex of GLPK's current basis: nonbasic columns at their bounds, the basic ones from the rows
// whose auxiliary variable is nonbasic, solved by Gaussian elimination in long double.
static int glpkPolishBasis(double* x, glp_prob* lp, const double* A, const double* b,
                           const double* l, const double* u, int m, int n) {
  int bas[ASW_LP_MAXN + 64], rows[ASW_LP_MAXN + 64], nb = 0, nr = 0;
  for (int j = 0; j < n; j++) {
    int st = glp_get_col_stat(lp, j + 1);
    x[j] = (st == GLP_NU) ? u[j] : (st == GLP_NF ? 0 : l[j]);
    if (st == GLP_BS) bas[nb++] = j;
  }
  for (int i = 0; i < m; i++) {
    if (glp_get_row_stat(lp, i + 1) != GLP_BS) rows[nr++] = i;
  }
  if (nb != nr || nb > 64) return -1;
  long double M[64 * 64], r[64];
  for (int e = 0; e < nr; e++) {
    int i = rows[e];
    r[e] = (long double)b[i];
    for (int j = 0; j < n; j++) {
      if (glp_get_col_stat(lp, j + 1) != GLP_BS)
        r[e] -= (long double)A[i * n + j] * (long double)x[j];
    }
    for (int f = 0; f < nb; f++)
      M[e * nb + f] = (long double)A[i * n + bas[f]];
  }
  for (int c = 0; c < nb; c++) {
    int p = c;
    for (int i = c + 1; i < nb; i++) {
      if (fabsl(M[i * nb + c]) > fabsl(M[p * nb + c])) p = i;
    }
    if (M[p * nb + c] == 0) return -1;
    for (int j = 0; j < nb; j++) {
      long double t = M[c * nb + j];
      M[c * nb + j] = M[p * nb + j], M[p * nb + j] = t;
    }
    long double t = r[c];
    r[c] = r[p], r[p] = t;
    for (int i = c + 1; i < nb; i++) {
      long double f = M[i * nb + c] / M[c * nb + c];
      for (int j = c; j < nb; j++)
        M[i * nb + j] -= f * M[c * nb + j];
      r[i] -= f * r[c];
    }
  }
  for (int i = nb - 1; i >= 0; i--) {
    long double sum = r[i];
    for (int j = i + 1; j < nb; j++)
      sum -= M[i * nb + j] * r[j];
    r[i] = sum / M[i * nb + i];
  }
  for (int f = 0; f < nb; f++)
    x[bas[f]] = (double)r[f];
  return 0;
}

// GLPK reference LP: min cost.x s.t. A x = b (rows <= 0 when le[i]), l <= x <= u.
// Runs GLPK's simplex, then recomputes the vertex of its optimal basis in long double.
// Returns 0 optimal, 1 infeasible, 2 unbounded; negative on failure: -100 - (glp_simplex
// return code), -200 - (glp_get_status), -300 when no reference vertex could be computed.

int ref_glpkLp(double* obj, double* x, const double* cost, const double* A, const double* b,
               const int* le, const double* l, const double* u, int m, int n) {
  glp_term_out(GLP_OFF);
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MIN);
  glp_add_rows(lp, m);
  glp_add_cols(lp, n);
  for (int i = 0; i < m; i++) {
    if (le && le[i]) {
      glp_set_row_bnds(lp, i + 1, GLP_UP, 0, b[i]);
    } else {
      glp_set_row_bnds(lp, i + 1, GLP_FX, b[i], b[i]);
    }
  }
  int* ia = malloc(sizeof(int) * (size_t)(m * n + 1));
  int* ja = malloc(sizeof(int) * (size_t)(m * n + 1));
  double* ar = malloc(sizeof(double) * (size_t)(m * n + 1));
  int ne = 0;
  for (int j = 0; j < n; j++) {
    if (!isfinite(l[j]) && !isfinite(u[j])) {
      glp_set_col_bnds(lp, j + 1, GLP_FR, 0, 0);
    } else if (!isfinite(u[j])) {
      glp_set_col_bnds(lp, j + 1, GLP_LO, l[j], 0);
    } else if (l[j] == u[j]) {
      glp_set_col_bnds(lp, j + 1, GLP_FX, l[j], u[j]);
    } else {
      glp_set_col_bnds(lp, j + 1, GLP_DB, l[j], u[j]);
    }
    glp_set_obj_coef(lp, j + 1, cost[j]);
    for (int i = 0; i < m; i++) {
      if (A[i * n + j] != 0) ne++, ia[ne] = i + 1, ja[ne] = j + 1, ar[ne] = A[i * n + j];
    }
  }
  glp_load_matrix(lp, ne, ia, ja, ar);
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.presolve = GLP_OFF;
  parm.tol_bnd = 1e-10;
  parm.tol_dj = 1e-10;
  int ret = glp_simplex(lp, &parm), out = -100 - ret;
  if (ret == 0) {
    int s = glp_get_status(lp);
    out = -200 - s;
    if (s == GLP_OPT) {
      // The reference is the vertex of GLPK's optimal basis, recomputed in long double (GLPK's
      // own primal values carry errors of its tolerances; glp_exact was tried and, on some of
      // these problems, returned "optimal" vertices with residuals near 1e-7).
      double xb[ASW_LP_MAXN + 64], f = 0;
      out = glpkPolishBasis(xb, lp, A, b, l, u, m, n) == 0 ? 0 : -300;
      for (int j = 0; j < n; j++)
        x[j] = xb[j], f += cost[j] * xb[j];
      *obj = f;
      free(ia), free(ja), free(ar);
      glp_delete_prob(lp);
      return out;
    } else if (s == GLP_NOFEAS) {
      out = 1;
    } else if (s == GLP_UNBND) {
      out = 2;
    }
  }
  free(ia), free(ja), free(ar);
  glp_delete_prob(lp);
  return out;
}

double ref_glpkSimplex(glp_prob* lp, int ne, const int* ia, const int* ja, const double* ar) {
  glp_load_matrix(lp, ne, ia, ja, ar);
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  glp_simplex(lp, &parm);
  double f = glp_get_obj_val(lp);
  glp_delete_prob(lp);
  return f;
}
