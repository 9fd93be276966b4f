// Scenario tests: the real `softpath` binary on whole experiments, its output read back and
// checked independently of the simulator's own numbers.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "support/Commands.h"
#include "support/RunOutput.h"

namespace fs = std::filesystem;

using namespace softpath::test_support;

namespace {

const std::string kBallInCup = std::string(SOFTPATH_SOURCE_DIR) + "/experiments/ball_in_cup.yaml";

// Checks a finished Ball in Cup output directory from its files alone.
void checkBallInCup(const fs::path& out) {
  const nlohmann::json r = readJson(out / "result.json");
  EXPECT_TRUE(r["success"].get<bool>());
  EXPECT_EQ(r["stopped"], "goal");
  EXPECT_EQ(r["robot_triangles"], 320);
  EXPECT_EQ(r["obstacle_triangles"], 504);
  const double tolerance = r["resolved"]["contact_tolerance"];
  EXPECT_LE(r["physics"]["max_penetration"].get<double>(), tolerance);
  EXPECT_LE(r["physics"]["max_pressure_change"].get<double>(),
            r["config"]["robot"]["limits"]["max_pressure_change"].get<double>());
  EXPECT_LE(r["physics"]["max_strain"].get<double>(),
            r["config"]["robot"]["limits"]["max_strain"].get<double>());
  // The ball deforms at the rim: in free flight its strain is zero to round-off.
  EXPECT_GT(r["physics"]["max_strain"].get<double>(), 0.1);

  const Mesh cup = readObj(out / "scene.obj");
  std::vector<fs::path> frames;
  for (const auto& e : fs::directory_iterator(out / "frames")) frames.push_back(e.path());
  std::sort(frames.begin(), frames.end());
  ASSERT_GE(frames.size(), 3u);
  const int steps = r["timing"]["steps"];
  EXPECT_EQ(frames.front().filename(), "frame_000000.obj");
  char last[32];
  std::snprintf(last, sizeof last, "frame_%06d.obj", steps);
  EXPECT_EQ(frames.back().filename(), last);
  const Mesh rest = readObj(out / "rest.obj");
  for (const auto& f : frames) {
    const Mesh m = readObj(f);
    ASSERT_EQ(m.v.size(), rest.v.size());
    for (std::size_t i = 0; i < m.v.size(); ++i)
      ASSERT_LE(penetrationDepth(cup, m.v[i]), tolerance)
          << f.filename() << " node " << i << " is inside the cup";
  }
  // First frame at the start, last one at the goal (vertex centroids: the lumped masses of an
  // icosphere are nearly uniform, so allow a little more than the goal tolerance).
  const auto start = r["config"]["robot"]["start"].get<std::vector<double>>();
  const auto goal = r["config"]["robot"]["goal"].get<std::vector<double>>();
  EXPECT_LT(distance(centroid(readObj(frames.front())), start), 1e-6);
  EXPECT_LT(distance(centroid(readObj(frames.back())), goal),
            1.5 * r["resolved"]["goal_tolerance"].get<double>());
}

}  // namespace

TEST(Scenario, BallInCupReachesTheGoalWithImplicitEulerOnCholmod) {
  const fs::path out = scratch("bic_implicit");
  ASSERT_EQ(runSoftpath("run " + kBallInCup + " --out " + out.string()), 0);
  checkBallInCup(out);
  const nlohmann::json r = readJson(out / "result.json");
  EXPECT_EQ(r["config"]["simulation"]["integrator"], "implicit_euler");
  EXPECT_EQ(r["config"]["simulation"]["linear_solver"], "cholmod");
  // The log has one row per step (and the initial state).
  std::ifstream log(out / "log.csv");
  int rows = -1;
  for (std::string line; std::getline(log, line);) ++rows;
  EXPECT_EQ(rows, r["timing"]["steps"].get<int>() + 1);
  fs::remove_all(out);
}

TEST(Scenario, BallInCupReachesTheGoalWithTheExplicitIntegrator) {
  const fs::path out = scratch("bic_explicit");
  ASSERT_EQ(runSoftpath("run " + kBallInCup + " --out " + out.string() +
                        " --set simulation.integrator=explicit --set simulation.dt=0.001 --set "
                        "output.frames_every=25"),
            0);
  checkBallInCup(out);
  fs::remove_all(out);
}

TEST(Scenario, BallInCupReachesTheGoalFactorisingOnceWithRefactorNever) {
  const fs::path out = scratch("bic_never");
  ASSERT_EQ(runSoftpath("run " + kBallInCup + " --out " + out.string() +
                        " --set simulation.refactor=never --set output.frames_every=25"),
            0);
  checkBallInCup(out);
  const nlohmann::json r = readJson(out / "result.json");
  EXPECT_EQ(r["config"]["simulation"]["refactor"], "never");
  // One factorisation for the whole run, and chord iterations on every step that moves.
  EXPECT_EQ(r["timing"]["factorizations"].get<int>(), 1);
  EXPECT_GT(r["timing"]["solver_iterations"].get<int>(), r["timing"]["steps"].get<int>());
  fs::remove_all(out);
}

// contact.penalty: nodes near the cup, and the rim's feature points near the ball's faces, are
// held on their contact planes during the next step, so the constant-matrix solve spreads the
// rim's push over the ball. At eight times the default step it passes the rim without a replan
// and without entering the cup (without the planes it ends as no_path from four times the step).
TEST(Scenario, BallInCupPassesTheRimAtEightTimesTheStepWithContactPlanes) {
  const fs::path out = scratch("bic_penalty");
  ASSERT_EQ(runSoftpath(
                "run " + kBallInCup + " --out " + out.string() +
                " --set simulation.refactor=never --set simulation.dt=0.02 --set contact.penalty=10"
                " --set output.frames_every=2"),
            0);
  checkBallInCup(out);
  const nlohmann::json r = readJson(out / "result.json");
  EXPECT_EQ(r["path"]["replans"], 0);
  EXPECT_EQ(r["config"]["contact"]["penalty"], 10.0);
  EXPECT_LT(r["timing"]["steps"].get<int>(), 40);
  fs::remove_all(out);
}

TEST(Scenario, BallInCupReachesTheGoalWithCvodeOnCholmod) {
  const fs::path out = scratch("bic_cvode_cholmod");
  ASSERT_EQ(runSoftpath("run " + kBallInCup + " --out " + out.string() +
                        " --set simulation.integrator=cvode --set simulation.linear_solver=cholmod"
                        " --set output.frames_every=50"),
            0);
  checkBallInCup(out);
  const nlohmann::json r = readJson(out / "result.json");
  EXPECT_EQ(r["config"]["simulation"]["integrator"], "cvode");
  EXPECT_EQ(r["config"]["simulation"]["atol"], "auto");
  EXPECT_NEAR(r["resolved"]["atol"].get<double>(), 1e-4 * r["resolved"]["radius"].get<double>(),
              1e-12);
  fs::remove_all(out);
}

TEST(Scenario, BallInCupReachesTheGoalWithCvodeOnKlu) {
  const fs::path out = scratch("bic_cvode_klu");
  ASSERT_EQ(runSoftpath("run " + kBallInCup + " --out " + out.string() +
                        " --set simulation.integrator=cvode --set simulation.linear_solver=klu"
                        " --set output.frames_every=50"),
            0);
  checkBallInCup(out);
  fs::remove_all(out);
}

TEST(Scenario, BallInCupReachesTheGoalWithGlobalVolumePreservation) {
  // Held within 1% of its volume the ball must stretch its skin more to pass the rim than the gas
  // lets it (local_pressure gives 5% and a peak strain of 0.3): the peak, when it snaps through,
  // falls between 0.44 and 0.55 depending on perturbations of 1e-3 in its approach, so the strain
  // limit is raised to 0.6 here rather than leave the test to chance.
  const fs::path out = scratch("bic_global");
  ASSERT_EQ(runSoftpath("run " + kBallInCup + " --out " + out.string() +
                        " --set volume.method=global_nlopt --set volume.tolerance=0.01 --set "
                        "robot.limits.max_strain=0.6"),
            0);
  checkBallInCup(out);
  const nlohmann::json r = readJson(out / "result.json");
  EXPECT_EQ(r["config"]["volume"]["method"], "global_nlopt");
  EXPECT_GT(r["timing"]["volume_iterations"].get<long>(), 0);  // the projection did run
  EXPECT_LE(r["physics"]["max_volume_error"].get<double>(), 0.01);
  // CGAL's exact volume of the written frames agrees: the band holds on the real surface.
  const double exact = r["physics"]["max_volume_error_exact"];
  EXPECT_GT(exact, 0.001);
  EXPECT_LE(exact, r["physics"]["max_volume_error"].get<double>() + 1e-9);
  fs::remove_all(out);
}

TEST(Scenario, SameSeedGivesTheSameResult) {
  const fs::path a = scratch("det_a"), b = scratch("det_b");
  ASSERT_EQ(
      runSoftpath("run " + kBallInCup + " --out " + a.string() + " --set output.frames_every=0"),
      0);
  ASSERT_EQ(
      runSoftpath("run " + kBallInCup + " --out " + b.string() + " --set output.frames_every=0"),
      0);
  nlohmann::json ra = readJson(a / "result.json"), rb = readJson(b / "result.json");
  ra.erase("timing"), rb.erase("timing");
  EXPECT_EQ(ra, rb);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Scenario, ScaledSceneBehavesTheSame) {
  // The whole scene and the robot three times larger and 27 times heavier, same config
  // otherwise: the auto defaults scale, so the run is the same in units of R.
  const fs::path a = scratch("scale1"), b = scratch("scale3");
  ASSERT_EQ(
      runSoftpath("run " + kBallInCup + " --out " + a.string() + " --set output.frames_every=0"),
      0);
  const std::string scaled =
      " --set workspace.min=[-12,-12,-3] --set workspace.max=[12,12,24]"
      " --set obstacles[0].cup.outer_radius=4.35 --set obstacles[0].cup.rim_radius=2.7"
      " --set obstacles[0].cup.cavity_radius=3.9 --set obstacles[0].cup.height=7.8 --set "
      "obstacles[0].cup.wall=0.45"
      " --set robot.shape.icosphere.radius=3 --set robot.start=[0,0,16.5] --set "
      "robot.goal=[0,0,3.6] --set robot.mass=27";
  ASSERT_EQ(runSoftpath("run " + kBallInCup + " --out " + b.string() +
                        " --set output.frames_every=0" + scaled),
            0);
  const nlohmann::json ra = readJson(a / "result.json"), rb = readJson(b / "result.json");
  EXPECT_NEAR(rb["timing"]["steps"].get<double>(), ra["timing"]["steps"].get<double>(), 2);
  EXPECT_NEAR(rb["physics"]["max_strain"].get<double>(), ra["physics"]["max_strain"].get<double>(),
              0.01);
  EXPECT_NEAR(rb["physics"]["max_volume_error"].get<double>(),
              ra["physics"]["max_volume_error"].get<double>(), 0.005);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Scenario, SealedGoalEndsAsNoPathWithExitCodeOne) {
  const fs::path out = scratch("sealed");
  ASSERT_EQ(runSoftpath("run " + std::string(SOFTPATH_SOURCE_DIR) +
                        "/tests/experiments/data/sealed_goal.yaml --out " + out.string()),
            1);
  const nlohmann::json r = readJson(out / "result.json");
  EXPECT_FALSE(r["success"].get<bool>());
  EXPECT_EQ(r["stopped"], "no_path");
  EXPECT_EQ(r["timing"]["steps"], 0);
  EXPECT_TRUE(fs::exists(out / "roadmap.json"));
  fs::remove_all(out);
}

TEST(Scenario, ARoadmapBudgetThatRunsOutEndsAsNoPathAndSaysWhereGrowthGot) {
  const fs::path out = scratch("sealed_budget");
  const CommandOutput run =
      runCommand(std::string(SOFTPATH_BINARY) + " run " + std::string(SOFTPATH_SOURCE_DIR) +
                 "/tests/experiments/data/sealed_goal.yaml --out " + out.string() +
                 " --quiet --set roadmap.max_milestones=100000000 --set roadmap.max_time_s=0.5");
  ASSERT_EQ(run.code, 1) << run.text;
  const nlohmann::json r = readJson(out / "result.json");
  EXPECT_EQ(r["stopped"], "no_path");
  const nlohmann::json& rm = r["roadmap"];
  EXPECT_FALSE(rm["connected"].get<bool>());
  EXPECT_TRUE(rm["budget_exhausted"].get<bool>());
  EXPECT_GE(r["timing"]["roadmap_s"].get<double>(), 0.5);
  EXPECT_GT(rm["milestones"].get<int>(), 300) << "grown past the file's max_milestones";
  EXPECT_EQ(rm["larger_component"], "start");
  EXPECT_GT(rm["start_component"].get<int>(), rm["goal_component"].get<int>());
  EXPECT_GE(rm["goal_component"].get<int>(), 1);
  EXPECT_EQ(r["config"]["roadmap"]["max_time_s"], 0.5);
  EXPECT_NE(run.text.find("roadmap not connected: roadmap.max_time_s ran out"), std::string::npos)
      << run.text;
  EXPECT_NE(run.text.find("the start's component has " +
                          std::to_string(rm["start_component"].get<int>())),
            std::string::npos)
      << run.text;
  fs::remove_all(out);
}

TEST(Scenario, BadInputExitsWithTwoAndNamesTheKey) {
  const fs::path out = scratch("bad");
  auto run = [&](const std::string& args) {
    const std::string cmd =
        std::string(SOFTPATH_BINARY) + " " + args + " > " + (out.string() + ".log") + " 2>&1";
    const int status = std::system(cmd.c_str());
    std::ifstream in(out.string() + ".log");
    std::stringstream ss;
    ss << in.rdbuf();
    return std::make_pair(WIFEXITED(status) ? WEXITSTATUS(status) : -1, ss.str());
  };
  auto [code, text] =
      run("run " + kBallInCup + " --out " + out.string() + " --set simulation.dt=-1");
  EXPECT_EQ(code, 2);
  EXPECT_NE(text.find("simulation.dt"), std::string::npos) << text;
  std::tie(code, text) =
      run("run " + kBallInCup + " --out " + out.string() + " --set robot.goal=[0,0,0.05]");
  EXPECT_EQ(code, 2);
  EXPECT_NE(text.find("robot.goal"), std::string::npos) << text;
  std::tie(code, text) = run("run /nonexistent/config.yaml");
  EXPECT_EQ(code, 2);
  EXPECT_NE(text.find("/nonexistent/config.yaml"), std::string::npos) << text;
  std::tie(code, text) = run("validate " + kBallInCup);
  EXPECT_EQ(code, 0);
  EXPECT_NE(text.find("504 triangles"), std::string::npos) << text;
  EXPECT_NE(text.find("320 triangles"), std::string::npos) << text;
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
}

TEST(Scenario, ExplicitDivergesAtFiveTimesTheStiffnessWhileImplicitReachesTheGoal) {
  // k = 1000 per unit mass at dt = 0.0025 is 2.5 times the explicit scheme's stability estimate
  // but below the bound beyond which the run is refused as bad input (at 2000 it is: exit 2).
  // The instability is reported as such, with the output up to the last good step.
  const std::string frames = " --set output.frames_every=5";
  const fs::path out = scratch("stiff_explicit");
  ASSERT_EQ(runSoftpath("run " + kBallInCup + " --out " + out.string() +
                        " --set simulation.integrator=explicit --set robot.springs.stiffness=1000" +
                        frames),
            1);
  const nlohmann::json r = readJson(out / "result.json");
  EXPECT_EQ(r["stopped"], "diverged");
  const int steps = r["timing"]["steps"];
  char last[32];
  std::snprintf(last, sizeof last, "frame_%06d.obj", steps);
  EXPECT_TRUE(fs::exists(out / "frames" / last));
  const Mesh frame = readObj(out / "frames" / last);
  for (const auto& v : frame.v)
    for (double x : v) ASSERT_TRUE(std::isfinite(x));
  EXPECT_NE(r["stop_reason"].get<std::string>().find("step " + std::to_string(steps + 1) + ":"),
            std::string::npos)
      << r["stop_reason"];
  // log.csv: row 0 (the start) and one row per good step.
  std::ifstream log(out / "log.csv");
  int lines = 0;
  for (std::string line; std::getline(log, line);) ++lines;
  EXPECT_EQ(lines, 1 + 1 + steps) << "header, start row and one row per step";
  fs::remove_all(out);

  const fs::path implicit = scratch("stiff_implicit");
  ASSERT_EQ(runSoftpath("run " + kBallInCup + " --out " + implicit.string() + frames +
                        " --set robot.springs.stiffness=2000"),
            0);
  EXPECT_EQ(readJson(implicit / "result.json")["stopped"], "goal");
  fs::remove_all(implicit);
}
