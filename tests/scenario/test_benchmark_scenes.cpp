// A handful of the benchmark corpus's scenes (experiments/benchmark/, docs/benchmark.md), under
// their generated configs, which set no controller or roadmap key: the defaults must carry each
// robot to its goal with every frame clean (support/GoalRunChecks.h). The L duct's capsule and
// the clutter's capsule failed 7 and 6 of 10 seeds before the adaptive drive and the restore of
// the last valid milestone's state; the bug trap's ball starts inside the trap.
#include <gtest/gtest.h>

#include <string>

#include "support/GoalRunChecks.h"

namespace fs = std::filesystem;
using namespace softpath::test_support;

namespace {

// edge_tolerances: the scene's deepest edge chord, in contact tolerances, over every written frame
// of seeds 1-10 (docs/contact.md), rounded up; 1 where it is within the tolerance.
void runScene(const std::string& name, int seed, double edge_tolerances = 1.0) {
  SCOPED_TRACE(name + " seed " + std::to_string(seed));
  const std::string config =
      std::string(SOFTPATH_SOURCE_DIR) + "/experiments/benchmark/scenes/" + name + ".yaml";
  const fs::path out = scratch("bench_" + name + "_" + std::to_string(seed));
  ASSERT_EQ(
      runSoftpath("run " + config + " --seed " + std::to_string(seed) + " --out " + out.string()),
      0);
  // The simulator's own measure counts obstacle corners pressed into the skin (the clutter's box
  // corners reach several contact tolerances there); the frame check's obstacle vertices do not.
  checkReachedGoal(out, {-1, -1, false, 1.0, edge_tolerances});
  fs::remove_all(out);
}

}  // namespace

TEST(BenchmarkScene, CapsuleRoundTheLDuctsCorner) {
  for (int seed : {1, 2}) runScene("duct_l", seed, 10.0);  // edge chords at the corner: 9
}

TEST(BenchmarkScene, CapsuleThroughBoxClutter) { runScene("clutter", 1); }

TEST(BenchmarkScene, BallOutOfABugTrap) { runScene("bug_trap", 1); }

TEST(BenchmarkScene, PeanutDownAHelicalTube) { runScene("helix", 1); }

// The S Tunnel from COLLADA (experiments/stunnel_collada.yaml, read through Assimp) and from
// binary glTF with the robot from glTF (placed at robot.start whatever its node's translation):
// the same 56 obstacle and 500 robot triangles as the OBJ scene, and the robot down the tunnel,
// every node outside the tunnel; edge chords reach 8 contact tolerances into the other surface
// at the S bends (measured 0.044 against 0.0054; docs/contact.md), bounded at 10.
TEST(BenchmarkScene, EllipsoidDownTheSTunnelFromColladaAndGltf) {
  const std::string source = SOFTPATH_SOURCE_DIR;
  const std::string config = source + "/experiments/stunnel_collada.yaml";
  const fs::path dae = scratch("stunnel_collada");
  ASSERT_EQ(runSoftpath("run " + config + " --out " + dae.string()), 0);
  checkReachedGoal(dae, {500, 56, true, 1.0, 10.0});
  fs::remove_all(dae);
  const fs::path glb = scratch("stunnel_glb");
  ASSERT_EQ(runSoftpath("run " + config + " --out " + glb.string() +
                        " --set obstacles[0].mesh=" + source +
                        "/tests/geometry/data/STunnel_env.glb --set robot.shape.mesh=" + source +
                        "/tests/geometry/data/stunnel_ellipsoid_moved.gltf"),
            0);
  checkReachedGoal(glb, {500, 56, true, 1.0, 10.0});
  fs::remove_all(glb);
}
