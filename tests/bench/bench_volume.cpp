// Cost of the volume phase of a path-query step, global_nlopt against local_pressure, while the
// Ball in Cup ball is squeezed through the rim (where the projection is active). The reference is
// the local method's whole step (integration, contact, volume): the goal for the global method
// is a volume phase within 20 times of it. Times per step are the `per_step` counters.
// Run: build/tests/softpath_bench --benchmark_filter=Volume
#include <benchmark/benchmark.h>

#include <cmath>

#include "core/Volume.h"
#include "experiments/ConfigLoader.h"
#include "experiments/Experiment.h"
#include "solvers/ContactResolver.h"
#include "solvers/Integrator.h"
#include "solvers/RobotDynamics.h"
#include "solvers/VolumeMethod.h"

using namespace softpath;

namespace {

// The input of one step's volume phase, and the state its step started from.
struct StepInput {
  Eigen::VectorXd X_start, V_start, external;  // start of the step
  Eigen::VectorXd X_pred, V_pred;              // after integration and contact resolution
  std::vector<solvers::NodeContact> contacts;
};

// The ball driven straight down into the rim (as bench_step.cpp's SqueezedBall) for 160 steps
// with volume method `method` (volume.tolerance 0.01) applied after every step. `squeeze` holds
// the steps after the first contact whose prediction is outside the band, |V - V0| > 0.01 V0:
// for global_nlopt the steps that need a projection; for local_pressure the steps in which the
// gas lets the volume go (up to 5%), each a large correction for a projection.
struct SqueezedBallRun {
  experiments::PreparedExperiment e;
  std::unique_ptr<solvers::RobotDynamics> dyn;
  std::unique_ptr<solvers::ContactResolver> contact;
  std::unique_ptr<solvers::Integrator> integ;
  std::vector<StepInput> squeeze;

  explicit SqueezedBallRun(const std::string& method) {
    e = experiments::prepareExperiment(
        experiments::loadConfig(std::string(SOFTPATH_SOURCE_DIR) + "/experiments/ball_in_cup.yaml",
                                {"volume.method=" + method, "volume.tolerance=0.01"}));
    dyn =
        std::make_unique<solvers::RobotDynamics>(*e.robot, *e.gas, e.config.robot.springs.damping);
    contact = std::make_unique<solvers::ContactResolver>(e.obstacles, *e.robot,
                                                         e.resolved.contact_tolerance);
    integ = solvers::Integrator::create("implicit_euler");
    auto volume = solvers::VolumeMethod::create(e.config.volume);
    const core::SpringNetwork& net = *e.robot;
    const double h = e.config.simulation.dt;
    Eigen::VectorXd X = net.restPositions(), V = Eigen::VectorXd::Zero(X.size()),
                    external(X.size());
    for (int k = 0; k < 160; ++k) {
      const Eigen::Vector3d c = net.centroid(X);
      Eigen::Vector3d vc = Eigen::Vector3d::Zero();
      for (int i = 0; i < net.numNodes(); ++i) vc += net.masses()[i] * V.segment<3>(3 * i);
      Eigen::Vector3d err = e.config.robot.goal - c;
      if (err.norm() > e.resolved.lookahead) err *= e.resolved.lookahead / err.norm();
      const Eigen::Vector3d a =
          e.config.simulation.path_gain * err - e.resolved.path_damping * vc / net.totalMass();
      for (int i = 0; i < net.numNodes(); ++i) external.segment<3>(3 * i) = net.masses()[i] * a;
      StepInput s{X, V, external, X, V, {}};
      integ->step(*dyn, external, h, s.X_pred, s.V_pred);
      contact->resolve(X, s.X_pred, s.V_pred);
      s.contacts = contact->contacts();
      X = s.X_pred;
      V = s.V_pred;
      volume->apply(*dyn, s.contacts, h, s.X_start, X, V);
      if (std::abs(core::prismVolume(s.X_pred, net.faces()) / net.restVolume() - 1) > 0.01)
        squeeze.push_back(std::move(s));
    }
  }
};

SqueezedBallRun& run(const std::string& method) {
  static SqueezedBallRun local("local_pressure"), global("global_nlopt");
  return method == "local_pressure" ? local : global;
}

void perStep(benchmark::State& state, double steps) {
  state.counters["per_step"] =
      benchmark::Counter(steps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The local method's whole step over its squeeze.
void BM_VolumeLocalWholeStep(benchmark::State& state) {
  SqueezedBallRun& b = run("local_pressure");
  auto volume = solvers::VolumeMethod::create(b.e.config.volume);
  const double h = b.e.config.simulation.dt;
  double steps = 0;
  for (auto _ : state)
    for (const StepInput& s : b.squeeze) {
      Eigen::VectorXd X = s.X_start, V = s.V_start;
      b.integ->step(*b.dyn, s.external, h, X, V);
      b.contact->resolve(s.X_start, X, V);
      benchmark::DoNotOptimize(volume->apply(*b.dyn, b.contact->contacts(), h, s.X_start, X, V));
      ++steps;
    }
  perStep(state, steps);
  state.counters["squeeze_steps"] = static_cast<double>(b.squeeze.size());
}

// The global method's volume phase alone, on the steps of `from`'s squeeze (at most
// `max_steps` of them: SLSQP takes seconds each).
void BM_VolumePhase(benchmark::State& state, const char* from, const char* algorithm,
                    int max_steps) {
  SqueezedBallRun& b = run(from);
  core::VolumeConfig cfg = b.e.config.volume;
  cfg.method = "global_nlopt";
  cfg.tolerance = 0.01;
  cfg.algorithm = algorithm;
  auto volume = solvers::VolumeMethod::create(cfg);
  const double h = b.e.config.simulation.dt;
  const int n = std::min<int>(max_steps, b.squeeze.size());
  double steps = 0, evaluations = 0, failures = 0;
  for (auto _ : state)
    for (int k = 0; k < n; ++k) {
      const StepInput& s = b.squeeze[k];
      Eigen::VectorXd X = s.X_pred, V = s.V_pred;
      const solvers::VolumeStepResult r = volume->apply(*b.dyn, s.contacts, h, s.X_start, X, V);
      evaluations += r.iterations;
      failures += !r.ok;
      ++steps;
    }
  perStep(state, steps);
  state.counters["evaluations"] = evaluations / std::max(steps, 1.0);
  state.counters["failures"] = failures;
  state.counters["squeeze_steps"] = n;
}

}  // namespace

BENCHMARK(BM_VolumeLocalWholeStep)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VolumePhase, squeeze_auglag_lbfgs, "global_nlopt", "auglag_lbfgs", 1000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VolumePhase, squeeze_ccsaq, "global_nlopt", "ccsaq", 1000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VolumePhase, squeeze_slsqp_3_steps, "global_nlopt", "slsqp", 3)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VolumePhase, large_correction_auglag_lbfgs, "local_pressure", "auglag_lbfgs",
                  1000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VolumePhase, large_correction_ccsaq, "local_pressure", "ccsaq", 1000)
    ->Unit(benchmark::kMillisecond);
