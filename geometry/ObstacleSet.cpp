// ObstacleSet: the static obstacles as one triangle soup, with
//  - a uniform grid (ObstacleGrid.h) for the per-step queries;
//  - an FCL AABB tree of the triangles for long segments and unbounded distance searches; we
//    traverse its nodes ourselves with exact segment and point tests, because FCL has no segment
//    primitive and its narrow phase works with GJK tolerances;
//  - "creases" (ObstacleFeatures.h): the intersection segments of triangles of parts that
//    overlap or touch. The boundary of the union of overlapping parts is bounded by these
//    segments, so the nearest point through which an inside point leaves every part is either
//    the closest point of a triangle or the closest point of a crease.
// A moved-from ObstacleSet may only be destroyed or assigned to.
#include "geometry/ObstacleSet.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/AABB.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <stdexcept>
#include <utility>

#include "core/Error.h"
#include "geometry/ObstacleFeatures.h"
#include "geometry/ObstacleGrid.h"
#include "geometry/ObstacleTriangle.h"

namespace softpath::geometry {
using detail::Crease;
using detail::SharpEdge;
using detail::Tri;
namespace {

using Vec3 = Eigen::Vector3d;
constexpr double kInf = std::numeric_limits<double>::infinity();

// A possible exit point of an inside query: the closest point of a triangle or of a crease.
struct ExitCandidate {
  double d2;
  Vec3 x;
  int tri, crease;
};

}  // namespace

struct ObstacleSet::Impl {
  core::TriangleMesh mesh;
  bool finalized = false;

  std::vector<Tri> tris;
  bool is_closed = true;
  Eigen::AlignedBox3d box;
  double margin = 0;
  double touch_tol = 0;  // distance under which a segment "touches" a triangle
  double exit_eps = 0;   // step off the surface used to test that an exit point is outside
  double tiny = 0;       // distances below this give no direction

  detail::ObstacleGrid grid;

  std::vector<Crease> creases;
  std::vector<SharpEdge> sharp_edges;
  std::vector<int> sharp_vertices;  // merged() ids
  std::unique_ptr<fcl::BVHModel<fcl::AABBd>> bvh;

  void requireFinalized() const {
    if (!finalized)
      throw std::logic_error(
          "ObstacleSet: finalize() must be called after add() and before queries");
  }

  int winding(const Vec3& p) const { return grid.winding(tris, p); }
  bool inside(const Vec3& p) const { return is_closed && winding(p) >= 1; }
  bool outsideAll(const Vec3& p) const { return winding(p) < 1; }

  void buildBvh();

  // ---- BVH searches ----
  // Visits triangles whose (inflated) box the segment p-q meets; stops when f returns true.
  template <class F>
  bool forEachTriangleAlong(const Vec3& p, const Vec3& q, double inflate, F&& f) const {
    if (!bvh || bvh->getNumBVs() == 0) return false;
    const Vec3 d = q - p;
    std::vector<int> stack;
    stack.reserve(64);
    stack.push_back(0);
    while (!stack.empty()) {
      const auto& node = bvh->getBV(stack.back());
      stack.pop_back();
      const Vec3 nlo = node.bv.min_.array() - inflate, nhi = node.bv.max_.array() + inflate;
      if (!segmentHitsBox(p, d, nlo, nhi)) continue;
      if (node.isLeaf()) {
        if (f(node.primitiveId())) return true;
      } else {
        stack.push_back(node.leftChild());
        stack.push_back(node.rightChild());
      }
    }
    return false;
  }

  // Triangles in increasing distance from p (best-first over the tree); `visit(tri, point,
  // distance)` returns true to stop.
  template <class F>
  void nearestTriangles(const Vec3& p, F&& visit) const {
    if (!bvh || bvh->getNumBVs() == 0) return;
    using Entry = std::pair<double, int>;  // (squared distance, node id >= 0 or -(tri + 1))
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
    auto push = [&](int id) {
      const auto& node = bvh->getBV(id);
      if (node.isLeaf()) {
        const int t = node.primitiveId();
        queue.emplace((closestOnTri(tris[t], p) - p).squaredNorm(), -(t + 1));
      } else {
        queue.emplace(boxDistance2(p, node.bv.min_, node.bv.max_), id);
      }
    };
    push(0);
    while (!queue.empty()) {
      const auto [d2, id] = queue.top();
      queue.pop();
      if (id >= 0) {
        const auto& node = bvh->getBV(id);
        push(node.leftChild());
        push(node.rightChild());
        continue;
      }
      const int t = -id - 1;
      if (visit(t, closestOnTri(tris[t], p), std::sqrt(d2))) return;
    }
  }

  // ---- proximity ----
  // Accepts x as the exit of inside point p if a step off the surface along one of a few
  // directions lands outside every part.
  std::optional<SurfaceProximity> tryExit(const Vec3& p, const Vec3& x, double dist, int tri,
                                          int crease) const {
    std::array<Vec3, 3> dirs;
    int n = 0;
    const Vec3 away = dist > tiny ? Vec3((x - p) / dist) : Vec3::Zero();
    if (crease >= 0) {
      dirs[n++] = creases[crease].bisector;
      if (dist > tiny) dirs[n++] = away;
    } else {
      const Vec3& face = tris[tri].unit;
      if (dist > tiny) dirs[n++] = away;
      if (face.squaredNorm() > 0) dirs[n++] = face;
      const Vec3 mid = away + face;
      if (dist > tiny && mid.squaredNorm() > 1e-12) dirs[n++] = mid.normalized();
    }
    for (int s = 0; s < n; ++s) {
      if (!outsideAll(x + exit_eps * dirs[s])) continue;
      SurfaceProximity r;
      r.point = x;
      r.normal = dirs[s];
      r.distance = dist;
      r.inside = true;
      if (crease >= 0) {
        const Crease& c = creases[crease];
        r.triangle =
            tris[c.tri_a].unit.dot(dirs[s]) >= tris[c.tri_b].unit.dot(dirs[s]) ? c.tri_a : c.tri_b;
      } else {
        r.triangle = tri;
      }
      return r;
    }
    return std::nullopt;
  }

  // Exit of an inside point through the candidates of its own cell (exact when the exit is
  // within `margin`: every triangle and crease within margin of the cell is listed).
  std::optional<SurfaceProximity> exitNear(const Vec3& p, int cell) const {
    // Reused per thread: no allocation in the per-step loop, and const queries stay safe to run
    // from several threads.
    thread_local std::vector<ExitCandidate> cands;
    cands.clear();
    const double m2 = margin * margin;
    for (int s = grid.tri_start[cell]; s < grid.tri_start[cell + 1]; ++s) {
      const int t = grid.tri_items[s];
      if (boxDistance2(p, tris[t].lo, tris[t].hi) > m2) continue;
      const Vec3 x = closestOnTri(tris[t], p);
      const double d2 = (x - p).squaredNorm();
      if (d2 <= m2) cands.push_back({d2, x, t, -1});
    }
    for (int s = grid.crease_start[cell]; s < grid.crease_start[cell + 1]; ++s) {
      const int c = grid.crease_items[s];
      const Vec3 x = closestPointOnSegment(p, creases[c].p0, creases[c].p1);
      const double d2 = (x - p).squaredNorm();
      if (d2 <= m2) cands.push_back({d2, x, -1, c});
    }
    // Nearest first; the first is nearly always accepted, so select rather than sort.
    while (!cands.empty()) {
      const auto it = std::min_element(
          cands.begin(), cands.end(),
          [](const ExitCandidate& u, const ExitCandidate& v) { return u.d2 < v.d2; });
      const ExitCandidate c = *it;
      if (auto r = tryExit(p, c.x, std::sqrt(c.d2), c.tri, c.crease)) return r;
      *it = cands.back();
      cands.pop_back();
    }
    return std::nullopt;
  }

  // Exit of an inside point over all triangles (best-first through the tree) and all creases,
  // in increasing distance: the rare deep case, correctness first.
  std::optional<SurfaceProximity> exitGlobal(const Vec3& p) const {
    std::vector<std::pair<double, int>> cc;
    cc.reserve(creases.size());
    for (int c = 0; c < static_cast<int>(creases.size()); ++c)
      cc.emplace_back((closestPointOnSegment(p, creases[c].p0, creases[c].p1) - p).norm(), c);
    std::sort(cc.begin(), cc.end());
    std::size_t next_crease = 0;
    std::optional<SurfaceProximity> result, nearest;
    nearestTriangles(p, [&](int t, const Vec3& x, double dist) {
      for (; next_crease < cc.size() && cc[next_crease].first <= dist; ++next_crease) {
        const int c = cc[next_crease].second;
        const Vec3 xc = closestPointOnSegment(p, creases[c].p0, creases[c].p1);
        if ((result = tryExit(p, xc, cc[next_crease].first, -1, c))) return true;
      }
      if (!nearest) {
        nearest = SurfaceProximity{x, tris[t].unit, dist, true, t};
      }
      return static_cast<bool>(result = tryExit(p, x, dist, t, -1));
    });
    if (result) return result;
    for (; next_crease < cc.size(); ++next_crease) {
      const int c = cc[next_crease].second;
      const Vec3 xc = closestPointOnSegment(p, creases[c].p0, creases[c].p1);
      if ((result = tryExit(p, xc, cc[next_crease].first, -1, c))) return result;
    }
    // No candidate passed the exit test (only possible through rounding on degenerate input):
    // the nearest surface point is still the best available answer.
    return nearest;
  }

  SurfaceProximity outsideResult(const Vec3& p, const Vec3& x, double dist, int t) const {
    SurfaceProximity r;
    r.point = x;
    r.normal = dist > tiny ? Vec3((p - x) / dist) : tris[t].unit;
    r.distance = dist;
    r.inside = false;
    r.triangle = t;
    return r;
  }
};

// ---------------------------------------------------------------------------------------------

ObstacleSet::ObstacleSet() : impl_(std::make_unique<Impl>()) {}
ObstacleSet::~ObstacleSet() = default;
ObstacleSet::ObstacleSet(ObstacleSet&&) noexcept = default;
ObstacleSet& ObstacleSet::operator=(ObstacleSet&&) noexcept = default;

void ObstacleSet::add(const core::TriangleMesh& mesh) {
  if (!mesh.V.allFinite())
    throw core::InputError("ObstacleSet::add: obstacle mesh has a non-finite vertex coordinate");
  if (mesh.numFaces() > 0 && (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= mesh.numVertices()))
    throw core::InputError("ObstacleSet::add: obstacle mesh has a face index out of range (" +
                           std::to_string(mesh.numVertices()) + " vertices)");
  impl_->mesh.append(mesh);
  impl_->finalized = false;  // the structures describe the old set
}

void ObstacleSet::finalize(double cell_size, double margin) {
  if (!(cell_size > 0) || !std::isfinite(cell_size))
    throw core::InputError("ObstacleSet::finalize: cell_size must be positive and finite, got " +
                           std::to_string(cell_size));
  if (!(margin >= 0) || !std::isfinite(margin))
    throw core::InputError("ObstacleSet::finalize: margin must be >= 0 and finite, got " +
                           std::to_string(margin));
  Impl& m = *impl_;
  const auto& V = m.mesh.V;
  const auto& F = m.mesh.F;
  const int nf = m.mesh.numFaces(), nv = m.mesh.numVertices();
  m.margin = margin;

  m.box.setEmpty();
  for (int i = 0; i < nv; ++i) m.box.extend(m.mesh.vertex(i));
  const double scale = nf > 0 ? std::max(m.box.diagonal().norm(), cell_size) : cell_size;
  m.touch_tol = 1e-12 * scale;

  m.tris.resize(nf);
  for (int f = 0; f < nf; ++f) {
    Tri& t = m.tris[f];
    t.a = V.row(F(f, 0)).transpose();
    t.b = V.row(F(f, 1)).transpose();
    t.c = V.row(F(f, 2)).transpose();
    t.n = (t.b - t.a).cross(t.c - t.a);
    const double len = t.n.norm();
    const double longest = std::max({(t.b - t.a).norm(), (t.c - t.b).norm(), (t.a - t.c).norm()});
    t.degenerate = !(len > 1e-14 * longest * longest);
    t.unit = t.degenerate ? Vec3::Zero() : Vec3(t.n / len);
    if (t.degenerate) t.n.setZero();  // a sliver has no side: it never counts as crossed
    t.lo = t.a.cwiseMin(t.b).cwiseMin(t.c);
    t.hi = t.a.cwiseMax(t.b).cwiseMax(t.c);
  }

  std::vector<int> weld, rep;
  detail::weldVertices(m.mesh, weld, rep);
  m.is_closed = detail::edgesPaired(m.mesh, weld);

  const double h = detail::ObstacleGrid::cellSizeFor(m.box, cell_size, margin);
  m.creases = detail::findCreases(m.mesh, m.tris, weld, m.touch_tol, 1e-9 * h);
  m.grid.build(m.tris, m.box, cell_size, margin, m.is_closed);
  m.exit_eps = 1e-7 * m.grid.h;
  m.tiny = 1e-9 * m.grid.h;
  detail::bucketCreases(m.creases, margin, m.grid);
  detail::findSharpFeatures(m.mesh, m.tris, weld, rep, m.sharp_edges, m.sharp_vertices);
  m.buildBvh();
  m.finalized = true;
}

void ObstacleSet::Impl::buildBvh() {
  bvh.reset();
  if (tris.empty()) return;
  std::vector<fcl::Vector3d> verts(mesh.numVertices());
  for (int i = 0; i < mesh.numVertices(); ++i) verts[i] = mesh.vertex(i);
  std::vector<fcl::Triangle> faces(mesh.numFaces());
  for (int f = 0; f < mesh.numFaces(); ++f)
    faces[f] = fcl::Triangle(mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2));
  auto model = std::make_unique<fcl::BVHModel<fcl::AABBd>>();
  if (model->beginModel(static_cast<int>(faces.size()), static_cast<int>(verts.size())) !=
          fcl::BVH_OK ||
      model->addSubModel(verts, faces) != fcl::BVH_OK || model->endModel() != fcl::BVH_OK)
    throw std::runtime_error("ObstacleSet: FCL could not build the obstacle BVH");
  bvh = std::move(model);
}

bool ObstacleSet::empty() const { return impl_->mesh.numFaces() == 0; }
int ObstacleSet::numTriangles() const { return impl_->mesh.numFaces(); }
const core::TriangleMesh& ObstacleSet::merged() const { return impl_->mesh; }
bool ObstacleSet::closed() const {
  if (impl_->finalized) return impl_->is_closed;
  std::vector<int> weld, rep;
  detail::weldVertices(impl_->mesh, weld, rep);
  return detail::edgesPaired(impl_->mesh, weld);
}
Eigen::AlignedBox3d ObstacleSet::bounds() const {
  Eigen::AlignedBox3d b;
  b.setEmpty();
  for (int i = 0; i < impl_->mesh.numVertices(); ++i) b.extend(impl_->mesh.vertex(i));
  return b;
}

int ObstacleSet::windingNumber(const Eigen::Vector3d& p) const {
  impl_->requireFinalized();
  return impl_->winding(p);
}

bool ObstacleSet::isInside(const Eigen::Vector3d& p) const {
  impl_->requireFinalized();
  return impl_->inside(p);
}

bool ObstacleSet::segmentCollides(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  const Impl& m = *impl_;
  m.requireFinalized();
  if (m.tris.empty()) return false;
  const bool touches = m.forEachTriangleAlong(
      a, b, 2 * m.touch_tol, [&](int t) { return segmentTouches(m.tris[t], a, b, m.touch_tol); });
  // Touching nothing, the whole segment is in one region: that of its first endpoint.
  return touches || m.inside(a);
}

double ObstacleSet::clearance(const Eigen::Vector3d& p) const {
  const Impl& m = *impl_;
  m.requireFinalized();
  if (m.tris.empty()) return kInf;
  if (m.inside(p)) return 0;
  return surfaceDistance(p);
}

double ObstacleSet::surfaceDistance(const Eigen::Vector3d& p) const {
  const Impl& m = *impl_;
  m.requireFinalized();
  double best = kInf;
  m.nearestTriangles(p, [&](int, const Vec3&, double d) {
    best = d;
    return true;
  });
  return best;
}

std::optional<SurfaceProximity> ObstacleSet::proximity(const Eigen::Vector3d& p,
                                                       double max_distance) const {
  const Impl& m = *impl_;
  m.requireFinalized();
  if (m.tris.empty()) return std::nullopt;
  int i, j, k;
  const detail::ObstacleGrid& g = m.grid;
  const int cell = g.cellOf(p, i, j, k);
  const bool exact_in_cell = max_distance <= m.margin;

  if (cell < 0) {
    // Outside the grid: farther than margin + one cell from every triangle, and outside.
    if (exact_in_cell) return std::nullopt;
    std::optional<SurfaceProximity> r;
    m.nearestTriangles(p, [&](int t, const Vec3& x, double d) {
      if (d <= max_distance) r = m.outsideResult(p, x, d, t);
      return true;
    });
    return r;
  }

  const int b = g.tri_start[cell], e = g.tri_start[cell + 1];
  const int w = g.windingInCell(m.tris, p, cell, i, j, k);

  if (!m.is_closed || w < 1) {
    if (!exact_in_cell) {
      std::optional<SurfaceProximity> r;
      m.nearestTriangles(p, [&](int t, const Vec3& x, double d) {
        if (d <= max_distance) r = m.outsideResult(p, x, d, t);
        return true;
      });
      return r;
    }
    double best2 = max_distance >= 0 ? max_distance * max_distance : -1.0;
    int best_t = -1;
    Vec3 best_x;
    for (int s = b; s < e; ++s) {
      const int t = g.tri_items[s];
      const Tri& tri = m.tris[t];
      if (boxDistance2(p, tri.lo, tri.hi) > best2) continue;
      const Vec3 x = closestOnTri(tri, p);
      const double d2 = (x - p).squaredNorm();
      if (d2 <= best2) {
        best2 = d2;
        best_t = t;
        best_x = x;
      }
    }
    if (best_t < 0) return std::nullopt;
    return m.outsideResult(p, best_x, std::sqrt(best2), best_t);
  }

  if (b != e || g.crease_start[cell] != g.crease_start[cell + 1])
    if (auto r = m.exitNear(p, cell)) return r;
  return m.exitGlobal(p);
}

std::optional<SurfaceHit> ObstacleSet::firstEntry(const Eigen::Vector3d& a,
                                                  const Eigen::Vector3d& b) const {
  const Impl& m = *impl_;
  m.requireFinalized();
  if (m.tris.empty()) return std::nullopt;
  double best_t = kInf;
  int best_tri = -1;
  auto test = [&](int t) {
    const double s = entryParameter(m.tris[t], a, b);
    if (s >= 0 && s < best_t) {
      best_t = s;
      best_tri = t;
    }
  };
  // Cells of the segment's bounding box (the grid covers every triangle), or the tree for a
  // segment spanning many cells.
  const Vec3 slo = a.cwiseMin(b).array() - m.touch_tol, shi = a.cwiseMax(b).array() + m.touch_tol;
  const detail::ObstacleGrid& g = m.grid;
  const Vec3 glo = g.lo, ghi = g.lo + Vec3(g.nx, g.ny, g.nz) * g.h;
  if ((slo.array() > ghi.array()).any() || (shi.array() < glo.array()).any()) return std::nullopt;
  std::array<int, 3> r0, r1;
  g.cellRange(slo, shi, r0, r1);
  std::int64_t count = 1;
  for (int d = 0; d < 3; ++d) count *= r1[d] - r0[d] + 1;
  if (count > 27) {
    m.forEachTriangleAlong(a, b, m.touch_tol, [&](int t) {
      test(t);
      return false;
    });
  } else {
    // Tests a triangle listed in several cells more than once: cheaper than deduplicating for
    // the short segments this is meant for, and the minimum is the same.
    for (int k = r0[2]; k <= r1[2]; ++k)
      for (int j = r0[1]; j <= r1[1]; ++j)
        for (int i = r0[0]; i <= r1[0]; ++i) {
          const int c = g.index(i, j, k);
          for (int s = g.tri_start[c]; s < g.tri_start[c + 1]; ++s) test(g.tri_items[s]);
        }
  }
  if (best_tri < 0) return std::nullopt;
  SurfaceHit hit;
  hit.t = best_t;
  hit.point = a + best_t * (b - a);
  hit.normal = m.tris[best_tri].unit;
  hit.triangle = best_tri;
  return hit;
}

void ObstacleSet::sharpFeaturesIn(const Eigen::AlignedBox3d& box, std::vector<int>& vertices,
                                  std::vector<std::pair<int, int>>& edges) const {
  const Impl& m = *impl_;
  m.requireFinalized();
  vertices.clear();
  edges.clear();
  if (box.isEmpty()) return;
  for (const int v : m.sharp_vertices)
    if (box.contains(m.mesh.vertex(v))) vertices.push_back(v);
  for (const SharpEdge& e : m.sharp_edges)
    if (segmentHitsBox(e.p0, e.p1 - e.p0, box.min(), box.max())) edges.emplace_back(e.v0, e.v1);
}

}  // namespace softpath::geometry
