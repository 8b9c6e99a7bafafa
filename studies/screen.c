// screen.c: reading untrusted HDF5 bytes in a child process first (screen.h for why).
#include "screen.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

void asws_screenDefaults(aswsScreenOpt* o) {
  memset(o, 0, sizeof(*o));
  // ARMSWEEP_SCREEN_SECONDS (docs/cli.md) sets the time limit, e.g. for the tests.
  const char* env = getenv("ARMSWEEP_SCREEN_SECONDS");
  char* end = NULL;
  const double s = env ? strtod(env, &end) : 0;
  o->seconds = env && end != env && *end == '\0' && s > 0 && s <= 1e6 ? s : -1;
  const long pages = sysconf(_SC_PHYS_PAGES), psz = sysconf(_SC_PAGESIZE);
  const double ram = pages > 0 && psz > 0 ? (double)pages * (double)psz : 0;
  o->memory_bytes = ram > 4e9 ? ram : 4e9;
}

// The address space this process has mapped [bytes] (0 if unknown).
static double addressSpace(void) {
  FILE* f = fopen("/proc/self/statm", "r");
  char line[256] = "";
  if (f) {
    if (!fgets(line, sizeof(line), f)) line[0] = '\0';
    fclose(f);
  }
  // The first field: the mapped size in pages.
  char* end = line;
  const long long pages = strtoll(line, &end, 10);
  return end != line && pages > 0 && pages < LLONG_MAX
             ? (double)pages * (double)sysconf(_SC_PAGESIZE)
             : 0;
}

int asws_screen(const char* path, aswsScreenFn fn, const void* arg, const aswsScreenOpt* o,
                char* msg, size_t cap) {
  double seconds = o ? o->seconds : 0;
  if (seconds < 0) {
    struct stat sb;
    seconds = 30 + (stat(path, &sb) == 0 ? (double)sb.st_size / 10e6 : 0);
  }
  fflush(stdout);
  fflush(stderr);
  int fd[2];
  if (pipe(fd) != 0) {
    snprintf(msg, cap, "cannot start the process that checks '%s': %s", path, strerror(errno));
    return -2;
  }
  pid_t pid = fork();
  if (pid < 0) {
    snprintf(msg, cap, "cannot start the process that checks '%s': %s", path, strerror(errno));
    close(fd[0]);
    close(fd[1]);
    return -2;
  }
  if (pid == 0) {
    // The child: the limits, the reading, its message into the pipe, and nothing else (no
    // output, no exit handlers).
    close(fd[0]);
    if (o && o->child_setup) o->child_setup();
    if (o && o->memory_bytes > 0) {
      // On top of the address space already mapped (a sanitizer's shadow reserves terabytes).
      struct rlimit rl;
      const double lim = addressSpace() + o->memory_bytes;
      rl.rlim_cur = rl.rlim_max = lim < 9e18 ? (rlim_t)lim : RLIM_INFINITY;
      setrlimit(RLIMIT_AS, &rl);
    }
    if (seconds > 0) alarm((unsigned)ceil(seconds));
    char m[2048] = "";
    int rc = fn(path, arg, m, sizeof(m));
    if (rc != 0) {
      ssize_t w = write(fd[1], m, strnlen(m, sizeof(m) - 1));
      (void)w;
    }
    _exit(rc < 0 || rc > 63 ? 63 : rc);
  }
  close(fd[1]);
  char m[2048];
  size_t got = 0;
  for (;;) {
    ssize_t n = read(fd[0], m + got, sizeof(m) - 1 - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += (size_t)n;
    if (got == sizeof(m) - 1) break;
  }
  m[got] = '\0';
  close(fd[0]);
  int st = 0;
  while (waitpid(pid, &st, 0) < 0) {
    if (errno != EINTR) {
      snprintf(msg, cap, "lost the process that checks '%s': %s", path, strerror(errno));
      return -2;
    }
  }
  if (o && o->status) *o->status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  if (WIFEXITED(st) && WEXITSTATUS(st) == 0) return 0;
  if (WIFEXITED(st) && WEXITSTATUS(st) < 63) {
    snprintf(msg, cap, "%s", m);
    return WEXITSTATUS(st);
  }
  const int sig = WIFSIGNALED(st) ? WTERMSIG(st) : 0;
  if (sig == SIGALRM) {
    snprintf(msg, cap, "'%s' is damaged: the HDF5 library did not finish reading it within %.0f s",
             path, seconds);
  } else if (sig) {
    snprintf(msg, cap,
             "'%s' is damaged: the HDF5 library failed on it (%s); nothing was read from it", path,
             strsignal(sig));
  } else {
    snprintf(msg, cap,
             "'%s' is damaged: reading it failed (out of memory, or the HDF5 library stopped "
             "with status %d); nothing was read from it",
             path, WIFEXITED(st) ? WEXITSTATUS(st) : -1);
  }
  return -1;
}
