// softpath: the launcher. It blocks SIGINT, SIGTERM and SIGHUP and pins the libraries' thread
// pools, then starts softpath-core beside it, the program itself. The core loads about 40 shared
// libraries before any code of its own runs (10-30 ms on a busy machine): a signal in that time
// would kill it before it could write anything. This launcher needs only the C library, so the
// window shrinks to well under a millisecond; the core catches the signals once main() starts
// (experiments/main.cpp), and a blocked one stays pending until then.
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "experiments/StopSignals.h"
#include "solvers/ThreadPinning.h"

int main(int, char** argv) {
  softpath::experiments::blockStopSignals();
  // OpenBLAS and OpenMP size their pools when they load: set before the core starts, it needs
  // no restart of its own.
  softpath::solvers::pinThreadsInEnvironment();
  static char path[4096 + 16];
  const ssize_t n = readlink("/proc/self/exe", path, 4096);
  if (n > 0) {
    path[n] = '\0';
    char* slash = std::strrchr(path, '/');
    std::strcpy(slash ? slash + 1 : path, "softpath-core");
    execv(path, argv);
  }
  std::fprintf(stderr, "internal error: cannot start %s: %s\n", n > 0 ? path : "softpath-core",
               std::strerror(errno));
  return 3;
}
