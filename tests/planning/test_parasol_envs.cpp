// The Parasol benchmark environments as users bring them: several closed parts in one file that
// touch or overlap (non-manifold where they meet) load, answer inside tests correctly, and give
// a roadmap that connects the benchmark's own query without crossing any wall.
#include <gtest/gtest.h>

#include "geometry/MeshIO.h"
#include "geometry/ObstacleSet.h"
#include "planning/RoadmapBuilder.h"

using namespace softpath;

namespace {
const std::string kEnvs = std::string(SOFTPATH_SOURCE_DIR) + "/experiments/envs/";
}

TEST(ParasolEnvs, SerialWallsLoadAsClosedTouchingParts) {
  geometry::MeshLoadReport report;
  const core::TriangleMesh m = geometry::loadMesh(kEnvs + "SerialWalls_env.obj", geometry::MeshRole::Obstacle, &report);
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
  EXPECT_TRUE(o.segmentCollides({1.5, 2.0, -2.5}, {1.5, 2.0, 12.0}));   // straight up hits the walls
  EXPECT_FALSE(o.segmentCollides({2.5, 1.5, -1.0}, {2.5, 1.5, 1.0}));  // through the first opening

  planning::Roadmap roadmap;
  core::WorkspaceConfig ws;
  ws.min = {0, 0, -4.7};
  ws.max = {4, 4, 13.7};
  core::RoadmapConfig cfg;
  const auto query = planning::RoadmapBuilder::create("prm")->build(o, ws, cfg, {1.5, 2.0, -2.5}, {1.5, 2.0, 12.0}, 1, roadmap);
  ASSERT_TRUE(query.connected);
  const std::vector<int> path = roadmap.shortestPath(query.start, query.goal);
  ASSERT_GE(path.size(), 5u);  // at least one milestone per opening
  for (std::size_t k = 1; k < path.size(); ++k)
    EXPECT_FALSE(o.segmentCollides(roadmap.milestone(path[k - 1]).position, roadmap.milestone(path[k]).position));
}

TEST(ParasolEnvs, TunnelsLoadAndAreClosed) {
  for (const std::string name : {"ZTunnel_env.obj", "STunnel_env.obj"}) {
    geometry::MeshLoadReport report;
    const core::TriangleMesh m = geometry::loadMesh(kEnvs + name, geometry::MeshRole::Obstacle, &report);
    EXPECT_TRUE(report.closed) << name;
    geometry::ObstacleSet o;
    o.add(m);
    o.finalize(0.2, 0.4);
    EXPECT_TRUE(o.closed()) << name;
    EXPECT_TRUE(o.isInside({2.5, 1.8, 0.0})) << name;  // in the block, away from the passage
    EXPECT_FALSE(o.isInside({0.0, 0.0, 8.0})) << name;  // above the block, where the query starts
  }
}
