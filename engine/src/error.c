// error.c: status strings, version, and the names of bodies, joints and frame states.
#include "armsweep.h"

#ifndef ASW_VERSION
#  define ASW_VERSION "0.0.0"
#endif
#ifndef ASW_GITREV
#  define ASW_GITREV "unknown"
#endif

const char* asw_strerror(aswStatus s) {
  switch (s) {
#define ASW_X_CASE(name, val, msg) \
  case name:                       \
    return msg;
    ASW_STATUS_LIST(ASW_X_CASE)
#undef ASW_X_CASE
  }
  return "unknown status";
}

const char* asw_version(void) {
  return ASW_VERSION;
}

const char* asw_gitrev(void) {
  return ASW_GITREV;
}

const char* asw_buildArith(void) {
#if defined(__FMA__) && defined(__AVX2__)
  return "fma avx2";
#elif defined(__FMA__)
  return "fma";
#else
  return "baseline";
#endif
}

const char* asw_bodyName(int body) {
  static const char* const kNames[ASW_NBODY] = {"humerus", "ulna", "radius", "hand"};
  if (body == -1) return "trunk";
  if (body < 0 || body >= ASW_NBODY) return "unknown body";
  return kNames[body];
}

const char* asw_jointName(int joint) {
  static const char* const kNames[ASW_NJOINT] = {"O", "B", "A", "C", "D", "knob"};
  if (joint < 0 || joint >= ASW_NJOINT) return "unknown joint";
  return kNames[joint];
}

const char* asw_frameStatusName(aswFrameStatus s) {
  switch (s) {
#define ASW_X_CASE(name, val, msg) \
  case name:                       \
    return msg;
    ASW_FRAME_STATUS_LIST(ASW_X_CASE)
#undef ASW_X_CASE
  }
  return "unknown frame status";
}
