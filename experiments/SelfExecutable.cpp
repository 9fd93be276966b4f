#include "experiments/SelfExecutable.h"

#include <unistd.h>

namespace softpath::experiments {

std::string selfExecutable() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return {};
  buf[n] = '\0';
  return buf;
}

}  // namespace softpath::experiments
