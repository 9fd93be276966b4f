#pragma once
// Runs a piece of work in a forked child process and returns the bytes it produced: for the
// readers built on a shared library whose parser can crash or hang on a malformed file (Debian's
// Assimp), so that such a file is a clean input error and not the end of the run.
#include <functional>
#include <string>

namespace softpath::geometry {

struct ChildCallResult {
  enum class Status { kDone, kCrashed, kTimedOut, kFailed };
  Status status = Status::kFailed;
  std::string output;  // what `work` returned (kDone only)
  int signal = 0;      // the signal that ended the child (kCrashed)
  std::string error;   // why the child could not be run or did not finish (kFailed)
};

// Forks; the child runs `work` with the default action for the fatal signals (so that a crash
// ends it, and no crash handler of this process runs in it) and writes its result back through a
// pipe. A child still running after `timeout_seconds` is killed. Exceptions inside `work` end
// the child with kFailed and their what() in `error`.
ChildCallResult callInChildProcess(const std::function<std::string()>& work,
                                   double timeout_seconds);

}  // namespace softpath::geometry
