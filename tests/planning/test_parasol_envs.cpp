// The Parasol benchmark environments as users bring them: several closed parts in one file that
// touch or overlap (non-manifold where they meet) load, answer inside tests correctly, and give
// a roadmap that connects the benchmark's own query without crossing any wall.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "geometry/MeshIO.h"
#include "geometry/ObstacleSet.h"
#include "geometry/Primitives.h"
#include "geometry/TriangleKernels.h"
#include "planning/RoadmapBuilder.h"

using namespace softpath;

namespace {
const std::string kEnvs = std::string(SOFTPATH_SOURCE_DIR) + "/experiments/envs/";
}

TEST(ParasolEnvs, SerialWallsLoadAsClosedTouchingParts) {
  geometry::MeshLoadReport report;
  const core::TriangleMesh m =
      geometry::loadMesh(kEnvs + "SerialWalls_env.obj", geometry::MeshRole::Obstacle, &report);
  EXPECT_EQ(m.numFaces(), 216);
  EXPECT_TRUE(report.closed);
  EXPECT_GT(report.components, 6);  // plates and walls are built of several boxes each

  geometry::ObstacleSet o;
  o.add(m);
  o.finalize(0.2, 0.4);
  EXPECT_TRUE(o.closed());
  // Inside a wall, in its 1 x 1 opening, and the benchmark's start and goal.
  EXPECT_TRUE(o.isInside({0.5, 0.5, 0.0}));
  EXPECT_FALSE(o.isInside({2.5, 1.5, 0.0}));
  EXPECT_FALSE(o.isInside({1.5, 2.0, -2.5}));
  EXPECT_FALSE(o.isInside({1.5, 2.0, 12.0}));
  EXPECT_TRUE(o.segmentCollides({1.5, 2.0, -2.5}, {1.5, 2.0, 12.0}));  // straight up hits the walls
  EXPECT_FALSE(o.segmentCollides({2.5, 1.5, -1.0}, {2.5, 1.5, 1.0}));  // through the first opening

  planning::Roadmap roadmap;
  core::WorkspaceConfig ws;
  ws.min = {0, 0, -4.7};
  ws.max = {4, 4, 13.7};
  core::RoadmapConfig cfg;
  const auto query = planning::RoadmapBuilder::create("prm")->build(o, ws, cfg, {1.5, 2.0, -2.5},
                                                                    {1.5, 2.0, 12.0}, 1, roadmap);
  ASSERT_TRUE(query.connected);
  const std::vector<int> path = roadmap.shortestPath(query.start, query.goal);
  ASSERT_GE(path.size(), 5u);  // at least one milestone per opening
  for (std::size_t k = 1; k < path.size(); ++k)
    EXPECT_FALSE(o.segmentCollides(roadmap.milestone(path[k - 1]).position,
                                   roadmap.milestone(path[k]).position));
}

TEST(ParasolEnvs, TunnelsLoadAndAreClosed) {
  for (const std::string name : {"ZTunnel_env.obj", "STunnel_env.obj"}) {
    geometry::MeshLoadReport report;
    const core::TriangleMesh m =
        geometry::loadMesh(kEnvs + name, geometry::MeshRole::Obstacle, &report);
    EXPECT_TRUE(report.closed) << name;
    geometry::ObstacleSet o;
    o.add(m);
    o.finalize(0.2, 0.4);
    EXPECT_TRUE(o.closed()) << name;
    EXPECT_TRUE(o.isInside({2.5, 1.8, 0.0})) << name;   // in the block, away from the passage
    EXPECT_FALSE(o.isInside({0.0, 0.0, 8.0})) << name;  // above the block, where the query starts
  }
}

// The paper's robot for Walls with Holes and Tunnel cannot pass rigidly. The ball of radius r_in
// (the smallest distance from the robot's centroid to its rest surface) lies inside the robot in
// every rigid placement; every path from start to goal with the centroid in the workspace takes
// the centroid across a plane (a wall's mid-plane; a horizontal plane through a shaft) where every
// free point is nearer than r_in to an obstacle, so a rigid placement there overlaps one. The
// plane is sampled at spacing s: clearance is 1-Lipschitz and every point of the plane is within
// s/sqrt(2) of a sample, so clearance + s/sqrt(2) < r_in at every sample covers the whole plane.
namespace {
double innerRadius(const core::TriangleMesh& robot) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int i = 0; i < robot.numVertices(); ++i) c += robot.vertex(i);
  c /= robot.numVertices();
  double r = std::numeric_limits<double>::infinity();
  for (int f = 0; f < robot.numFaces(); ++f)
    r = std::min(r, (c - geometry::closestPointOnTriangle(c, robot.vertex(robot.F(f, 0)),
                                                          robot.vertex(robot.F(f, 1)),
                                                          robot.vertex(robot.F(f, 2))))
                        .norm());
  return r;
}
// Largest clearance + s/sqrt(2) over the plane z = const within the box [lo, hi] in x and y.
double planeBound(const geometry::ObstacleSet& o, double z, const Eigen::Vector2d& lo,
                  const Eigen::Vector2d& hi, double s) {
  double worst = 0;
  for (double x = lo.x(); x <= hi.x() + 1e-12; x += s)
    for (double y = lo.y(); y <= hi.y() + 1e-12; y += s)
      worst = std::max(worst, o.clearance({x, y, z}));
  return worst + s / std::sqrt(2.0);
}
}  // namespace

TEST(ParasolEnvs, TheWideCylinderCannotPassSerialWallsOrTheZTunnelRigidly) {
  // The robot of experiments/walls_with_holes.yaml and tunnel.yaml (720 triangles).
  const core::TriangleMesh robot =
      geometry::cylinder(0.6, 2.0, 24, 15, Eigen::Vector3d::UnitZ(), true);
  ASSERT_EQ(robot.numFaces(), 720);
  const double r_in = innerRadius(robot);
  EXPECT_NEAR(r_in, 0.595, 0.005);
  const double s = 0.02;
  {
    geometry::ObstacleSet o;
    o.add(geometry::loadMesh(kEnvs + "SerialWalls_env.obj", geometry::MeshRole::Obstacle));
    o.finalize(0.2, 0.4);
    // The walls at z = 0 and z = 6 have their openings inside the wall (the other two are notches
    // at the workspace's corner); either one is a plane the centroid must cross.
    for (double z : {0.0, 6.0})
      EXPECT_LT(planeBound(o, z, {0, 0}, {4, 4}, s), r_in) << "wall at z = " << z;
    // Sanity: the bound is not vacuous, the opening's middle is free.
    EXPECT_NEAR(o.clearance({2.5, 1.5, 0.0}), 0.5, 1e-9);
  }
  {
    geometry::ObstacleSet o;
    o.add(geometry::loadMesh(kEnvs + "ZTunnel_env.obj", geometry::MeshRole::Obstacle));
    o.finalize(0.2, 0.4);
    // Through the upper shaft (z 0.5..5.5) and the lower one (z -5.5..-0.5); the workspace of
    // tunnel.yaml is x [-4, 3], y [-3.75, 3.25].
    for (double z : {3.0, -3.0})
      EXPECT_LT(planeBound(o, z, {-4, -3.75}, {3, 3.25}, s), r_in) << "shaft plane z = " << z;
    EXPECT_NEAR(o.clearance({-2.5, 1.75, 3.0}), 0.5, 1e-9);
  }
}
