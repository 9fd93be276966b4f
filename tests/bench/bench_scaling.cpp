// How the step cost grows with the robot: icospheres of 162, 642, 2562 and 10242 nodes (k per
// edge, 1000 unless named, total mass 1, gas bulk modulus 4 k / R, damping 2), free oscillation of
// a ball stretched by 5% along x, no contact. Three families:
//  - BM_Step: one step per integrator, linear solver and refactor policy at a fixed dt (explicit
//    1e-4, the others 1/240), symbolic analysis reused (the integrator lives across iterations).
//  - BM_SimulatedSecond: the same rows at the largest dt that stays stable for that integrator
//    (largestStableDt(), capped at kMaxDt), with the counter sim_per_wall = simulated seconds per
//    wall second; wall time per simulated second is its inverse. This is the figure that matters
//    for planning: explicit's stable dt shrinks as 1 / sqrt(k) and with the edge length.
//  - BM_StepAccuracy: how far one step of every_step (linearised) and never (chord iterations
//    on the nonlinear residual) lands from the backward-Euler step solved to round-off.
// Run with OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 OMP_THREAD_LIMIT=1 (docs/performance.md).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <tuple>

#include "core/PressureModel.h"
#include "core/SpringNetwork.h"
#include "core/Volume.h"
#include "geometry/Primitives.h"
#include "solvers/Integrator.h"
#include "solvers/RobotDynamics.h"
#include "support/ConvergedBackwardEuler.h"
#include "support/TestRobots.h"

using namespace softpath;

namespace {

// The largest step tried: a planner step of 1/60 s is as coarse as contact handling could use.
constexpr double kMaxDt = 1.0 / 60;

struct Ball {
  test_support::PressureBall robot;
  Eigen::VectorXd X0;
  Ball(int subdivisions, double k) : robot(k, 2.0, subdivisions) {
    X0 = robot.net.restPositions();
    for (int i = 0; i < robot.net.numNodes(); ++i) X0[3 * i] *= 1.05;
  }
};

Ball& ball(int subdivisions, double k) {
  static std::map<std::pair<int, double>, std::unique_ptr<Ball>> balls;
  auto& b = balls[{subdivisions, k}];
  if (!b) b = std::make_unique<Ball>(subdivisions, k);
  return *b;
}

solvers::IntegratorOptions options(const char* solver, const char* refactor) {
  // cvode: its default tolerances (rtol 1e-4, atol = rtol R with R ~ 1).
  return {.linear_solver = solver,
          .refactor = core::enumFromWord<core::RefactorPolicy>(refactor).value(),
          .rtol = 1e-4,
          .atol = 1e-4};
}

// Stable at dt: over max(20 steps, 0.2 s) of the damped free oscillation every step succeeds, the
// energy never exceeds 1.5 times the initial one and ends below it, the strain stays below 0.5
// and the volume within 10% of rest.
bool stableAt(Ball& b, const char* integrator, const char* solver, const char* refactor,
              double dt) {
  auto integ = solvers::Integrator::create(integrator, options(solver, refactor));
  const solvers::RobotDynamics& dyn = b.robot.dyn;
  Eigen::VectorXd X = b.X0, V = Eigen::VectorXd::Zero(X.size());
  const double E0 = test_support::totalEnergy(dyn, X, V);
  const int steps = std::max(20, static_cast<int>(std::ceil(0.2 / dt)));
  for (int k = 0; k < steps; ++k) {
    if (!integ->step(dyn, Eigen::VectorXd(), dt, X, V).ok) return false;
    const double E = test_support::totalEnergy(dyn, X, V);
    if (!(E <= 1.5 * E0)) return false;
  }
  const double volume = core::prismVolume(X, b.robot.net.faces()) / b.robot.net.restVolume();
  return test_support::totalEnergy(dyn, X, V) < E0 && b.robot.net.maxEdgeStrain(X) < 0.5 &&
         std::abs(volume - 1) < 0.1;
}

// On the grid kMaxDt 2^(-j/4), j = 0, 1, ...: the first (largest) stable dt, 0 if none is.
double largestStableDt(int subdivisions, double k, const char* integrator, const char* solver,
                       const char* refactor) {
  static std::map<std::tuple<int, double, std::string>, double> found;
  const auto key =
      std::make_tuple(subdivisions, k, std::string(integrator) + "/" + solver + "/" + refactor);
  if (auto it = found.find(key); it != found.end()) return it->second;
  double dt = 0;
  for (int j = 0; j <= 60 && dt == 0; ++j)
    if (const double h = kMaxDt * std::pow(2.0, -j / 4.0);
        stableAt(ball(subdivisions, k), integrator, solver, refactor, h))
      dt = h;
  return found[key] = dt;
}

void runSteps(benchmark::State& state, Ball& b, const char* integrator, const char* solver,
              const char* refactor, double dt) {
  auto integ = solvers::Integrator::create(integrator, options(solver, refactor));
  Eigen::VectorXd X = b.X0, V = Eigen::VectorXd::Zero(X.size());
  long refactored = 0, iterations = 0, steps = 0;
  for (auto _ : state) {
    const auto s = integ->step(b.robot.dyn, Eigen::VectorXd(), dt, X, V);
    refactored += s.refactored;
    iterations += s.solver_iterations;
    ++steps;
    if (!s.ok) {
      state.SkipWithError("step failed");
      break;
    }
  }
  state.counters["nodes"] = b.robot.net.numNodes();
  state.counters["dt"] = dt;
  state.counters["factorizations"] = static_cast<double>(refactored);
  state.counters["refactor_fraction"] = double(refactored) / std::max(steps, 1L);
  state.counters["iterations_per_step"] = double(iterations) / std::max(steps, 1L);
  // Simulated seconds per wall second; wall time per simulated second is 1 / sim_per_wall.
  state.counters["sim_per_wall"] =
      benchmark::Counter(dt * static_cast<double>(steps), benchmark::Counter::kIsRate);
}

void BM_Step(benchmark::State& state, const char* integrator, const char* solver,
             const char* refactor, double dt) {
  runSteps(state, ball(static_cast<int>(state.range(0)), 1000.0), integrator, solver, refactor, dt);
}

// range(0): subdivisions, range(1): k per edge.
void BM_SimulatedSecond(benchmark::State& state, const char* integrator, const char* solver,
                        const char* refactor) {
  const int s = static_cast<int>(state.range(0));
  const double k = static_cast<double>(state.range(1));
  const double dt = largestStableDt(s, k, integrator, solver, refactor);
  if (dt == 0) {
    state.SkipWithError("no stable dt on the grid");
    for (auto _ : state) {}
    return;
  }
  runSteps(state, ball(s, k), integrator, solver, refactor, dt);
}

// One step from a moving state (the stretched ball after 0.05 s of every_step at the same dt)
// against the backward-Euler step solved to round-off (support/ConvergedBackwardEuler.h):
// rel_error = |W - W*| / |W* - V|, the error in the new velocity over the velocity change, and
// the iterations the step took. range(0): subdivisions, range(1): 1 / dt. k = 1000.
void BM_StepAccuracy(benchmark::State& state, const char* refactor) {
  const int s = static_cast<int>(state.range(0));
  const double dt = 1.0 / static_cast<double>(state.range(1));
  Ball& b = ball(s, 1000.0);
  const solvers::RobotDynamics& dyn = b.robot.dyn;
  struct Start {
    Eigen::VectorXd X, V, W;
  };
  static std::map<std::pair<int, int>, Start> starts;
  Start& start = starts[{s, static_cast<int>(state.range(1))}];
  if (start.X.size() == 0) {
    auto every = solvers::Integrator::create("implicit_euler", options("cholmod", "every_step"));
    start.X = b.X0;
    start.V = Eigen::VectorXd::Zero(start.X.size());
    for (int k = 0; k < static_cast<int>(std::ceil(0.05 / dt)); ++k)
      every->step(dyn, Eigen::VectorXd(), dt, start.X, start.V);
    // 1e-10 of the first residual: round-off in the 3N forces floors it near there at 10242 nodes.
    const test_support::ConvergedStep ref =
        test_support::convergedBackwardEuler(dyn, Eigen::VectorXd(), dt, start.X, start.V, 1e-10);
    if (!ref.ok) {
      state.SkipWithError("the reference step did not converge");
      for (auto _ : state) {}
      return;
    }
    start.W = ref.W;
  }
  auto integ = solvers::Integrator::create("implicit_euler", options("cholmod", refactor));
  Eigen::VectorXd X = start.X, V = start.V;
  integ->step(dyn, Eigen::VectorXd(), dt, X, V);  // factorises, outside the timing
  long iterations = 0, steps = 0;
  for (auto _ : state) {
    X = start.X;
    V = start.V;
    const auto r = integ->step(dyn, Eigen::VectorXd(), dt, X, V);
    iterations += r.solver_iterations;
    ++steps;
  }
  state.counters["nodes"] = b.robot.net.numNodes();
  state.counters["rel_error"] = (V - start.W).norm() / (start.W - start.V).norm();
  state.counters["iterations_per_step"] = double(iterations) / std::max(steps, 1L);
}

void accuracyCases(benchmark::internal::Benchmark* b) {
  for (int s = 2; s <= 5; ++s)
    for (int inv_dt : {240, 60}) b->Args({s, inv_dt});
  b->Unit(benchmark::kMicrosecond);
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int s = 2; s <= 5; ++s) b->Arg(s);
  b->Unit(benchmark::kMicrosecond);
}

// k = 1000 at every size, and k = 200 and 2000 (the ablation's stiffness 200 and ten times it) on
// the 162 and 642-node balls.
void sizesAndStiffness(benchmark::internal::Benchmark* b) {
  for (int s = 2; s <= 5; ++s) b->Args({s, 1000});
  for (int s = 2; s <= 3; ++s)
    for (int k : {200, 2000}) b->Args({s, k});
  b->Unit(benchmark::kMicrosecond);
}

}  // namespace

// Explicit at dt = 1e-4 is stable at every size here (its limit shrinks with the edge length, to
// about 1.3e-4 at 10242 nodes); the implicit rows run at 1/240. cvode's refactor is not used.
BENCHMARK_CAPTURE(BM_Step, explicit, "explicit", "cholmod", "every_step", 1e-4)->Apply(sizes);
BENCHMARK_CAPTURE(BM_Step, implicit_cholmod_every_step, "implicit_euler", "cholmod", "every_step",
                  1.0 / 240)
    ->Apply(sizes);
BENCHMARK_CAPTURE(BM_Step, implicit_cholmod_when_needed, "implicit_euler", "cholmod", "when_needed",
                  1.0 / 240)
    ->Apply(sizes);
BENCHMARK_CAPTURE(BM_Step, implicit_cholmod_never, "implicit_euler", "cholmod", "never", 1.0 / 240)
    ->Apply(sizes);
BENCHMARK_CAPTURE(BM_Step, implicit_ldlt_every_step, "implicit_euler", "ldlt", "every_step",
                  1.0 / 240)
    ->Apply(sizes);
BENCHMARK_CAPTURE(BM_Step, implicit_ldlt_when_needed, "implicit_euler", "ldlt", "when_needed",
                  1.0 / 240)
    ->Apply(sizes);
BENCHMARK_CAPTURE(BM_Step, implicit_ldlt_never, "implicit_euler", "ldlt", "never", 1.0 / 240)
    ->Apply(sizes);
BENCHMARK_CAPTURE(BM_Step, implicit_cg, "implicit_euler", "cg", "every_step", 1.0 / 240)
    ->Apply(sizes);
BENCHMARK_CAPTURE(BM_Step, cvode_cholmod, "cvode", "cholmod", "when_needed", 1.0 / 240)
    ->Apply(sizes);
BENCHMARK_CAPTURE(BM_Step, cvode_klu, "cvode", "klu", "when_needed", 1.0 / 240)->Apply(sizes);

BENCHMARK_CAPTURE(BM_StepAccuracy, every_step, "every_step")->Apply(accuracyCases);
BENCHMARK_CAPTURE(BM_StepAccuracy, never, "never")->Apply(accuracyCases);

BENCHMARK_CAPTURE(BM_SimulatedSecond, explicit, "explicit", "cholmod", "every_step")
    ->Apply(sizesAndStiffness);
BENCHMARK_CAPTURE(BM_SimulatedSecond, implicit_cholmod_every_step, "implicit_euler", "cholmod",
                  "every_step")
    ->Apply(sizesAndStiffness);
BENCHMARK_CAPTURE(BM_SimulatedSecond, implicit_cholmod_when_needed, "implicit_euler", "cholmod",
                  "when_needed")
    ->Apply(sizesAndStiffness);
BENCHMARK_CAPTURE(BM_SimulatedSecond, implicit_cholmod_never, "implicit_euler", "cholmod", "never")
    ->Apply(sizesAndStiffness);
BENCHMARK_CAPTURE(BM_SimulatedSecond, implicit_ldlt_every_step, "implicit_euler", "ldlt",
                  "every_step")
    ->Apply(sizesAndStiffness);
BENCHMARK_CAPTURE(BM_SimulatedSecond, implicit_ldlt_when_needed, "implicit_euler", "ldlt",
                  "when_needed")
    ->Apply(sizesAndStiffness);
BENCHMARK_CAPTURE(BM_SimulatedSecond, implicit_ldlt_never, "implicit_euler", "ldlt", "never")
    ->Apply(sizesAndStiffness);
BENCHMARK_CAPTURE(BM_SimulatedSecond, implicit_cg, "implicit_euler", "cg", "every_step")
    ->Apply(sizesAndStiffness);
BENCHMARK_CAPTURE(BM_SimulatedSecond, cvode_cholmod, "cvode", "cholmod", "when_needed")
    ->Apply(sizesAndStiffness);
BENCHMARK_CAPTURE(BM_SimulatedSecond, cvode_klu, "cvode", "klu", "when_needed")
    ->Apply(sizesAndStiffness);
