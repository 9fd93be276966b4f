#pragma once
// Features of the obstacle surface: sharp edges and vertices (which the contact resolver keeps
// out of the robot and rounds with a fillet), and creases (where overlapping parts meet, the
// exits of the union that no single triangle gives).
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "core/TriangleMesh.h"
#include "geometry/ObstacleGrid.h"

namespace softpath::geometry {

// One definition of "sharp" for the obstacle set and the contact resolver: an edge whose two
// faces turn by more than this angle. The contact resolver's fillets are built only on edges
// that this test (through ObstacleSet::sharpFeaturesIn) calls sharp.
inline constexpr double kSharpDihedralDeg = 20.0;

// True when faces with unit normals n0 and n1 meet at a sharp edge.
inline bool isSharpDihedral(const Eigen::Vector3d& n0, const Eigen::Vector3d& n1) {
  // std::cos is not constexpr: computed once.
  static const double cos_limit = std::cos(kSharpDihedralDeg * std::numbers::pi / 180.0);
  return n0.dot(n1) < cos_limit;
}

namespace detail {

// An intersection segment of two triangles (of parts that overlap or touch).
struct Crease {
  Vec3 p0, p1;
  Vec3 bisector;  // unit, normalised sum of the two outward normals: points into the free wedge
  int tri_a = -1, tri_b = -1;
};

struct SharpEdge {
  int v0, v1;  // merged() vertex ids, v0 < v1
  Vec3 p0, p1;
};

// Welds exactly coincident vertices, so that parts given as unshared soups still pair up their
// edges (closedness, adjacency for sharp features and creases). weld[v] is the group of vertex v,
// rep[g] the smallest vertex id of group g.
void weldVertices(const core::TriangleMesh& mesh, std::vector<int>& weld, std::vector<int>& rep);

// Closed: every directed edge (i, j) of the welded faces is matched by as many (j, i).
bool edgesPaired(const core::TriangleMesh& mesh, const std::vector<int>& weld);

// Intersection segments, at least min_length long, of triangles that share no vertex (after
// welding), in (tri_a, tri_b) order. Run before the grid is built: overlapping obstacles that
// the limits refuse are refused before the grid's cell lists take time and memory.
std::vector<Crease> findCreases(const core::TriangleMesh& mesh, const std::vector<Tri>& tris,
                                const std::vector<int>& weld, double touch_tol, double min_length);

// Fills the grid's crease lists: every cell within margin of a crease.
void bucketCreases(const std::vector<Crease>& creases, double margin, ObstacleGrid& grid);

// Sharp edges (isSharpDihedral, boundary, other than two faces, or two faces of the same
// direction) and, sorted and unique, their end vertices.
void findSharpFeatures(const core::TriangleMesh& mesh, const std::vector<Tri>& tris,
                       const std::vector<int>& weld, const std::vector<int>& rep,
                       std::vector<SharpEdge>& edges, std::vector<int>& vertices);

}  // namespace detail
}  // namespace softpath::geometry
