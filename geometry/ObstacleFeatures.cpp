#include "geometry/ObstacleFeatures.h"

#include "core/Error.h"
#include "geometry/BoxPairs.h"

#include <algorithm>
#include <limits>
#include <optional>
#include <string>
#include <utility>

namespace softpath::geometry::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Bounds on what overlapping obstacles can make findCreases hold (docs/failure-modes.md#limits).
constexpr std::size_t kMaxCandidatePairs = 50000000;
constexpr std::size_t kMaxCreases = 2000000;

// The segment where two non-coplanar triangles intersect, if it has positive length.
std::optional<std::pair<Vec3, Vec3>> triangleIntersection(const Tri& A, const Tri& B, double ztol,
                                                          double min_length) {
  if (A.degenerate || B.degenerate) return std::nullopt;
  const std::array<Vec3, 3> va = {A.a, A.b, A.c}, vb = {B.a, B.b, B.c};
  std::array<double, 3> da{}, db{};
  for (int k = 0; k < 3; ++k) {
    da[k] = B.unit.dot(va[k] - B.a);
    db[k] = A.unit.dot(vb[k] - A.a);
  }
  auto oneSide = [ztol](const std::array<double, 3>& d) {
    return (d[0] > ztol && d[1] > ztol && d[2] > ztol) ||
           (d[0] < -ztol && d[1] < -ztol && d[2] < -ztol);
  };
  if (oneSide(da) || oneSide(db)) return std::nullopt;
  if (std::abs(db[0]) <= ztol && std::abs(db[1]) <= ztol && std::abs(db[2]) <= ztol)
    return std::nullopt;  // coplanar: touching faces, not a crease
  const Vec3 dir = A.unit.cross(B.unit);
  if (dir.squaredNorm() < 1e-24) return std::nullopt;
  // Where a triangle meets the other's plane: an interval of the common line.
  auto interval = [&](const std::array<Vec3, 3>& v, const std::array<double, 3>& d, Vec3& lo_pt,
                      Vec3& hi_pt) {
    double lo = kInf, hi = -kInf;
    auto take = [&](const Vec3& x) {
      const double s = dir.dot(x);
      if (s < lo) {
        lo = s;
        lo_pt = x;
      }
      if (s > hi) {
        hi = s;
        hi_pt = x;
      }
    };
    for (int k = 0; k < 3; ++k) {
      const int m = (k + 1) % 3;
      if (std::abs(d[k]) <= ztol) take(v[k]);
      if ((d[k] > ztol && d[m] < -ztol) || (d[k] < -ztol && d[m] > ztol))
        take(v[k] + (d[k] / (d[k] - d[m])) * (v[m] - v[k]));
    }
    return std::pair(lo, hi);
  };
  Vec3 alo, ahi, blo, bhi;
  const auto [a0, a1] = interval(va, da, alo, ahi);
  const auto [b0, b1] = interval(vb, db, blo, bhi);
  if (!(a0 <= a1) || !(b0 <= b1)) return std::nullopt;
  const Vec3 p0 = a0 >= b0 ? alo : blo;
  const Vec3 p1 = a1 <= b1 ? ahi : bhi;
  if (std::max(a0, b0) >= std::min(a1, b1)) return std::nullopt;
  if ((p1 - p0).norm() < min_length) return std::nullopt;
  return std::pair(p0, p1);
}

}  // namespace

void weldVertices(const core::TriangleMesh& mesh, std::vector<int>& weld, std::vector<int>& rep) {
  const auto& V = mesh.V;
  const int nv = mesh.numVertices();
  std::vector<int> order(nv);
  weld.assign(nv, 0);
  rep.clear();
  for (int i = 0; i < nv; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const Vec3 pa = V.row(a).transpose(), pb = V.row(b).transpose();
    if (pa != pb) return lexLess(pa, pb);
    return a < b;
  });
  for (int s = 0; s < nv; ++s) {
    if (s == 0 || V.row(order[s]) != V.row(order[s - 1])) rep.push_back(order[s]);
    weld[order[s]] = static_cast<int>(rep.size()) - 1;
  }
}

// Closed: every directed edge (i, j) of the welded faces is matched by as many (j, i).
bool edgesPaired(const core::TriangleMesh& mesh, const std::vector<int>& weld) {
  const auto& F = mesh.F;
  std::vector<std::pair<std::uint64_t, int>> edges;
  edges.reserve(3 * static_cast<std::size_t>(mesh.numFaces()));
  for (int f = 0; f < mesh.numFaces(); ++f) {
    for (int e = 0; e < 3; ++e) {
      const int i = weld[F(f, e)], j = weld[F(f, (e + 1) % 3)];
      const auto lo_id = static_cast<std::uint64_t>(std::min(i, j));
      const auto hi_id = static_cast<std::uint64_t>(std::max(i, j));
      edges.emplace_back((lo_id << 32) | hi_id, i < j ? 1 : (i > j ? -1 : 0));
    }
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t s = 0; s < edges.size();) {
    int balance = 0;
    std::size_t e = s;
    for (; e < edges.size() && edges[e].first == edges[s].first; ++e) balance += edges[e].second;
    if (balance != 0) return false;
    s = e;
  }
  return true;
}

// Intersection segments of triangles that share no vertex (after welding): the concave creases
// along which overlapping or touching parts meet. A single closed surface without
// self-intersections has none.
std::vector<Crease> findCreases(const core::TriangleMesh& mesh, const std::vector<Tri>& tris,
                                const std::vector<int>& weld, double touch_tol, double min_length) {
  std::vector<Crease> creases;
  if (tris.empty()) return creases;
  const auto& F = mesh.F;
  const double ztol = touch_tol;
  // Candidate pairs: triangles whose boxes overlap (intersecting triangles always do), found by
  // boxes rather than by the grid's cells (BoxPairs.h).
  std::vector<Vec3> los(tris.size()), his(tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t) los[t] = tris[t].lo, his[t] = tris[t].hi;
  // Each candidate is tested as it is found (no list of them); the creases are then put in
  // (tri_a, tri_b) order, independent of the order of the search.
  forEachOverlappingBoxPair(los, his, ztol, kMaxCandidatePairs, [&](int ti, int tj) {
    for (int x = 0; x < 3; ++x)
      for (int y = 0; y < 3; ++y)
        if (weld[F(ti, x)] == weld[F(tj, y)]) return;  // adjacent: they meet at a vertex
    const auto seg = triangleIntersection(tris[ti], tris[tj], ztol, min_length);
    if (!seg) return;
    Crease cr;
    cr.p0 = seg->first;
    cr.p1 = seg->second;
    const Vec3 sum = tris[ti].unit + tris[tj].unit;
    cr.bisector = sum.squaredNorm() > 1e-12 ? Vec3(sum.normalized()) : tris[ti].unit;
    cr.tri_a = ti;
    cr.tri_b = tj;
    creases.push_back(cr);
    if (creases.size() > kMaxCreases)
      throw core::InputError(
          "obstacles: they intersect one another along more than " + std::to_string(kMaxCreases) +
          " segments, the limit: merge overlapping obstacles into one closed mesh, or use "
          "coarser ones");
  });
  std::sort(creases.begin(), creases.end(), [](const Crease& a, const Crease& b) {
    return std::pair(a.tri_a, a.tri_b) < std::pair(b.tri_a, b.tri_b);
  });
  return creases;
}

void bucketCreases(const std::vector<Crease>& creases, double margin, ObstacleGrid& grid) {
  const int ncells = grid.numCells();
  grid.crease_start.assign(ncells + 1, 0);
  grid.crease_items.clear();
  if (creases.empty()) return;
  // Every cell whose inflated box a crease's bounding box reaches, as for the triangles.
  const double inflate = margin + 1e-9 * grid.h;
  auto visitCells = [&](const Crease& cr, auto&& f) {
    const Vec3 a = cr.p0.cwiseMin(cr.p1).array() - inflate,
               bb = cr.p0.cwiseMax(cr.p1).array() + inflate;
    std::array<int, 3> r0, r1;
    grid.cellRange(a, bb, r0, r1);
    for (int k = r0[2]; k <= r1[2]; ++k)
      for (int j = r0[1]; j <= r1[1]; ++j)
        for (int i = r0[0]; i <= r1[0]; ++i) f(grid.index(i, j, k));
  };
  auto& start = grid.crease_start;
  for (const Crease& cr : creases) visitCells(cr, [&](int c) { ++start[c + 1]; });
  for (int c = 0; c < ncells; ++c) start[c + 1] += start[c];
  grid.crease_items.assign(start[ncells], 0);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int c = 0; c < static_cast<int>(creases.size()); ++c)
    visitCells(creases[c], [&](int cell) { grid.crease_items[fill[cell]++] = c; });
}

void findSharpFeatures(const core::TriangleMesh& mesh, const std::vector<Tri>& tris,
                       const std::vector<int>& weld, const std::vector<int>& rep,
                       std::vector<SharpEdge>& sharp_edges, std::vector<int>& sharp_vertices) {
  sharp_edges.clear();
  sharp_vertices.clear();
  const auto& F = mesh.F;
  struct Use {
    std::uint64_t key;
    int face;
    bool forward;
    bool operator<(const Use& o) const { return key != o.key ? key < o.key : face < o.face; }
  };
  std::vector<Use> uses;
  for (int f = 0; f < mesh.numFaces(); ++f)
    for (int e = 0; e < 3; ++e) {
      const int i = weld[F(f, e)], j = weld[F(f, (e + 1) % 3)];
      if (i == j) continue;
      const auto a = static_cast<std::uint64_t>(std::min(i, j)),
                 b = static_cast<std::uint64_t>(std::max(i, j));
      uses.push_back({(a << 32) | b, f, i < j});
    }
  std::sort(uses.begin(), uses.end());
  for (std::size_t s = 0; s < uses.size();) {
    std::size_t e = s;
    while (e < uses.size() && uses[e].key == uses[s].key) ++e;
    bool sharp = true;
    if (e - s == 2 && uses[s].forward != uses[s + 1].forward) {
      const Vec3& n0 = tris[uses[s].face].unit;
      const Vec3& n1 = tris[uses[s + 1].face].unit;
      // A degenerate face has no normal to compare; it does not make its edges features.
      sharp = n0.squaredNorm() > 0 && n1.squaredNorm() > 0 && isSharpDihedral(n0, n1);
    }
    if (sharp) {
      const int w0 = static_cast<int>(uses[s].key >> 32),
                w1 = static_cast<int>(uses[s].key & 0xffffffffu);
      SharpEdge se;
      se.v0 = std::min(rep[w0], rep[w1]);
      se.v1 = std::max(rep[w0], rep[w1]);
      se.p0 = mesh.vertex(se.v0);
      se.p1 = mesh.vertex(se.v1);
      sharp_edges.push_back(se);
      sharp_vertices.push_back(se.v0);
      sharp_vertices.push_back(se.v1);
    }
    s = e;
  }
  std::sort(sharp_vertices.begin(), sharp_vertices.end());
  sharp_vertices.erase(std::unique(sharp_vertices.begin(), sharp_vertices.end()),
                       sharp_vertices.end());
}

}  // namespace softpath::geometry::detail
