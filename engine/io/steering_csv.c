// steering_csv.c: the steering-angle CSV reader (asw_profileLoadCSV; docs/cli.md, --csv).
//
// A measured steering angle over time, rows "time_s,angle_deg", read into an aswProfile that
// engine/src/cockpit.c evaluates (smoothed, with its derivatives). The file is checked like
// every user file (a regular text file under ASWIO_MAX_CSV) and every row is validated; a
// message names the file, the line and what was expected.
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armsweep.h"
#include "armsweep_io.h"
#include "armsweep_units.h"

// The first 40 bytes of a cell for a message, as a terminal may show them.
static const char* cell(char out[4 * 40 + 8], const char* s) {
  size_t n = strlen(s);
  aswio_printable(out, 4 * 40 + 8, s, n < 40 ? n : 40, 0);
  return out;
}

static void setErr(aswError* err, aswStatus code, const char* path, int line, const char* msg) {
  if (!err) return;
  err->code = code;
  if (line > 0) {
    snprintf(err->where, sizeof(err->where), "%.200s:%d", path, line);
  } else {
    snprintf(err->where, sizeof(err->where), "%.200s", path);
  }
  snprintf(err->msg, sizeof(err->msg), "%.250s: %.500s", err->where, msg);
}

// Rows of a steering-angle CSV at most (16 bytes of memory each; docs/cli.md).
enum { kMaxCsvRows = 10000000 };

aswStatus asw_profileLoadCSV(aswProfile* p, const char* path, aswNum smooth, aswError* err) {
  // The whole file at once, through the checks every user file gets: a regular file (a FIFO
  // is refused, never waited on) of at most 256 MiB, text (no NUL byte, valid UTF-8).
  char* text;
  size_t tlen;
  char msg[600];
  int io =
      aswio_readInput(&text, &tlen, path, ASWIO_MAX_CSV, "steering-angle CSV", msg, sizeof(msg));
  if (io != ASWIO_OK) {
    char m2[700];
    snprintf(m2, sizeof(m2), "error: %s", msg);
    setErr(err, io == ASWIO_EBAD ? ASW_ERR_INVALID : ASW_ERR_IO, path, 0, m2);
    return io == ASWIO_EBAD ? ASW_ERR_INVALID : ASW_ERR_IO;
  }
  int bl, bc;
  unsigned bb;
  if (aswio_textCheck(text, tlen, &bl, &bc, &bb) != ASWIO_OK) {
    snprintf(msg, sizeof(msg),
             "error: column %d: byte 0x%02x is not text (%s): a steering-angle CSV is plain "
             "text 'time_s,angle_deg'",
             bc, bb, bb == 0 ? "a NUL byte" : "invalid UTF-8");
    setErr(err, ASW_ERR_PARSE, path, bl, msg);
    free(text);
    return ASW_ERR_PARSE;
  }
  int cap = 256, n = 0, line = 0;
  aswNum* t = malloc(sizeof(aswNum) * (size_t)cap);
  aswNum* th = malloc(sizeof(aswNum) * (size_t)cap);
  char buf[512], q40[4 * 40 + 8];
  aswStatus st = ASW_OK;
  if (!t || !th) {
    st = ASW_ERR_NOMEM;
    setErr(err, st, path, 0, "error: out of memory");
    goto done;
  }
  for (const char* q = text; q < text + tlen;) {
    line++;
    const char* nl = memchr(q, '\n', (size_t)(text + tlen - q));
    size_t ll = nl ? (size_t)(nl - q) : (size_t)(text + tlen - q);
    if (ll >= sizeof(buf)) {
      snprintf(msg, sizeof(msg), "error: line longer than %zu characters", sizeof(buf) - 1);
      st = ASW_ERR_PARSE;
      goto bad;
    }
    memcpy(buf, q, ll);
    buf[ll] = '\0';
    q = nl ? nl + 1 : text + tlen;
    buf[strcspn(buf, "\r\n")] = '\0';  // messages quote the cell without the line end
    char* s = buf;
    while (isspace((unsigned char)*s))
      s++;
    if (*s == '\0' || *s == '#') continue;
    char* end;
    errno = 0;
    double a = strtod(s, &end);
    if (end == s) {
      if (n == 0 && line == 1) continue;  // header row
      snprintf(msg, sizeof(msg), "error: column 'time_s': expected a number, got '%s'",
               cell(q40, s));
      st = ASW_ERR_PARSE;
      goto bad;
    }
    s = end;
    while (isspace((unsigned char)*s))
      s++;
    if (*s != ',' && *s != ';') {
      snprintf(msg, sizeof(msg), "error: expected 2 columns 'time_s,angle_deg'");
      st = ASW_ERR_PARSE;
      goto bad;
    }
    s++;
    double b = strtod(s, &end);
    if (end == s) {
      snprintf(msg, sizeof(msg), "error: column 'angle_deg': expected a number, got '%s'",
               cell(q40, s));
      st = ASW_ERR_PARSE;
      goto bad;
    }
    while (isspace((unsigned char)*end))
      end++;
    if (*end != '\0') {
      snprintf(msg, sizeof(msg), "error: unexpected text after 2 columns: '%s'", cell(q40, end));
      st = ASW_ERR_PARSE;
      goto bad;
    }
    if (!isfinite(a) || !isfinite(b)) {
      snprintf(msg, sizeof(msg), "error: time and angle must be finite numbers");
      st = ASW_ERR_PARSE;
      goto bad;
    }
    if (n > 0 && !(a > t[n - 1])) {
      snprintf(msg, sizeof(msg), "error: column 'time_s' = %g must increase (previous %g)", a,
               t[n - 1]);
      st = ASW_ERR_RANGE;
      goto bad;
    }
    if (n == kMaxCsvRows) {
      snprintf(msg, sizeof(msg), "error: more than %d rows (resample the series)", kMaxCsvRows);
      st = ASW_ERR_RANGE;
      goto bad;
    }
    if (n == cap) {
      cap = cap > kMaxCsvRows / 2 ? kMaxCsvRows : 2 * cap;
      aswNum* t2 = realloc(t, sizeof(aswNum) * (size_t)cap);
      if (t2) t = t2;
      aswNum* th2 = t2 ? realloc(th, sizeof(aswNum) * (size_t)cap) : NULL;
      if (th2) th = th2;
      if (!t2 || !th2) {
        st = ASW_ERR_NOMEM;
        setErr(err, st, path, 0, "error: out of memory");
        goto done;
      }
    }
    t[n] = a;
    th[n] = aswu_deg(b);  // angle_deg -> rad (the edge conversion)
    n++;
  }
  if (n < 4) {
    st = ASW_ERR_PARSE;
    setErr(err, st, path, line,
           "error: a steering-angle CSV needs at least 4 rows 'time_s,angle_deg'");
    goto done;
  }
  memset(p, 0, sizeof(*p));
  p->kind = ASW_PROFILE_TABLE;
  p->n = n;
  p->t = t;
  p->theta = th;
  p->t_start = t[0];
  p->duration = t[n - 1] - t[0];
  p->theta0 = th[0];
  p->theta1 = th[n - 1];
  p->smooth = smooth > 0 ? smooth : 2.5 * p->duration / (n - 1);
  free(text);
  return ASW_OK;
bad:
  setErr(err, st, path, line, msg);
done:
  free(t);
  free(th);
  free(text);
  return st;
}
