#pragma once
// The mesh file readers and the one place that picks the reader for a file (meshReaderFor): a new
// format joins with its own file (a function returning its MeshReader) and one line of the table
// in MeshReaders.cpp. Readers return the file as it lists the mesh; loadMesh (MeshIO.h) cleans it
// up the same way whatever the reader. Internal to geometry/: no library type appears here.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace softpath::geometry {

// A mesh as its file lists it: positions, and polygons of 0-based indices into them.
struct PolygonSoup {
  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<std::size_t>> polygons;
};

// How many of a file's first bytes recognizes() sees.
constexpr std::size_t kMeshHeadBytes = 512;

struct MeshReader {
  std::string format;                   // for messages: "cannot parse mesh file as <format>"
  std::vector<std::string> extensions;  // lower case, with the dot: ".obj"
  // Whether this reader takes a file with one of its extensions, from its first bytes (up to
  // kMeshHeadBytes); null: every such file. Readers are tried in the table's order.
  bool (*recognizes)(std::string_view head) = nullptr;
  // Checks made before reading (MeshChecks.h); throws core::InputError. May be null.
  void (*checkFile)(const std::string& path, std::uintmax_t fileSize) = nullptr;
  // Reads the file into `soup`; false on a parse error. May throw on corrupt input.
  bool (*read)(const std::string& path, PolygonSoup& soup) = nullptr;
  // After a failed read: a message naming the line the reader stumbled on, or "". May be null.
  std::string (*diagnose)(const std::string& path) = nullptr;
};

// Every reader, in the order they are tried.
const std::vector<MeshReader>& meshReaders();

// Throws core::InputError naming `path` when no reader lists `extension` (lower case, with the
// dot). Made before the file is opened, so that a wrong name is told first.
void checkMeshExtension(const std::string& path, const std::string& extension);

// The first reader that lists `extension` and recognizes the file's first bytes. Throws
// core::InputError naming `path` when none does.
const MeshReader& meshReaderFor(const std::string& path, const std::string& extension);

// Readers, one function per file.
MeshReader cgalObjReader();  // CgalMeshReaders.cpp
MeshReader cgalOffReader();
MeshReader cgalStlReader();
MeshReader cgalPlyReader();
MeshReader assimpColladaReader();  // AssimpMeshReader.cpp (NoAssimpMeshReader.cpp without Assimp)
MeshReader assimpGltfReader();
MeshReader assimpReader();  // every other format Assimp imports

}  // namespace softpath::geometry
