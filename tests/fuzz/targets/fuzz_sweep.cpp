// libFuzzer target: the bytes as a sweep file through experiments::loadSweep, every run's config
// checked (docs/failure-modes.md#fuzzing).
#include "FuzzTargets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  softpath::fuzz::loadSweepBytes(data, size);
  return 0;
}
