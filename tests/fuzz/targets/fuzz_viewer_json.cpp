// libFuzzer target: the bytes as a run's result.json and roadmap.json through
// experiments::viewerData (softpath view) (docs/failure-modes.md#fuzzing).
#include "FuzzTargets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  softpath::fuzz::loadViewerJsonBytes(data, size);
  return 0;
}
