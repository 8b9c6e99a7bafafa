// ref_lp.h: GLPK as the independent reference LP solver of the tests.
#ifndef ASW_TEST_REF_LP_H
#define ASW_TEST_REF_LP_H

#include <glpk.h>

// min cost.x s.t. A x = b (rows <= b when le[i]; le nullable), l <= x <= u; m rows, n <= 72
// columns (A row-major m x n). Runs GLPK's simplex, then recomputes the vertex of its optimal
// basis in long double. Returns 0 optimal (x and *obj set), 1 infeasible, 2 unbounded; negative
// on failure: -100 - (glp_simplex return code), -200 - (glp_get_status), -300 when no reference
// vertex could be computed.
int ref_glpkLp(double* obj, double* x, const double* cost, const double* A, const double* b,
               const int* le, const double* l, const double* u, int m, int n);

// GLPK's simplex on lp, with the ne nonzeros ia, ja, ar (1-based, as glp_load_matrix takes them)
// loaded, its messages off and its default tolerances; deletes lp and returns the objective
// value. For the tests' own LPs (the demand in its direct forms).
double ref_glpkSimplex(glp_prob* lp, int ne, const int* ia, const int* ja, const double* ar);

#endif
