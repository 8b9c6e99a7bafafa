// anat.c: anatomical joint angles on the command line (`muscles`, `strength`).
//
// The keys name the engine's anatomical angles (armsweep.h ASW_ANAT_*, docs/muscles.md §4) in
// the order of that enum; values are degrees, converted to radians in one place
// (aswu_deg, engine/io/units.c) by cli_anatToRad.
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "armsweep_units.h"
#include "cli.h"

const char* const cli_anatKeys[ASW_NANAT] = {"elbow",
                                             "pronation",
                                             "wrist-flexion",
                                             "wrist-deviation",
                                             "shoulder-flexion",
                                             "shoulder-abduction",
                                             "shoulder-rotation"};

const char* const cli_anatColumns[ASW_NANAT] = {"elbow_flexion_deg",
                                                "pronation_deg",
                                                "wrist_flexion_deg",
                                                "wrist_ulnar_deviation_deg",
                                                "shoulder_flexion_deg",
                                                "shoulder_abduction_deg",
                                                "shoulder_external_rotation_deg"};

// Arm hanging (shoulder angles 0), elbow flexed 90, mid-pronation (90), wrist neutral.
const double cli_anatBase[ASW_NANAT] = {90, 90, 0, 0, 0, 0, 0};

int cli_anatIndex(const char* s, size_t n) {
  for (int j = 0; j < ASW_NANAT; j++) {
    if (strlen(cli_anatKeys[j]) == n && strncmp(cli_anatKeys[j], s, n) == 0) return j;
  }
  return -1;
}

void cli_anatList(char* buf, size_t cap) {
  buf[0] = '\0';
  for (int j = 0; j < ASW_NANAT; j++) {
    strncat(buf, cli_anatKeys[j], cap - strlen(buf) - 1);
    if (j + 1 < ASW_NANAT) strncat(buf, ", ", cap - strlen(buf) - 1);
  }
}

int cli_parseAngleDeg(const char* s, const char* field, double* v) {
  if (cli_parseNum(s, field, v)) return -1;
  if (!isfinite(*v) || fabs(*v) > 360) {
    cli_error("%s = %g deg out of range (must be within -360..360)", field, *v);
    return -1;
  }
  return 0;
}

int cli_parseAnatPose(const char* s, double pose_deg[ASW_NANAT]) {
  char names[200];
  cli_anatList(names, sizeof(names));
  const char* p = s;
  while (*p) {
    const char* eq = strchr(p, '=');
    const char* comma = strchr(p, ',');
    if (!eq || (comma && comma < eq)) {
      cli_error("--pose: expected KEY=DEG[,KEY=DEG...], got '%s'", s);
      return -1;
    }
    int j = cli_anatIndex(p, (size_t)(eq - p));
    if (j < 0) {
      cli_error("--pose: unknown key '%.*s' (keys: %s)", (int)(eq - p), p, names);
      return -1;
    }
    char* end;
    errno = 0;
    double v = strtod(eq + 1, &end);
    if (end == eq + 1 || (*end != ',' && *end != '\0') || errno == ERANGE || !isfinite(v)) {
      cli_error("--pose: %s: expected a number of degrees, got '%.*s'", cli_anatKeys[j],
                (int)strcspn(eq + 1, ","), eq + 1);
      return -1;
    }
    if (fabs(v) > 360) {
      cli_error("--pose: %s = %g deg out of range (must be within -360..360)", cli_anatKeys[j], v);
      return -1;
    }
    pose_deg[j] = v;
    p = *end == ',' ? end + 1 : end;
    if (*end == ',' && *p == '\0') {
      cli_error("--pose: trailing ',' in '%s'", s);
      return -1;
    }
  }
  return 0;
}

void cli_anatToRad(double u[ASW_NANAT], const double deg[ASW_NANAT]) {
  for (int j = 0; j < ASW_NANAT; j++)
    u[j] = aswu_deg(deg[j]);
}

// Table 1 angle (alpha_1..9 -> 0..8) behind each anatomical angle and the sign s with
// u = s * alpha (pronation: alpha7, which the A-C coordinate follows closely; external
// rotation: -alpha2, internal rotation being positive, docs/model.md §5).
static const int kAnatAlpha[ASW_NANAT] = {3, 6, 7, 8, 0, 2, 1};
static const double kAnatSign[ASW_NANAT] = {-1, -1, -1, 1, 1, -1, -1};

void cli_anatRange(const aswModel* m, int angle, double* lo_deg, double* hi_deg) {
  const int ia = kAnatAlpha[angle];
  const double s = kAnatSign[angle];
  const double a = s * aswu_toDeg(m->alpha_min[ia]), b = s * aswu_toDeg(m->alpha_max[ia]);
  *lo_deg = fmin(a, b) + 0.0;  // + 0.0: no "-0" for a zero limit
  *hi_deg = fmax(a, b) + 0.0;
}

long cli_sweepCount(double from, double to, double step) {
  return (long)floor(fabs(to - from) / step + 1e-9) + 1;
}

double cli_sweepValue(double from, double to, double step, long r, long nrow) {
  const double span = fabs(to - from), dir = to >= from ? 1 : -1;
  // The last row lands on `to` exactly when the step divides the span.
  if (r == nrow - 1 && fabs(span - (double)(nrow - 1) * step) < 1e-9 * step) return to;
  return from + dir * (double)r * step;
}

long cli_anatSweep(const aswModel* m, int angle, double* from, double* to, int have_from,
                   int have_to, double step, const char* cmd) {
  double lo, hi;
  cli_anatRange(m, angle, &lo, &hi);
  if (!have_from) *from = lo;
  if (!have_to) *to = hi;
  const long nrow = cli_sweepCount(*from, *to, step);
  if (nrow > 100000) {
    cli_error("%s: %ld angles from %g to %g by %g deg (at most 100000; use a larger --step)", cmd,
              nrow, *from, *to, step);
    return -1;
  }
  return nrow;
}
