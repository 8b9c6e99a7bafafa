// doc.h: the report as a stream of headings, paragraphs, tables and figures, rendered as one
// self-contained HTML file, as Markdown tables or as CSV tables (docs/reports.md).
//
// Numbers in tables carry where they come from (dataset path and index in the results file,
// and the display scale); the HTML keeps that as data-src/data-idx/data-scale attributes, so a
// reader (and the tests) can check every number against the results.
#ifndef ASWR_DOC_H
#define ASWR_DOC_H

#include <stddef.h>
#include <stdint.h>

// A growing string. On allocation failure `oom` is set and further output is dropped.
typedef struct aswrBuf_ {
  char* s;
  size_t len, cap;
  int oom;
} aswrBuf;

void aswr_bufPuts(aswrBuf* b, const char* s);
void aswr_bufPrintf(aswrBuf* b, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
// HTML-escaped text (&, <, >, ", ').
void aswr_bufEsc(aswrBuf* b, const char* s);
void aswr_bufFree(aswrBuf* b);

// One number of a table cell: its text and its source in the results file.
typedef struct aswrNum_ {
  char text[48];  // as displayed, ASCII minus ("-12.5"); "" for a missing value
  char src[80];   // dataset path ("/metrics/demand_peak"), or "" (no source)
  char idx[40];   // index into it: "12" or "12,3"
  double scale;   // displayed = stored * scale (1 unless a unit is converted, 100 for %)
  char agg[12];   // "" (one element); "min", "max" or "distinct" over the cases of one
                  // subject (idx = subject index, -1 = every case)
} aswrNum;

enum { ASWR_CELL_NUMS = 2 };

typedef struct aswrCell_ {
  char text[400];  // plain text (when nnum == 0)
  int nnum;        // 1 or 2 numbers (joined by " … ") instead of text
  aswrNum num[ASWR_CELL_NUMS];
  char cls[16];     // CSS class ("pass", "fail", "rank", ...)
  char suffix[32];  // words after a single number, e.g. "(3 o'clock)" ("" for none)
} aswrCell;

typedef struct aswrTable_ {
  char id[48];  // short identifier (CSV first column, HTML id)
  char caption[400];
  int ncol;
  char head[24][96];  // column headers with units
  int rowhead;        // first column is a row header (<th>)
  int nrow, caprow;
  aswrCell* cells;  // [nrow][ncol]
  int oom;
} aswrTable;

void aswr_tableInit(aswrTable* t, const char* id, const char* caption, int ncol);
void aswr_tableFree(aswrTable* t);
// Append a row; returns its cells (ncol of them, cleared) or NULL when out of memory.
aswrCell* aswr_tableRow(aswrTable* t);

// Cell setters.
void aswr_cellText(aswrCell* c, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
// A number from the results: value v (already scaled) printed with `dec` decimals.
void aswr_cellNum(aswrCell* c, double v, int dec, const char* src, int64_t i0, int i1,
                  double scale);
// An integer count or ordinal without a source (ranks); cls marks it.
void aswr_cellInt(aswrCell* c, long long v, const char* cls);
// A derived number: minimum or maximum of a per-case dataset over one subject's cases.
void aswr_cellAgg(aswrCell* c, double v, int dec, const char* src, const char* agg, int subject);

enum { ASWR_FMT_HTML = 0, ASWR_FMT_MD = 1, ASWR_FMT_CSV = 2 };

// The output being built.
typedef struct aswrDoc_ {
  aswrBuf out;
  int format;
  char subject[64];  // current subject (CSV column), "" outside a subject's section
  int ntables;
} aswrDoc;

void aswr_docHeading(aswrDoc* d, int level, const char* id, const char* text);
// A paragraph of HTML (already escaped), HTML only.
void aswr_docHtml(aswrDoc* d, const char* html);
// A paragraph of plain text (escaped here); in Markdown too when md_too.
void aswr_docPara(aswrDoc* d, const char* text, int md_too);
void aswr_docTable(aswrDoc* d, const aswrTable* t);

// The number formatted with dec decimals into out ("" for NaN, no "-0").
void aswr_fmtNum(char* out, size_t cap, double v, int dec);

#endif  // ASWR_DOC_H
