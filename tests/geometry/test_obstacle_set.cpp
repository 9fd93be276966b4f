// ObstacleSet against brute force: winding numbers against the generalized winding number (sum of
// solid angles), proximity against exhaustive closest points (and the exact distance to a union
// of two boxes), first entry and segment tests against per-triangle Moller-Trumbore, sharp
// features of a box, the empty set. The meshes are built here so that the test depends on
// nothing but ObstacleSet.
#include <gtest/gtest.h>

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

namespace softpath::geometry {
namespace {

using core::TriangleMesh;
using Vec3 = Eigen::Vector3d;

// ---- meshes ---------------------------------------------------------------------------------

TriangleMesh fromLists(const std::vector<Vec3>& verts,
                       const std::vector<std::array<int, 3>>& faces) {
  TriangleMesh m;
  m.V.resize(static_cast<int>(verts.size()), 3);
  m.F.resize(static_cast<int>(faces.size()), 3);
  for (int i = 0; i < static_cast<int>(verts.size()); ++i) m.V.row(i) = verts[i].transpose();
  for (int f = 0; f < static_cast<int>(faces.size()); ++f)
    m.F.row(f) << faces[f][0], faces[f][1], faces[f][2];
  return m;
}

Vec3 faceNormal(const TriangleMesh& m, int f) {
  const Vec3 a = m.vertex(m.F(f, 0)), b = m.vertex(m.F(f, 1)), c = m.vertex(m.F(f, 2));
  return (b - a).cross(c - a);
}

// 8 vertices, 12 triangles, each turned to face away from the centre.
TriangleMesh makeBox(const Vec3& lo, const Vec3& hi) {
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

TriangleMesh reversed(TriangleMesh m) {
  for (int f = 0; f < m.numFaces(); ++f) std::swap(m.F(f, 1), m.F(f, 2));
  return m;
}

// Icosahedron subdivided s times onto the sphere; faces turned outward.
TriangleMesh makeIcosphere(double radius, int subdivisions, const Vec3& centre) {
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

double signedVolume(const TriangleMesh& m) {
  double vol = 0;
  for (int f = 0; f < m.numFaces(); ++f)
    vol += m.vertex(m.F(f, 0)).dot(m.vertex(m.F(f, 1)).cross(m.vertex(m.F(f, 2)))) / 6;
  return vol;
}

// A cup as a lathe of the profile (r, z): floor, outer wall, top ring, rim lip, cavity wall,
// cavity floor; 12 * segments faces (504 for 42), like the paper's cup scene.
TriangleMesh makeCup(int segments) {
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
double gwn(const TriangleMesh& m, const Vec3& p) {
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

Vec3 closestOnSegmentRef(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = std::clamp(ab.dot(p - a) / ab.squaredNorm(), 0.0, 1.0);
  return a + t * ab;
}

// Closest point by projection onto the plane when it falls inside, else the nearest edge point
// (a formulation independent of the Voronoi-region code under test).
Vec3 closestOnTriangleRef(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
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

Nearest nearestRef(const TriangleMesh& m, const Vec3& p) {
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
double mollerTrumbore(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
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

bool inBox(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
}

// Exact distance from a point inside the union of two boxes to its boundary: the distance to
// the complement, which is the union over pairs of faces (i of A, j of B) of the intersection of
// the two outer half-spaces; each such wedge or slab has a closed-form distance.
double unionExitDistance(const Vec3& p, const Vec3& alo, const Vec3& ahi, const Vec3& blo,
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

ObstacleSet makeSet(const std::vector<TriangleMesh>& parts, double cell, double margin) {
  ObstacleSet set;
  for (const auto& p : parts) set.add(p);
  set.finalize(cell, margin);
  return set;
}

TriangleMesh mergedOf(const std::vector<TriangleMesh>& parts) {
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

std::vector<Scene> windingScenes() {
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

Vec3 randomIn(std::mt19937& gen, const Vec3& lo, const Vec3& hi) {
  std::uniform_real_distribution<double> u(0, 1);
  return lo + Vec3(u(gen), u(gen), u(gen)).cwiseProduct(hi - lo);
}

Vec3 randomUnit(std::mt19937& gen) {
  std::normal_distribution<double> n(0, 1);
  return Vec3(n(gen), n(gen), n(gen)).normalized();
}

// ---- tests ----------------------------------------------------------------------------------

TEST(ObstacleSet, MeshHelpersAreClosedAndOutward) {
  for (const Scene& s : windingScenes())
    for (const auto& part : s.parts) EXPECT_NE(signedVolume(part), 0.0) << s.name;
  EXPECT_NEAR(signedVolume(makeBox(Vec3(0, 0, 0), Vec3(1, 2, 3))), 6.0, 1e-12);
  EXPECT_GT(signedVolume(makeIcosphere(1, 2, Vec3::Zero())), 4.0);
  EXPECT_GT(signedVolume(makeCup(42)), 0.0);
  EXPECT_EQ(makeCup(42).numFaces(), 504);
}

TEST(ObstacleSet, WindingNumberMatchesSolidAngles) {
  std::mt19937 gen(20240611);
  for (const Scene& s : windingScenes()) {
    const TriangleMesh all = mergedOf(s.parts);
    for (const auto& [cell, margin] :
         {std::pair{0.23, 0.1}, std::pair{0.61, 0.3}, std::pair{0.071, 0.0}}) {
      const ObstacleSet set = makeSet(s.parts, cell, margin);
      ASSERT_TRUE(set.closed()) << s.name;
      const Vec3 lo = all.boundsMin().array() - 0.5, hi = all.boundsMax().array() + 0.5;
      int tested = 0, inside = 0, twice = 0, mismatches = 0;
      for (int n = 0; n < 2000; ++n) {
        const Vec3 p = randomIn(gen, lo, hi);
        if (nearestRef(all, p).distance < 1e-6) continue;  // on the surface: either side is right
        const double g = gwn(all, p);
        const int expected = static_cast<int>(std::lround(g));
        ASSERT_NEAR(g, expected, 1e-6) << s.name;
        const int w = set.windingNumber(p);
        if (w != expected) ++mismatches;
        EXPECT_EQ(set.isInside(p), expected >= 1);
        ++tested;
        inside += expected >= 1;
        twice += expected == 2;
      }
      EXPECT_EQ(mismatches, 0) << s.name << " cell " << cell;
      EXPECT_GT(tested, 1900) << s.name;
      EXPECT_GT(inside, 100) << s.name;
      if (s.name == "overlapping_boxes") {
        EXPECT_GT(twice, 10);
      }
    }
  }
}

// Rotated, overlapping parts on grids of random cell size: no alignment with the grid axes.
TEST(ObstacleSet, WindingNumberOnRandomScenes) {
  std::mt19937 gen(1234);
  std::uniform_real_distribution<double> u(0, 1);
  for (int scene = 0; scene < 12; ++scene) {
    std::vector<TriangleMesh> parts;
    for (int k = 0; k < 3; ++k) {
      TriangleMesh part = k == 1 ? makeIcosphere(0.5 + 0.5 * u(gen), 1, Vec3::Zero())
                                 : makeBox(Vec3(-0.6, -0.4, -0.3), Vec3(0.6, 0.4, 0.3 + u(gen)));
      const Eigen::Matrix3d R = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
      part.transform(1.0, R, 0.6 * Vec3(u(gen), u(gen), u(gen)));
      parts.push_back(part);
    }
    const TriangleMesh all = mergedOf(parts);
    const double cell = 0.05 + 0.6 * u(gen), margin = 0.3 * u(gen);
    const ObstacleSet set = makeSet(parts, cell, margin);
    const Vec3 lo = all.boundsMin().array() - 0.3, hi = all.boundsMax().array() + 0.3;
    int mismatches = 0, inside = 0;
    for (int n = 0; n < 400; ++n) {
      const Vec3 p = randomIn(gen, lo, hi);
      if (nearestRef(all, p).distance < 1e-6) continue;
      const int expected = static_cast<int>(std::lround(gwn(all, p)));
      mismatches += set.windingNumber(p) != expected;
      inside += expected >= 1;
    }
    EXPECT_EQ(mismatches, 0) << "scene " << scene << " cell " << cell;
    EXPECT_GT(inside, 20);
  }
}

TEST(ObstacleSet, WindingNumberKnownValues) {
  const ObstacleSet two = makeSet(windingScenes()[2].parts, 0.2, 0.1);
  EXPECT_EQ(two.windingNumber(Vec3(1.0, 0.6, 0.6)), 2);  // in both boxes
  EXPECT_EQ(two.windingNumber(Vec3(0.3, 0.5, 0.5)), 1);
  EXPECT_EQ(two.windingNumber(Vec3(1.0, 1.5, 1.0)), 1);
  EXPECT_EQ(two.windingNumber(Vec3(0.3, 1.5, 0.5)), 0);
  EXPECT_EQ(two.windingNumber(Vec3(50, 0, 0)), 0);  // outside the grid
  const ObstacleSet hollow = makeSet(windingScenes()[3].parts, 0.2, 0.1);
  EXPECT_EQ(hollow.windingNumber(Vec3(0, 0, 0)), 0);  // in the cavity
  EXPECT_FALSE(hollow.isInside(Vec3(0, 0, 0)));
  EXPECT_EQ(hollow.windingNumber(Vec3(0.8, 0, 0)), 1);  // in the shell
  EXPECT_TRUE(hollow.isInside(Vec3(0.8, 0.8, 0.8)));
}

TEST(ObstacleSet, ClosednessAndOpenSets) {
  // A box as an unshared soup (every face with its own vertices) is closed after welding.
  const TriangleMesh box = makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1));
  TriangleMesh soup;
  soup.V.resize(3 * box.numFaces(), 3);
  soup.F.resize(box.numFaces(), 3);
  for (int f = 0; f < box.numFaces(); ++f)
    for (int k = 0; k < 3; ++k) {
      soup.V.row(3 * f + k) = box.V.row(box.F(f, k));
      soup.F(f, k) = 3 * f + k;
    }
  const ObstacleSet soup_set = makeSet({soup}, 0.3, 0.1);
  EXPECT_TRUE(soup_set.closed());
  EXPECT_TRUE(soup_set.isInside(Vec3(0.5, 0.5, 0.5)));
  EXPECT_FALSE(soup_set.isInside(Vec3(1.5, 0.5, 0.5)));

  // One face missing: open, nothing is inside, distances still work.
  TriangleMesh open = box;
  open.F.conservativeResize(11, 3);
  const ObstacleSet open_set = makeSet({open}, 0.3, 0.2);
  EXPECT_FALSE(open_set.closed());
  EXPECT_FALSE(open_set.isInside(Vec3(0.5, 0.5, 0.5)));
  const auto prox = open_set.proximity(Vec3(0.5, 0.5, 0.95), 0.2);
  ASSERT_TRUE(prox.has_value());
  EXPECT_FALSE(prox->inside);
  EXPECT_NEAR(prox->distance, 0.05, 1e-12);
  EXPECT_GT(open_set.clearance(Vec3(0.5, 0.5, 0.5)), 0.49);

  // An inverted face breaks the pairing too.
  TriangleMesh flipped = box;
  std::swap(flipped.F(0, 1), flipped.F(0, 2));
  EXPECT_FALSE(makeSet({flipped}, 0.3, 0.1).closed());
  EXPECT_TRUE(makeSet(windingScenes()[2].parts, 0.3, 0.1).closed());
}

// Checks one proximity answer against the brute-force nearest point and winding number.
void checkProximity(const ObstacleSet& set, const TriangleMesh& all, const Vec3& p,
                    double max_distance, int& inside_count, int& near_count, int& far_count) {
  const Nearest ref = nearestRef(all, p);
  if (ref.distance < 1e-7) return;
  const int w = static_cast<int>(std::lround(gwn(all, p)));
  const auto r = set.proximity(p, max_distance);
  if (w >= 1) {
    ++inside_count;
    ASSERT_TRUE(r.has_value()) << p.transpose();
    EXPECT_TRUE(r->inside);
    EXPECT_NEAR(r->distance, ref.distance, 1e-12 * std::max(1.0, ref.distance)) << p.transpose();
    EXPECT_NEAR((r->point - p).norm(), r->distance, 1e-12);
    EXPECT_NEAR(r->normal.norm(), 1.0, 1e-12);
    EXPECT_LT(nearestRef(all, r->point).distance, 1e-12);
    EXPECT_NEAR(gwn(all, r->point + 1e-6 * r->normal), 0.0, 1e-6) << p.transpose();
    EXPECT_GE(r->triangle, 0);
    return;
  }
  if (ref.distance < max_distance * (1 - 1e-9)) {
    ++near_count;
    ASSERT_TRUE(r.has_value()) << p.transpose();
    EXPECT_FALSE(r->inside);
    EXPECT_NEAR(r->distance, ref.distance, 1e-12 * std::max(1.0, ref.distance));
    EXPECT_NEAR((r->point - ref.point).norm(), 0.0, 1e-9);
    EXPECT_NEAR(r->normal.norm(), 1.0, 1e-12);
    EXPECT_NEAR(r->normal.dot(p - r->point), r->distance, 1e-12);
    EXPECT_LT(nearestRef(all, r->point).distance, 1e-12);
  } else if (ref.distance > max_distance * (1 + 1e-9)) {
    ++far_count;
    EXPECT_FALSE(r.has_value()) << p.transpose();
  }
}

TEST(ObstacleSet, ProximityMatchesBruteForce) {
  std::mt19937 gen(777);
  const std::vector<Scene> scenes = {windingScenes()[0], windingScenes()[1], windingScenes()[3],
                                     windingScenes()[4]};
  for (const Scene& s : scenes) {
    const TriangleMesh all = mergedOf(s.parts);
    for (const auto& [cell, margin] : {std::pair{0.25, 0.25}, std::pair{0.4, 0.15}}) {
      const ObstacleSet set = makeSet(s.parts, cell, margin);
      const Vec3 lo = all.boundsMin().array() - 0.6, hi = all.boundsMax().array() + 0.6;
      int inside = 0, near = 0, far = 0;
      for (int n = 0; n < 1500; ++n)
        checkProximity(set, all, randomIn(gen, lo, hi), margin, inside, near, far);
      // Points close to the surface, where the cell lists matter most.
      for (int n = 0; n < 1500; ++n) {
        const int f = std::uniform_int_distribution<int>(0, all.numFaces() - 1)(gen);
        const Vec3 c =
            (all.vertex(all.F(f, 0)) + all.vertex(all.F(f, 1)) + all.vertex(all.F(f, 2))) / 3;
        const double off = std::uniform_real_distribution<double>(-1.2, 1.2)(gen) * margin;
        checkProximity(set, all, c + off * randomUnit(gen), margin, inside, near, far);
      }
      // A smaller max_distance than the margin, and a larger one (served by the tree).
      for (int n = 0; n < 300; ++n) {
        checkProximity(set, all, randomIn(gen, lo, hi), 0.5 * margin, inside, near, far);
        checkProximity(set, all, randomIn(gen, lo, hi), 3.0 * margin, inside, near, far);
      }
      EXPECT_GT(inside, 200) << s.name;
      EXPECT_GT(near, 200) << s.name;
      EXPECT_GT(far, 200) << s.name;
    }
  }
}

// Inside a union of two boxes the answer must be the nearest point of the union's boundary
// (not a face buried in the other box), and a step along the normal must leave both boxes.
TEST(ObstacleSet, ProximityExitsUnionOfBoxes) {
  struct Pair {
    Vec3 alo, ahi, blo, bhi;
  };
  const std::vector<Pair> pairs = {
      {Vec3(0, 0, 0), Vec3(2, 1, 1), Vec3(0.6, 0.3, 0.2), Vec3(1.4, 1.7, 1.3)},  // crossing
      {Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(1, 0, 0), Vec3(2, 1, 1)},              // sharing a face
      {Vec3(0, 0, 0), Vec3(2, 2, 1), Vec3(0.5, 0.5, 1), Vec3(1.5, 1.5, 2)},      // stacked
      {Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(0.25, 0.25, 0.25), Vec3(0.75, 0.75, 1.5)},  // poking out
      {Vec3(0, 0, 0), Vec3(2, 1, 1), Vec3(1, 0.2, 0), Vec3(3, 0.8, 1)},  // same top and bottom
      {Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(0.5, 0, 0), Vec3(1.5, 1, 1)},  // four shared planes
  };
  std::mt19937 gen(4242);
  for (const Pair& b : pairs) {
    const std::vector<TriangleMesh> parts = {makeBox(b.alo, b.ahi), makeBox(b.blo, b.bhi)};
    for (const auto& [cell, margin] : {std::pair{0.2, 0.2}, std::pair{0.35, 0.1}}) {
      const ObstacleSet set = makeSet(parts, cell, margin);
      int tested = 0, in_both = 0;
      const Vec3 lo = b.alo.cwiseMin(b.blo), hi = b.ahi.cwiseMax(b.bhi);
      for (int n = 0; n < 3000; ++n) {
        const Vec3 p = randomIn(gen, lo, hi);
        const bool ia = inBox(p, b.alo, b.ahi), ib = inBox(p, b.blo, b.bhi);
        if (!ia && !ib) continue;
        const double expected = unionExitDistance(p, b.alo, b.ahi, b.blo, b.bhi);
        if (expected < 1e-6) continue;
        const auto r = set.proximity(p, margin);
        ASSERT_TRUE(r.has_value());
        ASSERT_TRUE(r->inside);
        EXPECT_NEAR(r->distance, expected, 1e-9)
            << "pair " << (&b - pairs.data()) << " p " << p.transpose();
        EXPECT_NEAR(r->normal.norm(), 1.0, 1e-12);
        const Vec3 out = r->point + 1e-6 * r->normal;
        EXPECT_FALSE(inBox(out, b.alo, b.ahi) || inBox(out, b.blo, b.bhi)) << p.transpose();
        EXPECT_EQ(set.windingNumber(out), 0);
        ++tested;
        in_both += ia && ib;
      }
      EXPECT_GT(tested, 500);
      const bool overlapping =
          ((b.alo.array() < b.bhi.array()) && (b.blo.array() < b.ahi.array())).all();
      if (overlapping) {
        EXPECT_GT(in_both, 50);
      }
    }
  }
}

double firstEntryRef(const TriangleMesh& m, const Vec3& a, const Vec3& b, int& tri) {
  double best = 2;
  tri = -1;
  for (int f = 0; f < m.numFaces(); ++f) {
    const Vec3 n = faceNormal(m, f);
    if ((b - a).dot(n) >= 0) continue;
    const double t =
        mollerTrumbore(a, b, m.vertex(m.F(f, 0)), m.vertex(m.F(f, 1)), m.vertex(m.F(f, 2)));
    if (t >= 0 && t < best) {
      best = t;
      tri = f;
    }
  }
  return tri < 0 ? -1 : best;
}

TEST(ObstacleSet, FirstEntryMatchesBruteForce) {
  std::mt19937 gen(99);
  for (const Scene& s : {windingScenes()[2], windingScenes()[4], windingScenes()[3]}) {
    const TriangleMesh all = mergedOf(s.parts);
    const double cell = 0.3;
    const ObstacleSet set = makeSet(s.parts, cell, 0.2);
    const Vec3 lo = all.boundsMin().array() - 0.4, hi = all.boundsMax().array() + 0.4;
    int hits = 0, misses = 0;
    for (int n = 0; n < 4000; ++n) {
      const Vec3 a = randomIn(gen, lo, hi);
      // Mostly about one cell long; every tenth crosses the scene (the tree path).
      const double len = n % 10 == 0 ? std::uniform_real_distribution<double>(1, 4)(gen)
                                     : std::uniform_real_distribution<double>(0, 2 * cell)(gen);
      const Vec3 b = a + len * randomUnit(gen);
      int tri;
      const double t = firstEntryRef(all, a, b, tri);
      const auto hit = set.firstEntry(a, b);
      ASSERT_EQ(hit.has_value(), t >= 0)
          << s.name << " " << a.transpose() << " -> " << b.transpose();
      if (!hit) {
        ++misses;
        continue;
      }
      ++hits;
      EXPECT_NEAR(hit->t, t, 1e-9);
      EXPECT_NEAR((hit->point - (a + t * (b - a))).norm(), 0.0, 1e-9);
      EXPECT_NEAR(hit->normal.dot(faceNormal(all, tri).normalized()), 1.0, 1e-9);
      EXPECT_LT(hit->normal.dot(b - a), 0.0);
      EXPECT_NEAR(hit->normal.dot(faceNormal(all, hit->triangle).normalized()), 1.0, 1e-12);
    }
    EXPECT_GT(hits, 200) << s.name;
    EXPECT_GT(misses, 200) << s.name;
  }
  // Leaving an obstacle is not an entry; starting on the surface and going in is, at t = 0.
  const ObstacleSet box = makeSet({makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1))}, 0.3, 0.1);
  EXPECT_FALSE(box.firstEntry(Vec3(0.5, 0.5, 0.9), Vec3(0.5, 0.5, 1.2)).has_value());
  const auto at_surface = box.firstEntry(Vec3(0.5, 0.5, 1.0), Vec3(0.5, 0.5, 0.9));
  ASSERT_TRUE(at_surface.has_value());
  EXPECT_EQ(at_surface->t, 0.0);
  EXPECT_EQ(at_surface->normal, Vec3(0, 0, 1));
  const auto through = box.firstEntry(Vec3(-0.5, 0.5, 0.5), Vec3(1.5, 0.5, 0.5));
  ASSERT_TRUE(through.has_value());
  EXPECT_NEAR(through->t, 0.25, 1e-15);
  EXPECT_EQ(through->normal, Vec3(-1, 0, 0));
}

bool segmentCollidesRef(const TriangleMesh& m, const Vec3& a, const Vec3& b) {
  for (int f = 0; f < m.numFaces(); ++f)
    if (mollerTrumbore(a, b, m.vertex(m.F(f, 0)), m.vertex(m.F(f, 1)), m.vertex(m.F(f, 2))) >= 0)
      return true;
  return gwn(m, a) > 0.5;
}

TEST(ObstacleSet, SegmentCollidesMatchesBruteForce) {
  std::mt19937 gen(31337);
  for (const Scene& s :
       {windingScenes()[4], windingScenes()[2], windingScenes()[3], windingScenes()[1]}) {
    const TriangleMesh all = mergedOf(s.parts);
    const ObstacleSet set = makeSet(s.parts, 0.3, 0.3);
    const Vec3 lo = all.boundsMin().array() - 1.0, hi = all.boundsMax().array() + 1.0;
    int yes = 0, no = 0, mismatches = 0;
    for (int n = 0; n < 3000; ++n) {
      const Vec3 a = randomIn(gen, lo, hi);
      const Vec3 b = n % 2 ? randomIn(gen, lo, hi) : Vec3(a + 0.4 * randomUnit(gen));
      const bool expected = segmentCollidesRef(all, a, b);
      if (set.segmentCollides(a, b) != expected) ++mismatches;
      if (set.segmentCollides(b, a) != expected) ++mismatches;
      (expected ? yes : no)++;
    }
    EXPECT_EQ(mismatches, 0) << s.name;
    EXPECT_GT(yes, 300) << s.name;
    EXPECT_GT(no, 300) << s.name;
  }
}

TEST(ObstacleSet, SegmentCollidesSpecialCases) {
  const ObstacleSet box = makeSet({makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1))}, 0.3, 0.1);
  auto both = [&](const ObstacleSet& set, const Vec3& a, const Vec3& b) {
    const bool ab = set.segmentCollides(a, b), ba = set.segmentCollides(b, a);
    EXPECT_EQ(ab, ba) << a.transpose() << " -> " << b.transpose();
    return ab;
  };
  // Grazing the vertical edge x = y = 1 at one point, and missing it by 7e-4.
  EXPECT_TRUE(both(box, Vec3(2, 0, 0.5), Vec3(0, 2, 0.5)));
  EXPECT_FALSE(both(box, Vec3(2.001, 0, 0.5), Vec3(0, 2.001, 0.5)));
  // Lying in the plane of the top face: inside it, across it, and just above it.
  EXPECT_TRUE(both(box, Vec3(0.2, 0.2, 1), Vec3(0.8, 0.8, 1)));
  EXPECT_TRUE(both(box, Vec3(-1, 0.5, 1), Vec3(2, 0.5, 1)));
  EXPECT_FALSE(both(box, Vec3(-1, 0.5, 1.001), Vec3(2, 0.5, 1.001)));
  // Along an edge's line beyond the box, and parallel to an edge just outside.
  EXPECT_TRUE(both(box, Vec3(1, 1, -1), Vec3(1, 1, 0)));
  EXPECT_FALSE(both(box, Vec3(1, 1, -1), Vec3(1, 1, -1e-3)));
  EXPECT_FALSE(both(box, Vec3(1.001, 1.001, -1), Vec3(1.001, 1.001, 2)));
  // Touching a corner from outside.
  EXPECT_TRUE(both(box, Vec3(1, 1, 1), Vec3(2, 2, 2)));
  EXPECT_FALSE(both(box, Vec3(1, 1, 1.001), Vec3(2, 2, 2)));
  // Inside, through, and degenerate segments.
  EXPECT_TRUE(both(box, Vec3(0.2, 0.3, 0.4), Vec3(0.6, 0.7, 0.5)));
  EXPECT_TRUE(both(box, Vec3(-1, 0.5, 0.5), Vec3(2, 0.5, 0.5)));
  EXPECT_TRUE(both(box, Vec3(0.5, 0.5, 0.5), Vec3(0.5, 0.5, 0.5)));
  EXPECT_FALSE(both(box, Vec3(1.5, 0.5, 0.5), Vec3(1.5, 0.5, 0.5)));
  EXPECT_TRUE(both(box, Vec3(1, 0.5, 0.5), Vec3(1, 0.5, 0.5)));
  EXPECT_FALSE(both(box, Vec3(3, 3, 3), Vec3(5, 4, 3)));  // outside the grid

  // A thin wall: a crossing segment, a slanted one, and one stopping short.
  const ObstacleSet wall = makeSet({makeBox(Vec3(0, -1, -1), Vec3(0.01, 1, 1))}, 0.5, 0.2);
  EXPECT_TRUE(both(wall, Vec3(-1, 0, 0), Vec3(1, 0, 0)));
  EXPECT_TRUE(both(wall, Vec3(-1, 0.3, 0.2), Vec3(1, 0.31, -0.7)));
  EXPECT_FALSE(both(wall, Vec3(-1, 0, 0), Vec3(-1e-4, 0, 0)));
  EXPECT_FALSE(both(wall, Vec3(-1, 1.01, 0), Vec3(1, 1.01, 0)));
  EXPECT_TRUE(both(wall, Vec3(0.005, -2, 0), Vec3(0.005, 2, 0)));  // along the wall's inside
}

TEST(ObstacleSet, SharpFeaturesOfABox) {
  const ObstacleSet box = makeSet({makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1))}, 0.3, 0.1);
  std::vector<int> vertices;
  std::vector<std::pair<int, int>> edges;
  box.sharpFeaturesIn(Eigen::AlignedBox3d(Vec3::Constant(-1), Vec3::Constant(2)), vertices, edges);
  EXPECT_EQ(vertices.size(), 8u);
  ASSERT_EQ(edges.size(), 12u);
  for (const auto& [i, j] : edges) {
    const Vec3 d = box.merged().vertex(i) - box.merged().vertex(j);
    EXPECT_EQ((d.array() != 0).count(), 1) << "a face diagonal was reported";
  }
  // Around one corner: that corner and its three edges.
  box.sharpFeaturesIn(Eigen::AlignedBox3d(Vec3::Constant(0.9), Vec3::Constant(1.1)), vertices,
                      edges);
  EXPECT_EQ(vertices.size(), 1u);
  EXPECT_EQ(edges.size(), 3u);
  // The middle of a face crosses a flat diagonal only.
  box.sharpFeaturesIn(Eigen::AlignedBox3d(Vec3(0.4, 0.4, 0.9), Vec3(0.6, 0.6, 1.1)), vertices,
                      edges);
  EXPECT_TRUE(vertices.empty());
  EXPECT_TRUE(edges.empty());
  // Across the middle of an edge, without its vertices.
  box.sharpFeaturesIn(Eigen::AlignedBox3d(Vec3(0.4, 0.9, 0.9), Vec3(0.6, 1.1, 1.1)), vertices,
                      edges);
  EXPECT_TRUE(vertices.empty());
  EXPECT_EQ(edges.size(), 1u);

  // A fine sphere has no sharp features; an open box has boundary edges.
  const ObstacleSet ball = makeSet({makeIcosphere(1, 3, Vec3::Zero())}, 0.3, 0.1);
  ball.sharpFeaturesIn(Eigen::AlignedBox3d(Vec3::Constant(-2), Vec3::Constant(2)), vertices, edges);
  EXPECT_TRUE(vertices.empty());
  EXPECT_TRUE(edges.empty());
  TriangleMesh open = makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1));
  open.F.conservativeResize(10, 3);  // drops both triangles of the last side
  makeSet({open}, 0.3, 0.1)
      .sharpFeaturesIn(Eigen::AlignedBox3d(Vec3::Constant(-1), Vec3::Constant(2)), vertices, edges);
  EXPECT_EQ(edges.size(),
            12u);  // the 12 box edges (4 of them now boundary edges); the open diagonal is gone
}

TEST(ObstacleSet, EmptySetIsFree) {
  ObstacleSet set;
  set.finalize(0.5, 0.1);
  EXPECT_TRUE(set.empty());
  EXPECT_EQ(set.numTriangles(), 0);
  EXPECT_TRUE(set.closed());
  EXPECT_TRUE(set.bounds().isEmpty());
  const Vec3 p(0.1, 0.2, 0.3);
  EXPECT_EQ(set.windingNumber(p), 0);
  EXPECT_FALSE(set.isInside(p));
  EXPECT_FALSE(set.segmentCollides(p, Vec3(5, 5, 5)));
  EXPECT_EQ(set.clearance(p), std::numeric_limits<double>::infinity());
  EXPECT_FALSE(set.proximity(p, 0.1).has_value());
  EXPECT_FALSE(set.proximity(p, 100.0).has_value());
  EXPECT_FALSE(set.firstEntry(p, Vec3(5, 5, 5)).has_value());
  std::vector<int> vertices{1};
  std::vector<std::pair<int, int>> edges{{1, 2}};
  set.sharpFeaturesIn(Eigen::AlignedBox3d(Vec3::Constant(-9), Vec3::Constant(9)), vertices, edges);
  EXPECT_TRUE(vertices.empty());
  EXPECT_TRUE(edges.empty());
}

TEST(ObstacleSet, ClearanceMatchesBruteForce) {
  std::mt19937 gen(5);
  const TriangleMesh cup = makeCup(42);
  const ObstacleSet set = makeSet({cup}, 0.3, 0.2);
  int outside = 0;
  for (int n = 0; n < 1000; ++n) {
    const Vec3 p = randomIn(gen, Vec3(-3, -3, -1), Vec3(3, 3, 4));
    const double d = nearestRef(cup, p).distance;
    if (d < 1e-7) continue;
    if (gwn(cup, p) > 0.5) {
      EXPECT_EQ(set.clearance(p), 0.0);
    } else {
      EXPECT_NEAR(set.clearance(p), d, 1e-12 * std::max(1.0, d));
      ++outside;
    }
  }
  EXPECT_GT(outside, 500);
}

TEST(ObstacleSet, MisuseIsRejected) {
  ObstacleSet set;
  set.add(makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1)));
  EXPECT_TRUE(set.closed());  // answered before finalize too
  EXPECT_THROW(set.windingNumber(Vec3::Zero()), std::logic_error);
  EXPECT_THROW(set.finalize(0.0, 0.1), core::InputError);
  EXPECT_THROW(set.finalize(0.1, -1.0), core::InputError);
  EXPECT_THROW(set.finalize(std::numeric_limits<double>::quiet_NaN(), 0.1), core::InputError);
  TriangleMesh bad = makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1));
  bad.F(3, 1) = 8;
  EXPECT_THROW(set.add(bad), core::InputError);
  TriangleMesh nan = makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1));
  nan.V(2, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(set.add(nan), core::InputError);
  set.finalize(0.3, 0.1);
  EXPECT_TRUE(set.isInside(Vec3(0.5, 0.5, 0.5)));
  set.add(makeBox(Vec3(2, 0, 0), Vec3(3, 1, 1)));  // invalidates until finalized again
  EXPECT_THROW(set.isInside(Vec3(0.5, 0.5, 0.5)), std::logic_error);
  set.finalize(0.3, 0.1);
  EXPECT_TRUE(set.isInside(Vec3(2.5, 0.5, 0.5)));
  EXPECT_EQ(set.numTriangles(), 24);
}

TEST(ObstacleSet, MoveKeepsTheStructures) {
  ObstacleSet a = makeSet({makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1))}, 0.3, 0.1);
  ObstacleSet b(std::move(a));
  EXPECT_TRUE(b.isInside(Vec3(0.5, 0.5, 0.5)));
  ObstacleSet c;
  c = std::move(b);
  EXPECT_TRUE(c.segmentCollides(Vec3(-1, 0.5, 0.5), Vec3(2, 0.5, 0.5)));
  EXPECT_EQ(c.numTriangles(), 12);
  EXPECT_TRUE(c.bounds().isApprox(Eigen::AlignedBox3d(Vec3::Zero(), Vec3::Ones())));
}

// Not an assertion: per-query cost on the 504-triangle cup, cell and margin 0.35 (about the
// longest rest edge of the 162-node ball of radius 1).
TEST(ObstacleSet, TimingReport) {
  const TriangleMesh cup = makeCup(42);
  const double cell = 0.35, margin = 0.35;
  const auto t_build = std::chrono::steady_clock::now();
  const ObstacleSet set = makeSet({cup}, cell, margin);
  const double build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_build).count();
  std::mt19937 gen(8);
  // far: inside the grid but in cells with no triangle (farther than margin + a cell diagonal);
  // outside: beyond the grid.
  std::vector<Vec3> far, outside, near, inside_near, inside_deep;
  while (far.size() < 2000 || outside.size() < 2000 || near.size() < 2000 ||
         inside_near.size() < 500) {
    const Vec3 p = randomIn(gen, Vec3(-2.5, -2.5, -1), Vec3(2.5, 2.5, 3.6));
    const double d = nearestRef(cup, p).distance;
    const bool in = gwn(cup, p) > 0.5;
    const bool in_grid = inBox(p, Vec3(-1.45 - 2 * cell, -1.45 - 2 * cell, -2 * cell),
                               Vec3(1.45 + 2 * cell, 1.45 + 2 * cell, 2.6 + 2 * cell));
    if (in && inside_near.size() < 500) inside_near.push_back(p);
    if (!in && in_grid && d > margin + std::sqrt(3.0) * cell && far.size() < 2000) far.push_back(p);
    if (!in && !in_grid && outside.size() < 2000) outside.push_back(p);
    if (!in && d < margin && near.size() < 2000) near.push_back(p);
  }
  // Deep points need a thick solid: the ball's interior.
  const TriangleMesh ballmesh = makeIcosphere(1, 3, Vec3::Zero());
  const ObstacleSet ball = makeSet({ballmesh}, 0.2, 0.2);
  for (int n = 0; n < 500; ++n)
    inside_deep.push_back(0.6 * randomIn(gen, Vec3::Constant(-1), Vec3::Constant(1)) /
                          std::sqrt(3.0));

  auto perQuery = [](const std::vector<Vec3>& pts, auto&& f) {
    const int reps = 20;
    double sink = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < reps; ++r)
      for (const Vec3& p : pts) sink += f(p);
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(std::isfinite(sink));
    return us / (reps * static_cast<double>(pts.size()));
  };
  auto prox = [&](const ObstacleSet& s) {
    return [&s, margin](const Vec3& p) {
      const auto r = s.proximity(p, margin);
      return r ? r->distance : 0.0;
    };
  };
  const double t_far = perQuery(far, prox(set));
  const double t_out = perQuery(outside, prox(set));
  const double t_near = perQuery(near, prox(set));
  const double t_in = perQuery(inside_near, prox(set));
  const double t_deep = perQuery(inside_deep, prox(ball));
  const double t_wind =
      perQuery(near, [&](const Vec3& p) { return static_cast<double>(set.windingNumber(p)); });
  std::vector<Vec3> seg_a, seg_b;
  for (int n = 0; n < 2000; ++n) {
    seg_a.push_back(randomIn(gen, Vec3(-2.5, -2.5, -1), Vec3(2.5, 2.5, 3.6)));
    seg_b.push_back(seg_a.back() +
                    std::uniform_real_distribution<double>(0.5, 2.5)(gen) * randomUnit(gen));
  }
  int idx = 0;
  const double t_seg = perQuery(seg_a, [&](const Vec3& a) {
    return static_cast<double>(set.segmentCollides(a, seg_b[idx++ % seg_b.size()]));
  });
  idx = 0;
  const double t_entry = perQuery(near, [&](const Vec3& a) {
    const auto h =
        set.firstEntry(a, a + 0.3 * (seg_b[idx % 2000] - seg_a[idx % 2000]).normalized());
    ++idx;
    return h ? h->t : 0.0;
  });
  std::printf("[ timing ] cup %d triangles, cell %.2f, margin %.2f, build %.2f ms\n",
              set.numTriangles(), cell, margin, build_ms);
  std::printf(
      "[ timing ] proximity: beyond the grid %.3f us, empty cell %.3f us, near outside %.3f us, "
      "inside near %.3f us, inside deep (ball, %d tris) %.3f us\n",
      t_out, t_far, t_near, t_in, ball.numTriangles(), t_deep);
  std::printf(
      "[ timing ] windingNumber near %.3f us, segmentCollides (0.5-2.5 long) %.3f us, "
      "firstEntry (0.3 long) %.3f us\n",
      t_wind, t_seg, t_entry);
  RecordProperty("proximity_far_us", std::to_string(t_far));
  RecordProperty("proximity_near_us", std::to_string(t_near));
}

}  // namespace
}  // namespace softpath::geometry
