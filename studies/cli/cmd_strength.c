// cmd_strength.c: `armsweep strength` — maximal isometric joint torque over a joint-angle sweep.
//
// For a joint action (shoulder flexion, elbow extension, ...) and a swept anatomical angle, at
// each angle of the sweep: the largest moment the muscles can produce in the action's sense
// with every activation in [0, 1], gravity off, at zero velocity (asw_jointStrength,
// docs/strength.md), the activations that produce it and the muscles that limit it. The
// joints given by --balance must be held by the muscles themselves; the others are held by the
// fixture (the dynamometer's straps and pads).
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armsweep_io.h"
#include "cli.h"

const char cmd_strength_usage[] =
    "usage: armsweep strength --action ACTION [--sweep KEY] [--from DEG] [--to DEG]\n"
    "                         [--step DEG] [--pose KEY=DEG[,KEY=DEG...]] [--balance JOINTS]\n"
    "                         [--model NAME|FILE] [--subject NAME|FILE]\n"
    "                         [--stature M --mass KG] [-o OUT.csv]\n"
    "\n"
    "Maximal isometric joint torque of a joint action over a sweep of one anatomical angle,\n"
    "from a base posture, gravity off, every activation in [0, 1] (docs/strength.md), with the\n"
    "muscles that limit it, as CSV.\n"
    "\n"
    "  --action ACTION       shoulder_flexion, shoulder_extension, shoulder_abduction,\n"
    "                        shoulder_adduction, shoulder_internal_rotation,\n"
    "                        shoulder_external_rotation, elbow_flexion, elbow_extension,\n"
    "                        pronation, supination, wrist_flexion, wrist_extension,\n"
    "                        wrist_radial_deviation, wrist_ulnar_deviation\n"
    "  --sweep KEY           the swept angle (keys as for --pose; default: the action's own)\n"
    "  --from DEG --to DEG   sweep range (default: the model's Table 1 range of that angle)\n"
    "  --step DEG            step, > 0 (default 5)\n"
    "  --pose KEY=DEG,...    base posture; keys elbow (flexion), pronation (from full\n"
    "                        supination), wrist-flexion, wrist-deviation (ulnar +),\n"
    "                        shoulder-flexion, shoulder-abduction, shoulder-rotation\n"
    "                        (external +); default: arm hanging, elbow=90, pronation=90,\n"
    "                        wrist neutral\n"
    "  --balance JOINTS      joints the muscles must hold themselves: a comma list of\n"
    "                        shoulder, elbow, forearm, wrist, or none (default) or all; the\n"
    "                        others are held by the fixture\n"
    "  --model NAME|FILE     model file, or a shipped model name (default: corrected)\n"
    "  --subject NAME|FILE   a subject profile (a shipped profile name or a profile file,\n"
    "                        docs/profiles.md): its model, size and strength factors\n"
    "  --stature M --mass KG scale the model to a subject first (both or neither)\n"
    "  -o, --output FILE     CSV file (written to FILE.tmp, then renamed); default stdout\n"
    "\n"
    "Columns: <swept angle>_deg, torque_Nm, passive_Nm, status, limiting (the muscles at\n"
    "activation 1 that add to the torque, ';'-separated), then act_<muscle> and\n"
    "moment_<muscle>_Nm for every muscle.\n";

typedef struct {
  CliSubject subj;
  int action, sweep;
  CliSweep sw;
  unsigned balance;
  const char* out;
} StrArgs;

static const char* const kBalanceNames[4] = {"shoulder", "elbow", "forearm", "wrist"};

static int parseBalance(const char* s, unsigned* mask) {
  *mask = 0;
  if (strcmp(s, "none") == 0) return 0;
  if (strcmp(s, "all") == 0) {
    *mask = 15;
    return 0;
  }
  const char* p = s;
  while (*p) {
    size_t n = strcspn(p, ",");
    int k = -1;
    for (int j = 0; j < 4; j++) {
      if (strlen(kBalanceNames[j]) == n && strncmp(kBalanceNames[j], p, n) == 0) k = j;
    }
    if (k < 0) {
      cli_error(
          "--balance: unknown joint '%.*s' (joints: shoulder, elbow, forearm, wrist; or "
          "none, all)",
          (int)n, p);
      return -1;
    }
    *mask |= 1u << k;
    p += n;
    if (*p == ',') {
      p++;
      if (*p == '\0') {
        cli_error("--balance: trailing ',' in '%s'", s);
        return -1;
      }
    }
  }
  return 0;
}

static void listActions(char* buf, size_t cap) {
  buf[0] = '\0';
  for (int a = 0; a < ASW_NACTION; a++) {
    strncat(buf, asw_actionName(a), cap - strlen(buf) - 1);
    if (a + 1 < ASW_NACTION) strncat(buf, ", ", cap - strlen(buf) - 1);
  }
}

static int parseArgs(int argc, char** argv, StrArgs* a) {
  static const struct option opts[] = {CLI_MODEL_OPTIONS,
                                       CLI_SWEEP_OPTIONS,
                                       {"action", required_argument, 0, 'a'},
                                       {"sweep", required_argument, 0, 'w'},
                                       {"balance", required_argument, 0, 'b'},
                                       {"output", required_argument, 0, 'o'},
                                       {0, 0, 0, 0}};
  memset(a, 0, sizeof(*a));
  a->action = -1;
  a->sweep = -1;
  cli_sweepInit(&a->sw);
  optind = 1;
  opterr = 0;
  int ch;
  char names[512];
  while ((ch = getopt_long(argc, argv, "o:", opts, NULL)) != -1) {
    int took = cli_subjectOption(&a->subj, ch, optarg);
    if (took == 0) took = cli_sweepOption(&a->sw, ch, optarg);
    if (took < 0) return -1;
    if (took) continue;
    switch (ch) {
      case 'a':
        a->action = asw_actionIndex(optarg);
        if (a->action < 0) {
          listActions(names, sizeof(names));
          cli_error("--action: expected one of %s, got '%s'", names, optarg);
          return -1;
        }
        break;
      case 'w':
        a->sweep = cli_anatIndex(optarg, strlen(optarg));
        if (a->sweep < 0) {
          cli_anatList(names, sizeof(names));
          cli_error("--sweep: expected one of %s, got '%s'", names, optarg);
          return -1;
        }
        break;
      case 'b':
        if (parseBalance(optarg, &a->balance)) return -1;
        break;
      case 'o':
        a->out = optarg;
        break;
      default:
        return cli_badOption("strength", argv);
    }
  }
  if (cli_noArguments("strength", argc, argv)) return -1;
  if (a->action < 0) {
    listActions(names, sizeof(names));
    cli_error("strength: --action is required (one of %s)", names);
    return -1;
  }
  if (cli_subjectCheck(&a->subj, "strength")) return -1;
  if (a->sweep < 0) a->sweep = asw_actionAngle(a->action, NULL);
  return 0;
}

int cmd_strength(int argc, char** argv) {
  StrArgs a;
  if (parseArgs(argc, argv, &a)) return CLI_EXIT_USAGE;

  CliSweep* w = &a.sw;
  CliSweepRun sr;
  const int orc = cli_sweepOpen(&sr, &a.subj, "corrected", a.sweep, w, a.out, "strength");
  if (orc != CLI_EXIT_OK) return orc;
  aswModel* model = sr.model;
  const char* subject_name = sr.subject;
  FILE* out = sr.out;
  const int n = model->nmus;
  fprintf(out, "%s,torque_Nm,passive_Nm,status,limiting", cli_anatColumns[a.sweep]);
  for (int i = 0; i < n; i++)
    cli_csvColumn(out, "act_", model->mus[i].name, "");
  for (int i = 0; i < n; i++)
    cli_csvColumn(out, "moment_", model->mus[i].name, "_Nm");
  fputc('\n', out);

  double best = -HUGE_VAL, best_at = 0;
  uint32_t best_lim = 0;
  long infeasible = 0;
  int rc = CLI_EXIT_OK;
  for (long r = 0; r < sr.nrow; r++) {
    double deg[ASW_NANAT], u[ASW_NANAT];
    cli_sweepRow(w, a.sweep, r, sr.nrow, deg, u);
    aswStrength st;
    if (asw_jointStrength(model, u, a.action, a.balance, &st) != ASW_OK) {
      cli_error("strength: internal error at %s = %g deg", cli_anatColumns[a.sweep], deg[a.sweep]);
      rc = CLI_EXIT_INTERNAL;
      break;
    }
    if (st.status != 0) infeasible++;
    fprintf(out, "%.10g,%.6f,%.6f,%s,", deg[a.sweep] + 0.0, st.torque + 0.0, st.passive + 0.0,
            st.status == 0 ? "optimal" : "cannot balance");
    // The limiting muscles, ';'-separated, as one CSV field (names come from the model file).
    char lim[ASW_MAXMUS * (sizeof(model->mus[0].name) + 1) + 1], field[2 * sizeof(lim) + 4];
    size_t len = 0;
    lim[0] = '\0';
    for (int i = 0; i < n; i++) {
      if (!(st.limiting & (1u << i))) continue;
      len += (size_t)snprintf(lim + len, sizeof(lim) - len, "%s%s", len ? ";" : "",
                              model->mus[i].name);
    }
    aswio_csvField(field, sizeof(field), lim);
    fputs(field, out);
    for (int i = 0; i < n; i++)
      fprintf(out, ",%.6f", st.act[i] + 0.0);
    for (int i = 0; i < n; i++)
      fprintf(out, ",%.6f", st.moment[i] + 0.0);
    fputc('\n', out);
    if (st.status == 0 && st.torque > best) {
      best = st.torque;
      best_at = deg[a.sweep];
      best_lim = st.limiting;
    }
  }

  FILE* sum = a.out ? stdout : stderr;
  const int crc = cli_outClose(&sr.ao, a.out, rc == CLI_EXIT_OK, "strength");
  if (rc == CLI_EXIT_OK) rc = crc;
  if (rc == CLI_EXIT_OK) {
    fprintf(sum, "strength: %s%s%smodel '%s', %s over %s %g..%g deg (%ld angles)\n",
            subject_name[0] ? "subject '" : "", subject_name, subject_name[0] ? "', " : "",
            model->name, asw_actionName(a.action), cli_anatColumns[a.sweep], w->from, w->to,
            sr.nrow);
    if (best > -HUGE_VAL) {
      fprintf(sum, "  largest %.2f N m at %g deg; limited by", best, best_at);
      for (int i = 0; i < n; i++) {
        if (best_lim & (1u << i)) fprintf(sum, " %s", model->mus[i].name);
      }
      fputc('\n', sum);
    }
    if (infeasible) {
      fprintf(sum,
              "  %ld angles where no activations in [0, 1] hold the balanced joints (torque 0)\n",
              infeasible);
    }
    if (a.out) fprintf(sum, "  wrote %s\n", a.out);
  }
  free(model);
  return rc;
}
