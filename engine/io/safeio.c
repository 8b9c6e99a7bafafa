// safeio.c: safe input and output files, and escaping (see armsweep_io.h).
#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "armsweep_io.h"

enum { kShownPath = 300 };  // characters of a path quoted in a message

static int fail(char* msg, size_t cap, int code, const char* fmt, ...)
    __attribute__((format(printf, 4, 5)));

static int fail(char* msg, size_t cap, int code, const char* fmt, ...) {
  if (msg && cap) {
    va_list ap;
    va_start(ap, fmt);
    int w = vsnprintf(msg, cap, fmt, ap);
    va_end(ap);
    if (w < 0) msg[0] = '\0';
  }
  return code;
}

// A path as messages quote it: printable and at most kShownPath bytes.
typedef struct Shown_ {
  char s[4 * kShownPath + 8];
} Shown;

static Shown shown(const char* path) {
  Shown sh = {{0}};
  size_t n = strlen(path);
  aswio_printable(sh.s, sizeof(sh.s), path, n < kShownPath ? n : kShownPath, 0);
  if (n > kShownPath) strcat(sh.s, "...");
  return sh;
}

static const char* kindName(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISFIFO(m)) return "a FIFO (named pipe)";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISSOCK(m)) return "a socket";
  if (S_ISLNK(m)) return "a symbolic link";
  return "not a regular file";
}

static int sysFail(char* msg, size_t cap, const char* what, const char* path) {
  int e = errno;
  return fail(msg, cap, ASWIO_EIO, "cannot %s '%s': %s", what, shown(path).s, strerror(e));
}

//------------------------------------------------------------------------------------------------
// Inputs

int aswio_openInput(int* fd, const char* path, long long max_bytes, const char* what, char* msg,
                    size_t cap) {
  *fd = -1;
  // stat first, so that a device is never opened; then open without blocking (a FIFO swapped
  // in meanwhile does not block the open) and check the descriptor itself.
  struct stat st;
  if (stat(path, &st) != 0) return sysFail(msg, cap, "open", path);
  int f = -1;
  if (S_ISREG(st.st_mode)) {
    f = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (f < 0) return sysFail(msg, cap, "open", path);
    if (fstat(f, &st) != 0) {
      int rc = sysFail(msg, cap, "read", path);
      close(f);
      return rc;
    }
  }
  if (!S_ISREG(st.st_mode)) {
    if (f >= 0) close(f);
    return fail(msg, cap, ASWIO_EBAD, "%s '%s' is %s, not a regular file", what, shown(path).s,
                kindName(st.st_mode));
  }
  if (max_bytes > 0 && (long long)st.st_size > max_bytes) {
    close(f);
    return fail(msg, cap, ASWIO_EBAD, "%s '%s' is %lld bytes, larger than the %lld MiB allowed",
                what, shown(path).s, (long long)st.st_size, max_bytes >> 20);
  }
  int fl = fcntl(f, F_GETFL);
  if (fl != -1) fcntl(f, F_SETFL, fl & ~O_NONBLOCK);
  *fd = f;
  return ASWIO_OK;
}

FILE* aswio_fopenInput(const char* path, long long max_bytes, const char* what, int* status,
                       char* msg, size_t cap) {
  int fd;
  *status = aswio_openInput(&fd, path, max_bytes, what, msg, cap);
  if (*status != ASWIO_OK) return NULL;
  FILE* f = fdopen(fd, "rb");
  if (!f) {
    *status = sysFail(msg, cap, "read", path);
    close(fd);
  }
  return f;
}

int aswio_readInput(char** buf, size_t* len, const char* path, long long max_bytes,
                    const char* what, char* msg, size_t cap) {
  *buf = NULL;
  *len = 0;
  int fd;
  int rc = aswio_openInput(&fd, path, max_bytes, what, msg, cap);
  if (rc != ASWIO_OK) return rc;
  size_t n = 0, room = 0;
  char* b = NULL;
  for (;;) {
    if (room - n < 2) {
      // Room for one byte more than the cap: a file that grew beyond it is detected.
      size_t nroom = room ? 2 * room : 65536;
      if (max_bytes > 0 && nroom > (size_t)max_bytes + 2) nroom = (size_t)max_bytes + 2;
      char* nb = realloc(b, nroom);
      if (!nb) {
        rc = fail(msg, cap, ASWIO_EIO, "out of memory reading '%s'", shown(path).s);
        break;
      }
      b = nb;
      room = nroom;
    }
    ssize_t got = read(fd, b + n, room - n - 1);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) {
      rc = sysFail(msg, cap, "read", path);
      break;
    }
    if (got == 0) break;
    n += (size_t)got;
    if (max_bytes > 0 && n > (size_t)max_bytes) {
      rc = fail(msg, cap, ASWIO_EBAD, "%s '%s' is larger than the %lld MiB allowed", what,
                shown(path).s, max_bytes >> 20);
      break;
    }
  }
  close(fd);
  if (rc != ASWIO_OK) {
    free(b);
    return rc;
  }
  if (!b) b = calloc(1, 1);
  if (!b) return fail(msg, cap, ASWIO_EIO, "out of memory reading '%s'", shown(path).s);
  b[n] = '\0';
  *buf = b;
  *len = n;
  return ASWIO_OK;
}

int aswio_checkInput(const char* path, long long max_bytes, const char* what, char* msg,
                     size_t cap) {
  int fd;
  int rc = aswio_openInput(&fd, path, max_bytes, what, msg, cap);
  if (rc == ASWIO_OK) close(fd);
  return rc;
}

// Length of the valid UTF-8 sequence at s[i] (1..4), or 0 when it is not valid (truncated,
// overlong, a surrogate, beyond U+10FFFF, a stray continuation byte).
static size_t utf8Len(const unsigned char* s, size_t i, size_t n) {
  unsigned char b = s[i];
  size_t len = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : (b >> 3) == 0x1E ? 4 : 0;
  if (len == 0 || i + len > n) return 0;
  for (size_t k = 1; k < len; k++) {
    if ((s[i + k] & 0xC0) != 0x80) return 0;
  }
  if (len == 2 && b < 0xC2) return 0;  // overlong
  if (len == 3) {
    unsigned cp = ((b & 0xFu) << 12) | ((s[i + 1] & 0x3Fu) << 6) | (s[i + 2] & 0x3Fu);
    if (cp < 0x800 || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;  // overlong, surrogates
  }
  if (len == 4) {
    unsigned cp = ((b & 0x7u) << 18) | ((s[i + 1] & 0x3Fu) << 12) | ((s[i + 2] & 0x3Fu) << 6);
    if (cp < 0x10000 || cp > 0x10FFFF) return 0;
  }
  return len;
}

int aswio_textCheck(const char* s, size_t n, int* line, int* col, unsigned* byte) {
  const unsigned char* u = (const unsigned char*)s;
  int l = 1, c = 1;
  for (size_t i = 0; i < n;) {
    size_t len = utf8Len(u, i, n);
    if (len == 0 || u[i] == 0) {
      *line = l;
      *col = c;
      *byte = u[i];
      return ASWIO_EBAD;
    }
    if (u[i] == '\n') {
      l++;
      c = 1;
    } else {
      c++;
    }
    i += len;
  }
  return ASWIO_OK;
}

size_t aswio_printable(char* out, size_t cap, const char* s, size_t n, int keep_tab) {
  if (cap == 0) return 0;
  const unsigned char* u = (const unsigned char*)s;
  size_t k = 0;
  for (size_t i = 0; i < n;) {
    size_t len = utf8Len(u, i, n);
    // C0 controls, DEL and the C1 controls (U+0080..U+009F, encoded C2 80..C2 9F) can move
    // the cursor or start an escape sequence on a terminal: shown as \xNN.
    int ctl = len == 0 ||
              (len == 1 && (u[i] < 0x20 || u[i] == 0x7F) && !(keep_tab && u[i] == '\t')) ||
              (len == 2 && u[i] == 0xC2 && u[i + 1] < 0xA0);
    size_t take = len ? len : 1;
    if (ctl) {
      for (size_t j = 0; j < take; j++) {
        if (k + 4 >= cap) goto done;
        static const char kHex[] = "0123456789abcdef";
        out[k++] = '\\';
        out[k++] = 'x';
        out[k++] = kHex[u[i + j] >> 4];
        out[k++] = kHex[u[i + j] & 15];
      }
    } else {
      if (k + take >= cap) goto done;
      memcpy(out + k, s + i, take);
      k += take;
    }
    i += take;
  }
done:
  out[k] = '\0';
  return k;
}

//------------------------------------------------------------------------------------------------
// Outputs

// The directory of path ("." for a bare name) into dir.
static void dirOf(char* dir, size_t cap, const char* path) {
  const char* slash = strrchr(path, '/');
  if (!slash) {
    snprintf(dir, cap, ".");
  } else if (slash == path) {
    snprintf(dir, cap, "/");
  } else {
    snprintf(dir, cap, "%.*s", (int)(slash - path), path);
  }
}

int aswio_fsyncPath(const char* path) {
  int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return -1;
  int rc = fsync(fd);
  // Directories on some file systems refuse fsync (EINVAL): nothing more can be done there.
  if (rc != 0 && (errno == EINVAL || errno == EROFS)) rc = 0;
  close(fd);
  return rc;
}

// The final name may be missing, a regular file, or a symbolic link that is dangling or leads
// to a regular file (the rename replaces the link). A directory, FIFO or device is refused.
static int checkFinal(const char* path, char* msg, size_t cap) {
  struct stat st;
  if (lstat(path, &st) != 0) return errno == ENOENT ? ASWIO_OK : sysFail(msg, cap, "write", path);
  if (S_ISREG(st.st_mode)) return ASWIO_OK;
  if (S_ISLNK(st.st_mode)) {
    if (stat(path, &st) != 0 || S_ISREG(st.st_mode)) return ASWIO_OK;
    return fail(msg, cap, ASWIO_EBAD, "cannot write '%s': it is a symbolic link to %s",
                shown(path).s, kindName(st.st_mode));
  }
  return fail(msg, cap, ASWIO_EBAD, "cannot write '%s': it is %s, not a regular file",
              shown(path).s, kindName(st.st_mode));
}

int aswio_tmpPrepare(const char* tmp, char* msg, size_t cap) {
  struct stat st;
  if (lstat(tmp, &st) != 0) return errno == ENOENT ? ASWIO_OK : sysFail(msg, cap, "write", tmp);
  if (!S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode)) {
    return fail(msg, cap, ASWIO_EBAD, "cannot write '%s': it is %s (remove it first)", shown(tmp).s,
                kindName(st.st_mode));
  }
  // A stale temporary, or a planted link: unlinking removes the name only.
  if (unlink(tmp) != 0 && errno != ENOENT) return sysFail(msg, cap, "remove the stale", tmp);
  return ASWIO_OK;
}

int aswio_outOpen(aswioOut* o, const char* path, char* msg, size_t cap) {
  memset(o, 0, sizeof(*o));
  if (snprintf(o->path, sizeof(o->path), "%s", path) >= (int)sizeof(o->path)) {
    return fail(msg, cap, ASWIO_EBAD, "output path too long: '%s'", shown(path).s);
  }
  snprintf(o->tmp, sizeof(o->tmp), "%s.tmp", path);
  int rc = checkFinal(o->path, msg, cap);
  if (rc == ASWIO_OK) rc = aswio_tmpPrepare(o->tmp, msg, cap);
  if (rc != ASWIO_OK) return rc;
  // O_EXCL: the name was just freed; should anything be planted there again, the create fails
  // instead of following it.
  int fd = open(o->tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) return sysFail(msg, cap, "write", o->tmp);
  o->f = fdopen(fd, "w");
  if (!o->f) {
    rc = sysFail(msg, cap, "write", o->tmp);
    close(fd);
    unlink(o->tmp);
    return rc;
  }
  return ASWIO_OK;
}

// fsync, rename over the final name, fsync the directory; the tmp is removed on failure.
static int renameOver(const char* tmp, const char* path, char* msg, size_t cap) {
  if (rename(tmp, path) != 0) {
    int e = errno;
    unlink(tmp);
    return fail(msg, cap, ASWIO_EIO, "cannot rename '%s' to '%s': %s", shown(tmp).s, shown(path).s,
                strerror(e));
  }
  char dir[4096];
  dirOf(dir, sizeof(dir), path);
  aswio_fsyncPath(dir);
  return ASWIO_OK;
}

int aswio_outCommit(aswioOut* o, char* msg, size_t cap) {
  if (!o->f) return fail(msg, cap, ASWIO_EIO, "'%s' is not open", shown(o->tmp).s);
  FILE* f = o->f;
  o->f = NULL;
  int bad = fflush(f) != 0 || ferror(f);
  int e = errno;
  if (!bad && fsync(fileno(f)) != 0) bad = 1, e = errno;
  if (fclose(f) != 0 && !bad) bad = 1, e = errno;
  if (bad) {
    unlink(o->tmp);
    return fail(msg, cap, ASWIO_EIO, "writing '%s' failed: %s", shown(o->tmp).s,
                strerror(e ? e : EIO));
  }
  return renameOver(o->tmp, o->path, msg, cap);
}

void aswio_outAbort(aswioOut* o) {
  if (!o->f) return;
  fclose(o->f);
  o->f = NULL;
  unlink(o->tmp);
}

int aswio_writeFile(const char* path, const void* data, size_t n, char* msg, size_t cap) {
  aswioOut o;
  int rc = aswio_outOpen(&o, path, msg, cap);
  if (rc != ASWIO_OK) return rc;
  if (n > 0 && fwrite(data, 1, n, o.f) != n) {
    int e = errno;
    aswio_outAbort(&o);
    return fail(msg, cap, ASWIO_EIO, "writing '%s' failed: %s", shown(o.tmp).s,
                strerror(e ? e : EIO));
  }
  return aswio_outCommit(&o, msg, cap);
}

int aswio_publish(const char* tmp, const char* path, char* msg, size_t cap) {
  int rc = checkFinal(path, msg, cap);
  if (rc != ASWIO_OK) {
    unlink(tmp);
    return rc;
  }
  int fd = open(tmp, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0 || fsync(fd) != 0) {
    rc = sysFail(msg, cap, "fsync", tmp);
    if (fd >= 0) close(fd);
    unlink(tmp);
    return rc;
  }
  close(fd);
  return renameOver(tmp, path, msg, cap);
}

// Open path for writing without following a symbolic link and without blocking on a FIFO;
// only a regular file is kept. flags: O_WRONLY | O_APPEND, O_RDWR, ...
static int openRegular(int* fd, const char* path, int flags, char* msg, size_t cap) {
  *fd = open(path, flags | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0644);
  if (*fd < 0) {
    if (errno == ELOOP) {
      return fail(msg, cap, ASWIO_EBAD, "refusing to write '%s': it is a symbolic link",
                  shown(path).s);
    }
    if (errno == ENXIO) {
      return fail(msg, cap, ASWIO_EBAD, "cannot write '%s': it is a FIFO, not a regular file",
                  shown(path).s);
    }
    return sysFail(msg, cap, "write", path);
  }
  struct stat st;
  int rc = ASWIO_OK;
  if (fstat(*fd, &st) != 0) {
    rc = sysFail(msg, cap, "write", path);
  } else if (!S_ISREG(st.st_mode)) {
    rc = fail(msg, cap, ASWIO_EBAD, "cannot write '%s': it is %s, not a regular file",
              shown(path).s, kindName(st.st_mode));
  }
  if (rc != ASWIO_OK) {
    close(*fd);
    *fd = -1;
  }
  return rc;
}

int aswio_appendLine(const char* path, const char* line, char* msg, size_t cap) {
  int fd;
  int rc = openRegular(&fd, path, O_WRONLY | O_APPEND, msg, cap);
  if (rc != ASWIO_OK) return rc;
  size_t n = strlen(line);
  char* buf = malloc(n + 1);
  if (!buf) {
    close(fd);
    return fail(msg, cap, ASWIO_EIO, "out of memory writing '%s'", shown(path).s);
  }
  // Bytes for write(), not a string:
  // NOLINTNEXTLINE(bugprone-not-null-terminated-result)
  memcpy(buf, line, n);
  buf[n] = '\n';
  // One write: a line is appended whole or, on a full disk, cut off again (the file keeps
  // whole lines only) and reported.
  struct stat st;
  off_t before = fstat(fd, &st) == 0 ? st.st_size : -1;
  ssize_t w = write(fd, buf, n + 1);
  int e = errno;
  free(buf);
  if (w != (ssize_t)(n + 1) && w > 0 && before >= 0 && ftruncate(fd, before) != 0) e = errno;
  if (w != (ssize_t)(n + 1)) {
    rc = fail(msg, cap, ASWIO_EIO, "cannot append to '%s': %s", shown(path).s,
              w < 0 ? strerror(e) : "short write (disk full?)");
  } else if (fsync(fd) != 0) {
    rc = sysFail(msg, cap, "fsync", path);
  }
  if (close(fd) != 0 && rc == ASWIO_OK) rc = sysFail(msg, cap, "write", path);
  return rc;
}

int aswio_openLock(const char* path, char* msg, size_t cap) {
  int fd;
  openRegular(&fd, path, O_RDWR, msg, cap);
  return fd;
}

int aswio_sameFile(const char* a, const char* b) {
  struct stat sa, sb;
  if (!a || !b || stat(a, &sa) != 0 || stat(b, &sb) != 0) return 0;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

int aswio_notInput(const char* out, const char* const* inputs, int n, char* msg, size_t cap) {
  for (int i = 0; i < n; i++) {
    if (inputs[i] && aswio_sameFile(out, inputs[i])) {
      return fail(msg, cap, ASWIO_EBAD,
                  "refusing to write '%s': it is the input '%s' (choose another output file)",
                  shown(out).s, shown(inputs[i]).s);
    }
  }
  return ASWIO_OK;
}

//------------------------------------------------------------------------------------------------
// Escaping

// A number as the numeric columns write it (digits, sign, point, exponent): left as it is.
static int isPlainNumber(const char* s) {
  if (!s[0] || strspn(s, "0123456789.eE+-") != strlen(s)) return 0;
  char* end;
  (void)strtod(s, &end);
  return *end == '\0' && end != s;
}

size_t aswio_csvField(char* out, size_t cap, const char* s) {
  if (cap == 0) return 0;
  const int formula = s[0] && strchr("=+-@\t\r", s[0]) && !isPlainNumber(s);
  const int quote = formula || strpbrk(s, ",\"\r\n") != NULL;
  size_t k = 0;
#define PUT(ch)                 \
  do {                          \
    if (k + 1 >= cap) goto end; \
    out[k++] = (ch);            \
  } while (0)
  if (quote) PUT('"');
  if (formula) PUT('\'');
  for (const char* p = s; *p; p++) {
    if (*p == '"') PUT('"');
    PUT(*p);
  }
  if (quote) PUT('"');
#undef PUT
end:
  out[k] = '\0';
  return k;
}

size_t aswio_shellQuote(char* out, size_t cap, const char* s) {
  if (cap == 0) return 0;
  static const char kSafe[] =
      "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789@%+=:,./_-";
  size_t n = strlen(s);
  if (n > 0 && strspn(s, kSafe) == n) {
    snprintf(out, cap, "%s", s);
    return n < cap ? n : cap - 1;
  }
  size_t k = 0;
  if (k + 1 < cap) out[k++] = '\'';
  for (const char* p = s; *p; p++) {
    if (*p == '\'') {
      if (k + 4 >= cap) break;
      memcpy(out + k, "'\\''", 4);
      k += 4;
    } else {
      if (k + 1 >= cap) break;
      out[k++] = *p;
    }
  }
  if (k + 1 < cap) out[k++] = '\'';
  out[k] = '\0';
  return k;
}
