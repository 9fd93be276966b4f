// One set of defaults for scenes no config was tuned for: the adaptive drive carries the Tunnel's
// capsule round its corners where the fixed drive breaks the strain limit, and a robot whose
// first path runs into an opening it cannot pass goes back to the state it had at the start,
// prunes the opening and reaches the goal the long way round. Through the real binary, each
// checked from the written files (support/GoalRunChecks.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>

#include "support/GoalRunChecks.h"

namespace fs = std::filesystem;
using namespace softpath::test_support;

namespace {

std::string config(const std::string& name) {
  return std::string(SOFTPATH_SOURCE_DIR) + "/experiments/" + name + ".yaml";
}

// A wall across x = 0 with a 0.7 x 0.7 hole on the straight line from start to goal, and a gap 3
// wide at its end (y > 3): a ball of radius 0.8 cannot squeeze through the hole within its
// limits, and passes the gap rigidly.
const char* kHoleOrGap = R"(name: hole_or_gap
workspace: {min: [-4, -5, -3], max: [4, 6, 3]}
obstacles:
  - box: {min: [-0.25, -5, -3], max: [0.25, 3, -0.35]}
  - box: {min: [-0.25, -5, 0.35], max: [0.25, 3, 3]}
  - box: {min: [-0.25, -5, -0.4], max: [0.25, -0.35, 0.4]}
  - box: {min: [-0.25, 0.35, -0.4], max: [0.25, 3, 0.4]}
robot:
  shape:
    icosphere: {radius: 0.8, subdivisions: 2}
  start: [-2.5, 0, 0]
  goal: [2.5, 0, 0]
output:
  frames_every: 20
)";

}  // namespace

TEST(Generality, TheTunnelNeedsTheAdaptiveDriveAtTheDefaultGain) {
  const fs::path fixed = scratch("tunnel_fixed_drive");
  EXPECT_EQ(runSoftpath("run " + config("tunnel") + " --out " + fixed.string() +
                        " --set simulation.adaptive_drive=false --set output.frames_every=200"),
            1);
  const nlohmann::json f = readJson(fixed / "result.json");
  EXPECT_EQ(f["stopped"], "no_path");
  EXPECT_NE(f["path"]["prune_reasons"].dump().find("max_strain"), std::string::npos)
      << f["path"]["prune_reasons"];
  fs::remove_all(fixed);

  const fs::path adaptive = scratch("tunnel_adaptive_drive");
  ASSERT_EQ(runSoftpath("run " + config("tunnel") + " --out " + adaptive.string() +
                        " --set output.frames_every=200"),
            0);
  const nlohmann::json r =
      checkReachedGoal(adaptive, {720, 108, true, 1.0, 12.0});  // as the Tunnel
  EXPECT_EQ(r["path"]["replans"], 0);
  fs::remove_all(adaptive);
}

TEST(Generality, TheRobotTakesTheWayItFitsWithoutAFailedLink) {
  // The squeeze term of the link weights (roadmap.squeeze_weight) charges the hole for the
  // squeezing it asks of the ball: the first path already goes round the plate.
  const fs::path dir = scratch("hole_or_gap_defaults");
  fs::create_directories(dir);
  std::ofstream(dir / "hole_or_gap.yaml") << kHoleOrGap;
  const fs::path out = dir / "out";
  ASSERT_EQ(runSoftpath("run " + (dir / "hole_or_gap.yaml").string() + " --out " + out.string()),
            0);
  const nlohmann::json r = checkReachedGoal(out, {320, -1, false});
  EXPECT_EQ(r["path"]["replans"], 0);
  EXPECT_EQ(r["path"]["pruned_links"], 0);
  EXPECT_LT(r["physics"]["max_strain"].get<double>(), 0.05);
  double max_y = -1e9;
  for (const auto& m : r["path"]["milestones"]) max_y = std::max(max_y, m[1].get<double>());
  EXPECT_GT(max_y, 3.0);
  fs::remove_all(dir);
}

TEST(Generality, AFailedFirstLinkIsBackedOutOfAndTheGoalReachedAnotherWay) {
  const fs::path dir = scratch("hole_or_gap");
  fs::create_directories(dir);
  std::ofstream(dir / "hole_or_gap.yaml") << kHoleOrGap;
  const fs::path out = dir / "out";
  // Plain link lengths, so that the first path is the straight one through the hole.
  ASSERT_EQ(runSoftpath("run " + (dir / "hole_or_gap.yaml").string() + " --out " + out.string() +
                        " --set roadmap.squeeze_weight=0"),
            0);
  // Obstacle edges pressed into the skin at the hole: 1.35 tolerances deep.
  const nlohmann::json r = checkReachedGoal(out, {320, -1, false, 1.0, 2.0});
  const auto& path = r["path"];
  EXPECT_GE(path["restores"].get<int>(), 1);
  EXPECT_GE(path["replans"].get<int>(), 1);
  // The first path was the straight one through the hole: its first link, out of the start, failed.
  const std::string start = std::to_string(readJson(out / "roadmap.json")["start"].get<int>());
  const std::string first_prune = path["prune_reasons"][0];
  EXPECT_EQ(first_prune.rfind(start + "-", 0), 0u) << first_prune;
  // The path followed in the end goes round the wall's end, through the gap.
  double max_y = -1e9;
  for (const auto& m : path["milestones"]) max_y = std::max(max_y, m[1].get<double>());
  EXPECT_GT(max_y, 3.0);
  fs::remove_all(dir);
}

TEST(Generality, ThePaperScenariosSetNoControllerKey) {
  for (const char* name : {"ball_in_cup", "many_spheres", "walls_with_holes", "tunnel"}) {
    std::ifstream in(config(name));
    ASSERT_TRUE(in) << name;
    for (std::string line; std::getline(in, line);) {
      std::string key = line.substr(0, std::min(line.find(':'), line.find('#')));
      key.erase(0, key.find_first_not_of(" -"));
      for (const char* controller :
           {"dt", "path_gain", "path_damping", "lookahead", "stall_time", "goal_tolerance",
            "adaptive_drive", "gentle_retries", "prune_radius", "roadmap"})
        EXPECT_NE(key, controller) << name << ".yaml sets " << line;
    }
  }
}
