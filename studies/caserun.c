// caserun.c: one case of a study, frame by frame, into a case record; the per-case outputs.
//
// The table kOutputs lists every per-case dataset of the results (docs/hdf5.md): its path,
// type, inner dimensions, units and long name. Workers fill a record laid out by the table
// (asws_recordInit allocates it once per thread; nothing is allocated per case or per frame);
// the writer copies records into shard buffers and stores them; the results index maps them.
#include <math.h>
#include <string.h>
#include <stdlib.h>
#include <zlib.h>

#include "clearance.h"
#include "h5io.h"
#include "reach.h"
#include "study.h"
#include "units.h"

// clang-format off
#define P(id, name, unit, desc) {"/cases/" name, ASWS_F64, ASWS_D_NONE, unit, desc, id},
static const aswsOutput kOutputs[] = {
  {"/cases/case_id", ASWS_I64, ASWS_D_NONE, "1", "case index (position in the expanded study)", -1},
  {"/cases/subject", ASWS_I32, ASWS_D_NONE, "1", "subject profile (index into /subject)", -1},
  ASWS_PARAM_LIST(P)
  {"/cases/status", ASWS_U8, ASWS_D_NONE, "1",
   "case status: 0 not run, 1 ok, 2 joint limit exceeded, 3 over capacity, 4 knob out of reach, "
   "5 did not converge, 6 error", -1},
  {"/cases/status_frame", ASWS_I32, ASWS_D_NONE, "1",
   "first frame with the frame status that decided the case status (-1: none)", -1},
  {"/cases/status_theta_deg", ASWS_F64, ASWS_D_NONE, "deg", "steering angle of status_frame", -1},
  {"/cases/n_frames", ASWS_I32, ASWS_D_NONE, "1", "frames computed for the case", -1},
  {"/cases/flags", ASWS_U32, ASWS_D_NONE, "1",
   "warning flags of all frames (OR): 1 branch jump, 2 lower branch exists, 4 alpha3 near +-90 "
   "deg, 8 hand axis flipped, 16 no steering capacity at any torque, 32 arm-cockpit interference",
   -1},
  {"/cases/frame_status_count", ASWS_I32, ASWS_D_FSTATUS, "1", "frames per frame status", -1},
  {"/cases/posture_iterations", ASWS_I32, ASWS_D_NONE, "1", "posture solver iterations, all frames", -1},
  {"/cases/reach_filtered", ASWS_U8, ASWS_D_NONE, "1",
   "1: the knob path leaves the subject's reach envelope and the case was not run (geometry: "
   "reach_filter), else 0", -1},
  {"/metrics/H_peak", ASWS_F64, ASWS_D_NONE, "1", "peak ergonomic index H (Eq. 1)", -1},
  {"/metrics/H_peak_theta_deg", ASWS_F64, ASWS_D_NONE, "deg", "steering angle of the peak H", -1},
  {"/metrics/H_mean", ASWS_F64, ASWS_D_NONE, "1", "mean ergonomic index H over the solved frames", -1},
  {"/metrics/reaction_force_peak_N", ASWS_F64, ASWS_D_JOINT, "N",
   "peak magnitude of the joint reaction force", -1},
  {"/metrics/reaction_force_peak_theta_deg", ASWS_F64, ASWS_D_JOINT, "deg",
   "steering angle of the peak reaction force", -1},
  {"/metrics/reaction_moment_peak_Nm", ASWS_F64, ASWS_D_JOINT, "N*m",
   "peak magnitude of the joint reaction moment", -1},
  {"/metrics/reaction_moment_peak_theta_deg", ASWS_F64, ASWS_D_JOINT, "deg",
   "steering angle of the peak reaction moment", -1},
  {"/metrics/activation_peak", ASWS_F64, ASWS_D_MUSCLE, "1", "peak muscle activation", -1},
  {"/metrics/activation_peak_theta_deg", ASWS_F64, ASWS_D_MUSCLE, "deg",
   "steering angle of the peak activation", -1},
  {"/metrics/demand_peak", ASWS_F64, ASWS_D_NONE, "1",
   "peak demand: the smallest activation ceiling that balances the load", -1},
  {"/metrics/demand_peak_theta_deg", ASWS_F64, ASWS_D_NONE, "deg", "steering angle of the peak demand", -1},
  {"/metrics/torque_required_peak_Nm", ASWS_F64, ASWS_D_NONE, "N*m",
   "peak magnitude of the steering torque the hand must apply", -1},
  {"/metrics/margin_min_Nm", ASWS_F64, ASWS_D_NONE, "N*m",
   "minimum steering-capacity margin (capacity - torque required)", -1},
  {"/metrics/margin_min_theta_deg", ASWS_F64, ASWS_D_NONE, "deg", "steering angle of the minimum margin", -1},
  {"/metrics/eq_residual_max", ASWS_F64, ASWS_D_NONE, "1",
   "largest Eq. 12 equilibrium residual, relative to the load scale", -1},
  {"/metrics/reach_share", ASWS_F64, ASWS_D_NONE, "1",
   "share of the knob path's frames inside the subject's reach envelope or within the reach "
   "margin of it (NaN: not checked)",
   -1},
  {"/cases/crc32", ASWS_U32, ASWS_D_NONE, "1",
   "CRC-32 (zlib) of the case's stored values, every per-case dataset except this one", -1},
  // Cockpit clearance (only with geometry: cockpit_mesh).
  {"/metrics/clearance_min_mm", ASWS_F64, ASWS_D_NONE, "mm",
   "smallest clearance between the arm's segments and the cockpit over the solved frames "
   "(< 0: interference)", -1},
  {"/metrics/clearance_min_theta_deg", ASWS_F64, ASWS_D_NONE, "deg",
   "steering angle of the smallest clearance", -1},
  // Envelopes (only when stored): per frame [case][frame][muscle] or binned over theta.
  {"/envelope/activation", ASWS_F32, ASWS_D_FRAME_MUSCLE, "1",
   "muscle activation over the turn (NaN: frame not solved or beyond n_frames)", -1},
  {"/envelope/theta_deg", ASWS_F32, ASWS_D_FRAME, "deg", "steering angle of each frame", -1},
};
#undef P
// clang-format on

enum { kNOut = (int)(sizeof(kOutputs) / sizeof(kOutputs[0])), kNCommon = kNOut - 4 };

_Static_assert(kNOut <= (int)(sizeof(((aswsStudy*)0)->outputs) / sizeof(aswsOutput)),
               "aswsStudy.outputs holds the whole output table");

// Whether table entry i is stored for study s: the common outputs always, the clearance with a
// cockpit mesh, the envelope as chosen.
static int stored(const aswsStudy* s, int i) {
  if (i < kNCommon) return 1;
  if (i < kNCommon + 2) return s->clearance != NULL;
  if (i == kNCommon + 2) return s->envelope != ASWS_ENV_NONE;
  return s->envelope == ASWS_ENV_FRAMES;
}

void asws_selectOutputs(aswsStudy* s) {
  s->noutputs = 0;
  for (int i = 0; i < kNOut; i++) {
    s->outpos[i] = -1;
    if (stored(s, i)) {
      s->outpos[i] = s->noutputs;
      s->outputs[s->noutputs++] = kOutputs[i];
    }
  }
}

int asws_outputs(const aswsStudy* s, const aswsOutput** out) {
  if (s->noutputs > 0) {
    *out = s->outputs;
    return s->noutputs;
  }
  // A study not selected yet (never loaded): the common outputs.
  *out = kOutputs;
  return kNCommon;
}

int asws_outputIndex(const aswsStudy* s, const char* path) {
  const aswsOutput* o;
  int n = asws_outputs(s, &o);
  for (int i = 0; i < n; i++) {
    if (strcmp(o[i].path, path) == 0) return i;
  }
  return -1;
}

size_t asws_typeSize(aswsType t) {
  switch (t) {
    case ASWS_I64:
    case ASWS_F64:
      return 8;
    case ASWS_I32:
    case ASWS_U32:
    case ASWS_F32:
      return 4;
    case ASWS_U8:
      return 1;
  }
  return 8;
}

size_t asws_outputInner(const aswsStudy* s, const aswsOutput* o) {
  size_t frames = s->envelope == ASWS_ENV_BINNED ? (size_t)s->nbins : (size_t)s->fmax;
  switch (o->dims) {
    case ASWS_D_JOINT:
      return ASW_NJOINT;
    case ASWS_D_MUSCLE:
      return (size_t)s->nmus;
    case ASWS_D_FSTATUS:
      return ASW_FRAME_NOT_RUN + 1;
    case ASWS_D_FRAME:
      return frames;
    case ASWS_D_FRAME_MUSCLE:
      return frames * (size_t)s->nmus;
    default:
      return 1;
  }
}

aswStatus asws_recordInit(aswsRecord* r, const aswsStudy* s) {
  memset(r, 0, sizeof(*r));
  const aswsOutput* o;
  r->nout = asws_outputs(s, &o);
  size_t off = 0;
  for (int i = 0; i < r->nout; i++) {
    off = (off + 7) & ~(size_t)7;
    r->off[i] = off;
    off += asws_typeSize(o[i].type) * asws_outputInner(s, &o[i]);
  }
  r->bytes = (off + 7) & ~(size_t)7;
  r->buf = calloc(1, r->bytes);
  return r->buf ? ASW_OK : ASW_ERR_NOMEM;
}

void asws_recordFree(aswsRecord* r) {
  if (!r) return;
  free(r->buf);
  r->buf = NULL;
}

uint32_t asws_recordCrc(const aswsStudy* s, const aswsRecord* r, const unsigned char* rec) {
  const aswsOutput* o;
  int n = asws_outputs(s, &o);
  uLong crc = crc32(0L, Z_NULL, 0);
  for (int i = 0; i < n; i++) {
    if (strcmp(o[i].path, "/cases/crc32") == 0) continue;
    size_t nb = asws_typeSize(o[i].type) * asws_outputInner(s, &o[i]);
    crc = crc32(crc, rec + r->off[i], (uInt)nb);
  }
  return (uint32_t)crc;
}

//------------------------------------------------------------------------------------------------
// Filling a record

// Field pointers of a record (indices into kOutputs, which is fixed).
enum {
  O_CASE = 0,
  O_SUBJECT,
  O_PARAM0,
  O_STATUS = O_PARAM0 + ASWS_NPARAM,
  O_STATUS_FRAME,
  O_STATUS_THETA,
  O_NFRAMES,
  O_FLAGS,
  O_FSTATUS,
  O_ITER,
  O_REACH_FILTERED,
  O_HPEAK,
  O_HPEAK_TH,
  O_HMEAN,
  O_RF,
  O_RF_TH,
  O_RM,
  O_RM_TH,
  O_ACT,
  O_ACT_TH,
  O_DEM,
  O_DEM_TH,
  O_TORQUE,
  O_MARGIN,
  O_MARGIN_TH,
  O_EQRES,
  O_REACH_SHARE,
  O_CRC,
  O_CLR_MIN,
  O_CLR_MIN_TH,
  O_ENV,
  O_ENV_TH
};

// Position of table entry i in the study's selection (the common entries keep their index).
static int pos(const aswsStudy* s, int i) {
  return s->noutputs > 0 ? s->outpos[i] : i;
}

#define FIELD(r, i, T) ((T*)((r)->buf + (r)->off[pos(s, i)]))

// Fill values: NaN for floats, -1 for the case index, subject and status frame, 0 otherwise
// (status 0 = not run). Readers see these for cases that were not run.
void asws_recordClear(const aswsStudy* s, aswsRecord* r, unsigned char* rec) {
  const aswsOutput* o;
  int n = asws_outputs(s, &o);
  for (int i = 0; i < n; i++) {
    size_t k = asws_outputInner(s, &o[i]);
    unsigned char* p = rec + r->off[i];
    switch (o[i].type) {
      case ASWS_F64:
        for (size_t j = 0; j < k; j++) ((double*)p)[j] = (double)NAN;
        break;
      case ASWS_F32:
        for (size_t j = 0; j < k; j++) ((float*)p)[j] = NAN;
        break;
      default:
        memset(p, 0, k * asws_typeSize(o[i].type));
        break;
    }
  }
  *(int64_t*)(rec + r->off[pos(s, O_CASE)]) = -1;
  *(int32_t*)(rec + r->off[pos(s, O_SUBJECT)]) = -1;
  *(int32_t*)(rec + r->off[pos(s, O_STATUS_FRAME)]) = -1;
}

static void clearRecord(const aswsStudy* s, aswsRecord* r) {
  asws_recordClear(s, r, r->buf);
}

static double norm3(const aswNum v[3]) {
  return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

// Rank of a frame status for the case status: a case takes the status of its worst frame.
static int severity(aswFrameStatus st) {
  switch (st) {
    case ASW_FRAME_OK:
      return 0;
    case ASW_FRAME_JOINT_LIMIT:
      return 1;
    case ASW_FRAME_OVER_CAPACITY:
      return 2;
    case ASW_FRAME_NO_CONVERGENCE:
      return 3;
    case ASW_FRAME_OUT_OF_REACH:
      return 4;
    default:
      return 3;
  }
}

static int caseStatusOf(int sev) {
  static const int map[5] = {ASWS_CASE_OK, ASWS_CASE_JOINT_LIMIT, ASWS_CASE_OVER_CAPACITY,
                             ASWS_CASE_NO_CONVERGENCE, ASWS_CASE_OUT_OF_REACH};
  return map[sev];
}

int asws_runCase(const aswsStudy* s, aswData* d, int64_t idx, aswsRecord* r) {
  clearRecord(s, r);
  double p[ASWS_NPARAM];
  int subj = 0;
  asws_caseParams(s, idx, p, &subj);
  *FIELD(r, O_CASE, int64_t) = idx;
  *FIELD(r, O_SUBJECT, int32_t) = subj;
  for (int k = 0; k < ASWS_NPARAM; k++) *FIELD(r, O_PARAM0 + k, double) = p[k];
  const aswsSubject* sj = &s->subjects[subj];
  const aswModel* m = &sj->model;

  // Cockpit, steering angle and steering resistance in SI (units.c converts).
  aswCockpit ck;
  asw_defaultCockpit(&ck);
  ck.center[0] = aswu_mm(p[ASWS_P_CENTER_X]);
  ck.center[1] = aswu_mm(p[ASWS_P_CENTER_Y]);
  ck.center[2] = aswu_mm(p[ASWS_P_CENTER_Z]);
  ck.tilt = aswu_deg(p[ASWS_P_TILT]);
  ck.radius = aswu_mm(p[ASWS_P_RADIUS]);
  ck.knob_angle = aswu_deg(p[ASWS_P_KNOB_ANGLE]);
  ck.knob_offset = aswu_mm(p[ASWS_P_KNOB_OFFSET]);
  ck.knob_height = aswu_mm(p[ASWS_P_KNOB_HEIGHT]);
  memcpy(ck.hand_axis, s->hand_axis, sizeof(ck.hand_axis));
  ck.side = sj->side;
  aswProfile mj;
  const aswProfile* prof = &s->csv_profile;
  double dir;
  if (!s->use_csv) {
    asw_profileMinJerk(&mj, aswu_deg(p[ASWS_P_TURN_FROM]), aswu_deg(p[ASWS_P_TURN_TO]),
                       p[ASWS_P_DURATION]);
    prof = &mj;
    dir = mj.theta1 >= mj.theta0 ? 1 : -1;
  } else {
    dir = prof->theta[prof->n - 1] >= prof->theta[0] ? 1 : -1;
  }
  aswSteering steer;
  memset(&steer, 0, sizeof(steer));
  steer.mode = s->knob_mode;
  steer.torque = p[ASWS_P_TORQUE];
  steer.stiffness = p[ASWS_P_STIFFNESS];
  steer.damping = p[ASWS_P_DAMPING];
  steer.friction = p[ASWS_P_FRICTION];
  aswOption opt;
  asw_defaultOption(&opt);
  aswLoadOption lo;
  asw_defaultLoadOption(&lo);
  lo.criterion = s->criterion;
  lo.capacity = s->capacity;
  lo.turn_dir = dir;
  const int loads = m->nmus > 0;

  // Results must not depend on which thread ran which case before.
  asw_resetData(d);
  const int nf = asws_caseFrames(s, p);
  const int nm = s->nmus;
  int32_t* fcount = FIELD(r, O_FSTATUS, int32_t);
  double* rf = FIELD(r, O_RF, double);
  double* rfth = FIELD(r, O_RF_TH, double);
  double* rm = FIELD(r, O_RM, double);
  double* rmth = FIELD(r, O_RM_TH, double);
  double* act = FIELD(r, O_ACT, double);
  double* actth = FIELD(r, O_ACT_TH, double);
  float* env = s->envelope != ASWS_ENV_NONE ? FIELD(r, O_ENV, float) : NULL;
  float* envth = s->envelope == ASWS_ENV_FRAMES ? FIELD(r, O_ENV_TH, float) : NULL;
  double hpeak = -(double)INFINITY, hpeak_th = (double)NAN, hsum = 0, dem = -(double)INFINITY;
  double dem_th = (double)NAN;
  double tq = -(double)INFINITY, mar = (double)INFINITY, mar_th = (double)NAN;
  double eqres = -(double)INFINITY;
  int nsolved = 0, nloaded = 0, worst = -1, worst_frame = -1, iters = 0;
  double worst_th = (double)NAN;
  unsigned flags = 0;
  for (int k = 0; k < ASW_NJOINT; k++) rf[k] = rm[k] = -(double)INFINITY;
  for (int k = 0; k < nm; k++) act[k] = -(double)INFINITY;

  // Reach envelope filter (geometry: reach_filter): the share of the knob path inside the
  // subject's envelope, before any frame is solved.
  int run_frames = nf;
  if (s->reach_filter && sj->reach) {
    double share = (double)NAN;
    int first_out = -1;
    const double margin =
        s->reach_margin >= 0 ? s->reach_margin : aswg_reachDefaultMargin(&sj->model);
    if (aswg_knobPathShare(&share, &first_out, sj->reach, &ck, prof, s->rate, margin) == ASW_OK) {
      *FIELD(r, O_REACH_SHARE, double) = share;
      if (first_out >= 0 && !s->run_filtered) {
        double th, dth, ddth;
        asw_profileEval(prof, prof->t_start + first_out / s->rate, &th, &dth, &ddth);
        *FIELD(r, O_REACH_FILTERED, uint8_t) = 1;
        worst = severity(ASW_FRAME_OUT_OF_REACH);
        worst_frame = first_out;
        worst_th = aswu_toDeg(th);
        run_frames = 0;  // the muscle pipeline is skipped
      }
    }
  }

  // Cockpit clearance (geometry: cockpit_mesh): the study's FIXED parts, shared, and the rim of
  // this case's own wheel as an exact torus (as `armsweep case` checks it).
  aswgTorus rim;
  int have_rim = 0;
  aswgArmShape shape;
  double clr_min = (double)INFINITY, clr_th = (double)NAN;
  const int clear = s->clearance != NULL && run_frames > 0;
  if (clear) {
    aswg_armShapeDefault(&shape, m);
    have_rim = aswg_rimTorus(&rim, &ck, ASWG_RIM_TUBE, NULL) == ASW_OK;
  }

  for (int i = 0; i < run_frames; i++) {
    aswFrame fr;
    double t = prof->t_start + i / s->rate, th, dth, ddth;
    asw_profileEval(prof, t, &th, &dth, &ddth);
    asw_solveFrame(m, d, &opt, &ck, th, dth, ddth, &fr);
    fr.t = t;
    if (loads) asw_solveLoads(m, d, &lo, &ck, &steer, &fr);
    const double thd = aswu_toDeg(th);
    int st = fr.status <= ASW_FRAME_NOT_RUN ? (int)fr.status : ASW_FRAME_NO_CONVERGENCE;
    fcount[st]++;
    flags |= fr.flags;
    iters += fr.iterations;
    int sev = severity((aswFrameStatus)st);
    if (sev > worst) {
      worst = sev;
      worst_frame = sev > 0 ? i : -1;
      worst_th = sev > 0 ? thd : (double)NAN;
    }
    if (envth) envth[i] = (float)thd;
    if (st > ASW_FRAME_OVER_CAPACITY) continue;  // not solved: no loads, no H, no clearance
    nsolved++;
    if (clear) {
      double dist[ASWG_NSEGMENT], dr[ASWG_NSEGMENT];
      if (aswg_clearanceEval(dist, NULL, s->clearance, m, &shape, &fr.bodies, sj->side) ==
          ASW_OK) {
        if (have_rim &&
            aswg_rimClearanceEval(dr, NULL, &rim, m, &shape, &fr.bodies, sj->side) == ASW_OK) {
          for (int k = 0; k < ASWG_NSEGMENT; k++) {
            if (dr[k] < dist[k]) dist[k] = dr[k];
          }
        }
        for (int k = 0; k < ASWG_NSEGMENT; k++) {
          if (dist[k] < clr_min) clr_min = dist[k], clr_th = thd;
        }
      }
    }
    hsum += fr.H;
    if (fr.H > hpeak) hpeak = fr.H, hpeak_th = thd;
    if (!loads) continue;
    nloaded++;
    if (fr.demand > dem) dem = fr.demand, dem_th = thd;
    if (fabs(fr.torque_required) > tq) tq = fabs(fr.torque_required);
    if (s->capacity && fr.margin < mar) mar = fr.margin, mar_th = thd;
    if (fr.eq_residual > eqres) eqres = fr.eq_residual;
    for (int k = 0; k < ASW_NJOINT; k++) {
      double f = norm3(fr.rforce[k]), mo = norm3(fr.rmoment[k]);
      if (f > rf[k]) rf[k] = f, rfth[k] = thd;
      if (mo > rm[k]) rm[k] = mo, rmth[k] = thd;
    }
    for (int k = 0; k < nm; k++) {
      if (fr.act[k] > act[k]) act[k] = fr.act[k], actth[k] = thd;
    }
    if (s->envelope == ASWS_ENV_FRAMES) {
      for (int k = 0; k < nm; k++) env[(size_t)i * nm + k] = (float)fr.act[k];
    } else if (s->envelope == ASWS_ENV_BINNED) {
      double b = floor((thd - s->bin_from) / s->bin_step);
      if (b >= 0 && b < s->nbins) {
        float* row = env + (size_t)b * nm;
        for (int k = 0; k < nm; k++) {
          float a = (float)fr.act[k];
          if (!(row[k] >= a)) row[k] = a;  // NaN (empty bin) or smaller
        }
      }
    }
  }
  // Peaks that never occurred stay NaN (the fill value).
  for (int k = 0; k < ASW_NJOINT; k++) {
    if (rf[k] == -(double)INFINITY) rf[k] = (double)NAN;
    if (rm[k] == -(double)INFINITY) rm[k] = (double)NAN;
  }
  for (int k = 0; k < nm; k++) {
    if (act[k] == -(double)INFINITY) act[k] = (double)NAN;
  }
  if (clear && clr_min < (double)INFINITY) {
    *FIELD(r, O_CLR_MIN, double) = clr_min * 1e3;
    *FIELD(r, O_CLR_MIN_TH, double) = clr_th;
    if (clr_min < 0) flags |= ASWS_FLAG_INTERFERENCE;
  }
  *FIELD(r, O_NFRAMES, int32_t) = run_frames;
  *FIELD(r, O_FLAGS, uint32_t) = flags;
  *FIELD(r, O_ITER, int32_t) = iters;
  if (nsolved > 0) {
    *FIELD(r, O_HPEAK, double) = hpeak;
    *FIELD(r, O_HPEAK_TH, double) = hpeak_th;
    *FIELD(r, O_HMEAN, double) = hsum / nsolved;
  }
  if (nloaded > 0) {
    *FIELD(r, O_DEM, double) = dem;
    *FIELD(r, O_DEM_TH, double) = dem_th;
    *FIELD(r, O_TORQUE, double) = tq;
    *FIELD(r, O_EQRES, double) = eqres;
    if (s->capacity && mar < (double)INFINITY) {
      *FIELD(r, O_MARGIN, double) = mar;
      *FIELD(r, O_MARGIN_TH, double) = mar_th;
    }
  }
  int status = nf > 0 && worst >= 0 ? caseStatusOf(worst) : ASWS_CASE_ERROR;
  if (*FIELD(r, O_REACH_FILTERED, uint8_t)) status = ASWS_CASE_OUT_OF_REACH;
  *FIELD(r, O_STATUS, uint8_t) = (uint8_t)status;
  *FIELD(r, O_STATUS_FRAME, int32_t) = worst_frame;
  *FIELD(r, O_STATUS_THETA, double) = worst_th;
  *FIELD(r, O_CRC, uint32_t) = asws_recordCrc(s, r, r->buf);
  return status;
}

_Static_assert(O_ENV_TH + 1 == kNOut, "the O_* indices must follow kOutputs");
