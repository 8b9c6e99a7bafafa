// ref_posture.c: see ref_posture.h.
#include "ref_posture.h"

#include <math.h>
#include <nlopt.h>
#include <string.h>

#include "kinematics.h"

//------------------------------------------------------------------------------------------------
// SO(3)

void ref_mulMat3(double r[9], const double a[9], const double b[9]) {
  double t[9];
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) {
      t[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
    }
  }
  memcpy(r, t, sizeof(t));
}

void ref_mulMatVec3(double r[3], const double a[9], const double v[3]) {
  double t[3];
  for (int i = 0; i < 3; i++)
    t[i] = a[3 * i] * v[0] + a[3 * i + 1] * v[1] + a[3 * i + 2] * v[2];
  memcpy(r, t, sizeof(t));
}

static void skew(double K[9], const double w[3]) {
  K[0] = 0, K[1] = -w[2], K[2] = w[1];
  K[3] = w[2], K[4] = 0, K[5] = -w[0];
  K[6] = -w[1], K[7] = w[0], K[8] = 0;
}

// I + a K + b K^2 with K = [w]x.
static void seriesRot(double R[9], const double w[3], double a, double b) {
  double K[9], K2[9];
  skew(K, w);
  ref_mulMat3(K2, K, K);
  for (int i = 0; i < 9; i++)
    R[i] = a * K[i] + b * K2[i] + (i % 4 == 0 ? 1.0 : 0.0);
}

void ref_expRot(double R[9], const double w[3]) {
  double th2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2], th = sqrt(th2), a, b;
  if (th < 1e-4) {
    a = 1 - th2 / 6 * (1 - th2 / 20);
    b = 0.5 - th2 / 24 * (1 - th2 / 30);
  } else {
    a = sin(th) / th;
    b = (1 - cos(th)) / th2;
  }
  seriesRot(R, w, a, b);
}

void ref_leftJacobian(double J[9], const double w[3]) {
  double th2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2], th = sqrt(th2), a, b;
  if (th < 1e-3) {
    a = 0.5 - th2 / 24 * (1 - th2 / 30);
    b = 1.0 / 6 - th2 / 120 * (1 - th2 / 42);
  } else {
    a = (1 - cos(th)) / th2;
    b = (th - sin(th)) / (th2 * th);
  }
  seriesRot(J, w, a, b);
}

void ref_logRot(double w[3], const double R[9]) {
  // Rotation matrix -> unit quaternion with q[0] >= 0 (the engine's, largest-pivot branch), then
  // w = 2 atan2(|v|, s) v / |v|.
  double q[4];
  asw_quatFromRotation(q, R);
  if (q[0] < 0) {
    for (int i = 0; i < 4; i++)
      q[i] = -q[i];
  }
  double vn = sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  double f = vn < 1e-300 ? 2.0 : 2 * atan2(vn, q[0]) / vn;
  for (int i = 0; i < 3; i++)
    w[i] = f * q[1 + i];
}

// g <- g J (row vector times matrix), for the rotation block of a gradient row.
static void chainRow(double g[3], const double J[9]) {
  double t[3];
  for (int c = 0; c < 3; c++)
    t[c] = g[0] * J[c] + g[1] * J[3 + c] + g[2] * J[6 + c];
  memcpy(g, t, sizeof(t));
}

void ref_defaultOptions(refOptions* o) {
  o->xtol_rel = 1e-14;
  o->ftol_rel = 1e-15;
  o->ctol = 1e-13;
  o->maxeval = 20000;
  o->maxpass = 3;
}

//------------------------------------------------------------------------------------------------
// What both formulations share: min H(x) s.t. c(x) = 0 in a chart x about a point, the last
// evaluation cached (the objective and the constraints ask for the same x), and the SLSQP
// passes, each restarted in a new chart at the point the previous one reached.

typedef struct RefProb_ RefProb;
// H, its gradient, c and its Jacobian at x (gradients exact in the chart's coordinates).
typedef void (*refEvalFn)(RefProb* pr, const double* x);
// The coordinates of the chart's origin.
typedef void (*refOriginFn)(const RefProb* pr, double* x);
// Moves the chart's origin to the point x.
typedef void (*refRecenterFn)(RefProb* pr, const double* x);

struct RefProb_ {
  const aswModel* m;
  const aswGrip* g;
  int nx, neq;  // variables, equations
  refEvalFn eval;
  refOriginFn origin;
  refRecenterFn recenter;
  int evals;
  int have;  // the cache holds x
  double x[ASW_NQ];
  double H, grad[ASW_NQ];
  double c[ASW_NEQ], C[ASW_NEQ * ASW_NQ];
};

static RefProb refProb(const aswModel* m, const aswGrip* g, int nx, int neq, refEvalFn eval,
                       refOriginFn origin, refRecenterFn recenter) {
  return (RefProb){
      .m = m, .g = g, .nx = nx, .neq = neq, .eval = eval, .origin = origin, .recenter = recenter};
}

static void refEval(RefProb* pr, const double* x) {
  if (pr->have && memcmp(x, pr->x, sizeof(double) * (size_t)pr->nx) == 0) return;
  pr->eval(pr, x);
  memcpy(pr->x, x, sizeof(double) * (size_t)pr->nx);
  pr->have = 1;
}

static double refObjective(unsigned n, const double* x, double* grad, void* data) {
  RefProb* pr = data;
  refEval(pr, x);
  pr->evals++;
  if (grad) memcpy(grad, pr->grad, sizeof(double) * n);
  return pr->H;
}

static void refConstraints(unsigned m, double* result, unsigned n, const double* x, double* grad,
                           void* data) {
  RefProb* pr = data;
  refEval(pr, x);
  memcpy(result, pr->c, sizeof(double) * m);
  if (grad) memcpy(grad, pr->C, sizeof(double) * m * n);
}

// H at the angles alpha and its gradient dH/dalpha dalpha/dx (dalpha: 9 x nx).
static void ergonomicAt(RefProb* pr, const double* alpha, const double* dalpha) {
  double dH[ASW_NANGLE];
  pr->H = asw_ergonomic(pr->m, alpha, dH);
  for (int j = 0; j < pr->nx; j++) {
    double s = 0;
    for (int i = 0; i < ASW_NANGLE; i++)
      s += dH[i] * dalpha[i * pr->nx + j];
    pr->grad[j] = s;
  }
}

static double norm(const double* v, int n) {
  double s = 0;
  for (int i = 0; i < n; i++)
    s += v[i] * v[i];
  return sqrt(s);
}

// SLSQP passes from the chart's origin until H stops decreasing or opt->maxpass have run (opt
// NULL: ref_defaultOptions); on return the chart's origin is the solution and the cache holds it.
static int refSolve(RefProb* pr, const refOptions* opt, refInfo* info) {
  refOptions def;
  if (!opt) {
    ref_defaultOptions(&def);
    opt = &def;
  }
  double tol[ASW_NEQ];
  for (int i = 0; i < pr->neq; i++)
    tol[i] = opt->ctol;
  int res = NLOPT_FAILURE, pass = 0;
  double Hprev = 0;
  for (pass = 0; pass < opt->maxpass; pass++) {
    nlopt_opt o = nlopt_create(NLOPT_LD_SLSQP, (unsigned)pr->nx);
    if (!o) return NLOPT_OUT_OF_MEMORY;
    nlopt_set_min_objective(o, refObjective, pr);
    nlopt_add_equality_mconstraint(o, (unsigned)pr->neq, refConstraints, pr, tol);
    nlopt_set_xtol_rel(o, opt->xtol_rel);
    nlopt_set_ftol_rel(o, opt->ftol_rel);
    nlopt_set_maxeval(o, opt->maxeval);
    double x[ASW_NQ], f = 0;
    pr->origin(pr, x);
    pr->have = 0;
    res = nlopt_optimize(o, x, &f);
    nlopt_destroy(o);
    // New chart at the point reached.
    pr->recenter(pr, x);
    pr->have = 0;
    pr->origin(pr, x);
    refEval(pr, x);
    if (pass > 0 && !(pr->H < Hprev - 1e-15 * fmax(1, fabs(Hprev)))) {
      pass++;
      break;
    }
    Hprev = pr->H;
  }
  if (info) {
    info->result = res;
    info->evals = pr->evals;
    info->passes = pass;
    info->H = pr->H;
    info->residual = norm(pr->c, pr->neq);
  }
  return res;
}

//------------------------------------------------------------------------------------------------
// Body coordinates: x = (r_k, phi_k) for k = 0..3, R_k = exp([phi_k]x) R_k^0.

typedef struct {
  RefProb base;
  aswBodies b0;  // the chart's origin
} BodyProb;

static void bodiesAt(const BodyProb* pr, const double* x, aswBodies* b, double J[ASW_NBODY][9]) {
  for (int k = 0; k < ASW_NBODY; k++) {
    double E[9];
    for (int c = 0; c < 3; c++)
      b->pos[k][c] = x[6 * k + c];
    ref_expRot(E, x + 6 * k + 3);
    ref_mulMat3(b->R[k], E, pr->b0.R[k]);
    if (J) ref_leftJacobian(J[k], x + 6 * k + 3);
  }
}

static void bodyEval(RefProb* base, const double* x) {
  BodyProb* pr = (BodyProb*)base;
  aswBodies b;
  double J[ASW_NBODY][9], alpha[ASW_NANGLE], dalpha[ASW_NANGLE * ASW_NQ];
  bodiesAt(pr, x, &b, J);
  asw_angles(base->m, &b, alpha, dalpha);
  ergonomicAt(base, alpha, dalpha);
  asw_constraints(base->m, &b, base->g, base->c, base->C);
  for (int k = 0; k < ASW_NBODY; k++) {
    chainRow(base->grad + 6 * k + 3, J[k]);
    for (int r = 0; r < ASW_NEQ; r++)
      chainRow(base->C + r * ASW_NQ + 6 * k + 3, J[k]);
  }
}

// The chart's origin: the positions of b0, no rotation.
static void bodyOrigin(const RefProb* base, double* x) {
  const BodyProb* pr = (const BodyProb*)base;
  for (int k = 0; k < ASW_NBODY; k++) {
    for (int c = 0; c < 3; c++) {
      x[6 * k + c] = pr->b0.pos[k][c];
      x[6 * k + 3 + c] = 0;
    }
  }
}

static void bodyRecenter(RefProb* base, const double* x) {
  BodyProb* pr = (BodyProb*)base;
  aswBodies b;
  bodiesAt(pr, x, &b, NULL);
  pr->b0 = b;
}

int ref_solveBodies(const aswModel* m, const aswGrip* g, const aswBodies* start,
                    const refOptions* opt, aswBodies* out, refInfo* info) {
  BodyProb pr = {refProb(m, g, ASW_NQ, ASW_NEQ, bodyEval, bodyOrigin, bodyRecenter), *start};
  int res = refSolve(&pr.base, opt, info);
  if (out) *out = pr.b0;
  return res;
}

//------------------------------------------------------------------------------------------------
// Joint coordinates: pose = aswk_step(p0, x).

typedef struct {
  RefProb base;
  aswPose p0;  // the chart's origin
} JointProb;

static void jointEval(RefProb* base, const double* x) {
  JointProb* pr = (JointProb*)base;
  aswPose p = pr->p0;
  aswKin k;
  double J[9], alpha[ASW_NANGLE], dalpha[ASW_NANGLE * ASW_NDOF];
  aswk_step(&p, x);
  aswk_forward(base->m, &p, &k);
  aswk_angles(base->m, &k, alpha, dalpha);
  ergonomicAt(base, alpha, dalpha);
  aswk_grip(&k, base->g, base->c, base->C);
  ref_leftJacobian(J, x);
  chainRow(base->grad, J);
  for (int r = 0; r < ASW_NGRIP; r++)
    chainRow(base->C + r * ASW_NDOF, J);
}

// The chart's origin: no step from p0.
static void jointOrigin(const RefProb* base, double* x) {
  memset(x, 0, sizeof(double) * (size_t)base->nx);
}

static void jointRecenter(RefProb* base, const double* x) {
  aswk_step(&((JointProb*)base)->p0, x);
}

int ref_solveJoints(const aswModel* m, const aswGrip* g, const aswPose* start,
                    const refOptions* opt, aswPose* out, refInfo* info) {
  JointProb pr = {refProb(m, g, ASW_NDOF, ASW_NGRIP, jointEval, jointOrigin, jointRecenter),
                  *start};
  int res = refSolve(&pr.base, opt, info);
  if (out) *out = pr.p0;
  return res;
}
