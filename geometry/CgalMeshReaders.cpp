// The readers CGAL provides: OBJ, OFF, STL and PLY, each behind the checks that keep CGAL from
// taking a bad value silently (MeshChecks.h). CGAL stays inside this translation unit.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>

#include <string>
#include <vector>

#include "geometry/MeshChecks.h"
#include "geometry/MeshReaders.h"

namespace softpath::geometry {
namespace {

using Point = CGAL::Exact_predicates_inexact_constructions_kernel::Point_3;

enum class CgalFormat { Obj, Off, Stl, Ply };

// Runs CGAL's polygon soup reader of one format and hands its points over as plain coordinates.
template <CgalFormat format>
bool readWithCgal(const std::string& path, PolygonSoup& soup) {
  std::vector<Point> points;
  const auto options = CGAL::parameters::verbose(false);
  bool ok = false;
  if constexpr (format == CgalFormat::Obj)
    ok = CGAL::IO::read_OBJ(path, points, soup.polygons, options);
  else if constexpr (format == CgalFormat::Off)
    ok = CGAL::IO::read_OFF(path, points, soup.polygons, options);
  else if constexpr (format == CgalFormat::Stl)
    ok = CGAL::IO::read_STL(path, points, soup.polygons, options);
  else
    ok = CGAL::IO::read_PLY(path, points, soup.polygons, options);
  soup.points.reserve(points.size());
  for (const Point& p : points) soup.points.push_back({p.x(), p.y(), p.z()});
  return ok;
}

void checkObjFile(const std::string& path, std::uintmax_t) { checkObjFaceIndices(path); }

}  // namespace

MeshReader cgalObjReader() {
  return {"obj", {".obj"}, nullptr, checkObjFile, readWithCgal<CgalFormat::Obj>, diagnoseObj};
}
MeshReader cgalOffReader() {
  return {"off", {".off"}, nullptr, checkOffFile, readWithCgal<CgalFormat::Off>, nullptr};
}
MeshReader cgalStlReader() {
  return {"stl", {".stl"}, nullptr, checkBinaryStlFinite, readWithCgal<CgalFormat::Stl>, nullptr};
}
MeshReader cgalPlyReader() {
  return {"ply", {".ply"}, nullptr, checkPlyFile, readWithCgal<CgalFormat::Ply>, nullptr};
}

}  // namespace softpath::geometry
