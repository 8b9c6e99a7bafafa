// armsweep_units.h: the one place where the units of files and reports (mm, deg, kg*mm^2, ...)
// convert to the SI units used inside the engine (m, rad, kg*m^2, ...) and back.
//
// Public header of the engine's file layer (engine/io/units.c). Every loader, writer and report
// converts through these functions; no other file multiplies by 1e-3 or by pi/180. The unit table
// names the units a file key may carry; schemas (armsweep_yaml.h) refer to units by these names.
#ifndef ASW_UNITS_H
#define ASW_UNITS_H

#include "armsweep.h"

#ifdef __cplusplus
extern "C" {
#endif

// pi to double precision (M_PI is not part of C11).
#define ASWU_PI 3.14159265358979323846

// A unit of a file quantity: value_SI = value * mul / div. `si` names the SI unit it converts
// to. The factor is kept as a fraction so that decimal factors (1/1000) are exact.
typedef struct aswuUnit_ {
  const char* name;  // as written in schemas and messages, e.g. "kg*mm^2"
  aswNum mul, div;   // value_SI = value * mul / div
  const char* si;    // SI unit, e.g. "kg*m^2"
  const char* desc;  // one-line description, e.g. "kilogram square millimetre"
} aswuUnit;

// The unit named `name` (exact, case-sensitive match), or NULL if there is none.
const aswuUnit* aswu_find(const char* name);

// The whole table (for documentation and tests): *n receives the number of entries.
const aswuUnit* aswu_table(int* n);

// Generic conversions with a table entry (every named conversion below goes through these).
aswNum aswu_toSI(aswNum x, const aswuUnit* u);
aswNum aswu_fromSI(aswNum x, const aswuUnit* u);

// Named conversions, file unit -> SI.
aswNum aswu_mm(aswNum mm);        // millimetre -> metre
aswNum aswu_deg(aswNum deg);      // degree -> radian
aswNum aswu_kg(aswNum kg);        // kilogram -> kilogram (for symmetry at the edges)
aswNum aswu_g(aswNum g);          // gram -> kilogram
aswNum aswu_kgmm2(aswNum kgmm2);  // kg*mm^2 -> kg*m^2
aswNum aswu_gcm3(aswNum gcm3);    // g/cm^3 -> kg/m^3
aswNum aswu_Nmm2(aswNum nmm2);    // N/mm^2 (MPa) -> Pa

// Named conversions, SI -> file unit (for output).
aswNum aswu_toMm(aswNum m);
aswNum aswu_toDeg(aswNum rad);
aswNum aswu_toG(aswNum kg);
aswNum aswu_toKgmm2(aswNum kgm2);
aswNum aswu_toGcm3(aswNum kgm3);
aswNum aswu_toNmm2(aswNum pa);
aswNum aswu_toL(aswNum m3);  // cubic metre -> litre

#ifdef __cplusplus
}
#endif

#endif  // ASW_UNITS_H
