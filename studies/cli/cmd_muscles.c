// cmd_muscles.c: `armsweep muscles` — muscle lengths and moment arms over a joint-angle sweep.
//
// One joint angle is swept from a base posture while the others stay fixed; at each angle the
// command writes every muscle's normalized length l/l0 and its moment arm about the swept angle.
// Angles are anatomical (flexion, pronation, abduction ... positive), the engine's ASW_ANAT_*
// angles (asw_poseFromAnatomical, docs/muscles.md §4).
//
// The moment arm is r = -dl/du: positive when the muscle's pull increases u (a flexor for
// `elbow`). asw_muscleGeometry gives r_j = -dl/dx_j for the seven joint coordinates of aswPose;
// asw_poseFromAnatomical gives each angle's joint-coordinate direction dx/du, so
// r_u = sum_j r_j dx_j/du exactly (no differencing).
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armsweep_io.h"
#include "armsweep_units.h"
#include "cli.h"

const char cmd_muscles_usage[] =
    "usage: armsweep muscles --joint JOINT [--from DEG] [--to DEG] [--step DEG]\n"
    "                        [--model NAME|FILE | --subject NAME|FILE]\n"
    "                        [--pose KEY=DEG[,KEY=DEG...]] [-o OUT.csv]\n"
    "\n"
    "Sweeps one joint angle from a base posture and writes, per angle, every muscle's\n"
    "normalized length l/l0 and its moment arm about the swept angle [mm], as CSV.\n"
    "Angles are anatomical and in degrees; the moment arm is positive when the muscle's pull\n"
    "increases the swept angle (docs/muscles.md).\n"
    "\n"
    "  --joint JOINT         elbow (flexion), pronation (from full supination),\n"
    "                        wrist-flexion, wrist-deviation (ulnar +), shoulder-flexion,\n"
    "                        shoulder-abduction, shoulder-rotation (external +)\n"
    "  --from DEG --to DEG   sweep range (default: the model's Table 1 range of that angle)\n"
    "  --step DEG            step, > 0 (default 5)\n"
    "  --model NAME|FILE     model file, or a shipped model name (default: paper)\n"
    "  --subject NAME|FILE   a subject profile (docs/profiles.md): its model, size and\n"
    "                        strength; not with --model/--stature/--mass\n"
    "  --pose KEY=DEG,...    base posture, keys as for --joint (default: arm hanging,\n"
    "                        elbow=90, pronation=90, wrist neutral, i.e. shoulder angles 0)\n"
    "  --stature M --mass KG scale the model to a subject first (both or neither)\n"
    "  -o, --output FILE     CSV file (written to FILE.tmp, then renamed); default stdout\n"
    "\n"
    "Columns: <angle>_deg, then lnorm_<muscle> (l/l0) and arm_<muscle>_mm for every muscle.\n";

typedef struct {
  CliSubject subj;
  int joint;  // ASW_ANAT_* (the keys of --joint are the anatomical angles of studies/cli/anat.c)
  CliSweep sw;
  const char* out;
} MusArgs;

static int parseArgs(int argc, char** argv, MusArgs* a) {
  static const struct option opts[] = {CLI_MODEL_OPTIONS,
                                       CLI_SWEEP_OPTIONS,
                                       {"joint", required_argument, 0, 'j'},
                                       {"output", required_argument, 0, 'o'},
                                       {0, 0, 0, 0}};
  memset(a, 0, sizeof(*a));
  a->joint = -1;
  cli_sweepInit(&a->sw);
  optind = 1;
  opterr = 0;
  int ch;
  char names[200];
  cli_anatList(names, sizeof(names));
  while ((ch = getopt_long(argc, argv, "o:", opts, NULL)) != -1) {
    int took = cli_subjectOption(&a->subj, ch, optarg);
    if (took == 0) took = cli_sweepOption(&a->sw, ch, optarg);
    if (took < 0) return -1;
    if (took) continue;
    switch (ch) {
      case 'j':
        a->joint = cli_anatIndex(optarg, strlen(optarg));
        if (a->joint < 0) {
          cli_error("--joint: expected one of %s, got '%s'", names, optarg);
          return -1;
        }
        break;
      case 'o':
        a->out = optarg;
        break;
      default:
        return cli_badOption("muscles", argv);
    }
  }
  if (cli_noArguments("muscles", argc, argv)) return -1;
  if (a->joint < 0) {
    cli_error("muscles: --joint is required (one of %s)", names);
    return -1;
  }
  return cli_subjectCheck(&a->subj, "muscles");
}

int cmd_muscles(int argc, char** argv) {
  MusArgs a;
  if (parseArgs(argc, argv, &a)) return CLI_EXIT_USAGE;

  CliSweep* w = &a.sw;
  CliSweepRun sr;
  const int orc = cli_sweepOpen(&sr, &a.subj, "paper", a.joint, w, a.out, "muscles");
  if (orc != CLI_EXIT_OK) return orc;
  aswModel* model = sr.model;
  const char* subject = sr.subject;
  FILE* out = sr.out;

  fprintf(out, "%s", cli_anatColumns[a.joint]);
  for (int i = 0; i < model->nmus; i++)
    cli_csvColumn(out, "lnorm_", model->mus[i].name, "");
  for (int i = 0; i < model->nmus; i++)
    cli_csvColumn(out, "arm_", model->mus[i].name, "_mm");
  fputc('\n', out);
  double len[ASW_MAXMUS], arm[ASW_MAXMUS * ASW_NDOF];
  for (long r = 0; r < sr.nrow; r++) {
    double deg[ASW_NANAT], u[ASW_NANAT], dxdu[ASW_NANAT][ASW_NDOF];
    cli_sweepRow(w, a.joint, r, sr.nrow, deg, u);
    aswPose p;
    asw_poseFromAnatomical(&p, dxdu, u);
    asw_muscleGeometry(model, &p, len, arm);
    fprintf(out, "%.10g", deg[a.joint] + 0.0);
    for (int i = 0; i < model->nmus; i++)
      fprintf(out, ",%.9f", len[i] / model->mus[i].l0);
    for (int i = 0; i < model->nmus; i++) {
      // The arm about the swept angle: r_u = sum_j r_j dx_j/du (0.0 + : no "-0").
      double ru = 0.0;
      for (int j = 0; j < ASW_NDOF; j++)
        ru += arm[i * ASW_NDOF + j] * dxdu[a.joint][j];
      fprintf(out, ",%.4f", 0.0 + aswu_toMm(ru));
    }
    fputc('\n', out);
  }

  const int rc = cli_outClose(&sr.ao, a.out, 1, "muscles");
  if (rc == CLI_EXIT_OK && a.out) {
    printf("muscles: %s%s%smodel '%s', %d muscles, %s from %g to %g deg, %ld angles\n",
           subject[0] ? "subject '" : "", subject, subject[0] ? "', " : "", model->name,
           model->nmus, cli_anatColumns[a.joint], w->from, w->to, sr.nrow);
    printf("  wrote %s\n", a.out);
  }
  free(model);
  return rc;
}
