// experiments/moving_gate.yaml through the real binary, checked from its written files alone: the
// ball reaches the goal (with the static wall's frame checks of support/GoalRunChecks.h); in
// every frame no robot node is inside the sliding door at that frame's time (the door's rest
// mesh moving_4.obj placed by the frame's pose in moving_obstacles.json, tested by winding
// number); the ball crosses the door's plane only while the opening is clear, after waiting for
// it.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "support/GoalRunChecks.h"

namespace fs = std::filesystem;
using namespace softpath::test_support;

namespace {

using Vec = std::array<double, 3>;

// q^-1 (x - T) for the unit quaternion q = [w, x, y, z]: a world point in the door's rest frame.
Vec toRest(const nlohmann::json& pose, const Vec& x) {
  const auto q = pose["rotation"].get<std::vector<double>>();
  const auto t = pose["translation"].get<std::vector<double>>();
  const double w = q[0], u[3] = {-q[1], -q[2], -q[3]};  // the conjugate turns back
  const double p[3] = {x[0] - t[0], x[1] - t[1], x[2] - t[2]};
  // v' = v + 2 w (u x v) + 2 u x (u x v)
  const double c[3] = {u[1] * p[2] - u[2] * p[1], u[2] * p[0] - u[0] * p[2],
                       u[0] * p[1] - u[1] * p[0]};
  const double cc[3] = {u[1] * c[2] - u[2] * c[1], u[2] * c[0] - u[0] * c[2],
                        u[0] * c[1] - u[1] * c[0]};
  return {p[0] + 2 * (w * c[0] + cc[0]), p[1] + 2 * (w * c[1] + cc[1]),
          p[2] + 2 * (w * c[2] + cc[2])};
}

int stepOf(const fs::path& frame) {  // frame_NNNNNN.obj
  return std::stoi(frame.stem().string().substr(6));
}

}  // namespace

TEST(MovingGate, WaitsForTheDoorAndNeverEntersIt) {
  const fs::path out = scratch("moving_gate");
  ASSERT_EQ(runSoftpath("run " + std::string(SOFTPATH_SOURCE_DIR) +
                        "/experiments/moving_gate.yaml --out " + out.string()),
            0);
  const nlohmann::json r = checkReachedGoal(out);
  EXPECT_GE(r["moving_obstacles"]["waits"].get<int>(), 1);

  const nlohmann::json motion = readJson(out / "moving_obstacles.json");
  ASSERT_EQ(motion["obstacles"].size(), 1u);
  EXPECT_EQ(motion["obstacles"][0]["index"], 4);
  const Mesh door = readObj(out / motion["obstacles"][0]["mesh"].get<std::string>());
  ASSERT_EQ(door.f.size(), 12u);
  std::map<int, nlohmann::json> pose_at;  // step -> the door's pose
  for (const auto& f : motion["frames"]) pose_at[f["step"].get<int>()] = f["poses"][0];
  // The opening is y, z in [-1, 1]; the door covers it unless it slid by 2.3 or more.
  auto open = [&](int step) { return pose_at.at(step)["translation"][1].get<double>() >= 2.3; };
  const double door_plane = -0.475, tolerance = r["resolved"]["contact_tolerance"];

  const std::vector<fs::path> frames = frameFiles(out);
  int crossings = 0, previous = -1;
  double previous_x = 0;
  for (const fs::path& f : frames) {
    const int step = stepOf(f);
    ASSERT_TRUE(pose_at.count(step)) << f.filename() << " has no pose";
    const Mesh robot = readObj(f);
    double deepest = 0;
    for (const Vec& x : robot.v)
      deepest = std::max(deepest, penetrationDepth(door, toRest(pose_at.at(step), x)));
    EXPECT_LE(deepest, tolerance) << f.filename() << ": a node inside the door";
    const double x = centroid(robot)[0];
    if (previous >= 0 && (previous_x < door_plane) != (x < door_plane)) {
      ++crossings;
      EXPECT_TRUE(open(previous) && open(step))
          << "crossed the door plane between steps " << previous << " and " << step
          << " with the door not clear of the opening";
    }
    previous = step;
    previous_x = x;
  }
  EXPECT_EQ(crossings, 1);
  fs::remove_all(out);
}
