#include "geometry/MeshCleanup.h"

// CGAL stays inside this translation unit: it is slow to compile and none of its types appear in
// the public interface.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/Error.h"
#include "geometry/MeshChecks.h"

namespace softpath::geometry {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Polygon = std::vector<std::size_t>;
using Mesh = CGAL::Surface_mesh<Point>;
using core::InputError;

// Drops consecutive repeated indices (including last == first), which readers produce for
// collapsed edges; what is left is what the polygon actually spans.
Polygon withoutRepeats(const Polygon& p) {
  Polygon out;
  out.reserve(p.size());
  for (std::size_t i : p)
    if (out.empty() || out.back() != i) out.push_back(i);
  while (out.size() > 1 && out.front() == out.back()) out.pop_back();
  return out;
}

// Triangulates a polygon with more than three corners by ear clipping in its best-fit plane.
// A plain fan breaks non-convex polygons and, from a corner with collinear neighbours, emits
// zero-area triangles whose removal would tear a hole; ear clipping avoids both for simple
// polygons and falls back to a fan for anything it cannot clip (degenerates are dropped later).
void triangulatePolygon(const std::vector<Point>& pts, const Polygon& poly,
                        std::vector<Polygon>& out) {
  const std::size_t n = poly.size();
  if (n == 3) {
    out.push_back(poly);
    return;
  }
  // Newell normal: robust plane normal for a non-planar or non-convex polygon.
  double nx = 0, ny = 0, nz = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Point& a = pts[poly[i]];
    const Point& b = pts[poly[(i + 1) % n]];
    nx += (a.y() - b.y()) * (a.z() + b.z());
    ny += (a.z() - b.z()) * (a.x() + b.x());
    nz += (a.x() - b.x()) * (a.y() + b.y());
  }
  // Project onto the coordinate plane most orthogonal to the normal, flipped so that the polygon
  // is counter-clockwise in 2D.
  const double ax = std::abs(nx), ay = std::abs(ny), az = std::abs(nz);
  int drop = 2;
  double sign = nz;
  if (ax >= ay && ax >= az) {
    drop = 0;
    sign = nx;
  } else if (ay >= az) {
    drop = 1;
    sign = ny;
  }
  std::vector<std::array<double, 2>> q(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Point& p = pts[poly[i]];
    const double c[3] = {p.x(), p.y(), p.z()};
    const int u = (drop + 1) % 3, v = (drop + 2) % 3;
    q[i] = {c[u], sign < 0 ? -c[v] : c[v]};
  }
  auto cross = [&](std::size_t a, std::size_t b, std::size_t c) {
    return (q[b][0] - q[a][0]) * (q[c][1] - q[a][1]) - (q[b][1] - q[a][1]) * (q[c][0] - q[a][0]);
  };
  std::vector<std::size_t> ring(n);
  for (std::size_t i = 0; i < n; ++i) ring[i] = i;
  while (ring.size() > 3) {
    bool clipped = false;
    const std::size_t m = ring.size();
    for (std::size_t k = 0; k < m && !clipped; ++k) {
      const std::size_t a = ring[(k + m - 1) % m], b = ring[k], c = ring[(k + 1) % m];
      if (!(cross(a, b, c) > 0)) continue;  // reflex or flat corner: not an ear
      bool empty = true;
      for (std::size_t t : ring) {
        if (t == a || t == b || t == c || poly[t] == poly[a] || poly[t] == poly[b] ||
            poly[t] == poly[c])
          continue;
        if (cross(a, b, t) >= 0 && cross(b, c, t) >= 0 && cross(c, a, t) >= 0) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      out.push_back({poly[a], poly[b], poly[c]});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(k));
      clipped = true;
    }
    if (!clipped) break;
  }
  for (std::size_t k = 1; k + 1 < ring.size(); ++k)
    out.push_back({poly[ring[0]], poly[ring[k]], poly[ring[k + 1]]});
}

// Signed volume of the faces listed in `faces`, measured from their first vertex to limit
// cancellation far from the origin.
double signedVolume(const std::vector<Point>& pts, const std::vector<Polygon>& polys,
                    const std::vector<std::size_t>& faces) {
  if (faces.empty()) return 0.0;
  const Point& o = pts[polys[faces.front()][0]];
  double six = 0.0;
  for (std::size_t f : faces) {
    const auto a = pts[polys[f][0]] - o, b = pts[polys[f][1]] - o, c = pts[polys[f][2]] - o;
    six += a * CGAL::cross_product(b, c);
  }
  return six / 6.0;
}

// True when triangle t lists the same three corners as r in the same cyclic order.
bool sameCyclicOrder(const std::array<std::size_t, 3>& t, const std::array<std::size_t, 3>& r) {
  for (int s = 0; s < 3; ++s)
    if (t[0] == r[s] && t[1] == r[(s + 1) % 3] && t[2] == r[(s + 2) % 3]) return true;
  return false;
}

// Readers do not all check these (CGAL 5.5's OBJ reader lets index == #vertices through).
void checkSoupValues(const std::string& path, const PolygonSoup& soup) {
  for (std::size_t i = 0; i < soup.points.size(); ++i) {
    const auto& [x, y, z] = soup.points[i];
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
      throw InputError(path + ": vertex " + std::to_string(i + 1) + " has a non-finite coordinate");
    checkCoordinate(path, i, x, y, z);
  }
  for (std::size_t f = 0; f < soup.polygons.size(); ++f)
    for (std::size_t v : soup.polygons[f])
      if (v >= soup.points.size())
        throw InputError(path + ": face " + std::to_string(f + 1) + " references vertex " +
                         std::to_string(v + 1) + " but the file has " +
                         std::to_string(soup.points.size()) + " vertices");
}

// Triangulates every polygon, dropping faces that span no area: repeated indices leave fewer than
// three corners, and collinear corners (exact predicate) give zero area.
std::vector<Polygon> triangulateSoup(const std::vector<Point>& points,
                                     const std::vector<Polygon>& polygons, MeshLoadReport& rep) {
  std::vector<Polygon> triangles;
  triangles.reserve(polygons.size());
  for (const Polygon& raw : polygons) {
    const Polygon p = withoutRepeats(raw);
    if (p.size() < 3) {
      ++rep.removed_degenerate;
      continue;
    }
    std::vector<Polygon> tris;
    triangulatePolygon(points, p, tris);
    for (Polygon& t : tris) {
      if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0] ||
          CGAL::collinear(points[t[0]], points[t[1]], points[t[2]])) {
        ++rep.removed_degenerate;
        continue;
      }
      triangles.push_back(std::move(t));
    }
  }
  return triangles;
}

// The corners each triangle had before orient_polygon_soup, which keeps polygon order and only
// reverses or re-indexes polygons in place: afterwards they tell which faces ended up flipped.
struct InputCorners {
  std::size_t uniquePoints = 0;  // points before orienting split any
  std::vector<std::array<std::size_t, 3>> triangles;
};

// Orients each component consistently; vertices where the surface is not a disk (edges with more
// than two faces, parts touching at a vertex, orientation conflicts) are duplicated, which turns
// touching parts into separate manifold components. A robot must need no such split.
InputCorners orientConsistently(const std::string& path, MeshRole role, std::vector<Point>& points,
                                std::vector<Polygon>& triangles, MeshLoadReport& rep) {
  InputCorners before;
  before.uniquePoints = points.size();
  before.triangles.resize(triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f)
    before.triangles[f] = {triangles[f][0], triangles[f][1], triangles[f][2]};
  const bool manifold = PMP::orient_polygon_soup(points, triangles);
  const std::size_t splitPoints = points.size() - before.uniquePoints;
  if (!manifold) {
    if (role == MeshRole::Robot)
      throw InputError(
          path + ": robot mesh is not manifold or not orientable (" + std::to_string(splitPoints) +
          " vertices had to be split: edges shared by more than two faces, parts touching at a "
          "vertex, or inconsistent orientation)");
    rep.warnings.push_back(
        path + ": " + std::to_string(splitPoints) +
        " non-manifold vertices split; touching parts are treated as separate components");
  }
  if (!PMP::is_polygon_soup_a_polygon_mesh(triangles))
    throw InputError(path + ": mesh could not be turned into a manifold surface");
  return before;
}

// The connected components of the surface and the border edges of each.
struct Components {
  std::vector<std::size_t> ofFace;              // component of each triangle
  std::vector<std::vector<std::size_t>> faces;  // triangles of each component
  std::vector<int> borderEdges;                 // of each component
  int totalBorder = 0;
};

Components findComponents(const std::string& path, const std::vector<Point>& points,
                          const std::vector<Polygon>& triangles, Mesh& mesh) {
  PMP::polygon_soup_to_polygon_mesh(points, triangles, mesh);
  if (mesh.number_of_faces() != triangles.size() || mesh.number_of_vertices() != points.size())
    throw InputError(path + ": mesh could not be turned into a manifold surface");
  // Face i of the Surface_mesh is triangle i: polygon_soup_to_polygon_mesh adds them in order.
  auto [fcc, created] = mesh.add_property_map<Mesh::Face_index, std::size_t>("f:softpath_cc", 0);
  (void)created;
  const std::size_t ncc = PMP::connected_components(mesh, fcc);
  Components cc;
  cc.ofFace.resize(triangles.size());
  cc.faces.resize(ncc);
  for (Mesh::Face_index f : mesh.faces()) {
    cc.ofFace[static_cast<std::size_t>(f)] = fcc[f];
    cc.faces[fcc[f]].push_back(static_cast<std::size_t>(f));
  }
  cc.borderEdges.assign(ncc, 0);
  for (Mesh::Halfedge_index h : mesh.halfedges()) {
    if (!mesh.is_border(h)) continue;
    ++cc.borderEdges[fcc[mesh.face(mesh.opposite(h))]];
    ++cc.totalBorder;
  }
  return cc;
}

void checkRobotSurface(const std::string& path, const Mesh& mesh, const Components& cc,
                       MeshLoadReport& rep) {
  if (cc.faces.size() != 1)
    throw InputError(path + ": robot mesh has " + std::to_string(cc.faces.size()) +
                     " connected components; it must be one closed surface");
  if (cc.totalBorder > 0)
    throw InputError(path + ": robot mesh is not closed (" + std::to_string(cc.totalBorder) +
                     " border edges); it must be a watertight surface");
  rep.self_intersecting = PMP::does_self_intersect(mesh);
  if (rep.self_intersecting) throw InputError(path + ": robot mesh is self-intersecting");
}

// Whether closed component c encloses negative volume; "no volume" is relative to the
// component's own size, so small parts are not flagged.
bool enclosesNegativeVolume(const std::string& path, MeshRole role,
                            const std::vector<Point>& points, const std::vector<Polygon>& triangles,
                            const std::vector<std::size_t>& faces, MeshLoadReport& rep) {
  CGAL::Bbox_3 bb;
  for (std::size_t f : faces)
    for (std::size_t v : triangles[f]) bb += points[v].bbox();
  const double diag =
      std::sqrt(CGAL::square(bb.xmax() - bb.xmin()) + CGAL::square(bb.ymax() - bb.ymin()) +
                CGAL::square(bb.zmax() - bb.zmin()));
  const double vol = signedVolume(points, triangles, faces);
  if (std::abs(vol) <= 1e-12 * diag * diag * diag) {
    if (role == MeshRole::Robot) throw InputError(path + ": robot mesh encloses no volume");
    rep.warnings.push_back(path + ": a closed component encloses no volume");
  }
  return vol < 0;
}

// Closed components are oriented to enclose positive volume; flipping a whole component keeps it
// consistent. Open ones keep the orientation orient_polygon_soup gave them. Returns, for each
// component, whether it is to be flipped.
std::vector<bool> orientOutward(const std::string& path, MeshRole role,
                                const std::vector<Point>& points,
                                const std::vector<Polygon>& triangles, const InputCorners& before,
                                const Components& cc, MeshLoadReport& rep) {
  std::map<Point, std::size_t> original;  // positions are unique after merging
  auto toOriginal = [&](std::size_t v) {
    if (v < before.uniquePoints) return v;
    if (original.empty())
      for (std::size_t i = 0; i < before.uniquePoints; ++i) original.emplace(points[i], i);
    return original.at(points[v]);
  };
  const std::size_t ncc = cc.faces.size();
  int openComponents = 0;
  std::vector<bool> flip(ncc, false);
  for (std::size_t c = 0; c < ncc; ++c) {
    if (cc.borderEdges[c] > 0)
      ++openComponents;
    else
      flip[c] = enclosesNegativeVolume(path, role, points, triangles, cc.faces[c], rep);
    // Reoriented: most faces of the component now run opposite to how the file listed them.
    std::size_t reversed = 0;
    for (std::size_t f : cc.faces[c]) {
      const std::array<std::size_t, 3> now = {
          toOriginal(triangles[f][0]), toOriginal(triangles[f][1]), toOriginal(triangles[f][2])};
      if (sameCyclicOrder(now, before.triangles[f]) == flip[c]) ++reversed;
    }
    if (2 * reversed > cc.faces[c].size()) ++rep.reoriented_components;
    rep.flipped_faces += static_cast<int>(reversed);
  }
  if (rep.flipped_faces > 0)
    rep.warnings.push_back(path + ": " + std::to_string(rep.flipped_faces) + " of " +
                           std::to_string(triangles.size()) +
                           " faces were flipped so that every closed part faces outward");
  rep.closed = openComponents == 0;
  if (openComponents > 0)
    rep.warnings.push_back(path + ": " + std::to_string(openComponents) + " of " +
                           std::to_string(ncc) + " components are open (" +
                           std::to_string(cc.totalBorder) +
                           " border edges): inside tests fall back to surface distance");
  return flip;
}

core::TriangleMesh toTriangleMesh(const std::vector<Point>& points,
                                  const std::vector<Polygon>& triangles, const Components& cc,
                                  const std::vector<bool>& flip) {
  core::TriangleMesh out;
  out.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i)
    out.V.row(static_cast<Eigen::Index>(i)) << points[i].x(), points[i].y(), points[i].z();
  out.F.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const Polygon& t = triangles[i];
    const bool rev = flip[cc.ofFace[i]];
    out.F.row(static_cast<Eigen::Index>(i)) << static_cast<int>(t[0]),
        static_cast<int>(rev ? t[2] : t[1]), static_cast<int>(rev ? t[1] : t[2]);
  }
  return out;
}

}  // namespace

core::TriangleMesh cleanUpMesh(const std::string& path, PolygonSoup soup, MeshRole role,
                               MeshLoadReport& rep) {
  checkSoupValues(path, soup);
  std::vector<Point> points;
  points.reserve(soup.points.size());
  for (const auto& [x, y, z] : soup.points) points.emplace_back(x, y, z);
  soup.points = {};
  std::vector<Polygon> polygons = std::move(soup.polygons);
  rep.merged_vertices =
      static_cast<int>(PMP::merge_duplicate_points_in_polygon_soup(points, polygons));
  std::vector<Polygon> triangles = triangulateSoup(points, polygons, rep);
  polygons = {};
  // Keeps one face of each group with the same vertex set (whatever its orientation).
  rep.removed_duplicate =
      static_cast<int>(PMP::merge_duplicate_polygons_in_polygon_soup(points, triangles));
  PMP::remove_isolated_points_in_polygon_soup(points, triangles);
  if (triangles.empty()) throw InputError(path + ": mesh has no non-degenerate triangles");

  const InputCorners before = orientConsistently(path, role, points, triangles, rep);
  Mesh mesh;
  const Components cc = findComponents(path, points, triangles, mesh);
  rep.components = static_cast<int>(cc.faces.size());
  if (role == MeshRole::Robot) checkRobotSurface(path, mesh, cc, rep);
  const std::vector<bool> flip = orientOutward(path, role, points, triangles, before, cc, rep);
  return toTriangleMesh(points, triangles, cc, flip);
}

}  // namespace softpath::geometry
