#include "experiments/SelfExecutable.h"

#include <unistd.h>

#include <stdexcept>

namespace softpath::experiments {

std::string selfExecutable() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return {};
  buf[n] = '\0';
  return buf;
}

std::string requireSelfExecutable() {
  const std::string exe = selfExecutable();
  if (exe.empty()) throw std::runtime_error("cannot find the softpath executable (/proc/self/exe)");
  return exe;
}

}  // namespace softpath::experiments
