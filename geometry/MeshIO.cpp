#include "geometry/MeshIO.h"

// Loading is three steps: the file itself (found, a regular file, within the size limit), the
// reader its extension and content pick (MeshReaders.h) with that reader's own checks, then the
// cleanup every mesh goes through (MeshCleanup.h).
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include "core/Error.h"
#include "core/InputLimits.h"
#include "geometry/MeshCleanup.h"
#include "geometry/MeshReaders.h"

namespace softpath::geometry {
namespace {

using core::InputError;

// CGAL holds a mesh in about ten times its file's size: 256 MiB of OBJ (about 3 million
// triangles) is already 2 GB of memory.
constexpr std::uintmax_t kMaxMeshBytes = 256 * core::kMiB;

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return ext;
}

// The checks every mesh file passes before a reader opens it; returns its size.
std::uintmax_t checkMeshFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": mesh file not found");
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": not a regular file");
  core::checkInputFile(path, kMaxMeshBytes, "mesh file");
  if (!std::ifstream(path))
    throw InputError(path + ": cannot open mesh file: " + std::strerror(errno));
  const std::uintmax_t fileSize = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path + ": cannot read mesh file size: " + ec.message());
  if (fileSize == 0) throw InputError(path + ": mesh file is empty");
  return fileSize;
}

PolygonSoup readSoup(const std::string& path, const MeshReader& reader, MeshLoadReport& rep) {
  PolygonSoup soup;
  bool ok = false;
  try {
    ok = reader.read(path, soup);
  } catch (const std::exception& e) {
    // Readers can throw on corrupt headers (e.g. bad_alloc for an absurd element count).
    throw InputError(path + ": cannot parse mesh file: " + e.what());
  }
  rep.input_vertices = static_cast<int>(soup.points.size());
  rep.input_faces = static_cast<int>(soup.polygons.size());
  if (!ok) {
    if (reader.diagnose) {
      const std::string why = reader.diagnose(path);
      if (!why.empty()) throw InputError(why);
    }
    throw InputError(path + ": cannot parse mesh file as " + reader.format +
                     " (corrupt, truncated, or not a mesh in this format)");
  }
  if (soup.polygons.empty()) throw InputError(path + ": mesh file holds no faces");
  return soup;
}

core::TriangleMesh load(const std::string& path, MeshRole role, MeshLoadReport& rep) {
  const std::string ext = lowerExtension(path);
  checkMeshExtension(path, ext);
  const std::uintmax_t fileSize = checkMeshFile(path);
  const MeshReader& reader = meshReaderFor(path, ext);
  if (reader.checkFile) reader.checkFile(path, fileSize);
  return cleanUpMesh(path, readSoup(path, reader, rep), role, rep);
}

}  // namespace

core::TriangleMesh loadMesh(const std::string& path, MeshRole role, MeshLoadReport* report) {
  MeshLoadReport local;
  MeshLoadReport& rep = report ? *report : local;
  rep = MeshLoadReport{};
  rep.path = path;
  try {
    return load(path, role, rep);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    // A CGAL precondition or allocation failure on hostile input is still bad input.
    throw InputError(path + ": cannot process mesh: " + e.what());
  }
}

void writeObj(const std::string& path, const core::TriangleMesh& mesh) {
  const int nv = mesh.numVertices();
  for (int f = 0; f < mesh.numFaces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.F(f, k) < 0 || mesh.F(f, k) >= nv)
        throw InputError(path + ": cannot write OBJ: face " + std::to_string(f) +
                         " references vertex " + std::to_string(mesh.F(f, k)) + " of " +
                         std::to_string(nv));
  std::FILE* fp = std::fopen(path.c_str(), "w");
  if (!fp) throw InputError(path + ": cannot open for writing: " + std::strerror(errno));
  bool ok = true;
  // %.17g round-trips every double exactly.
  for (int i = 0; i < nv && ok; ++i)
    ok = std::fprintf(fp, "v %.17g %.17g %.17g\n", mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2)) > 0;
  for (int f = 0; f < mesh.numFaces() && ok; ++f)
    ok = std::fprintf(fp, "f %d %d %d\n", mesh.F(f, 0) + 1, mesh.F(f, 1) + 1, mesh.F(f, 2) + 1) > 0;
  ok = std::ferror(fp) == 0 && ok;
  const int closeErr = std::fclose(fp);
  if (!ok || closeErr != 0)
    throw InputError(path + ": error while writing OBJ: " + std::strerror(errno));
}

}  // namespace softpath::geometry
