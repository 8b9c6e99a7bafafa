// emgmsg.h: the messages of the EMG module (reports/emg.c, reports/emgio.c). Internal.
#ifndef ASW_EMGMSG_H
#define ASW_EMGMSG_H

#include "armsweep.h"

// A name or a cell for a message: printable (aswio_printable), at most 40 bytes and "...".
typedef struct aswsShown_ {
  char s[4 * 40 + 8];
} aswsShown;

aswsShown asws_emgShow(const char* s);

// Fill err (when not NULL) with code and "WHERE: error: TEXT", WHERE being `where` (a path or an
// option, shown printable) and ":line" when line > 0; returns code.
aswStatus asws_emgFail(aswError* err, aswStatus code, const char* where, int line, const char* fmt,
                       ...) __attribute__((format(printf, 5, 6)));
// asws_emgFail as an expression whose value is `code` for all to see: the static analyzer does
// not follow a variadic call, and would otherwise take a failure for one that returned ASW_OK.
// `code` is evaluated twice (give it no side effects).
#define ASWS_EMG_FAIL(err, code, where, line, ...) \
  (asws_emgFail(err, code, where, line, __VA_ARGS__), (code))

#endif  // ASW_EMGMSG_H
