// screen.h: HDF5 bytes that no record vouches for are read once in a child process first.
//
// libhdf5 1.10.8 (Debian 12) crashes, loops forever or asks for gigabytes on some damaged HDF5
// files: tests/fuzz/fuzz_results.c and fuzz_shard.c found, within minutes, reads past a global
// heap collection (H5HG_read, overlapping memcpy, SEGV), a global heap object of size 0 that
// H5HG's cache deserializer never steps over (an endless loop), dataspace selections of virtual
// datasets decoded out of bounds (H5S_select_deserialize) and object headers that ask for
// allocations of many gigabytes (docs/hdf5.md, "Verification"). There is no cheap test of the
// bytes that tells these files apart (they are all over the format), so the reading itself is
// the test: fn runs on the file in a child process with a time and a memory limit, and only
// when it ends normally does the caller read the file itself. The same reads of the same bytes
// end the same way. Files armsweep wrote and recorded (shards and results.h5 whose SHA-256
// matches their record, studies/verify.c) do not need it and are read directly.
#ifndef ASW_SCREEN_H
#define ASW_SCREEN_H

#include <stddef.h>

// The reading to try: returns 0 when it read the file, else a status 1..63 with a message in
// msg (what the caller prints: the child's messages come back through a pipe).
typedef int (*aswsScreenFn)(const char* path, const void* arg, char* msg, size_t cap);

typedef struct aswsScreenOpt_ {
  double seconds;       // time limit of the child [s] (0: none; < 0: 30 s + 1 s per 10 MB)
  double memory_bytes;  // address space the child may map beyond what is mapped (<= 0: no limit)
  // Called first in the child (NULL: nothing); tests/fuzz sets its classifier there.
  void (*child_setup)(void);
  int* status;  // nullable: the child's exit status (or 128 + signal) is stored there
} aswsScreenOpt;

// The limits of the command line: 30 s and 1 s more per 10 MB of the file (reading, not
// computing, is what the child does; ARMSWEEP_SCREEN_SECONDS sets another), and the machine's
// memory (at least 4 GB).
void asws_screenDefaults(aswsScreenOpt* o);

// Run fn(path, arg) in a child process. Returns 0 when it read the file, its status 1..62 with
// its message in msg ("" if it gave none) when the reading failed as readings fail (a missing
// dataset, a bad shape), -1 with msg when the child ended otherwise (a signal, the time or
// memory limit, any other status), or -2 when no child could be started. Output buffers are
// flushed first; the child's output goes where the caller's goes.
int asws_screen(const char* path, aswsScreenFn fn, const void* arg, const aswsScreenOpt* o,
                char* msg, size_t cap);

#endif  // ASW_SCREEN_H
