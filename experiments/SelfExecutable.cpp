#include "experiments/SelfExecutable.h"

#include <unistd.h>

#include <stdexcept>

namespace softpath::experiments {

std::string selfExecutable() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return {};
  buf[n] = '\0';
  // The core started by its launcher (launch.cpp): name the launcher, which blocks the stop
  // signals before the core loads, for the runs a sweep starts and the jobs it submits.
  std::string self = buf;
  const std::string core = "/softpath-core";
  if (self.size() > core.size() &&
      self.compare(self.size() - core.size(), core.size(), core) == 0) {
    const std::string launcher = self.substr(0, self.size() - core.size()) + "/softpath";
    if (access(launcher.c_str(), X_OK) == 0) return launcher;
  }
  return self;
}

std::string requireSelfExecutable() {
  const std::string exe = selfExecutable();
  if (exe.empty()) throw std::runtime_error("cannot find the softpath executable (/proc/self/exe)");
  return exe;
}

}  // namespace softpath::experiments
