// rankio.c: a ranking printed as a table, written as CSV, and stored as ranking.h5.
//
// The stored ranking is a separate file next to results.h5 (docs/reports.md): the shards are
// immutable and results.h5 is rebuilt by the runner on every resume or interruption, so
// anything added to it would be lost or would race with the runner's rename.
#include <errno.h>
#include <hdf5.h>
#include <hdf5_hl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "armsweep_io.h"
#include "h5attr.h"
#include "rank.h"

// Full-precision number for CSV ("" for NaN).
static void csvNum(FILE* out, double v) {
  if (isfinite(v)) {
    fprintf(out, ",%.10g", v);
  } else {
    fputc(',', out);
  }
}

// CSV field: quoted when needed (RFC 4180) and kept from being read as a spreadsheet formula
// (aswio_csvField).
static void csvStr(FILE* out, const char* s, int first) {
  char buf[4096];
  if (!first) fputc(',', out);
  aswio_csvField(buf, sizeof(buf), s);
  fputs(buf, out);
}

static const char* tieText(const aswrRanking* rk, int64_t c) {
  int d = rk->decided[c];
  if (d <= 0) return "";
  if (d >= rk->nchain) return "case index";
  return aswr_keyDef(rk->chain[d])->name;
}

static const char* statusName(int st) {
  static const char* const names[] = {
      "not run",          "ok",   "joint limit exceeded", "over capacity", "knob out of reach",
      "did not converge", "error"};
  return st >= 0 && st <= ASWR_ST_ERROR ? names[st] : "?";
}

//------------------------------------------------------------------------------------------------
// The printed table

static void printHeader(FILE* out, const aswrResults* r, const int* pk, int npk) {
  fprintf(out, " rank  demand_%%  margin_Nm  at_deg  H_peak  reaction_N");
  if (r->clearance) fprintf(out, "  clearance_mm");
  for (int i = 0; i < npk; i++)
    fprintf(out, "  %s", r->param[pk[i]]);
  fprintf(out, "    case  note\n");
}

static void printRow(FILE* out, const aswrResults* r, const aswrRanking* rk, int64_t c,
                     const int* pk, int npk) {
  char v[5][32];
  for (int k = 0; k < 4; k++)
    aswr_formatKey(v[k], sizeof(v[k]), (aswrKey)k, aswr_keyValue(r, (aswrKey)k, c));
  char th[16] = "";
  if (isfinite(r->margin_th[c])) snprintf(th, sizeof(th), "%.0f", round(r->margin_th[c]) + 0.0);
  fprintf(out, "%5d  %8s  %9s  %6s  %6s  %10s", (int)rk->rank[c], v[0], v[1], th, v[2], v[3]);
  if (r->clearance) {
    aswr_formatKey(v[4], sizeof(v[4]), ASWR_BY_CLEARANCE, r->clearance[c]);
    fprintf(out, "  %12s", v[4]);
  }
  for (int i = 0; i < npk; i++) {
    int w = (int)strlen(r->param[pk[i]]);
    fprintf(out, "  %*.6g", w, aswr_param(r, c, pk[i]));
  }
  char note[256];
  aswr_noteText(note, sizeof(note), r, c);
  const char* tie = tieText(rk, c);
  fprintf(out, "  %6lld  ", (long long)c);
  if (tie[0]) {
    fprintf(out, "tie on %s, ordered by %s%s", aswr_keyDef(rk->key)->name, tie,
            note[0] ? "; " : "");
  }
  fprintf(out, "%s%s%s\n", note, r->partial[0] && (note[0] || tie[0]) ? "; " : "",
          r->partial[0] ? "partial reading" : "");
}

void aswr_printRanking(FILE* out, const aswrResults* r, const aswrRanking* rk, int only, int top) {
  const aswrKeyDef* kd = aswr_keyDef(rk->key);
  int pk[ASWR_MAXPARAM];
  int npk = aswr_layoutParams(r, pk);
  // A partial reading says so before anything else, and in every verdict below.
  if (r->partial[0]) fprintf(out, "%s\n", r->partial);
  fprintf(out, "study %s: %lld cases; layouts ranked by %s (%s first)\n", r->study_name,
          (long long)r->n, kd->label, kd->higher_better ? "highest" : "lowest");
  fprintf(out, "ties (equal at the shown precision) are ordered by");
  for (int i = 1; i < rk->nchain; i++)
    fprintf(out, " %s,", aswr_keyDef(rk->chain[i])->name);
  fprintf(out, " then case index\n");
  if (strcmp(r->state, "complete") != 0) {
    fprintf(out, "note: the run is %s (%lld cases not run are listed apart)\n",
            r->state[0] ? r->state : "of unknown state", (long long)(r->n - rk->first[r->nsub]));
  }
  for (int s = 0; s < r->nsub; s++) {
    if (only >= 0 && s != only) continue;
    int64_t b = rk->first[s], e = rk->first[s + 1], nr = rk->nranked[s];
    fprintf(out, "\nsubject %s: %lld usable layouts, %lld listed apart%s\n", r->subject[s],
            (long long)nr, (long long)(e - b - nr),
            r->partial[0] ? " (PARTIAL READING: only the cases that could be read)" : "");
    int64_t show = top > 0 && top < nr ? top : nr;
    if (nr > 0) printHeader(out, r, pk, npk);
    for (int64_t i = 0; i < show; i++)
      printRow(out, r, rk, rk->order[b + i], pk, npk);
    if (show < nr) fprintf(out, "  ... %lld more (--top 0 shows all)\n", (long long)(nr - show));
    if (e - b - nr > 0) {
      fprintf(out, "listed apart (%lld):\n", (long long)(e - b - nr));
      int64_t nx = e - b - nr, shown = top > 0 && top < nx ? top : nx;
      for (int64_t i = 0; i < shown; i++) {
        int64_t c = rk->order[b + nr + i];
        char why[1024];
        aswr_reasonText(why, sizeof(why), r, c, rk->excl[c], rk->key, 0);
        fprintf(out, "  case %lld", (long long)c);
        for (int k = 0; k < npk; k++)
          fprintf(out, " %s=%g", r->param[pk[k]], aswr_param(r, c, pk[k]));
        fprintf(out, ": %s%s\n", why, r->partial[0] ? " (partial reading)" : "");
      }
      if (shown < nx) fprintf(out, "  ... %lld more (see the CSV)\n", (long long)(nx - shown));
    }
  }
}

//------------------------------------------------------------------------------------------------
// CSV

int aswr_writeRankingCsv(FILE* out, const aswrResults* r, const aswrRanking* rk, int only) {
  int pk[ASWR_MAXPARAM];
  int npk = aswr_layoutParams(r, pk);
  // A partial reading: a comment line first (pandas: comment="#"), and every row's note says so.
  if (r->partial[0]) {
    fputs("# ", out);
    for (const char* p = r->partial; *p; p++)
      fputc(*p == '\n' || *p == '\r' ? ' ' : *p, out);
    fputc('\n', out);
  }
  fputs(
      "subject,rank,case,by,value,demand_peak_pct,demand_peak_theta_deg,margin_min_Nm,"
      "margin_min_theta_deg,torque_required_peak_Nm,H_peak,reaction_force_max_N,"
      "reaction_force_max_joint",
      out);
  if (r->clearance) fputs(",clearance_min_mm", out);
  for (int i = 0; i < npk; i++)
    csvStr(out, r->param[pk[i]], 0);
  fputs(",status,tie_break,listed_apart_reason,note\n", out);
  const int64_t end = only >= 0 ? rk->first[only + 1] : rk->n;
  for (int64_t i = only >= 0 ? rk->first[only] : 0; i < end; i++) {
    int64_t c = rk->order[i];
    int s = r->status[c] == ASWR_ST_NOT_RUN ? -1 : r->subj[c];
    csvStr(out, s >= 0 ? r->subject[s] : "", 1);
    if (rk->rank[c] > 0) {
      fprintf(out, ",%d", (int)rk->rank[c]);
    } else {
      fputc(',', out);
    }
    fprintf(out, ",%lld,%s", (long long)c, aswr_keyDef(rk->key)->name);
    csvNum(out, aswr_keyValue(r, rk->key, c));
    csvNum(out, r->demand[c] * 100);
    csvNum(out, r->demand_th[c]);
    csvNum(out, r->margin[c]);
    csvNum(out, r->margin_th[c]);
    csvNum(out, r->torque_req[c]);
    csvNum(out, r->H_peak[c]);
    int j;
    csvNum(out, aswr_reactionMax(r, c, &j));
    csvStr(out, j >= 0 ? r->joint[j] : "", 0);
    if (r->clearance) csvNum(out, r->clearance[c]);
    for (int k = 0; k < npk; k++)
      csvNum(out, aswr_param(r, c, pk[k]));
    csvStr(out, statusName(r->status[c]), 0);
    csvStr(out, tieText(rk, c), 0);
    char why[1024], note[256];
    aswr_reasonText(why, sizeof(why), r, c, rk->excl[c], rk->key, 0);
    aswr_noteText(note, sizeof(note), r, c);
    csvStr(out, why, 0);
    if (r->partial[0]) {
      char pn[300];
      snprintf(pn, sizeof(pn), "%s%spartial reading", rk->excl[c] ? "" : note,
               !rk->excl[c] && note[0] ? "; " : "");
      csvStr(out, pn, 0);
    } else {
      csvStr(out, rk->excl[c] ? "" : note, 0);
    }
    fputc('\n', out);
  }
  return ferror(out) ? -1 : 0;
}

//------------------------------------------------------------------------------------------------
// ranking.h5

static int writeStr(hid_t loc, const char* name, char* const* v, hsize_t n, const char* long_name) {
  hid_t t = asws_h5StrType(), sp = H5Screate_simple(1, &n, NULL);
  hid_t d = H5Dcreate2(loc, name, t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  herr_t rc = d >= 0 && n > 0 ? H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) : d >= 0 ? 0 : -1;
  if (d >= 0) {
    asws_h5AttrStr(d, "long_name", long_name);
    H5Dclose(d);
  }
  H5Sclose(sp);
  H5Tclose(t);
  return rc < 0 ? -1 : 0;
}

// One group by_<key> with the ranking by that key.
static int writeKeyGroup(hid_t f, const aswrResults* r, const aswrRanking* rk) {
  const aswrKeyDef* kd = aswr_keyDef(rk->key);
  char gname[64];
  snprintf(gname, sizeof(gname), "by_%s", kd->name);
  for (char* q = gname; *q; q++) {
    if (*q == '-') *q = '_';
  }
  hid_t g = H5Gcreate2(f, gname, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) return -1;
  int bad = asws_h5AttrStr(g, "key", kd->name) | asws_h5AttrStr(g, "label", kd->label) |
            asws_h5AttrI64(g, "higher_is_better", kd->higher_better) |
            asws_h5AttrI64(g, "tie_decimals", kd->decimals);
  const hsize_t N = (hsize_t)r->n, S = (hsize_t)r->nsub;
  double* val = malloc(sizeof(double) * (N ? N : 1));
  uint32_t* why = malloc(sizeof(uint32_t) * (N ? N : 1));
  if (!val || !why) {
    free(val);
    free(why);
    H5Gclose(g);
    return -1;
  }
  for (hsize_t c = 0; c < N; c++) {
    val[c] = aswr_keyValue(r, rk->key, (int64_t)c);
    why[c] = rk->excl[c];
  }
  bad |= asws_h5WriteNumbers1(
      g, "rank", H5T_STD_I32LE, H5T_NATIVE_INT32, N, rk->rank, "1",
      "rank of the case among its subject's usable layouts, 1 = best; 0 = listed "
      "apart (see reasons)");
  bad |= asws_h5WriteNumbers1(
      g, "order", H5T_STD_I64LE, H5T_NATIVE_INT64, N, rk->order, "1",
      "case indices, subject by subject: ranked best first, then those listed apart; "
      "cases not run last");
  bad |= asws_h5WriteNumbers1(
      g, "subject_first", H5T_STD_I64LE, H5T_NATIVE_INT64, S + 1, rk->first, "1",
      "start of each subject's block in order; the last entry starts the cases not "
      "run");
  bad |= asws_h5WriteNumbers1(g, "n_ranked", H5T_STD_I64LE, H5T_NATIVE_INT64, S, rk->nranked, "1",
                              "usable (ranked) layouts of each subject");
  bad |= asws_h5WriteNumbers1(g, "value", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, N, val, kd->unit,
                              kd->label);
  bad |= asws_h5WriteNumbers1(
      g, "decided_by", H5T_STD_I8LE, H5T_NATIVE_INT8, N, rk->decided, "1",
      "index into tie_chain of the key that placed the case after the one above it "
      "(0: the ranking key; > 0: a tie-breaker; len(tie_chain): case index); -1: "
      "first or listed apart");
  bad |= asws_h5WriteNumbers1(
      g, "reasons", H5T_STD_U32LE, H5T_NATIVE_UINT32, N, why, "1",
      "reasons for listing the case apart (bit mask, see /reason_bits); 0 = ranked");
  char* chain[ASWR_NKEY + 1];
  for (int i = 0; i < rk->nchain; i++)
    chain[i] = (char*)(uintptr_t)aswr_keyDef(rk->chain[i])->name;
  chain[rk->nchain] = (char*)(uintptr_t) "case index";
  bad |= writeStr(g, "tie_chain", chain, (hsize_t)rk->nchain + 1,
                  "comparison order: the ranking key, then the tie-breakers");
  free(val);
  free(why);
  H5Gclose(g);
  return bad ? -1 : 0;
}

int aswr_writeRankingH5(const char* path, const aswrResults* r, const aswrRanking* rks, int nrk,
                        char* msg, size_t cap) {
  char tmp[4200];
  snprintf(tmp, sizeof(tmp), "%s.tmp", path);
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  // A stale or planted entry at the tmp name is removed; the exclusive create never follows a
  // symbolic link (armsweep_io.h).
  if (aswio_tmpPrepare(tmp, msg, cap) != ASWIO_OK) return ASWR_EIO;
  errno = 0;
  hid_t f = H5Fcreate(tmp, H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) {
    snprintf(msg, cap, "cannot create '%s': %s", tmp, strerror(errno ? errno : EIO));
    return ASWR_EIO;
  }
  char now[32];
  time_t t = time(NULL);
  struct tm tm;
  gmtime_r(&t, &tm);
  strftime(now, sizeof(now), "%Y-%m-%dT%H:%M:%SZ", &tm);
  int bad = asws_h5AttrStr(f, "format_name", "armsweep-ranking") |
            asws_h5AttrI64(f, "format_version", 1) | asws_h5AttrStr(f, "results_file", r->path) |
            asws_h5AttrStr(f, "study_name", r->study_name) |
            asws_h5AttrStr(f, "study_sha256", r->study_sha256) |
            asws_h5AttrStr(f, "results_state", r->state) |
            asws_h5AttrI64(f, "results_n_done", r->n_done) |
            asws_h5AttrStr(f, "results_finished_utc", r->finished_utc) |
            asws_h5AttrStr(f, "created_utc", now) |
            asws_h5AttrStr(f, "rules",
                           "see docs/reports.md: usable layouts ranked per subject by the "
                           "key; ties at display precision ordered by the tie chain, then "
                           "case index; other layouts listed apart with reasons");
  const hsize_t N = (hsize_t)r->n;
  bad |= writeStr(f, "subject", r->subject, (hsize_t)r->nsub, "subject profile names");
  int64_t* ci = malloc(sizeof(int64_t) * (N ? N : 1));
  uint32_t* why = malloc(sizeof(uint32_t) * (N ? N : 1));
  char** text = calloc(N ? N : 1, sizeof(char*));
  int ok = ci && why && text;
  for (hsize_t c = 0; ok && c < N; c++) {
    ci[c] = (int64_t)c;
    why[c] = aswr_exclusion(r, (int64_t)c);
    char b[1024];
    aswr_reasonText(b, sizeof(b), r, (int64_t)c, why[c], ASWR_BY_DEMAND, 1);
    text[c] = strdup(b);
    if (!text[c]) ok = 0;
  }
  if (ok) {
    bad |= asws_h5WriteNumbers1(f, "case", H5T_STD_I64LE, H5T_NATIVE_INT64, N, ci, "1",
                                "case index (as in results.h5)");
    bad |= asws_h5WriteNumbers1(f, "reasons", H5T_STD_U32LE, H5T_NATIVE_UINT32, N, why, "1",
                                "reasons for listing the case apart, whatever the key (bit mask)");
    bad |= writeStr(f, "reason_text", text, N, "the reasons in plain words (\"\" = usable)");
    static const char* const bits[] = {
        "1 not run",           "2 not solved (did not converge, error)",
        "4 knob out of reach", "8 interferes with the cockpit",
        "16 over capacity",    "32 no value of the ranking key"};
    bad |= writeStr(f, "reason_bits", (char* const*)(uintptr_t)bits, 6, "meaning of each bit");
    for (int i = 0; i < nrk; i++)
      bad |= writeKeyGroup(f, r, &rks[i]);
    hid_t d = H5Dopen2(f, "case", H5P_DEFAULT);
    if (d >= 0) {
      H5DSset_scale(d, "case");
      H5Dclose(d);
    }
  }
  for (hsize_t c = 0; text && c < N; c++)
    free(text[c]);
  free(text);
  free(ci);
  free(why);
  if (!ok) bad = 1;
  if (H5Fclose(f) < 0) bad = 1;
  if (bad) {
    remove(tmp);
    snprintf(msg, cap, "cannot write '%s' (disk full or not writable?)", tmp);
    return ASWR_EIO;
  }
  if (aswio_publish(tmp, path, msg, cap) != ASWIO_OK) return ASWR_EIO;
  return 0;
}

//------------------------------------------------------------------------------------------------
// Outputs beside the results

int aswr_checkOutput(const aswrResults* r, const char* out, char* msg, size_t cap) {
  static const char* const kRunFiles[] = {"manifest.json", "study.yaml", "sessions.jsonl",
                                          "run_status.json", ".lock"};

  enum { kNRun = sizeof(kRunFiles) / sizeof(kRunFiles[0]) };

  char names[kNRun][4200];
  const char* in[kNRun + 1];
  int n = 0;
  in[n++] = r->path;
  for (int i = 0; r->is_rundir && i < kNRun; i++) {
    snprintf(names[i], sizeof(names[i]), "%s/%s", r->dir, kRunFiles[i]);
    in[n++] = names[i];
  }
  if (aswio_notInput(out, in, n, msg, cap) != ASWIO_OK) return ASWR_EINPUT;
  if (r->is_rundir) {
    // The shards, which results.h5 reads through its virtual datasets.
    char dir[4200], shards[4200];
    const char* slash = strrchr(out, '/');
    snprintf(dir, sizeof(dir), "%.*s", slash ? (int)(slash - out) : 1, slash ? out : ".");
    snprintf(shards, sizeof(shards), "%s/shards", r->dir);
    if (aswio_sameFile(dir, shards)) {
      snprintf(msg, cap, "refusing to write '%s': it is inside the run's shards directory '%s'",
               out, shards);
      return ASWR_EINPUT;
    }
  }
  return ASWR_OK;
}
