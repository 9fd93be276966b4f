// Contact of an open rod's segments (solvers/RodContact.h) through ContactResolver: a segment
// resting too near a plate is pushed out to the rod's radius, and a segment that would cross a
// thin plate between its two nodes within a step, no node entering the plate, does not end the
// step through it. Checked with a slab test of this file, not the obstacle set's queries.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/Rod.h"
#include "geometry/ObstacleSet.h"
#include "geometry/Primitives.h"
#include "solvers/ContactResolver.h"
#include "solvers/RodContact.h"

using namespace softpath;

namespace {

constexpr double kRadius = 0.005, kTolerance = 1e-4;

// A rod of 2 segments of 0.11 (node positions are set by the tests) and a thin plate: the box
// x in [0, 0.01], y in [-1, 0], z in [-1, 1], whose edge y = 0 a segment can slip over.
struct PlateScene {
  core::SpringNetwork rod;
  geometry::ObstacleSet obstacles;
  Eigen::Vector3d lo{0, -1, -1}, hi{0.01, 0, 1};
  PlateScene()
      : rod(core::makeRod({.base = {-0.16, 0.1, 0},
                           .direction = Eigen::Vector3d::UnitX(),
                           .length = 0.22,
                           .segments = 2,
                           .mass = 0.01,
                           .material = {1e3, 1e-3, kRadius}})) {
    obstacles.add(geometry::box(lo, hi));
    obstacles.finalize(rod.longestRestEdge(), 2 * rod.longestRestEdge());
  }
  // The closed segment a-b meets the open box (slab test).
  bool segmentEntersPlate(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    double t0 = 0, t1 = 1;
    for (int k = 0; k < 3; ++k) {
      const double d = b[k] - a[k];
      if (std::abs(d) < 1e-15) {
        if (a[k] <= lo[k] || a[k] >= hi[k]) return false;
        continue;
      }
      double u = (lo[k] - a[k]) / d, v = (hi[k] - a[k]) / d;
      if (u > v) std::swap(u, v);
      t0 = std::max(t0, u);
      t1 = std::min(t1, v);
    }
    return t0 < t1;
  }
};

Eigen::VectorXd nodes(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                      const Eigen::Vector3d& c) {
  Eigen::VectorXd X(9);
  X << a, b, c;
  return X;
}

}  // namespace

TEST(RodContact, ASegmentSlidOverAThinPlatesEdgeDoesNotEndTheStepThroughIt) {
  PlateScene s;
  solvers::ContactResolver contact(s.obstacles, s.rod, kTolerance);
  // Nodes 1 and 2 straddle the plate (x = -0.05 and 0.06) above its edge, and the step moves the
  // whole rod down by 0.2: no node ever enters the plate, but segment 1-2 would end through it.
  const Eigen::VectorXd X_prev = nodes({-0.16, 0.1, 0}, {-0.05, 0.1, 0}, {0.06, 0.1, 0});
  Eigen::VectorXd X = X_prev;
  for (int i = 0; i < 3; ++i) X[3 * i + 1] -= 0.2;
  ASSERT_TRUE(s.segmentEntersPlate(X.segment<3>(3), X.segment<3>(6)));
  for (int i = 0; i < 3; ++i) ASSERT_FALSE(s.obstacles.isInside(X.segment<3>(3 * i)));
  Eigen::VectorXd V = Eigen::VectorXd::Constant(9, 0.0);
  for (int i = 0; i < 3; ++i) V[3 * i + 1] = -40.0;
  const solvers::ContactStats stats = contact.resolve(X_prev, X, V);
  for (int k = 0; k < 2; ++k)
    EXPECT_FALSE(s.segmentEntersPlate(X.segment<3>(3 * k), X.segment<3>(3 * k + 3)))
        << "segment " << k;
  EXPECT_GE(stats.restored_nodes, 2);
  // The restored nodes are where the step started, at rest.
  EXPECT_EQ(X.segment<3>(6), X_prev.segment<3>(6));
  EXPECT_EQ(V.segment<3>(6), Eigen::Vector3d::Zero());
}

TEST(RodContact, ASegmentNearerThanItsRadiusIsPushedOutToIt) {
  PlateScene s;
  solvers::ContactResolver contact(s.obstacles, s.rod, kTolerance);
  // The rod lies along z over the plate's top face (y = 0), its axis at 0.4 r above it, moving
  // down: its capsule is 0.6 r inside the plate, no node is.
  const double y = 0.4 * kRadius;
  const Eigen::VectorXd X_prev = nodes({0.005, 0.1, -0.1}, {0.005, 0.1, 0}, {0.005, 0.1, 0.1});
  Eigen::VectorXd X = nodes({0.005, y, -0.1}, {0.005, y, 0}, {0.005, y, 0.1});
  Eigen::VectorXd V = Eigen::VectorXd::Zero(9);
  for (int i = 0; i < 3; ++i) V[3 * i + 1] = -1.0;
  ASSERT_GT(solvers::rodCapsuleDepth(s.obstacles, s.rod, X), 0.5 * kRadius);
  const solvers::ContactStats stats = contact.resolve(X_prev, X, V);
  EXPECT_GT(stats.capsule_pushes, 0);
  EXPECT_EQ(stats.restored_nodes, 0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(X[3 * i + 1], kRadius, kTolerance) << "node " << i;
    EXPECT_GE(V[3 * i + 1], 0.0) << "node " << i;  // no velocity into the plate is left
  }
  EXPECT_LE(solvers::rodCapsuleDepth(s.obstacles, s.rod, X), kTolerance);
  EXPECT_LE(stats.node_penetration, kTolerance);
}
