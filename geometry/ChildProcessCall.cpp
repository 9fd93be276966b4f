#include "geometry/ChildProcessCall.h"

#include <poll.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <exception>

#include "core/Processes.h"

namespace softpath::geometry {
namespace {

// The child's first byte says how `work` ended.
constexpr char kDone = 'D';
constexpr char kThrew = 'X';

[[noreturn]] void runChild(int fd, const std::function<std::string()>& work) {
  for (int s : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTRAP, SIGSYS}) std::signal(s, SIG_DFL);
  std::string message;
  try {
    message = kDone + work();
  } catch (const std::exception& e) {
    message = kThrew + std::string(e.what());
  } catch (...) {
    message = kThrew + std::string("unknown exception");
  }
  core::writeAll(fd, message.data(), message.size());
  ::close(fd);
  // Without exit handlers or static destructors: they belong to the parent.
  ::_exit(0);
}

// Reads until end of file or the deadline; false if the deadline came first.
bool readUntilClosed(int fd, std::chrono::steady_clock::time_point deadline, std::string& out) {
  char buffer[1 << 16];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
    if (ready < 0 && errno != EINTR) return true;
    if (ready <= 0) continue;
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return true;
    out.append(buffer, static_cast<std::size_t>(n));
  }
}

}  // namespace

ChildCallResult callInChildProcess(const std::function<std::string()>& work,
                                   double timeout_seconds) {
  ChildCallResult result;
  int fds[2];
  if (::pipe(fds) != 0) {
    result.error = std::string("cannot create a pipe: ") + std::strerror(errno);
    return result;
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    result.error = std::string("cannot start a child process: ") + std::strerror(errno);
    ::close(fds[0]);
    ::close(fds[1]);
    return result;
  }
  if (pid == 0) {
    ::close(fds[0]);
    runChild(fds[1], work);
  }
  ::close(fds[1]);
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<long long>(timeout_seconds * 1000));
  std::string bytes;
  const bool finished = readUntilClosed(fds[0], deadline, bytes);
  ::close(fds[0]);
  if (!finished) ::kill(pid, SIGKILL);
  const int status = core::waitForProcess(pid);
  if (!finished) {
    result.status = ChildCallResult::Status::kTimedOut;
  } else if (WIFSIGNALED(status)) {
    result.status = ChildCallResult::Status::kCrashed;
    result.signal = WTERMSIG(status);
  } else if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && !bytes.empty() && bytes[0] == kDone) {
    result.status = ChildCallResult::Status::kDone;
    result.output = bytes.substr(1);
  } else if (!bytes.empty() && bytes[0] == kThrew) {
    result.error = bytes.substr(1);
  } else {
    result.error = "the child process ended with exit code " +
                   std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                   " before it reported a result";
  }
  return result;
}

}  // namespace softpath::geometry
