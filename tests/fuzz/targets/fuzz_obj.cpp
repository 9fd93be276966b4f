// libFuzzer target: the bytes as a .obj file through geometry::loadMesh (docs/usage.md).
#include "FuzzTargets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  softpath::fuzz::loadMeshBytes(data, size, ".obj");
  return 0;
}
