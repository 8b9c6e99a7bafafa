// options.c: the option groups several commands share (cli.h).
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

int cli_parseChoice(const char* arg, const char* field, const char* const* names) {
  int n = 0;
  for (; names[n]; n++) {
    if (strcmp(arg, names[n]) == 0) return n;
  }
  char list[256] = "";
  size_t len = 0;
  for (int i = 0; i < n && len < sizeof(list); i++) {
    len += (size_t)snprintf(list + len, sizeof(list) - len, "%s'%s'",
                            i == 0 ? "" : (i + 1 == n ? " or " : ", "), names[i]);
  }
  cli_error("%s: expected %s, got '%s'", field, list, arg);
  return -1;
}

int cli_badOption(const char* cmd, char** argv) {
  cli_error("%s: unknown or incomplete option '%s' (see 'armsweep help %s')", cmd, argv[optind - 1],
            cmd);
  return -1;
}

int cli_noArguments(const char* cmd, int argc, char** argv) {
  if (optind >= argc) return 0;
  cli_error("%s: unexpected argument '%s' (see 'armsweep help %s')", cmd, argv[optind], cmd);
  return -1;
}

int cli_outOpen(aswioOut* ao, FILE** out, const char* path, const char* const* inputs, int n,
                const char* cmd) {
  *out = stdout;
  if (!path) return CLI_EXIT_OK;
  char msg[4600];
  int rc = aswio_notInput(path, inputs, n, msg, sizeof(msg));
  if (rc == ASWIO_OK) rc = aswio_outOpen(ao, path, msg, sizeof(msg));
  if (rc != ASWIO_OK) {
    cli_error("%s: %s", cmd, msg);
    return rc == ASWIO_EBAD ? CLI_EXIT_USAGE : CLI_EXIT_IO;
  }
  *out = ao->f;
  return CLI_EXIT_OK;
}

int cli_outClose(aswioOut* ao, const char* path, int ok, const char* cmd) {
  if (!path) return fflush(stdout) == 0 ? CLI_EXIT_OK : CLI_EXIT_IO;
  if (!ok) {
    aswio_outAbort(ao);
    return CLI_EXIT_OK;
  }
  char msg[4600];
  if (aswio_outCommit(ao, msg, sizeof(msg)) != ASWIO_OK) {
    cli_error("%s: %s", cmd, msg);
    return CLI_EXIT_IO;
  }
  return CLI_EXIT_OK;
}

//------------------------------------------------------------------------------------------------
// Subject

int cli_subjectOption(CliSubject* s, int ch, const char* arg) {
  static const char* const kSides[] = {"right", "left", NULL};
  switch (ch) {
    case CLI_OPT_MODEL:
      s->model = arg;
      return 1;
    case CLI_OPT_SUBJECT:
      s->subject = arg;
      return 1;
    case CLI_OPT_STATURE:
      return cli_parseNum(arg, "--stature", &s->stature) ? -1 : 1;
    case CLI_OPT_MASS:
      return cli_parseNum(arg, "--mass", &s->mass) ? -1 : 1;
    case CLI_OPT_SIDE: {
      const int k = cli_parseChoice(arg, "--side", kSides);
      if (k < 0) return -1;
      s->side = k == 0 ? ASW_RIGHT : ASW_LEFT;
      s->side_given = 1;
      return 1;
    }
    default:
      return 0;
  }
}

int cli_subjectCheck(const CliSubject* s, const char* cmd) {
  if ((s->stature > 0) != (s->mass > 0)) {
    cli_error("%s: give both --stature and --mass, or neither", cmd);
    return -1;
  }
  if (s->subject && (s->model || s->stature > 0)) {
    cli_error(
        "%s: --subject gives the model and the body size; do not combine it with "
        "--model, --stature or --mass",
        cmd);
    return -1;
  }
  return 0;
}

int cli_subjectLoad(const CliSubject* s, const char* default_model, aswModel** out, char* name,
                    size_t name_cap, aswSide* side) {
  if (name_cap) name[0] = '\0';
  aswSide profile_side = ASW_RIGHT;
  const int rc = s->subject
                     ? cli_loadSubject(out, name, name_cap, &profile_side, s->subject)
                     : cli_loadModel(out, s->model ? s->model : default_model, s->stature, s->mass);
  if (side) *side = s->side_given || !s->subject ? s->side : profile_side;
  return rc;
}

void cli_subjectInputs(const CliSubject* s, const char* default_model, const char* inputs[2],
                       char* buf, size_t cap) {
  inputs[0] = s->subject ? NULL : cli_modelPath(buf, cap, s->model ? s->model : default_model);
  inputs[1] = s->subject;
}

//------------------------------------------------------------------------------------------------
// Joint-angle sweep

void cli_sweepInit(CliSweep* w) {
  memset(w, 0, sizeof(*w));
  w->step = 5;
  memcpy(w->pose, cli_anatBase, sizeof(w->pose));
}

int cli_sweepOpen(CliSweepRun* r, const CliSubject* subj, const char* default_model, int angle,
                  CliSweep* w, const char* out_path, const char* cmd) {
  memset(r, 0, sizeof(*r));
  int rc = cli_subjectLoad(subj, default_model, &r->model, r->subject, sizeof(r->subject), NULL);
  if (rc != CLI_EXIT_OK) return rc;
  if (r->model->nmus <= 0) {
    cli_error("%s: model '%s' has no muscles", cmd, r->model->source);
    rc = CLI_EXIT_USAGE;
  }
  if (rc == CLI_EXIT_OK) {
    r->nrow =
        cli_anatSweep(r->model, angle, &w->from, &w->to, w->have_from, w->have_to, w->step, cmd);
    if (r->nrow < 0) rc = CLI_EXIT_USAGE;
  }
  if (rc == CLI_EXIT_OK) {
    char mpath[4096];
    const char* inputs[2];
    cli_subjectInputs(subj, default_model, inputs, mpath, sizeof(mpath));
    rc = cli_outOpen(&r->ao, &r->out, out_path, inputs, 2, cmd);
  }
  if (rc != CLI_EXIT_OK) {
    free(r->model);
    r->model = NULL;
  }
  return rc;
}

int cli_sweepOption(CliSweep* w, int ch, const char* arg) {
  switch (ch) {
    case CLI_OPT_FROM:
      if (cli_parseAngleDeg(arg, "--from", &w->from)) return -1;
      w->have_from = 1;
      return 1;
    case CLI_OPT_TO:
      if (cli_parseAngleDeg(arg, "--to", &w->to)) return -1;
      w->have_to = 1;
      return 1;
    case CLI_OPT_STEP:
      if (cli_parseNum(arg, "--step", &w->step)) return -1;
      if (!(w->step > 0) || w->step > 360) {
        cli_error("--step = %g deg out of range (must be > 0 and <= 360)", w->step);
        return -1;
      }
      return 1;
    case CLI_OPT_POSE:
      return cli_parseAnatPose(arg, w->pose) ? -1 : 1;
    default:
      return 0;
  }
}

void cli_sweepRow(const CliSweep* w, int angle, long r, long nrow, double deg[ASW_NANAT],
                  double u[ASW_NANAT]) {
  memcpy(deg, w->pose, sizeof(w->pose));
  deg[angle] = cli_sweepValue(w->from, w->to, w->step, r, nrow);
  cli_anatToRad(u, deg);
}
