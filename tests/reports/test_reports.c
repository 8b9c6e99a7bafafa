// test_reports.c: rankings and reports (reports/) on a small hand-made results file.
//
// The file is built here with the HDF5 C API following docs/hdf5.md (real datasets, as in a
// packed file): two subjects, twelve cases chosen so that every ranking rule is exercised:
// ties at the display precision broken by capacity margin, by H and by case index, each
// reason for listing a case apart, a case not run, and (in a second file) interference.
#include <criterion/criterion.h>
#include <hdf5.h>
#include <hdf5_hl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rank.h"
#include "report.h"
#include "results.h"

enum { N = 12, M = 2, F = 5, S = 2, NP = 3 };

typedef struct {
  int subj, status;
  double demand, margin, H, rf_max;
  int fs_over, fs_reach, fs_limit, fs_noconv;
} CaseDef;

// clang-format off
static const CaseDef kCases[N] = {
  /* 0 */ {0, 1, 0.3000, 2.00, 1.0, 300, 0, 0, 0, 0},
  /* 1 */ {0, 1, 0.2004, 1.00, 1.0, 150, 0, 0, 0, 0},  // 20.0 %: tie, lower margin
  /* 2 */ {0, 1, 0.1996, 3.00, 1.0, 120, 0, 0, 0, 0},  // 20.0 %: tie, margin decides
  /* 3 */ {0, 2, 0.2000, 3.00, 0.5, 100, 0, 0, 2, 0},  // tie on demand and margin: H decides
  /* 4 */ {0, 1, 0.2000, 3.00, 0.5, 100, 0, 0, 0, 0},  // equal to case 3: case index decides
  /* 5 */ {0, 4, 0.1000, 2.00, 0.2, 90, 0, 3, 0, 0},   // knob out of reach
  /* 6 */ {0, 3, 1.2000, -0.50, 1.0, 400, 2, 0, 0, 0}, // over capacity
  /* 7 */ {0, 1, 0.9000, -0.01, 1.0, 200, 0, 0, 0, 0}, // negative margin: over capacity
  /* 8 */ {0, 5, NAN, NAN, NAN, NAN, 0, 0, 0, 5},      // not solved
  /* 9 */ {1, 1, 0.5000, 1.00, 2.0, 500, 0, 0, 0, 0},
  /* 10 */ {1, 1, 0.4000, 0.50, 2.0, 500, 0, 0, 0, 0},
  /* 11 */ {-1, 0, NAN, NAN, NAN, NAN, 0, 0, 0, 0},    // not run
};

// clang-format on

// The string type of docs/hdf5.md: variable-length UTF-8.
static hid_t strType(void) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

// Strings named `name` in loc: the n strings v as a dataset, or with n = 0 the one string v[0]
// as a scalar dataset, or (attr) as a scalar attribute.
static void putStrings(hid_t loc, const char* name, const char* const* v, hsize_t n, int attr) {
  hid_t t = strType();
  hid_t sp = n ? H5Screate_simple(1, &n, NULL) : H5Screate(H5S_SCALAR);
  if (attr) {
    hid_t a = H5Acreate2(loc, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, t, v);
    H5Aclose(a);
  } else {
    hid_t d = H5Dcreate2(loc, name, t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, v);
    H5Dclose(d);
  }
  H5Sclose(sp);
  H5Tclose(t);
}

// A dataset of doubles: its path (also its long name), dimensions, values and units.
typedef struct {
  const char* path;
  int rank;
  const hsize_t* dims;
  const double* v;
  const char* units;
} Doubles;

static void doubles(hid_t f, const Doubles* d, size_t n) {
  for (size_t i = 0; i < n; i++) {
    H5LTmake_dataset_double(f, d[i].path, d[i].rank, d[i].dims, d[i].v);
    H5LTset_attribute_string(f, d[i].path, "units", d[i].units);
    H5LTset_attribute_string(f, d[i].path, "long_name", d[i].path);
  }
}

// The hand-made results file; with_clearance adds /metrics/clearance_min_mm (case 1 < 0).
static void makeResults(const char* path, int with_clearance) {
  hid_t f = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  cr_assert(f >= 0);
  static const char* const attrs[4][2] = {{"format_name", "armsweep-results"},
                                          {"study_name", "hand-made"},
                                          {"state", "interrupted"},
                                          {"study_sha256", "0123"}};
  for (int i = 0; i < 4; i++)
    putStrings(f, attrs[i][0], &attrs[i][1], 0, 1);
  const char* spec = "study: hand-made\ntask:\n  steering: {mode: torque, torque_Nm: 1}\n";
  H5Gclose(H5Gcreate2(f, "/study", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  putStrings(f, "/study/spec_yaml", &spec, 0, 0);
  static const char* const mus[M] = {"deltoid", "biceps_brachii_ulna"};
  static const char* const jn[6] = {"O", "B", "A", "C", "D", "knob"};
  static const char* const pn[NP] = {"knob_angle_deg", "knob_height_mm", "torque_Nm"};
  static const char* const pu[NP] = {"deg", "mm", "N*m"};
  static const char* const sn[S] = {"alpha", "beta"};
  static const char* const sd[S] = {"first profile", ""};
  static const char* const sm[S] = {"paper", "paper"};
  static const char* const ss[S] = {"right", "left"};
  H5Gclose(H5Gcreate2(f, "/subjects", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));

  const struct {
    const char* path;
    const char* const* v;
    hsize_t n;
  } lists[] = {{"/muscle", mus, M},        {"/joint", jn, 6},
               {"/parameter", pn, NP},     {"/parameter_units", pu, NP},
               {"/subject", sn, S},        {"/subjects/description", sd, S},
               {"/subjects/model", sm, S}, {"/subjects/side", ss, S}};

  for (size_t i = 0; i < sizeof(lists) / sizeof(lists[0]); i++)
    putStrings(f, lists[i].path, lists[i].v, lists[i].n, 0);
  uint8_t swept[NP] = {1, 1, 0};
  hsize_t np = NP;
  H5LTmake_dataset(f, "/parameter_swept", 1, &np, H5T_NATIVE_UINT8, swept);
  hsize_t ds = S, dsm[2] = {S, M}, dsa[2] = {S, 9};
  double st[S] = {1.741, 1.6}, ma[S] = {73, 60}, sf[S * M] = {1, 0.5, 1, 1};
  double f0[S * M] = {240, 45, 240, 90}, amin[S * 9], amax[S * 9];
  for (int i = 0; i < S * 9; i++)
    amin[i] = -90, amax[i] = 90;
  const Doubles subjects[] = {{"/subjects/stature_m", 1, &ds, st, "m"},
                              {"/subjects/body_mass_kg", 1, &ds, ma, "kg"},
                              {"/subjects/strength_factor", 2, dsm, sf, "1"},
                              {"/subjects/F0_N", 2, dsm, f0, "N"},
                              {"/subjects/alpha_min_deg", 2, dsa, amin, "deg"},
                              {"/subjects/alpha_max_deg", 2, dsa, amax, "deg"}};
  doubles(f, subjects, sizeof(subjects) / sizeof(subjects[0]));

  H5Gclose(H5Gcreate2(f, "/cases", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  H5Gclose(H5Gcreate2(f, "/metrics", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  H5Gclose(H5Gcreate2(f, "/envelope", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  hsize_t dn = N, dj[2] = {N, 6}, dm[2] = {N, M}, dfs[2] = {N, 6}, de[3] = {N, F, M};
  hsize_t dth[2] = {N, F};
  int32_t subj[N], nfr[N], fsc[N * 6];
  uint8_t status[N];
  double ka[N], kh[N], tq[N], dem[N], demth[N], mar[N], marth[N], H[N], Hth[N], treq[N];
  double sth[N], rf[N * 6], rfth[N * 6], rm[N * 6], act[N * M], actth[N * M], clr[N];
  float env[N * F * M], eth[N * F];
  for (int c = 0; c < N; c++) {
    const CaseDef* k = &kCases[c];
    subj[c] = k->subj;
    status[c] = (uint8_t)k->status;
    nfr[c] = k->status ? F : 0;
    int fs[6] = {F - k->fs_limit - k->fs_over - k->fs_reach - k->fs_noconv,
                 k->fs_limit,
                 k->fs_over,
                 k->fs_reach,
                 k->fs_noconv,
                 k->status ? 0 : F};
    if (!k->status) fs[0] = 0;
    memcpy(fsc + c * 6, fs, sizeof(fs));
    ka[c] = k->status ? -120 + 10 * c : NAN;
    kh[c] = k->status ? 30 + c : NAN;
    tq[c] = k->status ? 1 : NAN;
    dem[c] = k->demand;
    demth[c] = isnan(k->demand) ? (double)NAN : 40 + c;
    mar[c] = k->margin;
    marth[c] = isnan(k->margin) ? (double)NAN : 100 + c;
    H[c] = k->H;
    Hth[c] = isnan(k->H) ? (double)NAN : 10;
    treq[c] = isnan(k->H) ? (double)NAN : 1;
    sth[c] = k->status >= 2 ? 90 + c : (double)NAN;
    for (int j = 0; j < 6; j++) {
      // The largest force at the elbow (B) for case 0, at the shoulder otherwise.
      rf[c * 6 + j] = isnan(k->rf_max) ? (double)NAN : (j == (c == 0 ? 1 : 0) ? k->rf_max : 10 + j);
      rfth[c * 6 + j] = isnan(k->rf_max) ? (double)NAN : 20 + j;
      rm[c * 6 + j] = isnan(k->rf_max) ? (double)NAN : 0.5 * j;
    }
    for (int m = 0; m < M; m++) {
      act[c * M + m] = isnan(k->demand) ? (double)NAN : k->demand * (m ? 0.5 : 1.0);
      actth[c * M + m] = isnan(k->demand) ? (double)NAN : 30 + m;
      for (int i = 0; i < F; i++) {
        env[(c * F + i) * M + m] = isnan(k->demand) ? NAN : (float)(act[c * M + m] * (i + 1) / F);
      }
    }
    for (int i = 0; i < F; i++)
      eth[c * F + i] = (float)(45 * i);
    clr[c] = c == 1 ? -2.0 : 15.0 + c;
  }
  H5LTmake_dataset(f, "/cases/subject", 1, &dn, H5T_NATIVE_INT32, subj);
  H5LTmake_dataset(f, "/cases/status", 1, &dn, H5T_NATIVE_UINT8, status);
  H5LTmake_dataset(f, "/cases/n_frames", 1, &dn, H5T_NATIVE_INT32, nfr);
  H5LTmake_dataset(f, "/cases/frame_status_count", 2, dfs, H5T_NATIVE_INT32, fsc);
  const Doubles perCase[] = {{"/cases/knob_angle_deg", 1, &dn, ka, "deg"},
                             {"/cases/knob_height_mm", 1, &dn, kh, "mm"},
                             {"/cases/torque_Nm", 1, &dn, tq, "N*m"},
                             {"/cases/status_theta_deg", 1, &dn, sth, "deg"},
                             {"/metrics/H_peak", 1, &dn, H, "1"},
                             {"/metrics/H_peak_theta_deg", 1, &dn, Hth, "deg"},
                             {"/metrics/demand_peak", 1, &dn, dem, "1"},
                             {"/metrics/demand_peak_theta_deg", 1, &dn, demth, "deg"},
                             {"/metrics/torque_required_peak_Nm", 1, &dn, treq, "N*m"},
                             {"/metrics/margin_min_Nm", 1, &dn, mar, "N*m"},
                             {"/metrics/margin_min_theta_deg", 1, &dn, marth, "deg"},
                             {"/metrics/reaction_force_peak_N", 2, dj, rf, "N"},
                             {"/metrics/reaction_force_peak_theta_deg", 2, dj, rfth, "deg"},
                             {"/metrics/reaction_moment_peak_Nm", 2, dj, rm, "N*m"},
                             {"/metrics/reaction_moment_peak_theta_deg", 2, dj, rfth, "deg"},
                             {"/metrics/activation_peak", 2, dm, act, "1"},
                             {"/metrics/activation_peak_theta_deg", 2, dm, actth, "deg"}};
  doubles(f, perCase, sizeof(perCase) / sizeof(perCase[0]));
  const Doubles clearance = {"/metrics/clearance_min_mm", 1, &dn, clr, "mm"};
  doubles(f, &clearance, with_clearance ? 1 : 0);
  H5LTmake_dataset_float(f, "/envelope/activation", 3, de, env);
  H5LTmake_dataset_float(f, "/envelope/theta_deg", 2, dth, eth);
  H5Fclose(f);
}

static char gPath[256], gPathC[256], gDir[128];

static void setup(void) {
  snprintf(gDir, sizeof(gDir), "/tmp/asw_reports_XXXXXX");
  cr_assert(mkdtemp(gDir) != NULL);
  snprintf(gPath, sizeof(gPath), "%s/hand.h5", gDir);
  snprintf(gPathC, sizeof(gPathC), "%s/hand_clearance.h5", gDir);
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  makeResults(gPath, 0);
  makeResults(gPathC, 1);
}

static void teardown(void) {
  char cmd[300];
  snprintf(cmd, sizeof(cmd), "rm -rf '%s'", gDir);
  cr_expect(system(cmd) == 0);
}

static void openOk(aswrResults* r, const char* path) {
  char msg[1024];
  int rc = aswr_open(r, path, msg, sizeof(msg));
  cr_assert_eq(rc, ASWR_OK, "aswr_open: %s", msg);
}

// The cases of subject s in ranking order (ranked ones; n receives the count).
static void ranked(const aswrRanking* rk, int s, int64_t* out, int64_t* n) {
  *n = rk->nranked[s];
  for (int64_t i = 0; i < *n; i++)
    out[i] = rk->order[rk->first[s] + i];
}

static void expectOrder(const int64_t* got, int64_t n, const int64_t* want, int64_t nw,
                        const char* what) {
  cr_assert_eq(n, nw, "%s: %lld cases, expected %lld", what, (long long)n, (long long)nw);
  for (int64_t i = 0; i < n; i++) {
    cr_expect_eq(got[i], want[i], "%s: position %lld is case %lld, expected %lld", what,
                 (long long)i, (long long)got[i], (long long)want[i]);
  }
}

TestSuite(rank, .init = setup, .fini = teardown);

Test(rank, by_demand_order_ties_and_exclusions) {
  aswrResults r;
  openOk(&r, gPath);
  cr_assert_eq(r.n, N);
  cr_assert_eq(r.nsub, S);
  cr_expect_null(r.clearance);
  aswrRanking rk;
  char msg[256];
  cr_assert_eq(aswr_rank(&rk, &r, ASWR_BY_DEMAND, msg, sizeof(msg)), 0);
  int64_t got[N], n;
  ranked(&rk, 0, got, &n);
  const int64_t want0[] = {3, 4, 2, 1, 0};
  expectOrder(got, n, want0, 5, "alpha by demand");
  // Ranks 1..5; who decided each step: 4 after 3 by case index, 2 after 4 by H, 1 after 2 by
  // capacity margin, 0 after 1 by demand itself.
  for (int i = 0; i < 5; i++)
    cr_expect_eq(rk.rank[want0[i]], i + 1);
  cr_expect_eq(rk.decided[3], -1);
  cr_expect_eq(rk.decided[4], rk.nchain, "case index");
  cr_expect_eq(rk.chain[rk.decided[2]], ASWR_BY_H);
  cr_expect_eq(rk.chain[rk.decided[1]], ASWR_BY_MARGIN);
  cr_expect_eq(rk.decided[0], 0);
  // Listed apart, closest first: reach (10 %), negative margin (90 %), over capacity (120 %),
  // not solved (no value) last.
  const int64_t apart[] = {5, 7, 6, 8};
  for (int i = 0; i < 4; i++) {
    cr_expect_eq(rk.order[rk.first[0] + 5 + i], apart[i], "apart %d", i);
    cr_expect_eq(rk.rank[apart[i]], 0);
  }
  cr_expect(rk.excl[5] & ASWR_X_REACH);
  cr_expect(rk.excl[6] & ASWR_X_CAPACITY);
  cr_expect(rk.excl[7] == ASWR_X_CAPACITY, "negative margin alone: %u", rk.excl[7]);
  cr_expect(rk.excl[8] & ASWR_X_FAILED);
  cr_expect_eq(rk.excl[3], 0u, "joint limit exceeded is ranked, not excluded");
  // Subject beta, then the case not run at the very end.
  ranked(&rk, 1, got, &n);
  const int64_t want1[] = {10, 9};
  expectOrder(got, n, want1, 2, "beta by demand");
  cr_expect_eq(rk.first[S], N - 1);
  cr_expect_eq(rk.order[N - 1], 11);
  cr_expect_eq(rk.excl[11], (unsigned)ASWR_X_NOT_RUN);
  // Reasons in words and with numbers.
  char why[1024];
  aswr_reasonText(why, sizeof(why), &r, 5, rk.excl[5], rk.key, 0);
  cr_expect(strstr(why, "knob out of reach from 95 deg on (3 of 5 frames)") != NULL, "%s", why);
  aswr_reasonText(why, sizeof(why), &r, 6, rk.excl[6], rk.key, 0);
  cr_expect(strstr(why, "over capacity: peak demand 120.0 % at 46 deg") != NULL, "%s", why);
  cr_expect(strstr(why, "falls short of the required torque by 0.50 N*m at 106 deg") != NULL, "%s",
            why);
  aswr_reasonText(why, sizeof(why), &r, 8, rk.excl[8], rk.key, 0);
  cr_expect(strstr(why, "did not converge on 5 of 5 frames") != NULL, "%s", why);
  aswr_reasonText(why, sizeof(why), &r, 11, rk.excl[11], rk.key, 0);
  cr_expect(strstr(why, "not run yet") != NULL, "%s", why);
  aswr_noteText(why, sizeof(why), &r, 3);
  cr_expect_str_eq(why, "outside the joint ranges on 2 of 5 frames");
  aswr_freeRanking(&rk);
  aswr_close(&r);
}

Test(rank, other_keys) {
  aswrResults r;
  openOk(&r, gPath);
  aswrRanking rk;
  char msg[256];
  int64_t got[N], n;
  // Capacity margin: highest first; the three at 3.00 N*m tie and fall back to demand (tied),
  // then H (3 and 4 before 2), then case index.
  cr_assert_eq(aswr_rank(&rk, &r, ASWR_BY_MARGIN, msg, sizeof(msg)), 0);
  ranked(&rk, 0, got, &n);
  const int64_t wm[] = {3, 4, 2, 0, 1};
  expectOrder(got, n, wm, 5, "alpha by capacity margin");
  cr_expect_eq(rk.chain[rk.decided[2]], ASWR_BY_H);
  aswr_freeRanking(&rk);
  // Reaction: the largest force over the joints (case 0's is at the elbow, 300 N).
  cr_assert_eq(aswr_rank(&rk, &r, ASWR_BY_REACTION, msg, sizeof(msg)), 0);
  ranked(&rk, 0, got, &n);
  const int64_t wr[] = {3, 4, 2, 1, 0};
  expectOrder(got, n, wr, 5, "alpha by reaction");
  int j;
  cr_expect_float_eq(aswr_reactionMax(&r, 0, &j), 300.0, 1e-12);
  cr_expect_eq(j, 1);
  aswr_freeRanking(&rk);
  // H: lowest first; 3 and 4 (0.5) then 0, 1, 2 (1.0, tie on H) ordered by demand: 2 and 1
  // tie at 20.0 %, margin puts 2 first; 0 (30 %) last.
  cr_assert_eq(aswr_rank(&rk, &r, ASWR_BY_H, msg, sizeof(msg)), 0);
  ranked(&rk, 0, got, &n);
  const int64_t wh[] = {3, 4, 2, 1, 0};
  expectOrder(got, n, wh, 5, "alpha by H");
  aswr_freeRanking(&rk);
  // Clearance is not in this file: refused with a message.
  cr_expect_eq(aswr_keyAvailable(&r, ASWR_BY_CLEARANCE, msg, sizeof(msg)), 0);
  cr_expect(strstr(msg, "no clearance metric") != NULL, "%s", msg);
  cr_expect_eq(aswr_keyParse("capacity-margin"), ASWR_BY_MARGIN);
  cr_expect_eq(aswr_keyParse("margin"), -1);
  aswr_close(&r);
}

Test(rank, clearance_interference) {
  aswrResults r;
  openOk(&r, gPathC);
  cr_assert_not_null(r.clearance);
  cr_expect_str_eq(r.clearance_path, "/metrics/clearance_min_mm");
  char msg[256];
  cr_expect(aswr_keyAvailable(&r, ASWR_BY_CLEARANCE, msg, sizeof(msg)));
  aswrRanking rk;
  cr_assert_eq(aswr_rank(&rk, &r, ASWR_BY_CLEARANCE, msg, sizeof(msg)), 0);
  // Case 1 touches the cockpit (-2 mm): listed apart; the others by clearance, highest first.
  cr_expect_eq(rk.excl[1], (unsigned)ASWR_X_INTERFERENCE);
  int64_t got[N], n;
  ranked(&rk, 0, got, &n);
  const int64_t want[] = {4, 3, 2, 0};
  expectOrder(got, n, want, 4, "alpha by clearance");
  char why[512];
  aswr_reasonText(why, sizeof(why), &r, 1, rk.excl[1], rk.key, 0);
  cr_expect(strstr(why, "interferes with the cockpit: clearance -2.0 mm") != NULL, "%s", why);
  aswr_freeRanking(&rk);
  aswr_close(&r);
}

Test(rank, stored_ranking_file) {
  aswrResults r;
  openOk(&r, gPath);
  aswrRanking rks[2];
  char msg[256], out[300];
  cr_assert_eq(aswr_rank(&rks[0], &r, ASWR_BY_DEMAND, msg, sizeof(msg)), 0);
  cr_assert_eq(aswr_rank(&rks[1], &r, ASWR_BY_H, msg, sizeof(msg)), 0);
  snprintf(out, sizeof(out), "%s/ranking.h5", gDir);
  cr_assert_eq(aswr_writeRankingH5(out, &r, rks, 2, msg, sizeof(msg)), 0, "%s", msg);
  char tmp[320];
  snprintf(tmp, sizeof(tmp), "%s.tmp", out);
  cr_expect_neq(access(tmp, F_OK), 0, "the .tmp is renamed");
  hid_t f = H5Fopen(out, H5F_ACC_RDONLY, H5P_DEFAULT);
  cr_assert(f >= 0);
  int32_t rank[N];
  int64_t order[N];
  cr_assert(H5LTread_dataset(f, "/by_demand/rank", H5T_NATIVE_INT32, rank) >= 0);
  cr_assert(H5LTread_dataset(f, "/by_demand/order", H5T_NATIVE_INT64, order) >= 0);
  for (int c = 0; c < N; c++)
    cr_expect_eq(rank[c], rks[0].rank[c], "rank of case %d", c);
  for (int i = 0; i < N; i++)
    cr_expect_eq(order[i], rks[0].order[i]);
  cr_expect(H5Lexists(f, "/by_H", H5P_DEFAULT) > 0);
  hid_t a = H5Aopen(f, "format_name", H5P_DEFAULT), t = strType();
  char* fmt = NULL;
  cr_assert(H5Aread(a, t, &fmt) >= 0);
  cr_expect_str_eq(fmt, "armsweep-ranking");
  H5free_memory(fmt);
  H5Tclose(t);
  H5Aclose(a);
  H5Fclose(f);
  // The CSV: ranked first, the tie-breaker named, reasons quoted where needed.
  char csv[300];
  snprintf(csv, sizeof(csv), "%s/ranking.csv", gDir);
  FILE* fp = fopen(csv, "w");
  cr_assert_not_null(fp);
  cr_assert_eq(aswr_writeRankingCsv(fp, &r, &rks[0], 0), 0);
  fclose(fp);
  fp = fopen(csv, "r");
  char line[2048];
  cr_assert_not_null(fgets(line, sizeof(line), fp));
  cr_expect(strncmp(line, "subject,rank,case,by,value,", 27) == 0, "%s", line);
  cr_assert_not_null(fgets(line, sizeof(line), fp));
  cr_expect(strncmp(line, "alpha,1,3,demand,20,", 20) == 0, "%s", line);
  cr_assert_not_null(fgets(line, sizeof(line), fp));
  cr_expect(strncmp(line, "alpha,2,4,demand,", 17) == 0, "%s", line);
  cr_expect(strstr(line, ",case index,") != NULL, "%s", line);
  fclose(fp);
  aswr_freeRanking(&rks[0]);
  aswr_freeRanking(&rks[1]);
  aswr_close(&r);
}

Test(rank, bad_input) {
  aswrResults r;
  char msg[1024], path[300];
  // Missing file: I/O error.
  snprintf(path, sizeof(path), "%s/none.h5", gDir);
  cr_expect_eq(aswr_open(&r, path, msg, sizeof(msg)), ASWR_EIO);
  cr_expect(strstr(msg, "cannot read") != NULL, "%s", msg);
  // A directory without results.h5.
  cr_expect_eq(aswr_open(&r, gDir, msg, sizeof(msg)), ASWR_EIO);
  // Not HDF5 (a truncated or corrupt file): I/O error.
  snprintf(path, sizeof(path), "%s/corrupt.h5", gDir);
  FILE* fp = fopen(path, "w");
  fputs("this is not HDF5\n", fp);
  fclose(fp);
  cr_expect_eq(aswr_open(&r, path, msg, sizeof(msg)), ASWR_EIO);
  cr_expect(strstr(msg, "not an HDF5 file") != NULL, "%s", msg);
  // HDF5 but not armsweep results: bad input.
  snprintf(path, sizeof(path), "%s/other.h5", gDir);
  hid_t f = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  H5Fclose(f);
  cr_expect_eq(aswr_open(&r, path, msg, sizeof(msg)), ASWR_EINPUT);
  cr_expect(strstr(msg, "not an armsweep results file") != NULL, "%s", msg);
  // Results with a dataset missing: bad input, naming the dataset.
  f = H5Fopen(gPath, H5F_ACC_RDWR, H5P_DEFAULT);
  H5Ldelete(f, "/metrics/margin_min_Nm", H5P_DEFAULT);
  H5Fclose(f);
  cr_expect_eq(aswr_open(&r, gPath, msg, sizeof(msg)), ASWR_EINPUT);
  cr_expect(strstr(msg, "missing dataset /metrics/margin_min_Nm") != NULL, "%s", msg);
}

Test(rank, report_formats) {
  aswrResults r;
  openOk(&r, gPath);
  aswrReportOpt o;
  aswr_defaultReportOpt(&o);
  for (int fmt = ASWR_FMT_HTML; fmt <= ASWR_FMT_CSV; fmt++) {
    aswrDoc d;
    memset(&d, 0, sizeof(d));
    d.format = fmt;
    cr_assert_eq(aswr_buildReport(&d, &r, &o), 0);
    cr_assert_not_null(d.out.s);
    if (fmt == ASWR_FMT_HTML) {
      cr_expect(strstr(d.out.s, "<!DOCTYPE html>") == d.out.s);
      cr_expect(strstr(d.out.s, "<svg") != NULL);
      cr_expect(strstr(d.out.s, "The run is <b>interrupted</b>") != NULL);
      cr_expect(strstr(d.out.s, "data-src=\"/metrics/demand_peak\" data-idx=\"3\"") != NULL);
      cr_expect(strstr(d.out.s, "http") == NULL, "no external reference");
    } else if (fmt == ASWR_FMT_MD) {
      cr_expect(strstr(d.out.s, "## Subject: alpha") != NULL);
      cr_expect(strstr(d.out.s, "| alpha | ") != NULL);
    } else {
      cr_expect(strstr(d.out.s, "summary,,alpha,") != NULL);
      cr_expect(strstr(d.out.s, "best_layouts,beta,") != NULL);
    }
    aswr_bufFree(&d.out);
  }
  // One subject only, written via NAME.tmp.
  char out[300];
  snprintf(out, sizeof(out), "%s/beta.md", gDir);
  o.output = out;
  o.format = ASWR_FMT_MD;
  o.subject = 1;
  char msg[256];
  cr_assert_eq(aswr_writeReport(&r, &o, msg, sizeof(msg)), ASWR_OK, "%s", msg);
  FILE* fp = fopen(out, "r");
  cr_assert_not_null(fp);
  char buf[1 << 16];
  size_t len = fread(buf, 1, sizeof(buf) - 1, fp);
  buf[len] = '\0';
  fclose(fp);
  cr_expect(strstr(buf, "Subject: beta") != NULL);
  cr_expect(strstr(buf, "Subject: alpha") == NULL);
  aswr_close(&r);
}
