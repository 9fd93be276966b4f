// The independent frame check (support/FrameCheck.h) on crafted frames whose contacts are known
// exactly: obstacle vertices inside the robot, an obstacle's edges through the robot's faces and
// a robot edge through a thin plate while every vertex of both is outside the other.
#include <gtest/gtest.h>

#include <cmath>

#include "geometry/Primitives.h"
#include "support/FrameCheck.h"

using namespace softpath;
using namespace softpath::test_support;

namespace {

Mesh toMesh(const core::TriangleMesh& t) {
  Mesh m;
  for (int i = 0; i < t.numVertices(); ++i) m.v.push_back({t.V(i, 0), t.V(i, 1), t.V(i, 2)});
  for (int i = 0; i < t.numFaces(); ++i) m.f.push_back({t.F(i, 0), t.F(i, 1), t.F(i, 2)});
  return m;
}

Mesh boxMesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return toMesh(geometry::box(lo, hi));
}

constexpr double kTolerance = 0.01;

}  // namespace

TEST(FrameCheck, BallAboveABlockIsClean) {
  const SceneIndex scene(boxMesh({-2, -2, 0}, {2, 2, 1}), 0.3);
  const FrameContacts c =
      checkFrame(scene, toMesh(geometry::icosphere(0.5, 2, {0, 0, 1.505})), kTolerance);
  EXPECT_EQ(c.node_depth, 0);
  EXPECT_EQ(c.obstacle_vertex_depth, 0);
  EXPECT_EQ(c.robot_edge_depth, 0);
  EXPECT_EQ(c.obstacle_edge_depth, 0);
}

// A post 0.2 wide pokes 0.3 up through the floor of a box robot [0, 2]^3 clear of its corners
// and of its floor's diagonal: no robot node is inside it, but its four top corners are 0.3 deep in
// the robot and its four upright edges cross the robot's floor, the chords inside 0.15 deep at
// their middles.
TEST(FrameCheck, FindsObstacleVerticesAndEdgesInsideTheRobot) {
  const SceneIndex scene(boxMesh({0.4, 1.0, -1}, {0.6, 1.2, 0.3}), 0.5);
  const FrameContacts c = checkFrame(scene, boxMesh({0, 0, 0}, {2, 2, 2}), kTolerance);
  EXPECT_EQ(c.node_depth, 0);
  EXPECT_EQ(c.nodes_over, 0);
  EXPECT_NEAR(c.obstacle_vertex_depth, 0.3, 1e-12);
  EXPECT_EQ(c.obstacle_vertices_over, 4);
  EXPECT_NEAR(c.obstacle_edge_depth, 0.15, 1e-12);
  EXPECT_GE(c.obstacle_edges_over, 4);
  // Nodes 0.005 deep are within the tolerance; 0.02 deep they are not.
  const SceneIndex floor(boxMesh({-1, -1, -1}, {3, 3, 0.005}), 0.5);
  EXPECT_EQ(checkFrame(floor, boxMesh({0, 0, 0}, {2, 2, 2}), kTolerance).nodes_over, 0);
  const SceneIndex deeper(boxMesh({-1, -1, -1}, {3, 3, 0.02}), 0.5);
  const FrameContacts d = checkFrame(deeper, boxMesh({0, 0, 0}, {2, 2, 2}), kTolerance);
  EXPECT_NEAR(d.node_depth, 0.02, 1e-12);
  EXPECT_EQ(d.nodes_over, 4);
}

// A plate 0.1 thick (x in [0.95, 1.05]) whose square cross-section, turned 45 degrees, holds the
// robot's bottom edge along x: every vertex of each is outside the other, yet the robot's edge
// cuts the plate (its chord 0.05 from the plate's faces at its middle) and the plate's edges cut
// the robot's corner.
TEST(FrameCheck, FindsARobotEdgeThroughAThinPlateWithEveryVertexOutside) {
  const double r = 0.2 * std::sqrt(2.0), c = -0.05;
  Mesh plate = boxMesh({0.95, -0.2, -0.2}, {1.05, 0.2, 0.2});
  for (auto& p : plate.v) {  // turn 45 degrees about x, then shift the centre to (1, c, c)
    const double y = p[1], z = p[2];
    p[1] = c + (y - z) / std::sqrt(2.0);
    p[2] = c + (y + z) / std::sqrt(2.0);
  }
  const SceneIndex scene(plate, 0.5);
  const Mesh robot = boxMesh({0, 0, 0}, {2, 2, 2});
  const FrameContacts f = checkFrame(scene, robot, kTolerance);
  EXPECT_EQ(f.node_depth, 0);
  EXPECT_EQ(f.obstacle_vertex_depth, 0);
  EXPECT_NEAR(f.robot_edge_depth, 0.05, 1e-12);
  EXPECT_EQ(f.robot_edges_over, 1);
  // The plate's edges cross the robot's faces y = 0 and z = 0 along y + z = r - 0.1.
  EXPECT_NEAR(f.obstacle_edge_depth, (r - 0.1) / 2, 1e-9);
  EXPECT_GE(f.obstacle_edges_over, 2);
  // Moved clear of the robot's edge, nothing is found.
  for (auto& p : plate.v) p[1] -= 0.5;
  const SceneIndex clear(plate, 0.5);
  const FrameContacts g = checkFrame(clear, robot, kTolerance);
  EXPECT_EQ(g.robot_edge_depth, 0);
  EXPECT_EQ(g.obstacle_edge_depth, 0);
}

TEST(FrameCheck, SegmentCrossesATriangleOnlyBetweenItsEnds) {
  const Point a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  EXPECT_NEAR(segmentTriangleCrossing({0.2, 0.2, -1}, {0.2, 0.2, 3}, a, b, c), 0.25, 1e-15);
  EXPECT_LT(segmentTriangleCrossing({0.2, 0.2, 1}, {0.2, 0.2, 3}, a, b, c), 0);   // beyond its end
  EXPECT_LT(segmentTriangleCrossing({0.8, 0.8, -1}, {0.8, 0.8, 1}, a, b, c), 0);  // outside abc
  EXPECT_LT(segmentTriangleCrossing({0.1, 0.1, 0}, {0.3, 0.2, 0}, a, b, c), 0);   // in its plane
}
