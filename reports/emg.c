// emg.c: EMG processing, trial averaging and the comparison with predicted activations (emg.h,
// docs/emg.md §3-4).
#include "emg.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "armsweep_io.h"
#include "armsweep_units.h"
#include "dsp.h"
#include "emgmsg.h"
#include "svg.h"

void asws_emgDefaultOptions(aswsEmgOptions* o) {
  memset(o, 0, sizeof(*o));
  o->input = ASWS_EMG_RAW;
  // SENIAM (Hermens et al., J. Electromyogr. Kinesiol. 10 (2000) 361-374): high-pass 10-20 Hz,
  // low-pass near 500 Hz for surface EMG; De Luca et al. (J. Biomech. 43 (2010) 1573-1579):
  // a 20 Hz corner at 12 dB/octave (a 2nd-order Butterworth) removes movement artefacts. 450 Hz
  // stays below the Nyquist frequency of the 1 kHz sampling SENIAM asks for at least.
  o->band_lo = 20;
  o->band_hi = 450;
  o->band_order = 2;
  // The linear envelope: full-wave rectified, low-passed at a few Hz (3-10 Hz in the gait and
  // ergonomics literature); 6 Hz keeps the rise of a steering burst (a quarter turn takes about
  // 2 s) and smooths the carrier.
  o->env_fc = 6;
  o->env_order = 2;
  o->mvc_window = 0.5;
  o->onset = 0.02;
  o->max_lag = 1.0;
  snprintf(o->angle, sizeof(o->angle), "angle_deg");
}

// Short names within this file (emgmsg.h); messages here name a file or an option, no line.
#define fail(err, code, where, ...) ASWS_EMG_FAIL(err, code, where, 0, __VA_ARGS__)
#define show                        asws_emgShow

// "a, b, c" of names (printable), truncated to fit cap.
static void listNames(char* out, size_t cap, const char* const* names, int n) {
  size_t len = 0;
  out[0] = '\0';
  for (int i = 0; i < n && len + 8 < cap; i++) {
    int w = snprintf(out + len, cap - len, "%s%s", i ? ", " : "", show(names[i]).s);
    if (w < 0 || (size_t)w >= cap - len) {
      snprintf(out + (cap > 4 ? cap - 4 : 0), 4, "...");
      return;
    }
    len += (size_t)w;
  }
}

static void channelList(char* out, size_t cap, const aswsEmgRec* r) {
  const char* nm[ASWS_EMG_MAXCH];
  for (int c = 0; c < r->nch; c++)
    nm[c] = r->name[c];
  listNames(out, cap, nm, r->nch);
}

//------------------------------------------------------------------------------------------------
// Envelope

aswStatus asws_emgEnvelope(const aswsEmgOptions* o, double fs, double* x, size_t n) {
  if (o->input != ASWS_EMG_RAW || n < 2) return ASW_OK;
  aswsSos band = {0}, env = {0};
  if (!(o->band_lo < o->band_hi) ||
      asws_butter(&band, ASWS_HIGHPASS, o->band_order, o->band_lo, fs, 1) != ASW_OK ||
      asws_butter(&band, ASWS_LOWPASS, o->band_order, o->band_hi, fs, 1) != ASW_OK ||
      asws_butter(&env, ASWS_LOWPASS, o->env_order, o->env_fc, fs, 1) != ASW_OK) {
    return ASW_ERR_RANGE;
  }
  double* work = malloc(sizeof(double) * 3 * n);  // n + 2 pads of at most n - 1
  if (!work) return ASW_ERR_NOMEM;
  asws_filtfilt(&band, x, n, work);
  for (size_t i = 0; i < n; i++)
    x[i] = fabs(x[i]);  // full-wave rectification
  asws_filtfilt(&env, x, n, work);
  free(work);
  return ASW_OK;
}

//------------------------------------------------------------------------------------------------
// Alignment on the steering angle

// The non-decreasing progress of an angle series into P[0..n) and the times where it first
// reaches `onset` and 1 - onset. Returns -1 when the angle changes by less than 1 degree.
static int progress(const double* t, const double* a, size_t n, double onset, double* P,
                    double move[2]);

// The first time the non-decreasing P reaches level L (linear between samples).
static double crossing(const double* t, const double* P, size_t n, double L) {
  size_t lo = 0, hi = n;  // first index with P >= L, in [lo, hi]
  while (lo < hi) {
    const size_t mid = lo + (hi - lo) / 2;
    if (P[mid] >= L) {
      hi = mid;
    } else {
      lo = mid + 1;
    }
  }
  if (lo == 0) return t[0];
  if (lo == n) return t[n - 1];
  const double d = P[lo] - P[lo - 1];
  const double f = d > 0 ? (L - P[lo - 1]) / d : 1;
  return t[lo - 1] + f * (t[lo] - t[lo - 1]);
}

static int progress(const double* t, const double* a, size_t n, double onset, double* P,
                    double move[2]) {
  const double range = a[n - 1] - a[0];
  if (!(fabs(range) >= aswu_deg(1))) return -1;
  double run = 0;
  for (size_t i = 0; i < n; i++) {
    const double p = (a[i] - a[0]) / range;
    if (p > run) run = p;
    P[i] = run;
  }
  move[0] = crossing(t, P, n, onset);
  move[1] = crossing(t, P, n, 1 - onset);
  return 0;
}

aswStatus asws_emgAlignTimes(const double* t, const double* a, size_t n, const double* pt,
                             const double* pa, size_t np, double onset, double* tau, double move[2],
                             double pmove[2]) {
  if (n < 2 || np < 2 || !(onset > 0) || !(onset < 0.5)) return ASW_ERR_RANGE;
  double* P = malloc(sizeof(double) * n);
  double* PP = malloc(sizeof(double) * np);
  aswStatus st = ASW_OK;
  if (!P || !PP) {
    st = ASW_ERR_NOMEM;
  } else if (progress(t, a, n, onset, P, move) != 0 ||
             progress(pt, pa, np, onset, PP, pmove) != 0) {
    st = ASW_ERR_RANGE;
  } else {
    for (size_t k = 0; k < np; k++) {
      if (pt[k] <= pmove[0]) {
        tau[k] = move[0] - (pmove[0] - pt[k]);
      } else if (pt[k] >= pmove[1]) {
        tau[k] = move[1] + (pt[k] - pmove[1]);
      } else {
        tau[k] = crossing(t, P, n, PP[k]);
      }
    }
  }
  free(P);
  free(PP);
  return st;
}

//------------------------------------------------------------------------------------------------
// Metrics

void asws_emgMetrics(const double* t, const double* pred, const double* meas, size_t n,
                     double max_lag, aswsEmgMetrics* m) {
  m->nframes = 0;
  m->peak_pred = m->peak_meas = m->peak_error = (double)NAN;
  m->t_peak_pred = m->t_peak_meas = (double)NAN;
  m->lag = m->xcorr = m->rms = m->r = (double)NAN;
  double sp = 0, sm = 0, se = 0;
  for (size_t k = 0; k < n; k++) {
    if (isnan(pred[k]) || isnan(meas[k])) continue;
    if (m->nframes == 0 || pred[k] > m->peak_pred) m->peak_pred = pred[k], m->t_peak_pred = t[k];
    if (m->nframes == 0 || meas[k] > m->peak_meas) m->peak_meas = meas[k], m->t_peak_meas = t[k];
    sp += pred[k];
    sm += meas[k];
    se += (pred[k] - meas[k]) * (pred[k] - meas[k]);
    m->nframes++;
  }
  if (m->nframes == 0) return;
  m->peak_error = m->peak_pred - m->peak_meas;
  m->rms = sqrt(se / m->nframes);
  const double mp = sp / m->nframes, mm = sm / m->nframes;
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t k = 0; k < n; k++) {
    if (isnan(pred[k]) || isnan(meas[k])) continue;
    sxy += (pred[k] - mp) * (meas[k] - mm);
    sxx += (pred[k] - mp) * (pred[k] - mp);
    syy += (meas[k] - mm) * (meas[k] - mm);
  }
  if (sxx > 0 && syy > 0) m->r = sxy / sqrt(sxx * syy);
  if (n >= 2 && t[n - 1] > t[0]) {
    const double dt = (t[n - 1] - t[0]) / (double)(n - 1);
    const double lags = floor(max_lag / dt + 1e-9);
    const int maxlag = lags > (double)n ? (int)n : (int)lags;
    const double L = asws_xcorrLag(pred, meas, n, maxlag, &m->xcorr);
    m->lag = L * dt;
  }
}

//------------------------------------------------------------------------------------------------
// The comparison

static int predMuscle(const aswsEmgPred* p, const char* name) {
  for (int i = 0; i < p->nmus; i++) {
    if (strcmp(p->name[i], name) == 0) return i;
  }
  return -1;
}

// The map of the comparison: the given one checked against every trial and the prediction,
// or every channel of the first trial named like a predicted muscle.
static aswStatus buildMap(const aswsEmgSet* set, const aswsEmgPred* pred, aswsEmgMap* map,
                          int* nmap, aswError* err) {
  const char* src = pred->source ? pred->source : "the prediction";
  char list[600];
  const aswsEmgRec* r0 = &set->trial[0];
  if (set->nmap == 0) {
    *nmap = 0;
    for (int c = 0; c < r0->nch && *nmap < ASWS_EMG_MAXMAP; c++) {
      if (predMuscle(pred, r0->name[c]) < 0) continue;
      snprintf(map[*nmap].channel, ASWS_EMG_NAME, "%s", r0->name[c]);
      snprintf(map[(*nmap)++].muscle, ASWS_EMG_NAME, "%s", r0->name[c]);
    }
    if (*nmap == 0) {
      channelList(list, sizeof(list), r0);
      return fail(err, ASW_ERR_INVALID, r0->path,
                  "no channel is named like a predicted muscle of %s: give --map CHANNEL=MUSCLE "
                  "(channels: %s)",
                  src, list);
    }
    return ASW_OK;
  }
  if (set->nmap > ASWS_EMG_MAXMAP) {
    return fail(err, ASW_ERR_RANGE, src, "%d pairs compared: at most %d", set->nmap,
                ASWS_EMG_MAXMAP);
  }
  for (int k = 0; k < set->nmap; k++) {
    const aswsEmgMap* e = &set->map[k];
    for (int i = 0; i < set->ntrial; i++) {
      if (asws_emgChannel(&set->trial[i], e->channel) < 0) {
        channelList(list, sizeof(list), &set->trial[i]);
        return fail(err, ASW_ERR_INVALID, set->trial[i].path,
                    "no channel '%s' (--map %s=%s); the recording's channels: %s",
                    show(e->channel).s, show(e->channel).s, show(e->muscle).s, list);
      }
    }
    if (predMuscle(pred, e->muscle) < 0) {
      listNames(list, sizeof(list), pred->name, pred->nmus);
      return fail(err, ASW_ERR_INVALID, src, "no muscle '%s' (--map %s=%s); its muscles: %s",
                  show(e->muscle).s, show(e->channel).s, show(e->muscle).s, list);
    }
    map[k] = *e;
  }
  *nmap = set->nmap;
  return ASW_OK;
}

// The message for a cut-off that the recording's rate cannot carry.
static aswStatus rateFail(const aswsEmgOptions* o, const aswsEmgRec* r, aswError* err) {
  return fail(err, ASW_ERR_RANGE, r->path,
              "sampled at %.6g Hz: the band-pass %g-%g Hz and the envelope cut-off %g Hz must be "
              "below half the sampling rate, %.6g Hz (--bandpass LO,HI, --envelope HZ)",
              r->fs, o->band_lo, o->band_hi, o->env_fc, r->fs / 2);
}

// One channel of a recording as an envelope (its own copy, malloc'd into *out).
static aswStatus channelEnvelope(const aswsEmgOptions* o, const aswsEmgRec* r, int c, double** out,
                                 aswError* err) {
  *out = NULL;
  if (o->input == ASWS_EMG_RAW) {
    if (!r->uniform) {
      return fail(err, ASW_ERR_INVALID, r->path,
                  "line %d: the time step differs from the first one by more than half: raw EMG "
                  "must be evenly sampled to be filtered",
                  r->uneven_line);
    }
    if (fabs(r->ch_fs[c] - r->fs) > 1e-6 * r->fs) {
      return fail(err, ASW_ERR_INVALID, r->path,
                  "channel '%s' is sampled at %.6g Hz, the recording at %.6g Hz: raw EMG is "
                  "filtered at its own rate",
                  show(r->name[c]).s, r->ch_fs[c], r->fs);
    }
  }
  double* x = malloc(sizeof(double) * r->n);
  if (!x) return fail(err, ASW_ERR_NOMEM, r->path, "out of memory");
  memcpy(x, r->x + (size_t)c * r->n, sizeof(double) * r->n);
  aswStatus st = asws_emgEnvelope(o, r->fs, x, r->n);
  if (st != ASW_OK) {
    free(x);
    return st == ASW_ERR_RANGE ? rateFail(o, r, err) : fail(err, st, r->path, "out of memory");
  }
  *out = x;
  return ASW_OK;
}

// The MVC of a mapped channel: a given value, else the largest moving-window peak of its
// envelope over the MVC recordings that have it.
static aswStatus channelMvc(const aswsEmgOptions* o, const aswsEmgSet* set, const char* ch,
                            double* mvc, int* source, aswError* err) {
  for (int k = 0; k < set->nmvc; k++) {
    if (strcmp(set->mvc[k].channel, ch) != 0) continue;
    if (!(set->mvc[k].value > 0) || !isfinite(set->mvc[k].value)) {
      return fail(err, ASW_ERR_RANGE, "--mvc", "%s=%g: an MVC is a positive number", show(ch).s,
                  set->mvc[k].value);
    }
    *mvc = set->mvc[k].value;
    *source = 0;
    return ASW_OK;
  }
  double best = (double)NAN;
  for (int k = 0; k < set->nmvc_rec; k++) {
    const aswsEmgRec* r = &set->mvc_rec[k];
    const int c = asws_emgChannel(r, ch);
    if (c < 0) continue;
    if (!r->uniform) {
      return fail(err, ASW_ERR_INVALID, r->path,
                  "line %d: an MVC recording must be evenly sampled (the moving window counts "
                  "samples)",
                  r->uneven_line);
    }
    const double w = floor(o->mvc_window * r->fs + 0.5);
    if (!(w >= 1) || w > (double)r->n) {
      return fail(err, ASW_ERR_RANGE, r->path,
                  "the MVC window of %g s is %.0f samples; the recording has %zu (--mvc-window S)",
                  o->mvc_window, w, r->n);
    }
    double* env;
    aswStatus st = channelEnvelope(o, r, c, &env, err);
    if (st != ASW_OK) return st;
    const double pk = asws_movingPeak(env, r->n, (size_t)w);
    free(env);
    if (isnan(best) || pk > best) best = pk;
  }
  if (isnan(best)) {
    return fail(err, ASW_ERR_INVALID, "--mvc",
                "channel '%s' has no MVC: give --mvc %s=VALUE or an --mvc-file recording with a "
                "channel '%s'",
                show(ch).s, show(ch).s, show(ch).s);
  }
  if (!(best > 0)) {
    return fail(err, ASW_ERR_RANGE, "--mvc-file",
                "channel '%s': the MVC recordings' envelope peak is %g", show(ch).s, best);
  }
  *mvc = best;
  *source = 1;
  return ASW_OK;
}

// The trial times of every frame, for each trial: tau[i * np + k].
static aswStatus trialTimes(const aswsEmgOptions* o, const aswsEmgSet* set, const aswsEmgPred* pred,
                            aswsEmgResult* res, double* tau, aswError* err) {
  const char* src = pred->source ? pred->source : "the prediction";
  int have = 0;
  for (int i = 0; i < set->ntrial; i++)
    have += asws_emgChannel(&set->trial[i], o->angle) >= 0;
  if (have > 0 && have < set->ntrial) {
    for (int i = 0; i < set->ntrial; i++) {
      if (asws_emgChannel(&set->trial[i], o->angle) < 0) {
        return fail(err, ASW_ERR_INVALID, set->trial[i].path,
                    "no steering-angle channel '%s', which the other trials have: trials are "
                    "aligned on it",
                    show(o->angle).s);
      }
    }
  }
  if (have == 0 && o->angle_given) {
    char list[600];
    channelList(list, sizeof(list), &set->trial[0]);
    return fail(err, ASW_ERR_INVALID, set->trial[0].path,
                "no steering-angle channel '%s' (--angle); the recording's channels: %s",
                show(o->angle).s, list);
  }
  if (have > 0 && !pred->theta) {
    return fail(err, ASW_ERR_INVALID, src, "no steering angle to align the trials on");
  }
  res->align = have > 0 ? ASWS_EMG_ALIGN_ANGLE : ASWS_EMG_ALIGN_TIME;
  const size_t np = pred->n;
  for (int i = 0; i < set->ntrial; i++) {
    const aswsEmgRec* r = &set->trial[i];
    double* ti = tau + (size_t)i * np;
    if (res->align == ASWS_EMG_ALIGN_TIME) {
      for (size_t k = 0; k < np; k++)
        ti[k] = pred->t[k] - pred->t[0] + r->t[0];
      res->trial_move[i][0] = r->t[0];
      res->trial_move[i][1] = r->t[r->n - 1];
      continue;
    }
    const int c = asws_emgChannel(r, o->angle);
    double* a = malloc(sizeof(double) * r->n);
    if (!a) return fail(err, ASW_ERR_NOMEM, r->path, "out of memory");
    for (size_t j = 0; j < r->n; j++)
      a[j] = aswu_deg(r->x[(size_t)c * r->n + j]);
    aswStatus st = asws_emgAlignTimes(r->t, a, r->n, pred->t, pred->theta, np, o->onset, ti,
                                      res->trial_move[i], res->pred_move);
    free(a);
    if (st == ASW_ERR_NOMEM) return fail(err, st, r->path, "out of memory");
    if (st != ASW_OK) {
      const double pr = aswu_toDeg(pred->theta[np - 1] - pred->theta[0]);
      const double* x = r->x + (size_t)c * r->n;
      if (fabs(pr) < 1) {
        return fail(err, ASW_ERR_RANGE, src,
                    "the steering angle turns by %.3g deg from the first frame to the last: "
                    "trials are aligned on its progress, which needs a turn of 1 deg or more",
                    pr);
      }
      return fail(err, ASW_ERR_RANGE, r->path,
                  "channel '%s': the steering angle turns by %.3g deg from the first sample to "
                  "the last: trials are aligned on its progress, which needs a turn of 1 deg or "
                  "more",
                  show(o->angle).s, x[r->n - 1] - x[0]);
    }
  }
  return ASW_OK;
}

void asws_emgFreeResult(aswsEmgResult* res) {
  free(res->t);
  free(res->pred);
  free(res->meas);
  free(res->sd);
  memset(res, 0, sizeof(*res));
}

// Process the trials of one mapped channel and fill its rows of res (sum and sum of squares
// over the trials at each frame, then mean and SD).
static aswStatus compareOne(const aswsEmgOptions* o, const aswsEmgSet* set, const aswsEmgPred* pred,
                            const double* tau, int k, aswsEmgResult* res, aswError* err) {
  aswsEmgMetrics* M = &res->m[k];
  const size_t np = pred->n;
  double* meas = res->meas + (size_t)k * np;
  double* sd = res->sd + (size_t)k * np;
  double* pp = res->pred + (size_t)k * np;
  M->mvc = (double)NAN;
  M->mvc_source = -1;
  if (o->input == ASWS_EMG_RAW || o->input == ASWS_EMG_ENVELOPE) {
    aswStatus st = channelMvc(o, set, M->channel, &M->mvc, &M->mvc_source, err);
    if (st != ASW_OK) return st;
  }
  const double scale = o->input == ASWS_EMG_PERCENT    ? 1
                       : o->input == ASWS_EMG_FRACTION ? 100
                                                       : 100 / M->mvc;
  for (size_t j = 0; j < np; j++)
    meas[j] = sd[j] = 0;
  for (int i = 0; i < set->ntrial; i++) {
    const aswsEmgRec* r = &set->trial[i];
    double* env;
    aswStatus st = channelEnvelope(o, r, asws_emgChannel(r, M->channel), &env, err);
    if (st != ASW_OK) return st;
    for (size_t j = 0; j < np; j++) {
      const double v = asws_interp(r->t, env, r->n, tau[(size_t)i * np + j]) * scale;
      meas[j] += v;  // NaN (outside the trial) stays NaN
      sd[j] += v * v;
    }
    free(env);
  }
  const double nt = set->ntrial;
  for (size_t j = 0; j < np; j++) {
    const double mean = meas[j] / nt;
    const double var = nt > 1 ? (sd[j] - nt * mean * mean) / (nt - 1) : 0;
    meas[j] = mean;
    sd[j] = isnan(mean) ? (double)NAN : sqrt(var > 0 ? var : 0);
  }
  const double* act = pred->act[predMuscle(pred, M->muscle)];
  for (size_t j = 0; j < np; j++)
    pp[j] = act[j] * 100;
  asws_emgMetrics(pred->t, pp, meas, np, o->max_lag, M);
  if (M->nframes == 0) {
    const aswsEmgRec* r = &set->trial[0];
    return fail(err, ASW_ERR_RANGE, r->path,
                "channel '%s' against muscle '%s': no frame where every trial and the prediction "
                "overlap (the first trial covers %.3f..%.3f s, mapped from the prediction's "
                "%.3f..%.3f s)",
                show(M->channel).s, show(M->muscle).s, r->t[0], r->t[r->n - 1], tau[0],
                tau[np - 1]);
  }
  return ASW_OK;
}

// The options' own ranges (the rates of the recordings are checked with each one).
static aswStatus checkOptions(const aswsEmgOptions* o, aswError* err) {
  const int mx = ASWS_BUTTER_MAXORDER;
  if (o->input == ASWS_EMG_RAW) {
    if (!(o->band_lo > 0) || !(o->band_lo < o->band_hi) || !isfinite(o->band_hi)) {
      return fail(err, ASW_ERR_RANGE, "--bandpass", "%g,%g Hz: 0 < LO < HI", o->band_lo,
                  o->band_hi);
    }
    if (o->band_order < 1 || o->band_order > mx || o->env_order < 1 || o->env_order > mx) {
      return fail(err, ASW_ERR_RANGE, "--order", "%d and %d: filter orders are 1 to %d",
                  o->band_order, o->env_order, mx);
    }
    if (!(o->env_fc > 0) || !isfinite(o->env_fc)) {
      return fail(err, ASW_ERR_RANGE, "--envelope", "%g Hz: a cut-off above 0", o->env_fc);
    }
  }
  if (!(o->mvc_window > 0) || !isfinite(o->mvc_window)) {
    return fail(err, ASW_ERR_RANGE, "--mvc-window", "%g s: a window above 0", o->mvc_window);
  }
  if (!(o->onset > 0) || !(o->onset < 0.5)) {
    return fail(err, ASW_ERR_RANGE, "--onset", "%g: a fraction of the turn within 0..0.5",
                o->onset);
  }
  if (!(o->max_lag >= 0) || !isfinite(o->max_lag)) {
    return fail(err, ASW_ERR_RANGE, "--max-lag", "%g s: 0 or more", o->max_lag);
  }
  return ASW_OK;
}

aswStatus asws_emgCompare(const aswsEmgOptions* o, const aswsEmgSet* set, const aswsEmgPred* pred,
                          aswsEmgResult* res, aswError* err) {
  memset(res, 0, sizeof(*res));
  const char* src = pred->source ? pred->source : "the prediction";
  aswStatus st0 = checkOptions(o, err);
  if (st0 != ASW_OK) return st0;
  if (set->ntrial < 1 || set->ntrial > ASWS_EMG_MAXTRIAL) {
    return fail(err, ASW_ERR_RANGE, "--emg", "%d recordings: 1 to %d trials", set->ntrial,
                ASWS_EMG_MAXTRIAL);
  }
  if (pred->n < 3) return fail(err, ASW_ERR_RANGE, src, "%zu frames: at least 3", pred->n);
  const int normalized = o->input == ASWS_EMG_PERCENT || o->input == ASWS_EMG_FRACTION;
  if (normalized && (set->nmvc > 0 || set->nmvc_rec > 0)) {
    return fail(err, ASW_ERR_INVALID, "--mvc",
                "the EMG is already normalized (--input percent or fraction): no MVC is applied");
  }
  aswsEmgMap map[ASWS_EMG_MAXMAP];
  int nmap = 0;
  aswStatus st = buildMap(set, pred, map, &nmap, err);
  if (st != ASW_OK) return st;
  const size_t np = pred->n;
  res->n = np;
  res->nmap = nmap;
  res->ntrial = set->ntrial;
  res->t = malloc(sizeof(double) * np);
  res->pred = malloc(sizeof(double) * np * (size_t)nmap);
  res->meas = malloc(sizeof(double) * np * (size_t)nmap);
  res->sd = malloc(sizeof(double) * np * (size_t)nmap);
  double* tau = malloc(sizeof(double) * np * (size_t)set->ntrial);
  if (!res->t || !res->pred || !res->meas || !res->sd || !tau) {
    st = fail(err, ASW_ERR_NOMEM, src, "out of memory");
    goto done;
  }
  memcpy(res->t, pred->t, sizeof(double) * np);
  st = trialTimes(o, set, pred, res, tau, err);
  for (int k = 0; k < nmap && st == ASW_OK; k++) {
    memcpy(res->m[k].channel, map[k].channel, ASWS_EMG_NAME);
    memcpy(res->m[k].muscle, map[k].muscle, ASWS_EMG_NAME);
    st = compareOne(o, set, pred, tau, k, res, err);
  }
done:
  free(tau);
  if (st != ASW_OK) asws_emgFreeResult(res);
  return st;
}

//------------------------------------------------------------------------------------------------
// Outputs

// ",%.*g" or "," for NaN.
static void num(FILE* f, double v, int prec) {
  if (isnan(v) || isinf(v)) {
    fputc(',', f);
  } else {
    fprintf(f, ",%.*g", prec, v);
  }
}

static void field(FILE* f, const char* s, int first) {
  char q[4 * ASWS_EMG_NAME + 16];
  aswio_csvField(q, sizeof(q), s);
  fprintf(f, "%s%s", first ? "" : ",", q);
}

int asws_emgWriteMetrics(FILE* f, const aswsEmgResult* res) {
  fprintf(f,
          "channel,muscle,frames,mvc,mvc_source,peak_pred_pct,peak_meas_pct,peak_error_pct,"
          "t_peak_pred_s,t_peak_meas_s,lag_s,xcorr,rms_error_pct,r\n");
  for (int k = 0; k < res->nmap; k++) {
    const aswsEmgMetrics* m = &res->m[k];
    field(f, m->channel, 1);
    field(f, m->muscle, 0);
    fprintf(f, ",%d", m->nframes);
    num(f, m->mvc, 9);
    fprintf(f, ",%s", m->mvc_source == 0 ? "given" : m->mvc_source == 1 ? "recording" : "none");
    num(f, m->peak_pred, 6);
    num(f, m->peak_meas, 6);
    num(f, m->peak_error, 6);
    num(f, m->t_peak_pred, 9);
    num(f, m->t_peak_meas, 9);
    num(f, m->lag, 6);
    num(f, m->xcorr, 6);
    num(f, m->rms, 6);
    num(f, m->r, 6);
    fputc('\n', f);
  }
  return ferror(f) ? -1 : 0;
}

int asws_emgWriteSeries(FILE* f, const aswsEmgResult* res) {
  fputs("time_s", f);
  for (int k = 0; k < res->nmap; k++) {
    char col[3 * ASWS_EMG_NAME];
    snprintf(col, sizeof(col), "pred_%s_pct", res->m[k].muscle);
    field(f, col, 0);
    snprintf(col, sizeof(col), "emg_%s_pct", res->m[k].channel);
    field(f, col, 0);
    snprintf(col, sizeof(col), "emg_%s_sd_pct", res->m[k].channel);
    field(f, col, 0);
  }
  fputc('\n', f);
  for (size_t j = 0; j < res->n; j++) {
    fprintf(f, "%.6f", res->t[j]);
    for (int k = 0; k < res->nmap; k++) {
      num(f, res->pred[(size_t)k * res->n + j], 6);
      num(f, res->meas[(size_t)k * res->n + j], 6);
      num(f, res->sd[(size_t)k * res->n + j], 6);
    }
    fputc('\n', f);
  }
  return ferror(f) ? -1 : 0;
}

enum { kPlotW = 780, kPlotH = 330 };  // the size of one plot of reports/svg.c

// A number with dec decimals and a unit, or "n/a" when it is not a number.
static void fmtOr(char* out, size_t cap, double v, int dec, const char* unit) {
  if (isfinite(v)) {
    snprintf(out, cap, "%.*f%s", dec, v, unit);
  } else {
    snprintf(out, cap, "n/a");
  }
}

void asws_emgSvg(aswrBuf* b, const aswsEmgResult* res, const char* title) {
  const int H = kPlotH * (res->nmap > 0 ? res->nmap : 1);
  aswr_bufPrintf(b,
                 "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                 "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" viewBox=\"0 0 %d %d\" "
                 "width=\"%d\" height=\"%d\" font-family=\"sans-serif\"><title>",
                 kPlotW, H, kPlotW, H);
  aswr_bufEsc(b, title);
  aswr_bufPuts(b, "</title>\n");
  float* x = malloc(sizeof(float) * (res->n ? res->n : 1));
  float* yp = malloc(sizeof(float) * (res->n ? res->n : 1));
  float* ym = malloc(sizeof(float) * (res->n ? res->n : 1));
  if (!x || !yp || !ym) {
    b->oom = 1;
  } else {
    for (size_t j = 0; j < res->n; j++)
      x[j] = (float)res->t[j];
    for (int k = 0; k < res->nmap; k++) {
      const aswsEmgMetrics* m = &res->m[k];
      double top = 10;
      for (size_t j = 0; j < res->n; j++) {
        const double p = res->pred[(size_t)k * res->n + j], q = res->meas[(size_t)k * res->n + j];
        yp[j] = (float)p;
        ym[j] = (float)q;
        if (p > top) top = p;
        if (q > top) top = q;
      }
      char head[400], lp[200], lm[200], lag[32], r[32];
      fmtOr(lag, sizeof(lag), m->lag, 2, " s");
      fmtOr(r, sizeof(r), m->r, 2, "");
      snprintf(head, sizeof(head), "%s against EMG '%s': peak error %+.1f %% MVC, lag %s, r %s",
               m->muscle, m->channel, m->peak_error, lag, r);
      snprintf(lp, sizeof(lp), "predicted (%s)", m->muscle);
      snprintf(lm, sizeof(lm), "EMG, mean of %d (%s)", res->ntrial, m->channel);
      aswrAxes ax = {head, "time [s]", "activation [% MVC]", res->t[0], res->t[res->n - 1],
                     0,    top * 1.05, (double)NAN,          NULL};
      aswrSeries s[2] = {{lp, x, yp, (int)res->n}, {lm, x, ym, (int)res->n}};
      aswr_bufPrintf(b, "<g transform=\"translate(0 %d)\">", kPlotH * k);
      aswr_svgLines(b, &ax, s, 2);
      aswr_bufPuts(b, "</g>\n");
    }
  }
  free(x);
  free(yp);
  free(ym);
  aswr_bufPuts(b, "</svg>\n");
}
