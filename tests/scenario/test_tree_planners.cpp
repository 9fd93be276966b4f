// The tree planners (roadmap.planner: rrt, rrt_connect, rrt_star, bit_star) through the real
// binary: each guides the robot to the goal of Ball in Cup, from its own start and from one
// beside the cup (where the tree must go over the rim), and of the corpus scene
// narrow_passages/plate_hole; and experiments/tree_regrowth.yaml, whose first tree runs into a
// hole the ball cannot pass, reaches the goal through a tree regrown after the prune. Each run
// is checked from its written files (support/GoalRunChecks.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "support/GoalRunChecks.h"

namespace fs = std::filesystem;
using namespace softpath::test_support;

namespace {

std::string config(const std::string& name) {
  return std::string(SOFTPATH_SOURCE_DIR) + "/experiments/" + name + ".yaml";
}

class EveryTreePlanner : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryTreePlanner, GuidesTheBallIntoTheCup) {
  for (const std::string start : {"", " --set robot.start=[3,-3,1]"}) {
    SCOPED_TRACE(start);
    const fs::path out = scratch("tree_bic_" + GetParam());
    ASSERT_EQ(
        runSoftpath("run " + config("ball_in_cup") + " --out " + out.string() +
                    " --set output.frames_every=20 --set roadmap.planner=" + GetParam() + start),
        0);
    // The edge-chord bound of the paper scenario's own test.
    const nlohmann::json r = checkReachedGoal(out, {320, 504, true, 1.0, 4.5});
    EXPECT_EQ(r["config"]["roadmap"]["planner"], GetParam());
    EXPECT_TRUE(r["roadmap"]["connected"].get<bool>());
    fs::remove_all(out);
  }
}

TEST_P(EveryTreePlanner, GuidesTheBallThroughThePlateHole) {
  const fs::path out = scratch("tree_plate_" + GetParam());
  ASSERT_EQ(runSoftpath("run " + config("narrow_passages/plate_hole") + " --out " + out.string() +
                        " --set output.frames_every=40 --set roadmap.planner=" + GetParam()),
            0);
  // Edge chords across the plate's sharp rim: 2.1 contact tolerances deep for the trees (seed 1),
  // 1.65 for PRM (seeds 1-3); the scene has no test of its own to state it.
  const nlohmann::json r = checkReachedGoal(out, {320, -1, true, 1.0, 2.5});
  // Through the hole (x in [1.5, 2.5], y in [-2.5, -1.5]): the path crosses the plate there.
  const auto& ms = r["path"]["milestones"];
  bool crossed_in_hole = false;
  for (std::size_t k = 0; k + 1 < ms.size(); ++k) {
    const double z0 = ms[k][2], z1 = ms[k + 1][2];
    if (z0 * z1 >= 0) continue;
    const double t = z0 / (z0 - z1);
    const double x =
        ms[k][0].get<double>() + t * (ms[k + 1][0].get<double>() - ms[k][0].get<double>());
    const double y =
        ms[k][1].get<double>() + t * (ms[k + 1][1].get<double>() - ms[k][1].get<double>());
    crossed_in_hole = crossed_in_hole || (x > 1.5 && x < 2.5 && y > -2.5 && y < -1.5);
  }
  EXPECT_TRUE(crossed_in_hole) << ms;
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Trees, EveryTreePlanner,
                         ::testing::Values("rrt", "rrt_connect", "rrt_star", "bit_star"));

TEST(TreeRegrowth, AfterThePrunedHoleANewTreeReachesTheGoalThroughTheGap) {
  const fs::path out = scratch("tree_regrowth");
  ASSERT_EQ(runSoftpath("run " + config("tree_regrowth") + " --out " + out.string()), 0);
  // Obstacle edges pressed into the skin at the hole, as with the PRM's failed first link.
  const nlohmann::json r = checkReachedGoal(out, {320, -1, false, 1.0, 2.0});
  const auto& path = r["path"];
  EXPECT_EQ(r["config"]["roadmap"]["planner"], "bit_star");
  EXPECT_GE(path["regrowths"].get<int>(), 1);
  EXPECT_GE(path["replans"].get<int>(), 1);
  // The first tree's path went into the hole: its first link, out of the start, failed there.
  const std::string start = std::to_string(readJson(out / "roadmap.json")["start"].get<int>());
  const std::string first_prune = path["prune_reasons"][0];
  EXPECT_EQ(first_prune.rfind(start + "-", 0), 0u) << first_prune;
  // The regrown tree has milestones of its own, and the path followed goes round the wall's end.
  EXPECT_GT(r["roadmap"]["milestones"].get<int>(), 2);
  double max_y = -1e9;
  for (const auto& m : path["milestones"]) max_y = std::max(max_y, m[1].get<double>());
  EXPECT_GT(max_y, 3.0);
  fs::remove_all(out);
}

TEST(TreeRegrowth, ThePrmFamilyDoesNotRegrow) {
  // The same scene on plain link lengths with PRM: a failed link is pruned and the roadmap's
  // other links lead round; nothing is grown.
  const fs::path out = scratch("tree_regrowth_prm");
  ASSERT_EQ(runSoftpath("run " + config("tree_regrowth") + " --out " + out.string() +
                        " --set roadmap.planner=prm --set roadmap.squeeze_weight=0"),
            0);
  const nlohmann::json r = checkReachedGoal(out, {320, -1, false, 1.0, 2.0});
  EXPECT_GE(r["path"]["replans"].get<int>(), 1);
  EXPECT_EQ(r["path"]["regrowths"], 0);
  fs::remove_all(out);
}

}  // namespace
