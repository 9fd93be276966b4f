// libFuzzer target: experiment config text through the real config loader (docs/usage.md).
#include "FuzzTargets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  softpath::fuzz::loadConfigBytes(data, size);
  return 0;
}
