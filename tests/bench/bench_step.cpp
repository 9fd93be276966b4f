// Cost of one path-query step of Ball in Cup and of its phases, with the ball squeezed in the
// rim (the expensive part of the run). Run: build/tests/softpath_bench; compare rows of one run
// as ratios (the machine is shared).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "experiments/ConfigLoader.h"
#include "experiments/Experiment.h"
#include "solvers/ContactResolver.h"
#include "solvers/Integrator.h"
#include "solvers/RobotDynamics.h"

using namespace softpath;

namespace {

struct SqueezedBall {
  experiments::PreparedExperiment e;
  std::unique_ptr<solvers::RobotDynamics> dyn;
  std::unique_ptr<solvers::ContactResolver> contact;
  Eigen::VectorXd X, V, external;

  explicit SqueezedBall(const std::vector<std::string>& sets = {}) {
    e = experiments::prepareExperiment(experiments::loadConfig(
        std::string(SOFTPATH_SOURCE_DIR) + "/experiments/ball_in_cup.yaml", sets));
    dyn =
        std::make_unique<solvers::RobotDynamics>(*e.robot, *e.gas, e.config.robot.springs.damping);
    contact = std::make_unique<solvers::ContactResolver>(e.obstacles, *e.robot,
                                                         e.resolved.contact_tolerance);
    // Drive the ball straight down into the rim: 120 steps of 0.0025 s put it in the squeeze.
    X = e.robot->restPositions();
    V = Eigen::VectorXd::Zero(X.size());
    external.resize(X.size());
    const double kp = e.config.simulation.path_gain, kd = e.resolved.path_damping;
    auto integ = solvers::Integrator::create("implicit_euler");
    for (int k = 0; k < 120; ++k) {
      const Eigen::Vector3d c = e.robot->centroid(X);
      Eigen::Vector3d vc = Eigen::Vector3d::Zero();
      for (int i = 0; i < e.robot->numNodes(); ++i)
        vc += e.robot->masses()[i] * V.segment<3>(3 * i);
      Eigen::Vector3d err = e.config.robot.goal - c;
      if (err.norm() > e.resolved.lookahead) err *= e.resolved.lookahead / err.norm();
      const Eigen::Vector3d a = kp * err - kd * vc / e.robot->totalMass();
      for (int i = 0; i < e.robot->numNodes(); ++i)
        external.segment<3>(3 * i) = e.robot->masses()[i] * a;
      const Eigen::VectorXd Xp = X;
      integ->step(*dyn, external, e.config.simulation.dt, X, V);
      contact->resolve(Xp, X, V);
    }
  }
};

SqueezedBall& ball() {
  static SqueezedBall b;
  return b;
}

void BM_IntegratorStep(benchmark::State& state, const char* integrator, const char* solver,
                       const char* refactor) {
  SqueezedBall& b = ball();
  auto integ = solvers::Integrator::create(
      integrator, {.linear_solver = solver,
                   .refactor = core::enumFromWord<core::RefactorPolicy>(refactor).value()});
  Eigen::VectorXd X = b.X, V = b.V;
  int factorisations = 0, steps = 0;
  for (auto _ : state) {
    // Restart from the squeezed state every 20 steps so each row measures the same regime.
    if (steps % 20 == 0) X = b.X, V = b.V;
    const auto s = integ->step(*b.dyn, b.external, b.e.config.simulation.dt, X, V);
    factorisations += s.refactored;
    ++steps;
  }
  state.counters["refactor_fraction"] = double(factorisations) / std::max(steps, 1);
}

void BM_ContactResolve(benchmark::State& state) {
  SqueezedBall& b = ball();
  auto integ = solvers::Integrator::create("implicit_euler");
  Eigen::VectorXd Xn = b.X, Vn = b.V;
  integ->step(*b.dyn, b.external, b.e.config.simulation.dt, Xn, Vn);
  for (auto _ : state) {
    Eigen::VectorXd X = Xn, V = Vn;
    benchmark::DoNotOptimize(b.contact->resolve(b.X, X, V));
  }
}

void BM_ProximityAllNodes(benchmark::State& state) {
  SqueezedBall& b = ball();
  const double margin = 2 * b.e.robot->longestRestEdge();
  for (auto _ : state)
    for (int i = 0; i < b.e.robot->numNodes(); ++i)
      benchmark::DoNotOptimize(b.e.obstacles.proximity(b.X.segment<3>(3 * i), margin));
}

void BM_SweptTestAllNodes(benchmark::State& state) {
  SqueezedBall& b = ball();
  const Eigen::VectorXd Xn = b.X + b.e.config.simulation.dt * b.V;
  for (auto _ : state)
    for (int i = 0; i < b.e.robot->numNodes(); ++i)
      benchmark::DoNotOptimize(
          b.e.obstacles.firstEntry(b.X.segment<3>(3 * i), Xn.segment<3>(3 * i)));
}

void BM_ForceEvaluation(benchmark::State& state) {
  SqueezedBall& b = ball();
  solvers::ForceEvaluation f;
  for (auto _ : state) b.dyn->evaluate(b.X, b.V, b.external, f);
}

// The whole run (roadmap, path query, output without frames) as `softpath run` does it; the
// counters are the runner's own per-step mean and step count.
void BM_BallInCupRun(benchmark::State& state, std::vector<std::string> sets) {
  sets.push_back("output.frames_every=0");
  experiments::PreparedExperiment e = experiments::prepareExperiment(experiments::loadConfig(
      std::string(SOFTPATH_SOURCE_DIR) + "/experiments/ball_in_cup.yaml", sets));
  experiments::RunOptions opt;
  opt.out_dir = (std::filesystem::temp_directory_path() / "softpath_bench_run").string();
  double mean_step = 0, steps = 0;
  for (auto _ : state) {
    const auto result = nlohmann::json::parse(experiments::runExperiment(e, opt).result_json);
    mean_step = result["timing"]["mean_step_s"];
    steps = result["timing"]["steps"];
    if (!result["success"].get<bool>()) state.SkipWithError("Ball in Cup did not reach the goal");
  }
  state.counters["mean_step_ms"] = 1e3 * mean_step;
  state.counters["steps"] = steps;
  std::filesystem::remove_all(opt.out_dir);
}

}  // namespace

BENCHMARK_CAPTURE(BM_BallInCupRun, default, std::vector<std::string>{})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BallInCupRun, every_step,
                  std::vector<std::string>{"simulation.refactor=every_step"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BallInCupRun, never, std::vector<std::string>{"simulation.refactor=never"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BallInCupRun, cg, std::vector<std::string>{"simulation.linear_solver=cg"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BallInCupRun, explicit_dt_0_001,
                  std::vector<std::string>{"simulation.integrator=explicit", "simulation.dt=0.001"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_IntegratorStep, explicit, "explicit", "cholmod", "every_step");
BENCHMARK_CAPTURE(BM_IntegratorStep, implicit_cholmod_every_step, "implicit_euler", "cholmod",
                  "every_step");
BENCHMARK_CAPTURE(BM_IntegratorStep, implicit_cholmod_when_needed, "implicit_euler", "cholmod",
                  "when_needed");
BENCHMARK_CAPTURE(BM_IntegratorStep, implicit_cholmod_never, "implicit_euler", "cholmod", "never");
BENCHMARK_CAPTURE(BM_IntegratorStep, implicit_ldlt_every_step, "implicit_euler", "ldlt",
                  "every_step");
BENCHMARK_CAPTURE(BM_IntegratorStep, implicit_ldlt_when_needed, "implicit_euler", "ldlt",
                  "when_needed");
BENCHMARK_CAPTURE(BM_IntegratorStep, implicit_cg, "implicit_euler", "cg", "every_step");
BENCHMARK(BM_ContactResolve);
BENCHMARK(BM_ProximityAllNodes);
BENCHMARK(BM_SweptTestAllNodes);
BENCHMARK(BM_ForceEvaluation);
BENCHMARK_MAIN();
