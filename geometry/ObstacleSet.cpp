// ObstacleSet: the static obstacles as one triangle soup, with
//  - a uniform grid (cell lists of the triangles within `margin` of each cell, and the integer
//    winding number at one reference point per cell) for the per-step queries, so that a query
//    costs one cell lookup plus exact tests against the few triangles of that cell;
//  - an FCL AABB tree of the triangles for long segments and unbounded distance searches; we
//    traverse its nodes ourselves with exact segment and point tests, because FCL has no segment
//    primitive and its narrow phase works with GJK tolerances;
//  - "creases": the intersection segments of triangles of parts that overlap or touch. The
//    boundary of the union of overlapping parts is bounded by these segments, so the nearest
//    point through which an inside point leaves every part is either the closest point of a
//    triangle or the closest point of a crease.
// A moved-from ObstacleSet may only be destroyed or assigned to.
#include "geometry/ObstacleSet.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/AABB.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <queue>
#include <stdexcept>
#include <utility>

#include "core/Error.h"

namespace softpath::geometry {
namespace {

using Vec3 = Eigen::Vector3d;
constexpr double kInf = std::numeric_limits<double>::infinity();

// A triangle with what the hot loops need next to each other in memory.
struct Tri {
  Vec3 a, b, c;
  Vec3 n;       // (b - a) x (c - a), unnormalised: the plane tests use it directly
  Vec3 unit;    // unit outward normal; zero for a degenerate triangle
  Vec3 lo, hi;  // bounding box
  bool degenerate = false;
};

// An intersection segment of two triangles (of parts that overlap or touch).
struct Crease {
  Vec3 p0, p1;
  Vec3 bisector;  // unit, normalised sum of the two outward normals: points into the free wedge
  int tri_a = -1, tri_b = -1;
};

// A possible exit point of an inside query: the closest point of a triangle or of a crease.
struct ExitCandidate {
  double d2;
  Vec3 x;
  int tri, crease;
};

struct SharpEdge {
  int v0, v1;  // merged() vertex ids, v0 < v1
  Vec3 p0, p1;
};

bool lexLess(const Vec3& u, const Vec3& v) {
  if (u.x() != v.x()) return u.x() < v.x();
  if (u.y() != v.y()) return u.y() < v.y();
  return u.z() < v.z();
}

// Orientation of edge (u, v) about the line through r with direction d, computed in a canonical
// vertex order so that the value is exactly antisymmetric in (u, v) whatever the compiler does
// with the arithmetic: a line through an edge shared by two triangles then sees opposite signs
// in the two, and never slips between them.
double edgeValue(const Vec3& r, const Vec3& d, const Vec3& u, const Vec3& v) {
  if (lexLess(v, u)) return -d.dot((v - r).cross(u - r));
  return d.dot((u - r).cross(v - r));
}

// Strict sign of edgeValue with exact zeros broken by the canonical order (antisymmetric too),
// so that a line through a shared edge crosses exactly one of its two triangles.
int edgeSign(const Vec3& r, const Vec3& d, const Vec3& u, const Vec3& v) {
  const double o = edgeValue(r, d, u, v);
  if (o > 0) return 1;
  if (o < 0) return -1;
  return lexLess(u, v) ? 1 : -1;
}

// Signed crossing of segment r -> q with t: +1 when it goes from the front (outside) to the back
// (inside), -1 the other way, 0 when it misses. A point on the plane counts as in front.
int crossing(const Tri& t, const Vec3& r, const Vec3& q) {
  const bool fr = t.n.dot(r - t.a) >= 0;
  const bool fq = t.n.dot(q - t.a) >= 0;
  if (fr == fq) return 0;
  const Vec3 d = q - r;
  const int s = edgeSign(r, d, t.a, t.b);
  if (edgeSign(r, d, t.b, t.c) != s || edgeSign(r, d, t.c, t.a) != s) return 0;
  return fr ? 1 : -1;
}

// Parameter of the crossing of a -> b from the front of t to its back, or -1. Edge tests are
// inclusive (a hit on a shared edge is found in at least one of its triangles).
double entryParameter(const Tri& t, const Vec3& a, const Vec3& b) {
  const double sa = t.n.dot(a - t.a), sb = t.n.dot(b - t.a);
  if (!(sa >= 0 && sb < 0)) return -1;
  const Vec3 d = b - a;
  const double o0 = edgeValue(a, d, t.a, t.b);
  const double o1 = edgeValue(a, d, t.b, t.c);
  const double o2 = edgeValue(a, d, t.c, t.a);
  const bool through = (o0 >= 0 && o1 >= 0 && o2 >= 0) || (o0 <= 0 && o1 <= 0 && o2 <= 0);
  if (!through) return -1;
  return std::clamp(sa / (sa - sb), 0.0, 1.0);
}

Vec3 closestOnSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  if (l2 <= 0) return a;
  return a + std::clamp(ab.dot(p - a) / l2, 0.0, 1.0) * ab;
}

// Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection 5.1.5).
Vec3 closestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Same, safe for degenerate triangles (Ericson's barycentric formula divides by the area).
Vec3 closestOnTri(const Tri& t, const Vec3& p) {
  if (!t.degenerate) return closestOnTriangle(p, t.a, t.b, t.c);
  Vec3 best = closestOnSegment(p, t.a, t.b);
  for (const Vec3& x : {closestOnSegment(p, t.b, t.c), closestOnSegment(p, t.c, t.a)})
    if ((x - p).squaredNorm() < (best - p).squaredNorm()) best = x;
  return best;
}

// Squared distance between segments p1-q1 and p2-q2 (Ericson 5.1.9).
double segmentSegmentDistance2(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2) {
  const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= 0 && e <= 0) return r.squaredNorm();
  if (a <= 0) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 0) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + s * d1) - (p2 + t * d2)).squaredNorm();
}

// True when the closed segment p-q comes within `tol` of the closed triangle: it crosses the
// plane inside the triangle, or the nearest pair is an endpoint to the triangle or the segment to
// an edge (the complete list of cases for a segment and a triangle that do not cross).
bool segmentTouches(const Tri& t, const Vec3& p, const Vec3& q, double tol) {
  const double tol2 = tol * tol;
  if (!t.degenerate) {
    const double sp = t.unit.dot(p - t.a), sq = t.unit.dot(q - t.a);
    if ((sp > tol && sq > tol) || (sp < -tol && sq < -tol)) return false;
    if (sp * sq <= 0 && sp != sq) {
      const Vec3 x = p + (sp / (sp - sq)) * (q - p);
      if ((closestOnTriangle(x, t.a, t.b, t.c) - x).squaredNorm() <= tol2) return true;
    }
    if ((closestOnTriangle(p, t.a, t.b, t.c) - p).squaredNorm() <= tol2) return true;
    if ((closestOnTriangle(q, t.a, t.b, t.c) - q).squaredNorm() <= tol2) return true;
  }
  return segmentSegmentDistance2(p, q, t.a, t.b) <= tol2 ||
         segmentSegmentDistance2(p, q, t.b, t.c) <= tol2 ||
         segmentSegmentDistance2(p, q, t.c, t.a) <= tol2;
}

double boxDistance2(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).squaredNorm();
}

// Slab test of the closed segment p + s d, s in [0, 1], against the closed box [lo, hi].
bool segmentHitsBox(const Vec3& p, const Vec3& d, const Vec3& lo, const Vec3& hi) {
  double s0 = 0, s1 = 1;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-300) {
      if (p[i] < lo[i] || p[i] > hi[i]) return false;
      continue;
    }
    const double inv = 1.0 / d[i];
    double ta = (lo[i] - p[i]) * inv, tb = (hi[i] - p[i]) * inv;
    if (ta > tb) std::swap(ta, tb);
    s0 = std::max(s0, ta);
    s1 = std::min(s1, tb);
    if (s0 > s1) return false;
  }
  return true;
}

// Separating-axis test of a triangle against the box centre +- half (Akenine-Moller): cell
// lists hold only triangles that reach the inflated cell, not everything their bounding box
// touches, so that cells near a large slanted face stay empty.
bool triangleOverlapsBox(const Tri& t, const Vec3& centre, const Vec3& half) {
  const Vec3 v0 = t.a - centre, v1 = t.b - centre, v2 = t.c - centre;
  for (int i = 0; i < 3; ++i) {
    if (std::min({v0[i], v1[i], v2[i]}) > half[i]) return false;
    if (std::max({v0[i], v1[i], v2[i]}) < -half[i]) return false;
  }
  if (std::abs(t.n.dot(v0)) > half.dot(t.n.cwiseAbs())) return false;
  const std::array<Vec3, 3> edges = {v1 - v0, v2 - v1, v0 - v2};
  for (int i = 0; i < 3; ++i) {
    for (const Vec3& e : edges) {
      const Vec3 axis = Vec3::Unit(i).cross(e);
      const double p0 = axis.dot(v0), p1 = axis.dot(v1), p2 = axis.dot(v2);
      const double r = half.dot(axis.cwiseAbs());
      if (std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r) return false;
    }
  }
  return true;
}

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

// Welds exactly coincident vertices, so that parts given as unshared soups still pair up their
// edges (closedness, adjacency for sharp features and creases). weld[v] is the group of vertex v,
// rep[g] the smallest vertex id of group g.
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

// Offsets of the cell reference points from the cell centres, in cells: far from simple
// fractions, so that reference points and the axis-aligned segments between them never lie on
// the planes or edges of ordinary obstacles. The later ones are used if the first fails the
// grid's consistency check.
constexpr std::array<std::array<double, 3>, 3> kReferenceOffsets = {{
    {0.1234567, 0.2345678, 0.3456789},
    {0.2718281, -0.1414213, 0.3141592},
    {-0.3819660, 0.1732050, -0.2236067},
}};

// Caps memory (a few ints per cell) for absurdly small cells; the cell grows to fit.
constexpr std::int64_t kMaxCells = std::int64_t{1} << 23;
// Bounds the cell lists (a margin of many cells puts each triangle in many cells).
constexpr std::int64_t kMaxListEntries = std::int64_t{1} << 28;

constexpr double kSharpAngleDeg = 20.0;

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

  // Grid: cell (i, j, k) spans lo + [i, i+1] h etc. Lists are CSR arrays, each list sorted.
  Vec3 lo = Vec3::Zero();
  double h = 1, inv_h = 1;
  int nx = 0, ny = 0, nz = 0;
  Vec3 ref_offset = Vec3::Zero();  // reference point = lo + (ijk + 0.5 + ref_offset) h
  std::vector<int> tri_start, tri_items;
  std::vector<int> crease_start, crease_items;
  std::vector<int> wind;  // winding number at each cell's reference point

  std::vector<Crease> creases;
  std::vector<SharpEdge> sharp_edges;
  std::vector<int> sharp_vertices;  // merged() ids
  std::unique_ptr<fcl::BVHModel<fcl::AABBd>> bvh;

  void requireFinalized() const {
    if (!finalized)
      throw std::logic_error(
          "ObstacleSet: finalize() must be called after add() and before queries");
  }

  // ---- grid ----
  int cellOf(const Vec3& p, int& i, int& j, int& k) const {
    const double fx = (p.x() - lo.x()) * inv_h, fy = (p.y() - lo.y()) * inv_h,
                 fz = (p.z() - lo.z()) * inv_h;
    if (!(fx >= 0 && fx < nx && fy >= 0 && fy < ny && fz >= 0 && fz < nz)) return -1;
    i = std::min(static_cast<int>(fx), nx - 1);
    j = std::min(static_cast<int>(fy), ny - 1);
    k = std::min(static_cast<int>(fz), nz - 1);
    return index(i, j, k);
  }
  int index(int i, int j, int k) const { return (k * ny + j) * nx + i; }
  Vec3 refPoint(int i, int j, int k) const {
    return lo + (Vec3(i, j, k) + Vec3::Constant(0.5) + ref_offset) * h;
  }

  int winding(const Vec3& p) const {
    int i, j, k;
    const int cell = cellOf(p, i, j, k);
    if (cell < 0) return 0;
    int w = wind[cell];
    const int b = tri_start[cell], e = tri_start[cell + 1];
    if (b == e) return w;
    const Vec3 r = refPoint(i, j, k);
    for (int s = b; s < e; ++s) w += crossing(tris[tri_items[s]], r, p);
    return w;
  }
  bool inside(const Vec3& p) const { return is_closed && winding(p) >= 1; }
  bool outsideAll(const Vec3& p) const { return winding(p) < 1; }

  // Crossings of ref(c0) -> ref(c1) with the triangles listed in either cell, each once.
  int crossingsBetween(int c0, int c1, const Vec3& r0, const Vec3& r1) const {
    int w = 0;
    int s0 = tri_start[c0], e0 = tri_start[c0 + 1], s1 = tri_start[c1], e1 = tri_start[c1 + 1];
    while (s0 < e0 || s1 < e1) {
      int t;
      if (s1 >= e1 || (s0 < e0 && tri_items[s0] < tri_items[s1])) {
        t = tri_items[s0++];
      } else if (s0 >= e0 || tri_items[s1] < tri_items[s0]) {
        t = tri_items[s1++];
      } else {
        t = tri_items[s0++];
        ++s1;
      }
      w += crossing(tris[t], r0, r1);
    }
    return w;
  }

  void buildGrid(double cell_size);
  bool propagateWinding();
  void buildCreases(const std::vector<int>& weld);
  void buildSharpFeatures(const std::vector<int>& weld, const std::vector<int>& rep);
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
    for (int s = tri_start[cell]; s < tri_start[cell + 1]; ++s) {
      const int t = tri_items[s];
      if (boxDistance2(p, tris[t].lo, tris[t].hi) > m2) continue;
      const Vec3 x = closestOnTri(tris[t], p);
      const double d2 = (x - p).squaredNorm();
      if (d2 <= m2) cands.push_back({d2, x, t, -1});
    }
    for (int s = crease_start[cell]; s < crease_start[cell + 1]; ++s) {
      const int c = crease_items[s];
      const Vec3 x = closestOnSegment(p, creases[c].p0, creases[c].p1);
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
      cc.emplace_back((closestOnSegment(p, creases[c].p0, creases[c].p1) - p).norm(), c);
    std::sort(cc.begin(), cc.end());
    std::size_t next_crease = 0;
    std::optional<SurfaceProximity> result, nearest;
    nearestTriangles(p, [&](int t, const Vec3& x, double dist) {
      for (; next_crease < cc.size() && cc[next_crease].first <= dist; ++next_crease) {
        const int c = cc[next_crease].second;
        const Vec3 xc = closestOnSegment(p, creases[c].p0, creases[c].p1);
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
      const Vec3 xc = closestOnSegment(p, creases[c].p0, creases[c].p1);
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
  weldVertices(m.mesh, weld, rep);
  m.is_closed = edgesPaired(m.mesh, weld);

  m.buildGrid(cell_size);
  m.exit_eps = 1e-7 * m.h;
  m.tiny = 1e-9 * m.h;
  m.buildCreases(weld);
  m.buildSharpFeatures(weld, rep);
  m.buildBvh();
  m.finalized = true;
}

void ObstacleSet::Impl::buildGrid(double cell_size) {
  if (tris.empty()) {
    nx = ny = nz = 0;
    h = cell_size;
    inv_h = 1 / h;
    tri_start.assign(1, 0);
    tri_items.clear();
    wind.clear();
    return;
  }
  h = cell_size;
  for (;;) {
    lo = box.min() - Vec3::Constant(h + margin);
    const Vec3 extent = box.sizes() + 2 * Vec3::Constant(h + margin);
    const double cx = std::max(1.0, std::ceil(extent.x() / h));
    const double cy = std::max(1.0, std::ceil(extent.y() / h));
    const double cz = std::max(1.0, std::ceil(extent.z() / h));
    if (cx * cy * cz <= static_cast<double>(kMaxCells)) {
      nx = static_cast<int>(cx);
      ny = static_cast<int>(cy);
      nz = static_cast<int>(cz);
      break;
    }
    h *= std::cbrt(cx * cy * cz / static_cast<double>(kMaxCells)) * 1.01;
  }
  inv_h = 1 / h;
  const int ncells = nx * ny * nz;

  // Bucket each triangle into the cells whose box, inflated by margin, it reaches (a slack of
  // 1e-9 cells keeps the test conservative under rounding).
  const double inflate = margin + 1e-9 * h;
  const Vec3 half = Vec3::Constant(0.5 * h + inflate);
  auto range = [&](const Vec3& a, const Vec3& b, std::array<int, 3>& r0, std::array<int, 3>& r1) {
    const std::array<int, 3> n = {nx, ny, nz};
    for (int d = 0; d < 3; ++d) {
      r0[d] =
          std::clamp(static_cast<int>(std::floor((a[d] - inflate - lo[d]) * inv_h)), 0, n[d] - 1);
      r1[d] =
          std::clamp(static_cast<int>(std::floor((b[d] + inflate - lo[d]) * inv_h)), 0, n[d] - 1);
    }
  };
  auto visitCells = [&](const Tri& t, auto&& f) {
    std::array<int, 3> r0, r1;
    range(t.lo, t.hi, r0, r1);
    for (int k = r0[2]; k <= r1[2]; ++k)
      for (int j = r0[1]; j <= r1[1]; ++j)
        for (int i = r0[0]; i <= r1[0]; ++i) {
          const Vec3 centre = lo + (Vec3(i, j, k) + Vec3::Constant(0.5)) * h;
          if (triangleOverlapsBox(t, centre, half)) f(index(i, j, k));
        }
  };
  tri_start.assign(ncells + 1, 0);
  std::int64_t entries = 0;
  for (const Tri& t : tris)
    visitCells(t, [&](int c) {
      ++tri_start[c + 1];
      ++entries;
    });
  if (entries > kMaxListEntries)
    throw core::InputError("ObstacleSet::finalize: the cell lists would hold " +
                           std::to_string(entries) + " entries (margin " + std::to_string(margin) +
                           " against cell " + std::to_string(h) +
                           "); use a larger cell_size or a smaller margin");
  for (int c = 0; c < ncells; ++c) tri_start[c + 1] += tri_start[c];
  tri_items.assign(tri_start[ncells], 0);
  {
    std::vector<int> fill(tri_start.begin(), tri_start.end() - 1);
    for (int t = 0; t < static_cast<int>(tris.size()); ++t)
      visitCells(tris[t], [&](int c) { tri_items[fill[c]++] = t; });
  }

  for (const auto& off : kReferenceOffsets) {
    ref_offset = Vec3(off[0], off[1], off[2]);
    if (propagateWinding() || !is_closed) break;
  }
}

// Winding numbers at the reference points: along each x row from the first cell, which lies
// outside the obstacles' bounds (winding 0), adding the signed crossings between neighbouring
// reference points. Then every y and z neighbour pair and the last cell of every row are checked
// against the same rule; a mismatch means a reference segment hit a degenerate configuration
// (for a closed set), and the caller retries with other offsets.
bool ObstacleSet::Impl::propagateWinding() {
  wind.assign(static_cast<std::size_t>(nx) * ny * nz, 0);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      int w = 0;
      Vec3 r0 = refPoint(0, j, k);
      wind[index(0, j, k)] = 0;
      for (int i = 1; i < nx; ++i) {
        const Vec3 r1 = refPoint(i, j, k);
        w += crossingsBetween(index(i - 1, j, k), index(i, j, k), r0, r1);
        wind[index(i, j, k)] = w;
        r0 = r1;
      }
      if (w != 0) return false;
    }
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int c = index(i, j, k);
        const Vec3 r = refPoint(i, j, k);
        if (j + 1 < ny) {
          const int n = index(i, j + 1, k);
          if (wind[n] != wind[c] + crossingsBetween(c, n, r, refPoint(i, j + 1, k))) return false;
        }
        if (k + 1 < nz) {
          const int n = index(i, j, k + 1);
          if (wind[n] != wind[c] + crossingsBetween(c, n, r, refPoint(i, j, k + 1))) return false;
        }
      }
  return true;
}

// Intersection segments of triangles that share no vertex (after welding): the concave creases
// along which overlapping or touching parts meet. A single closed surface without
// self-intersections has none.
void ObstacleSet::Impl::buildCreases(const std::vector<int>& weld) {
  creases.clear();
  const int ncells = nx * ny * nz;
  crease_start.assign(ncells + 1, 0);
  crease_items.clear();
  if (tris.empty()) return;
  const auto& F = mesh.F;
  const double ztol = touch_tol, min_length = 1e-9 * h;
  // Candidate partners of each triangle: later triangles listed in the cells its own box
  // reaches whose boxes overlap its box (intersecting triangles always do).
  std::vector<int> partners;
  for (int ti = 0; ti < static_cast<int>(tris.size()); ++ti) {
    const Tri& A = tris[ti];
    partners.clear();
    std::array<int, 3> r0, r1;
    const std::array<int, 3> n = {nx, ny, nz};
    for (int d = 0; d < 3; ++d) {
      r0[d] =
          std::clamp(static_cast<int>(std::floor((A.lo[d] - ztol - lo[d]) * inv_h)), 0, n[d] - 1);
      r1[d] =
          std::clamp(static_cast<int>(std::floor((A.hi[d] + ztol - lo[d]) * inv_h)), 0, n[d] - 1);
    }
    for (int k = r0[2]; k <= r1[2]; ++k)
      for (int j = r0[1]; j <= r1[1]; ++j)
        for (int i = r0[0]; i <= r1[0]; ++i) {
          const int c = index(i, j, k);
          for (int s = tri_start[c]; s < tri_start[c + 1]; ++s) {
            const int tj = tri_items[s];
            if (tj <= ti) continue;
            const Tri& B = tris[tj];
            if ((A.lo.array() > B.hi.array() + ztol).any() ||
                (B.lo.array() > A.hi.array() + ztol).any())
              continue;
            partners.push_back(tj);
          }
        }
    std::sort(partners.begin(), partners.end());
    partners.erase(std::unique(partners.begin(), partners.end()), partners.end());
    for (const int tj : partners) {
      bool adjacent = false;
      for (int x = 0; x < 3 && !adjacent; ++x)
        for (int y = 0; y < 3 && !adjacent; ++y) adjacent = weld[F(ti, x)] == weld[F(tj, y)];
      if (adjacent) continue;
      const auto seg = triangleIntersection(tris[ti], tris[tj], ztol, min_length);
      if (!seg) continue;
      Crease cr;
      cr.p0 = seg->first;
      cr.p1 = seg->second;
      const Vec3 sum = tris[ti].unit + tris[tj].unit;
      cr.bisector = sum.squaredNorm() > 1e-12 ? Vec3(sum.normalized()) : tris[ti].unit;
      cr.tri_a = ti;
      cr.tri_b = tj;
      creases.push_back(cr);
    }
  }
  // Bucket creases like triangles: every cell whose inflated box their bounding box reaches.
  const double inflate = margin + 1e-9 * h;
  auto visitCells = [&](const Crease& cr, auto&& f) {
    const Vec3 a = cr.p0.cwiseMin(cr.p1).array() - inflate,
               bb = cr.p0.cwiseMax(cr.p1).array() + inflate;
    const std::array<int, 3> n = {nx, ny, nz};
    std::array<int, 3> r0, r1;
    for (int d = 0; d < 3; ++d) {
      r0[d] = std::clamp(static_cast<int>(std::floor((a[d] - lo[d]) * inv_h)), 0, n[d] - 1);
      r1[d] = std::clamp(static_cast<int>(std::floor((bb[d] - lo[d]) * inv_h)), 0, n[d] - 1);
    }
    for (int k = r0[2]; k <= r1[2]; ++k)
      for (int j = r0[1]; j <= r1[1]; ++j)
        for (int i = r0[0]; i <= r1[0]; ++i) f(index(i, j, k));
  };
  for (const Crease& cr : creases) visitCells(cr, [&](int c) { ++crease_start[c + 1]; });
  for (int c = 0; c < ncells; ++c) crease_start[c + 1] += crease_start[c];
  crease_items.assign(crease_start[ncells], 0);
  std::vector<int> fill(crease_start.begin(), crease_start.end() - 1);
  for (int c = 0; c < static_cast<int>(creases.size()); ++c)
    visitCells(creases[c], [&](int cell) { crease_items[fill[cell]++] = c; });
}

// Edges whose two faces turn by more than kSharpAngleDeg, boundary edges, and edges with other
// than two faces or two faces of the same direction; and their end vertices.
void ObstacleSet::Impl::buildSharpFeatures(const std::vector<int>& weld,
                                           const std::vector<int>& rep) {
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
  const double cos_limit = std::cos(kSharpAngleDeg * std::numbers::pi / 180.0);
  for (std::size_t s = 0; s < uses.size();) {
    std::size_t e = s;
    while (e < uses.size() && uses[e].key == uses[s].key) ++e;
    bool sharp = true;
    if (e - s == 2 && uses[s].forward != uses[s + 1].forward) {
      const Vec3& n0 = tris[uses[s].face].unit;
      const Vec3& n1 = tris[uses[s + 1].face].unit;
      // A degenerate face has no normal to compare; it does not make its edges features.
      sharp = n0.squaredNorm() > 0 && n1.squaredNorm() > 0 && n0.dot(n1) < cos_limit;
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
  weldVertices(impl_->mesh, weld, rep);
  return edgesPaired(impl_->mesh, weld);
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
  const int cell = m.cellOf(p, i, j, k);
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

  const int b = m.tri_start[cell], e = m.tri_start[cell + 1];
  int w = m.wind[cell];
  if (b != e) {
    const Vec3 r = m.refPoint(i, j, k);
    for (int s = b; s < e; ++s) w += crossing(m.tris[m.tri_items[s]], r, p);
  }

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
      const int t = m.tri_items[s];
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

  if (b != e || m.crease_start[cell] != m.crease_start[cell + 1])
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
  const Vec3 glo = m.lo, ghi = m.lo + Vec3(m.nx, m.ny, m.nz) * m.h;
  if ((slo.array() > ghi.array()).any() || (shi.array() < glo.array()).any()) return std::nullopt;
  std::array<int, 3> r0, r1;
  const std::array<int, 3> n = {m.nx, m.ny, m.nz};
  std::int64_t count = 1;
  for (int d = 0; d < 3; ++d) {
    r0[d] = std::clamp(static_cast<int>(std::floor((slo[d] - m.lo[d]) * m.inv_h)), 0, n[d] - 1);
    r1[d] = std::clamp(static_cast<int>(std::floor((shi[d] - m.lo[d]) * m.inv_h)), 0, n[d] - 1);
    count *= r1[d] - r0[d] + 1;
  }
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
          const int c = m.index(i, j, k);
          for (int s = m.tri_start[c]; s < m.tri_start[c + 1]; ++s) test(m.tri_items[s]);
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
