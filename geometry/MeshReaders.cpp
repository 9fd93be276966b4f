#include "geometry/MeshReaders.h"

#include <algorithm>
#include <fstream>

#include "core/Error.h"

namespace softpath::geometry {

const std::vector<MeshReader>& meshReaders() {
  static const std::vector<MeshReader> readers = {
      cgalObjReader(),       cgalOffReader(),    cgalStlReader(), cgalPlyReader(),
      assimpColladaReader(), assimpGltfReader(), assimpReader(),
  };
  return readers;
}

namespace {

bool lists(const MeshReader& reader, const std::string& extension) {
  return std::find(reader.extensions.begin(), reader.extensions.end(), extension) !=
         reader.extensions.end();
}

// ".obj, .off, .stl or .ply": every extension of the table, in its order.
std::string knownExtensions() {
  std::vector<std::string> all;
  for (const MeshReader& reader : meshReaders())
    for (const std::string& e : reader.extensions)
      if (std::find(all.begin(), all.end(), e) == all.end()) all.push_back(e);
  std::string out;
  for (std::size_t i = 0; i < all.size(); ++i)
    out += (i == 0 ? "" : i + 1 == all.size() ? " or " : ", ") + all[i];
  return out;
}

std::string fileHead(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(kMeshHeadBytes, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  return head;
}

}  // namespace

void checkMeshExtension(const std::string& path, const std::string& extension) {
  for (const MeshReader& reader : meshReaders())
    if (lists(reader, extension)) return;
  throw core::InputError(path + ": unknown mesh file extension '" + extension + "' (expected " +
                         knownExtensions() + ")");
}

const MeshReader& meshReaderFor(const std::string& path, const std::string& extension) {
  checkMeshExtension(path, extension);
  std::string head;
  bool headRead = false;
  for (const MeshReader& reader : meshReaders()) {
    if (!lists(reader, extension)) continue;
    if (!reader.recognizes) return reader;
    if (!headRead) head = fileHead(path), headRead = true;
    if (reader.recognizes(head)) return reader;
  }
  throw core::InputError(path + ": no mesh reader recognizes the content of this " +
                         extension.substr(1) + " file");
}

}  // namespace softpath::geometry
