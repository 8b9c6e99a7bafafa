// doc.c: string buffer, tables and their HTML, Markdown and CSV renderings.
#include "doc.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armsweep_io.h"

//------------------------------------------------------------------------------------------------
// Buffer

static int grow(aswrBuf* b, size_t need) {
  if (b->oom) return -1;
  if (b->len + need + 1 <= b->cap) return 0;
  size_t cap = b->cap ? b->cap : 4096;
  while (cap < b->len + need + 1)
    cap *= 2;
  char* s = realloc(b->s, cap);
  if (!s) {
    b->oom = 1;
    return -1;
  }
  b->s = s;
  b->cap = cap;
  return 0;
}

void aswr_bufPuts(aswrBuf* b, const char* s) {
  size_t n = strlen(s);
  if (grow(b, n) != 0) return;
  memcpy(b->s + b->len, s, n + 1);
  b->len += n;
}

void aswr_bufPrintf(aswrBuf* b, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  char small[512];
  int n = vsnprintf(small, sizeof(small), fmt, ap);
  va_end(ap);
  if (n < 0) return;
  if ((size_t)n < sizeof(small)) {
    aswr_bufPuts(b, small);
    return;
  }
  if (grow(b, (size_t)n) != 0) return;
  va_start(ap, fmt);
  vsnprintf(b->s + b->len, (size_t)n + 1, fmt, ap);
  va_end(ap);
  b->len += (size_t)n;
}

void aswr_bufEsc(aswrBuf* b, const char* s) {
  for (const char* p = s; *p; p++) {
    switch (*p) {
      case '&':
        aswr_bufPuts(b, "&amp;");
        break;
      case '<':
        aswr_bufPuts(b, "&lt;");
        break;
      case '>':
        aswr_bufPuts(b, "&gt;");
        break;
      case '"':
        aswr_bufPuts(b, "&quot;");
        break;
      case '\'':
        aswr_bufPuts(b, "&#39;");
        break;
      default: {
        char c[2] = {*p, '\0'};
        aswr_bufPuts(b, c);
      }
    }
  }
}

void aswr_bufFree(aswrBuf* b) {
  free(b->s);
  memset(b, 0, sizeof(*b));
}

//------------------------------------------------------------------------------------------------
// Tables

void aswr_fmtNum(char* out, size_t cap, double v, int dec) {
  if (!isfinite(v)) {
    if (cap) out[0] = '\0';
    return;
  }
  snprintf(out, cap, "%.*f", dec, v);
  if (out[0] == '-' && strtod(out, NULL) == 0) memmove(out, out + 1, strlen(out));
}

void aswr_tableInit(aswrTable* t, const char* id, const char* caption, int ncol) {
  memset(t, 0, sizeof(*t));
  snprintf(t->id, sizeof(t->id), "%s", id);
  snprintf(t->caption, sizeof(t->caption), "%s", caption);
  t->ncol = ncol < 24 ? ncol : 24;
}

void aswr_tableFree(aswrTable* t) {
  free(t->cells);
  memset(t, 0, sizeof(*t));
}

aswrCell* aswr_tableRow(aswrTable* t) {
  if (t->oom) return NULL;
  if (t->nrow == t->caprow) {
    int cap = t->caprow ? 2 * t->caprow : 16;
    aswrCell* c = realloc(t->cells, (size_t)cap * (size_t)t->ncol * sizeof(aswrCell));
    if (!c) {
      t->oom = 1;
      return NULL;
    }
    t->cells = c;
    t->caprow = cap;
  }
  aswrCell* row = t->cells + (size_t)t->nrow * (size_t)t->ncol;
  memset(row, 0, (size_t)t->ncol * sizeof(aswrCell));
  t->nrow++;
  return row;
}

void aswr_cellText(aswrCell* c, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(c->text, sizeof(c->text), fmt, ap);
  va_end(ap);
  c->nnum = 0;
}

void aswr_cellNum(aswrCell* c, double v, int dec, const char* src, int64_t i0, int i1,
                  double scale) {
  if (c->nnum >= ASWR_CELL_NUMS) return;
  aswrNum* n = &c->num[c->nnum++];
  memset(n, 0, sizeof(*n));
  aswr_fmtNum(n->text, sizeof(n->text), v, dec);
  snprintf(n->src, sizeof(n->src), "%s", src ? src : "");
  if (i1 >= 0) {
    snprintf(n->idx, sizeof(n->idx), "%lld,%d", (long long)i0, i1);
  } else {
    snprintf(n->idx, sizeof(n->idx), "%lld", (long long)i0);
  }
  n->scale = scale;
}

void aswr_cellInt(aswrCell* c, long long v, const char* cls) {
  snprintf(c->text, sizeof(c->text), "%lld", v);
  snprintf(c->cls, sizeof(c->cls), "%s", cls ? cls : "");
  c->nnum = 0;
}

void aswr_cellAgg(aswrCell* c, double v, int dec, const char* src, const char* agg, int subject) {
  aswr_cellNum(c, v, dec, src, subject, -1, 1.0);
  snprintf(c->num[c->nnum - 1].agg, sizeof(c->num[0].agg), "%s", agg);
}

// The HTML of one number: a span (or the cell itself) with its source; U+2212 for minus.
static void htmlNumText(aswrBuf* b, const char* text) {
  if (!text[0]) {
    aswr_bufPuts(b, "\xe2\x80\x94");  // em dash: no value
    return;
  }
  if (text[0] == '-') {
    aswr_bufPuts(b, "\xe2\x88\x92");
    text++;
  }
  aswr_bufEsc(b, text);
}

static void htmlNumAttrs(aswrBuf* b, const aswrNum* n) {
  if (!n->src[0]) return;
  aswr_bufPuts(b, " data-src=\"");
  aswr_bufEsc(b, n->src);
  aswr_bufPrintf(b, "\" data-idx=\"%s\"", n->idx);
  if (n->scale != 1.0 && n->scale != 0.0) aswr_bufPrintf(b, " data-scale=\"%g\"", n->scale);
  if (n->agg[0]) aswr_bufPrintf(b, " data-agg=\"%s\"", n->agg);
}

static void htmlCell(aswrBuf* b, const aswrCell* c, int th) {
  const char* tag = th ? "th" : "td";
  aswr_bufPrintf(b, "<%s%s", tag, th ? " scope=\"row\"" : "");
  if (c->cls[0]) aswr_bufPrintf(b, " class=\"%s\"", c->cls);
  if (c->nnum == 1 && c->suffix[0] && c->num[0].text[0]) {
    // The number in its own span with its source, the words after it outside.
    aswr_bufPuts(b, "><span");
    htmlNumAttrs(b, &c->num[0]);
    aswr_bufPuts(b, ">");
    htmlNumText(b, c->num[0].text);
    aswr_bufPuts(b, "</span> ");
    aswr_bufEsc(b, c->suffix);
  } else if (c->nnum == 1) {
    htmlNumAttrs(b, &c->num[0]);
    if (!c->num[0].text[0]) aswr_bufPuts(b, " data-missing=\"1\"");
    aswr_bufPuts(b, ">");
    htmlNumText(b, c->num[0].text);
  } else if (c->nnum == 2) {
    aswr_bufPuts(b, ">");
    for (int i = 0; i < 2; i++) {
      if (i) aswr_bufPuts(b, " \xe2\x80\xa6 ");
      aswr_bufPuts(b, "<span");
      htmlNumAttrs(b, &c->num[i]);
      aswr_bufPuts(b, ">");
      htmlNumText(b, c->num[i].text);
      aswr_bufPuts(b, "</span>");
    }
  } else {
    aswr_bufPuts(b, ">");
    aswr_bufEsc(b, c->text);
  }
  aswr_bufPrintf(b, "</%s>", tag);
}

static void renderHtml(aswrBuf* b, const aswrTable* t) {
  aswr_bufPrintf(b, "<div class=\"tablewrap\"><table id=\"t-%s\">", t->id);
  if (t->caption[0]) {
    aswr_bufPuts(b, "<caption>");
    aswr_bufEsc(b, t->caption);
    aswr_bufPuts(b, "</caption>");
  }
  aswr_bufPuts(b, "<thead><tr>");
  for (int j = 0; j < t->ncol; j++) {
    aswr_bufPuts(b, "<th scope=\"col\">");
    aswr_bufEsc(b, t->head[j]);
    aswr_bufPuts(b, "</th>");
  }
  aswr_bufPuts(b, "</tr></thead><tbody>\n");
  for (int i = 0; i < t->nrow; i++) {
    aswr_bufPuts(b, "<tr>");
    for (int j = 0; j < t->ncol; j++) {
      htmlCell(b, &t->cells[(size_t)i * (size_t)t->ncol + (size_t)j], j == 0 && t->rowhead);
    }
    aswr_bufPuts(b, "</tr>\n");
  }
  aswr_bufPuts(b, "</tbody></table></div>\n");
}

// Plain text of a cell (ASCII minus; numbers joined by " .. ").
static void cellPlain(char* out, size_t cap, const aswrCell* c) {
  if (c->nnum == 0) {
    snprintf(out, cap, "%s", c->text);
  } else if (c->nnum == 1) {
    snprintf(out, cap, "%s%s%s", c->num[0].text, c->suffix[0] && c->num[0].text[0] ? " " : "",
             c->num[0].text[0] ? c->suffix : "");
  } else {
    snprintf(out, cap, "%s .. %s", c->num[0].text, c->num[1].text);
  }
}

// Markdown text: the characters that start inline markup or raw HTML (\ ` * _ [ ] < > | ~ &)
// are backslash-escaped, which CommonMark allows for any ASCII punctuation, so that a subject
// name or a description cannot inject HTML, links or emphasis; line breaks become spaces. At
// the start of a block (line_start) the characters that open one (# + - = and "1." / "1)")
// are escaped too.
static void mdEsc(aswrBuf* b, const char* s, int line_start) {
  const char* p = s;
  if (line_start) {
    size_t digits = strspn(p, "0123456789");
    if (strchr("#+-=", *p) && *p) {
      aswr_bufPuts(b, "\\");
    } else if (digits > 0 && (p[digits] == '.' || p[digits] == ')')) {
      aswr_bufPrintf(b, "%.*s\\", (int)digits, p);
      p += digits;
    }
  }
  for (; *p; p++) {
    if (strchr("\\`*_[]<>|~&", *p)) {
      char c[3] = {'\\', *p, '\0'};
      aswr_bufPuts(b, c);
    } else if (*p == '\n' || *p == '\r') {
      aswr_bufPuts(b, " ");
    } else {
      char c[2] = {*p, '\0'};
      aswr_bufPuts(b, c);
    }
  }
}

static void renderMd(aswrBuf* b, const aswrTable* t) {
  if (t->caption[0]) {
    mdEsc(b, t->caption, 1);
    aswr_bufPuts(b, "\n\n");
  }
  aswr_bufPuts(b, "|");
  for (int j = 0; j < t->ncol; j++) {
    aswr_bufPuts(b, " ");
    mdEsc(b, t->head[j], 0);
    aswr_bufPuts(b, " |");
  }
  aswr_bufPuts(b, "\n|");
  for (int j = 0; j < t->ncol; j++) {
    const aswrCell* c0 = t->nrow ? &t->cells[j] : NULL;
    aswr_bufPuts(b, c0 && c0->nnum > 0 ? "---:|" : "---|");
  }
  aswr_bufPuts(b, "\n");
  for (int i = 0; i < t->nrow; i++) {
    aswr_bufPuts(b, "|");
    for (int j = 0; j < t->ncol; j++) {
      char s[512];
      cellPlain(s, sizeof(s), &t->cells[(size_t)i * (size_t)t->ncol + (size_t)j]);
      aswr_bufPuts(b, " ");
      mdEsc(b, s, 0);
      aswr_bufPuts(b, " |");
    }
    aswr_bufPuts(b, "\n");
  }
  aswr_bufPuts(b, "\n");
}

// RFC 4180 quoting and no formula for a spreadsheet (aswio_csvField, docs/reports.md).
static void csvField(aswrBuf* b, const char* s) {
  char buf[2 * 512 + 8];
  aswio_csvField(buf, sizeof(buf), s);
  aswr_bufPuts(b, buf);
}

// CSV: each table starts with its header row "table,subject,<columns>"; every row repeats the
// table id and the subject, so the rows of one table can be filtered in a spreadsheet.
static void renderCsv(aswrDoc* d, const aswrTable* t) {
  aswrBuf* b = &d->out;
  if (d->ntables > 0) aswr_bufPuts(b, "\n");
  aswr_bufPuts(b, "table,section");
  for (int j = 0; j < t->ncol; j++) {
    aswr_bufPuts(b, ",");
    csvField(b, t->head[j]);
  }
  aswr_bufPuts(b, "\n");
  for (int i = 0; i < t->nrow; i++) {
    csvField(b, t->id);
    aswr_bufPuts(b, ",");
    csvField(b, d->subject);
    for (int j = 0; j < t->ncol; j++) {
      char s[512];
      cellPlain(s, sizeof(s), &t->cells[(size_t)i * (size_t)t->ncol + (size_t)j]);
      aswr_bufPuts(b, ",");
      csvField(b, s);
    }
    aswr_bufPuts(b, "\n");
  }
}

//------------------------------------------------------------------------------------------------
// Document stream

void aswr_docHeading(aswrDoc* d, int level, const char* id, const char* text) {
  if (d->format == ASWR_FMT_HTML) {
    aswr_bufPrintf(&d->out, "<h%d", level);
    if (id && id[0]) {
      aswr_bufPuts(&d->out, " id=\"");
      aswr_bufEsc(&d->out, id);
      aswr_bufPuts(&d->out, "\"");
    }
    aswr_bufPuts(&d->out, ">");
    aswr_bufEsc(&d->out, text);
    aswr_bufPrintf(&d->out, "</h%d>\n", level);
  } else if (d->format == ASWR_FMT_MD) {
    for (int i = 0; i < level; i++)
      aswr_bufPuts(&d->out, "#");
    aswr_bufPuts(&d->out, " ");
    mdEsc(&d->out, text, 0);
    aswr_bufPuts(&d->out, "\n\n");
  }
}

void aswr_docHtml(aswrDoc* d, const char* html) {
  if (d->format == ASWR_FMT_HTML) aswr_bufPuts(&d->out, html);
}

void aswr_docPara(aswrDoc* d, const char* text, int md_too) {
  if (d->format == ASWR_FMT_HTML) {
    aswr_bufPuts(&d->out, "<p>");
    aswr_bufEsc(&d->out, text);
    aswr_bufPuts(&d->out, "</p>\n");
  } else if (d->format == ASWR_FMT_MD && md_too) {
    mdEsc(&d->out, text, 1);
    aswr_bufPuts(&d->out, "\n\n");
  }
}

void aswr_docTable(aswrDoc* d, const aswrTable* t) {
  if (t->oom) d->out.oom = 1;
  if (d->format == ASWR_FMT_HTML) {
    renderHtml(&d->out, t);
  } else if (d->format == ASWR_FMT_MD) {
    renderMd(&d->out, t);
  } else {
    renderCsv(d, t);
  }
  d->ntables++;
}
