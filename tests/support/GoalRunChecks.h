#pragma once
// The checks of a run that should have reached its goal, from its output directory alone: the
// goal reached, contact in both directions in every frame (support/FrameCheck.h: no robot node
// inside an obstacle, no obstacle vertex inside the robot and no edge chord inside the other
// surface deeper than the contact tolerance, by winding numbers and distances to scene.obj, no
// code shared with the simulator), the robot's limits held, and the first and last frames at the
// start and the goal.
#include <gtest/gtest.h>

#include "support/FrameCheck.h"
#include "support/RunOutput.h"

namespace softpath::test_support {

struct GoalRunExpectations {
  int robot_triangles = -1, obstacle_triangles = -1;  // -1: not checked
  // The simulator's own deepest penetration (obstacle features into the skin included) within
  // the contact tolerance too; the frame check covers the nodes either way.
  bool features_within_tolerance = true;
  // How deep obstacle vertices inside the robot, and edge chords inside the other surface, may
  // be, in contact tolerances (robot nodes: always one tolerance). Where a scenario is not there
  // yet its test states its measured bound (docs/contact.md), so that it cannot get worse unseen.
  double vertex_tolerances = 1.0;
  double edge_tolerances = 1.0;
};

inline nlohmann::json checkReachedGoal(const std::filesystem::path& out,
                                       const GoalRunExpectations& expect = {}) {
  const nlohmann::json r = readJson(out / "result.json");
  EXPECT_TRUE(r["success"].get<bool>()) << r["stopped"] << " " << r["path"]["prune_reasons"];
  EXPECT_EQ(r["stopped"], "goal");
  if (expect.robot_triangles >= 0) {
    EXPECT_EQ(r["robot_triangles"], expect.robot_triangles);
  }
  if (expect.obstacle_triangles >= 0) {
    EXPECT_EQ(r["obstacle_triangles"], expect.obstacle_triangles);
  }
  const double tolerance = r["resolved"]["contact_tolerance"];
  if (expect.features_within_tolerance) {
    EXPECT_LE(r["physics"]["max_penetration"].get<double>(), tolerance);
  }
  const auto& limits = r["config"]["robot"]["limits"];
  EXPECT_LE(r["physics"]["max_strain"].get<double>(), limits["max_strain"].get<double>());
  EXPECT_LE(r["physics"]["max_pressure_change"].get<double>(),
            limits["max_pressure_change"].get<double>());

  const std::vector<std::filesystem::path> frames = frameFiles(out);
  EXPECT_GE(frames.size(), 3u);
  if (frames.empty()) return r;
  const Mesh first = readObj(frames.front());
  const SceneIndex scene(readObj(out / "scene.obj"), meanEdgeLength(first, uniqueEdges(first)));
  const double vertex_limit = expect.vertex_tolerances * tolerance;
  const double edge_limit = expect.edge_tolerances * tolerance;
  for (const auto& f : frames) {
    const FrameContacts c = checkFrame(scene, readObj(f), tolerance);
    EXPECT_LE(c.node_depth, tolerance)
        << f.filename() << ": " << c.nodes_over << " nodes inside an obstacle";
    EXPECT_LE(c.obstacle_vertex_depth, vertex_limit)
        << f.filename() << ": " << c.obstacle_vertices_over
        << " obstacle vertices inside the robot";
    EXPECT_LE(c.robot_edge_depth, edge_limit)
        << f.filename() << ": " << c.robot_edges_over << " robot edges through obstacle faces";
    EXPECT_LE(c.obstacle_edge_depth, edge_limit)
        << f.filename() << ": " << c.obstacle_edges_over << " obstacle edges through robot faces";
  }
  const auto start = r["config"]["robot"]["start"].get<std::vector<double>>();
  const auto goal = r["config"]["robot"]["goal"].get<std::vector<double>>();
  EXPECT_LT(distance(centroid(readObj(frames.front())), start), 1e-6);
  EXPECT_LT(distance(centroid(readObj(frames.back())), goal),
            1.5 * r["resolved"]["goal_tolerance"].get<double>());
  return r;
}

}  // namespace softpath::test_support
