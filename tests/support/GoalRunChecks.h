#pragma once
// The checks of a run that should have reached its goal, from its output directory alone: the
// goal reached, every node of every frame outside every obstacle or inside by no more than the
// contact tolerance (winding numbers and distances to scene.obj, no code shared with the
// simulator), the robot's limits held, and the first and last frames at the start and the goal.
#include <gtest/gtest.h>

#include "support/RunOutput.h"

namespace softpath::test_support {

struct GoalRunExpectations {
  int robot_triangles = -1, obstacle_triangles = -1;  // -1: not checked
  // The simulator's own deepest penetration (obstacle features into the skin included) within
  // the contact tolerance too; the frame check covers the nodes either way.
  bool features_within_tolerance = true;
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

  const Mesh scene = readObj(out / "scene.obj");
  const std::vector<std::filesystem::path> frames = frameFiles(out);
  EXPECT_GE(frames.size(), 3u);
  for (const auto& f : frames) {
    const Mesh m = readObj(f);
    for (std::size_t i = 0; i < m.v.size(); ++i)
      EXPECT_LE(penetrationDepth(scene, m.v[i]), tolerance)
          << f.filename() << " node " << i << " is inside an obstacle";
  }
  if (frames.empty()) return r;
  const auto start = r["config"]["robot"]["start"].get<std::vector<double>>();
  const auto goal = r["config"]["robot"]["goal"].get<std::vector<double>>();
  EXPECT_LT(distance(centroid(readObj(frames.front())), start), 1e-6);
  EXPECT_LT(distance(centroid(readObj(frames.back())), goal),
            1.5 * r["resolved"]["goal_tolerance"].get<double>());
  return r;
}

}  // namespace softpath::test_support
