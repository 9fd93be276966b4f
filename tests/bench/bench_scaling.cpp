// One integration step on icospheres of 162, 642, 2562 and 10242 nodes (k = 1000 per edge, total
// mass 1, gas bulk modulus 4 k / R), per integrator and linear solver, symbolic analysis reused:
// how the step cost grows with the robot. No contact: the free oscillation of a deformed ball.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>

#include "core/PressureModel.h"
#include "core/SpringNetwork.h"
#include "geometry/Primitives.h"
#include "solvers/Integrator.h"
#include "solvers/RobotDynamics.h"
#include "support/TestRobots.h"

using namespace softpath;

namespace {

// k = 1000 per edge; a small stretch to oscillate from.
struct Ball {
  test_support::PressureBall robot;
  Eigen::VectorXd X0;
  explicit Ball(int subdivisions) : robot(1000.0, 2.0, subdivisions) {
    X0 = robot.net.restPositions();
    for (int i = 0; i < robot.net.numNodes(); ++i) X0[3 * i] *= 1.05;
  }
};

Ball& ball(int subdivisions) {
  static std::map<int, std::unique_ptr<Ball>> balls;
  auto& b = balls[subdivisions];
  if (!b) b = std::make_unique<Ball>(subdivisions);
  return *b;
}

void BM_Step(benchmark::State& state, const char* integrator, const char* solver, const char* refactor, double dt) {
  Ball& b = ball(static_cast<int>(state.range(0)));
  auto integ = solvers::Integrator::create(integrator, {.linear_solver = solver, .refactor = refactor});
  Eigen::VectorXd X = b.X0, V = Eigen::VectorXd::Zero(X.size());
  int refactored = 0, steps = 0;
  for (auto _ : state) {
    const auto s = integ->step(b.robot.dyn, Eigen::VectorXd(), dt, X, V);
    refactored += s.refactored;
    ++steps;
    if (!s.ok) {
      state.SkipWithError("step failed");
      break;
    }
  }
  state.counters["nodes"] = b.robot.net.numNodes();
  state.counters["refactor_fraction"] = double(refactored) / std::max(steps, 1);
  state.counters["dt"] = dt;  // wall time per simulated second = time per step / dt
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int s = 2; s <= 5; ++s) b->Arg(s);
  b->Unit(benchmark::kMicrosecond);
}

}  // namespace

// Explicit at dt = 1e-4 is stable at every size here (its limit shrinks with the edge length, to
// about 1.3e-4 at 10242 nodes); the implicit rows run at 1/240.
BENCHMARK_CAPTURE(BM_Step, explicit_dt_1e-4, "explicit", "cholmod", "every_step", 1e-4)->Apply(sizes);
BENCHMARK_CAPTURE(BM_Step, implicit_cholmod_every_step_dt_1_240, "implicit_euler", "cholmod", "every_step", 1.0 / 240)
    ->Apply(sizes);
BENCHMARK_CAPTURE(BM_Step, implicit_cholmod_when_needed_dt_1_240, "implicit_euler", "cholmod", "when_needed", 1.0 / 240)
    ->Apply(sizes);
BENCHMARK_CAPTURE(BM_Step, implicit_ldlt_every_step_dt_1_240, "implicit_euler", "ldlt", "every_step", 1.0 / 240)
    ->Apply(sizes);
BENCHMARK_CAPTURE(BM_Step, implicit_cg_dt_1_240, "implicit_euler", "cg", "every_step", 1.0 / 240)->Apply(sizes);
