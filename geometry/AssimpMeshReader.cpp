// The formats CGAL's readers do not take (COLLADA, glTF and GLB, 3DS, FBX and every other one
// Assimp imports), read with Assimp into the polygon soup that MeshCleanup.h cleans up as it does
// the CGAL readers' (docs/usage.md#mesh-files). Assimp stays inside this translation unit.
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <assimp/Importer.hpp>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/Processes.h"
#include "geometry/ChildProcessCall.h"
#include "geometry/MeshChecks.h"
#include "geometry/MeshReaders.h"

namespace softpath::geometry {
namespace {

// The extensions the CGAL readers and the COLLADA and glTF readers below own.
const std::vector<std::string> kOwnedExtensions = {".obj", ".off",  ".stl", ".ply",
                                                   ".dae", ".gltf", ".glb"};

// Every other extension this Assimp imports, lower case with the dot; 3DS and FBX first, for the
// message that lists what is read.
std::vector<std::string> otherAssimpExtensions() {
  std::vector<std::string> out = {".3ds", ".fbx"};
  std::string list;  // "*.3d;*.3ds;..."
  Assimp::Importer().GetExtensionList(list);
  std::istringstream in(list);
  for (std::string item; std::getline(in, item, ';');) {
    if (item.rfind("*.", 0) != 0) continue;
    std::string ext = item.substr(1);
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (std::find(kOwnedExtensions.begin(), kOwnedExtensions.end(), ext) ==
            kOwnedExtensions.end() &&
        std::find(out.begin(), out.end(), ext) == out.end())
      out.push_back(ext);
  }
  return out;
}

// Node transforms are baked into the vertices, so that meshes placed by a scene graph land where
// the file puts them; the scene is validated, so that an index out of range is Assimp's error and
// not a crash. Points and lines enclose nothing: they are dropped.
constexpr unsigned kImportSteps =
    aiProcess_PreTransformVertices | aiProcess_ValidateDataStructure | aiProcess_SortByPType;

// The imported scene, or null with Assimp's reason in `why`.
const aiScene* import(Assimp::Importer& importer, const std::string& path, std::string& why) {
  // Coordinates as the file writes them: softpath's scenes are z-up, and turning a COLLADA
  // file's Z_UP into Assimp's y-up convention would tip the scene over.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(path, kImportSteps);
  if (scene && scene->mRootNode && !(scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) return scene;
  why = importer.GetErrorString();
  if (why.empty()) why = "no complete scene in the file";
  return nullptr;
}

// How long one file may take: a malformed file can send Assimp's parsers into a loop.
constexpr double kImportTimeoutSeconds = 120;

// The child's answer: 'S' and the soup (point count, xyz, polygon count, each polygon's size and
// indices, all as 8-byte words), or 'E' and Assimp's reason.
void appendWord(std::string& out, std::uint64_t word) {
  out.append(reinterpret_cast<const char*>(&word), sizeof word);
}
void appendDouble(std::string& out, double value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

std::string importToBytes(const std::string& path) {
  Assimp::Importer importer;
  std::string why;
  const aiScene* scene = import(importer, path, why);
  if (!scene) return "E" + why;
  std::string out = "S";
  std::uint64_t points = 0, polygons = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) points += scene->mMeshes[m]->mNumVertices;
  appendWord(out, points);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned i = 0; i < mesh->mNumVertices; ++i)
      for (int k = 0; k < 3; ++k) appendDouble(out, mesh->mVertices[i][k]);
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) polygons += mesh->mFaces[f].mNumIndices >= 3;
  }
  appendWord(out, polygons);
  std::uint64_t base = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices < 3) continue;
      appendWord(out, face.mNumIndices);
      for (unsigned i = 0; i < face.mNumIndices; ++i) appendWord(out, base + face.mIndices[i]);
    }
    base += mesh->mNumVertices;
  }
  return out;
}

// Reads the words importToBytes wrote; false if the bytes end early (a bug, not the file's).
class WordReader {
 public:
  explicit WordReader(std::string_view bytes) : bytes_(bytes) {}
  template <typename T>
  bool next(T& value) {
    if (bytes_.size() - at_ < sizeof value) return false;
    std::memcpy(&value, bytes_.data() + at_, sizeof value);
    at_ += sizeof value;
    return true;
  }

 private:
  std::string_view bytes_;
  std::size_t at_ = 1;  // past the tag
};

bool decodeSoup(std::string_view bytes, PolygonSoup& soup) {
  WordReader in(bytes);
  std::uint64_t points = 0, polygons = 0;
  if (!in.next(points)) return false;
  for (std::uint64_t i = 0; i < points; ++i) {
    std::array<double, 3> p{};
    if (!in.next(p[0]) || !in.next(p[1]) || !in.next(p[2])) return false;
    soup.points.push_back(p);
  }
  if (!in.next(polygons)) return false;
  for (std::uint64_t f = 0; f < polygons; ++f) {
    std::uint64_t size = 0;
    if (!in.next(size) || size > bytes.size()) return false;
    std::vector<std::size_t> polygon(size);
    for (std::size_t& v : polygon) {
      std::uint64_t index = 0;
      if (!in.next(index)) return false;
      v = static_cast<std::size_t>(index);
    }
    soup.polygons.push_back(std::move(polygon));
  }
  return true;
}

// Assimp runs in a child process: Debian's libassimp 5.2 dereferences bad pointers on some
// malformed COLLADA files (a float_array without its count), and such a file must end as an
// input error naming it, not as a crash of the run. Returns "" with the soup filled, or the
// message naming the file.
std::string importIsolated(const std::string& path, PolygonSoup& soup) {
  const ChildCallResult r =
      callInChildProcess([&] { return importToBytes(path); }, kImportTimeoutSeconds);
  const std::string prefix = path + ": cannot parse mesh file with Assimp: ";
  switch (r.status) {
    case ChildCallResult::Status::kDone:
      if (!r.output.empty() && r.output[0] == 'E') return prefix + r.output.substr(1);
      if (!r.output.empty() && r.output[0] == 'S' && decodeSoup(r.output, soup)) return "";
      throw std::logic_error("Assimp import: the child process returned a malformed result");
    case ChildCallResult::Status::kCrashed:
      return prefix + "the importer crashed on it (" + core::describeSignal(r.signal) +
             "): the file is malformed, or uses a feature this Assimp cannot read";
    case ChildCallResult::Status::kTimedOut:
      return prefix + "the importer did not finish within " +
             std::to_string(static_cast<int>(kImportTimeoutSeconds)) + " s";
    case ChildCallResult::Status::kFailed:
      break;
  }
  return prefix + r.error;
}

// The message of the last failed read, for diagnose (the reader interface asks for it after
// read returns false; keeping it spares a second import in a second child).
thread_local std::string lastFailedPath, lastFailure;

bool readWithAssimp(const std::string& path, PolygonSoup& soup) {
  lastFailedPath = path;
  lastFailure = importIsolated(path, soup);
  return lastFailure.empty();
}

std::string diagnoseWithAssimp(const std::string& path) {
  if (path == lastFailedPath && !lastFailure.empty()) return lastFailure;
  PolygonSoup ignored;
  return importIsolated(path, ignored);
}

// Content checks for the formats whose files say what they are: a .dae or .glb that is not one
// is refused before Assimp, which would otherwise try every format it knows on it.
bool isCollada(std::string_view head) { return head.find("<COLLADA") != std::string_view::npos; }
bool isGltf(std::string_view head) {
  const std::size_t first = head.find_first_not_of(" \t\r\n");
  return head.rfind("glTF", 0) == 0 || (first != std::string_view::npos && head[first] == '{');
}

}  // namespace

MeshReader assimpColladaReader() {
  return {"COLLADA", {".dae"}, isCollada, checkSceneFile, readWithAssimp, diagnoseWithAssimp};
}
MeshReader assimpGltfReader() {
  return {"glTF", {".gltf", ".glb"}, isGltf, checkSceneFile, readWithAssimp, diagnoseWithAssimp};
}
MeshReader assimpReader() {
  return {"a format Assimp imports", otherAssimpExtensions(), nullptr, nullptr, readWithAssimp,
          diagnoseWithAssimp};
}

}  // namespace softpath::geometry
