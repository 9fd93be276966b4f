// Primitive meshes and the exact volume reference: counts, closedness, orientation, and volumes
// against closed-form values (the polygon-vs-circle discretisation is known exactly).
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "core/Error.h"
#include "geometry/ExactVolume.h"
#include "geometry/Primitives.h"

namespace softpath::geometry {
namespace {

using core::TriangleMesh;
constexpr double kPi = std::numbers::pi;

// Closed and consistently oriented 2-manifold (edge-wise): every directed edge occurs exactly
// once and its reverse occurs exactly once.
::testing::AssertionResult isClosedOriented(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> directed;
  for (int f = 0; f < m.numFaces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = m.F(f, k), b = m.F(f, (k + 1) % 3);
      if (a < 0 || b < 0 || a >= m.numVertices() || b >= m.numVertices())
        return ::testing::AssertionFailure() << "face " << f << " has an out-of-range index";
      if (a == b) return ::testing::AssertionFailure() << "face " << f << " repeats a vertex";
      ++directed[{a, b}];
    }
  }
  for (const auto& [e, n] : directed) {
    if (n != 1)
      return ::testing::AssertionFailure()
             << "edge " << e.first << "->" << e.second << " used " << n << " times";
    auto it = directed.find({e.second, e.first});
    if (it == directed.end())
      return ::testing::AssertionFailure()
             << "edge " << e.first << "->" << e.second << " has no reverse (open)";
  }
  return ::testing::AssertionSuccess();
}

// Euler characteristic of a closed genus-0 surface is 2.
int eulerCharacteristic(const TriangleMesh& m) {
  // E = 3F/2 for a closed triangle mesh.
  return m.numVertices() - 3 * m.numFaces() / 2 + m.numFaces();
}

// Area of the inscribed regular n-gon over the area of its circle: the exact volume ratio of a
// faceted solid of revolution to the smooth one.
double polygonFactor(int n) { return n * std::sin(2.0 * kPi / n) / (2.0 * kPi); }

// Volume of the closed (r, z) polygon revolved about the z axis (Green / Pappus on each edge),
// positive for a counter-clockwise profile.
double revolvedVolume(const std::vector<std::pair<double, double>>& rz) {
  double s = 0.0;
  for (std::size_t i = 0; i < rz.size(); ++i) {
    const auto [r0, z0] = rz[i];
    const auto [r1, z1] = rz[(i + 1) % rz.size()];
    s += (z1 - z0) * (r0 * r0 + r0 * r1 + r1 * r1);
  }
  return kPi / 3.0 * s;
}

TEST(Primitives, IcosphereCountsRadiusAndOrientation) {
  const Eigen::Vector3d c(0.5, -1.0, 2.0);
  for (int s = 0; s <= 3; ++s) {
    const TriangleMesh m = icosphere(1.7, s, c);
    const int p = 1 << (2 * s);  // 4^s
    EXPECT_EQ(m.numVertices(), 10 * p + 2) << "s=" << s;
    EXPECT_EQ(m.numFaces(), 20 * p) << "s=" << s;
    EXPECT_TRUE(isClosedOriented(m)) << "s=" << s;
    EXPECT_EQ(eulerCharacteristic(m), 2);
    for (int i = 0; i < m.numVertices(); ++i) EXPECT_NEAR((m.vertex(i) - c).norm(), 1.7, 1e-12);
    for (int f = 0; f < m.numFaces(); ++f) {
      const Eigen::Vector3d a = m.vertex(m.F(f, 0)), b = m.vertex(m.F(f, 1)),
                            d = m.vertex(m.F(f, 2));
      const Eigen::Vector3d n = (b - a).cross(d - a);
      EXPECT_GT(n.dot((a + b + d) / 3.0 - c), 0.0)
          << "face " << f << " points inward (s=" << s << ")";
    }
  }
}

TEST(Primitives, IcosphereVolumeApproachesBallFromBelow) {
  const double r = 2.0, ball = 4.0 / 3.0 * kPi * r * r * r;
  double previous = 0.0;
  for (int s = 0; s <= 5; ++s) {
    const double v = exactVolume(icosphere(r, s));
    EXPECT_LT(v, ball) << "s=" << s;
    EXPECT_GT(v, previous) << "s=" << s;
    previous = v;
  }
  EXPECT_NEAR(previous / ball, 1.0, 2e-3);  // s = 5
}

TEST(Primitives, IcosphereRejectsBadArguments) {
  EXPECT_THROW(icosphere(0.0, 2), core::InputError);
  EXPECT_THROW(icosphere(-1.0, 2), core::InputError);
  EXPECT_THROW(icosphere(std::nan(""), 2), core::InputError);
  EXPECT_THROW(icosphere(1.0, -1), core::InputError);
  EXPECT_THROW(icosphere(1.0, 8), core::InputError);
  EXPECT_NO_THROW(icosphere(1.0, 7));
}

TEST(Primitives, CylinderCountsVolumeAndAxis) {
  const double r = 0.8, L = 3.0;
  const int segs = 24, rings = 14;
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 2.0, -0.5).normalized();
  const TriangleMesh m = cylinder(r, L, segs, rings, axis);
  EXPECT_EQ(m.numFaces(), 2 * segs * (rings - 1) + 2 * segs);
  EXPECT_EQ(m.numVertices(), segs * rings + 2);
  EXPECT_TRUE(isClosedOriented(m));
  EXPECT_EQ(eulerCharacteristic(m), 2);
  const double v = exactVolume(m), smooth = kPi * r * r * L;
  EXPECT_NEAR(v, polygonFactor(segs) * smooth, 1e-9 * smooth);
  EXPECT_LT(v, smooth);
  EXPECT_GT(v, 0.98 * smooth);
  // Every vertex lies within the slab |t| <= L/2 along the axis, ring vertices on the radius.
  int onEnds = 0;
  for (int i = 0; i < m.numVertices(); ++i) {
    const Eigen::Vector3d p = m.vertex(i);
    const double t = p.dot(axis);
    const double radial = (p - t * axis).norm();
    EXPECT_LE(std::abs(t), 0.5 * L + 1e-12);
    EXPECT_TRUE(std::abs(radial - r) < 1e-12 || radial < 1e-12) << "vertex " << i;
    if (std::abs(std::abs(t) - 0.5 * L) < 1e-12) ++onEnds;
  }
  EXPECT_EQ(onEnds, 2 * segs + 2);
}

TEST(Primitives, CylinderMinimalAndDefaultAxis) {
  const TriangleMesh m = cylinder(1.0, 2.0, 3, 2);
  EXPECT_EQ(m.numFaces(), 2 * 3 * 1 + 2 * 3);
  EXPECT_TRUE(isClosedOriented(m));
  EXPECT_GT(exactVolume(m), 0.0);
  EXPECT_NEAR(m.boundsMin().x(), -1.0, 1e-15);
  EXPECT_NEAR(m.boundsMax().x(), 1.0, 1e-15);
  // A non-unit axis is normalised, not used as a length.
  const TriangleMesh s = cylinder(1.0, 2.0, 8, 3, Eigen::Vector3d(0, 0, 5));
  EXPECT_NEAR(s.boundsMax().z(), 1.0, 1e-15);
}

TEST(Primitives, CylinderWithRoundEndsIsACapsule) {
  const double r = 0.6, L = 2.0;
  const int segs = 24, rings = 15;  // 720 faces: the Walls with Holes and Tunnel robot
  const TriangleMesh m = cylinder(r, L, segs, rings, Eigen::Vector3d::UnitX(), true);
  EXPECT_EQ(m.numFaces(), 720);
  EXPECT_TRUE(isClosedOriented(m));
  EXPECT_EQ(eulerCharacteristic(m), 2);
  // Every vertex on the capsule's surface: radius r about the axis segment |x| <= L/2 - r.
  const double half = 0.5 * L - r;
  for (int i = 0; i < m.numVertices(); ++i) {
    const Eigen::Vector3d p = m.vertex(i);
    const Eigen::Vector3d on_axis(std::clamp(p.x(), -half, half), 0, 0);
    EXPECT_NEAR((p - on_axis).norm(), r, 1e-12) << "vertex " << i;
  }
  EXPECT_NEAR(m.boundsMin().x(), -0.5 * L, 1e-12);
  EXPECT_NEAR(m.boundsMax().x(), 0.5 * L, 1e-12);
  // Inscribed in the capsule (pi r^2 (L - 2r) + 4/3 pi r^3), and close to it.
  const double capsule = kPi * r * r * (L - 2 * r) + 4.0 / 3.0 * kPi * r * r * r;
  const double v = exactVolume(m);
  EXPECT_LT(v, capsule);
  EXPECT_GT(v, 0.95 * capsule);
  // Shorter than its diameter it cannot be a capsule.
  EXPECT_THROW(cylinder(1.0, 1.5, 8, 4, Eigen::Vector3d::UnitX(), true), core::InputError);
}

TEST(Primitives, CylinderRejectsBadArguments) {
  EXPECT_THROW(cylinder(0.0, 1.0, 8, 2), core::InputError);
  EXPECT_THROW(cylinder(1.0, -1.0, 8, 2), core::InputError);
  EXPECT_THROW(cylinder(1.0, 1.0, 2, 2), core::InputError);
  EXPECT_THROW(cylinder(1.0, 1.0, 8, 1), core::InputError);
  EXPECT_THROW(cylinder(1.0, 1.0, 8, 2, Eigen::Vector3d::Zero()), core::InputError);
  EXPECT_THROW(cylinder(1.0, 1.0, 8, 2, Eigen::Vector3d(std::nan(""), 0, 1)), core::InputError);
}

TEST(Primitives, BoxVolumeExactAndClosed) {
  const Eigen::Vector3d lo(-1.0, 0.25, 3.0), hi(2.0, 0.75, 3.125);
  const TriangleMesh m = box(lo, hi);
  EXPECT_EQ(m.numFaces(), 12);
  EXPECT_EQ(m.numVertices(), 8);
  EXPECT_TRUE(isClosedOriented(m));
  EXPECT_EQ(exactVolume(m), 3.0 * 0.5 * 0.125);  // exact: dyadic extents
  EXPECT_EQ(m.boundsMin(), lo);
  EXPECT_EQ(m.boundsMax(), hi);
  EXPECT_THROW(box(hi, lo), core::InputError);
  EXPECT_THROW(box(lo, Eigen::Vector3d(2.0, 0.25, 4.0)), core::InputError);  // zero thickness in y
}

TEST(Primitives, CupFacesClosedOutwardAndVolume) {
  core::CupObstacleConfig c;  // defaults: 42 segments
  c.base_center = Eigen::Vector3d(1.0, -2.0, 0.5);
  const TriangleMesh m = cup(c);
  EXPECT_EQ(m.numFaces(), 504);
  EXPECT_EQ(m.numFaces(), 12 * c.segments);
  EXPECT_EQ(m.numVertices(), 6 * c.segments + 2);
  EXPECT_TRUE(isClosedOriented(m));
  EXPECT_EQ(eulerCharacteristic(m), 2);

  const double R = c.outer_radius, rr = c.rim_radius, rc = c.cavity_radius, H = c.height,
               w = c.wall;
  const double analytic = revolvedVolume(
      {{0, 0}, {R, 0}, {R, H}, {rr, H}, {rr, H - w * 4 / 3}, {rc, H - w * 7 / 3}, {rc, w}, {0, w}});
  const double v = exactVolume(m);
  EXPECT_GT(v, 0.0);
  EXPECT_NEAR(v, analytic, 0.02 * analytic);
  EXPECT_NEAR(v, polygonFactor(c.segments) * analytic, 1e-9 * analytic);
  // Sanity of the analytic formula itself: solid cylinder minus what the cavity removes.
  EXPECT_LT(analytic, kPi * R * R * H);
  EXPECT_GT(analytic, kPi * R * R * H - kPi * rc * rc * (H - w));

  EXPECT_NEAR(m.boundsMin().z(), c.base_center.z(), 1e-15);
  EXPECT_NEAR(m.boundsMax().z(), c.base_center.z() + H, 1e-12);
  EXPECT_NEAR(m.boundsMax().x(), c.base_center.x() + R, 1e-12);
}

TEST(Primitives, CupSegmentsScaleFaces) {
  core::CupObstacleConfig c;
  c.segments = 3;
  EXPECT_EQ(cup(c).numFaces(), 36);
  EXPECT_TRUE(isClosedOriented(cup(c)));
  c.segments = 100;
  const TriangleMesh m = cup(c);
  EXPECT_EQ(m.numFaces(), 1200);
  EXPECT_GT(exactVolume(m), 0.0);
}

TEST(Primitives, CupRejectsNonsenseGeometry) {
  auto expectThrow = [](core::CupObstacleConfig c, const std::string& mention) {
    try {
      cup(c);
      ADD_FAILURE() << "expected InputError mentioning " << mention;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(mention), std::string::npos) << e.what();
    }
  };
  core::CupObstacleConfig c;
  auto bad = c;
  bad.rim_radius = 1.35;  // wider than the cavity: not a cup
  expectThrow(bad, "rim_radius");
  bad = c;
  bad.cavity_radius = 1.5;  // no side wall left
  expectThrow(bad, "cavity_radius");
  bad = c;
  bad.height = 4 * c.wall;
  expectThrow(bad, "height");
  bad = c;
  bad.wall = 0.0;
  expectThrow(bad, "wall");
  bad = c;
  bad.rim_radius = 0.0;
  expectThrow(bad, "rim_radius");
  bad = c;
  bad.segments = 2;
  expectThrow(bad, "segments");
  bad = c;
  bad.base_center.x() = std::numeric_limits<double>::infinity();
  expectThrow(bad, "base_center");
}

TEST(ExactVolume, TetrahedronAndSignAndTranslation) {
  TriangleMesh t;
  t.V.resize(4, 3);
  t.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  t.F.resize(4, 3);
  t.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  EXPECT_EQ(exactVolume(t), 1.0 / 6.0);
  TriangleMesh flipped = t;
  flipped.F.col(1).swap(flipped.F.col(2));
  EXPECT_EQ(exactVolume(flipped), -1.0 / 6.0);
  // Far from the origin the double formula cancels catastrophically; the exact one does not.
  const Eigen::Vector3d off(1e9, -3e8, 7e7);
  const TriangleMesh b = box(off, off + Eigen::Vector3d(1e-3, 2e-3, 3e-3));
  const double expected =
      (off.x() + 1e-3 - off.x()) * (off.y() + 2e-3 - off.y()) * (off.z() + 3e-3 - off.z());
  EXPECT_NEAR(exactVolume(b), expected, 1e-15 * expected);
  EXPECT_EQ(exactVolume(TriangleMesh{}), 0.0);
}

}  // namespace
}  // namespace softpath::geometry
