// test_kinematics.c: engine/src/kinematics.c (Section 2.1-2.3 of the paper): coordinate and
// equation counts, the rank of Phi_q, every analytic Jacobian against central differences,
// the reference posture of Fig. 1 and the sign conventions of the nine angles (Table 1).
//
// Model: fixture_paperKinematics() (Tables 1, 3, 4 typed in), not the model-file loader.
#include <criterion/criterion.h>
#include <criterion/logging.h>
#include <float.h>
#include <math.h>
#include <string.h>

#include "armsweep.h"
#include "fixtures.h"
#include "kinematics.h"
#include "ref_posture.h"
#include "spatial.h"

static const double DEG = M_PI / 180;

//------------------------------------------------------------------------------------------------
// Helpers

static double dot3(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(double r[3], const double a[3], const double b[3]) {
  double t[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  memcpy(r, t, sizeof(t));
}

static void normalize3(double a[3]) {
  double n = sqrt(dot3(a, a));
  for (int i = 0; i < 3; i++)
    a[i] /= n;
}

// Point s of body k (CoM frame) in global coordinates.
static void bodyPoint(double out[3], const aswBodies* b, int k, const double s[3]) {
  ref_mulMatVec3(out, b->R[k], s);
  for (int i = 0; i < 3; i++)
    out[i] += b->pos[k][i];
}

// A grip target that the posture b satisfies exactly: the knob point at the hand's grip point
// P, the knob axis along the hand's fist axis, the tangent turned by a random angle about it.
static void gripAtBodies(const aswModel* m, const aswBodies* b, aswGrip* g,
                         unsigned long long* rng) {
  memset(g, 0, sizeof(*g));
  const double ha[3] = {0, -1, 0};
  bodyPoint(g->point, b, ASW_HAND, m->pP_p);
  memcpy(g->hand_axis, ha, sizeof(ha));
  ref_mulMatVec3(g->axis, b->R[ASW_HAND], ha);
  double e[3] = {1, 0, 0}, p1[3], p2[3];
  if (fabs(g->axis[0]) > 0.9) e[0] = 0, e[2] = 1;
  cross3(p1, g->axis, e);
  normalize3(p1);
  cross3(p2, g->axis, p1);
  double a = 2 * M_PI * fixture_rand(rng);
  for (int i = 0; i < 3; i++)
    g->tangent[i] = cos(a) * p1[i] + sin(a) * p2[i];
  cross3(g->t2, g->axis, g->tangent);
  memcpy(g->wheel_axis, g->axis, sizeof(g->axis));
}

// Body coordinate j moved by h in the engine's chart: positions additively, orientations by
// R <- exp([h e_c]x) R.
static void perturbBodies(aswBodies* b, int j, double h) {
  int k = j / 6, c = j % 6;
  if (c < 3) {
    b->pos[k][c] += h;
    return;
  }
  double w[3] = {0, 0, 0}, E[9];
  w[c - 3] = h;
  ref_expRot(E, w);
  ref_mulMat3(b->R[k], E, b->R[k]);
}

// A random posture: the pose (fixture_randomPose), its kinematics (aswk_forward) and bodies
// (asw_bodiesFromPose); with DRAW_GRIP then a grip target that the bodies satisfy
// (gripAtBodies), with DRAW_OFF then the bodies moved off the constraint manifold (every body
// coordinate by up to +-0.025).
typedef struct {
  aswPose p;
  aswKin k;
  aswBodies b;
  aswGrip g;
} Sample;

enum { DRAW_NONE = 0, DRAW_POSE = 1, DRAW_GRIP = 2 | DRAW_POSE, DRAW_OFF = 4 | DRAW_POSE };

static Sample randomSample(const aswModel* m, unsigned long long* rng, int draw) {
  Sample x;
  memset(&x, 0, sizeof(x));
  fixture_randomPose(&x.p, rng);
  aswk_forward(m, &x.p, &x.k);
  asw_bodiesFromPose(m, &x.p, &x.b);
  if ((draw & DRAW_GRIP) == DRAW_GRIP) gripAtBodies(m, &x.b, &x.g, rng);
  if ((draw & DRAW_OFF) == DRAW_OFF) {
    for (int j = 0; j < ASW_NQ; j++)
      perturbBodies(&x.b, j, 0.05 * (fixture_rand(rng) - 0.5));
  }
  return x;
}

// Angle difference wrapped to (-pi, pi] (atan2 branch cuts).
static double angleDiff(double a, double b) {
  double d = a - b;
  while (d > M_PI)
    d -= 2 * M_PI;
  while (d <= -M_PI)
    d += 2 * M_PI;
  return d;
}

// A function of the bodies (and the grip target) whose derivatives are checked.
typedef void (*BodyFn)(const aswModel* m, const aswBodies* b, const aswGrip* g, double* out);

static void constraintsOf(const aswModel* m, const aswBodies* b, const aswGrip* g, double* out) {
  asw_constraints(m, b, g, out, NULL);
}

static void anglesOf(const aswModel* m, const aswBodies* b, const aswGrip* g, double* out) {
  (void)g;
  asw_angles(m, b, out, NULL);
}

static void ergonomicOf(const aswModel* m, const aswBodies* b, const aswGrip* g, double* out) {
  double a[ASW_NANGLE];
  anglesOf(m, b, g, a);
  out[0] = asw_ergonomic(m, a, NULL);
}

// Central differences of f (nf <= 22 outputs) over the 24 body coordinates at b, step h:
// fd is nf x 24, row-major; with wrap the outputs are angles, differenced modulo 2 pi.
static void fdBodies(double* fd, BodyFn f, int nf, int wrap, const aswModel* m, const aswBodies* b,
                     const aswGrip* g, double h) {
  for (int j = 0; j < ASW_NQ; j++) {
    aswBodies bp = *b, bm = *b;
    double fp[ASW_NEQ], fm[ASW_NEQ];
    perturbBodies(&bp, j, h);
    perturbBodies(&bm, j, -h);
    f(m, &bp, g, fp);
    f(m, &bm, g, fm);
    for (int i = 0; i < nf; i++)
      fd[i * ASW_NQ + j] = (wrap ? angleDiff(fp[i], fm[i]) : fp[i] - fm[i]) / (2 * h);
  }
}

// The five-point stencil: the offset of its point t (0..3) in steps (-2, -1, +1, +2), and the
// fourth-order central difference from the values there (exact for a quartic up to rounding).
static double stencil(int t) {
  return t < 2 ? t - 2 : t - 1;
}

static double fivePoint(const double f[4], double h) {
  return (f[0] - 8 * f[1] + 8 * f[2] - f[3]) / (12 * h);
}

// Comparison of an analytic matrix with its central-difference estimate.
typedef struct {
  double maxrel;   // max over entries |a - fd| / max(|fd|, floor)
  double frobrel;  // max over matrices ||A - FD||_F / ||FD||_F
  double minfd;    // min over matrices ||FD||_F (the check is not vacuous)
  double flipped;  // min over matrices of the entry-wise error of -A (a sign error is caught)
} FdStat;

static FdStat fdNew(void) {
  return (FdStat){0, 0, INFINITY, INFINITY};
}

static const double FD_FLOOR = 1e-3;  // absolute floor of the entry-wise relative error
static const double FD_TOL = 1e-6;

static void fdCompare(FdStat* s, const double* a, const double* fd, int n) {
  double num = 0, den = 0, mx = 0, mxf = 0;
  for (int i = 0; i < n; i++) {
    double sc = fmax(fabs(fd[i]), FD_FLOOR);
    mx = fmax(mx, fabs(a[i] - fd[i]) / sc);
    mxf = fmax(mxf, fabs(-a[i] - fd[i]) / sc);
    num += (a[i] - fd[i]) * (a[i] - fd[i]);
    den += fd[i] * fd[i];
  }
  s->maxrel = fmax(s->maxrel, mx);
  s->frobrel = fmax(s->frobrel, sqrt(num / den));
  s->minfd = fmin(s->minfd, sqrt(den));
  s->flipped = fmin(s->flipped, mxf);
}

static void fdAssert(const FdStat* s, const char* what, double minnorm) {
  cr_log_info(
      "%s: max entry error %.3e (floor %.0e), max Frobenius error %.3e, "
      "min |FD| %.3e, error of the negated Jacobian %.3e",
      what, s->maxrel, FD_FLOOR, s->frobrel, s->minfd, s->flipped);
  cr_assert(s->maxrel < FD_TOL, "%s: entry error %.3e >= %.0e", what, s->maxrel, FD_TOL);
  cr_assert(s->frobrel < FD_TOL, "%s: Frobenius error %.3e >= %.0e", what, s->frobrel, FD_TOL);
  cr_assert(s->minfd > minnorm, "%s: |FD| = %.3e: the check would be vacuous", what, s->minfd);
  cr_assert(s->flipped > 1, "%s: a sign error would not be caught (%.3e)", what, s->flipped);
}

// A derivative test: trial(m, x, rng, st, ctx) at NFD random postures x of the paper model
// (randomSample with `draw`; DRAW_NONE: the trial draws its own), the random numbers drawn from
// `seed`; st[0..nst) its comparisons, ctx what else it gathers.
typedef void (*FdTrial)(const aswModel* m, const Sample* x, unsigned long long* rng, FdStat* st,
                        void* ctx);

static const int NFD = 60;  // random postures per derivative test

static void fdTrials(unsigned long long seed, int draw, FdTrial trial, FdStat* st, int nst,
                     void* ctx) {
  aswModel m;
  fixture_paperKinematics(&m);
  unsigned long long rng = seed;
  for (int i = 0; i < nst; i++)
    st[i] = fdNew();
  for (int t = 0; t < NFD; t++) {
    Sample x;
    if (draw != DRAW_NONE) x = randomSample(&m, &rng, draw);
    trial(&m, &x, &rng, st, ctx);
  }
}

// Singular values of A (rows x cols, rows >= cols, row-major) by one-sided Jacobi, descending.
static void jacobiSvd(const double* A, int rows, int cols, double* sv) {
  double W[24 * 24];
  memcpy(W, A, sizeof(double) * (size_t)(rows * cols));
  for (int sweep = 0; sweep < 60; sweep++) {
    int rotated = 0;
    for (int p = 0; p < cols - 1; p++) {
      for (int q = p + 1; q < cols; q++) {
        double al = 0, be = 0, ga = 0;
        for (int i = 0; i < rows; i++) {
          al += W[i * cols + p] * W[i * cols + p];
          be += W[i * cols + q] * W[i * cols + q];
          ga += W[i * cols + p] * W[i * cols + q];
        }
        if (fabs(ga) <= 1e-15 * sqrt(al * be) || ga == 0) continue;
        rotated = 1;
        double zeta = (be - al) / (2 * ga);
        double t = (zeta >= 0 ? 1 : -1) / (fabs(zeta) + sqrt(1 + zeta * zeta));
        double c = 1 / sqrt(1 + t * t), s = c * t;
        for (int i = 0; i < rows; i++) {
          double wp = W[i * cols + p], wq = W[i * cols + q];
          W[i * cols + p] = c * wp - s * wq;
          W[i * cols + q] = s * wp + c * wq;
        }
      }
    }
    if (!rotated) break;
  }
  for (int j = 0; j < cols; j++) {
    double s = 0;
    for (int i = 0; i < rows; i++)
      s += W[i * cols + j] * W[i * cols + j];
    sv[j] = sqrt(s);
  }
  for (int i = 0; i < cols; i++) {
    for (int j = i + 1; j < cols; j++) {
      if (sv[j] > sv[i]) {
        double t = sv[i];
        sv[i] = sv[j];
        sv[j] = t;
      }
    }
  }
}

static void transpose(double* out, const double* in, int rows, int cols) {
  for (int i = 0; i < rows; i++) {
    for (int j = 0; j < cols; j++)
      out[j * rows + i] = in[i * cols + j];
  }
}

//------------------------------------------------------------------------------------------------
// 1. Counts and rank

Test(kinematics, counts) {
  cr_assert_eq(ASW_NQ, 24);
  cr_assert_eq(ASW_NQ, 6 * ASW_NBODY);
  cr_assert_eq(ASW_NJOINTEQ, 3 + 5 + 3 + 2 + 4, "O 3, B 5, A 3, C 2, D 4");
  cr_assert_eq(ASW_NGRIP, 5);
  cr_assert_eq(ASW_NEQ, 22);
  cr_assert_eq(ASW_NEQ, ASW_NJOINTEQ + ASW_NGRIP);
  cr_assert_eq(ASW_NDOF, ASW_NQ - ASW_NJOINTEQ, "7 joint coordinates");
  cr_assert_eq(ASW_NANGLE, 9);
}

Test(kinematics, svd_self_check) {
  // The rank test below relies on jacobiSvd: check it on matrices of known singular values.
  double A[24 * 22], sv[22];
  unsigned long long rng = 0x2385a1u;
  // A = U diag(s) with U having orthonormal columns (Gram-Schmidt of random columns).
  for (int i = 0; i < 24 * 22; i++)
    A[i] = fixture_rand(&rng) - 0.5;
  for (int j = 0; j < 22; j++) {
    for (int k = 0; k < j; k++) {
      double d = 0;
      for (int i = 0; i < 24; i++)
        d += A[i * 22 + j] * A[i * 22 + k];
      for (int i = 0; i < 24; i++)
        A[i * 22 + j] -= d * A[i * 22 + k];
    }
    double n = 0;
    for (int i = 0; i < 24; i++)
      n += A[i * 22 + j] * A[i * 22 + j];
    for (int i = 0; i < 24; i++)
      A[i * 22 + j] /= sqrt(n);
  }
  for (int j = 0; j < 22; j++) {
    for (int i = 0; i < 24; i++)
      A[i * 22 + j] *= (j == 7 ? 0.0 : 2.385 / (1 + j));
  }
  jacobiSvd(A, 24, 22, sv);
  for (int j = 0; j < 21; j++) {
    double want = 2.385 / (1 + (j < 7 ? j : j + 1));
    cr_assert(fabs(sv[j] - want) < 1e-13, "sv[%d] = %.17g, want %.17g", j, sv[j], want);
  }
  cr_assert(sv[21] < 1e-14, "zero singular value not found: %.3e", sv[21]);
}

Test(kinematics, rank_of_phiq) {
  aswModel m;
  fixture_paperKinematics(&m);
  unsigned long long rng = 0x5eed0001u;
  double minratio = INFINITY, maxphi = 0, maxjoint = 0, smin = INFINITY, smax = 0;
  for (int trial = 0; trial < 100; trial++) {
    const Sample x = randomSample(&m, &rng, DRAW_GRIP);
    double phi[ASW_NEQ], phiq[ASW_NEQ * ASW_NQ], PT[ASW_NQ * ASW_NEQ], sv[ASW_NEQ];
    asw_constraints(&m, &x.b, &x.g, phi, phiq);
    for (int i = 0; i < ASW_NEQ; i++)
      maxphi = fmax(maxphi, fabs(phi[i]));
    for (int i = 0; i < ASW_NJOINTEQ; i++)
      maxjoint = fmax(maxjoint, fabs(phi[i]));
    transpose(PT, phiq, ASW_NEQ, ASW_NQ);
    jacobiSvd(PT, ASW_NQ, ASW_NEQ, sv);
    minratio = fmin(minratio, sv[ASW_NEQ - 1] / sv[0]);
    smin = fmin(smin, sv[ASW_NEQ - 1]);
    smax = fmax(smax, sv[0]);

    // The same Jacobian with one grip row replaced by a combination of two others must be
    // flagged rank deficient by the same test (the check can fail).
    for (int j = 0; j < ASW_NQ; j++)
      PT[j * ASW_NEQ + 21] = PT[j * ASW_NEQ + 3] - PT[j * ASW_NEQ + 20];
    double svd[ASW_NEQ];
    jacobiSvd(PT, ASW_NQ, ASW_NEQ, svd);
    cr_assert(svd[ASW_NEQ - 1] / svd[0] < 1e-12, "rank deficiency not detected: %.3e",
              svd[ASW_NEQ - 1] / svd[0]);
  }
  cr_log_info(
      "Phi_q (22 x 24) at 100 random postures: sigma_min/sigma_max >= %.3e "
      "(sigma in [%.3e, %.3e]); |Phi| <= %.3e, joint rows <= %.3e",
      minratio, smin, smax, maxphi, maxjoint);
  cr_assert(minratio > 1e-6, "Phi_q rank < 22: sigma_min/sigma_max = %.3e", minratio);
  cr_assert(maxphi < 1e-14, "the grip target built at the pose is not satisfied: %.3e", maxphi);
  // rank 22 of 24 columns: 2 free degrees of freedom
  cr_assert_eq(ASW_NQ - ASW_NEQ, 2);
}

Test(kinematics, joint_equations_hold_by_construction) {
  aswModel m;
  fixture_paperKinematics(&m);
  unsigned long long rng = 0x5eed0002u;
  aswGrip g;
  memset(&g, 0, sizeof(g));
  g.hand_axis[1] = -1;
  g.tangent[0] = 1;
  g.t2[1] = 1;
  double mx = 0;
  for (int trial = 0; trial < 200; trial++) {
    aswPose p;
    aswBodies b;
    fixture_randomPose(&p, &rng);
    // also poses well outside the working range
    if (trial % 2) {
      p.elbow = -3 + 6 * fixture_rand(&rng);
      p.pronation = -3 + 6 * fixture_rand(&rng);
      p.wrist[0] = -3 + 6 * fixture_rand(&rng);
      p.wrist[1] = -3 + 6 * fixture_rand(&rng);
    }
    asw_bodiesFromPose(&m, &p, &b);
    double phi[ASW_NEQ];
    asw_constraints(&m, &b, &g, phi, NULL);
    for (int i = 0; i < ASW_NJOINTEQ; i++)
      mx = fmax(mx, fabs(phi[i]));
    // Rotations stay orthonormal.
    for (int k = 0; k < ASW_NBODY; k++) {
      double RtR[9], Rt[9];
      transpose(Rt, b.R[k], 3, 3);
      ref_mulMat3(RtR, Rt, b.R[k]);
      for (int i = 0; i < 9; i++) {
        cr_assert(fabs(RtR[i] - (i % 4 == 0)) < 1e-14, "body %d not orthonormal", k);
      }
    }
  }
  cr_log_info("17 joint equations at 200 poses from asw_bodiesFromPose: max |Phi_i| = %.3e", mx);
  cr_assert(mx < 1e-14, "joint equations violated by %.3e", mx);
}

//------------------------------------------------------------------------------------------------
// 2. Analytic derivatives against central differences

// Phi_q, also at bodies off the constraint manifold (DRAW_OFF: Phi_q must hold everywhere).
static void constraintJacobianTrial(const aswModel* m, const Sample* x, unsigned long long* rng,
                                    FdStat* st, void* ctx) {
  (void)rng, (void)ctx;
  const double h = 1e-6;
  double phi[ASW_NEQ], phiq[ASW_NEQ * ASW_NQ], fd[ASW_NEQ * ASW_NQ];
  asw_constraints(m, &x->b, &x->g, phi, phiq);
  fdBodies(fd, constraintsOf, ASW_NEQ, 0, m, &x->b, &x->g, h);
  fdCompare(st, phiq, fd, ASW_NEQ * ASW_NQ);
  // Row by row too, so that a sign error in one small row is not hidden by the others.
  for (int i = 0; i < ASW_NEQ; i++)
    fdCompare(st, phiq + i * ASW_NQ, fd + i * ASW_NQ, ASW_NQ);
}

Test(kinematics, fd_constraint_jacobian) {
  FdStat st;
  fdTrials(0x5eed0003u, DRAW_OFF | DRAW_GRIP, constraintJacobianTrial, &st, 1, NULL);
  fdAssert(&st, "Phi_q (asw_constraints, 22 x 24, whole and per row)", 1e-3);
}

static void angleGradientTrial(const aswModel* m, const Sample* x, unsigned long long* rng,
                               FdStat* st, void* ctx) {
  (void)rng, (void)ctx;
  const double h = 1e-6;
  double alpha[ASW_NANGLE], da[ASW_NANGLE * ASW_NQ], fd[ASW_NANGLE * ASW_NQ];
  asw_angles(m, &x->b, alpha, da);
  fdBodies(fd, anglesOf, ASW_NANGLE, 1, m, &x->b, NULL, h);
  for (int i = 0; i < ASW_NANGLE; i++)
    fdCompare(st, da + i * ASW_NQ, fd + i * ASW_NQ, ASW_NQ);
  // The angles do not depend on positions.
  for (int i = 0; i < ASW_NANGLE; i++) {
    for (int k = 0; k < ASW_NBODY; k++) {
      for (int c = 0; c < 3; c++)
        cr_assert_eq(da[i * ASW_NQ + 6 * k + c], 0.0);
    }
  }
}

Test(kinematics, fd_angle_gradient) {
  FdStat st;
  fdTrials(0x5eed0004u, DRAW_OFF, angleGradientTrial, &st, 1, NULL);
  fdAssert(&st, "d alpha / d q (asw_angles, 9 x 24, per row)", 1e-3);
}

static void ergonomicGradientTrial(const aswModel* m, const Sample* x, unsigned long long* rng,
                                   FdStat* st, void* ctx) {
  (void)x, (void)ctx;
  // dH/dalpha at random angles inside and outside the limits.
  double alpha[ASW_NANGLE], dH[ASW_NANGLE], fd[ASW_NANGLE];
  for (int i = 0; i < ASW_NANGLE; i++) {
    double lo = m->alpha_min[i], hi = m->alpha_max[i];
    alpha[i] = lo + (hi - lo) * (1.4 * fixture_rand(rng) - 0.2);
  }
  asw_ergonomic(m, alpha, dH);
  for (int i = 0; i < ASW_NANGLE; i++) {
    // Five-point central difference: exact for the quartic of Eq. 1 up to rounding.
    const double h = 1e-3;
    double H[4];
    for (int s = 0; s < 4; s++) {
      double a[ASW_NANGLE];
      memcpy(a, alpha, sizeof(a));
      a[i] += stencil(s) * h;
      H[s] = asw_ergonomic(m, a, NULL);
    }
    fd[i] = fivePoint(H, h);
  }
  fdCompare(&st[0], dH, fd, ASW_NANGLE);

  // dH/dq = dH/dalpha dalpha/dq against differences of H(q).
  const Sample y = randomSample(m, rng, DRAW_POSE);
  double da[ASW_NANGLE * ASW_NQ], g[ASW_NQ], fq[ASW_NQ];
  asw_angles(m, &y.b, alpha, da);
  asw_ergonomic(m, alpha, dH);
  for (int j = 0; j < ASW_NQ; j++) {
    g[j] = 0;
    for (int i = 0; i < ASW_NANGLE; i++)
      g[j] += dH[i] * da[i * ASW_NQ + j];
  }
  fdBodies(fq, ergonomicOf, 1, 0, m, &y.b, NULL, 1e-6);
  fdCompare(&st[1], g, fq, ASW_NQ);
}

Test(kinematics, fd_ergonomic_gradient) {
  FdStat st[2];
  fdTrials(0x5eed0005u, DRAW_NONE, ergonomicGradientTrial, st, 2, NULL);
  fdAssert(&st[0], "dH/dalpha (asw_ergonomic, 9)", 1e-2);
  fdAssert(&st[1], "dH/dq = dH/dalpha dalpha/dq (24)", 1e-2);
}

// Pose with joint coordinate j moved by h (aswk_step: shoulder as a global rotation vector).
static void stepPose(aswPose* p, int j, double h) {
  double dx[ASW_NDOF] = {0};
  dx[j] = h;
  aswk_step(p, dx);
}

static void jointCoordinatesTrial(const aswModel* m, const Sample* x, unsigned long long* rng,
                                  FdStat* st, void* ctx) {
  (void)ctx;
  const double h = 1e-6;
  // A grip target near (not at) the pose.
  aswGrip g = x->g;
  for (int c = 0; c < 3; c++)
    g.point[c] += 0.05 * (fixture_rand(rng) - 0.5);
  double alpha[ASW_NANGLE], da[ASW_NANGLE * ASW_NDOF], fda[ASW_NANGLE * ASW_NDOF];
  double gr[ASW_NGRIP], G[ASW_NGRIP * ASW_NDOF], fdg[ASW_NGRIP * ASW_NDOF];
  double J[ASW_NQ * ASW_NDOF], fdj[ASW_NQ * ASW_NDOF];
  aswk_angles(m, &x->k, alpha, da);
  aswk_grip(&x->k, &g, gr, G);
  aswk_jacobian(&x->k, J);
  for (int j = 0; j < ASW_NDOF; j++) {
    aswPose pp = x->p, pm = x->p;
    aswKin kp, km;
    stepPose(&pp, j, h);
    stepPose(&pm, j, -h);
    aswk_forward(m, &pp, &kp);
    aswk_forward(m, &pm, &km);
    double ap[ASW_NANGLE], am[ASW_NANGLE], gp[ASW_NGRIP], gm[ASW_NGRIP];
    aswk_angles(m, &kp, ap, NULL);
    aswk_angles(m, &km, am, NULL);
    aswk_grip(&kp, &g, gp, NULL);
    aswk_grip(&km, &g, gm, NULL);
    for (int i = 0; i < ASW_NANGLE; i++)
      fda[i * ASW_NDOF + j] = angleDiff(ap[i], am[i]) / (2 * h);
    for (int i = 0; i < ASW_NGRIP; i++)
      fdg[i * ASW_NDOF + j] = (gp[i] - gm[i]) / (2 * h);
    for (int body = 0; body < ASW_NBODY; body++) {
      double Rt[9], Rrel[9], w[3];
      for (int c = 0; c < 3; c++) {
        fdj[(6 * body + c) * ASW_NDOF + j] = (kp.b.pos[body][c] - km.b.pos[body][c]) / (2 * h);
      }
      transpose(Rt, km.b.R[body], 3, 3);
      ref_mulMat3(Rrel, kp.b.R[body], Rt);
      ref_logRot(w, Rrel);
      for (int c = 0; c < 3; c++)
        fdj[(6 * body + 3 + c) * ASW_NDOF + j] = w[c] / (2 * h);
    }
  }
  for (int i = 0; i < ASW_NANGLE; i++)
    fdCompare(&st[0], da + i * ASW_NDOF, fda + i * ASW_NDOF, ASW_NDOF);
  for (int i = 0; i < ASW_NGRIP; i++)
    fdCompare(&st[1], G + i * ASW_NDOF, fdg + i * ASW_NDOF, ASW_NDOF);
  for (int body = 0; body < ASW_NBODY; body++) {
    fdCompare(&st[2], J + 6 * body * ASW_NDOF, fdj + 6 * body * ASW_NDOF, 6 * ASW_NDOF);
  }
  // Joint- and body-coordinate angle derivatives agree through the body twists:
  // dalpha/dx = dalpha/dq J.
  double db[ASW_NANGLE * ASW_NQ], a2[ASW_NANGLE];
  asw_angles(m, &x->k.b, a2, db);
  for (int i = 0; i < ASW_NANGLE; i++) {
    for (int j = 0; j < ASW_NDOF; j++) {
      double s = 0;
      for (int q = 0; q < ASW_NQ; q++)
        s += db[i * ASW_NQ + q] * J[q * ASW_NDOF + j];
      cr_assert(fabs(s - da[i * ASW_NDOF + j]) < 1e-12, "alpha%d/x%d: %.17g vs %.17g", i + 1, j, s,
                da[i * ASW_NDOF + j]);
    }
    cr_assert_eq(a2[i], alpha[i]);
  }
}

Test(kinematics, fd_joint_coordinates) {
  FdStat st[3];
  fdTrials(0x5eed0006u, DRAW_GRIP, jointCoordinatesTrial, st, 3, NULL);
  fdAssert(&st[0], "d alpha / d x (aswk_angles, 9 x 7, per row)", 1e-3);
  fdAssert(&st[1], "G (aswk_grip, 5 x 7, per row)", 1e-3);
  fdAssert(&st[2], "body twists (aswk_jacobian, 24 x 7, per body)", 1e-2);
}

// The posture solver's one-pass gradient dH/dx (aswk_ergonomicGrad) against the contraction of
// the 9 x 7 angle derivatives with dH/dalpha, and against central differences of H(x).
static void fusedGradientTrial(const aswModel* m, const Sample* x, unsigned long long* rng,
                               FdStat* st, void* ctx) {
  double* worst = ctx;
  const double h = 1e-4;
  (void)rng;
  double alpha[ASW_NANGLE], a2[ASW_NANGLE], da[ASW_NANGLE * ASW_NDOF], dH[ASW_NANGLE];
  double grad[ASW_NDOF], ref[ASW_NDOF], fd[ASW_NDOF];
  double H = aswk_ergonomicGrad(m, &x->k, alpha, grad, NULL);
  aswk_angles(m, &x->k, a2, da);
  double H2 = asw_ergonomic(m, a2, dH);
  cr_assert_eq(H, H2, "H %.17g vs %.17g", H, H2);
  double gmax = 0;
  for (int j = 0; j < ASW_NDOF; j++) {
    ref[j] = 0;
    for (int i = 0; i < ASW_NANGLE; i++)
      ref[j] += dH[i] * da[i * ASW_NDOF + j];
    gmax = fmax(gmax, fabs(ref[j]));
    // Five-point stencil (fourth order): rounding of H stays far below the tolerance.
    double Hs[4];
    for (int q = 0; q < 4; q++) {
      aswPose pq = x->p;
      aswKin kq;
      double aq[ASW_NANGLE];
      stepPose(&pq, j, stencil(q) * h);
      aswk_forward(m, &pq, &kq);
      aswk_angles(m, &kq, aq, NULL);
      Hs[q] = asw_ergonomic(m, aq, NULL);
    }
    fd[j] = fivePoint(Hs, h);
  }
  for (int j = 0; j < ASW_NDOF; j++)
    *worst = fmax(*worst, fabs(grad[j] - ref[j]) / fmax(gmax, 1e-300));
  fdCompare(st, grad, fd, ASW_NDOF);
}

Test(kinematics, fused_ergonomic_gradient) {
  FdStat st;
  double worst = 0;
  fdTrials(0x5eed0016u, DRAW_POSE, fusedGradientTrial, &st, 1, &worst);
  cr_log_info("fused dH/dx against the contracted 9 x 7 derivatives: max rel. diff %.2e", worst);
  cr_assert(worst < 1e-13, "fused gradient differs from the contraction by %.3g", worst);
  fdAssert(&st, "dH/dx (aswk_ergonomicGrad, 7)", 1e-3);
}

// F = dH/dx + G^T lam at a pose (the gradient of the Lagrangian the posture solver zeroes).
static void lagrangianGrad(const aswModel* m, const aswPose* p, const aswGrip* g,
                           const double lam[ASW_NGRIP], double F[ASW_NDOF]) {
  aswKin k;
  double alpha[ASW_NANGLE], gr[ASW_NGRIP], G[ASW_NGRIP * ASW_NDOF];
  aswk_forward(m, p, &k);
  aswk_ergonomicGrad(m, &k, alpha, F, NULL);
  aswk_grip(&k, g, gr, G);
  for (int j = 0; j < ASW_NDOF; j++) {
    for (int i = 0; i < ASW_NGRIP; i++)
      F[j] += G[i * ASW_NDOF + j] * lam[i];
  }
}

// The closed-form rates K z of the Lagrangian's gradient (aswk_lagrangianRate) against
// fourth-order central differences of F(x (+) h z), for random poses, multipliers, grip targets
// and directions (the 7 unit ones and a random one).
static void lagrangianRateTrial(const aswModel* m, const Sample* x, unsigned long long* rng,
                                FdStat* st, void* ctx) {
  (void)ctx;
  const double h = 1e-4;
  double lam[ASW_NGRIP], z[ASW_NDOF + 1][ASW_NDOF], Kz[ASW_NDOF + 1][ASW_NDOF];
  for (int i = 0; i < ASW_NGRIP; i++)
    lam[i] = 4 * (fixture_rand(rng) - 0.5);
  memset(z, 0, sizeof(z));
  for (int j = 0; j < ASW_NDOF; j++) {
    z[j][j] = 1;
    z[ASW_NDOF][j] = 2 * (fixture_rand(rng) - 0.5);
  }
  aswk_lagrangianRate(m, &x->k, &x->g, lam, NULL, NULL, (const double(*)[ASW_NDOF])z, ASW_NDOF + 1,
                      Kz);
  // With the angles and gradients handed over from aswk_ergonomicGrad: the same rates.
  double Kz2[ASW_NDOF + 1][ASW_NDOF], al[ASW_NANGLE], gr[ASW_NDOF], wv[ASW_NANGLE][3];
  aswk_ergonomicGrad(m, &x->k, al, gr, wv);
  aswk_lagrangianRate(m, &x->k, &x->g, lam, al, (const double(*)[3])wv,
                      (const double(*)[ASW_NDOF])z, ASW_NDOF + 1, Kz2);
  cr_assert(memcmp(Kz, Kz2, sizeof(Kz)) == 0, "rates differ with precomputed angles");
  for (int q = 0; q <= ASW_NDOF; q++) {
    double Fs[4][ASW_NDOF], fd[ASW_NDOF];
    for (int t = 0; t < 4; t++) {
      aswPose pt = x->p;
      double dx[ASW_NDOF];
      for (int j = 0; j < ASW_NDOF; j++)
        dx[j] = stencil(t) * h * z[q][j];
      aswk_step(&pt, dx);
      lagrangianGrad(m, &pt, &x->g, lam, Fs[t]);
    }
    for (int j = 0; j < ASW_NDOF; j++) {
      const double f[4] = {Fs[0][j], Fs[1][j], Fs[2][j], Fs[3][j]};
      fd[j] = fivePoint(f, h);
    }
    fdCompare(st, Kz[q], fd, ASW_NDOF);
  }
}

Test(kinematics, lagrangian_rate_against_differences) {
  FdStat st;
  fdTrials(0x5eed0017u, DRAW_GRIP, lagrangianRateTrial, &st, 1, NULL);
  fdAssert(&st, "K z (aswk_lagrangianRate, 8 directions)", 1e-3);
}

// aswk_bodyRates (angular and CoM velocities from the joint screws) against the body twists
// aswk_jacobian forms, J z, at random poses and rates.
Test(kinematics, body_rates_equal_jacobian_times_rates) {
  aswModel m;
  fixture_paperKinematics(&m);
  unsigned long long rng = 0x5eed0019u;
  double worst = 0;
  for (int t = 0; t < 200; t++) {
    const Sample x = randomSample(&m, &rng, DRAW_POSE);
    double z[ASW_NDOF], J[ASW_NQ * ASW_NDOF], om[ASW_NBODY][3], v[ASW_NBODY][3];
    for (int j = 0; j < ASW_NDOF; j++)
      z[j] = 2 * fixture_rand(&rng) - 1;
    aswk_jacobian(&x.k, J);
    aswk_bodyRates(&x.k, z, om, v);
    for (int b = 0; b < ASW_NBODY; b++) {
      for (int c = 0; c < 3; c++) {
        double jv = 0, jw = 0;
        for (int j = 0; j < ASW_NDOF; j++) {
          jv += J[(6 * b + c) * ASW_NDOF + j] * z[j];
          jw += J[(6 * b + 3 + c) * ASW_NDOF + j] * z[j];
        }
        worst = fmax(worst, fmax(fabs(jv - v[b][c]), fabs(jw - om[b][c])));
      }
    }
  }
  cr_log_info("aswk_bodyRates vs J z: %.2e", worst);
  cr_assert(worst < 1e-14, "body rates differ from J z by %.3e", worst);
}

// aswv_expRot's series branch (|w| < 0.0316) against the Rodrigues formula in long double, on
// both sides of the switch; and aswk_step's conditional re-orthonormalization: a million
// random small steps leave R^T R within 1e-14 of the identity.
Test(kinematics, exp_rot_series_and_drift) {
  unsigned long long rng = 0x5eed0018u;
  double worst = 0;
  for (int t = 0; t < 20000; t++) {
    double w[3], R[9];
    const double mag = pow(10, -12 + 11.5 * fixture_rand(&rng));  // 1e-12 .. 0.3
    for (int c = 0; c < 3; c++)
      w[c] = mag * (2 * fixture_rand(&rng) - 1);
    aswv_expRot(R, w);
    long double th =
        sqrtl((long double)w[0] * w[0] + (long double)w[1] * w[1] + (long double)w[2] * w[2]);
    long double u[3] = {w[0] / th, w[1] / th, w[2] / th}, c = cosl(th), s = sinl(th), v = 1 - c;
    long double Q[9] = {
        c + u[0] * u[0] * v,        u[0] * u[1] * v - u[2] * s, u[0] * u[2] * v + u[1] * s,
        u[1] * u[0] * v + u[2] * s, c + u[1] * u[1] * v,        u[1] * u[2] * v - u[0] * s,
        u[2] * u[0] * v - u[1] * s, u[2] * u[1] * v + u[0] * s, c + u[2] * u[2] * v};
    for (int k = 0; k < 9; k++)
      worst = fmax(worst, (double)fabsl(R[k] - Q[k]));
  }
  aswPose p;
  fixture_randomPose(&p, &rng);
  double drift = 0;
  for (int t = 0; t < 1000000; t++) {
    double dx[ASW_NDOF] = {0};
    for (int c = 0; c < 3; c++)
      dx[c] = 1e-5 * (2 * fixture_rand(&rng) - 1);
    aswk_step(&p, dx);
  }
  for (int a = 0; a < 3; a++) {
    for (int b = 0; b < 3; b++) {
      double g = 0;
      for (int r = 0; r < 3; r++)
        g += p.Rh[3 * r + a] * p.Rh[3 * r + b];
      drift = fmax(drift, fabs(g - (a == b)));
    }
  }
  cr_log_info(
      "expRot vs Rodrigues (long double), |w| 1e-12 .. 0.3: %.2e; R^T R - I after 1e6 "
      "steps: %.2e",
      worst, drift);
  cr_assert(worst < 4e-16, "expRot off by %.3e", worst);
  cr_assert(drift < 1e-14, "rotation drifted by %.3e", drift);
}

//------------------------------------------------------------------------------------------------
// 3. Reference posture and sign conventions

// The bodies of a pose, its angles, the grip point P and the wrist point D.
typedef struct {
  double alpha[ASW_NANGLE];
  aswBodies b;
  double P[3], D[3];
} Probe;

static void probe(const aswModel* m, const aswPose* p, Probe* r) {
  asw_bodiesFromPose(m, p, &r->b);
  asw_angles(m, &r->b, r->alpha, NULL);
  bodyPoint(r->P, &r->b, ASW_HAND, m->pP_p);
  bodyPoint(r->D, &r->b, ASW_RADIUS, m->pD_r);
}

Test(kinematics, reference_pose) {
  aswModel m;
  fixture_paperKinematics(&m);
  aswPose p;
  Probe r;
  asw_referencePose(&p);
  probe(&m, &p, &r);
  double mx = 0;
  for (int i = 0; i < ASW_NANGLE; i++)
    mx = fmax(mx, fabs(r.alpha[i]));
  cr_log_info("reference posture: max |alpha| = %.3e", mx);
  cr_assert(mx < 1e-14, "reference posture: max |alpha| = %.3e", mx);
  // Table 3: every CoM on the vertical through O or through A/B, P at 0.590 m below O.
  const double want[ASW_NBODY][3] = {
      {0, 0, -0.140}, {0, 0.016, -0.358}, {0, -0.016, -0.439}, {0, -0.016, -0.571}};
  for (int k = 0; k < ASW_NBODY; k++) {
    for (int c = 0; c < 3; c++) {
      cr_assert(fabs(r.b.pos[k][c] - want[k][c]) < 1e-15, "%s CoM[%d] = %.17g, want %.17g",
                asw_bodyName(k), c, r.b.pos[k][c], want[k][c]);
    }
    // Every segment frame: x distal = -Z, y medial = +Y, z anterior = +X.
    for (int i = 0; i < 9; i++)
      cr_assert_eq(r.b.R[k][i], aswk_R0[i], "%s R[%d]", asw_bodyName(k), i);
  }
  const double wantP[3] = {0, -0.016, -0.590};
  for (int c = 0; c < 3; c++) {
    cr_assert(fabs(r.P[c] - wantP[c]) < 1e-15, "P[%d] = %.17g, want %.17g", c, r.P[c], wantP[c]);
  }
  const double HM = asw_ergonomic(&m, r.alpha, NULL);
  cr_assert(HM > 1, "the reference posture is near the alpha4/alpha7 limits: H = %g", HM);
}

// Rh = exp(angle e_axis) R0: only the shoulder moves.
static void shoulderPose(aswPose* p, int axis, double angle) {
  asw_referencePose(p);
  double w[3] = {0, 0, 0};
  w[axis] = angle;
  aswNum dx[ASW_NDOF] = {0};
  memcpy(dx, w, sizeof(w));
  aswk_step(p, dx);
}

// Every angle other than `keep` (and its dependents) stays zero.
static void assertOthersZero(const Probe* r, unsigned keepmask, const char* what) {
  for (int i = 0; i < ASW_NANGLE; i++) {
    if (keepmask & (1u << i)) continue;
    cr_assert(fabs(r->alpha[i]) < 1e-14, "%s: alpha%d = %.3e, want 0", what, i + 1, r->alpha[i]);
  }
}

Test(kinematics, angle_signs) {
  aswModel m;
  fixture_paperKinematics(&m);
  Probe ref;
  aswPose p0;
  asw_referencePose(&p0);
  probe(&m, &p0, &ref);
  const double eps = 3 * DEG;
  for (int s = -1; s <= 1; s += 2) {
    aswPose p;
    Probe r;
    // alpha1 > 0: flexion, the humerus distal end (the elbow, A) moves anterior (+X).
    shoulderPose(&p, 1, s * eps);
    probe(&m, &p, &r);
    double dx = r.b.pos[ASW_ULNA][0] - ref.b.pos[ASW_ULNA][0];
    cr_assert(fabs(dx) > 1e-3 && r.alpha[0] * dx > 0, "alpha1 = %g, elbow dx = %g", r.alpha[0], dx);
    cr_assert(fabs(fabs(r.alpha[0]) - eps) < 1e-14, "alpha1 = %.17g", r.alpha[0]);
    assertOthersZero(&r, 1u << 0, "shoulder about Y");

    // alpha2 > 0: internal rotation, the right-hand turn about the humerus long axis pointing
    // up (+Z): the humerus z axis (anterior) turns medial (+Y).
    shoulderPose(&p, 2, s * eps);
    probe(&m, &p, &r);
    double zy = r.b.R[ASW_HUMERUS][5];
    cr_assert(fabs(zy) > 1e-3 && r.alpha[1] * zy > 0, "alpha2 = %g, humerus z_y = %g", r.alpha[1],
              zy);
    cr_assert(fabs(fabs(r.alpha[1]) - eps) < 1e-14, "alpha2 = %.17g", r.alpha[1]);
    assertOthersZero(&r, 1u << 1, "shoulder about Z");

    // alpha3 > 0: adduction, the distal end moves medial (+Y).
    shoulderPose(&p, 0, s * eps);
    probe(&m, &p, &r);
    double dy = r.b.pos[ASW_HUMERUS][1] - ref.b.pos[ASW_HUMERUS][1];
    cr_assert(fabs(dy) > 1e-3 && r.alpha[2] * dy > 0, "alpha3 = %g, humerus dy = %g", r.alpha[2],
              dy);
    cr_assert(fabs(fabs(r.alpha[2]) - eps) < 1e-14, "alpha3 = %.17g", r.alpha[2]);
    assertOthersZero(&r, 1u << 2, "shoulder about X");

    // alpha4 < 0: elbow flexion, the forearm distal end (D) moves anterior (+X); the radius
    // follows the ulna (alpha5 = alpha4).
    asw_referencePose(&p);
    p.elbow = s * eps;
    probe(&m, &p, &r);
    dx = r.D[0] - ref.D[0];
    cr_assert(fabs(dx) > 1e-3 && r.alpha[3] * dx < 0, "alpha4 = %g, D dx = %g", r.alpha[3], dx);
    cr_assert(fabs(r.alpha[3] - s * eps) < 1e-14, "alpha4 = %.17g", r.alpha[3]);
    assertOthersZero(&r, (1u << 3) | (1u << 4), "elbow");

    // alpha7 < 0: pronation, the palm normal (radius and hand z axis) turns medial (+Y) with
    // the arm hanging. alpha5, alpha6 change at second order (the A-C axis is tilted).
    asw_referencePose(&p);
    p.pronation = s * eps;
    probe(&m, &p, &r);
    zy = r.b.R[ASW_RADIUS][5];
    double zyh = r.b.R[ASW_HAND][5];
    cr_assert(fabs(zy) > 1e-3 && r.alpha[6] * zy < 0, "alpha7 = %g, radius z_y = %g", r.alpha[6],
              zy);
    cr_assert(r.alpha[6] * zyh < 0, "alpha7 = %g, hand z_y = %g", r.alpha[6], zyh);
    cr_assert(fabs(r.alpha[6] - s * eps) < 0.02 * eps, "alpha7 = %g vs pronation %g", r.alpha[6],
              s * eps);
    assertOthersZero(&r, (1u << 4) | (1u << 5) | (1u << 6), "pronation");
    // About the tilted A-C axis the radius also swings about the humerus y axis (alpha5 =
    // sin(beta) pronation to first order) and tilts about z at second order (alpha6).
    double beta = atan2(m.pC_r[1] - m.pA_r[1], m.pC_r[0] - m.pA_r[0]);
    cr_assert(fabs(r.alpha[4] - sin(beta) * s * eps) < eps * eps, "alpha5 = %g", r.alpha[4]);
    cr_assert(r.alpha[5] > 0 && r.alpha[5] < eps * eps, "alpha6 = %g", r.alpha[5]);

    // alpha8 > 0: wrist extension, the hand distal end (P) moves posterior (-X).
    asw_referencePose(&p);
    p.wrist[0] = s * eps;
    probe(&m, &p, &r);
    dx = r.P[0] - ref.P[0];
    cr_assert(fabs(dx) > 1e-3 && r.alpha[7] * dx < 0, "alpha8 = %g, P dx = %g", r.alpha[7], dx);
    cr_assert(fabs(r.alpha[7] - s * eps) < 1e-14, "alpha8 = %.17g", r.alpha[7]);
    assertOthersZero(&r, 1u << 7, "wrist[0]");

    // alpha9 > 0: ulnar deviation, the hand distal end moves medial (+Y).
    asw_referencePose(&p);
    p.wrist[1] = s * eps;
    probe(&m, &p, &r);
    dy = r.P[1] - ref.P[1];
    cr_assert(fabs(dy) > 1e-4 && r.alpha[8] * dy > 0, "alpha9 = %g, P dy = %g", r.alpha[8], dy);
    cr_assert(fabs(r.alpha[8] - s * eps) < 1e-14, "alpha9 = %.17g", r.alpha[8]);
    assertOthersZero(&r, 1u << 8, "wrist[1]");
  }
}

// The sign of alpha2 by a posture whose anatomical meaning is known (docs/model.md §5): the
// upper arm hanging, the elbow flexed 90 deg and the forearm pointing forward, internal rotation
// swings the hand towards the belly (medial, +Y) and external rotation away from it. alpha2 is
// positive for internal rotation, both in the pose built from the angles (asw_poseFromAngles)
// and in the angle read from the bodies (asw_angles) of a humerus turned by hand about +Z.
Test(kinematics, internal_rotation_is_positive_alpha2) {
  aswModel m;
  fixture_paperKinematics(&m);
  const double rot = 30 * DEG;
  Probe ref;
  aswPose p;
  const aswNum q0[ASW_NDOF] = {0, 0, 0, -90 * DEG, 0, 0, 0};
  asw_poseFromAngles(&p, q0, NULL, NULL);
  probe(&m, &p, &ref);
  cr_assert(ref.P[0] > 0.2, "forearm forward: grip point x = %.3f m", ref.P[0]);
  for (int s = -1; s <= 1; s += 2) {
    // From the angles.
    const aswNum q[ASW_NDOF] = {0, s * rot, 0, -90 * DEG, 0, 0, 0};
    Probe r;
    asw_poseFromAngles(&p, q, NULL, NULL);
    probe(&m, &p, &r);
    const double dy = r.P[1] - ref.P[1];
    cr_log_info("alpha2 = %+.0f deg: the hand moves %+.1f mm medially", s * rot / DEG, dy * 1e3);
    cr_assert(s * dy > 0.1, "alpha2 = %+.0f deg: hand dy = %+.4f m (want %s)", s * rot / DEG, dy,
              s > 0 ? "medial, > 0.1 m" : "lateral, < -0.1 m");
    cr_assert(fabs(r.alpha[1] - s * rot) < 1e-14, "alpha2 read back %.17g, want %.17g", r.alpha[1],
              s * rot);
    // From the bodies: the humerus turned about global +Z (right-hand rule), the elbow flexed.
    shoulderPose(&p, 2, s * rot);
    p.elbow = -90 * DEG;
    probe(&m, &p, &r);
    cr_assert(s * (r.P[1] - ref.P[1]) > 0.1, "turn %+.0f deg about +Z: hand dy = %+.4f m",
              s * rot / DEG, r.P[1] - ref.P[1]);
    cr_assert(fabs(r.alpha[1] - s * rot) < 1e-14, "turn %+.0f deg about +Z: alpha2 = %.17g",
              s * rot / DEG, r.alpha[1]);
    assertOthersZero(&r, (1u << 1) | (1u << 3) | (1u << 4), "internal rotation");
  }
}

Test(kinematics, forearm_angles) {
  aswModel m;
  fixture_paperKinematics(&m);
  // alpha5 = alpha4 and alpha6 = 0 at zero pronation.
  double mx5 = 0, mx6 = 0;
  for (int i = 0; i <= 28; i++) {
    aswPose p;
    Probe r;
    asw_referencePose(&p);
    p.elbow = -i * 5 * DEG;
    p.wrist[0] = 0.3;
    p.wrist[1] = -0.2;
    probe(&m, &p, &r);
    mx5 = fmax(mx5, fabs(r.alpha[4] - r.alpha[3]));
    mx6 = fmax(mx6, fabs(r.alpha[5]));
    cr_assert(fabs(r.alpha[3] - p.elbow) < 1e-14, "alpha4 = %.17g, elbow %.17g", r.alpha[3],
              p.elbow);
  }
  cr_log_info("zero pronation: max |alpha5 - alpha4| = %.3e, max |alpha6| = %.3e", mx5, mx6);
  cr_assert(mx5 < 1e-14 && mx6 < 1e-14);

  // alpha6 is the tilt of the radius about the humerus z axis as it turns about A-C, which is
  // tilted by beta = atan(32 / 230) from the radius x axis (Table 3): sin alpha6 =
  // cos(beta) sin(beta) (1 - cos(pronation)), independent of the elbow; 2 beta = 15.84 deg at
  // 180 deg of pronation (Table 1: 0..15 deg).
  double ac[3];
  for (int c = 0; c < 3; c++)
    ac[c] = m.pC_r[c] - m.pA_r[c];
  const double beta = atan2(ac[1], ac[0]);
  double prev = -1, mxe = 0;
  for (int i = 0; i <= 36; i++) {
    aswPose p;
    Probe r;
    asw_referencePose(&p);
    p.pronation = -i * 5 * DEG;
    p.elbow = -(i % 7) * 20 * DEG;
    probe(&m, &p, &r);
    double want = asin(cos(beta) * sin(beta) * (1 - cos(p.pronation)));
    mxe = fmax(mxe, fabs(r.alpha[5] - want));
    cr_assert(r.alpha[5] >= prev - 1e-15, "alpha6 not increasing with pronation at %d deg", -5 * i);
    prev = r.alpha[5];
    // alpha7 runs from 0 to -180 deg with the pronation (branch cut never reached).
    cr_assert(r.alpha[6] <= 1e-15 && r.alpha[6] >= -M_PI - 1e-12, "alpha7 = %g deg",
              r.alpha[6] / DEG);
  }
  cr_log_info("alpha6 at 180 deg pronation: %.4f deg (2 beta = %.4f deg); max formula error %.3e",
              prev / DEG, 2 * beta / DEG, mxe);
  cr_assert(mxe < 1e-13, "alpha6 differs from asin(cos b sin b (1 - cos p)) by %.3e", mxe);
  cr_assert(fabs(prev / DEG - 15.84) < 0.01, "alpha6(180 deg) = %.4f deg, want ~15.84", prev / DEG);
}

//------------------------------------------------------------------------------------------------
// Self-check of the reference solver's SO(3) chart (tests/common/ref_posture.c): its gradients
// are exact only if exp, log and the left Jacobian are.

Test(kinematics, reference_solver_chart) {
  unsigned long long rng = 0x5eed0007u;
  double maxlog = 0, maxjl = 0;
  for (int trial = 0; trial < 200; trial++) {
    // Rotation vectors from tiny to nearly pi.
    double w[3], scale = trial < 20 ? 1e-7 : (trial < 40 ? 1e-3 : 3.1);
    for (int c = 0; c < 3; c++)
      w[c] = scale * (2 * fixture_rand(&rng) - 1) / sqrt(3.0);
    double R[9], back[9], w2[3], Rt[9], RtR[9];
    ref_expRot(R, w);
    ref_logRot(w2, R);
    for (int c = 0; c < 3; c++)
      maxlog = fmax(maxlog, fabs(w2[c] - w[c]));
    ref_expRot(back, w2);
    transpose(Rt, R, 3, 3);
    ref_mulMat3(RtR, Rt, R);
    for (int i = 0; i < 9; i++) {
      cr_assert(fabs(RtR[i] - (i % 4 == 0)) < 1e-15, "exp not orthonormal");
      cr_assert(fabs(back[i] - R[i]) < 1e-15, "exp(log(R)) != R");
    }
    // exp([w + h e_c]x) exp([w]x)^T = exp([h J_l e_c]x) + O(h^2).
    double J[9];
    ref_leftJacobian(J, w);
    for (int c = 0; c < 3; c++) {
      const double h = 1e-6;
      double wp[3] = {w[0], w[1], w[2]}, wm[3] = {w[0], w[1], w[2]}, Rp[9], Rm[9], D[9], v[3];
      wp[c] += h;
      wm[c] -= h;
      ref_expRot(Rp, wp);
      ref_expRot(Rm, wm);
      transpose(Rt, Rm, 3, 3);
      ref_mulMat3(D, Rp, Rt);
      ref_logRot(v, D);
      for (int r = 0; r < 3; r++)
        maxjl = fmax(maxjl, fabs(v[r] / (2 * h) - J[3 * r + c]));
    }
  }
  cr_log_info("reference chart: |log(exp(w)) - w| <= %.3e, left Jacobian vs differences %.3e",
              maxlog, maxjl);
  cr_assert(maxlog < 1e-14, "log(exp(w)) != w: %.3e", maxlog);
  cr_assert(maxjl < 1e-8, "left Jacobian off by %.3e", maxjl);
}

// The default cockpit with the knob off the rim line, for a right (c[0]) and a left arm (c[1]).
static void gripCockpits(aswCockpit c[2]) {
  asw_defaultCockpit(&c[0]);
  c[0].knob_offset = 0.03;
  c[1] = c[0];
  c[1].side = ASW_LEFT;
  c[1].center[1] = -c[0].center[1];
}

// asw_gripRate (the knob target's theta-rate used by the path derivatives) against central
// differences of asw_grip, for a right and a left arm and a knob off the rim line. (The
// velocities cannot show an error in the tangent's rate: with the knob axis fixed, rotating
// tangent and t2 about it leaves the grip manifold unchanged.)
Test(kinematics, grip_rate_matches_differences) {
  aswCockpit c[2];
  gripCockpits(c);
  double worst = 0;
  for (int k = 0; k < 2; k++) {
    for (double th = -3; th <= 3; th += 0.37) {
      const double h = 1e-5;
      aswGrip g, gp, gm;
      asw_gripRate(&c[k], th, &g);
      asw_grip(&c[k], th + h, &gp);
      asw_grip(&c[k], th - h, &gm);
      for (int i = 0; i < 3; i++) {
        worst = fmax(worst, fabs(g.point[i] - (gp.point[i] - gm.point[i]) / (2 * h)));
        worst = fmax(worst, fabs(g.tangent[i] - (gp.tangent[i] - gm.tangent[i]) / (2 * h)));
        worst = fmax(worst, fabs(g.t2[i] - (gp.t2[i] - gm.t2[i]) / (2 * h)));
        cr_assert(g.axis[i] == 0 && g.center[i] == 0 && g.hand_axis[i] == 0);
      }
    }
  }
  cr_log_info("asw_gripRate vs central differences of asw_grip: %.2e", worst);
  cr_assert(worst < 1e-9, "grip rate off by %.3e", worst);
}

// asw_gripTurn (the target at theta + s from the one at theta and its rate) against asw_grip at
// theta + s, for the steps of the path derivatives and for large turns.
Test(kinematics, grip_turn_matches_grip) {
  aswCockpit c[2];
  gripCockpits(c);
  const double steps[] = {1e-6, -1e-6, 1e-4, -1e-4, 0.3, -2.5};
  double worst = 0;
  for (int k = 0; k < 2; k++) {
    for (double th = -3; th <= 3; th += 0.37) {
      aswGrip g, dg, t, want;
      asw_grip(&c[k], th, &g);
      asw_gripRate(&c[k], th, &dg);
      for (unsigned q = 0; q < sizeof(steps) / sizeof(steps[0]); q++) {
        asw_gripTurn(&c[k], &g, &dg, steps[q], &t);
        asw_grip(&c[k], th + steps[q], &want);
        cr_assert(memcmp(t.axis, want.axis, sizeof(t.axis)) == 0 &&
                  memcmp(t.hand_axis, want.hand_axis, sizeof(t.hand_axis)) == 0 &&
                  memcmp(t.center, want.center, sizeof(t.center)) == 0);
        for (int i = 0; i < 3; i++) {
          worst = fmax(worst, fabs(t.point[i] - want.point[i]));
          worst = fmax(worst, fabs(t.tangent[i] - want.tangent[i]));
          worst = fmax(worst, fabs(t.t2[i] - want.t2[i]));
        }
      }
    }
  }
  cr_log_info("asw_gripTurn vs asw_grip at theta + s: %.2e", worst);
  cr_assert(worst < 1e-15, "turned target off by %.3e", worst);
}

// The engine's rotation logarithm (spatial.h) against the rotation vectors it came from, from
// 1e-9 to 3 rad, densely around the 1.8 deg where it switches from its series to
// atan2: the angle within 2e-16 rad plus 4 ulp of it.
Test(kinematics, logrot_small_and_large) {
  unsigned long long rng = 0x5eed0009u;
  double worst = 0, atth = 0;
  int n = 0;
  for (int trial = 0; trial < 20000; trial++) {
    double th = trial < 10000 ? pow(10, -9 + 9.5 * fixture_rand(&rng))
                              : 0.0316 * (0.9 + 0.2 * fixture_rand(&rng));
    if (th > 3.0) th = 3.0;  // nearer pi the logarithm itself is ill conditioned
    double u[3], un = 0;
    for (int c = 0; c < 3; c++)
      u[c] = 2 * fixture_rand(&rng) - 1, un += u[c] * u[c];
    double w[3], R[9], w2[3];
    for (int c = 0; c < 3; c++)
      w[c] = u[c] / sqrt(un) * th;
    ref_expRot(R, w);
    aswv_logRot(w2, R);
    double e = 0;
    for (int c = 0; c < 3; c++)
      e = fmax(e, fabs(w2[c] - w[c]));
    e /= 2e-16 + 4 * DBL_EPSILON * th;
    if (e > worst) worst = e, atth = th;
    n++;
  }
  cr_log_info("aswv_logRot: %d rotations, largest error %.2f of the bound (angle %.3g rad)", n,
              worst, atth);
  cr_assert(worst <= 1, "log off by %.2f of the bound at %.3g rad", worst, atth);
}
