// Built instead of AssimpMeshReader.cpp when CMake found no Assimp: COLLADA, glTF, GLB, 3DS and
// FBX files are then refused with what to install, rather than as an unknown extension.
#include <string>

#include "geometry/MeshReaders.h"

namespace softpath::geometry {
namespace {

bool cannotRead(const std::string&, PolygonSoup&) { return false; }

std::string withoutAssimp(const std::string& path) {
  return path +
         ": this softpath was built without Assimp, which reads this format (apt-get install "
         "libassimp-dev, or bash scripts/install-deps.sh, then reconfigure and rebuild); OBJ, OFF, "
         "STL and PLY are read without it";
}

}  // namespace

MeshReader assimpColladaReader() {
  return {"COLLADA", {".dae"}, nullptr, nullptr, cannotRead, withoutAssimp};
}
MeshReader assimpGltfReader() {
  return {"glTF", {".gltf", ".glb"}, nullptr, nullptr, cannotRead, withoutAssimp};
}
MeshReader assimpReader() {
  return {"a format Assimp imports", {".3ds", ".fbx"}, nullptr, nullptr, cannotRead, withoutAssimp};
}

}  // namespace softpath::geometry
