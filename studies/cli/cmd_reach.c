// cmd_reach.c: `armsweep reach` — the reach envelope of a subject's grip point as a mesh.
#include <ctype.h>
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "armsweep_units.h"
#include "aswg.h"
#include "cli.h"
#include "reach.h"

const char cmd_reach_usage[] =
    "usage: armsweep reach [OPTIONS] [-o ENVELOPE.off|.ply]\n"
    "\n"
    "Builds the reach envelope of a subject's grip point: the joint space within the subject's\n"
    "limits is sampled (a Halton sequence over alpha1-4, the pronation and alpha8-9; alpha5 and\n"
    "alpha6 follow from them), the grip point of every sample is computed, and the envelope of\n"
    "those points is built (an alpha shape or the convex hull). Prints its volume in litres and\n"
    "m^3 and writes its surface as a mesh in millimetres, in the cockpit frame of the steering\n"
    "arm (origin at the shoulder, X forward, Y left, Z up). See docs/geometry.md.\n"
    "\n"
    "Model and subject:\n"
    "  --model NAME|FILE     model file, or a shipped model name (default: paper)\n"
    "  --subject NAME|FILE   a subject profile (docs/profiles.md): its model, size, joint\n"
    "                        limits and steering arm; not with --model/--stature/--mass\n"
    "  --stature M           scale the model to a subject of this stature [m]\n"
    "  --mass KG             ... and this body mass [kg] (both or neither)\n"
    "  --side right|left     steering arm (default right, or the subject's; a left arm's\n"
    "                        envelope is mirrored)\n"
    "  --limit ANGLE=MIN:MAX joint limits of the subject [deg], e.g. --limit alpha4=-120:0;\n"
    "                        ANGLE is alpha1..alpha9; repeat for several angles\n"
    "Envelope:\n"
    "  --samples N           joint-space samples (default 50000; 4..4000000)\n"
    "  --kind alpha|hull     alpha shape (default) or convex hull\n"
    "  --alpha R2            alpha-shape parameter, a squared radius [m^2] (default 0.01, i.e.\n"
    "                        0.1 m); 0 selects the smallest alpha that keeps every sample inside\n"
    "Output:\n"
    "  -o, --output FILE     write the envelope surface: .off or .ply (ASCII, millimetres;\n"
    "                        written to FILE.tmp, then renamed)\n";

typedef struct {
  CliSubject subj;
  aswSide side;  // the steering arm (--side, else the subject's)
  int nlimit;
  int limit_angle[ASW_NANGLE * 4];
  double limit_lo[ASW_NANGLE * 4], limit_hi[ASW_NANGLE * 4];  // [rad]
  long samples;
  int kind;
  double alpha;
  int alpha_given;
  const char* out;
} ReachArgs;

// "alphaK=MIN:MAX" (degrees) -> angle index K-1 and the limits [rad]; 0 on success.
static int parseLimit(const char* s, int* angle, double* lo, double* hi) {
  if (strncmp(s, "alpha", 5) != 0 || !isdigit((unsigned char)s[5]) || s[6] != '=') {
    cli_error(
        "--limit: expected ANGLE=MIN:MAX with ANGLE alpha1..alpha9 (e.g. alpha4=-120:0), "
        "got '%s'",
        s);
    return -1;
  }
  const int k = s[5] - '0';
  if (k < 1 || k > ASW_NANGLE) {
    cli_error("--limit: no angle 'alpha%d' (alpha1..alpha9)", k);
    return -1;
  }
  char* end;
  errno = 0;
  const double a = strtod(s + 7, &end);
  if (end == s + 7 || *end != ':' || errno == ERANGE || !isfinite(a)) {
    cli_error("--limit %s: expected MIN:MAX in degrees (e.g. -120:0)", s);
    return -1;
  }
  const char* q = end + 1;
  errno = 0;
  const double b = strtod(q, &end);
  if (end == q || *end != '\0' || errno == ERANGE || !isfinite(b)) {
    cli_error("--limit %s: expected MIN:MAX in degrees (e.g. -120:0)", s);
    return -1;
  }
  if (a > b || fabs(a) > 360 || fabs(b) > 360) {
    cli_error("--limit %s: MIN = %g, MAX = %g deg (need MIN <= MAX, both within -360..360)", s, a,
              b);
    return -1;
  }
  *angle = k - 1;
  *lo = aswu_deg(a);
  *hi = aswu_deg(b);
  return 0;
}

static int hasExtension(const char* path, const char* ext) {
  const size_t n = strlen(path), e = strlen(ext);
  return n > e && strcasecmp(path + n - e, ext) == 0;
}

static int parseArgs(int argc, char** argv, ReachArgs* a) {
  static const struct option opts[] = {CLI_MODEL_OPTIONS,
                                       CLI_SIDE_OPTION,
                                       {"limit", required_argument, 0, 'L'},
                                       {"samples", required_argument, 0, 'n'},
                                       {"kind", required_argument, 0, 'k'},
                                       {"alpha", required_argument, 0, 'a'},
                                       {"output", required_argument, 0, 'o'},
                                       {0, 0, 0, 0}};
  static const char* const kKinds[] = {"alpha", "hull", NULL};
  memset(a, 0, sizeof(*a));
  a->samples = ASWG_REACH_DEFAULT_SAMPLES;
  a->kind = ASWG_REACH_DEFAULT_KIND;
  a->alpha = ASWG_REACH_DEFAULT_ALPHA;
  optind = 1;
  opterr = 0;
  int ch;
  double v;
  while ((ch = getopt_long(argc, argv, "o:", opts, NULL)) != -1) {
    const int took = cli_subjectOption(&a->subj, ch, optarg);
    if (took < 0) return -1;
    if (took) continue;
    switch (ch) {
      case 'L':
        if (a->nlimit >= (int)(sizeof(a->limit_angle) / sizeof(a->limit_angle[0]))) {
          cli_error("--limit: too many (at most %d)", (int)(sizeof(a->limit_angle) / sizeof(int)));
          return -1;
        }
        if (parseLimit(optarg, &a->limit_angle[a->nlimit], &a->limit_lo[a->nlimit],
                       &a->limit_hi[a->nlimit])) {
          return -1;
        }
        a->nlimit++;
        break;
      case 'n': {
        long n;
        if (cli_parseCount(optarg, "--samples", ASWG_REACH_MIN_SAMPLES, ASWG_REACH_MAX_SAMPLES,
                           &n)) {
          return -1;
        }
        a->samples = n;
        break;
      }
      case 'k': {
        const int k = cli_parseChoice(optarg, "--kind", kKinds);
        if (k < 0) return -1;
        a->kind = k == 0 ? ASWG_ALPHA : ASWG_HULL;
        break;
      }
      case 'a':
        if (cli_parseNum(optarg, "--alpha", &v)) return -1;
        if (!(v >= 0) || !isfinite(v) || v > 100) {
          cli_error("--alpha = %g m^2 out of range (must be within 0..100; 0 = optimal)", v);
          return -1;
        }
        a->alpha = v;
        a->alpha_given = 1;
        break;
      case 'o':
        a->out = optarg;
        break;
      default:
        return cli_badOption("reach", argv);
    }
  }
  if (cli_noArguments("reach", argc, argv) || cli_subjectCheck(&a->subj, "reach")) return -1;
  if (a->alpha_given && a->kind != ASWG_ALPHA) {
    cli_error("reach: --alpha applies to --kind alpha only");
    return -1;
  }
  if (a->out && !hasExtension(a->out, ".off") && !hasExtension(a->out, ".ply")) {
    cli_error("-o %s: the envelope is written as .off or .ply (by the file name's extension)",
              a->out);
    return -1;
  }
  return 0;
}

int cmd_reach(int argc, char** argv) {
  ReachArgs a;
  if (parseArgs(argc, argv, &a)) return CLI_EXIT_USAGE;

  aswModel* model = NULL;
  char subject[64];
  int lrc = cli_subjectLoad(&a.subj, "paper", &model, subject, sizeof(subject), &a.side);
  if (lrc != CLI_EXIT_OK) return lrc;
  aswError err;
  memset(&err, 0, sizeof(err));
  aswStatus st = ASW_OK;
  for (int i = 0; i < a.nlimit; i++) {
    const int k = a.limit_angle[i];
    model->alpha_min[k] = a.limit_lo[i];
    model->alpha_max[k] = a.limit_hi[i];
    if (k == 4 || k == 5) {
      fprintf(stderr,
              "armsweep: note: --limit alpha%d does not change the envelope (alpha5 and alpha6 "
              "follow the elbow and the pronation; they are not sampled)\n",
              k + 1);
    }
  }

  aswgEnvelope* env = NULL;
  st = aswg_reachEnvelopeSide(&env, model, (size_t)a.samples, a.kind, a.alpha, a.side, &err);
  if (st != ASW_OK) {
    fprintf(stderr, "armsweep: %s\n", err.msg[0] ? err.msg : asw_strerror(st));
    free(model);
    return (st == ASW_ERR_NOMEM || st == ASW_ERR_INTERNAL) ? CLI_EXIT_INTERNAL : CLI_EXIT_USAGE;
  }

  int rc = CLI_EXIT_OK;
  if (a.out) {
    st = aswg_envelopeWrite(env, a.out, &err);
    if (st != ASW_OK) {
      fprintf(stderr, "armsweep: %s\n", err.msg[0] ? err.msg : asw_strerror(st));
      rc = st == ASW_ERR_IO ? CLI_EXIT_IO : CLI_EXIT_USAGE;
    }
  }
  if (rc == CLI_EXIT_OK) {
    const double vol = aswg_envelopeVolume(env);
    double lo[3], hi[3];
    aswg_envelopeBounds(env, lo, hi);
    printf("reach: %s%s%smodel '%s' (%s), %s arm, stature %.3f m\n", subject[0] ? "subject '" : "",
           subject, subject[0] ? "', " : "", model->name, model->source,
           a.side == ASW_LEFT ? "left" : "right", model->stature);
    printf("  samples: %ld (Halton over alpha1-4, pronation, alpha8-9)\n", a.samples);
    if (aswg_envelopeKind(env) == ASWG_ALPHA) {
      const double al = aswg_envelopeAlpha(env);
      printf("  envelope: alpha shape, alpha %.6g m^2 (radius %.1f mm)%s, %zu faces, %s\n", al,
             aswu_toMm(sqrt(al)), a.alpha > 0 ? "" : " (optimal)", aswg_envelopeFaceCount(env),
             aswg_envelopeIsManifold(env) ? "manifold" : "not manifold (touching parts)");
    } else {
      printf("  envelope: convex hull, %zu faces\n", aswg_envelopeFaceCount(env));
    }
    printf("  volume: %.2f L = %.6f m^3\n", aswu_toL(vol), vol);
    printf("  bounds [mm]: x %.1f..%.1f, y %.1f..%.1f, z %.1f..%.1f (cockpit frame)\n",
           aswu_toMm(lo[0]), aswu_toMm(hi[0]), aswu_toMm(lo[1]), aswu_toMm(hi[1]), aswu_toMm(lo[2]),
           aswu_toMm(hi[2]));
    if (a.out) printf("  wrote %s (millimetres)\n", a.out);
  }
  aswg_envelopeFree(env);
  free(model);
  return rc;
}
