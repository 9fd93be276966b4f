// ObstacleSet against brute force: winding numbers against the generalized winding number (sum of
// solid angles), closedness, and proximity against exhaustive closest points (and the exact
// distance to a union of two boxes).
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
#include "support/ObstacleSetReferences.h"

namespace softpath::geometry {
namespace {

using core::TriangleMesh;
using Vec3 = Eigen::Vector3d;
using namespace obstacle_test;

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
}  // namespace
}  // namespace softpath::geometry
