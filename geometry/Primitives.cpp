#include "geometry/Primitives.h"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/Error.h"

namespace softpath::geometry {
namespace {

using core::InputError;
using core::TriangleMesh;

// Builds the Eigen matrices once at the end: primitives grow vertex by vertex, and resizing
// Eigen row-major matrices row by row would be quadratic.
struct MeshBuilder {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;

  int add(const Eigen::Vector3d& p) {
    vertices.push_back(p);
    return static_cast<int>(vertices.size()) - 1;
  }
  void tri(int a, int b, int c) { faces.push_back({a, b, c}); }

  TriangleMesh finish() const {
    TriangleMesh m;
    m.V.resize(static_cast<Eigen::Index>(vertices.size()), 3);
    m.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
    for (std::size_t i = 0; i < vertices.size(); ++i)
      m.V.row(static_cast<Eigen::Index>(i)) = vertices[i].transpose();
    for (std::size_t i = 0; i < faces.size(); ++i)
      for (int k = 0; k < 3; ++k) m.F(static_cast<Eigen::Index>(i), k) = faces[i][k];
    return m;
  }
};

std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

void requirePositive(const char* what, const char* name, double v) {
  if (!(std::isfinite(v) && v > 0.0))
    throw InputError(std::string(what) + ": " + name + " must be a positive finite number, got " +
                     num(v));
}

// Face counts are stored in int; refuse sizes that would overflow rather than wrap silently.
void requireFaceBudget(const char* what, std::int64_t faces) {
  constexpr std::int64_t kMaxFaces = 50'000'000;
  if (faces > kMaxFaces)
    throw InputError(std::string(what) + ": resolution too high (" + std::to_string(faces) +
                     " faces, limit " + std::to_string(kMaxFaces) + ")");
}

// Orthonormal u, v with u x v = axis, so that increasing angle runs counter-clockwise seen from
// the tip of `axis` (the orientation argument for the cylinder faces relies on it).
void basisAround(const Eigen::Vector3d& axis, Eigen::Vector3d& u, Eigen::Vector3d& v) {
  const Eigen::Vector3d helper =
      std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  u = axis.cross(helper).normalized();
  v = axis.cross(u);
}

}  // namespace

TriangleMesh icosphere(double radius, int subdivisions, const Eigen::Vector3d& center) {
  requirePositive("icosphere", "radius", radius);
  if (subdivisions < 0 || subdivisions > 7)
    throw InputError("icosphere: subdivisions must be in 0..7, got " +
                     std::to_string(subdivisions));
  if (!finite(center)) throw InputError("icosphere: center must be finite");

  // Unit icosahedron: vertices are the cyclic permutations of (0, +-1, +-phi).
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> P = {{-1, phi, 0}, {1, phi, 0}, {-1, -phi, 0}, {1, -phi, 0},
                                    {0, -1, phi}, {0, 1, phi}, {0, -1, -phi}, {0, 1, -phi},
                                    {phi, 0, -1}, {phi, 0, 1}, {-phi, 0, -1}, {-phi, 0, 1}};
  for (auto& p : P) p.normalize();
  // Counter-clockwise seen from outside.
  std::vector<std::array<int, 3>> F = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};

  // Each subdivision splits a triangle in four through its edge midpoints; the midpoint cache
  // keyed by the undirected edge keeps vertices shared (10 * 4^s + 2 of them).
  for (int s = 0; s < subdivisions; ++s) {
    std::unordered_map<std::uint64_t, int> midpoint;
    midpoint.reserve(F.size() * 3 / 2);
    auto mid = [&](int a, int b) {
      const auto lo = static_cast<std::uint64_t>(std::min(a, b));
      const auto hi = static_cast<std::uint64_t>(std::max(a, b));
      const std::uint64_t key = (lo << 32) | hi;
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      P.push_back((P[a] + P[b]).normalized());
      const int id = static_cast<int>(P.size()) - 1;
      midpoint.emplace(key, id);
      return id;
    };
    std::vector<std::array<int, 3>> next;
    next.reserve(F.size() * 4);
    for (const auto& f : F) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    F.swap(next);
  }

  MeshBuilder b;
  b.vertices.reserve(P.size());
  for (const auto& p : P) b.add(center + radius * p);
  b.faces = std::move(F);
  return b.finish();
}

TriangleMesh cylinder(double radius, double length, int segments, int rings,
                      const Eigen::Vector3d& axis, bool round_ends) {
  requirePositive("cylinder", "radius", radius);
  requirePositive("cylinder", "length", length);
  if (segments < 3)
    throw InputError("cylinder: segments must be >= 3, got " + std::to_string(segments));
  if (rings < 2) throw InputError("cylinder: rings must be >= 2, got " + std::to_string(rings));
  const double axisNorm = axis.norm();
  if (!finite(axis) || !(axisNorm > 0.0))
    throw InputError("cylinder: axis must be a finite non-zero vector");
  requireFaceBudget("cylinder", 2 * static_cast<std::int64_t>(segments) * rings);
  if (round_ends && length < 2.0 * radius)
    throw InputError("cylinder: with round_ends the length (" + num(length) +
                     ") must be at least twice the radius (" + num(radius) + ")");

  const Eigen::Vector3d a = axis / axisNorm;
  Eigen::Vector3d u, v;
  basisAround(a, u, v);

  MeshBuilder b;
  b.vertices.reserve(static_cast<std::size_t>(segments) * rings + 2);
  // Ring k, segment j has index k * segments + j.
  // Ring k sits at axial position t with radius r: evenly spaced along the side for flat ends;
  // for round ends evenly spaced in arc length along the capsule's profile, poles excluded.
  const double straight = length - 2.0 * radius, quarter = 0.5 * std::numbers::pi * radius;
  auto ring = [&](int k, double& t, double& r) {
    if (!round_ends) {
      t = -0.5 * length + length * static_cast<double>(k) / (rings - 1);
      r = radius;
      return;
    }
    const double s =
        (2.0 * quarter + straight) * (k + 1) / (rings + 1);  // arc length from the bottom pole
    if (s < quarter) {
      const double phi = s / radius;
      t = -0.5 * straight - radius * std::cos(phi), r = radius * std::sin(phi);
    } else if (s <= quarter + straight) {
      t = -0.5 * straight + (s - quarter), r = radius;
    } else {
      const double phi = (s - quarter - straight) / radius;
      t = 0.5 * straight + radius * std::sin(phi), r = radius * std::cos(phi);
    }
  };
  for (int k = 0; k < rings; ++k) {
    double t, r;
    ring(k, t, r);
    for (int j = 0; j < segments; ++j) {
      const double th = 2.0 * std::numbers::pi * j / segments;
      b.add(t * a + r * (std::cos(th) * u + std::sin(th) * v));
    }
  }
  const int bottom = b.add(-0.5 * length * a);
  const int top = b.add(0.5 * length * a);
  auto id = [segments](int k, int j) { return k * segments + (j % segments); };

  // Side quads: (tangent x axis) points outward because u x v = a.
  for (int k = 0; k + 1 < rings; ++k) {
    for (int j = 0; j < segments; ++j) {
      b.tri(id(k, j), id(k, j + 1), id(k + 1, j + 1));
      b.tri(id(k, j), id(k + 1, j + 1), id(k + 1, j));
    }
  }
  for (int j = 0; j < segments; ++j) {
    b.tri(top, id(rings - 1, j), id(rings - 1, j + 1));  // normal +a
    b.tri(bottom, id(0, j + 1), id(0, j));               // normal -a
  }
  return b.finish();
}

TriangleMesh box(const Eigen::Vector3d& min, const Eigen::Vector3d& max) {
  if (!finite(min) || !finite(max)) throw InputError("box: min and max must be finite");
  if (!(min.array() < max.array()).all())
    throw InputError("box: min must be strictly below max in x, y and z (min = [" + num(min.x()) +
                     ", " + num(min.y()) + ", " + num(min.z()) + "], max = [" + num(max.x()) +
                     ", " + num(max.y()) + ", " + num(max.z()) + "])");
  MeshBuilder b;
  // Vertex i has x from bit 0, y from bit 1, z from bit 2 (0 = min, 1 = max).
  for (int i = 0; i < 8; ++i)
    b.add({(i & 1) ? max.x() : min.x(), (i & 2) ? max.y() : min.y(), (i & 4) ? max.z() : min.z()});
  // Two triangles per side, counter-clockwise seen from outside.
  const int quads[6][4] = {
      {0, 2, 3, 1},  // z = min, normal -z
      {4, 5, 7, 6},  // z = max, normal +z
      {0, 1, 5, 4},  // y = min, normal -y
      {2, 6, 7, 3},  // y = max, normal +y
      {0, 4, 6, 2},  // x = min, normal -x
      {1, 3, 7, 5},  // x = max, normal +x
  };
  for (const auto& q : quads) {
    b.tri(q[0], q[1], q[2]);
    b.tri(q[0], q[2], q[3]);
  }
  return b.finish();
}

TriangleMesh cup(const core::CupObstacleConfig& c) {
  const double R = c.outer_radius, rr = c.rim_radius, rc = c.cavity_radius, H = c.height,
               w = c.wall;
  if (!finite(c.base_center)) throw InputError("cup: base_center must be finite");
  requirePositive("cup", "outer_radius", R);
  requirePositive("cup", "rim_radius", rr);
  requirePositive("cup", "cavity_radius", rc);
  requirePositive("cup", "height", H);
  requirePositive("cup", "wall", w);
  if (c.segments < 3)
    throw InputError("cup: segments must be >= 3, got " + std::to_string(c.segments));
  requireFaceBudget("cup", 12 * static_cast<std::int64_t>(c.segments));
  // The rim must overhang the cavity (that is what makes it a cup rather than a tube) and the
  // cavity must leave a side wall.
  if (!(rr < rc))
    throw InputError("cup: rim_radius (" + num(rr) + ") must be smaller than cavity_radius (" +
                     num(rc) + ")");
  if (!(rc < R))
    throw InputError("cup: cavity_radius (" + num(rc) + ") must be smaller than outer_radius (" +
                     num(R) + ")");
  // Floor (wall) + taper and lip (7/3 wall) must fit below the top with a cavity wall left over.
  if (!(H > 4.0 * w))
    throw InputError("cup: height (" + num(H) + ") must exceed 4 * wall (" + num(4.0 * w) + ")");

  // Profile in (r, z), counter-clockwise (solid on the left); the first and last points lie on
  // the axis, so the edges touching them become triangle fans and the axis edge vanishes.
  const std::array<Eigen::Vector2d, 8> profile = {{
      {0.0, 0.0},
      {R, 0.0},
      {R, H},
      {rr, H},
      {rr, H - w * 4.0 / 3.0},
      {rc, H - w * 7.0 / 3.0},
      {rc, w},
      {0.0, w},
  }};
  const int n = c.segments;

  MeshBuilder b;
  b.vertices.reserve(6 * static_cast<std::size_t>(n) + 2);
  const int bottom = b.add(c.base_center + Eigen::Vector3d(0, 0, profile[0].y()));
  // Profile points 1..6 are rings; ring i (1-based) segment j has index 1 + (i - 1) * n + j.
  for (int i = 1; i <= 6; ++i) {
    for (int j = 0; j < n; ++j) {
      const double th = 2.0 * std::numbers::pi * j / n;
      b.add(c.base_center + Eigen::Vector3d(profile[i].x() * std::cos(th),
                                            profile[i].x() * std::sin(th), profile[i].y()));
    }
  }
  const int floorTop = b.add(c.base_center + Eigen::Vector3d(0, 0, profile[7].y()));
  auto id = [n](int ring, int j) { return 1 + (ring - 1) * n + (j % n); };

  // For a profile edge a -> b with angle increasing counter-clockwise about +z, the quad
  // (a_j, a_j+1, b_j+1, b_j) has normal (tangent x profile direction), which is the outward side
  // of a counter-clockwise profile.
  for (int j = 0; j < n; ++j) b.tri(bottom, id(1, j + 1), id(1, j));  // floor underside, -z
  for (int i = 1; i < 6; ++i) {
    for (int j = 0; j < n; ++j) {
      b.tri(id(i, j), id(i, j + 1), id(i + 1, j + 1));
      b.tri(id(i, j), id(i + 1, j + 1), id(i + 1, j));
    }
  }
  for (int j = 0; j < n; ++j) b.tri(id(6, j), id(6, j + 1), floorTop);  // cavity floor, +z
  return b.finish();
}

}  // namespace softpath::geometry
