// emgio.c: EMG recordings and case CSVs read, EDF written (emg.h, docs/emg.md §2).
//
// Formats other than CSV go through libbiosig (Debian's libbiosig-dev, biosig4c++). It was
// chosen over libedf (EDFlib): both read EDF, EDF+, BDF and BDF+, but biosig also reads GDF and
// the native formats of many acquisition systems (BrainVision, Biosemi, Nihon Kohden, Axon,
// Intan, MFER, SCP-ECG, ...), so a driving-simulator centre can hand in what its EMG system
// exports. It builds and links cleanly here (its header under the project's warnings, its
// library under the sanitizers), with two habits handled below: the pkg-config file's Cflags
// are the library's own build switches (the Makefile links -lbiosig alone), and sread() prints
// a warning to stderr on a truncated file, so the data size of block formats is checked
// against the file first.
#include <biosig.h>
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "armsweep_io.h"
#include "armsweep_units.h"
#include "emg.h"
#include "emgmsg.h"

aswStatus asws_emgFail(aswError* err, aswStatus code, const char* where, int line, const char* fmt,
                       ...) {
  if (!err) return code;
  char shown[4 * 200 + 8], text[600];
  size_t pl = strlen(where);
  aswio_printable(shown, sizeof(shown), where, pl < 200 ? pl : 200, 0);
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(text, sizeof(text), fmt, ap);
  va_end(ap);
  err->code = code;
  if (line > 0) {
    snprintf(err->where, sizeof(err->where), "%.200s:%d", shown, line);
  } else {
    snprintf(err->where, sizeof(err->where), "%.200s", shown);
  }
  snprintf(err->msg, sizeof(err->msg), "%.200s: error: %.540s", err->where, text);
  return code;
}

aswsShown asws_emgShow(const char* s) {
  aswsShown sh = {{0}};
  size_t n = strlen(s);
  aswio_printable(sh.s, sizeof(sh.s), s, n < 40 ? n : 40, 0);
  if (n > 40) strcat(sh.s, "...");
  return sh;
}

// Short names within this file.
#define fail ASWS_EMG_FAIL
#define show asws_emgShow

static int endsWith(const char* s, const char* suffix) {
  size_t n = strlen(s), m = strlen(suffix);
  return n >= m && strcasecmp(s + n - m, suffix) == 0;
}

//------------------------------------------------------------------------------------------------
// CSV text

// The text of a CSV file, checked (a regular file within the cap, no NUL, valid UTF-8).
static aswStatus readText(char** text, size_t* len, const char* path, const char* what,
                          aswError* err) {
  char msg[700];
  int io = aswio_readInput(text, len, path, ASWS_EMG_MAX_BYTES, what, msg, sizeof(msg));
  if (io != ASWIO_OK) {
    aswStatus st = io == ASWIO_EBAD ? ASW_ERR_INVALID : ASW_ERR_IO;
    return fail(err, st, path, 0, "%s", msg);
  }
  int bl, bc;
  unsigned bb;
  if (aswio_textCheck(*text, *len, &bl, &bc, &bb) != ASWIO_OK) {
    free(*text);
    *text = NULL;
    return fail(err, ASW_ERR_PARSE, path, bl,
                "column %d: byte 0x%02x is not text (%s): a %s is plain text", bc, bb,
                bb == 0 ? "a NUL byte" : "invalid UTF-8", what);
  }
  return ASW_OK;
}

// The next line of text at *p (NUL-terminated in place, without its CR LF), or NULL at the end.
static char* nextLine(char** p, char* end) {
  if (*p >= end) return NULL;
  char* s = *p;
  char* nl = memchr(s, '\n', (size_t)(end - s));
  if (nl) {
    *nl = '\0';
    *p = nl + 1;
  } else {
    *p = end;
  }
  size_t n = strlen(s);
  if (n > 0 && s[n - 1] == '\r') s[n - 1] = '\0';
  return s;
}

static int skippable(const char* s) {
  while (*s == ' ' || *s == '\t')
    s++;
  return *s == '\0' || *s == '#';
}

// The delimiter of a header line: ',' when it has one outside quotes, else ';', else tab.
static char delimiterOf(const char* s) {
  int q = 0, semi = 0, tab = 0;
  for (; *s; s++) {
    if (*s == '"') q = !q;
    if (q) continue;
    if (*s == ',') return ',';
    semi |= *s == ';';
    tab |= *s == '\t';
  }
  return semi ? ';' : tab ? '\t' : ',';
}

// Split a line into at most maxf fields in place (RFC 4180 quotes: "a ""b""" is a "b"; spaces
// around an unquoted field dropped). Returns the number of fields, or -1 for an unterminated
// quote, -2 for more than maxf fields.
static int splitFields(char* s, char delim, char** f, int maxf) {
  int n = 0;
  for (;;) {
    if (n == maxf) return -2;
    while (*s == ' ' || (*s == '\t' && delim != '\t'))
      s++;
    if (*s == '"') {
      char* w = ++s;
      f[n++] = w;
      for (;;) {
        if (*s == '\0') return -1;
        if (*s == '"') {
          if (s[1] == '"') {
            *w++ = '"';
            s += 2;
            continue;
          }
          s++;
          break;
        }
        *w++ = *s++;
      }
      while (*s == ' ' || (*s == '\t' && delim != '\t'))
        s++;
      if (*s != delim && *s != '\0') return -1;
      char c = *s;
      *w = '\0';
      if (c == '\0') return n;
      s++;
    } else {
      f[n++] = s;
      char* e = strchr(s, delim);
      char* stop = e ? e : s + strlen(s);
      char* t = stop;
      while (t > s && (t[-1] == ' ' || (t[-1] == '\t' && delim != '\t')))
        t--;
      if (!e) {
        *t = '\0';
        return n;
      }
      *t = '\0';
      s = e + 1;
    }
  }
}

// A number cell: 0 and *v set, 1 empty, 2 not a number, 3 not finite ("nan", "inf").
static int parseCell(const char* s, double* v) {
  if (*s == '\0') return 1;
  char* end;
  errno = 0;
  double x = strtod(s, &end);
  if (end == s || *end != '\0') return 2;
  if (!isfinite(x)) {
    *v = x;
    return 3;
  }
  *v = x;
  return 0;
}

static const char* cellProblem(int c) {
  return c == 1 ? "is empty" : c == 2 ? "is not a number" : "is not a finite number";
}

// Lines of text from p on (an upper bound of the data rows).
static size_t countLines(const char* p, const char* end) {
  size_t n = 1;
  for (const char* q = p; q < end; q++)
    n += *q == '\n';
  return n;
}

enum { kMaxFields = 1024 };  // columns of a CSV (a case CSV has about 230)

// A CSV being read: its checked text, the position, room for the fields of a line, the line
// number.
typedef struct Csv_ {
  char* text;
  char *p, *end;
  char** f;
  int line;
} Csv;

static void csvClose(Csv* c) {
  free(c->f);
  free(c->text);
  c->f = NULL;
  c->text = NULL;
}

// The next line that is not blank or a comment, or NULL at the end.
static char* csvNext(Csv* c) {
  char* s;
  while ((s = nextLine(&c->p, c->end)) != NULL) {
    c->line++;
    if (!skippable(s)) return s;
  }
  return NULL;
}

// Open a CSV and find its header line (*head); `hint` says what the header should be.
static aswStatus csvOpen(Csv* c, const char* path, const char* what, const char* hint, char** head,
                         aswError* err) {
  memset(c, 0, sizeof(*c));
  size_t len;
  aswStatus st = readText(&c->text, &len, path, what, err);
  if (st != ASW_OK) return st;
  c->p = c->text;
  c->end = c->text + len;
  c->f = malloc(sizeof(char*) * kMaxFields);
  if (!c->f) {
    csvClose(c);
    return fail(err, ASW_ERR_NOMEM, path, 0, "out of memory");
  }
  *head = csvNext(c);
  if (!*head) {
    csvClose(c);
    return fail(err, ASW_ERR_PARSE, path, c->line, "no header: %s", hint);
  }
  return ASW_OK;
}

// The message for a time that does not increase.
static aswStatus timeFail(aswError* err, const char* path, int line, int col, double t,
                          double prev) {
  return fail(err, ASW_ERR_PARSE, path, line,
              "column %d 'time_s': %.9g does not come after the previous time %.9g (time must "
              "increase)",
              col, t, prev);
}

static aswStatus csvRecording(aswsEmgRec* r, const char* path, aswError* err) {
  Csv csv;
  char* s;
  aswStatus st =
      csvOpen(&csv, path, "EMG recording", "an EMG CSV starts with 'time_s,CHANNEL,...'", &s, err);
  if (st != ASW_OK) return st;
  char** f = csv.f;
  const char delim = delimiterOf(s);
  int nf = splitFields(s, delim, f, kMaxFields);
  if (nf == -1) {
    st = fail(err, ASW_ERR_PARSE, path, csv.line, "unterminated quote in the header");
    goto done;
  }
  if (nf == -2 || nf - 1 > ASWS_EMG_MAXCH) {
    st = fail(err, ASW_ERR_RANGE, path, csv.line, "more than %d channels", ASWS_EMG_MAXCH);
    goto done;
  }
  if (nf < 2) {
    st = fail(err, ASW_ERR_PARSE, path, csv.line,
              "the header names %d column: an EMG CSV needs the time and at least one channel "
              "('time_s,CHANNEL,...')",
              nf);
    goto done;
  }
  if (strcmp(f[0], "time_s") != 0 && strcmp(f[0], "time") != 0) {
    st = fail(err, ASW_ERR_PARSE, path, csv.line,
              "column 1 is '%s': the first column must be the time in seconds, 'time_s'",
              show(f[0]).s);
    goto done;
  }
  r->nch = nf - 1;
  for (int c = 0; c < r->nch; c++) {
    const char* nm = f[c + 1];
    if (nm[0] == '\0' || strlen(nm) >= ASWS_EMG_NAME) {
      st = fail(err, ASW_ERR_PARSE, path, csv.line,
                "column %d: a channel name of 1 to %d characters, got '%s'", c + 2,
                ASWS_EMG_NAME - 1, show(nm).s);
      goto done;
    }
    for (int k = 0; k < c; k++) {
      if (strcmp(r->name[k], nm) == 0) {
        st = fail(err, ASW_ERR_PARSE, path, csv.line,
                  "column %d: channel '%s' named twice (columns %d and %d)", c + 2, show(nm).s,
                  k + 2, c + 2);
        goto done;
      }
    }
    snprintf(r->name[c], sizeof(r->name[c]), "%s", nm);
  }
  const size_t cap = countLines(csv.p, csv.end);
  if ((long long)cap * r->nch > ASWS_EMG_MAX_VALUES) {
    st = fail(err, ASW_ERR_RANGE, path, 0,
              "%zu rows of %d channels: more than the %lld samples allowed (split the recording)",
              cap, r->nch, ASWS_EMG_MAX_VALUES);
    goto done;
  }
  r->t = malloc(sizeof(double) * cap);
  r->x = malloc(sizeof(double) * cap * (size_t)r->nch);
  if (!r->t || !r->x) {
    st = fail(err, ASW_ERR_NOMEM, path, 0, "out of memory for %zu rows", cap);
    goto done;
  }
  size_t n = 0;
  double dt0 = 0;
  r->uniform = 1;
  while ((s = csvNext(&csv)) != NULL) {
    int k = splitFields(s, delim, f, kMaxFields);
    if (k == -1) {
      st = fail(err, ASW_ERR_PARSE, path, csv.line, "unterminated quote");
      goto done;
    }
    if (k != nf) {
      st = fail(err, ASW_ERR_PARSE, path, csv.line, "%d fields, the header has %d (%s)",
                k < 0 ? kMaxFields : k, nf, k < nf ? "a missing column" : "an extra column");
      goto done;
    }
    for (int c = 0; c < nf; c++) {
      double v;
      int pc = parseCell(f[c], &v);
      if (pc != 0) {
        st = fail(err, ASW_ERR_PARSE, path, csv.line, "column %d '%s': '%s' %s", c + 1,
                  c == 0 ? "time_s" : show(r->name[c - 1]).s, show(f[c]).s, cellProblem(pc));
        goto done;
      }
      if (c == 0) {
        r->t[n] = v;
      } else {
        r->x[(size_t)(c - 1) * cap + n] = v;
      }
    }
    if (n > 0) {
      const double dt = r->t[n] - r->t[n - 1];
      if (!(dt > 0)) {
        st = timeFail(err, path, csv.line, 1, r->t[n], r->t[n - 1]);
        goto done;
      }
      if (n == 1) dt0 = dt;
      if (r->uniform && (dt < 0.5 * dt0 || dt > 1.5 * dt0)) {
        r->uniform = 0;
        r->uneven_line = csv.line;
      }
    }
    n++;
  }
  if (n < 2) {
    st = fail(err, ASW_ERR_PARSE, path, csv.line, "%zu samples: a recording needs at least 2", n);
    goto done;
  }
  // Channel-major with the row capacity as stride: pack to n.
  for (int c = 1; c < r->nch; c++) {
    memmove(r->x + (size_t)c * n, r->x + (size_t)c * cap, n * sizeof(double));
  }
  r->n = n;
  r->fs = (double)(n - 1) / (r->t[n - 1] - r->t[0]);
  for (int c = 0; c < r->nch; c++)
    r->ch_fs[c] = r->fs;
  snprintf(r->format, sizeof(r->format), "CSV");
  st = ASW_OK;
done:
  csvClose(&csv);
  return st;
}

//------------------------------------------------------------------------------------------------
// Other formats, through libbiosig

static aswStatus biosigFail(aswError* err, HDRTYPE* h, const char* path, const char* what) {
  char* m = h ? biosig_get_errormsg(h) : NULL;
  char text[300];
  size_t ml = m ? strlen(m) : 0;
  while (ml > 0 && isspace((unsigned char)m[ml - 1]))
    ml--;
  aswio_printable(text, sizeof(text), m ? m : "out of memory", m ? (ml < 70 ? ml : 70) : 13, 0);
  free(m);
  return fail(err, ASW_ERR_PARSE, path, 0, "%s (biosig: %s)", what, text);
}

static aswStatus biosigRecording(aswsEmgRec* r, const char* path, aswError* err) {
  char msg[700];
  struct stat fst;
  int io = aswio_checkInput(path, ASWS_EMG_MAX_BYTES, "EMG recording", msg, sizeof(msg));
  if (io != ASWIO_OK) {
    return fail(err, io == ASWIO_EBAD ? ASW_ERR_INVALID : ASW_ERR_IO, path, 0, "%s", msg);
  }
  if (stat(path, &fst) != 0)
    return fail(err, ASW_ERR_IO, path, 0, "cannot read: %s", strerror(errno));
  HDRTYPE* h = sopen(path, "r", NULL);
  if (!h || biosig_check_error(h)) {
    aswStatus st = biosigFail(err, h, path,
                              "not a recording biosig can read (EDF, BDF, GDF, ...; a CSV must be "
                              "named .csv)");
    if (h) {
      sclose(h);
      destructHDR(h);
    }
    return st;
  }
  aswStatus st = ASW_OK;
  const enum FileFormat ff = biosig_get_filetype(h);
  snprintf(r->format, sizeof(r->format), "%s", GetFileTypeString(ff));
  const long ns = biosig_get_number_of_channels(h);
  const size_t nrec = biosig_get_number_of_records(h);
  const size_t n = biosig_get_number_of_samples(h);
  const double fs = biosig_get_samplerate(h);
  if (ns < 1 || ns > ASWS_EMG_MAXCH) {
    st = fail(err, ASW_ERR_RANGE, path, 0, "%ld channels: 1 to %d allowed", ns, ASWS_EMG_MAXCH);
    goto done;
  }
  if (n < 2 || !(fs > 0) || !isfinite(fs)) {
    st = fail(err, ASW_ERR_PARSE, path, 0,
              "%zu samples at %g Hz: not a recording of 2 samples or more", n, fs);
    goto done;
  }
  if ((long long)n * ns > ASWS_EMG_MAX_VALUES) {
    st = fail(err, ASW_ERR_RANGE, path, 0,
              "%zu samples of %ld channels: more than the %lld samples allowed", n, ns,
              ASWS_EMG_MAX_VALUES);
    goto done;
  }
  // A block format whose file is shorter than its header says: refused here, since biosig's
  // sread would print a warning and return fewer blocks.
  if ((ff == EDF || ff == BDF || ff == GDF) && h->AS.bpb > 0 &&
      (double)h->HeadLen + (double)nrec * h->AS.bpb > (double)fst.st_size) {
    st = fail(err, ASW_ERR_PARSE, path, 0,
              "truncated: the header announces %zu data records of %u bytes after %u header bytes "
              "(%.0f bytes), the file has %lld",
              nrec, h->AS.bpb, h->HeadLen, (double)h->HeadLen + (double)nrec * h->AS.bpb,
              (long long)fst.st_size);
    goto done;
  }
  biosig_reset_flag(h, BIOSIG_FLAG_ROW_BASED_CHANNELS);
  const size_t got = sread(NULL, 0, nrec, h);
  if (biosig_check_error(h) || got != nrec) {
    st = got != nrec ? fail(err, ASW_ERR_PARSE, path, 0, "truncated: %zu of %zu data records read",
                            got, nrec)
                     : biosigFail(err, h, path, "cannot read the samples");
    goto done;
  }
  biosig_data_type* data = NULL;
  size_t rows = 0, cols = 0;
  biosig_get_datablock(h, &data, &rows, &cols);
  if (!data || rows < 2 || cols < 1 || cols > (size_t)ns) {
    st = fail(err, ASW_ERR_PARSE, path, 0, "no samples");
    goto done;
  }
  r->t = malloc(sizeof(double) * rows);
  r->x = malloc(sizeof(double) * rows * cols);
  if (!r->t || !r->x) {
    st = fail(err, ASW_ERR_NOMEM, path, 0, "out of memory for %zu samples", rows);
    goto done;
  }
  // The channels that are on, in order, are the columns of the data block.
  int c = 0;
  for (long k = 0; k < ns && c < (int)cols; k++) {
    CHANNEL_TYPE* ch = biosig_get_channel(h, (int)k);
    if (!ch || !ch->OnOff) continue;
    const char* lab = biosig_channel_get_label(ch);
    size_t ll = lab ? strlen(lab) : 0;
    while (ll > 0 && lab[ll - 1] == ' ')
      ll--;  // EDF pads labels with spaces
    if (ll == 0 || ll >= ASWS_EMG_NAME) {
      st = fail(err, ASW_ERR_PARSE, path, 0, "channel %d: a label of 1 to %d characters, got '%s'",
                c + 1, ASWS_EMG_NAME - 1, show(lab ? lab : "").s);
      goto done;
    }
    memcpy(r->name[c], lab, ll);
    r->name[c][ll] = '\0';
    for (int j = 0; j < c; j++) {
      if (strcmp(r->name[j], r->name[c]) == 0) {
        st = fail(err, ASW_ERR_PARSE, path, 0, "channel %d: label '%s' also names channel %d",
                  c + 1, show(r->name[c]).s, j + 1);
        goto done;
      }
    }
    const char* pd = biosig_channel_get_physdim(ch);
    snprintf(r->unit[c], sizeof(r->unit[c]), "%s", pd ? pd : "");
    r->ch_fs[c] = biosig_get_channel_samplerate(h, (int)k);
    const double* col = data + (size_t)c * rows;
    for (size_t i = 0; i < rows; i++) {
      if (!isfinite(col[i])) {
        st = fail(err, ASW_ERR_PARSE, path, 0,
                  "channel %d '%s': sample %zu (t = %.6g s) is not a finite number", c + 1,
                  show(r->name[c]).s, i + 1, (double)i / fs);
        goto done;
      }
    }
    memcpy(r->x + (size_t)c * rows, col, rows * sizeof(double));
    c++;
  }
  if (c < 1) {
    st = fail(err, ASW_ERR_PARSE, path, 0, "no signal channel");
    goto done;
  }
  r->nch = c;
  r->n = rows;
  r->fs = fs;
  r->uniform = 1;
  for (size_t i = 0; i < rows; i++)
    r->t[i] = (double)i / fs;
done:
  sclose(h);
  destructHDR(h);
  return st;
}

aswStatus asws_emgRead(aswsEmgRec* r, const char* path, aswError* err) {
  memset(r, 0, sizeof(*r));
  snprintf(r->path, sizeof(r->path), "%s", path);
  const int csv = endsWith(path, ".csv") || endsWith(path, ".tsv") || endsWith(path, ".txt");
  aswStatus st = csv ? csvRecording(r, path, err) : biosigRecording(r, path, err);
  if (st != ASW_OK) {
    asws_emgFree(r);
    snprintf(r->path, sizeof(r->path), "%s", path);
  }
  return st;
}

void asws_emgFree(aswsEmgRec* r) {
  free(r->t);
  free(r->x);
  r->t = r->x = NULL;
  r->n = 0;
  r->nch = 0;
}

int asws_emgChannel(const aswsEmgRec* r, const char* name) {
  for (int c = 0; c < r->nch; c++) {
    if (strcmp(r->name[c], name) == 0) return c;
  }
  return -1;
}

//------------------------------------------------------------------------------------------------
// EDF writer (libbiosig)

// The physical range of a channel whose largest magnitude is m: m rounded up to the most
// significant digits that "-m" fits in EDF's 8-character field (biosig warns on stderr and
// truncates otherwise).
static double edfRange(double m) {
  if (!(m > 0) || !isfinite(m)) return 1;
  for (int p = 7; p >= 1; p--) {
    const double q = pow(10, floor(log10(m)) - p + 1);
    const double up = ceil(m / q) * q;
    char s[64];
    snprintf(s, sizeof(s), "-%.*g", p, up);
    if (strlen(s) <= 8 && strtod(s + 1, NULL) >= m) return strtod(s + 1, NULL);
  }
  return m;
}

aswStatus asws_emgWriteEdf(const aswsEmgRec* r, const char* path, aswError* err) {
  if (!r->uniform || !(r->fs > 0) || r->n < 2 || r->nch < 1) {
    return fail(err, ASW_ERR_INVALID, path, 0, "an EDF file holds evenly sampled channels");
  }
  const double rate = floor(r->fs + 0.5);
  const size_t spr = (size_t)rate;  // one-second records
  if (fabs(rate - r->fs) > 1e-6 * r->fs || spr < 1 || r->n % spr != 0) {
    return fail(err, ASW_ERR_INVALID, path, 0,
                "EDF records of one second need a whole sampling rate and whole seconds "
                "(%g Hz, %zu samples)",
                r->fs, r->n);
  }
  // The tmp is created here with O_EXCL (aswio_outOpen), closed, and written by biosig, which
  // opens the name itself; it is checked to be the same file afterwards, then published.
  char msg[4600];
  aswioOut o;
  int io = aswio_outOpen(&o, path, msg, sizeof(msg));
  if (io != ASWIO_OK)
    return fail(err, io == ASWIO_EBAD ? ASW_ERR_INVALID : ASW_ERR_IO, path, 0, "%s", msg);
  struct stat st0, st1;
  if (fstat(fileno(o.f), &st0) != 0) {
    aswio_outAbort(&o);
    return fail(err, ASW_ERR_IO, path, 0, "cannot write: %s", strerror(errno));
  }
  fclose(o.f);
  o.f = NULL;
  aswStatus st = ASW_OK;
  HDRTYPE* h = constructHDR((unsigned)r->nch, 0);
  double* buf = malloc(sizeof(double) * r->n * (size_t)r->nch);
  if (!h || !buf) {
    st = fail(err, ASW_ERR_NOMEM, path, 0, "out of memory");
    goto out;
  }
  biosig_set_filetype(h, EDF);  // biosig writes EDF+ (continuous)
  biosig_set_samplerate(h, rate);
  biosig_set_number_of_samples(h, (ssize_t)(r->n / spr), (ssize_t)spr);
  // constructHDR records the login name as the technician and destructHDR frees the field, so
  // the old string is freed here and a copy stored in its place (what biosig_set_technician
  // does; stored directly, the handover of the copy is plain to see).
  char* tech = strdup("armsweep");
  if (!tech) {
    st = fail(err, ASW_ERR_NOMEM, path, 0, "out of memory");
    goto out;
  }
  free(h->ID.Technician);
  h->ID.Technician = tech;
  for (int c = 0; c < r->nch; c++) {
    CHANNEL_TYPE* ch = biosig_get_channel(h, c);
    const double* x = r->x + (size_t)c * r->n;
    double m = 0;
    for (size_t i = 0; i < r->n; i++)
      m = fmax(m, fabs(x[i]));
    m = edfRange(m);
    biosig_channel_set_label(ch, r->name[c]);
    // biosig's unit table spells the degree "degree"; a unit it does not know is written "?".
    const char* u = strcmp(r->unit[c], "deg") == 0 ? "degree" : r->unit[c];
    biosig_channel_set_physdimcode(ch, PhysDimCode(u));
    // Not biosig's defaults for EEG (an Ag-AgCl transducer, 0.16-70 Hz with a 50 Hz notch):
    // no transducer is known, and no filter beyond the sampling (DC to Nyquist, no notch).
    biosig_channel_set_transducer(ch, "");
    biosig_channel_set_filter(ch, rate / 2, 0, (double)NAN);
    biosig_channel_set_scaling(ch, m, -m, 32767, -32768);
    biosig_channel_set_datatype(ch, 3);  // int16
    biosig_channel_set_samples_per_record(ch, spr);
    ch->OnOff = 1;
    // The digital values, rounded to nearest here: given physical values, biosig's swrite
    // truncates toward zero (errors up to a whole step). phys = -m + (d + 32768) * 2m / 65535.
    double* d = buf + (size_t)c * r->n;
    for (size_t i = 0; i < r->n; i++) {
      d[i] = fmin(32767, fmax(-32768, floor((x[i] + m) * 65535 / (2 * m) - 32768 + 0.5)));
    }
  }
  biosig_set_flag(h, BIOSIG_FLAG_UCAL);  // swrite takes the digital values
  HDRTYPE* h0 = h;
  h = sopen(o.tmp, "w", h);
  if (!h) h = h0;
  if (biosig_check_error(h)) {
    st = biosigFail(err, h, path, "cannot write the EDF file");
    goto out;
  }
  if (swrite(buf, r->n / spr, h) != r->n / spr || biosig_check_error(h)) {
    st = biosigFail(err, h, path, "writing the samples failed");
  }
out:
  if (h) {
    if (sclose(h) != 0 && st == ASW_OK)
      st = fail(err, ASW_ERR_IO, path, 0, "closing the EDF file failed");
    destructHDR(h);
  }
  free(buf);
  if (st == ASW_OK && (lstat(o.tmp, &st1) != 0 || !S_ISREG(st1.st_mode) ||
                       st1.st_ino != st0.st_ino || st1.st_dev != st0.st_dev)) {
    st = fail(err, ASW_ERR_IO, path, 0, "'%s' was replaced while it was written", o.tmp);
  }
  if (st != ASW_OK) {
    unlink(o.tmp);
    return st;
  }
  io = aswio_publish(o.tmp, path, msg, sizeof(msg));
  if (io != ASWIO_OK) return fail(err, ASW_ERR_IO, path, 0, "%s", msg);
  return ASW_OK;
}

//------------------------------------------------------------------------------------------------
// The case CSV

aswStatus asws_emgReadCase(aswsEmgCase* cs, const char* path, aswError* err) {
  memset(cs, 0, sizeof(*cs));
  snprintf(cs->path, sizeof(cs->path), "%s", path);
  Csv csv;
  char* s;
  aswStatus st =
      csvOpen(&csv, path, "case CSV",
              "a case CSV ('armsweep case -o') starts with 'time_s,theta_deg,...'", &s, err);
  if (st != ASW_OK) return st;
  char** f = csv.f;
  int nf = 0, ct = -1, cth = -1;
  int cact[ASWS_EMG_MAXMUS] = {0};  // [0, cs->nmus) set from the header
  nf = splitFields(s, ',', f, kMaxFields);
  if (nf < 0) {
    st = fail(err, ASW_ERR_PARSE, path, csv.line, "%s in the header",
              nf == -1 ? "unterminated quote" : "too many columns");
    goto done;
  }
  for (int c = 0; c < nf; c++) {
    if (strcmp(f[c], "time_s") == 0) ct = c;
    if (strcmp(f[c], "theta_deg") == 0) cth = c;
    if (strncmp(f[c], "act_", 4) == 0 && strcmp(f[c], "act_status") != 0) {
      const char* nm = f[c] + 4;
      if (cs->nmus == ASWS_EMG_MAXMUS || nm[0] == '\0' || strlen(nm) >= ASWS_EMG_NAME) {
        st = fail(err, ASW_ERR_PARSE, path, csv.line,
                  "column %d '%s': at most %d muscles of 1 to %d characters", c + 1, show(f[c]).s,
                  ASWS_EMG_MAXMUS, ASWS_EMG_NAME - 1);
        goto done;
      }
      cact[cs->nmus] = c;
      snprintf(cs->name[cs->nmus++], ASWS_EMG_NAME, "%s", nm);
    }
  }
  if (ct < 0 || cth < 0 || cs->nmus == 0) {
    st = fail(err, ASW_ERR_PARSE, path, csv.line,
              "no column '%s': a case CSV ('armsweep case -o', with loads) has time_s, theta_deg "
              "and act_<muscle> columns",
              ct < 0    ? "time_s"
              : cth < 0 ? "theta_deg"
                        : "act_<muscle>");
    goto done;
  }
  const size_t cap = countLines(csv.p, csv.end);
  if ((long long)cap * (cs->nmus + 2) > ASWS_EMG_MAX_VALUES) {
    st = fail(err, ASW_ERR_RANGE, path, 0, "%zu rows: more than the %lld values allowed", cap,
              ASWS_EMG_MAX_VALUES);
    goto done;
  }
  cs->t = malloc(sizeof(double) * cap);
  cs->theta = malloc(sizeof(double) * cap);
  cs->act = malloc(sizeof(double) * cap * (size_t)cs->nmus);
  if (!cs->t || !cs->theta || !cs->act) {
    st = fail(err, ASW_ERR_NOMEM, path, 0, "out of memory for %zu rows", cap);
    goto done;
  }
  size_t n = 0;
  while ((s = csvNext(&csv)) != NULL) {
    int k = splitFields(s, ',', f, kMaxFields);
    if (k != nf) {
      st = fail(err, ASW_ERR_PARSE, path, csv.line, "%d fields, the header has %d (%s)",
                k < 0 ? 0 : k, nf,
                k < 0    ? "unterminated quote"
                : k < nf ? "a missing column"
                         : "an extra column");
      goto done;
    }
    double v;
    int pc = parseCell(f[ct], &v);
    if (pc != 0) {
      st = fail(err, ASW_ERR_PARSE, path, csv.line, "column %d 'time_s': '%s' %s", ct + 1,
                show(f[ct]).s, cellProblem(pc));
      goto done;
    }
    if (n > 0 && !(v > cs->t[n - 1])) {
      st = timeFail(err, path, csv.line, ct + 1, v, cs->t[n - 1]);
      goto done;
    }
    cs->t[n] = v;
    pc = parseCell(f[cth], &v);
    if (pc != 0) {
      st = fail(err, ASW_ERR_PARSE, path, csv.line, "column %d 'theta_deg': '%s' %s", cth + 1,
                show(f[cth]).s, cellProblem(pc));
      goto done;
    }
    cs->theta[n] = aswu_deg(v);
    for (int m = 0; m < cs->nmus; m++) {
      const int c = cact[m];
      pc = parseCell(f[c], &v);
      // An unsolved frame has no activations ("nan"): kept, and left out of the comparison.
      if (pc != 0 && !(pc == 3 && isnan(v))) {
        st = fail(err, ASW_ERR_PARSE, path, csv.line, "column %d 'act_%s': '%s' %s", c + 1,
                  show(cs->name[m]).s, show(f[c]).s, cellProblem(pc));
        goto done;
      }
      cs->act[(size_t)m * cap + n] = v;
    }
    n++;
  }
  if (n < 3) {
    st = fail(err, ASW_ERR_PARSE, path, csv.line, "%zu frames: a case CSV needs at least 3", n);
    goto done;
  }
  for (int m = 1; m < cs->nmus; m++) {
    memmove(cs->act + (size_t)m * n, cs->act + (size_t)m * cap, n * sizeof(double));
  }
  cs->n = n;
  st = ASW_OK;
done:
  csvClose(&csv);
  if (st != ASW_OK) asws_emgFreeCase(cs);
  return st;
}

void asws_emgFreeCase(aswsEmgCase* c) {
  free(c->t);
  free(c->theta);
  free(c->act);
  c->t = c->theta = c->act = NULL;
  c->n = 0;
}

void asws_emgCasePred(const aswsEmgCase* c, aswsEmgPred* p) {
  memset(p, 0, sizeof(*p));
  p->source = c->path;
  p->n = c->n;
  p->t = c->t;
  p->theta = c->theta;
  p->nmus = c->nmus;
  for (int m = 0; m < c->nmus; m++) {
    p->name[m] = c->name[m];
    p->act[m] = c->act + (size_t)m * c->n;
  }
}
