// test_study.c: study files (studies/study.c), case expansion, Latin hypercube, SHA-256, the
// malformed-study corpus (tests/studies/bad/EXPECTED) and a tiny run through asws_run.
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fixtures.h"
#include "study.h"

static void load(aswsStudy* s, const char* text) {
  aswError err;
  aswStatus st = asws_loadStudyString(s, text, strlen(text), "test.yaml", fixture_root(),
                                      fixture_modelsDir(), &err);
  cr_assert_eq(st, ASW_OK, "study did not load:\n%s", err.msg);
}

static aswStatus loadFail(const char* text, aswError* err) {
  aswsStudy s;
  aswStatus st = asws_loadStudyString(&s, text, strlen(text), "test.yaml", fixture_root(),
                                      fixture_modelsDir(), err);
  asws_freeStudy(&s);
  return st;
}

//------------------------------------------------------------------------------------------------
// SHA-256 against FIPS 180-4 examples.

Test(sha256, fips_vectors) {
  char hex[65];
  asws_sha256Hex(hex, "abc", 3);
  cr_expect_str_eq(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  asws_sha256Hex(hex, "", 0);
  cr_expect_str_eq(hex, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  const char* two = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
  asws_sha256Hex(hex, two, strlen(two));
  cr_expect_str_eq(hex, "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  // One million 'a', fed in uneven pieces.
  aswsSha256 c;
  asws_sha256Init(&c);
  char buf[997];
  memset(buf, 'a', sizeof(buf));
  size_t left = 1000000;
  while (left) {
    size_t n = left < sizeof(buf) ? left : sizeof(buf);
    asws_sha256Update(&c, buf, n);
    left -= n;
  }
  unsigned char d[32];
  asws_sha256Final(&c, d);
  for (int i = 0; i < 32; i++)
    snprintf(hex + 2 * i, 3, "%02x", d[i]);
  cr_expect_str_eq(hex, "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

//------------------------------------------------------------------------------------------------
// Expansion

Test(expand, product_count_and_order) {
  aswsStudy s;
  load(&s,
       "study: p\n"
       "cockpit:\n"
       "  tilt_deg: [15, 25]\n"
       "  knob_angle_deg: {from: -90, to: 0, step: 45}\n"
       "  knob_height_mm: {from: 30, to: 70, count: 5}\n"
       "subjects: [{name: a}, {name: b}]\n");
  cr_assert_eq(s.ncases, 2 * 2 * 3 * 5);
  double p[ASWS_NPARAM];
  int subj;
  // The subject varies slowest, then parameters in table order; the last one fastest.
  asws_caseParams(&s, 0, p, &subj);
  cr_expect_eq(subj, 0);
  cr_expect_float_eq(p[ASWS_P_TILT], 15, 1e-12);
  cr_expect_float_eq(p[ASWS_P_KNOB_ANGLE], -90, 1e-12);
  cr_expect_float_eq(p[ASWS_P_KNOB_HEIGHT], 30, 1e-12);
  asws_caseParams(&s, 1, p, &subj);
  cr_expect_float_eq(p[ASWS_P_KNOB_HEIGHT], 40, 1e-12);
  asws_caseParams(&s, 5, p, &subj);
  cr_expect_float_eq(p[ASWS_P_KNOB_ANGLE], -45, 1e-12);
  cr_expect_float_eq(p[ASWS_P_KNOB_HEIGHT], 30, 1e-12);
  asws_caseParams(&s, 15, p, &subj);
  cr_expect_float_eq(p[ASWS_P_KNOB_ANGLE], -90, 1e-12);
  cr_expect_float_eq(p[ASWS_P_TILT], 25, 1e-12);
  asws_caseParams(&s, 30, p, &subj);
  cr_expect_eq(subj, 1);
  asws_caseParams(&s, 59, p, &subj);
  cr_expect_eq(subj, 1);
  cr_expect_float_eq(p[ASWS_P_TILT], 25, 1e-12);
  cr_expect_float_eq(p[ASWS_P_KNOB_ANGLE], 0, 1e-12);
  cr_expect_float_eq(p[ASWS_P_KNOB_HEIGHT], 70, 1e-12);
  // Fixed parameters keep the default cockpit (docs/cockpit.md).
  cr_expect_float_eq(p[ASWS_P_RADIUS], 190, 1e-9);
  cr_expect_float_eq(p[ASWS_P_CENTER_X], 400, 1e-9);
  asws_freeStudy(&s);
}

Test(expand, range_includes_end_and_linspace) {
  aswsStudy s;
  load(&s,
       "study: r\n"
       "cockpit:\n"
       "  knob_angle_deg: {from: 0, to: 1, step: 0.1}\n"
       "  tilt_deg: {from: 10, to: 11, step: 0.3}\n");
  cr_expect_eq(s.factors[s.swept[ASWS_P_KNOB_ANGLE]].n, 11, "0..1 step 0.1 has 11 values");
  cr_expect_eq(s.factors[s.swept[ASWS_P_TILT]].n, 4, "10..11 step 0.3: 10, 10.3, 10.6, 10.9");
  cr_expect_eq(s.ncases, 44);
  asws_freeStudy(&s);
  load(&s, "study: l\ncockpit:\n  tilt_deg: {from: 0, to: 30, count: 4}\n");
  const aswsFactor* f = &s.factors[s.swept[ASWS_P_TILT]];
  cr_assert_eq(f->n, 4);
  cr_expect_float_eq(f->values[1], 10, 1e-12);
  cr_expect_eq(f->values[3], 30.0, "linspace ends exactly on 'to'");
  asws_freeStudy(&s);
}

Test(expand, zip) {
  aswsStudy s;
  load(&s,
       "study: z\n"
       "cockpit:\n"
       "  tilt_deg: [10, 20, 30]\n"
       "  knob_height_mm: [30, 50, 70]\n"
       "  knob_angle_deg: [-90, -60]\n"
       "sampling:\n"
       "  zip: [[tilt_deg, knob_height_mm]]\n");
  cr_assert_eq(s.ncases, 6, "zip of 3 x product of 2");
  double p[ASWS_NPARAM];
  int subj;
  for (int64_t i = 0; i < s.ncases; i++) {
    asws_caseParams(&s, i, p, &subj);
    cr_expect_float_eq(p[ASWS_P_KNOB_HEIGHT], 30 + 2 * (p[ASWS_P_TILT] - 10), 1e-12,
                       "zipped values advance together");
  }
  asws_caseParams(&s, 1, p, &subj);
  cr_expect_float_eq(p[ASWS_P_KNOB_ANGLE], -60, 1e-12);
  cr_expect_float_eq(p[ASWS_P_TILT], 10, 1e-12);
  asws_freeStudy(&s);
  // The subject can be zipped with a parameter: one cockpit per subject.
  load(&s,
       "study: zs\n"
       "cockpit:\n"
       "  knob_height_mm: [30, 70]\n"
       "subjects: [{name: short}, {name: tall, stature_m: 1.9, body_mass_kg: 85}]\n"
       "sampling: {zip: [[subject, knob_height_mm]]}\n");
  cr_assert_eq(s.ncases, 2);
  asws_caseParams(&s, 1, p, &subj);
  cr_expect_eq(subj, 1);
  cr_expect_float_eq(p[ASWS_P_KNOB_HEIGHT], 70, 1e-12);
  asws_freeStudy(&s);
}

Test(lhs, permutation_is_a_bijection) {
  const uint32_t ns[] = {1, 2, 7, 64, 1000, 4097};
  for (size_t k = 0; k < sizeof(ns) / sizeof(ns[0]); k++) {
    uint32_t n = ns[k];
    unsigned char* seen = calloc(n, 1);
    for (uint32_t i = 0; i < n; i++) {
      uint32_t j = asws_permute(i, n, 0x1234567u + k);
      cr_assert(j < n);
      cr_assert(!seen[j], "n = %u: %u hit twice", n, j);
      seen[j] = 1;
    }
    free(seen);
  }
}

static const char kLhs[] =
    "study: lhs\n"
    "seed: %d\n"
    "cockpit:\n"
    "  tilt_deg: {from: 10, to: 30}\n"
    "  knob_height_mm: {from: 20, to: 80}\n"
    "  knob_angle_deg: [-120, -90, -60, -30]\n"
    "subjects: [{name: a}, {name: b}]\n"
    "sampling: {method: lhs, samples: 40}\n";

Test(lhs, stratified_and_reproducible_by_seed) {
  char text[512];
  snprintf(text, sizeof(text), kLhs, 42);
  aswsStudy s, t, u;
  load(&s, text);
  load(&t, text);
  snprintf(text, sizeof(text), kLhs, 43);
  load(&u, text);
  cr_assert_eq(s.ncases, 80, "2 subjects x 40 samples");
  int strata[40] = {0}, levels[4] = {0}, differ = 0;
  for (int64_t i = 0; i < s.ncases; i++) {
    double p[ASWS_NPARAM], q[ASWS_NPARAM], r[ASWS_NPARAM];
    int a, b, c;
    asws_caseParams(&s, i, p, &a);
    asws_caseParams(&t, i, q, &b);
    asws_caseParams(&u, i, r, &c);
    cr_expect(memcmp(p, q, sizeof(p)) == 0 && a == b, "same seed, same case %lld", (long long)i);
    if (memcmp(p, r, sizeof(p)) != 0) differ++;
    cr_expect(p[ASWS_P_TILT] >= 10 && p[ASWS_P_TILT] < 30);
    if (i < 40) {
      strata[(int)floor((p[ASWS_P_TILT] - 10) / 20 * 40)]++;
      if (p[ASWS_P_KNOB_ANGLE] == -120) levels[0]++;
      if (p[ASWS_P_KNOB_ANGLE] == -90) levels[1]++;
      if (p[ASWS_P_KNOB_ANGLE] == -60) levels[2]++;
      if (p[ASWS_P_KNOB_ANGLE] == -30) levels[3]++;
    } else {
      // Each subject gets the same samples.
      double p0[ASWS_NPARAM];
      int s0;
      asws_caseParams(&s, i - 40, p0, &s0);
      cr_expect(memcmp(p, p0, sizeof(p)) == 0 && a == 1 && s0 == 0);
    }
  }
  for (int k = 0; k < 40; k++)
    cr_expect_eq(strata[k], 1, "stratum %d used once", k);
  for (int k = 0; k < 4; k++)
    cr_expect_eq(levels[k], 10, "list level %d used 10 times", k);
  cr_expect_gt(differ, 70, "another seed gives other samples");
  asws_freeStudy(&s);
  asws_freeStudy(&t);
  asws_freeStudy(&u);
}

Test(study, subject_profile_applied) {
  aswsStudy s;
  load(&s,
       "study: prof\n"
       "subjects:\n"
       "  - name: ref\n"
       "  - name: weak\n"
       "    side: left\n"
       "    stature_m: 1.6\n"
       "    body_mass_kg: 60\n"
       "    limits_deg: {alpha8: {min: -30, max: 30}}\n"
       "    weights: {alpha7: 2.5}\n"
       "    strength:\n"
       "      all: 0.8\n"
       "      groups: {elbow_extensor: 0.5}\n"
       "      muscles: {deltoid: 0.5}\n");
  const aswModel* a = &s.subjects[0].model;
  const aswModel* b = &s.subjects[1].model;
  cr_expect_eq(s.subjects[1].side, ASW_LEFT);
  cr_expect_float_eq(b->stature, 1.6, 1e-12);
  cr_expect_float_eq(b->alpha_max[7], 30 * M_PI / 180, 1e-12);
  cr_expect_float_eq(b->weight[6], 2.5, 1e-12);
  double scale = (60 / a->body_mass) / (1.6 / a->stature);
  for (int i = 0; i < a->nmus; i++) {
    double f = 0.8;
    if (strcmp(a->mus[i].group, "elbow_extensor") == 0) f *= 0.5;
    if (strcmp(a->mus[i].name, "deltoid") == 0) f *= 0.5;
    cr_expect_float_eq(b->mus[i].F0, a->mus[i].F0 * scale * f, 1e-9 * (1 + a->mus[i].F0),
                       "muscle %s", a->mus[i].name);
    cr_expect_float_eq(s.subjects[1].strength[i], f, 1e-15);
  }
  asws_freeStudy(&s);
}

//------------------------------------------------------------------------------------------------
// The malformed-study corpus: each file's message, no crash, the study left empty.

// One malformed study: refused with the expected message and the study left empty.
static void badStudy(const char* path, const char* name, const char* want) {
  aswsStudy s;
  aswError err;
  aswStatus st = asws_loadStudy(&s, path, fixture_modelsDir(), &err);
  cr_expect(st < 0, "%s: loaded without error", name);
  cr_expect(s.subjects == NULL && s.ncases == 0, "%s: study not empty on failure", name);
  cr_expect(strstr(err.msg, want) != NULL, "%s:\n  message: %s\n  expected: %s", name, err.msg,
            want);
  fixture_expectWhere(err.where, path, want, name);
  asws_freeStudy(&s);
}

Test(study, bad_corpus) {
  fixture_corpus("tests/studies/bad", 30, badStudy);
}

Test(study, messages_name_input) {
  aswError err;
  cr_expect_lt(loadFail("study: x\ncockpit: {tilt_deg: 95}\n", &err), 0);
  cr_expect(
      strstr(err.msg, "test.yaml:2:21: error: '/cockpit/tilt_deg' = 95 deg out of range") != NULL,
      "%s", err.msg);
  cr_expect_eq(err.code, ASW_ERR_RANGE);
}

Test(study, shipped_studies_load) {
  const char* files[] = {"paper-reproduction.yaml", "knob-placement.yaml",
                         "disability-profiles.yaml", "overnight.yaml"};
  for (size_t i = 0; i < sizeof(files) / sizeof(files[0]); i++) {
    char path[800];
    snprintf(path, sizeof(path), "%s/studies/%s", fixture_root(), files[i]);
    aswsStudy s;
    aswError err;
    aswStatus st = asws_loadStudy(&s, path, fixture_modelsDir(), &err);
    cr_expect_eq(st, ASW_OK, "%s:\n%s", files[i], err.msg);
    if (st == ASW_OK && strcmp(files[i], "overnight.yaml") == 0) {
      cr_expect_gt(s.ncases, 100000, "the overnight study has hundreds of thousands of cases");
    }
    asws_freeStudy(&s);
  }
}

//------------------------------------------------------------------------------------------------
// A case record: deterministic, whatever ran on the workspace before.

Test(caserun, independent_of_previous_cases) {
  aswsStudy s;
  load(&s,
       "study: c\n"
       "task: {turn: {from_deg: 0, to_deg: 60, duration_s: 1}, rate_hz: 10}\n"
       "cockpit: {knob_angle_deg: [-120, -60]}\n");
  aswData* d = asw_makeData(&s.subjects[0].model);
  aswsRecord a, b;
  cr_assert_eq(asws_recordInit(&a, &s), ASW_OK);
  cr_assert_eq(asws_recordInit(&b, &s), ASW_OK);
  asws_runCase(&s, d, 1, &a);
  asws_runCase(&s, d, 0, &b);
  asws_runCase(&s, d, 1, &b);
  cr_expect(memcmp(a.buf, b.buf, a.bytes) == 0, "case 1 differs after case 0 ran first");
  int icrc = asws_outputIndex(&s, "/cases/crc32");
  cr_expect_eq(*(uint32_t*)(a.buf + a.off[icrc]), asws_recordCrc(&s, &a, a.buf));
  asws_recordFree(&a);
  asws_recordFree(&b);
  asw_freeData(d);
  asws_freeStudy(&s);
}

//------------------------------------------------------------------------------------------------
// Shards whose filtered datasets were compressed outside the writer (asws_h5PackShard, stored
// by H5Dwrite_chunk) read back exactly like shards HDF5 compressed itself: 40 real case
// records of a study with per-frame activation envelopes (3 chunks of 13 cases each, the last
// one past the shard's end, filled), at two compression levels.

#include <hdf5.h>
#include <sys/stat.h>
#include <unistd.h>

#include "h5io.h"

Test(shards, packed_chunks_read_back_exactly, .timeout = 120) {
  aswsStudy s;
  load(&s,
       "study: p\n"
       "task: {turn: {from_deg: 0, to_deg: 180, duration_s: 8}, rate_hz: 100}\n"
       "cockpit: {knob_angle_deg: [-120, -90, -60, -30]}\n"
       "store: {envelope: frames}\n");

  enum { N = 40 };

  aswData* d = asw_makeData(&s.subjects[0].model);
  aswsRecord r;
  cr_assert_eq(asws_recordInit(&r, &s), ASW_OK);
  unsigned char* recs = malloc(r.bytes * N);
  unsigned char* back = malloc(r.bytes * N);
  cr_assert(recs && back);
  // Four computed cases, each repeated with its case id changed: real envelopes, 40 records.
  const int icase = asws_outputIndex(&s, "/cases/case_id");
  for (int c = 0; c < N; c++) {
    if (c < 4) asws_runCase(&s, d, c, &r);
    if (c >= 4) memcpy(r.buf, recs + (size_t)(c % 4) * r.bytes, r.bytes);
    *(int64_t*)(r.buf + r.off[icase]) = c;
    memcpy(recs + (size_t)c * r.bytes, r.buf, r.bytes);
  }
  asws_h5Quiet();
  char dir[] = "/tmp/armsweep-pack-XXXXXX", sub[128], path[256], msg[600];
  cr_assert_not_null(mkdtemp(dir));
  snprintf(sub, sizeof(sub), "%s/shards", dir);
  cr_assert_eq(mkdir(sub, 0755), 0);
  const int levels[2] = {1, 6};
  for (int l = 0; l < 2; l++) {
    s.compression = levels[l];
    aswsPacked pk;
    cr_assert_eq(asws_h5PackShard(&s, &r, N, recs, &pk), 0);
    cr_assert_gt(pk.nchunk, 2, "the envelope spans several chunks (%d)", pk.nchunk);
    for (int packed = 0; packed < 2; packed++) {
      const int64_t shard = 2 * l + packed;
      cr_assert_eq(asws_h5WriteShard(&s, &r, dir, shard, shard * N, N, recs, 1, packed ? &pk : NULL,
                                     msg, sizeof(msg)),
                   0, "%s", msg);
      char name[64];
      asws_shardName(name, sizeof(name), shard);
      snprintf(path, sizeof(path), "%s/%s", dir, name);
      memset(back, 0xA5, r.bytes * N);
      cr_assert_eq(asws_h5ReadShard(&s, &r, path, shard, shard * N, N, back, msg, sizeof(msg)), 0,
                   "%s", msg);
      const aswsOutput* o;
      const int nout = asws_outputs(&s, &o);
      for (int c = 0; c < N; c++) {
        for (int i = 0; i < nout; i++) {
          const size_t nb = asws_typeSize(o[i].type) * asws_outputInner(&s, &o[i]);
          const size_t at = (size_t)c * r.bytes + r.off[i];
          cr_assert(memcmp(back + at, recs + at, nb) == 0, "level %d, %s: case %d, %s differs",
                    levels[l], packed ? "packed" : "HDF5-compressed", c, o[i].path);
        }
      }
      // Both files carry the same filter pipeline on the envelope.
      hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
      hid_t ds = H5Dopen2(f, "/envelope/activation", H5P_DEFAULT);
      hid_t dcpl = H5Dget_create_plist(ds);
      cr_assert_eq(H5Pget_nfilters(dcpl), 2);
      H5Pclose(dcpl);
      H5Dclose(ds);
      H5Fclose(f);
    }
    asws_h5PackFree(&pk);
  }
  s.compression = 0;  // nothing to pack without compression
  aswsPacked none;
  cr_assert_eq(asws_h5PackShard(&s, &r, N, recs, &none), 0);
  cr_assert_eq(none.nchunk, 0);
  asws_h5PackFree(&none);
  char cmd[300];
  snprintf(cmd, sizeof(cmd), "rm -rf '%s'", dir);
  cr_assert_eq(system(cmd), 0);
  free(recs);
  free(back);
  asws_recordFree(&r);
  asw_freeData(d);
  asws_freeStudy(&s);
}

//------------------------------------------------------------------------------------------------
// The rate behind the ETA (asws_rateGet)

// A run whose first second is cheap (81 cases) and whose cases then come at 10 per second, as
// the knob-placement study's did: 7 s in, with 60 cases left, the ETA must be about 6 s (an
// average started on the first second said 1 s). The progress is sampled every 0.2 s.
Test(study, eta_follows_the_recent_rate) {
  aswsRateWindow w;
  memset(&w, 0, sizeof(w));
  int64_t n = 0;
  for (int k = 0; k <= 35; k++) {
    const double t = 0.2 * k;
    n = t <= 1.0 ? (int64_t)(81 * t) : 81 + (int64_t)(10 * (t - 1.0) + 1e-9);
    asws_rateAdd(&w, t, n);
  }
  const double rate = asws_rateGet(&w, 7.0, n, 4);
  const double eta = 60 / rate;
  cr_log_info("after a cheap first second: rate %.2f cases/s, ETA %.2f s for 60 cases", rate, eta);
  cr_assert(fabs(rate - 10) < 1 && fabs(eta - 6) < 0.6, "rate %.3g /s, ETA %.3g s", rate, eta);
  // A steady run: the rate is the steady rate, also an hour in.
  memset(&w, 0, sizeof(w));
  for (int k = 0; k <= 3600; k++)
    asws_rateAdd(&w, k, 17 * (int64_t)k);
  cr_assert(fabs(asws_rateGet(&w, 3600, 17 * 3600, 4) - 17) < 1e-9);
  // Slow cases: the window reaches back until enough cases are in it.
  memset(&w, 0, sizeof(w));
  for (int k = 0; k <= 60; k++)
    asws_rateAdd(&w, k, k / 20);
  const double slow = asws_rateGet(&w, 60, 3, 2);
  cr_assert(slow > 0.04 && slow < 0.06, "one case per 20 s: %.3g /s", slow);
  memset(&w, 0, sizeof(w));
  cr_assert_eq(asws_rateGet(&w, 1, 0, 1), 0, "nothing known yet");
}
