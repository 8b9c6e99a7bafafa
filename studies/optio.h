// optio.h: the files of an optimization's run directory (studies/optio.c, docs/hdf5.md).
//
//   OUT/optimize.json      what the evaluations belong to: the study's canonical SHA-256, the
//                          section's, the inputs', the build's arithmetic (written once)
//   OUT/evaluations.jsonl  one line per finished evaluation, appended and fsynced
//   OUT/optimize.h5        the optima, the history and the runs (written at the end)
//   OUT/.optimize.lock     held while an optimization runs in OUT
//
// Internal to the optimizer (studies/optimize.c); prefix asws_.
#ifndef ASWS_OPTIO_H
#define ASWS_OPTIO_H

#include <stddef.h>

#include "optimize.h"

typedef struct aswsOptReplay_ aswsOptReplay;
typedef struct aswsOptLog_ aswsOptLog;

// Open run directory dir for study s (created when missing; its parent must exist): take its
// lock, check or write OUT/optimize.json, read OUT/evaluations.jsonl into *replay (a last line
// cut short by a kill is dropped, and cut from the file), and open it for appending (*log).
// Returns 0, or an exit code (1 another study's directory or damaged evaluations, 2 I/O, 4 out
// of memory) with msg.
int asws_optOpenDir(const aswsStudy* s, const char* dir, const char* command_line,
                    aswsOptReplay** replay, aswsOptLog** log, char* msg, size_t cap);

// The recorded evaluation with e's key (problem, stage, start, seq), NULL if none.
const aswsOptEval* asws_optReplayFind(const aswsOptReplay* r, const aswsOptEval* e);
void asws_optReplayFree(aswsOptReplay* r);

// Append evaluation e (nvar design variables) as one line, fsynced; safe from several threads.
// 0, or -1 with msg.
int asws_optLogAppend(aswsOptLog* l, int nvar, const aswsOptEval* e, char* msg, size_t cap);
// Close the log and release the directory's lock (NULL: no-op).
void asws_optLogClose(aswsOptLog* l);

#endif  // ASWS_OPTIO_H
