// The readers CGAL provides: OBJ, OFF, STL and PLY, each behind the checks that keep CGAL from
// taking a bad value silently (MeshChecks.h). CGAL stays inside this translation unit.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>

#include <string>
#include <utility>
#include <vector>

#include "geometry/MeshChecks.h"
#include "geometry/MeshReaders.h"

namespace softpath::geometry {
namespace {

using Point = CGAL::Exact_predicates_inexact_constructions_kernel::Point_3;

// Runs one of CGAL's polygon soup readers and hands its points over as plain coordinates.
template <class Read>
bool readWithCgal(const std::string& path, PolygonSoup& soup, Read&& read) {
  std::vector<Point> points;
  const bool ok = read(path, points, soup.polygons);
  soup.points.reserve(points.size());
  for (const Point& p : points) soup.points.push_back({p.x(), p.y(), p.z()});
  return ok;
}

bool readObj(const std::string& path, PolygonSoup& soup) {
  return readWithCgal(path, soup, [](const std::string& p, auto& points, auto& polygons) {
    return CGAL::IO::read_OBJ(p, points, polygons, CGAL::parameters::verbose(false));
  });
}

bool readOff(const std::string& path, PolygonSoup& soup) {
  return readWithCgal(path, soup, [](const std::string& p, auto& points, auto& polygons) {
    return CGAL::IO::read_OFF(p, points, polygons, CGAL::parameters::verbose(false));
  });
}

bool readStl(const std::string& path, PolygonSoup& soup) {
  return readWithCgal(path, soup, [](const std::string& p, auto& points, auto& polygons) {
    return CGAL::IO::read_STL(p, points, polygons, CGAL::parameters::verbose(false));
  });
}

bool readPly(const std::string& path, PolygonSoup& soup) {
  return readWithCgal(path, soup, [](const std::string& p, auto& points, auto& polygons) {
    return CGAL::IO::read_PLY(p, points, polygons, CGAL::parameters::verbose(false));
  });
}

void checkObjFile(const std::string& path, std::uintmax_t) { checkObjFaceIndices(path); }

}  // namespace

MeshReader cgalObjReader() {
  return {"obj", {".obj"}, nullptr, checkObjFile, readObj, diagnoseObj};
}
MeshReader cgalOffReader() { return {"off", {".off"}, nullptr, checkOffFile, readOff, nullptr}; }
MeshReader cgalStlReader() {
  return {"stl", {".stl"}, nullptr, checkBinaryStlFinite, readStl, nullptr};
}
MeshReader cgalPlyReader() { return {"ply", {".ply"}, nullptr, checkPlyFile, readPly, nullptr}; }

}  // namespace softpath::geometry
