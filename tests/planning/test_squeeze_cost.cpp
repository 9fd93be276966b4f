// The squeeze term of the link weights (roadmap.squeeze_weight, roadmap.squeeze_radius): its value
// on a slot whose clearance is known in closed form, and what it does to the path of a robot that
// has a narrow way and a wide one, through the builder API.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/SpringNetwork.h"
#include "geometry/ObstacleSet.h"
#include "geometry/Primitives.h"
#include "planning/Roadmap.h"
#include "planning/RoadmapBuilder.h"

namespace softpath::planning {
namespace {

using Eigen::Vector3d;

// Two slabs 20 long and wide, their faces at y = -g and y = +g: on the mid-plane y = 0, well
// inside, the clearance is g.
geometry::ObstacleSet slot(double g) {
  geometry::ObstacleSet s;
  s.add(geometry::box({-10, -5, -10}, {10, -g, 10}));
  s.add(geometry::box({-10, g, -10}, {10, 5, 10}));
  s.finalize(0.5, 1.0);
  return s;
}

TEST(SqueezeCost, MatchesTheClosedFormInASlotOfKnownClearance) {
  const double g = 0.3, radius = 0.6, weight = 8, length = 4;
  const geometry::ObstacleSet s = slot(g);
  const double cost = RoadmapBuilder::squeezeCost(s, {-2, 0, 0}, {2, 0, 0}, radius, weight);
  // radius / c - 1 = 1 everywhere on the segment.
  EXPECT_NEAR(cost, weight * (radius / g - 1) * length, 1e-9 * length);
  // Linear in the weight, zero without it or without a radius.
  EXPECT_NEAR(RoadmapBuilder::squeezeCost(s, {-2, 0, 0}, {2, 0, 0}, radius, 2 * weight), 2 * cost,
              1e-9);
  EXPECT_EQ(RoadmapBuilder::squeezeCost(s, {-2, 0, 0}, {2, 0, 0}, radius, 0), 0);
  EXPECT_EQ(RoadmapBuilder::squeezeCost(s, {-2, 0, 0}, {2, 0, 0}, 0, weight), 0);
}

TEST(SqueezeCost, IsZeroWhereTheRobotFitsAndGrowsAsTheGapCloses) {
  const double radius = 0.6;
  // A slot wider than the robot costs nothing.
  EXPECT_EQ(RoadmapBuilder::squeezeCost(slot(0.7), {-2, 0, 0}, {2, 0, 0}, radius, 8), 0);
  double previous = 0;
  for (double g : {0.55, 0.45, 0.3, 0.15, 0.05}) {
    const double cost = RoadmapBuilder::squeezeCost(slot(g), {-2, 0, 0}, {2, 0, 0}, radius, 8);
    EXPECT_GT(cost, previous) << "gap " << g;
    previous = cost;
  }
  // A segment that leaves the slot pays only for its part inside: from x = 8 to 14 the slab ends
  // at 10, and beyond 10 + radius the clearance exceeds the radius. The stretch skipping must not
  // skip into the slot either: the cost from inside out equals the cost from outside in.
  const geometry::ObstacleSet s = slot(0.3);
  const double out = RoadmapBuilder::squeezeCost(s, {8, 0, 0}, {14, 0, 0}, radius, 8);
  const double in = RoadmapBuilder::squeezeCost(s, {14, 0, 0}, {8, 0, 0}, radius, 8);
  EXPECT_GT(out, 8 * 1.0 * 1.9);                  // at least the 2 units with c = 0.3 inside
  EXPECT_LT(out, 8 * 1.0 * 2.0 + 8 * 1.0 * 0.6);  // and less than those plus the exit at c <= 0.6
  EXPECT_NEAR(in, out, 0.05 * out);
}

// A plate across x = 0 with a hole too small for the robot on the straight line and a wide
// opening past its end at y > 3.
geometry::ObstacleSet holeOrGap() {
  geometry::ObstacleSet s;
  s.add(geometry::box({-0.25, -5, -3}, {0.25, 3, -0.35}));
  s.add(geometry::box({-0.25, -5, 0.35}, {0.25, 3, 3}));
  s.add(geometry::box({-0.25, -5, -0.4}, {0.25, -0.35, 0.4}));
  s.add(geometry::box({-0.25, 0.35, -0.4}, {0.25, 3, 0.4}));
  s.finalize(0.5, 1.0);
  return s;
}

double largestY(const Roadmap& map, const std::vector<int>& path) {
  double y = -1e9;
  for (int id : path) y = std::max(y, map.milestone(id).position.y());
  return y;
}

TEST(SqueezeCost, SendsThePathTheWayTheRobotFits) {
  const geometry::ObstacleSet s = holeOrGap();
  core::WorkspaceConfig ws;
  ws.min = {-4, -5, -3};
  ws.max = {4, 6, 3};
  core::RoadmapConfig cfg;
  cfg.squeeze_radius = 0.8;
  for (double weight : {0.0, 8.0}) {
    cfg.squeeze_weight = weight;
    Roadmap map;
    const RoadmapQuery q =
        RoadmapBuilder::create("prm")->build(s, ws, cfg, {-2.5, 0, 0}, {2.5, 0, 0}, 1, map);
    ASSERT_TRUE(q.connected);
    const std::vector<int> path = map.shortestPath(q.start, q.goal);
    ASSERT_FALSE(path.empty());
    // Plain lengths take the hole (y stays near 0); the squeeze term goes round the plate.
    if (weight == 0)
      EXPECT_LT(largestY(map, path), 3.0);
    else
      EXPECT_GT(largestY(map, path), 3.0);
  }
}

TEST(SqueezeCost, TheAutoRadiusIsTheRobotsHalfThickness) {
  // A ball's half thickness is its radius; a capsule's is its cross-section's, not its length.
  const core::SpringNetwork ball(geometry::icosphere(0.8, 2), {1.0, 1.0, 0.0});
  EXPECT_NEAR(ball.halfThickness(), 0.8, 0.01);
  const core::SpringNetwork capsule(
      geometry::cylinder(0.5, 3.0, 24, 12, Vector3d::UnitX(), /*round_ends=*/true),
      {1.0, 1.0, 0.0});
  EXPECT_NEAR(capsule.halfThickness(), 0.5, 0.02);
  EXPECT_GT(capsule.characteristicRadius(), 0.6);
}

}  // namespace
}  // namespace softpath::planning
