// units.c: conversions between file units and SI (see armsweep_units.h).
#include <string.h>

#include "armsweep_units.h"

// Indices of the units the named conversions use.
enum {
  kDash,
  kM,
  kMm,
  kRad,
  kDeg,
  kS,
  kKg,
  kG,
  kKgm2,
  kKgmm2,
  kN,
  kNm,
  kMps,
  kMps2,
  kKgm3,
  kGcm3,
  kPa,
  kNmm2,
  kL,
  kNUnits
};

// clang-format off
static const aswuUnit kUnits[kNUnits] = {
  //          name       mul      div     si         desc
  [kDash]  = {"-",       1.0,     1.0,    "-",       "dimensionless"},
  [kM]     = {"m",       1.0,     1.0,    "m",       "metre"},
  [kMm]    = {"mm",      1.0,     1e3,    "m",       "millimetre"},
  [kRad]   = {"rad",     1.0,     1.0,    "rad",     "radian"},
  [kDeg]   = {"deg",     ASWU_PI, 180.0,  "rad",     "degree"},
  [kS]     = {"s",       1.0,     1.0,    "s",       "second"},
  [kKg]    = {"kg",      1.0,     1.0,    "kg",      "kilogram"},
  [kG]     = {"g",       1.0,     1e3,    "kg",      "gram"},
  [kKgm2]  = {"kg*m^2",  1.0,     1.0,    "kg*m^2",  "kilogram square metre"},
  [kKgmm2] = {"kg*mm^2", 1.0,     1e6,    "kg*m^2",  "kilogram square millimetre"},
  [kN]     = {"N",       1.0,     1.0,    "N",       "newton"},
  [kNm]    = {"N*m",     1.0,     1.0,    "N*m",     "newton metre"},
  [kMps]   = {"m/s",     1.0,     1.0,    "m/s",     "metre per second"},
  [kMps2]  = {"m/s^2",   1.0,     1.0,    "m/s^2",   "metre per second squared"},
  [kKgm3]  = {"kg/m^3",  1.0,     1.0,    "kg/m^3",  "kilogram per cubic metre"},
  [kGcm3]  = {"g/cm^3",  1e3,     1.0,    "kg/m^3",  "gram per cubic centimetre"},
  [kPa]    = {"Pa",      1.0,     1.0,    "Pa",      "pascal"},
  [kNmm2]  = {"N/mm^2",  1e6,     1.0,    "Pa",      "newton per square millimetre (MPa)"},
  [kL]     = {"L",       1.0,     1e3,    "m^3",     "litre"},
};

// clang-format on

const aswuUnit* aswu_find(const char* name) {
  if (!name) return NULL;
  for (int i = 0; i < kNUnits; i++) {
    if (strcmp(kUnits[i].name, name) == 0) return &kUnits[i];
  }
  return NULL;
}

const aswuUnit* aswu_table(int* n) {
  if (n) *n = kNUnits;
  return kUnits;
}

aswNum aswu_toSI(aswNum x, const aswuUnit* u) {
  return x * u->mul / u->div;
}

aswNum aswu_fromSI(aswNum x, const aswuUnit* u) {
  return x * u->div / u->mul;
}

// File unit -> SI.
aswNum aswu_mm(aswNum mm) {
  return aswu_toSI(mm, &kUnits[kMm]);
}

aswNum aswu_deg(aswNum deg) {
  return aswu_toSI(deg, &kUnits[kDeg]);
}

aswNum aswu_kg(aswNum kg) {
  return aswu_toSI(kg, &kUnits[kKg]);
}

aswNum aswu_g(aswNum g) {
  return aswu_toSI(g, &kUnits[kG]);
}

aswNum aswu_kgmm2(aswNum kgmm2) {
  return aswu_toSI(kgmm2, &kUnits[kKgmm2]);
}

aswNum aswu_gcm3(aswNum gcm3) {
  return aswu_toSI(gcm3, &kUnits[kGcm3]);
}

aswNum aswu_Nmm2(aswNum nmm2) {
  return aswu_toSI(nmm2, &kUnits[kNmm2]);
}

// SI -> file unit.
aswNum aswu_toMm(aswNum m) {
  return aswu_fromSI(m, &kUnits[kMm]);
}

aswNum aswu_toDeg(aswNum rad) {
  return aswu_fromSI(rad, &kUnits[kDeg]);
}

aswNum aswu_toG(aswNum kg) {
  return aswu_fromSI(kg, &kUnits[kG]);
}

aswNum aswu_toKgmm2(aswNum kgm2) {
  return aswu_fromSI(kgm2, &kUnits[kKgmm2]);
}

aswNum aswu_toGcm3(aswNum kgm3) {
  return aswu_fromSI(kgm3, &kUnits[kGcm3]);
}

aswNum aswu_toNmm2(aswNum pa) {
  return aswu_fromSI(pa, &kUnits[kNmm2]);
}

aswNum aswu_toL(aswNum m3) {
  return aswu_fromSI(m3, &kUnits[kL]);
}
