// cmd_emg.c: `armsweep emg` — predicted activations against processed surface EMG
// (docs/emg.md). The command reads the files and the options, calls the library
// (reports/emg.h: the processing, the averaging and the metrics all live there) and writes
// its outputs. The prediction is a case CSV (--pred) or the case of the case options, solved
// here through the pipeline every command runs (studies/case.h); either way it is handed over
// as arrays (aswsEmgPred).
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armsweep_io.h"
#include "cli.h"
#include "emg.h"
#include "study.h"

const char cmd_emg_usage[] =
    "usage: armsweep emg --emg FILE [--emg FILE ...]\n"
    "                    [--pred CASE.csv | --run OUT --case N | CASE OPTIONS]\n"
    "                    [--map CHANNEL=MUSCLE ...]\n"
    "                    [-o METRICS.csv] [--svg PLOT.svg] [--series SERIES.csv]\n"
    "                    [--input raw|envelope|percent|fraction]\n"
    "                    [--mvc CHANNEL=VALUE ...] [--mvc-file FILE ...] [processing options]\n"
    "\n"
    "Compares the activations of a case (the CSV of 'armsweep case -o', or the case of the case\n"
    "options below, solved as 'armsweep case' solves it) with surface EMG\n"
    "recorded while a subject turned the wheel (docs/emg.md): each --emg FILE is one trial,\n"
    "processed, normalized to MVC, mapped onto the case's frames through the progress of the\n"
    "steering angle, and the trials averaged; then per muscle the peak error (predicted minus\n"
    "measured peak, in % MVC, as the paper reports it), the peak times, the lag by\n"
    "cross-correlation, the RMS error and the correlation coefficient.\n"
    "\n"
    "  --emg FILE            a trial: CSV (time_s, then one column per channel; .csv, .tsv,\n"
    "                        .txt) or a file of an EMG system (EDF, BDF, GDF, ... through\n"
    "                        libbiosig); repeat for repeated trials (up to 32)\n"
    "  --pred CASE.csv       the prediction: time_s, theta_deg and act_<muscle> columns;\n"
    "                        without it, the case of the case options (all of 'armsweep help\n"
    "                        case' but -o and --yes; default: the default case)\n"
    "  --run OUT --case N    the prediction: case N of the run in OUT, from its own study\n"
    "  --map CHANNEL=MUSCLE  compare EMG channel CHANNEL with muscle MUSCLE (repeatable); "
    "default:\n"
    "                        every channel named like a muscle of the prediction\n"
    "  --input KIND          raw (default: band-pass, rectify, envelope, normalize by MVC),\n"
    "                        envelope (already rectified and smoothed: normalize by MVC),\n"
    "                        percent or fraction (processed and normalized to MVC already)\n"
    "  --mvc CHANNEL=VALUE   the channel's MVC envelope amplitude, in the recording's unit\n"
    "  --mvc-file FILE       an MVC recording (raw or envelope as --input): a channel's MVC is\n"
    "                        the peak of its envelope's moving average (repeatable; the largest\n"
    "                        over the files with that channel)\n"
    "  --bandpass LO,HI      band-pass cut-offs [Hz] of raw EMG (default 20,450)\n"
    "  --order N             Butterworth order of the band-pass edges (default 2)\n"
    "  --envelope HZ         envelope low-pass cut-off [Hz] (default 6)\n"
    "  --envelope-order N    its Butterworth order (default 2)\n"
    "  --mvc-window S        moving window of the MVC peak [s] (default 0.5)\n"
    "  --angle CHANNEL       the trials' steering-angle channel [deg] (default angle_deg; without\n"
    "                        it the trials are aligned by time from their first sample)\n"
    "  --onset F             angle progress of movement onset, 1 - F of its end (default 0.02)\n"
    "  --max-lag S           lags searched by the cross-correlation, +- S [s] (default 1)\n"
    "  -o, --output FILE     the metrics as CSV (via FILE.tmp, renamed when complete)\n"
    "  --svg FILE            predicted against measured over time, one plot per muscle\n"
    "  --series FILE         the compared series per frame as CSV\n"
    "\n"
    "Every filter is Butterworth, run forward and backward (zero phase); cut-offs are the -3 dB\n"
    "points of that zero-phase response. Exit 0 done, 1 bad options or input (the message names\n"
    "the file, line and column or channel; nothing is written), 2 a file cannot be read or\n"
    "written.\n";

typedef struct {
  const char* emg[ASWS_EMG_MAXTRIAL];
  int nemg;
  const char* mvcfile[ASWS_EMG_MAXMVC];
  int nmvcfile;
  const char* pred;
  const char* out[3];  // -o, --svg, --series
  aswsEmgMap map[ASWS_EMG_MAXMAP];
  int nmap;
  aswsEmgMvcValue mvc[ASWS_EMG_MAXMAP];
  int nmvc;
  aswsEmgOptions o;
  CliCaseOptions co;  // the case of the prediction when there is no --pred
  int case_given;     // some case option was given
  const char* run;    // --run OUT --case N: the prediction is that case of a run
  long index;
  int have_index;
} EmgArgs;

// "NAME=VALUE" split at the last '=' (channel names may hold one) into name and value.
static int splitPair(const char* s, const char* opt, char* name, const char** value) {
  const char* eq = strrchr(s, '=');
  if (!eq || eq == s || eq[1] == '\0' || (size_t)(eq - s) >= ASWS_EMG_NAME) {
    cli_error("%s: expected CHANNEL=%s with a channel name of 1 to %d characters, got '%s'", opt,
              strcmp(opt, "--map") == 0 ? "MUSCLE" : "VALUE", ASWS_EMG_NAME - 1, s);
    return -1;
  }
  memcpy(name, s, (size_t)(eq - s));
  name[eq - s] = '\0';
  *value = eq + 1;
  return 0;
}

static int parseOrder(const char* s, const char* opt, int* v) {
  long n;
  if (cli_parseCount(s, opt, 1, 8, &n)) return -1;
  *v = (int)n;
  return 0;
}

static int parseArgs(int argc, char** argv, EmgArgs* a) {
  static const struct option opts[] = {CLI_CASE_OPTIONS,
                                       {"emg", required_argument, 0, 'e'},
                                       {"pred", required_argument, 0, 'p'},
                                       {"map", required_argument, 0, 'm'},
                                       {"output", required_argument, 0, 'o'},
                                       {"svg", required_argument, 0, 'g'},
                                       {"series", required_argument, 0, 'r'},
                                       {"input", required_argument, 0, 'i'},
                                       {"mvc", required_argument, 0, 'v'},
                                       {"mvc-file", required_argument, 0, 'f'},
                                       {"bandpass", required_argument, 0, 'b'},
                                       {"order", required_argument, 0, 'n'},
                                       {"envelope", required_argument, 0, 'E'},
                                       {"envelope-order", required_argument, 0, 'N'},
                                       {"mvc-window", required_argument, 0, 'w'},
                                       {"angle", required_argument, 0, 'a'},
                                       {"onset", required_argument, 0, 's'},
                                       {"max-lag", required_argument, 0, 'l'},
                                       {"run", required_argument, 0, 'R'},
                                       {"case", required_argument, 0, 'C'},
                                       {0, 0, 0, 0}};
  memset(a, 0, sizeof(*a));
  asws_emgDefaultOptions(&a->o);
  cli_caseInit(&a->co);
  optind = 1;
  opterr = 0;
  int ch;
  while ((ch = getopt_long(argc, argv, "o:", opts, NULL)) != -1) {
    const char* val = NULL;
    char name[ASWS_EMG_NAME];
    const int took = cli_caseOption(&a->co, ch, optarg);
    if (took < 0) return -1;
    if (took) {
      a->case_given = 1;
      continue;
    }
    switch (ch) {
      case 'e':
        if (a->nemg == ASWS_EMG_MAXTRIAL)
          return cli_error("--emg: at most %d trials", ASWS_EMG_MAXTRIAL), -1;
        a->emg[a->nemg++] = optarg;
        break;
      case 'f':
        if (a->nmvcfile == ASWS_EMG_MAXMVC)
          return cli_error("--mvc-file: at most %d files", ASWS_EMG_MAXMVC), -1;
        a->mvcfile[a->nmvcfile++] = optarg;
        break;
      case 'p':
        a->pred = optarg;
        break;
      case 'o':
        a->out[0] = optarg;
        break;
      case 'g':
        a->out[1] = optarg;
        break;
      case 'r':
        a->out[2] = optarg;
        break;
      case 'm':
        if (a->nmap == ASWS_EMG_MAXMAP)
          return cli_error("--map: at most %d pairs", ASWS_EMG_MAXMAP), -1;
        if (splitPair(optarg, "--map", name, &val)) return -1;
        if (strlen(val) >= ASWS_EMG_NAME)
          return cli_error("--map: muscle name too long: '%s'", val), -1;
        snprintf(a->map[a->nmap].channel, ASWS_EMG_NAME, "%s", name);
        snprintf(a->map[a->nmap++].muscle, ASWS_EMG_NAME, "%s", val);
        break;
      case 'v':
        if (a->nmvc == ASWS_EMG_MAXMAP)
          return cli_error("--mvc: at most %d values", ASWS_EMG_MAXMAP), -1;
        if (splitPair(optarg, "--mvc", name, &val)) return -1;
        if (cli_parseNum(val, "--mvc", &a->mvc[a->nmvc].value)) return -1;
        snprintf(a->mvc[a->nmvc++].channel, ASWS_EMG_NAME, "%s", name);
        break;
      case 'i': {
        static const char* const kInput[] = {"raw", "envelope", "percent", "fraction"};
        int k = 0;
        while (k < 4 && strcmp(optarg, kInput[k]) != 0)
          k++;
        if (k == 4)
          return cli_error("--input: raw, envelope, percent or fraction, got '%s'", optarg), -1;
        a->o.input = (aswsEmgInput)k;
        break;
      }
      case 'b': {
        double v[3];
        char buf[128];
        snprintf(buf, sizeof(buf), "%s,0", optarg);
        if (strlen(optarg) > 100 || cli_parseVec3(buf, v)) {
          return cli_error("--bandpass: expected LO,HI in Hz, got '%s'", optarg), -1;
        }
        a->o.band_lo = v[0];
        a->o.band_hi = v[1];
        break;
      }
      case 'n':
        if (parseOrder(optarg, "--order", &a->o.band_order)) return -1;
        break;
      case 'N':
        if (parseOrder(optarg, "--envelope-order", &a->o.env_order)) return -1;
        break;
      case 'E':
        if (cli_parseNum(optarg, "--envelope", &a->o.env_fc)) return -1;
        break;
      case 'w':
        if (cli_parseNum(optarg, "--mvc-window", &a->o.mvc_window)) return -1;
        break;
      case 's':
        if (cli_parseNum(optarg, "--onset", &a->o.onset)) return -1;
        break;
      case 'l':
        if (cli_parseNum(optarg, "--max-lag", &a->o.max_lag)) return -1;
        break;
      case 'R':
        a->run = optarg;
        break;
      case 'C':
        if (cli_parseCount(optarg, "--case", 0, 2147483647L, &a->index)) return -1;
        a->have_index = 1;
        break;
      case 'a':
        if (strlen(optarg) >= ASWS_EMG_NAME) return cli_error("--angle: channel name too long"), -1;
        snprintf(a->o.angle, sizeof(a->o.angle), "%s", optarg);
        a->o.angle_given = 1;
        break;
      default:
        cli_error("emg: unknown or incomplete option '%s' (see 'armsweep help emg')",
                  argv[optind - 1]);
        return -1;
    }
  }
  if (optind < argc) return cli_error("emg: unexpected argument '%s'", argv[optind]), -1;
  if (a->nemg == 0) {
    return cli_error("emg: give the EMG (--emg FILE); see 'armsweep help emg'"), -1;
  }
  if (!a->run != !a->have_index) {
    return cli_error("emg: --run OUT and --case N go together (see 'armsweep help emg')"), -1;
  }
  if ((a->pred != NULL) + a->case_given + (a->run != NULL) > 1) {
    return cli_error(
               "emg: the prediction is one of --pred CASE.csv, --run OUT --case N or the "
               "case of the case options"),
           -1;
  }
  if (!a->pred && !a->run && cli_caseCheck(&a->co, "emg")) return -1;
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < i; j++) {
      if (a->out[i] && a->out[j] && strcmp(a->out[i], a->out[j]) == 0) {
        return cli_error("emg: '%s' given for two outputs", a->out[i]), -1;
      }
    }
  }
  return 0;
}

static int exitOf(aswStatus st) {
  return st == ASW_ERR_IO ? CLI_EXIT_IO : st == ASW_ERR_NOMEM ? CLI_EXIT_INTERNAL : CLI_EXIT_USAGE;
}

static void printSummary(const EmgArgs* a, const aswsEmgRec* trial, const aswsEmgResult* res) {
  static const char* const kInput[] = {"raw", "envelope", "% MVC", "fraction of MVC"};
  const aswsEmgOptions* o = &a->o;
  char src[1200];
  if (a->run) {
    snprintf(src, sizeof(src), "of the case of the run: case %ld of %s", a->index, a->run);
  } else {
    snprintf(src, sizeof(src), "%s", a->pred ? a->pred : "of the case options");
  }
  printf("emg: %d trial%s (%s %s, %.6g Hz), prediction %s (%zu frames)\n", res->ntrial,
         res->ntrial > 1 ? "s" : "", trial[0].format, kInput[o->input], trial[0].fs, src, res->n);
  if (o->input == ASWS_EMG_RAW) {
    printf(
        "  processing: band-pass %g-%g Hz (Butterworth %d), full-wave rectification, envelope "
        "%g Hz (Butterworth %d), all zero phase\n",
        o->band_lo, o->band_hi, o->band_order, o->env_fc, o->env_order);
  }
  if (res->align == ASWS_EMG_ALIGN_ANGLE) {
    printf("  aligned on the steering angle '%s': prediction's movement %.3f..%.3f s; trials'",
           o->angle, res->pred_move[0], res->pred_move[1]);
    for (int i = 0; i < res->ntrial; i++) {
      printf(" %.3f", res->trial_move[i][1] - res->trial_move[i][0]);
    }
    printf(" s long\n");
  } else {
    printf("  aligned by time from each recording's first sample (no channel '%s')\n", o->angle);
  }
  printf("  %-24s %-14s %6s %8s %8s %8s %8s %8s %7s %7s %6s\n", "muscle", "channel", "frames",
         "pred[%]", "EMG[%]", "err[%]", "t_pred", "t_EMG", "lag[s]", "RMS[%]", "r");
  for (int k = 0; k < res->nmap; k++) {
    const aswsEmgMetrics* m = &res->m[k];
    // A flat series has no lag and no r: "n/a", not a number.
    char lag[16] = "n/a", r[16] = "n/a";
    if (!isnan(m->lag)) snprintf(lag, sizeof(lag), "%.3f", m->lag);
    if (!isnan(m->r)) snprintf(r, sizeof(r), "%.3f", m->r);
    printf("  %-24.24s %-14.14s %6d %8.2f %8.2f %+8.2f %8.3f %8.3f %7s %7.2f %6s\n", m->muscle,
           m->channel, m->nframes, m->peak_pred, m->peak_meas, m->peak_error, m->t_peak_pred,
           m->t_peak_meas, lag, m->rms, r);
  }
  printf(
      "  (the paper: peak errors 5 %% biceps, 10 %% triceps, 7 %% flexor carpi ulnaris; "
      "docs/emg.md)\n");
}

// The outputs, each through NAME.tmp; all are written before any is published.
static int writeOutputs(const EmgArgs* a, const aswsEmgResult* res) {
  const char* inputs[ASWS_EMG_MAXTRIAL + ASWS_EMG_MAXMVC + 4 + 2 * CLI_MAX_MESHES];
  char mpath[4096];
  int nin = a->pred ? 0 : cli_caseInputs(&a->co, inputs, mpath, sizeof(mpath));
  for (int i = 0; i < a->nemg; i++)
    inputs[nin++] = a->emg[i];
  for (int i = 0; i < a->nmvcfile; i++)
    inputs[nin++] = a->mvcfile[i];
  inputs[nin++] = a->pred;
  char msg[4600];
  aswioOut out[3];
  int open[3] = {0, 0, 0}, rc = CLI_EXIT_OK;
  for (int i = 0; i < 3 && rc == CLI_EXIT_OK; i++) {
    if (!a->out[i]) continue;
    int io = aswio_notInput(a->out[i], inputs, nin, msg, sizeof(msg));
    if (io == ASWIO_OK) io = aswio_outOpen(&out[i], a->out[i], msg, sizeof(msg));
    if (io != ASWIO_OK) {
      cli_error("emg: %s", msg);
      rc = io == ASWIO_EBAD ? CLI_EXIT_USAGE : CLI_EXIT_IO;
      break;
    }
    open[i] = 1;
    int w = 0;
    if (i == 0) w = asws_emgWriteMetrics(out[i].f, res);
    if (i == 2) w = asws_emgWriteSeries(out[i].f, res);
    if (i == 1) {
      aswrBuf b = {0};
      asws_emgSvg(&b, res, "armsweep emg: predicted activations against EMG");
      if (b.oom || fwrite(b.s, 1, b.len, out[i].f) != b.len) w = -1;
      aswr_bufFree(&b);
    }
    if (w != 0) {
      cli_error("emg: writing '%s' failed", out[i].tmp);
      rc = CLI_EXIT_IO;
    }
  }
  for (int i = 0; i < 3; i++) {
    if (!open[i]) continue;
    if (rc != CLI_EXIT_OK) {
      aswio_outAbort(&out[i]);
    } else if (aswio_outCommit(&out[i], msg, sizeof(msg)) != ASWIO_OK) {
      cli_error("emg: %s", msg);
      rc = CLI_EXIT_IO;
    } else {
      printf("wrote %s\n", a->out[i]);
    }
  }
  return rc;
}

// The prediction of the case options: every frame's time, angle and activations (NaN on the
// frames that were not solved), collected by the observer of asws_solveCase.
typedef struct {
  size_t n;
  double *t, *theta, *act;  // act: [muscle][frame]
  int nmus;
} CasePred;

static int collectFrame(void* user, int i, const aswFrame* fr, const double* clear, int hit) {
  (void)clear;
  (void)hit;
  CasePred* p = user;
  p->t[i] = fr->t;
  p->theta[i] = fr->theta;
  const int solved = fr->status <= ASW_FRAME_OVER_CAPACITY && fr->nmus > 0;
  for (int k = 0; k < p->nmus; k++)
    p->act[(size_t)k * p->n + (size_t)i] = solved ? fr->act[k] : (double)NAN;
  return 0;
}

static void casePredFree(CasePred* p) {
  free(p->t);
  free(p->theta);
  free(p->act);
}

// Solve the case of the options into p and point pred at it. CLI_EXIT_OK or the exit code
// after the message.
// With a->run: case a->index of that run (rp holds its study until the end).
static int solveCasePred(const EmgArgs* a, CliCase* k, aswsReplay* rp, CasePred* p,
                         aswsEmgPred* pred) {
  memset(p, 0, sizeof(*p));
  if (a->run) {
    aswError rerr;
    const aswStatus rs = asws_replayOpen(rp, a->run, a->index, cli_modelDir(), &rerr);
    if (rs != ASW_OK) {
      cli_error("emg: %s", rerr.msg);
      return rs == ASW_ERR_IO ? CLI_EXIT_IO : CLI_EXIT_USAGE;
    }
    k->c = rp->c;
  } else {
    int rc = cli_caseOpen(k, &a->co, "emg");
    if (rc != CLI_EXIT_OK) return rc;
  }
  const aswsCase* c = &k->c;
  const aswModel* model = c->model;
  if (!c->solve_loads || model->nmus == 0 || model->nmus > ASWS_EMG_MAXMUS) {
    cli_error(
        "emg: the case has no activations to compare (--no-loads, or a model without "
        "muscles)");
    return CLI_EXIT_USAGE;
  }
  p->n = (size_t)c->nframes;
  p->nmus = model->nmus;
  p->t = malloc(sizeof(double) * p->n);
  p->theta = malloc(sizeof(double) * p->n);
  p->act = malloc(sizeof(double) * p->n * (size_t)p->nmus);
  aswData* d = asw_makeData(model);
  aswsCaseResult r;
  aswError err;
  aswStatus st = (p->t && p->theta && p->act && d)
                     ? asws_solveCase(c, d, &r, collectFrame, p, NULL, &err)
                     : ASW_ERR_NOMEM;
  asw_freeData(d);
  if (st != ASW_OK) {
    cli_error("emg: the case could not be solved: %s",
              st == ASW_ERR_NOMEM ? "out of memory" : err.msg);
    return CLI_EXIT_INTERNAL;
  }
  memset(pred, 0, sizeof(*pred));
  pred->source = a->run ? "the case of the run" : "the case of the options";
  pred->n = p->n;
  pred->t = p->t;
  pred->theta = p->theta;
  pred->nmus = p->nmus;
  for (int m = 0; m < p->nmus; m++) {
    pred->name[m] = model->mus[m].name;
    pred->act[m] = p->act + (size_t)m * p->n;
  }
  return CLI_EXIT_OK;
}

int cmd_emg(int argc, char** argv) {
  CliCase k;  // the case of the options (zeroed: closing an unopened one is a no-op)
  aswsReplay* rp = calloc(1, sizeof(aswsReplay));  // the case of a run (--run)
  CasePred cp;
  memset(&k, 0, sizeof(k));
  memset(&cp, 0, sizeof(cp));
  EmgArgs* a = calloc(1, sizeof(*a));  // zeroed: `done` reads a->run
  aswsEmgRec* rec = calloc(ASWS_EMG_MAXTRIAL + ASWS_EMG_MAXMVC, sizeof(*rec));
  aswsEmgCase* cs = calloc(1, sizeof(*cs));
  int rc = CLI_EXIT_INTERNAL, nread = 0;
  if (!a || !rec || !cs || !rp) goto done;
  rc = CLI_EXIT_USAGE;
  if (parseArgs(argc, argv, a)) goto done;
  aswError err;
  memset(&err, 0, sizeof(err));
  aswStatus st = ASW_OK;
  for (int i = 0; i < a->nemg + a->nmvcfile && st == ASW_OK; i++, nread++) {
    st = asws_emgRead(&rec[i], i < a->nemg ? a->emg[i] : a->mvcfile[i - a->nemg], &err);
  }
  aswsEmgPred pred;
  if (st == ASW_OK && a->pred) {
    st = asws_emgReadCase(cs, a->pred, &err);
    if (st == ASW_OK) asws_emgCasePred(cs, &pred);
  } else if (st == ASW_OK) {
    rc = solveCasePred(a, &k, rp, &cp, &pred);
    if (rc != CLI_EXIT_OK) goto done;
  }
  aswsEmgResult res;
  memset(&res, 0, sizeof(res));
  if (st == ASW_OK) {
    const aswsEmgSet set = {rec,    a->nemg, rec + a->nemg, a->nmvcfile,
                            a->mvc, a->nmvc, a->map,        a->nmap};
    st = asws_emgCompare(&a->o, &set, &pred, &res, &err);
  }
  if (st != ASW_OK) {
    fprintf(stderr, "%s\n", err.msg[0] ? err.msg : asw_strerror(st));
    rc = exitOf(st);
    goto done;
  }
  printSummary(a, rec, &res);
  rc = writeOutputs(a, &res);
  asws_emgFreeResult(&res);
done:
  casePredFree(&cp);
  if (a && a->run) {
    if (rp) asws_replayClose(rp);
  } else {
    cli_caseClose(&k);
  }
  free(rp);
  for (int i = 0; i < nread; i++)
    asws_emgFree(&rec[i]);
  if (cs) asws_emgFreeCase(cs);
  free(cs);
  free(rec);
  free(a);
  return rc;
}
