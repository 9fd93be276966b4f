// libFuzzer target: the bytes as a .glb file through geometry::loadMesh, read by Assimp
// (geometry/AssimpMeshReader.cpp; docs/usage.md).
#include "FuzzTargets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  softpath::fuzz::loadMeshBytes(data, size, ".glb");
  return 0;
}
