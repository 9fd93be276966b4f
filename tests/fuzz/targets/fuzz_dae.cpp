// libFuzzer target: the bytes as a .dae file through geometry::loadMesh, read by Assimp
// (geometry/AssimpMeshReader.cpp; docs/usage.md).
#include "FuzzTargets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  softpath::fuzz::loadMeshBytes(data, size, ".dae");
  return 0;
}
