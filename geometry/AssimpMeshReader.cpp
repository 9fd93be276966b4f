// The formats CGAL's readers do not take (COLLADA, glTF and GLB, 3DS, FBX and every other one
// Assimp imports), read with Assimp into the polygon soup that MeshCleanup.h cleans up as it does
// the CGAL readers' (docs/usage.md#mesh-files). Assimp stays inside this translation unit.
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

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

// After a failed read: Assimp's own reason (the import runs again; only bad files pay for it).
std::string diagnoseWithAssimp(const std::string& path) {
  Assimp::Importer importer;
  std::string why;
  if (import(importer, path, why)) return "";
  return path + ": cannot parse mesh file with Assimp: " + why;
}

bool readWithAssimp(const std::string& path, PolygonSoup& soup) {
  Assimp::Importer importer;
  std::string why;
  const aiScene* scene = import(importer, path, why);
  if (!scene) return false;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    const std::size_t base = soup.points.size();
    for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
      const aiVector3D& v = mesh->mVertices[i];
      soup.points.push_back({v.x, v.y, v.z});
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices < 3) continue;
      std::vector<std::size_t> polygon(face.mIndices, face.mIndices + face.mNumIndices);
      for (std::size_t& v : polygon) v += base;
      soup.polygons.push_back(std::move(polygon));
    }
  }
  return true;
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
