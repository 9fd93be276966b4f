// robot.material.model: membrane through the real binary: Ball in Cup reaches its goal with the
// membrane triangles carrying the stretch, checked from the written files
// (support/GoalRunChecks.h), with the stretch modulus resolved from the springs' (2 k_edge /
// sqrt(3)); and the combinations it cannot take are bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support/Commands.h"
#include "support/GoalRunChecks.h"

namespace fs = std::filesystem;
using namespace softpath::test_support;

namespace {

const std::string kBallInCup = std::string(SOFTPATH_SOURCE_DIR) + "/experiments/ball_in_cup.yaml";

}  // namespace

TEST(Material, BallInCupReachesTheGoalWithTheMembraneModel) {
  const fs::path out = scratch("material_membrane");
  ASSERT_EQ(runSoftpath("run " + kBallInCup + " --out " + out.string() +
                        " --quiet --set robot.material.model=membrane"),
            0);
  // The paper's Ball in Cup bound on edge chords (docs/contact.md), as for the spring model.
  const nlohmann::json r = checkReachedGoal(out, {320, 504, false, 1.0, 4.5});
  EXPECT_EQ(r["config"]["robot"]["material"]["model"], "membrane");
  const double k_edge = r["resolved"]["edge_stiffness"];
  EXPECT_NEAR(r["resolved"]["stretch_modulus"].get<double>(), 2 * k_edge / std::sqrt(3.0),
              1e-9 * k_edge);
  EXPECT_LT(r["physics"]["max_volume_error"].get<double>(), 0.1);
  fs::remove_all(out);
}

TEST(Material, TheMembraneModelRefusesWhatItCannotTake) {
  struct Bad {
    std::string set, expect;
  };
  for (const Bad& b : {Bad{"robot.material.poisson=0.5", "robot.material.poisson"},
                       Bad{"simulation.integrator=explicit", "implicit integrator"},
                       Bad{"simulation.refactor=never", "refactor: never"}}) {
    const fs::path out = scratch("material_bad");
    const CommandOutput c =
        runCommand(std::string(SOFTPATH_BINARY) + " run " + kBallInCup + " --quiet --out " +
                   out.string() + " --set robot.material.model=membrane --set " + b.set + " 2>&1");
    EXPECT_EQ(c.code, 2) << b.set << ": " << c.text;
    EXPECT_NE(c.text.find(b.expect), std::string::npos) << c.text;
    EXPECT_FALSE(fs::exists(out / "result.json"));
  }
}
