#pragma once
// The independent frame check of contact, in both directions: one written frame of the robot
// (frames/*.obj, a closed surface) against scene.obj, with no code shared with the simulator.
// Per frame it finds
//  (a) robot nodes inside an obstacle (winding number of the scene at the node), and their depth;
//  (b) obstacle vertices inside the robot (winding number of the robot's surface at them), and
//      their depth to the robot's surface;
//  (c) edges crossing the other surface: robot edges crossing obstacle faces and obstacle edges
//      crossing robot faces. An edge is cut into chords by its crossings; a chord whose midpoint
//      is inside the other surface (winding number again, so a degenerate crossing cannot flip the
//      side) has that midpoint's distance to the surface as its depth. A robot edge cutting a
//      thin plate or a sharp obstacle edge cutting between two nodes shows up here although
//      every vertex is outside.
// Depths are exact distances to the nearest triangle; "over" counts what is deeper than the
// tolerance given.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <set>
#include <unordered_map>
#include <utility>
#include <vector>

#include "support/RunOutput.h"

namespace softpath::test_support {

using Point = std::array<double, 3>;

struct Box {
  Point lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  void add(const Point& p) {
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  }
  bool contains(const Point& p) const {
    for (int k = 0; k < 3; ++k)
      if (p[k] < lo[k] || p[k] > hi[k]) return false;
    return true;
  }
  bool overlaps(const Box& b) const {
    for (int k = 0; k < 3; ++k)
      if (b.hi[k] < lo[k] || b.lo[k] > hi[k]) return false;
    return true;
  }
  Box grown(double r) const {
    Box b = *this;
    for (int k = 0; k < 3; ++k) b.lo[k] -= r, b.hi[k] += r;
    return b;
  }
};

// Where segment p->q crosses triangle abc, as the parameter t in [0, 1] (Moller-Trumbore), or
// -1 when it does not. A segment in the triangle's plane does not cross it.
inline double segmentTriangleCrossing(const Point& p, const Point& q, const Point& a,
                                      const Point& b, const Point& c) {
  const Point d{q[0] - p[0], q[1] - p[1], q[2] - p[2]};
  const Point e1{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const Point h{d[1] * e2[2] - d[2] * e2[1], d[2] * e2[0] - d[0] * e2[2],
                d[0] * e2[1] - d[1] * e2[0]};
  const double det = e1[0] * h[0] + e1[1] * h[1] + e1[2] * h[2];
  const double scale = std::sqrt((e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]) *
                                 (e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2]) *
                                 (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
  if (std::abs(det) <= 1e-14 * scale) return -1;
  const double inv = 1 / det;
  const Point s{p[0] - a[0], p[1] - a[1], p[2] - a[2]};
  const double u = inv * (s[0] * h[0] + s[1] * h[1] + s[2] * h[2]);
  if (u < 0 || u > 1) return -1;
  const Point r{s[1] * e1[2] - s[2] * e1[1], s[2] * e1[0] - s[0] * e1[2],
                s[0] * e1[1] - s[1] * e1[0]};
  const double v = inv * (d[0] * r[0] + d[1] * r[1] + d[2] * r[2]);
  if (v < 0 || u + v > 1) return -1;
  const double t = inv * (e2[0] * r[0] + e2[1] * r[1] + e2[2] * r[2]);
  return (t >= 0 && t <= 1) ? t : -1;
}

// A closed mesh made ready for the questions above: its connected parts with their boxes (the
// winding number of a closed part is 0 outside its box) and a hash grid of its triangles.
class SurfaceIndex {
 public:
  SurfaceIndex(const Mesh& m, double cell) : m_(m), cell_(cell) {
    std::vector<int> root(m.v.size());
    for (std::size_t i = 0; i < root.size(); ++i) root[i] = static_cast<int>(i);
    auto find = [&](int i) {
      while (root[i] != i) i = root[i] = root[root[i]];
      return i;
    };
    for (const auto& t : m.f) root[find(t[1])] = find(t[0]), root[find(t[2])] = find(t[0]);
    std::unordered_map<int, int> part_of_root;
    for (std::size_t i = 0; i < m.f.size(); ++i) {
      const int r = find(m.f[i][0]);
      auto [it, fresh] = part_of_root.try_emplace(r, static_cast<int>(parts_.size()));
      if (fresh) parts_.emplace_back();
      Part& part = parts_[it->second];
      part.mesh.f.push_back(m.f[i]);
      for (int k = 0; k < 3; ++k) part.box.add(m.v[m.f[i][k]]);
      for (int k = 0; k < 3; ++k) box_.add(m.v[m.f[i][k]]);
      triangleBox(static_cast<int>(i), [&](std::int64_t key) { grid_[key].push_back(i); });
    }
    for (Part& p : parts_) p.mesh.v = m.v;
  }

  const Box& box() const { return box_; }

  double winding(const Point& p) const {
    double w = 0;
    for (const Part& part : parts_)
      if (part.box.contains(p)) w += test_support::winding(part.mesh, p);
    return w;
  }
  bool inside(const Point& p) const { return winding(p) >= 0.5; }
  double distance(const Point& p) const { return distanceToMesh(m_, p); }

  // Crossing parameters of segment p->q with the surface, sorted.
  std::vector<double> crossings(const Point& p, const Point& q) const {
    Box b;
    b.add(p), b.add(q);
    std::set<std::size_t> candidates;
    forCells(b, [&](std::int64_t key) {
      const auto it = grid_.find(key);
      if (it != grid_.end()) candidates.insert(it->second.begin(), it->second.end());
    });
    std::vector<double> ts;
    for (std::size_t i : candidates) {
      const auto& t = m_.f[i];
      const double s = segmentTriangleCrossing(p, q, m_.v[t[0]], m_.v[t[1]], m_.v[t[2]]);
      if (s >= 0) ts.push_back(s);
    }
    std::sort(ts.begin(), ts.end());
    return ts;
  }

 private:
  struct Part {
    Mesh mesh;
    Box box;
  };
  std::int64_t cellOf(double x) const { return static_cast<std::int64_t>(std::floor(x / cell_)); }
  static std::int64_t key(std::int64_t i, std::int64_t j, std::int64_t k) {
    return ((i & 0x1FFFFF) << 42) | ((j & 0x1FFFFF) << 21) | (k & 0x1FFFFF);
  }
  template <class F>
  void forCells(const Box& b, F&& f) const {
    for (std::int64_t i = cellOf(b.lo[0]); i <= cellOf(b.hi[0]); ++i)
      for (std::int64_t j = cellOf(b.lo[1]); j <= cellOf(b.hi[1]); ++j)
        for (std::int64_t k = cellOf(b.lo[2]); k <= cellOf(b.hi[2]); ++k) f(key(i, j, k));
  }
  template <class F>
  void triangleBox(int i, F&& f) const {
    Box b;
    for (int k = 0; k < 3; ++k) b.add(m_.v[m_.f[i][k]]);
    forCells(b, f);
  }

  const Mesh& m_;
  double cell_;
  std::vector<Part> parts_;
  Box box_;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> grid_;
};

struct FrameContacts {
  double node_depth = 0;             // deepest robot node inside an obstacle
  double obstacle_vertex_depth = 0;  // deepest obstacle vertex inside the robot
  double robot_edge_depth = 0;       // deepest chord of a robot edge inside an obstacle
  double obstacle_edge_depth = 0;    // deepest chord of an obstacle edge inside the robot
  int nodes_over = 0, obstacle_vertices_over = 0, robot_edges_over = 0, obstacle_edges_over = 0;

  void merge(const FrameContacts& o) {
    node_depth = std::max(node_depth, o.node_depth);
    obstacle_vertex_depth = std::max(obstacle_vertex_depth, o.obstacle_vertex_depth);
    robot_edge_depth = std::max(robot_edge_depth, o.robot_edge_depth);
    obstacle_edge_depth = std::max(obstacle_edge_depth, o.obstacle_edge_depth);
    nodes_over += o.nodes_over, obstacle_vertices_over += o.obstacle_vertices_over;
    robot_edges_over += o.robot_edges_over, obstacle_edges_over += o.obstacle_edges_over;
  }
};

inline std::vector<std::pair<int, int>> uniqueEdges(const Mesh& m) {
  std::set<std::pair<int, int>> edges;
  for (const auto& t : m.f)
    for (int k = 0; k < 3; ++k) edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
  return {edges.begin(), edges.end()};
}

inline double meanEdgeLength(const Mesh& m, const std::vector<std::pair<int, int>>& edges) {
  double total = 0;
  for (auto [a, b] : edges) {
    const Point& p = m.v[a];
    const Point& q = m.v[b];
    total +=
        std::sqrt(std::pow(p[0] - q[0], 2) + std::pow(p[1] - q[1], 2) + std::pow(p[2] - q[2], 2));
  }
  return edges.empty() ? 1.0 : total / static_cast<double>(edges.size());
}

// The deepest chord of segment p->q inside `surface` (0 if none).
inline double deepestChord(const SurfaceIndex& surface, const Point& p, const Point& q) {
  std::vector<double> ts = surface.crossings(p, q);
  if (ts.empty()) return 0;
  ts.insert(ts.begin(), 0.0);
  ts.push_back(1.0);
  double deepest = 0;
  for (std::size_t i = 0; i + 1 < ts.size(); ++i) {
    if (ts[i + 1] - ts[i] <= 1e-12) continue;
    const double s = 0.5 * (ts[i] + ts[i + 1]);
    const Point mid{p[0] + s * (q[0] - p[0]), p[1] + s * (q[1] - p[1]), p[2] + s * (q[2] - p[2])};
    if (surface.inside(mid)) deepest = std::max(deepest, surface.distance(mid));
  }
  return deepest;
}

// The scene's part of the check that does not change between frames.
class SceneIndex {
 public:
  SceneIndex(const Mesh& scene, double cell)
      : scene_(scene), index_(scene_, cell), edges_(uniqueEdges(scene_)) {}
  const Mesh& mesh() const { return scene_; }
  const SurfaceIndex& index() const { return index_; }
  const std::vector<std::pair<int, int>>& edges() const { return edges_; }

 private:
  Mesh scene_;
  SurfaceIndex index_;
  std::vector<std::pair<int, int>> edges_;
};

inline FrameContacts checkFrame(const SceneIndex& scene, const Mesh& robot, double tolerance) {
  FrameContacts c;
  const std::vector<std::pair<int, int>> robot_edges = uniqueEdges(robot);
  const SurfaceIndex skin(robot, meanEdgeLength(robot, robot_edges));
  auto note = [tolerance](double d, double& deepest, int& over) {
    deepest = std::max(deepest, d);
    over += d > tolerance;
  };
  for (const Point& x : robot.v) {
    const double d = scene.index().inside(x) ? scene.index().distance(x) : 0.0;
    note(d, c.node_depth, c.nodes_over);
  }
  for (auto [a, b] : robot_edges)
    note(deepestChord(scene.index(), robot.v[a], robot.v[b]), c.robot_edge_depth,
         c.robot_edges_over);
  const Box near = skin.box();
  const Mesh& s = scene.mesh();
  for (const Point& x : s.v)
    if (near.contains(x)) {
      const double d = skin.inside(x) ? skin.distance(x) : 0.0;
      note(d, c.obstacle_vertex_depth, c.obstacle_vertices_over);
    }
  for (auto [a, b] : scene.edges()) {
    Box e;
    e.add(s.v[a]), e.add(s.v[b]);
    if (!e.overlaps(near)) continue;
    note(deepestChord(skin, s.v[a], s.v[b]), c.obstacle_edge_depth, c.obstacle_edges_over);
  }
  return c;
}

}  // namespace softpath::test_support
