#include "core/Processes.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>

namespace softpath::core {

int writeAll(int fd, const char* data, std::size_t size) {
  for (std::size_t off = 0; off < size;) {
    const ssize_t n = ::write(fd, data + off, size - off);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    if (n == 0) return EIO;
    off += static_cast<std::size_t>(n);
  }
  return 0;
}

int waitForProcess(pid_t pid, const std::atomic<bool>* stop) {
  int status = 0;
  bool stopped = false;
  // With a stop flag, look at it every 20 ms: a signal that came just before waitpid would not
  // interrupt it.
  for (;;) {
    const pid_t w = ::waitpid(pid, &status, stop ? WNOHANG : 0);
    if (w == pid || (w < 0 && errno != EINTR)) return status;
    if (!stop) continue;
    if (stop->load() && !stopped) {
      ::kill(pid, SIGTERM);
      stopped = true;
    }
    ::usleep(20000);
  }
}

std::string describeSignal(int signal) {
  const char* name = signal == SIGSEGV   ? "SIGSEGV (segmentation fault)"
                     : signal == SIGBUS  ? "SIGBUS (bus error)"
                     : signal == SIGFPE  ? "SIGFPE (arithmetic error)"
                     : signal == SIGILL  ? "SIGILL (illegal instruction)"
                     : signal == SIGABRT ? "SIGABRT (abort)"
                     : signal == SIGKILL ? "SIGKILL"
                                         : nullptr;
  return name ? name : "signal " + std::to_string(signal);
}

}  // namespace softpath::core
