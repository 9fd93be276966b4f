#pragma once
// References for the ObstacleSet tests: meshes built here (so that the tests depend on nothing
// but ObstacleSet), brute-force winding numbers, closest points and segment crossings, and the
// exact distance out of a union of two boxes.

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/Error.h"
#include "geometry/ObstacleSet.h"

namespace softpath::geometry::obstacle_test {

using core::TriangleMesh;
using Vec3 = Eigen::Vector3d;

// ---- meshes ---------------------------------------------------------------------------------

inline TriangleMesh fromLists(const std::vector<Vec3>& verts,
                              const std::vector<std::array<int, 3>>& faces) {
  TriangleMesh m;
  m.V.resize(static_cast<int>(verts.size()), 3);
  m.F.resize(static_cast<int>(faces.size()), 3);
  for (int i = 0; i < static_cast<int>(verts.size()); ++i) m.V.row(i) = verts[i].transpose();
  for (int f = 0; f < static_cast<int>(faces.size()); ++f)
    m.F.row(f) << faces[f][0], faces[f][1], faces[f][2];
  return m;
}

inline Vec3 faceNormal(const TriangleMesh& m, int f) {
  const Vec3 a = m.vertex(m.F(f, 0)), b = m.vertex(m.F(f, 1)), c = m.vertex(m.F(f, 2));
  return (b - a).cross(c - a);
}

// 8 vertices, 12 triangles, each turned to face away from the centre.
inline TriangleMesh makeBox(const Vec3& lo, const Vec3& hi) {
  std::vector<Vec3> v;
  for (int i = 0; i < 8; ++i)
    v.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  const std::vector<std::array<int, 4>> quads = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                                 {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
  std::vector<std::array<int, 3>> f;
  const Vec3 centre = 0.5 * (lo + hi);
  for (const auto& q : quads) {
    for (const std::array<int, 3> t :
         {std::array<int, 3>{q[0], q[1], q[2]}, std::array<int, 3>{q[0], q[2], q[3]}}) {
      const Vec3 n = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]);
      const Vec3 g = (v[t[0]] + v[t[1]] + v[t[2]]) / 3 - centre;
      f.push_back(n.dot(g) > 0 ? t : std::array<int, 3>{t[0], t[2], t[1]});
    }
  }
  return fromLists(v, f);
}

inline TriangleMesh reversed(TriangleMesh m) {
  for (int f = 0; f < m.numFaces(); ++f) std::swap(m.F(f, 1), m.F(f, 2));
  return m;
}

// Icosahedron subdivided s times onto the sphere; faces turned outward.
inline TriangleMesh makeIcosphere(double radius, int subdivisions, const Vec3& centre) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (Vec3& p : v) p.normalize();
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]),
                c = midpoint(tri[2], tri[0]);
      next.push_back({tri[0], a, c});
      next.push_back({tri[1], b, a});
      next.push_back({tri[2], c, b});
      next.push_back({a, b, c});
    }
    f = next;
  }
  for (auto& tri : f) {
    const Vec3 n = (v[tri[1]] - v[tri[0]]).cross(v[tri[2]] - v[tri[0]]);
    if (n.dot(v[tri[0]] + v[tri[1]] + v[tri[2]]) < 0) std::swap(tri[1], tri[2]);
  }
  for (Vec3& p : v) p = centre + radius * p;
  return fromLists(v, f);
}

inline double signedVolume(const TriangleMesh& m) {
  double vol = 0;
  for (int f = 0; f < m.numFaces(); ++f)
    vol += m.vertex(m.F(f, 0)).dot(m.vertex(m.F(f, 1)).cross(m.vertex(m.F(f, 2)))) / 6;
  return vol;
}

// A cup as a lathe of the profile (r, z): floor, outer wall, top ring, rim lip, cavity wall,
// cavity floor; 12 * segments faces (504 for 42), like the paper's cup scene.
inline TriangleMesh makeCup(int segments) {
  const std::vector<std::pair<double, double>> profile = {
      {0, 0}, {1.45, 0}, {1.45, 2.6}, {0.9, 2.6}, {0.9, 2.45}, {1.3, 2.45}, {1.3, 0.15}, {0, 0.15}};
  std::vector<Vec3> v;
  std::vector<std::vector<int>> ring(profile.size());
  for (std::size_t i = 0; i < profile.size(); ++i) {
    const auto [r, z] = profile[i];
    const int count = r == 0 ? 1 : segments;
    for (int s = 0; s < count; ++s) {
      const double phi = 2 * std::numbers::pi * s / segments;
      ring[i].push_back(static_cast<int>(v.size()));
      v.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
    }
  }
  auto at = [&](std::size_t i, int s) { return ring[i][ring[i].size() == 1 ? 0 : s % segments]; };
  std::vector<std::array<int, 3>> f;
  for (std::size_t i = 0; i + 1 < profile.size(); ++i)
    for (int s = 0; s < segments; ++s) {
      const int a = at(i, s), b = at(i, s + 1), c = at(i + 1, s + 1), d = at(i + 1, s);
      if (a != b) f.push_back({a, b, c});
      if (c != d) f.push_back({a, c, d});
    }
  TriangleMesh m = fromLists(v, f);
  return signedVolume(m) < 0 ? reversed(m) : m;
}

// ---- brute-force references -----------------------------------------------------------------

// Generalized winding number: solid angles (Van Oosterom and Strackee) over 4 pi.
inline double gwn(const TriangleMesh& m, const Vec3& p) {
  double sum = 0;
  for (int f = 0; f < m.numFaces(); ++f) {
    const Vec3 x = m.vertex(m.F(f, 0)) - p, y = m.vertex(m.F(f, 1)) - p,
               z = m.vertex(m.F(f, 2)) - p;
    const double lx = x.norm(), ly = y.norm(), lz = z.norm();
    sum += 2 * std::atan2(x.dot(y.cross(z)),
                          lx * ly * lz + x.dot(y) * lz + y.dot(z) * lx + z.dot(x) * ly);
  }
  return sum / (4 * std::numbers::pi);
}

inline Vec3 closestOnSegmentRef(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = std::clamp(ab.dot(p - a) / ab.squaredNorm(), 0.0, 1.0);
  return a + t * ab;
}

// Closest point by projection onto the plane when it falls inside, else the nearest edge point
// (a formulation independent of the Voronoi-region code under test).
inline Vec3 closestOnTriangleRef(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a).normalized();
  const Vec3 q = p - n.dot(p - a) * n;
  const bool in = n.dot((b - a).cross(q - a)) >= 0 && n.dot((c - b).cross(q - b)) >= 0 &&
                  n.dot((a - c).cross(q - c)) >= 0;
  if (in) return q;
  Vec3 best = closestOnSegmentRef(p, a, b);
  for (const Vec3& x : {closestOnSegmentRef(p, b, c), closestOnSegmentRef(p, c, a)})
    if ((x - p).squaredNorm() < (best - p).squaredNorm()) best = x;
  return best;
}

struct Nearest {
  double distance;
  Vec3 point;
  int triangle;
};

inline Nearest nearestRef(const TriangleMesh& m, const Vec3& p) {
  Nearest best{std::numeric_limits<double>::infinity(), Vec3::Zero(), -1};
  for (int f = 0; f < m.numFaces(); ++f) {
    const Vec3 x =
        closestOnTriangleRef(p, m.vertex(m.F(f, 0)), m.vertex(m.F(f, 1)), m.vertex(m.F(f, 2)));
    const double d = (x - p).norm();
    if (d < best.distance) best = {d, x, f};
  }
  return best;
}

// Moller-Trumbore: parameter of the crossing of p -> q with the triangle, or -1.
inline double mollerTrumbore(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                             const Vec3& c) {
  const Vec3 d = q - p, e1 = b - a, e2 = c - a, h = d.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-300) return -1;
  const Vec3 s = p - a;
  const double u = s.dot(h) / det;
  if (u < 0 || u > 1) return -1;
  const Vec3 qv = s.cross(e1);
  const double v = d.dot(qv) / det;
  if (v < 0 || u + v > 1) return -1;
  const double t = e2.dot(qv) / det;
  return t >= 0 && t <= 1 ? t : -1;
}

inline bool inBox(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
}

// Exact distance from a point inside the union of two boxes to its boundary: the distance to
// the complement, which is the union over pairs of faces (i of A, j of B) of the intersection of
// the two outer half-spaces; each such wedge or slab has a closed-form distance.
inline double unionExitDistance(const Vec3& p, const Vec3& alo, const Vec3& ahi, const Vec3& blo,
                                const Vec3& bhi) {
  struct Half {
    int axis;
    bool upper;  // x[axis] >= bound when true, x[axis] <= bound otherwise
    double bound;
  };
  auto halves = [](const Vec3& lo, const Vec3& hi) {
    std::vector<Half> h;
    for (int a = 0; a < 3; ++a) {
      h.push_back({a, true, hi[a]});
      h.push_back({a, false, lo[a]});
    }
    return h;
  };
  auto violation = [&](const Half& h) {
    return std::max(0.0, h.upper ? h.bound - p[h.axis] : p[h.axis] - h.bound);
  };
  double best = std::numeric_limits<double>::infinity();
  for (const Half& u : halves(alo, ahi))
    for (const Half& w : halves(blo, bhi)) {
      double d;
      if (u.axis != w.axis) {
        d = std::hypot(violation(u), violation(w));
      } else if (u.upper == w.upper) {
        d = std::max(violation(u), violation(w));
      } else {
        const Half& up = u.upper ? u : w;
        const Half& down = u.upper ? w : u;
        if (up.bound >= down.bound) continue;  // empty (the open complements do not meet)
        d = std::max(violation(up), violation(down));
      }
      best = std::min(best, d);
    }
  return best;
}

inline ObstacleSet makeSet(const std::vector<TriangleMesh>& parts, double cell, double margin) {
  ObstacleSet set;
  for (const auto& p : parts) set.add(p);
  set.finalize(cell, margin);
  return set;
}

inline TriangleMesh mergedOf(const std::vector<TriangleMesh>& parts) {
  TriangleMesh m;
  m.V.resize(0, 3);
  m.F.resize(0, 3);
  for (const auto& p : parts) m.append(p);
  return m;
}

struct Scene {
  std::string name;
  std::vector<TriangleMesh> parts;
};

inline std::vector<Scene> windingScenes() {
  return {
      {"box", {makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1))}},
      {"icosphere", {makeIcosphere(1.0, 2, Vec3(0.1, -0.2, 0.3))}},
      {"overlapping_boxes",
       {makeBox(Vec3(0, 0, 0), Vec3(2, 1, 1)), makeBox(Vec3(0.6, 0.3, 0.2), Vec3(1.4, 1.7, 1.3))}},
      {"hollow_box",
       {makeBox(Vec3(-1, -1, -1), Vec3(1, 1, 1)),
        reversed(makeBox(Vec3(-0.6, -0.5, -0.4), Vec3(0.5, 0.6, 0.7)))}},
      {"cup", {makeCup(42)}},
  };
}

inline Vec3 randomIn(std::mt19937& gen, const Vec3& lo, const Vec3& hi) {
  std::uniform_real_distribution<double> u(0, 1);
  return lo + Vec3(u(gen), u(gen), u(gen)).cwiseProduct(hi - lo);
}

inline Vec3 randomUnit(std::mt19937& gen) {
  std::normal_distribution<double> n(0, 1);
  return Vec3(n(gen), n(gen), n(gen)).normalized();
}

}  // namespace softpath::geometry::obstacle_test
