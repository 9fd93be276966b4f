// The paper's scenarios (section VI) run by the real `softpath` binary under their committed
// configs, which set no controller key, each checked from the written files
// (support/GoalRunChecks.h): the goal reached, every frame clean, the robot's limits held. Edges
// still cut into the other surface between vertices by more than the contact tolerance: each
// test bounds that by its scenario's deepest chord over every frame of seeds 1-10
// (docs/contact.md), rounded up.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "support/GoalRunChecks.h"

namespace fs = std::filesystem;
using namespace softpath::test_support;

namespace {

std::string config(const std::string& name) {
  return std::string(SOFTPATH_SOURCE_DIR) + "/experiments/" + name + ".yaml";
}

}  // namespace

TEST(PaperScenario, ManySpheresBallSqueezesAcrossTheScreenOfSpheres) {
  for (int seed : {1, 2}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const fs::path out = scratch("many_spheres_" + std::to_string(seed));
    ASSERT_EQ(runSoftpath("run " + config("many_spheres") + " --seed " + std::to_string(seed) +
                          " --out " + out.string() + " --set output.frames_every=20"),
              0);
    // Edge chords over the spheres, between their vertices: 1.6 tolerances.
    const nlohmann::json r = checkReachedGoal(out, {320, 3200, true, 1.0, 2.0});
    // It had to squeeze: no gap between the spheres is as wide as the ball.
    EXPECT_GT(r["physics"]["max_strain"].get<double>(), 0.05);
    fs::remove_all(out);
  }
}

// The 720-triangle capsule, 1.2 across, through four walls whose 1 x 1 openings it cannot pass
// rigidly (tests/planning/test_parasol_envs.cpp proves that): it has to squeeze through each one.
TEST(PaperScenario, WallsWithHolesCylinderSqueezesThroughEveryWall) {
  for (int seed : {1, 3}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const fs::path out = scratch("walls_with_holes_" + std::to_string(seed));
    ASSERT_EQ(runSoftpath("run " + config("walls_with_holes") + " --seed " + std::to_string(seed) +
                          " --out " + out.string() + " --set output.frames_every=100"),
              0);
    // Edge chords: 6.8 tolerances, where the capsule's edges cross the openings' rims.
    const nlohmann::json r = checkReachedGoal(out, {720, 216, true, 1.0, 8.0});
    EXPECT_GT(r["physics"]["max_strain"].get<double>(), 0.1);
    fs::remove_all(out);
  }
}

// The same capsule down the Z Tunnel's first shaft, along the slab and down the second shaft: the
// passage is 1 x 1, so it has to squeeze and bend round both corners.
TEST(PaperScenario, TunnelCylinderBendsRoundBothCorners) {
  const fs::path out = scratch("tunnel_1");
  ASSERT_EQ(runSoftpath("run " + config("tunnel") + " --seed 1 --out " + out.string() +
                        " --set output.frames_every=200"),
            0);
  // Edge chords: 10.9 tolerances, the capsule's edges cutting the corners of the bends.
  const nlohmann::json r = checkReachedGoal(out, {720, 108, true, 1.0, 12.0});
  EXPECT_GT(r["physics"]["max_strain"].get<double>(), 0.1);
  fs::remove_all(out);
}

// Ball in Cup under its config, then variants: without the path's shortcuts and centring the
// point-robot path enters the cup over the rim at a slant, and centring brings it through the
// middle; off-axis starts need the path centred too.
TEST(PaperScenario, BallInCupUnderItsConfigFromOffAxisStartsAndWithUnshortenedPaths) {
  const std::vector<std::string> variants = {
      "",
      "--set roadmap.shortcut=false",
      "--set robot.start=[2.5,1,5.5]",
      "--set robot.start=[3,-3,1]",
  };
  for (const std::string& v : variants) {
    SCOPED_TRACE(v);
    const fs::path out = scratch("bic_variant");
    ASSERT_EQ(runSoftpath("run " + config("ball_in_cup") + " --out " + out.string() +
                          " --set output.frames_every=20 " + v),
              0);
    // Edge chords at the rim: 2.9 tolerances over seeds 1-10, 3.6 from the start [2.5, 1, 5.5].
    checkReachedGoal(out, {320, 504, true, 1.0, 4.5});
    fs::remove_all(out);
  }
}
