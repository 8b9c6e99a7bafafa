// qp.c: the exact bounded QP of the activations and its polynomial variant (docs/solvers.md,
// S1-S6 and S9; interface in qp.h), the solvers' default options and status names. The paper's
// scheme is in paper.c, the simplex in lp.c, the demand and capacity LPs in demand.c.
//
// The mathematics, with the labels (S1)... cited below, is in docs/solvers.md. Every scratch
// array has a fixed maximum size and lives on the stack; nothing here allocates, prints or
// keeps state between calls.
#include "qp.h"

#include <math.h>
#include <string.h>

#include "qp_util.h"


// Line search of the polynomial criterion: iterations, and the accuracy |phi'(t)| <=
// POW_LS_ACCURACY phi'(0) at which it stops (docs/solvers.md, S9).
#define POW_LS_MAXITER  60
#define POW_LS_ACCURACY 1e-3

// Relative size under which an accumulated line-search slope counts as zero (rounding).
#define QP_SLOPE_ZERO 1e-14
// Newton iterations after which the free-set polish (docs/solvers.md, S6) is tried at each
// iteration; the pipeline's problems take 1-6.
#define QP_POLISH_AFTER 8
// Distance past a bound, relative to c, at which a polished activation is clipped to it
// (rounding) rather than rejected.
#define QP_POLISH_BOUND 1e-12
// Tolerance of the polish's sign test on the bound columns, relative to c: w_i . y >= c - tol
// at the ceiling, <= tol at zero (at a degenerate vertex a bound column's w_i . y is c or 0 up
// to rounding).
#define QP_POLISH_SIGN 1e-9

void aswq_qpDefaultOption(aswQpOption* opt) {
  opt->tol = 1e-12;
  opt->reg = 1e-12;
  opt->infeas_tol = 1e-9;
  opt->armijo = 1e-4;
  opt->maxiter = 100;
  opt->known_feasible = 0;
  opt->input_finite = 0;
  opt->paper_eps = 0.01;
  opt->paper_box_tol = 0;
  opt->paper_maxiter = 10000;
  opt->demand_slack = 1e-6;
  opt->demand_qp_above = -HUGE_VAL;
  opt->unbal_tol = 1e-9;
  aswq_lpDefaultOption(&opt->lp);
}

//------------------------------------------------------------------------------------------------
// The Newton step shared by the QP and the power criterion: with the dual iterate y, its primal
// point z = W^T y and residual r = W a - b, test y for an infeasibility certificate (S5), then
// the direction d of H = sum wt_i w_i w_i^T (S4), s = W^T d and rho = g . d (g = -r), and test
// d. Returns 1 when a certificate (in ray) proves the problem infeasible.
static inline int newtonStep(aswNum* d, aswNum* s, aswNum* g, aswNum* H, aswNum* ray, aswNum* rho,
                             const aswNum* y, const aswNum* z, const aswNum* r, const aswNum* wt,
                             const aswNum* W, const aswNum* b, aswNum c, int n, int k,
                             const aswQpOption* opt) {
  if (!opt->known_feasible && certifies(ray, y, z, W, b, c, n, k, opt->infeas_tol)) return 1;
  for (int j = 0; j < k; j++)
    g[j] = -r[j];
  weightedGram(H, W, wt, n, k);
  newtonDirection(d, H, g, opt->reg, k);
  *rho = dot(g, d, k);
  mulWT(s, W, d, n, k);
  // A direction along which the dual grows without bound proves infeasibility too.
  return !opt->known_feasible && certifies(ray, d, s, W, b, c, n, k, opt->infeas_tol);
}

// The end of a dual Newton solve: the primal point and the multipliers out, the info filled.
static inline void finishSolve(aswNum* a, aswNum* nu, aswQpInfo* info, aswSolveStatus status,
                               int it, aswNum res, aswNum scale, const aswNum* aa, const aswNum* y,
                               const aswNum* ray, aswNum c, int n, int k) {
  memcpy(a, aa, sizeof(aswNum) * (size_t)n);
  memcpy(nu, y, sizeof(aswNum) * (size_t)k);
  fillInfo(info, status, it, res, scale, aa, c, n, ray, k);
}

//------------------------------------------------------------------------------------------------
// Exact bounded QP by the dual semismooth Newton method (S1-S6).

// Conjugate of a^2/2 restricted to [0, c] (S2).
static aswNum psiQuad(aswNum z, aswNum c) {
  // With zc = clip(z, 0, c): 0 for z <= 0, z^2 / 2 inside, c z - c^2 / 2 above (no branch).
  const aswNum zc = clip(z, 0, c);
  return zc * (z - 0.5 * zc);
}

// Dual function q(y) = b.y - sum psi(z_i) for z = W^T y (S2).
static aswNum dualQuad(const aswNum* z, const aswNum* y, const aswNum* b, aswNum c, int n, int k) {
  aswNum q = dot(b, y, k);
  for (int i = 0; i < n; i++)
    q -= psiQuad(z[i], c);
  return q;
}

// Exact line search along d (S6): maximize phi(t) = q(y + t d) over t >= 0, where
// phi'(t) = b.d - sum_i s_i clip(z_i + t s_i, 0, c) is piecewise linear and nonincreasing,
// phi'(0) = rho0 > 0. The breakpoints are sorted and scanned. When phi' stays positive past
// the last breakpoint (a ray that S5 did not certify, so a gap within rounding), the last
// breakpoint is returned.
static aswNum lineSearchQuad(const aswNum* z, const aswNum* s, aswNum rho0, aswNum c, int n) {
  aswNum et[2 * QP_MAXN], ed[2 * QP_MAXN], slope = 0, s2 = 0;
  int ne = 0;
  for (int i = 0; i < n; i++) {
    aswNum si = s[i], zi = z[i], w = si * si;
    s2 += w;
    if (si > 0) {
      if (zi >= 0 && zi < c) slope -= w;
      if (zi < 0) et[ne] = -zi / si, ed[ne++] = -w;      // enters the free set at 0
      if (zi < c) et[ne] = (c - zi) / si, ed[ne++] = w;  // leaves it at c
    } else if (si < 0) {
      if (zi > 0 && zi <= c) slope -= w;
      if (zi > c) et[ne] = (c - zi) / si, ed[ne++] = -w;  // enters at c
      if (zi > 0) et[ne] = -zi / si, ed[ne++] = w;        // leaves at 0
    }
  }
  // Insertion sort of the events by t (at most 2n = 64 of them).
  for (int e = 1; e < ne; e++) {
    aswNum t = et[e], dd = ed[e];
    int f = e - 1;
    while (f >= 0 && et[f] > t) {
      et[f + 1] = et[f], ed[f + 1] = ed[f];
      f--;
    }
    et[f + 1] = t, ed[f + 1] = dd;
  }
  aswNum val = rho0, tprev = 0, zero = QP_SLOPE_ZERO * s2;
  for (int e = 0; e < ne; e++) {
    if (slope < -zero) {
      aswNum troot = tprev + val / (-slope);
      if (troot <= et[e]) return troot;
    }
    val += slope * (et[e] - tprev);
    tprev = et[e];
    slope += ed[e];
    if (val <= 0) return tprev;
  }
  if (slope < -zero) return tprev + val / (-slope);
  return tprev;
}

// Primal polish on the free set (docs/solvers.md, S6). Once the Newton iteration has run long
// on a degenerate problem (b on a face of the zonotope, the dual solutions far out), z = W^T y
// carries about |y| eps |W| of rounding and the residual of a = clip(z) can stall above the
// tolerance. The activations of the current free set F = {0 < z_i < c} are then computed
// directly, the others held at their bounds, with the multipliers that go with them: for
// r = W a - b, a_F -= W_F^T l and y -= l with (W_F W_F^T) l = r when F has at least k
// columns; else a_F -= e with (W_F^T W_F) e = W_F^T r (a_F is then fixed by W a = b) and
// y += W_F m with (W_F^T W_F) m = a_F - W_F^T y. Two passes, the second refining the first.
// (ap, yp) is accepted when it satisfies the optimality conditions: a_F within [0, c] (up to
// QP_POLISH_BOUND c of rounding, then clipped), the residual within tolr, W_F^T yp = a_F by
// construction, and every bound column on its side (w_i . yp >= c at the ceiling, <= 0 at
// zero, to QP_POLISH_SIGN c). Returns 1 then, with *res its residual |W ap - b|_inf. Also
// tried when no step moves the iterate.
static int qpPolish(aswNum* ap, aswNum* yp, aswNum* res, const aswNum* a, const aswNum* y,
                    const aswNum* act, const aswNum* W, const aswNum* b, aswNum c, int n, int k,
                    aswNum tolr) {
  int F[QP_MAXN], nf = 0;
  for (int i = 0; i < n; i++) {
    if (act[i] != 0) F[nf++] = i;
  }
  if (nf == 0) return 0;
  memcpy(ap, a, sizeof(aswNum) * (size_t)n);
  memcpy(yp, y, sizeof(aswNum) * (size_t)k);
  aswNum r[QP_MAXK], G[QP_MAXK * QP_MAXK], L[QP_MAXK * QP_MAXK], v[QP_MAXN];
  const int wide = nf >= k, m = wide ? k : nf;  // order of the Gram matrix, at most k
  for (int p = 0; p < m; p++) {
    for (int q = 0; q <= p; q++) {
      aswNum sum = 0;
      if (wide) {
        for (int f = 0; f < nf; f++)
          sum += W[p * n + F[f]] * W[q * n + F[f]];
      } else {
        for (int j = 0; j < k; j++)
          sum += W[j * n + F[p]] * W[j * n + F[q]];
      }
      G[p * m + q] = G[q * m + p] = sum;
    }
  }
  if (cholShift(L, G, 0, m) != 0) return 0;
  for (int pass = 0; pass < 2; pass++) {
    residualWab(r, W, ap, b, n, k);
    if (wide) {
      memcpy(v, r, sizeof(aswNum) * (size_t)k);
      cholSolveInPlace(L, v, k);
      for (int j = 0; j < k; j++)
        yp[j] -= v[j];
      for (int f = 0; f < nf; f++) {
        aswNum sum = 0;
        for (int j = 0; j < k; j++)
          sum += W[j * n + F[f]] * v[j];
        ap[F[f]] -= sum;
      }
    } else {
      for (int f = 0; f < nf; f++) {
        aswNum sum = 0;
        for (int j = 0; j < k; j++)
          sum += W[j * n + F[f]] * r[j];
        v[f] = sum;
      }
      cholSolveInPlace(L, v, nf);
      for (int f = 0; f < nf; f++)
        ap[F[f]] -= v[f];
    }
  }
  if (!wide) {  // the multipliers of the new a_F
    for (int f = 0; f < nf; f++) {
      aswNum sum = 0;
      for (int j = 0; j < k; j++)
        sum += W[j * n + F[f]] * yp[j];
      v[f] = ap[F[f]] - sum;
    }
    cholSolveInPlace(L, v, nf);
    for (int j = 0; j < k; j++) {
      for (int f = 0; f < nf; f++)
        yp[j] += W[j * n + F[f]] * v[f];
    }
  }
  const aswNum eb = QP_POLISH_BOUND * c, es = QP_POLISH_SIGN * c;
  for (int f = 0; f < nf; f++) {
    if (!(ap[F[f]] >= -eb && ap[F[f]] <= c + eb)) return 0;
    ap[F[f]] = clip(ap[F[f]], 0, c);  // rounding past a bound
  }
  residualWab(r, W, ap, b, n, k);
  *res = normInf(r, k);
  if (!(*res <= tolr)) return 0;
  for (int i = 0; i < n; i++) {
    if (act[i] != 0) continue;
    aswNum zi = 0;
    for (int j = 0; j < k; j++)
      zi += W[j * n + i] * yp[j];
    if (a[i] > 0 ? !(zi >= c - es) : !(zi <= es)) return 0;
  }
  return 1;
}

// qpPolish applied to (a, y) when it is accepted, with *res the new residual. Returns 1 then.
static int polishInPlace(aswNum* a, aswNum* y, aswNum* res, const aswNum* act, const aswNum* W,
                         const aswNum* b, aswNum c, int n, int k, aswNum tolr) {
  aswNum ap[QP_MAXN], yp[QP_MAXK], rp;
  if (!qpPolish(ap, yp, &rp, a, y, act, W, b, c, n, k, tolr)) return 0;
  memcpy(a, ap, sizeof(aswNum) * (size_t)n);
  memcpy(y, yp, sizeof(aswNum) * (size_t)k);
  *res = rp;
  return 1;
}

// The iteration (docs/solvers.md, S1-S6). Each pass: primal point a = clip(W^T y) and its
// residual; stop if it is within tol; test y as an infeasibility certificate; Newton direction
// on the free set; test the direction as a certificate; unit step or exact line search, capped.
// Every exit leaves a = clip(W^T y) for the returned y, so bounds and complementarity hold
// exactly whatever the status.
aswStatus aswq_qpSolve(aswNum* a, aswNum* nu, aswQpInfo* info, const aswNum* W, const aswNum* b,
                       aswNum c, int n, int k, const aswQpOption* opt) {
  aswStatus st = checkProblem(W, b, c, n, k, opt);
  if (st != ASW_OK) return st;
  if (!a || !nu) return ASW_ERR_INVALID;
  aswQpOption defopt;
  if (!opt) {
    aswq_qpDefaultOption(&defopt);
    opt = &defopt;
  }

  aswNum y[QP_MAXK], z[QP_MAXN], aa[QP_MAXN], act[QP_MAXN], r[QP_MAXK], g[QP_MAXK], d[QP_MAXK];
  aswNum s[QP_MAXN], H[QP_MAXK * QP_MAXK], ray[QP_MAXK], yt[QP_MAXK];
  for (int j = 0; j < k; j++)
    y[j] = isfinite(nu[j]) ? nu[j] : 0.0;
  const aswNum wabs = rowAbsMax(W, n, k), scale = maxd(normInf(b, k), c * wabs);
  const aswNum tolr = opt->tol * scale, nu0 = wabs > 0 ? c * n / wabs : 1.0;
  aswSolveStatus status = ASW_SOLVE_MAXITER;
  int it = 0, has_ray = 0, polished = 0;
  aswNum res = 0;

  for (;;) {
    // (S3) primal point of the current dual iterate and its residual.
    mulWT(z, W, y, n, k);
    for (int i = 0; i < n; i++) {
      aa[i] = clip(z[i], 0, c);
      act[i] = (aswNum)((z[i] > 0) & (z[i] < c));  // derivative of clip: the free set
    }
    residualWab(r, W, aa, b, n, k);
    res = normInf(r, k);
    if (res <= tolr) {
      status = ASW_SOLVE_OPTIMAL;
      break;
    }
    // (S6, polish) an iteration this long is on a degenerate problem: try the free set directly.
    if (it >= QP_POLISH_AFTER && polishInPlace(aa, y, &res, act, W, b, c, n, k, tolr)) {
      status = ASW_SOLVE_OPTIMAL, polished = 1;
      break;
    }
    if (it >= opt->maxiter) break;
    // (S4, S5) Newton direction on the free set 0 < z_i < c: H = W_A W_A^T, g = b - W a.
    aswNum rho;
    if (newtonStep(d, s, g, H, ray, &rho, y, z, r, act, W, b, c, n, k, opt)) {
      status = ASW_SOLVE_INFEASIBLE, has_ray = 1;
      break;
    }
    // (S6) unit step if it gives sufficient ascent, else the exact line search; then the cap.
    aswNum t = 1, zt[QP_MAXN];
    const aswNum tcap = stepCap(y, d, nu0, k);
    for (int i = 0; i < n; i++)
      zt[i] = z[i] + s[i];
    for (int j = 0; j < k; j++)
      yt[j] = y[j] + d[j];
    if (tcap < 1 ||
        !(dualQuad(zt, yt, b, c, n, k) >= dualQuad(z, y, b, c, n, k) + opt->armijo * rho)) {
      t = mind(lineSearchQuad(z, s, rho, c, n), tcap);
    }
    it++;
    int moved = 0;
    for (int j = 0; j < k; j++) {
      aswNum yn = y[j] + t * d[j];
      moved |= (yn != y[j]);
      yt[j] = yn;
    }
    if (!moved || !aswq_allFinite(yt, k)) {
      // No step changes the iterate: the residual is at the rounding floor of W^T y. The free
      // set's own solution may still be within the tolerance (S6, polish).
      if (polishInPlace(aa, y, &res, act, W, b, c, n, k, tolr)) {
        status = ASW_SOLVE_OPTIMAL, polished = 1;
        break;
      }
      status = ASW_SOLVE_STALLED;
      break;
    }
    memcpy(y, yt, sizeof(aswNum) * (size_t)k);
  }

  finishSolve(a, nu, info, status, it, res, scale, aa, y, has_ray ? ray : NULL, c, n, k);
  if (info) info->polished = polished;
  return ASW_OK;
}

//------------------------------------------------------------------------------------------------
// Polynomial criterion sum a_i^p (S9).

typedef struct powCrit_ {
  aswNum p, c, zc, cp, e;  // exponent, ceiling, z at which a reaches c, c^p, 1 / (p - 1)
} powCrit;

// a(z), a'(z) and psi(z) of (S9) for one muscle.
static void powEval(const powCrit* pc, aswNum z, aswNum* a, aswNum* da, aswNum* psi) {
  if (z <= 0) {
    *a = 0, *da = 0, *psi = 0;
    return;
  }
  if (z >= pc->zc) {
    *a = pc->c, *da = 0, *psi = pc->c * z - pc->cp;
    return;
  }
  aswNum v;
  if (pc->p == 2) {
    v = 0.5 * z;
  } else if (pc->p == 3) {
    v = sqrt(z / 3);
  } else {
    v = pow(z / pc->p, pc->e);
  }
  v = mind(v, pc->c);  // rounding near z_c
  *a = v;
  *da = pc->e * v / z;
  *psi = z * v * (1 - 1 / pc->p);
}

// phi'(t) and phi''(t) along d for the polynomial dual (S9): b.d - sum s_i a(z_i + t s_i).
static void powSlope(const powCrit* pc, const aswNum* z, const aswNum* s, aswNum bd, aswNum t,
                     int n, aswNum* d1, aswNum* d2) {
  aswNum f = bd, h = 0;
  for (int i = 0; i < n; i++) {
    aswNum ai, dai, psi;
    powEval(pc, z[i] + t * s[i], &ai, &dai, &psi);
    f -= s[i] * ai;
    h -= s[i] * s[i] * dai;
  }
  *d1 = f, *d2 = h;
}

// Line search for the polynomial dual (S9): the unit step was rejected; find a root of the
// nonincreasing phi' in [0, t_sat] (t_sat: last breakpoint, beyond which phi' is constant) by
// Newton's method safeguarded with bisection, to |phi'| <= 1e-3 phi'(0).
static aswNum lineSearchPow(const powCrit* pc, const aswNum* z, const aswNum* s, aswNum bd,
                            aswNum rho0, int n) {
  aswNum hi = 0;
  for (int i = 0; i < n; i++) {
    if (s[i] == 0) continue;
    aswNum t0 = -z[i] / s[i], t1 = (pc->zc - z[i]) / s[i];
    hi = maxd(hi, maxd(t0, t1));
  }
  if (!(hi > 0)) return 1;
  aswNum f, h, lo = 0, t = mind(1.0, hi);
  powSlope(pc, z, s, bd, hi, n, &f, &h);
  if (f > 0) return hi;
  for (int iter = 0; iter < POW_LS_MAXITER; iter++) {
    powSlope(pc, z, s, bd, t, n, &f, &h);
    if (fabs(f) <= POW_LS_ACCURACY * rho0) break;
    if (f > 0) {
      lo = t;
    } else {
      hi = t;
    }
    aswNum tn = (h < 0) ? t - f / h : 0.5 * (lo + hi);
    if (!(tn > lo && tn < hi)) tn = 0.5 * (lo + hi);
    t = tn;
  }
  return t;
}

// The same iteration as aswq_qpSolve with the map a(z) of (S9) in place of clip, the exact
// derivative a'(z) as Newton weights, and a root-finding line search instead of the breakpoint
// scan (phi' is no longer piecewise linear).
aswStatus aswq_qpSolvePow(aswNum* a, aswNum* nu, aswQpInfo* info, const aswNum* W, const aswNum* b,
                          aswNum c, aswNum p, int n, int k, const aswQpOption* opt) {
  aswStatus st = checkProblem(W, b, c, n, k, opt);
  if (st != ASW_OK) return st;
  if (!a || !nu) return ASW_ERR_INVALID;
  if (!(p > 1) || !isfinite(p)) return ASW_ERR_RANGE;
  aswQpOption defopt;
  if (!opt) {
    aswq_qpDefaultOption(&defopt);
    opt = &defopt;
  }
  powCrit pc = {p, c, p * pow(c, p - 1), pow(c, p), 1 / (p - 1)};

  aswNum y[QP_MAXK], z[QP_MAXN], aa[QP_MAXN], da[QP_MAXN], r[QP_MAXK], g[QP_MAXK], d[QP_MAXK];
  aswNum s[QP_MAXN], H[QP_MAXK * QP_MAXK], ray[QP_MAXK];
  for (int j = 0; j < k; j++)
    y[j] = isfinite(nu[j]) ? nu[j] : 0.0;
  const aswNum wabs = rowAbsMax(W, n, k), scale = maxd(normInf(b, k), c * wabs);
  const aswNum tolr = opt->tol * scale, nu0 = wabs > 0 ? c * n / wabs : 1.0;
  aswSolveStatus status = ASW_SOLVE_MAXITER;
  int it = 0, has_ray = 0;
  aswNum res = 0;

  for (;;) {
    // Primal point, its derivative and the dual value q(y) = b.y - sum psi_p(z_i).
    mulWT(z, W, y, n, k);
    aswNum q0 = dot(b, y, k);
    for (int i = 0; i < n; i++) {
      aswNum psi;
      powEval(&pc, z[i], &aa[i], &da[i], &psi);
      q0 -= psi;
    }
    residualWab(r, W, aa, b, n, k);
    res = normInf(r, k);
    if (res <= tolr) {
      status = ASW_SOLVE_OPTIMAL;
      break;
    }
    if (it >= opt->maxiter) break;
    // Newton direction with H = sum a'(z_i) w_i w_i^T (the exact derivative).
    aswNum rho;
    if (newtonStep(d, s, g, H, ray, &rho, y, z, r, da, W, b, c, n, k, opt)) {
      status = ASW_SOLVE_INFEASIBLE, has_ray = 1;
      break;
    }
    // Unit step with the Armijo test, else the safeguarded line search.
    aswNum t = 1, q1 = dot(b, y, k) + dot(b, d, k);
    for (int i = 0; i < n; i++) {
      aswNum ai, dai, psi;
      powEval(&pc, z[i] + s[i], &ai, &dai, &psi);
      q1 -= psi;
    }
    const aswNum tcap = stepCap(y, d, nu0, k);
    if (tcap < 1 || !(q1 >= q0 + opt->armijo * rho)) {
      t = mind(lineSearchPow(&pc, z, s, dot(b, d, k), rho, n), tcap);
    }
    it++;
    aswNum yt[QP_MAXK];
    int moved = 0;
    for (int j = 0; j < k; j++) {
      yt[j] = y[j] + t * d[j];
      moved |= (yt[j] != y[j]);
    }
    if (!moved || !aswq_allFinite(yt, k)) {
      status = ASW_SOLVE_STALLED;
      break;
    }
    memcpy(y, yt, sizeof(aswNum) * (size_t)k);
  }

  finishSolve(a, nu, info, status, it, res, scale, aa, y, has_ray ? ray : NULL, c, n, k);
  return ASW_OK;
}
