// cmd_assess.c: `armsweep assess` — the verdict for one layout and one subject (or a few), as
// a short report with the assessment's fields and a signature block (docs/cli.md).
//
// The layout file is a study of one case per subject (nothing swept) with an optional
// `assessment:` section (person, vehicle, assessor, date, notes; docs/study-format.md). It runs
// as `armsweep run` runs it, into a run directory of its own (so that the verdict can be
// checked, replayed and resumed like any run), then `armsweep report --assess` writes the form.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "study.h"

const char cmd_assess_usage[] =
    "usage: armsweep assess LAYOUT.yaml -o REPORT [--format html|md|csv] [--run-dir DIR]\n"
    "                       [-j N]\n"
    "\n"
    "The verdict for one given layout (the car as it is, or as proposed) and one subject: the\n"
    "layout file is a study with one case per subject (no sweep) and, optionally, an\n"
    "'assessment:' section (person, vehicle, assessor, date YYYY-MM-DD, notes). Its case is run\n"
    "into a run directory (default REPORT.run/; an existing run of the same file is reused or\n"
    "completed) and the report written with the assessment's fields first and a signature\n"
    "block last. Exit 0 written (whatever the verdict), 1 bad file or options, 2 a file error.\n"
    "\n"
    "  -o, --output REPORT   the report (via REPORT.tmp)\n"
    "  --format F            html (default), md or csv\n"
    "  --run-dir DIR         where the case is run (default REPORT.run)\n"
    "  -j N                  threads (default: all cores)\n";

int cmd_assess(int argc, char** argv) {
  const char *layout = NULL, *out = NULL, *format = "html", *rundir = NULL, *threads = NULL;
  for (int i = 1; i < argc; i++) {
    const char* o = argv[i];
    const int has = i + 1 < argc;
    if ((strcmp(o, "-o") == 0 || strcmp(o, "--output") == 0) && has) {
      out = argv[++i];
    } else if (strcmp(o, "--format") == 0 && has) {
      format = argv[++i];
    } else if (strcmp(o, "--run-dir") == 0 && has) {
      rundir = argv[++i];
    } else if (strcmp(o, "-j") == 0 && has) {
      threads = argv[++i];
    } else if (o[0] == '-' && o[1]) {
      cli_error("assess: unknown option or missing value '%s' (see 'armsweep help assess')", o);
      return CLI_EXIT_USAGE;
    } else if (!layout) {
      layout = o;
    } else {
      cli_error("assess: one layout file only (got '%s' and '%s')", layout, o);
      return CLI_EXIT_USAGE;
    }
  }
  if (!layout || !out) {
    cli_error("assess: give a layout file and -o REPORT (see 'armsweep help assess')");
    return CLI_EXIT_USAGE;
  }
  // One layout: as many cases as subjects, nothing swept.
  aswsStudy s;
  aswError err;
  if (asws_loadStudy(&s, layout, cli_modelDir(), &err) != ASW_OK) {
    fprintf(stderr, "%s\n", err.msg);
    return err.code == ASW_ERR_IO ? CLI_EXIT_IO : CLI_EXIT_USAGE;
  }
  const long long ncases = (long long)s.ncases, nsub = s.nsubjects;
  asws_freeStudy(&s);
  if (ncases != nsub) {
    cli_error(
        "assess: '%s' has %lld cases for %lld subject%s: assess takes one layout (no swept "
        "parameter); sweep layouts with 'armsweep run' and 'armsweep report'",
        layout, ncases, nsub, nsub == 1 ? "" : "s");
    return CLI_EXIT_USAGE;
  }
  char dir[4096];
  if (snprintf(dir, sizeof(dir), "%s", rundir ? rundir : out) >= (int)sizeof(dir) - 5) {
    cli_error("assess: the run directory's name is too long");
    return CLI_EXIT_USAGE;
  }
  if (!rundir) strcat(dir, ".run");
  // The run, as `armsweep run LAYOUT -o DIR` (resumed or reused when DIR holds it already),
  // then the report; both through their commands, with argument vectors of their own
  // (getopt may permute them).
  const char* run_w[] = {"run", layout, "-o", dir, "--quiet", "-j", threads};
  const char* rep_w[] = {"report", dir, "-o", out, "--format", format, "--assess"};
  char buf[14][4096];
  char* run_argv[8] = {0};
  char* rep_argv[8] = {0};
  const int run_argc = threads ? 7 : 5;
  for (int i = 0; i < 7; i++) {
    if (i < run_argc && snprintf(buf[i], sizeof(buf[i]), "%s", run_w[i]) >= (int)sizeof(buf[i])) {
      cli_error("assess: an argument is too long");
      return CLI_EXIT_USAGE;
    }
    if (snprintf(buf[7 + i], sizeof(buf[7 + i]), "%s", rep_w[i]) >= (int)sizeof(buf[7 + i])) {
      cli_error("assess: an argument is too long");
      return CLI_EXIT_USAGE;
    }
    if (i < run_argc) run_argv[i] = buf[i];
    rep_argv[i] = buf[7 + i];
  }
  int rc = cmd_run(run_argc, run_argv);
  if (rc != CLI_EXIT_OK && rc != CLI_EXIT_FAILED) return rc;
  return cmd_report(7, rep_argv);
}
