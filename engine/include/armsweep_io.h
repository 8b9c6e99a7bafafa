// armsweep_io.h: files read and written safely, and text made safe for its destination.
//
// Public header of the engine's file layer (engine/io/safeio.c), libc only, shared by every
// layer: the engine (model files, steering-angle CSVs), the geometry (meshes), the studies
// (study files, the run directory), the reports and the command line. Nothing here prints or exits;
// every function returns a status and, on failure, fills `msg` with one line that names the path.
//
// Inputs (user files): opened with O_NONBLOCK, so a FIFO or a device never blocks the open,
// then refused unless fstat says it is a regular file no larger than the caller's cap; text
// inputs are refused when they hold a NUL byte or invalid UTF-8, with a message that quotes no
// raw byte.
//
// Outputs: written to NAME.tmp, created with O_CREAT | O_EXCL | O_NOFOLLOW after a stale entry
// of that name is removed (only a regular file or a symbolic link: unlinking a link never
// touches its target); published by fsync, rename over NAME (which replaces a symbolic link at
// NAME instead of following it) and fsync of the directory; abandoned by removing the tmp.
// Files that other libraries create themselves (HDF5) use aswio_tmpPrepare, an exclusive
// create (H5F_ACC_EXCL is O_CREAT | O_EXCL, which never follows a symbolic link) and
// aswio_publish. A writer also refuses an output that is one of its own inputs (same st_dev
// and st_ino), since the rename would replace the input.
#ifndef ASW_SAFEIO_H
#define ASW_SAFEIO_H

#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

// Status of every function here.
enum {
  ASWIO_OK = 0,
  ASWIO_EIO = 1,   // the system refused: cannot open, read, write, rename (errno in msg)
  ASWIO_EBAD = 2,  // the file is not acceptable as given: not a regular file, too large, not
                   // text, a symbolic link where none may be, one of the command's own inputs
};

// Size caps of the user's input files [bytes] (docs/study-format.md, docs/cli.md).
#define ASWIO_MAX_YAML (64ll << 20)   // study and model files
#define ASWIO_MAX_CSV  (256ll << 20)  // steering-angle CSVs
#define ASWIO_MAX_MESH (256ll << 20)  // cockpit and rim meshes

//------------------------------------------------------------------------------------------------
// Inputs

// Open `path` for reading: a regular file of at most max_bytes (max_bytes <= 0: no cap).
// `what` names the kind of file in messages ("model file", "steering-angle CSV"). *fd
// receives a blocking descriptor (close it), or -1.
int aswio_openInput(int* fd, const char* path, long long max_bytes, const char* what, char* msg,
                    size_t cap);

// The same as a stdio stream ("rb"), or NULL with *status and msg set.
FILE* aswio_fopenInput(const char* path, long long max_bytes, const char* what, int* status,
                       char* msg, size_t cap);

// Read the whole file into *buf (NUL-terminated, free() it; *len bytes without the NUL). The
// cap also holds when the file grows while it is read.
int aswio_readInput(char** buf, size_t* len, const char* path, long long max_bytes,
                    const char* what, char* msg, size_t cap);

// Check only (for readers that open the path themselves, such as CGAL's or HDF5's): as
// aswio_openInput, closing the descriptor again.
int aswio_checkInput(const char* path, long long max_bytes, const char* what, char* msg,
                     size_t cap);

// Text check of s[0..n): ASWIO_OK, or ASWIO_EBAD at the first NUL byte or invalid UTF-8
// sequence, with *line and *col (1-based) and *byte (the offending byte) set.
int aswio_textCheck(const char* s, size_t n, int* line, int* col, unsigned* byte);

// s[0..n) for a terminal or a message: control characters (except tab when keep_tab), DEL,
// C1 controls and bytes that are not valid UTF-8 become "\xNN"; valid UTF-8 is kept. Always
// NUL-terminates out (cap > 0); returns the length written.
size_t aswio_printable(char* out, size_t cap, const char* s, size_t n, int keep_tab);

//------------------------------------------------------------------------------------------------
// Outputs

typedef struct aswioOut_ {
  char path[4096];  // the final name
  char tmp[4104];   // path + ".tmp"
  FILE* f;          // the stream to write (on the tmp), NULL when closed
} aswioOut;

// Start writing `path` through path.tmp (see the file comment). A final path that exists and
// is neither a regular file nor a symbolic link to one (or a dangling one) is refused: a
// directory, a FIFO, a device.
int aswio_outOpen(aswioOut* o, const char* path, char* msg, size_t cap);

// Publish: flush (a stream error or a failed flush is a failure), fsync, close, rename over
// the final name, fsync its directory. On failure the tmp is removed. o->f is NULL after.
int aswio_outCommit(aswioOut* o, char* msg, size_t cap);

// Abandon: close the stream and remove the tmp (nothing is published). No-op when closed.
void aswio_outAbort(aswioOut* o);

// A whole file at once through the same path (path.tmp, fsync, rename, fsync directory).
int aswio_writeFile(const char* path, const void* data, size_t n, char* msg, size_t cap);

// Before a library creates `tmp` itself with an exclusive create: remove a stale entry of
// that name when it is a regular file or a symbolic link; refuse anything else.
int aswio_tmpPrepare(const char* tmp, char* msg, size_t cap);

// Publish a file written and closed at `tmp`: fsync it, rename it over `path`, fsync the
// directory. On failure the tmp is removed.
int aswio_publish(const char* tmp, const char* path, char* msg, size_t cap);

// Append `line` and a newline to `path` (created when missing) and fsync it. The open uses
// O_NOFOLLOW (a symbolic link is refused, never followed) and O_NONBLOCK, and anything but a
// regular file is refused.
int aswio_appendLine(const char* path, const char* line, char* msg, size_t cap);

// Open (creating it when missing) a regular file for a lock, never through a symbolic link.
// Returns the descriptor, or -1 with msg set.
int aswio_openLock(const char* path, char* msg, size_t cap);

// 1 when both paths name the same existing file (st_dev and st_ino, links followed), else 0.
int aswio_sameFile(const char* a, const char* b);

// ASWIO_EBAD with a message when `out` is the same file as one of inputs[0..n) (NULL entries
// skipped): a writer must not replace its own input.
int aswio_notInput(const char* out, const char* const* inputs, int n, char* msg, size_t cap);

// fsync a file or a directory by path (file systems that refuse fsync on a directory count as
// success).
int aswio_fsyncPath(const char* path);

//------------------------------------------------------------------------------------------------
// Escaping

// One CSV field into out (always NUL-terminated, truncated to cap): RFC 4180 quoting of a
// field with a comma, a double quote, CR or LF; and, against spreadsheet formula injection
// (OWASP, "CSV Injection"), a field that starts with = + - @ TAB or CR and is not a number gets
// a leading apostrophe and is quoted. Returns the length written.
size_t aswio_csvField(char* out, size_t cap, const char* s);

// One word for a POSIX shell: kept as it is when it holds only characters no shell treats
// specially (letters, digits and @%+=:,./_-), else in single quotes with each ' written '\''.
// "" becomes ''. Returns the length written (truncated to cap).
size_t aswio_shellQuote(char* out, size_t cap, const char* s);

#ifdef __cplusplus
}
#endif

#endif  // ASW_SAFEIO_H
